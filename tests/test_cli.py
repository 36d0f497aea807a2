"""The command line and the Python API as a user meets them.

* CLI errors on bad arguments are one clear line and a non-zero exit; `--help` works on every subcommand
  and lists every named query; `--quiet` silences progress wherever it is given; `--version`.
* One input vocabulary: synth, show, explain and import take a URDF (or xacro, MJCF) as JSON-LD, and
  named queries, alike; check-proofs takes the output directory and checks against the installed rules.
* `kinlog list` (queries, policies, a checkout's make targets) and `kinlog show` (the picture, the
  deterministic .dot).
* docs/getting-started.md: its ```sh blocks (then its ```python blocks) run in a temporary directory,
  so the guide cannot rot.
* kinlog.synthesize: named numpy outputs, joint names and order, the content-hash cache (a second call
  must not synthesize), errors as exceptions with the CLI's messages.
"""
import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import kinlog
from conftest import DATA, PY, QUERIES, ROOT, gen3_files
from kinlog import pipeline
from kinlog.base.errors import KinlogError, QueryError

GUIDE = ROOT / "docs" / "getting-started.md"
GEN3_JOINTS = [f"joint{i}" for i in range(1, 8)]


def kl(*args, cwd=ROOT, env=None, timeout=600):
    e = dict(os.environ, **(env or {}))
    return subprocess.run([PY, "-m", "kinlog", *map(str, args)], cwd=cwd, env=e, capture_output=True,
                          text=True, timeout=timeout)


def gen3(*rest):
    return [*map(str, gen3_files()), *rest]


pytestmark = pytest.mark.usefixtures("private_cache")


def one_error(r, *words):
    """Exit non-zero, no traceback, an error line containing every word."""
    assert r.returncode != 0, r.stdout + r.stderr
    assert "Traceback" not in r.stderr, r.stderr
    assert "error:" in r.stderr, r.stderr
    for w in words:
        assert w in r.stderr, f"{w!r} not in {r.stderr!r}"


# ---------------------------------------------------------------- errors on bad arguments

def test_unknown_query_name(tmp_path):
    r = kl("synth", *gen3(), "--query", "rneaa", "--out", tmp_path / "o")
    one_error(r, "unknown query 'rneaa'", "rnea", "fpk")
    assert not (tmp_path / "o").exists()
    r = kl("show", *gen3(), "--query", "rneaa", "--out", tmp_path / "o.png")
    one_error(r, "unknown query 'rneaa'")
    assert not (tmp_path / "o.png").exists()


def test_missing_model_file(tmp_path):
    missing = tmp_path / "nope.jsonld"
    for cmd in (["synth", missing, "--query", "fpk", "--out", tmp_path / "o"],
                ["synth", missing, "--query", QUERIES / "fpk.jsonld", "--out", tmp_path / "o"],
                ["show", missing, "--query", "fpk", "--out", tmp_path / "o.dot"]):
        r = kl(*cmd)
        one_error(r, str(missing), "no such file")
        assert [l for l in r.stderr.splitlines() if not l.endswith(" ...")] == [l for l in r.stderr.splitlines() if "error:" in l], r.stderr
        assert r.stderr.count("error:") == 1, r.stderr
    assert not list(tmp_path.iterdir())


def test_missing_out():
    for cmd in ("synth", "show"):
        r = kl(cmd, *gen3(), "--query", "fpk")
        one_error(r, "--out")
        assert f"kinlog {cmd}: error: the following arguments are required: --out" in r.stderr


def test_show_bad_out_suffix(tmp_path):
    r = kl("show", *gen3(), "--query", "fpk", "--out", tmp_path / "chain.jpeg")
    one_error(r, "chain.jpeg", ".png", ".svg", ".dot")


def test_unknown_subcommand():
    r = kl("synthesise", "x")
    one_error(r, "invalid choice: 'synthesise'", "synth", "show")
    assert r.returncode == 2


