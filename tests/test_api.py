"""The Python API as a robotics user meets it in the first hour: a real signature, docstring
and type hints at kinlog.synthesize, a repr and help() per solver, outputs in their natural shapes
(checked against Pinocchio), the model's joint limits and offsets, errors in the user's words (the
CLI's, exit 2) with the closest valid name, warnings once per model at the caller's line, and a
version. The C side keeps its flat layout (tests/test_sanitizers.py reads it)."""
import inspect
import json
import os
import pydoc
import re
import subprocess
import typing
import warnings
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import PY, ROOT, assert_close, pose44, rng
from kinlog import api
from kinlog.base.errors import KinlogError, KinlogWarning, ModelError, QueryError


pytestmark = pytest.mark.usefixtures("private_cache")

# A small arm whose URDF names every limit and has one non-physical inertia (l2: izz > ixx + iyy).
ARM = """<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0 0 0.1"/><mass value="1.2"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.1 0 0"/><mass value="0.8"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.05"/></inertial></link>
  <link name="l3"><inertial><origin xyz="0 0.05 0"/><mass value="0.5"/>
    <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.006"/></inertial></link>
  <link name="tool"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-2.5" upper="2.5" effort="40" velocity="1.5"/></joint>
  <joint name="elbow" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.2" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="2.1" effort="20" velocity="2.5"/></joint>
  <joint name="slide" type="prismatic"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.2 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.15" effort="100" velocity="0.3"/></joint>
  <joint name="tool_fix" type="fixed"><parent link="l3"/><child link="tool"/><origin xyz="0.05 0 0"/></joint>
</robot>
"""
JOINTS = ["shoulder", "elbow", "slide"]


@pytest.fixture(scope="module")
def arm(tmp_path_factory):
    p = tmp_path_factory.mktemp("arm") / "arm.urdf"
    p.write_text(ARM)
    return p


@pytest.fixture(scope="module")
def model(arm):
    return pin.buildModelFromUrdf(str(arm))


@pytest.fixture(scope="module")
def solvers(arm):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", KinlogWarning)       # l2's inertia (test_warnings_once_per_model)
        return {q: kinlog.synthesize(arm, query=q, **kw) for q, kw in [
            ("rnea", {}), ("crba", {}), ("com", {}), ("regressor", {}), ("rnea_derivatives", {}),
            ("fpk", {"outputs": [("pose", "tool"), ("pose", "l2")]}),
            ("jacobian", {"frames": ["tool", "l2"], "reference": "local_world_aligned"})]}


# ---------------------------------------------------------------- signatures, docs, types, version

def test_synthesize_has_a_real_signature_and_docstring():
    assert kinlog.synthesize is api.synthesize
    sig = inspect.signature(kinlog.synthesize)
    kinds = {p.kind for p in sig.parameters.values()}
    assert inspect.Parameter.VAR_POSITIONAL not in kinds and inspect.Parameter.VAR_KEYWORD not in kinds
    assert list(sig.parameters)[:2] == ["models", "query"] and sig.parameters["query"].default == "fpk"
    doc = inspect.getdoc(kinlog.synthesize)
    for name in sig.parameters:           # every parameter is documented
        assert re.search(rf"^{name} :", doc, re.M), name
    for section in ("Parameters", "Returns", "Raises"):
        assert section in doc
    assert "See kinlog.api" not in pydoc.render_doc(kinlog.synthesize)


def test_public_api_is_type_hinted():
    public = [api.synthesize, api.prepare, api.Solver.__init__, api.Solver.update, api.Solver.default_params,
              api.Solver.__repr__, api.call_doc]
    for f in public:
        hints = typing.get_type_hints(f, globalns=vars(api))
        params = [p for p in inspect.signature(f).parameters if p != "self"]
        assert "return" in hints, f.__qualname__
        assert all(p in hints for p in params), (f.__qualname__, set(params) - set(hints))
    assert typing.get_type_hints(api.JointLimits) == {k: typing.Optional[float] for k in api.JointLimits._fields}
    assert (ROOT / "kinlog" / "py.typed").exists()
    assert '"kinlog" = ["py.typed"]' in (ROOT / "pyproject.toml").read_text()     # packaged (PEP 561)