def test_explain_fact_not_derived():
    fact = 'depth("https://w3id.org/kinlog/robots/kinova/gen3/7dof/link3-root",99)'
    r = kl("explain", *gen3(), "--query", QUERIES / "fpk.jsonld", fact)
    one_error(r, fact, "is not derived")
    assert r.returncode == 2


def test_check_proofs_missing_dir(tmp_path):
    r = kl("check-proofs", tmp_path / "no-bundle")
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    assert str(tmp_path / "no-bundle") in r.stderr and "No such file" in r.stderr, r.stderr


def test_show_without_dot(tmp_path):
    """No graphviz on PATH: a clear error naming the package, before any synthesis; .dot still works."""
    env = {"PATH": str(tmp_path / "empty-bin")}
    r = kl("show", *gen3(), "--query", "fpk", "--out", tmp_path / "chain.png", env=env)
    one_error(r, "graphviz", "dot", "not found", "FILE.dot")
    assert "synthesizing" not in r.stderr
    r = kl("--quiet", "show", *gen3(), "--query", "fpk", "--out", tmp_path / "chain.dot", env=env)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "chain.dot").stat().st_size > 0


# ---------------------------------------------------------------- help, quiet, list

SUBCOMMANDS = ["synth", "show", "explain", "import", "check-proofs", "list"]


@pytest.mark.parametrize("cmd", SUBCOMMANDS)
def test_help(cmd):
    r = kl(cmd, "--help")
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(f"usage: kinlog {cmd}")
    assert "examples:" in r.stdout and f"kinlog {cmd}" in r.stdout.split("examples:")[1]
    # a one-line description right after the usage
    description = r.stdout.split("\n\n")[1]
    assert description.count("\n") == 0 and description.endswith("."), description


def test_import_urdf_is_import():
    r = kl("import-urdf", "--help")
    assert r.returncode == 0 and r.stdout.startswith("usage: kinlog import ")
    assert "URDF, xacro or MJCF" in r.stdout


@pytest.mark.parametrize("cmd", ["synth", "show", "explain"])
def test_every_help_lists_every_query(cmd):
    from kinlog import catalog
    text = " ".join(kl(cmd, "--help").stdout.split())
    listed = re.search(r"--query QUERY a named query -- (.*?) -- or a query \.jsonld file", text)
    assert listed and listed.group(1).split() == list(catalog.QUERIES), text
    for p in catalog.policies().values():
        assert f"{p.name}={'|'.join(p.values)}" in text


def test_version():
    r = kl("--version")
    assert r.returncode == 0 and r.stdout.strip() == f"kinlog {kinlog.__version__}"


def test_top_level_help_lists_subcommands():
    r = kl("--help")
    assert r.returncode == 0
    for cmd in SUBCOMMANDS:
        assert re.search(rf"^\s+{cmd}\b", r.stdout, re.M), cmd
    assert "examples:" in r.stdout


def test_list():
    r = kl("list")
    assert r.returncode == 0, r.stderr
    from kinlog import catalog
    for name, what in catalog.QUERIES.items():
        assert re.search(rf"^  {name}\s+{re.escape(what)}$", r.stdout, re.M), name
    assert re.search(r"^  articulated_inertia\s+recomputed \(default\) \| cached$", r.stdout, re.M), r.stdout
    assert re.search(r"^  constraint_solve\s+auto \(default\) \| cholesky \| damped \| svd$", r.stdout, re.M)
    policies = {m.group(1) for m in re.finditer(r"^policy_default\((\w+),", "".join(
        f.read_text() for f in (ROOT / "rules").glob("policy_*.lp")), re.M)}
    assert policies and all(re.search(rf"^  {p}\s", r.stdout, re.M) for p in policies)
    from kinlog.targets import robot_queries, robots
    for robot in robots():
        assert re.search(rf"^{robot.name}\s+\S", r.stdout, re.M), robot.name
        assert " ".join(f"{robot.name}-{q}" for q in robot_queries(robot.name)) in r.stdout
    make = subprocess.run(["make", "-s", "list"], capture_output=True, text=True, cwd=ROOT)
    listed = set(make.stdout.split())
    for robot in robots():          # every target `kinlog list` names is a make target
        assert {f"{robot.name}-{q}" for q in robot_queries(robot.name)} <= listed


def test_list_outside_a_checkout_names_no_make_targets(tmp_path, monkeypatch, capsys):
    from kinlog import cli, targets
    monkeypatch.setattr(targets, "ROOT", tmp_path)          # an installed package: no Makefile beside it
    assert cli.main(["list"]) == 0
    out = capsys.readouterr().out
    assert "rnea" in out and "articulated_inertia" in out and "make" not in out


# ---------------------------------------------------------------- one input vocabulary

URDF = DATA / "gen3.urdf"
MJCF = """<mujoco model="pendulum"><worldbody><body name="arm" pos="0 0 1">
  <joint name="hinge" type="hinge" axis="0 1 0"/><geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.05"/>
</body></worldbody></mujoco>"""


def test_show_explain_and_synth_take_a_urdf_and_named_queries(tmp_path):
    r = kl("--quiet", "show", URDF, "--query", "rnea", "--out", tmp_path / "g.dot")
    assert r.returncode == 0, r.stderr
    assert re.search(r'label="[^"]*joint3", tooltip="https://w3id.org/kinlog/robots/gen3/joint/joint3", class="tree"',
                     (tmp_path / "g.dot").read_text())
    fact = 'edge_class("https://w3id.org/kinlog/robots/gen3/joint/joint3",tree)'
    r = kl("--quiet", "explain", URDF, "--query", "rnea", fact)
    assert r.returncode == 0 and r.stdout.startswith(fact), r.stderr
    r = kl("--quiet", "explain", URDF, "--query", "rnea", fact.replace("tree", "back"))
    one_error(r, "is not derived")
    r = kl("--quiet", "show", URDF, "--query", "jacobian", "--frame", "link7", "--out", tmp_path / "j.dot")
    assert r.returncode == 0 and "jacobian_column" in (tmp_path / "j.dot").read_text(), r.stderr
    r = kl("--quiet", "show", URDF, "--query", "jacobian", "--frame", "lnk7", "--out", tmp_path / "k.dot")
    one_error(r, "frame 'lnk7'", "did you mean 'link7'")
    assert not (tmp_path / "k.dot").exists()


def test_import_takes_urdf_and_mjcf(tmp_path):
    for cmd in ("import", "import-urdf"):
        r = kl("--quiet", cmd, URDF, "--out", tmp_path / cmd)
        assert r.returncode == 0, r.stderr
        files = [Path(f) for f in r.stdout.split()]
        assert tmp_path / cmd / "gen3.jsonld" in files and tmp_path / cmd / "queries" / "gen3-rnea.jsonld" in files
    mjcf = tmp_path / "pendulum.xml"
    mjcf.write_text(MJCF)
    r = kl("--quiet", "import", mjcf, "--out", tmp_path / "mj")
    assert r.returncode == 0, r.stderr
    model = json.loads((tmp_path / "mj" / "pendulum.jsonld").read_text())
    assert "hinge" in json.dumps(model)
    r = kl("--quiet", "import", gen3_files()[0], "--out", tmp_path / "no")
    one_error(r, "kinlog imports .urdf, .xacro and MJCF .xml descriptions")