def test_import_kinlog_is_light():
    """`import kinlog` (and the CLI's import) loads no numpy, clingo or rdflib: they come with synthesis."""
    r = subprocess.run([PY, "-c", "import sys, kinlog, kinlog.cli; print(sorted(m for m in ('numpy', 'clingo', "
                        "'rdflib', 'jinja2', 'kinlog.api') if m in sys.modules))"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == "[]", r.stdout + r.stderr


def test_version_is_the_package_metadata():
    import tomllib
    want = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    assert kinlog.__version__ == want
    r = subprocess.run([PY, "-m", "kinlog", "--version"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == f"kinlog {want}", r.stdout + r.stderr


def test_repr_names_robot_query_sizes_inputs_and_outputs(solvers):
    r = repr(solvers["rnea"])
    assert r == "<Solver arm_rnea: RNEA of robot arm, nq=3 nv=3, inputs q(3) qd(3) qdd(3) -> outputs tau(3)>", r
    assert "mass_matrix(3,3)" in repr(solvers["crba"])
    assert re.search(r"com\(3\) jcom\(3,3\) mass\b", repr(solvers["com"])), repr(solvers["com"])


def _doc(s):
    return " ".join(api.call_doc(s).split())


def test_help_documents_the_call(solvers):
    s = solvers["jacobian"]
    rendered = pydoc.render_doc(s, renderer=pydoc.plaintext)
    assert "attrgetter" not in rendered and "class arm_jacobian(Solver)" in rendered
    assert api.call_doc(s).splitlines()[0] in rendered
    text = _doc(s)
    assert "arm_jacobian: Jacobian of robot arm" in text
    assert re.search(r"q\s+\(3,\)\s+rad \(revolute\) or m \(prismatic\)", text), text
    for name in s.outputs:                 # each output with its shape and frame
        assert re.search(rf"{name} \(6, 3\) 6 x nv row-major; rows \[linear \(m/s\); angular \(rad/s\)\][^;]*"
                         rf"[^<]*LOCAL_WORLD_ALIGNED[^<]*frame [^<]*<{re.escape(s.outputs[name]['of'])}>", text), text
    assert {o["of"] for o in s.outputs.values()} == {f"https://w3id.org/kinlog/robots/arm/link/{n}/root"
                                                     for n in ("tool", "l2")}
    for j, line in zip(JOINTS, ("q[0], qd[0]; limits lower -2.5, upper 2.5, velocity 1.5, effort 40",
                                "q[1], qd[1]; limits lower -1.2, upper 2.1, velocity 2.5, effort 20",
                                "q[2], qd[2]; limits lower 0, upper 0.15, velocity 0.3, effort 100")):
        assert f"{j}: {line}" in text
    sig = inspect.signature(s)
    assert list(sig.parameters) == ["q", "threads"] and sig.parameters["threads"].default is None
    text = _doc(solvers["com"])
    assert re.search(r"mass float kg", text) and re.search(r"jcom \(3, 3\) 3 x nv", text)
    assert re.search(r"pose_tool \(4, 4\) homogeneous transform \[R p; 0 0 0 1\]", _doc(solvers["fpk"]))


def test_help_of_the_call_is_the_same_fast_path(solvers):
    """help() documents the call, yet the call is still the compiled caller itself (no Python frame)."""
    s = solvers["rnea"]
    assert type(s) is not api.Solver and isinstance(s, api.Solver) and type(s).__name__ == "arm_rnea"
    assert type(s._call).__name__ == "Caller"
    assert type(s).__call__.__get__(s) is s._call
    assert kinlog.Solver(s.directory).__class__ is type(s)        # one class per solver


# ---------------------------------------------------------------- shaped outputs

def test_outputs_have_their_natural_shapes(solvers, model):
    """M (nv, nv), a frame Jacobian (6, nv), Jcom (3, nv), the regressor (nv, 10 nv), a pose (4, 4),
    the mass a float; a batch of N puts N in front; the compiled and the ctypes path agree."""
    nv = model.nv
    expect = {"crba": {"mass_matrix": (nv, nv)}, "com": {"com": (3,), "jcom": (3, nv), "mass": ()},
              "regressor": {"regressor": (nv, 10 * nv)}, "rnea": {"tau": (nv,)},
              "rnea_derivatives": {"tau": (nv,), "dtau_dq": (nv, nv), "dtau_dqd": (nv, nv)},
              "fpk": {"pose_tool": (4, 4), "pose_l2": (4, 4)},
              "jacobian": {n: (6, nv) for n in solvers["jacobian"].outputs}}
    for q, shapes in expect.items():
        s = solvers[q]
        assert {n: tuple(o["shape"]) for n, o in s.outputs.items()} == shapes, q
        ins = {n: rng(1).uniform(-1, 1, size) for n, size in s._sizes}
        batch = {n: rng(2).uniform(-1, 1, (5, size)) for n, size in s._sizes}
        for call in (s, s._ctypes_call):
            one, many = call(**ins), call(**batch)
            for name, shape in shapes.items():
                if shape == ():
                    assert type(one[name]) is float, (q, name)
                else:
                    assert isinstance(one[name], np.ndarray) and one[name].shape == shape, (q, name, one[name].shape)
                assert many[name].shape == (5, *shape), (q, name)
                row = call(**{n: v[3] for n, v in batch.items()})[name]
                np.testing.assert_array_equal(many[name][3], row)
        for name, o in s.outputs.items():       # interface.json carries what the rules derived (ir.json)
            if name not in ("q", "qd", "qdd", "tau"):
                v = s.ir["variables"][name]
                assert v.get("shape", [v["size"]]) == o["shape"], (q, name)


def test_shaped_outputs_match_pinocchio(solvers, model):
    data = model.createData()
    frame = {n: model.getFrameId(n) for n in ("tool", "l2")}
    for i in range(4):
        q = rng(10 + i).uniform(-1, 1, model.nv)
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        assert_close(solvers["crba"](q=q)["mass_matrix"], M, what="M(q)")
        pin.framesForwardKinematics(model, data, q)
        out = solvers["fpk"](q=q)
        for n, f in frame.items():
            assert_close(out[f"pose_{n}"], pose44(data.oMf[f]), rtol=0, atol=1e-12, what=f"pose {n}")
        jac = solvers["jacobian"](q=q)
        for name, o in solvers["jacobian"].outputs.items():
            link = o["of"].split("/link/")[1].split("/")[0]
            J = pin.computeFrameJacobian(model, data, q, frame[link], pin.LOCAL_WORLD_ALIGNED)
            assert_close(jac[name], J, rtol=1e-9, atol=1e-12, what=f"J {link}")
        com = solvers["com"](q=q)
        assert_close(com["com"], pin.centerOfMass(model, data, q), what="com")
        assert_close(com["jcom"], pin.jacobianCenterOfMass(model, data, q), rtol=1e-9, atol=1e-12, what="Jcom")
        assert abs(com["mass"] - data.mass[0]) <= 1e-12 * data.mass[0]
        qd, qdd = rng(20 + i).uniform(-1, 1, (2, model.nv))
        Y = pin.computeJointTorqueRegressor(model, data, q, qd, qdd)
        assert_close(solvers["regressor"](q=q, qd=qd, qdd=qdd)["regressor"], Y, rtol=1e-9, atol=1e-9, what="Y")
        pin.computeRNEADerivatives(model, data, q, qd, qdd)
        d = solvers["rnea_derivatives"](q=q, qd=qd, qdd=qdd)
        assert_close(d["dtau_dq"], data.dtau_dq, rtol=1e-9, atol=1e-9, what="dtau/dq")


def test_the_c_layout_stays_flat_row_major(solvers):
    """The header keeps each output a flat double array (row-major; a pose R then p)."""
    h = (solvers["crba"].directory / "arm_crba.h").read_text()
    assert "double mass_matrix[9]; /* M(q), nv x nv row-major" in h
    h = (solvers["fpk"].directory / "arm_fpk.h").read_text()
    assert re.search(r"double pose_tool\[12\]; /\* R \(3x3 row-major, unitless\) then p", h)


# ---------------------------------------------------------------- model facts

def test_limits_and_offsets_per_joint(solvers, arm):
    s = solvers["rnea"]
    assert s.joints == JOINTS
    assert s.limits == {"shoulder": (-2.5, 2.5, 1.5, 40.0), "elbow": (-1.2, 2.1, 2.5, 20.0),
                        "slide": (0.0, 0.15, 0.3, 100.0)}
    assert s.limits["elbow"].upper == 2.1 and s.limits["slide"].effort == 100.0
    assert s.idx_q == s.idx_v == {"shoulder": 0, "elbow": 1, "slide": 2}
    it = json.loads((s.directory / "interface.json").read_text())
    assert it["limits"]["elbow"] == {"lower": -1.2, "upper": 2.1, "velocity": 2.5, "effort": 20.0}
    assert [(x["joint"], x["idx_q"], x["nq"], x["idx_v"], x["nv"]) for x in it["layout"]] == [
        (j, i, 1, i, 1) for i, j in enumerate(JOINTS)]
    h = (s.directory / "arm_rnea.h").read_text()
    assert re.search(r"\[1\] elbow \(revolute; C identifier elbow\) <[^>]+>; limits q in \[-1\.2, 2\.1\], "
                     r"\|qd\| <= 2\.5, \|tau\| <= 20\.0", h), h


def test_offsets_with_a_floating_base_are_pinocchios(arm):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", KinlogWarning)
        s = kinlog.synthesize(arm, query="fpk", floating_base=True)
    m = pin.buildModelFromUrdf(str(arm), pin.JointModelFreeFlyer())
    for j in range(1, m.njoints):
        assert s.idx_q[m.names[j]] == m.idx_qs[j] and s.idx_v[m.names[j]] == m.idx_vs[j], m.names[j]
    assert s.limits["root_joint"] == (None, None, None, None)
    assert (s.nq, s.nv) == (m.nq, m.nv)


# ---------------------------------------------------------------- warnings

def test_warnings_once_per_model_at_the_callers_line(tmp_path):
    p = tmp_path / "arm.urdf"
    p.write_text(ARM)
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        line = inspect.currentframe().f_lineno + 1
        first = kinlog.synthesize(p, query="rnea")
        second = kinlog.synthesize(p, query="aba")
        third = kinlog.synthesize(p, query="rnea")           # from the cache
    ours = [w for w in seen if issubclass(w.category, KinlogWarning)]
    assert len(ours) == 1, [str(w.message) for w in ours]
    w = ours[0]
    assert w.filename == __file__ and w.lineno == line, (w.filename, w.lineno)
    assert str(w.message).startswith(f"{p}: link l2's <inertial>: non-physical inertia accepted"), str(w.message)
    assert all(s.warnings == [str(w.message)] for s in (first, second, third))


# ---------------------------------------------------------------- errors in the user's words

def _api_error(*args, **kw):
    with pytest.raises(KinlogError) as e:
        kinlog.synthesize(*args, **kw)
    return e.value


def _cli_error(*args, env=None):
    r = subprocess.run([PY, "-m", "kinlog", "--quiet", *map(str, args)], capture_output=True, text=True,
                       env=dict(os.environ, **(env or {})), timeout=600)
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    lines = [l for l in r.stderr.strip().splitlines() if not l.startswith("kinlog: warning: ")]   # the arm's l2
    assert len(lines) == 1 and lines[0].startswith("kinlog: error: "), r.stderr
    return lines[0][len("kinlog: error: "):]


def _plain(message):
    """Nothing of kinlog's insides: no cache or temporary path, no shape or vocabulary IRI, no query node."""
    cache = os.environ["KINLOG_CACHE"]
    for bad in (cache, "/tmp/", ".inputs.", "urn:kinlog:", "w3id.org/kinlog/vocab", "shacl", "[path", "…"):
        assert bad not in message, (bad, message)


CASES = {   # name: (API arguments, CLI arguments, words the message must hold)
    "policy value": ({"query": "aba", "policies": {"articulated_inertia": "cachd"}},
                     ["--query", "aba", "--policy", "articulated_inertia=cachd"],
                     ["policy articulated_inertia", "'cachd'", "did you mean 'cached'", "recomputed"]),
    "policy name": ({"query": "aba", "policies": {"articulated_inertai": "cached"}},
                    ["--query", "aba", "--policy", "articulated_inertai=cached"],
                    ["unknown policy 'articulated_inertai'", "did you mean 'articulated_inertia'"]),
    "gravity": ({"query": "rnea", "gravity": [0, -9.81]}, None, ["gravity=[0, -9.81]", "3 finite numbers"]),
    "frame": ({"query": "jacobian", "frames": ["tol"]}, ["--query", "jacobian", "--frame", "tol"],
              ["frame 'tol'", "did you mean 'tool'", "elbow", "l2"]),
    "query": ({"query": "rnae"}, ["--query", "rnae"], ["unknown query 'rnae'", "did you mean 'rnea'", "crba"]),
    "output frame": ({"query": "fpk", "outputs": [("pose", "tol")]}, None, ["frame 'tol'", "did you mean 'tool'"]),
    "output joint": ({"query": "rnea", "outputs": [("torque", "elbw")]}, None,
                     ["joint 'elbw'", "did you mean 'elbow'"]),
    "output kind": ({"query": "fpk", "outputs": [("poses", "tool")]}, None,
                    ["unknown output kind 'poses'", "did you mean 'pose'"]),
    "reference": ({"query": "jacobian", "reference": "wrld"}, None, ["unknown reference 'wrld'", "'world'"]),
    "root": ({"query": "fpk", "root": "lnk1"}, None, ["frame 'lnk1'", "did you mean 'l1'"]),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_errors_name_what_the_user_wrote(case, arm):
    kw, cli, words = CASES[case]
    inputs = Path(os.environ["KINLOG_CACHE"]) / "inputs"
    before = {p.name for p in inputs.glob("query-*")} if inputs.exists() else set()
    e = _api_error(arm, **kw)
    assert isinstance(e, QueryError), type(e)
    for w in words:
        assert w in str(e), (w, str(e))
    _plain(str(e))
    after = {p.name for p in inputs.glob("query-*")} if inputs.exists() else set()
    assert after == before, "a query file was written before the arguments were checked"
    if cli is not None:
        msg = _cli_error("synth", arm, *cli, "--out", Path(os.environ["KINLOG_CACHE"]).parent / "never")
        assert msg == str(e)


def test_a_model_error_names_the_description_and_its_element(arm, tmp_path):
    """A problem the rules find in an imported URDF names the URDF and its element as the URDF names it,
    not the JSON-LD in the cache and its IRIs (here: with the tool as the root, the URDF's gravity is
    seen by a link that does not move with the root)."""
    e = _api_error(arm, query="rnea", root="tool")
    assert isinstance(e, ModelError) and e.file == str(arm), (e.file, str(e))
    assert str(e) == (f"{arm}: the robot's mounting (its gravity): base acceleration is seen by link base, which "
                      "does not move with the root"), str(e)
    assert e.node_id.startswith("https://w3id.org/kinlog/robots/arm/mounting/")        # the IRI, for programs
    assert "https://" not in str(e)


def test_unwritable_out_is_one_line(arm):
    msg = _cli_error("synth", arm, "--query", "fpk", "--out", "/proc/kinlog_out")
    assert msg.startswith("--out /proc/kinlog_out: cannot write there") and ".inputs." not in msg, msg


@pytest.mark.parametrize("module, extra, suffix", [("xacro", "xacro", ".urdf.xacro"), ("mujoco", "mjcf", ".xml")])
def test_missing_optional_package_names_the_extra(module, extra, suffix, tmp_path):
    f = tmp_path / f"robot{suffix}"
    f.write_text("<robot name='r'/>" if module == "xacro" else "<mujoco/>")
    code = ("import sys; sys.modules[%r] = None\nfrom kinlog.cli import main\nsys.exit(main(sys.argv[1:]))" % module)
    r = subprocess.run([PY, "-c", code, "--quiet", "synth", str(f), "--query", "fpk", "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert r.stderr.strip() == (f"kinlog: error: {f}: reading a {'xacro' if module == 'xacro' else 'MJCF'} file needs "
                                f"the Python package {module}, which is not installed: pip install 'kinlog[{extra}]'")
    code = ("import sys; sys.modules[%r] = None\nimport kinlog\ntry:\n    kinlog.synthesize(sys.argv[1])\n"
            "except kinlog.api.KinlogError as e:\n    print(e)" % module)
    r = subprocess.run([PY, "-c", code, str(f)], capture_output=True, text=True, timeout=600)
    assert f"pip install 'kinlog[{extra}]'" in r.stdout, r.stdout + r.stderr


def test_no_c_compiler_is_one_line(arm, tmp_path):
    msg = _cli_error("synth", arm, "--query", "crba", "--out", tmp_path / "o", env={"CC": "no-such-cc"})
    assert msg == ("no C compiler: 'no-such-cc' is not on PATH; set CC to a C99 compiler, or install one "
                   "(Debian/Ubuntu: apt-get install gcc)")
    assert not (tmp_path / "o").exists()