def test_check_proofs_takes_the_output_directory_and_the_installed_rules(tmp_path):
    out = tmp_path / "gen3-fpk"
    r = kl("--quiet", "synth", URDF, "--query", "fpk", "--proofs", "--no-compile", "--out", out)
    assert r.returncode == 0, r.stderr
    for bundle in (out, out / "proofs"):
        r = kl("--quiet", "check-proofs", bundle)
        assert r.returncode == 0 and "VERIFIED" in r.stdout, r.stdout + r.stderr
    # a bundle whose rules differ from the installed ones (its manifest consistent) is rejected by default
    edited = tmp_path / "edited"
    shutil.copytree(out / "proofs", edited)
    manifest = json.loads((edited / "manifest.json").read_text())
    entry = next(e for e in manifest["rules"] if e["file"] == "position.lp")
    text = (edited / "rules" / "position.lp").read_text() + "% edited\n"
    (edited / "rules" / "position.lp").write_text(text)
    import hashlib
    entry["sha256"] = hashlib.sha256(text.encode()).hexdigest()
    (edited / "manifest.json").write_text(json.dumps(manifest))
    r = kl("--quiet", "check-proofs", edited)
    assert r.returncode == 1 and "position.lp" in r.stdout and "differs from" in r.stdout, r.stdout + r.stderr
    r = kl("--quiet", "check-proofs", edited, "--rules", edited / "rules")
    assert r.returncode == 0, r.stdout + r.stderr


def test_quiet_everywhere(tmp_path):
    """Progress lines on stderr by default; none with --quiet before or after the subcommand."""
    r = kl("synth", *gen3(), "--query", "fpk", "--no-compile", "--out", tmp_path / "a")
    assert r.returncode == 0, r.stderr
    assert "kinlog: synthesizing ..." in r.stderr
    for args in (["--quiet", "synth", *gen3(), "--query", "fpk", "--no-compile", "--out", tmp_path / "b"],
                 ["synth", *gen3(), "--query", "fpk", "--no-compile", "--quiet", "--out", tmp_path / "c"],
                 ["show", *gen3(), "--query", "fpk", "--quiet", "--out", tmp_path / "c.dot"],
                 ["--quiet", "list"]):
        r = kl(*args)
        assert r.returncode == 0, r.stderr
        assert r.stderr == "", (args, r.stderr)
    r = kl("show", *gen3(), "--query", "fpk", "--out", tmp_path / "d.dot")
    assert "kinlog: synthesizing ..." in r.stderr and "kinlog: drawing" in r.stderr


# ---------------------------------------------------------------- show

@pytest.fixture(scope="module")
def gen3_dot(tmp_path_factory):
    d = tmp_path_factory.mktemp("show")
    r = kl("--quiet", "show", *gen3(), "--query", "rnea", "--out", d / "gen3.dot")
    assert r.returncode == 0, r.stderr
    return (d / "gen3.dot").read_text()


def test_show_png(tmp_path):
    out = tmp_path / "pictures" / "gen3.png"
    r = kl("show", *gen3(), "--query", QUERIES / "rnea.jsonld", "--out", out)
    assert r.returncode == 0, r.stderr
    data = out.read_bytes()
    assert data.startswith(b"\x89PNG\r\n\x1a\n") and len(data) > 1000
    assert str(out) in r.stdout
    assert not [p for p in out.parent.iterdir() if p.name.startswith(".")]   # no temporary left


def test_show_dot_has_every_joint_and_edge_class(gen3_dot):
    dot = gen3_dot
    assert dot.startswith("digraph kinlog {") and dot.rstrip().endswith("}")
    for j in GEN3_JOINTS:   # every joint labels its edge (penwidth=2: joints are drawn bold)
        assert re.search(rf'-> "[^"]+" \[label="{j}", tooltip="[^"]+/{j}", class="tree".*penwidth=2', dot), j
    for c in ("tree", "back", "cross"):
        assert f'class="{c}"' in dot
    assert "style=dashed" in dot and 'color="red"' in dot and "style=dotted" in dot and 'color="blue"' in dot
    # every frame with its depth; bodies as clusters; the schedule grouped by sweep
    assert re.search(r'label="link3-root\\ndepth \d+"', dot)
    assert 'subgraph "cluster_body_link3"' in dot
    assert 'subgraph "cluster_sweep_outward"' in dot and 'subgraph "cluster_sweep_inward"' in dot
    assert '"c:torque_joint1"' in dot and '"v:tau_joint1"' in dot


def test_show_dot_derived_from_the_synthesis(gen3_dot):
    syn = pipeline.synthesize(gen3_files(), QUERIES / "rnea.jsonld", robot="gen3")
    frames = {f for f, _d in syn.model.get("depth")}
    elements = {e for e, _a, _b in syn.model.get("edge")}
    dot = gen3_dot
    assert len(re.findall(r'^\s+"https://[^"]+" \[label=', dot, re.M)) == len(frames)
    assert len(re.findall(r'^\s+"https://[^"]+" -> "https://[^"]+"', dot, re.M)) == len(elements)
    for f, d in syn.model.get("depth"):
        assert re.search(rf'"{re.escape(f)}" \[label="[^"]*\\ndepth {d}"', dot), f
    for c in syn.ir["schedule"]:
        assert f'"c:{c}"' in dot
    n_closures = len(syn.ir["schedule"])
    assert f"schedule: {n_closures} closures" in dot


def test_show_dot_is_deterministic(tmp_path, gen3_dot):
    r = kl("--quiet", "show", *reversed(gen3()), "--query", "rnea", "--out", tmp_path / "again.dot")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "again.dot").read_text() == gen3_dot


def test_show_parts_and_svg(tmp_path):
    r = kl("--quiet", "show", *gen3(), "--query", "fpk", "--part", "chain", "--out", tmp_path / "c.dot")
    assert r.returncode == 0, r.stderr
    text = (tmp_path / "c.dot").read_text()
    assert "cluster_chain" in text and "cluster_schedule" not in text
    r = kl("--quiet", "show", *gen3(), "--query", "fpk", "--part", "schedule", "--out", tmp_path / "s.svg")
    assert r.returncode == 0, r.stderr
    svg = (tmp_path / "s.svg").read_text()
    assert "<svg" in svg and "joint_pose" in svg and "kinematic chain" not in svg


def test_show_draws_a_broken_model(tmp_path):
    """A model the rules find errors in (joint4 removed: disconnected) is still drawn, with the error."""
    import json
    for f in gen3_files():
        shutil.copy(f, tmp_path / f.name)
    kc = tmp_path / "robot.kin-chain.jsonld"

    def drop(x):
        if isinstance(x, list):
            return [drop(i) for i in x if not (isinstance(i, dict) and str(i.get("@id", "")).endswith("joint4"))]
        return {k: drop(v) for k, v in x.items()} if isinstance(x, dict) else x
    kc.write_text(json.dumps(drop(json.loads(kc.read_text()))))
    models = sorted(tmp_path.glob("*.jsonld"))
    r = kl("--quiet", "show", *models, "--query", QUERIES / "fpk.jsonld", "--no-validate", "--out", tmp_path / "b.dot")
    assert r.returncode == 0, r.stderr
    assert "kinlog: warning:" in r.stderr and "not connected to the root" in r.stderr
    assert "not reached from the root" in r.stdout
    dot = (tmp_path / "b.dot").read_text()
    assert 'label="link4-root\\nunreached"' in dot and "cluster_schedule" not in dot


# ---------------------------------------------------------------- the getting-started guide

def blocks(lang):
    return re.findall(rf"^```{lang}\n(.*?)^```", GUIDE.read_text(), re.M | re.S)


def test_contributing_holds_the_checkout_material():
    text = (ROOT / "docs" / "contributing.md").read_text()
    for word in ("make venv", "make test", ".venv/bin/kinlog", "make list", "make bench", "KINLOG_CACHE"):
        assert word in text, word


def test_getting_started_image_is_committed():
    for img in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", GUIDE.read_text()):
        p = GUIDE.parent / img
        assert p.exists(), p
        assert p.read_bytes().startswith(b"\x89PNG") and p.stat().st_size < 200_000, p


def test_getting_started_commands(tmp_path):
    """Run the guide as a user who pip-installed kinlog: its sh blocks, in order, in one shell with the
    installed `kinlog` and `python` on PATH, from an empty directory; then its pycon session as a doctest
    (every line it shows must be what Python prints) and its python blocks."""
    import doctest
    sh, py, pycon = blocks("sh"), blocks("python"), blocks("pycon")
    assert len(sh) >= 5 and py and len(pycon) == 1
    assert ".venv" not in GUIDE.read_text() and not re.search(r"\bmake\b", GUIDE.read_text())   # no checkout
    work = tmp_path / "user"
    work.mkdir()
    env = dict(os.environ, KINLOG_CACHE=str(tmp_path / "cache"), PATH=f"{Path(PY).parent}{os.pathsep}{os.environ['PATH']}")
    script = "set -euo pipefail\n" + "".join(f"echo '### block {i}' >&2\n{b}" for i, b in enumerate(sh))
    r = subprocess.run(["bash", "-c", script], cwd=work, env=env, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, f"{r.stderr[-3000:]}\n{r.stdout[-2000:]}"
    out = r.stdout
    assert "panda_link0" in out and "VERIFIED" in out and "articulated_inertia" in out
    c_tau = [float(x) for x in re.findall(r"^tau\[\d\] = ([-+0-9.e]+)$", out, re.M)]
    assert len(c_tau) == 9
    assert (work / "panda-chain.png").read_bytes().startswith(b"\x89PNG")
    assert sorted(p.name for p in work.iterdir()) == sorted(
        ["panda_rnea", "rnea-main", "panda_rnea-build", "panda_rnea-install", "panda-chain.png", "panda-rnea.dot",
         "panda_crba"]), "the guide's commands write only what they name"
    session = tmp_path / "session.py"
    session.write_text(
        "import doctest, sys\n"
        "test = doctest.DocTestParser().get_doctest(open(sys.argv[1]).read(), {}, 'getting-started', None, 0)\n"
        "runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)\n"
        "runner.run(test)\n"
        "sys.exit(1 if runner.failures else 0)\n")
    # the session has no blank line between examples: each one is a line of help()'s output
    (tmp_path / "session.txt").write_text(re.sub(r"^$", "<BLANKLINE>", pycon[0].rstrip("\n"), flags=re.M) + "\n")
    r = subprocess.run([PY, session, tmp_path / "session.txt"], cwd=work, env=dict(env, PAGER="cat"),
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stdout[-6000:] + r.stderr[-3000:]
    r = subprocess.run([PY, "-c", "\n".join(py[:1]) + "\nprint('TAU', *out['tau'])"], cwd=work, env=env,
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    py_tau = [float(x) for x in r.stdout.split("TAU", 1)[1].split()]
    # the C program and the Python API compute the same torques (both with the URDF's gravity)
    np.testing.assert_allclose(py_tau, c_tau, atol=1e-6)
    assert max(abs(t) for t in c_tau) > 1.0     # gravity is in


# ---------------------------------------------------------------- the Python API

@pytest.fixture(scope="module")
def panda_urdf():
    from kinlog.targets import urdf_path
    try:
        return urdf_path("panda")
    except FileNotFoundError as e:
        pytest.skip(str(e))


@pytest.fixture(scope="module")
def panda_rnea(panda_urdf):
    return kinlog.synthesize(panda_urdf, query="rnea")


def test_api_named_outputs_and_joints(panda_rnea):
    s = panda_rnea
    assert s.joints[:7] == [f"panda_joint{i}" for i in range(1, 8)]
    assert s.joints[7:] == ["panda_finger_joint1", "panda_finger_joint2"]
    assert len(s.joint_iris) == 9 and all(i.endswith("/" + n) for i, n in zip(s.joint_iris, s.joints))
    assert s.inputs == ["q", "qd", "qdd"]
    out = s(q=np.zeros(9), qd=np.zeros(9), qdd=np.zeros(9))
    assert set(out) == {"tau"} and isinstance(out["tau"], np.ndarray) and out["tau"].shape == (9,)
    assert abs(out["tau"][1]) > 1.0       # gravity on joint 2
    # the joint order is the header's and the interface's
    h = (s.directory / f"{s.name}.h").read_text()
    assert [m.group(1) for m in re.finditer(r"^ \*   \[\d+\] (\S+) ", h, re.M)] == s.joints


def test_api_outputs_selects(panda_urdf):
    iri = "https://w3id.org/kinlog/robots/panda/link/panda_hand/root"
    s = kinlog.synthesize(panda_urdf, query="fpk", outputs=[("pose", iri)])
    out = s(q=np.zeros(9))
    assert list(out) == [next(iter(s.outputs))] and len(out) == 1
    (pose,) = out.values()
    assert pose.shape == (4, 4)         # the homogeneous [R p; 0 0 0 1]
    np.testing.assert_allclose(pose[:3, :3] @ pose[:3, :3].T, np.eye(3), atol=1e-12)
    np.testing.assert_array_equal(pose[3], [0, 0, 0, 1])
    full = kinlog.synthesize(panda_urdf, query="fpk")
    assert len(full.outputs) > 1


def test_api_cache_second_call_does_not_synthesize(panda_urdf, monkeypatch):
    def refuse(*a, **k):
        raise AssertionError("kinlog.pipeline.synthesize called for a cached solver")
    # (synthesized here, not by the module fixture: the key hashes rules/, codegen/, translator/ ...,
    # which a concurrent edit of the checkout changes)
    panda_rnea = kinlog.synthesize(panda_urdf, query="rnea")
    mtime = panda_rnea.directory.stat().st_mtime_ns
    monkeypatch.setattr(pipeline, "synthesize", refuse)
    again = kinlog.synthesize(panda_urdf, query="rnea")
    assert again.directory == panda_rnea.directory
    assert again.directory.stat().st_mtime_ns == mtime
    q = np.linspace(-1, 1, 9)
    np.testing.assert_array_equal(again(q=q, qd=q, qdd=q)["tau"], panda_rnea(q=q, qd=q, qdd=q)["tau"])
    # a different query is a different key: it must synthesize (and here, refuses)
    with pytest.raises(AssertionError, match="cached solver"):
        kinlog.synthesize(panda_urdf, query="aba")


def test_api_cache_key_follows_content(tmp_path, panda_urdf, monkeypatch):
    """The cache is keyed by content, not path: a copy hits; an edited model misses."""
    copy = tmp_path / "panda.urdf"
    shutil.copy(panda_urdf, copy)
    first = kinlog.synthesize(copy, query="fpk")
    monkeypatch.setattr(pipeline, "synthesize", lambda *a, **k: (_ for _ in ()).throw(AssertionError("miss")))
    assert kinlog.synthesize(copy, query="fpk").directory == first.directory
    copy.write_text(copy.read_text().replace("<robot ", "<!-- edited -->\n<robot ", 1))
    with pytest.raises(AssertionError, match="miss"):
        kinlog.synthesize(copy, query="fpk")


def cli_error(*args):
    r = kl("--quiet", *args)
    assert r.returncode == 2 and r.stderr.startswith("kinlog: error: "), r.stderr
    return r.stderr[len("kinlog: error: "):].strip()


def test_api_errors_are_the_cli_messages(tmp_path):
    missing = tmp_path / "nope.jsonld"
    with pytest.raises(KinlogError) as e:
        kinlog.synthesize([missing], query="fpk")
    assert str(e.value) == f"{missing}: no such file"
    assert cli_error("synth", missing, "--query", "fpk", "--out", tmp_path / "o") == str(e.value)

    with pytest.raises(QueryError) as e:
        kinlog.synthesize(gen3_files(), query="rneaa")
    assert cli_error("synth", *gen3(), "--query", "rneaa", "--out", tmp_path / "o") == str(e.value)


def test_api_call_errors(panda_rnea):
    s = panda_rnea
    with pytest.raises(KinlogError, match="needs input qdd"):
        s(q=np.zeros(9), qd=np.zeros(9))
    with pytest.raises(KinlogError, match=r"qd has shape \(8,\), expected \(9,\) or \(N, 9\)"):
        s(q=np.zeros(9), qd=np.zeros(8), qdd=np.zeros(9))
    with pytest.raises(KinlogError, match="not 'tau'"):
        s(q=np.zeros(9), qd=np.zeros(9), qdd=np.zeros(9), tau=np.zeros(9))


def test_api_jsonld_models(tmp_path):
    s = kinlog.synthesize(gen3_files(), query=QUERIES / "fpk.jsonld")
    assert s.joints == GEN3_JOINTS
    out = s(q=np.zeros(7))
    assert out and all(isinstance(v, np.ndarray) for v in out.values())


def test_api_missing_query_file_message(tmp_path):
    q = tmp_path / "nope.jsonld"
    with pytest.raises(KinlogError) as e:
        kinlog.synthesize(gen3_files(), query=q)
    assert str(e.value) == cli_error("synth", *gen3(), "--query", q, "--out", tmp_path / "o")


def test_api_outputs_with_query_file_is_an_error():
    """outputs= belongs to named queries; with a query file it must not be silently ignored."""
    iri = "https://w3id.org/kinlog/robots/kinova/gen3/7dof/link3-root"
    with pytest.raises(KinlogError) as e:
        kinlog.synthesize(gen3_files(), query=QUERIES / "fpk.jsonld", outputs=[("pose", iri)])
    assert "kl:pose-of" in str(e.value)
    s = kinlog.synthesize(gen3_files(), query="fpk", outputs=[("pose", iri)])
    assert list(s.outputs) == ["pose_link3_root"]


def test_explain_help_examples_run():
    """The facts in `kinlog explain --help` are derived (the examples are copied from the epilog)."""
    epilog = kl("explain", "--help").stdout.split("examples:")[1]
    examples = re.findall(r"kinlog explain (.*?) \\\n\s+'([^']+)'", epilog)
    assert len(examples) == 2
    for args, fact in examples:
        models = sorted(str(p) for p in ROOT.glob(args.split()[0]))
        query = args.split("--query ")[1].split()[0]
        r = kl("--quiet", "explain", *models, "--query", query, fact)
        assert r.returncode == 0, r.stderr
        assert r.stdout.startswith(fact)


def test_cli_named_dynamics_query_gets_the_apis_gravity(tmp_path):
    """`kinlog synth --query rnea` gives the model's own base acceleration, as kinlog.synthesize does:
    the same IR as the hand-written query file that names it (models/queries/rnea.jsonld)."""
    named, written = tmp_path / "named", tmp_path / "written"
    r = kl("--quiet", "synth", *gen3(), "--query", "rnea", "--out", named, "--no-compile")
    assert r.returncode == 0, r.stderr
    r = kl("--quiet", "synth", *gen3(), "--query", ROOT / "models/queries/rnea.jsonld", "--out", written,
           "--no-compile")
    assert r.returncode == 0, r.stderr
    a, b = (json.loads((d / "ir.json").read_text()) for d in (named, written))
    base = [v for v in a["variables"].values() if v["role"] == "constant" and v["quantity"] == "acceleration"]
    assert base and any(abs(x) > 9 for v in base for x in v["init"]), base     # gravity compensation
    assert a["variables"] == b["variables"] and a["schedule"] == b["schedule"]
