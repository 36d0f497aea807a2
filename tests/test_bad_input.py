"""A catalogue of bad inputs, each with the error it must produce.

Every case mutates a copy of the project's Gen3 model (models/kinova-gen3/*.jsonld + a query from
models/queries/) in tmp_path, then runs it
  * through the CLI: `python -m kinlog --quiet synth MODEL... --query Q --out DIR` must exit 2 with exactly
    one stderr line `kinlog: error: FILE: <@id>: problem` (no traceback), open no socket, and leave neither
    DIR nor a temporary sibling of it behind;
  * through the API: kinlog.synthesize raises a KinlogError subclass whose message is the CLI's line.
Each case asserts the message's content: the file (first part of the message), the @id where one exists
and keywords of the problem -- not just failure.
"""
import json
import os
import shutil
import socket
import subprocess
import textwrap
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import pytest

import kinlog
from conftest import DATA, GEN3, PY, QUERIES, ROOT, UPSTREAM_CONTEXTS, upstream_files
from kinlog import pipeline
from kinlog.base.errors import KinlogError, KinlogWarning, ModelError, QueryError

ROB = "https://w3id.org/kinlog/robots/kinova/gen3/7dof/"
QRY = "https://w3id.org/kinlog/queries/kinova-gen3/"
KC, DYN, GEO, MNT = "robot.kin-chain.jsonld", "robot.dyn.jsonld", "robot.geom.jsonld", "mounting-upright.geom.jsonld"

# A sitecustomize for the CLI subprocesses: any attempt to open a network connection is recorded and fails.
NO_NET = textwrap.dedent("""
    import os, socket
    def _refuse(*a, **k):
        with open(os.environ["KINLOG_TEST_NET_LOG"], "a") as f:
            f.write(repr(a) + "\\n")
        raise OSError("network access is forbidden in kinlog tests")
    socket.socket.connect = _refuse
    socket.socket.connect_ex = _refuse
    socket.create_connection = _refuse
    socket.getaddrinfo = _refuse
""")


pytestmark = pytest.mark.usefixtures("private_cache")


@pytest.fixture(scope="module")
def sitedir(tmp_path_factory):
    d = tmp_path_factory.mktemp("nonet")
    (d / "sitecustomize.py").write_text(NO_NET)
    return d


class Model:
    """A writable copy of the Gen3 model and its FPK and RNEA queries."""

    def __init__(self, d):
        self.dir = Path(d)
        self.dir.mkdir(parents=True, exist_ok=True)
        for f in sorted(GEN3.glob("*.jsonld")):
            shutil.copy(f, self.dir / f.name)
        self.qdir = self.dir / "queries"
        self.qdir.mkdir()
        for q in ("fpk", "rnea"):
            shutil.copy(QUERIES / f"{q}.jsonld", self.qdir / f"{q}.jsonld")

    def path(self, name):
        return self.qdir / name if (self.qdir / name).exists() else self.dir / name

    def load(self, name):
        return json.loads(self.path(name).read_text())

    def edit(self, name, fn):
        doc = self.load(name)
        fn(doc)
        self.path(name).write_text(json.dumps(doc, indent=1))

    def node(self, doc, compact_id):
        return next(n for n in doc["@graph"] if n["@id"] == compact_id)

    def update(self, name, compact_id, **props):
        self.edit(name, lambda doc: self.node(doc, compact_id).update(props))

    def drop_prop(self, name, compact_id, prop):
        self.edit(name, lambda doc: self.node(doc, compact_id).pop(prop))

    def drop_node(self, name, compact_id):
        self.edit(name, lambda doc: doc.update({"@graph": [n for n in doc["@graph"] if n["@id"] != compact_id]}))

    def add_node(self, name, node):
        self.edit(name, lambda doc: doc["@graph"].append(node))

    def replace_text(self, name, old, new):
        text = self.path(name).read_text()
        assert old in text, f"fixture out of date: {old!r} not in {name}"
        self.path(name).write_text(text.replace(old, new, 1))

    def models(self):
        return sorted(self.dir.glob("*.jsonld"))


@dataclass
class Expect:
    file: str = None          # base name of the file the message must start with (None: no file)
    node: str = None          # full IRI the message must name as <@id> (None: no @id exists)
    words: list = field(default_factory=list)   # lower-case keywords of the problem
    query: str = "fpk.jsonld"   # a query file in queries/, or a solver name
    no_validate: bool = False   # the rules' own check (CLI --no-validate; API pipeline.synthesize)
    env: dict = field(default_factory=dict)
    extra_models: list = field(default_factory=list)
    error: type = ModelError
    same_message: bool = True   # the API's message is the CLI's line
    api_kwargs: dict = field(default_factory=dict)
    cli_args: list = field(default_factory=list)   # extra `kinlog synth` options (the API's api_kwargs)


# -- the cases: each mutates the model and returns what the error must say ----------------------------------

def case_invalid_json(m):
    m.path(KC).write_text(m.path(KC).read_text()[:600])
    return Expect(KC, None, ["invalid json", "line"])


def case_not_utf8(m):
    m.path(DYN).write_bytes(m.path(DYN).read_bytes().replace(b"link0-rbi-com", b"link0-rbi-\xff-com", 1))
    return Expect(DYN, None, ["utf-8"])


def case_json_not_an_object(m):
    m.path(DYN).write_text(json.dumps("rob:link0-rbi-com"))   # PyLD would take a string for a URL to fetch
    return Expect(DYN, None, ["must be a json object or array"])


def case_deeply_nested_json(m):
    m.path(DYN).write_text("[" * 200000 + "]" * 200000)
    return Expect(DYN, None, ["nested too deeply"])


def case_unknown_term(m):
    m.update(KC, "rob:joint1", colour="red")   # not defined by kinlog's (strict) contexts
    return Expect(KC, ROB + "joint1", ["'colour'", "not defined"])


def case_misspelt_term(m):
    m.edit(KC, lambda doc: m.node(doc, "rob:joint3").update({"comon-axis": m.node(doc, "rob:joint3").pop("common-axis")}))
    return Expect(KC, ROB + "joint3", ["'comon-axis'", "not defined"])


def case_undefined_prefix(m):
    m.update(DYN, "rob:link2-rbi-com-coord", **{"dyn:mass": 3.0})   # "dyn" is no prefix of the contexts
    return Expect(DYN, ROB + "link2-rbi-com-coord", ["'dyn:mass'", "not defined"])


def case_remote_context_not_mapped(m):
    m.edit(GEO, lambda doc: doc.update({"@context": ["https://example.org/robots/context.jsonld"] + doc["@context"]}))
    return Expect(GEO, None, ["https://example.org/robots/context.jsonld", "not mapped", "never fetched"])


def case_missing_joint_axis(m):
    m.drop_prop(KC, "rob:joint1", "common-axis")
    return Expect(KC, ROB + "joint1", ["has no axis", "common-axis"])


def case_non_unit_axis(m):
    m.add_node(GEO, {"@id": "rob:joint1-axis-coord", "@type": ["DirectionCoordinate", "VectorXYZ"],
                     "of-vector": "rob:link0-joint1-vector-z", "as-seen-by": "rob:link0-joint1",
                     "x": 0.0, "y": 0.0, "z": 2.0})
    return Expect(GEO, ROB + "joint1-axis-coord", ["not a unit vector", "= 4"])


def case_negative_mass(m):
    m.update(DYN, "rob:link3-rbi-com-coord", mass=-2.0)
    # the inertia policy (translator/inertia.py): impossible, always an error
    return Expect(DYN, ROB + "link3-rbi-com-coord", ["impossible inertia", "mass -2", "negative"], query="rnea.jsonld")


def case_inertia_not_positive_definite(m):
    # moments satisfy the triangle inequality; the large product of inertia makes the tensor indefinite
    m.update(DYN, "rob:link5-rbi-com-coord", ixx=0.01, iyy=0.01, izz=0.01, ixy=0.05)
    # non-physical: accepted with a warning by default (tests/test_import_fidelity.py), refused when strict
    return Expect(DYN, ROB + "link5-rbi-com-coord", ["not positive semi-definite", "strict inertia", "principal moments"],
                  query="rnea.jsonld", cli_args=["--strict-inertia"], api_kwargs={"strict_inertia": True})


def _joint2_within_link1(m):
    """joint2 between two frames of link1, otherwise consistent (axis and offset relate its attachments)."""
    m.update(KC, "rob:joint2", **{"between-attachments": ["rob:link1-joint2", "rob:link1-root"]})
    m.update(KC, "rob:joint2-common-axis", lines=["rob:link1-joint2-vector-z", "rob:link1-root-vector-z"])
    m.update(KC, "rob:joint2-offset", of="rob:link1-root-origin")


def _joint3_names_missing_frame(m):
    m.update(KC, "rob:joint3", **{"between-attachments": ["rob:link2-joint3", "rob:link3-nonexistent"]})


def case_joint_names_missing_frame(m):
    _joint3_names_missing_frame(m)       # SHACL: the attachment is on no body (and is no geom:Frame)
    return Expect(KC, ROB + "joint3", ["attachment", ROB + "link3-nonexistent"])


def case_joint_names_missing_frame_rules(m):
    _joint3_names_missing_frame(m)
    return Expect(KC, ROB + "joint3", ["not a frame", ROB + "link3-nonexistent"], no_validate=True)


def case_joint_within_one_body(m):
    _joint2_within_link1(m)
    return Expect(KC, ROB + "joint2", ["same body", ROB + "link1"])


def case_joint_within_one_body_rules(m):
    _joint2_within_link1(m)
    return Expect(KC, ROB + "joint2", ["same body", ROB + "link1"], no_validate=True)


def case_disconnected_chain(m):
    m.drop_node(KC, "rob:joint4")
    m.edit(KC, lambda doc: m.node(doc, "rob:chain").update(
        joints=[j for j in m.node(doc, "rob:chain")["joints"] if j != "rob:joint4"]))
    return Expect(GEO, "link", ["not connected to the root", "disconnected"])


def case_query_with_two_roots(m):
    m.update("fpk.jsonld", "q:fpk", root=["rob:world-frame", "rob:link0-root"])
    return Expect("fpk.jsonld", QRY + "fpk", ["exactly one root frame"])


def case_model_with_two_roots(m):
    # no pose between the world and link0: a named query (no kl:root) finds two root frames. The API
    # words it "for gravity" (kinlog/api.py), the CLI "for the query": same facts, not the same text.
    m.drop_node(MNT, "rob:pose-coord-link0-root-wrt-world-frame")
    return Expect(None, None, ["cannot pick a root frame", "the model has 2", ROB + "link0-root", ROB + "world-frame"],
                  query="rnea", error=KinlogError, same_message=False, api_kwargs={"gravity": (0.0, 0.0, -9.81)})


def case_duplicate_id_conflicting_values(m):
    # the pose coordinate of the mounting, stated again in another file with a different x
    m.add_node(GEO, {"@id": "rob:pose-coord-link0-root-wrt-world-frame", "x": 0.5})
    return Expect(MNT, ROB + "pose-coord-link0-root-wrt-world-frame",
                  ["exactly one x", "conflicting values", "0.0 in mounting-upright.geom.jsonld",
                   "0.5 in robot.geom.jsonld"])


def case_nan(m):
    m.replace_text(MNT, '"x": 0.0', '"x": NaN')   # Python's json accepts NaN
    return Expect(MNT, ROB + "pose-coord-link0-root-wrt-world-frame", ["not a finite number", "#x"])


def case_infinite(m):
    m.replace_text(DYN, '"mass": 1.697', '"mass": 1e999')   # overflows to inf
    return Expect(DYN, ROB + "link0-rbi-com-coord", ["inf", "not a finite number", "#mass"])


def case_numeric_string(m):
    m.replace_text(MNT, '"x": 0.0', '"x": "zero"')
    return Expect(MNT, ROB + "pose-coord-link0-root-wrt-world-frame", ["'zero' is not a number"])


def case_boolean_number(m):
    m.replace_text(DYN, '"ixx": 0.004622', '"ixx": true')
    return Expect(DYN, ROB + "link0-rbi-com-coord", ["'true' is not a number", "#ixx"])


def case_pose_of_missing_frame(m):
    m.update("fpk.jsonld", "q:fpk", **{"pose-of": ["rob:no-such-frame"]})
    return Expect("fpk.jsonld", QRY + "fpk", ["pose-of", ROB + "no-such-frame"])


def case_pose_of_missing_frame_rules(m):
    m.update("fpk.jsonld", "q:fpk", **{"pose-of": ["rob:no-such-frame"]})
    return Expect("fpk.jsonld", ROB + "no-such-frame", ["pose of an entity the robot does not have"],
                  no_validate=True)


def case_unknown_solver_in_query(m):
    m.update("fpk.jsonld", "q:fpk", solver="FastKinematics")
    return Expect("fpk.jsonld", QRY + "fpk", ["solver"])


def case_unknown_query_name(m):
    return Expect(None, None, ["unknown query 'levitate'", "fpk"], query="levitate", error=QueryError)


def case_missing_model_file(m):
    return Expect("robot.missing.jsonld", None, ["no such file"], extra_models=["robot.missing.jsonld"],
                  error=KinlogError)


def case_file_over_size_limit(m):
    size = m.path(GEO).stat().st_size
    return Expect(GEO, None, [f"{size} bytes", "size limit of 10000"], env={"KINLOG_MAX_FILE_BYTES": "10000"})


def case_too_many_joints(m):
    return Expect(KC, ROB + "joint1", ["7 joints", "limit of 5"], env={"KINLOG_MAX_JOINTS": "5"})


CASES = {name[len("case_"):]: fn for name, fn in sorted(globals().items()) if name.startswith("case_")}

# Known problems outside this file's remit (reported, not fixed here): strict, so a fix shows up as XPASS.
KNOWN = {}   # cases with a known wrong message, kept as strict xfails so that a fix is noticed
PARAMS = [pytest.param(n, marks=pytest.mark.xfail(strict=True, reason=KNOWN[n])) if n in KNOWN else n
          for n in sorted(CASES)]


# -- running a case ---------------------------------------------------------------------------------------

def check_message(msg, exp, base):
    """The message names the file first, then <@id>, then the problem."""
    assert "Traceback" not in msg and "\n" not in msg, msg
    if exp.file is not None:
        first = msg.split(": ", 1)[0]
        assert Path(first).name == exp.file, f"message must start with the file {exp.file}: {msg}"
        assert Path(first).is_absolute() and Path(first).parent.resolve() in (base, base / "queries"), msg
    if exp.node is not None:
        if exp.node.startswith("http"):
            assert f"<{exp.node}>" in msg, f"message must name <{exp.node}>: {msg}"
        else:
            assert f"<{ROB}" in msg and exp.node in msg.split("<", 1)[1].split(">")[0], msg
    for w in exp.words:
        assert w.lower() in msg.lower(), f"message must say {w!r}: {msg}"


def _inputs(m, exp):
    models = m.models() + [m.dir / x for x in exp.extra_models]
    q = m.qdir / exp.query if exp.query.endswith(".jsonld") else exp.query
    return models, q


def start_cli(m, exp, sitedir, argv=None):
    out = m.dir.parent / "out"
    if argv is None:
        models, q = _inputs(m, exp)
        argv = ["synth", *map(str, models), "--query", str(q), "--out", str(out)] + \
            (["--no-validate"] if exp.no_validate else []) + list(exp.cli_args)
    env = {**os.environ, **exp.env, "PYTHONPATH": str(sitedir), "KINLOG_TEST_NET_LOG": str(m.dir.parent / "net.log")}
    p = subprocess.Popen([PY, "-m", "kinlog", "--quiet", *argv], cwd=ROOT, env=env, text=True,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    return p, out


def finish_cli(p, out, m):
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == 2, f"exit {p.returncode}\n{stdout}\n{stderr}"
    assert "Traceback" not in stderr, stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, f"stderr must be one line:\n{stderr}"
    assert lines[0].startswith("kinlog: error: "), lines[0]
    assert not out.exists(), "a failed run must not create its output directory"
    leftovers = [x.name for x in out.parent.iterdir() if x.name.startswith(f".{out.name}")]
    assert not leftovers, f"temporary outputs left behind: {leftovers}"
    net = m.dir.parent / "net.log"
    assert not net.exists(), f"the CLI tried to open a connection: {net.read_text()}"
    return lines[0][len("kinlog: error: "):]


@pytest.fixture
def no_network(monkeypatch):
    """Fail (and record) any connection attempt made in this process."""
    calls = []

    def refuse(*a, **k):
        calls.append(a)
        raise OSError("network access is forbidden in kinlog tests")
    for name in ("connect", "connect_ex"):
        monkeypatch.setattr(socket.socket, name, refuse)
    monkeypatch.setattr(socket, "create_connection", refuse)
    monkeypatch.setattr(socket, "getaddrinfo", refuse)
    return calls


def api_error(m, exp):
    models, q = _inputs(m, exp)
    if exp.no_validate:   # the API always validates; the pipeline can skip SHACL like --no-validate
        with pytest.raises(KinlogError) as ei:
            pipeline.synthesize(models, q, validate_models=False)
    else:
        with pytest.raises(KinlogError) as ei:
            kinlog.synthesize(models, query=str(q), **exp.api_kwargs)
    return ei.value


@pytest.mark.parametrize("name", PARAMS)
def test_bad_input(name, tmp_path, sitedir, monkeypatch, no_network):
    m = Model(tmp_path / "model")
    exp = CASES[name](m)
    p, out = start_cli(m, exp, sitedir)          # the CLI runs while the API does the same in-process
    for k, v in exp.env.items():
        monkeypatch.setenv(k, v)
    err = api_error(m, exp)
    cli_msg = finish_cli(p, out, m)
    check_message(cli_msg, exp, m.dir)
    assert isinstance(err, exp.error), f"{type(err).__name__}: {err}"
    if exp.same_message:
        assert str(err) == cli_msg, "the API and the CLI must give the same message"
    else:
        check_message(str(err), exp, m.dir)
    assert not no_network, f"the API tried to open a connection: {no_network}"
    if isinstance(err, ModelError) and exp.node and exp.node.startswith("http") and exp.node in str(err).split(">")[0]:
        assert err.node_id == exp.node


def test_every_case_is_caught_by_its_own_check(tmp_path):
    """The unmutated copy synthesizes (so each case fails because of its mutation, not the fixture)."""
    m = Model(tmp_path / "model")
    for q in ("fpk", "rnea"):
        syn = pipeline.synthesize(m.models(), m.qdir / f"{q}.jsonld")
        assert syn.ir["joints"], q


# -- URDF ------------------------------------------------------------------------------------------------

URDF_BASE = "https://w3id.org/kinlog/robots/GEN3_URDF/"


def _urdf(tmp_path, old, new):
    text = (DATA / "gen3.urdf").read_text()
    assert old in text, f"fixture out of date: {old!r}"
    p = tmp_path / "x.urdf"
    p.write_text(text.replace(old, new, 1))
    return p


def _robot_name():
    import xml.etree.ElementTree as ET
    return ET.parse(DATA / "gen3.urdf").getroot().get("name")


def _first_joint():
    import xml.etree.ElementTree as ET
    j = ET.parse(DATA / "gen3.urdf").getroot().find("joint")
    return j.get("name"), j.find("parent").get("link")


URDF_CASES = {
    "missing_parent_link": (lambda j, p: (f'<parent link="{p}"', '<parent link="ghost"'),
                            ["parent link 'ghost' is not defined"]),
    "nan_origin": (lambda j, p: (f'<parent link="{p}"/>', f'<parent link="{p}"/><origin xyz="nan 0 0" rpy="0 0 0"/>'),
                   ["not a finite number"]),
    "unknown_joint_type": (lambda j, p: (f'<joint name="{j}" type="', f'<joint name="{j}" type="ball" x="'),
                           ["unknown joint type 'ball'"]),
}


@pytest.mark.parametrize("case", sorted(URDF_CASES))
def test_bad_urdf(case, tmp_path, sitedir, no_network):
    from urllib.parse import quote
    jname, parent = _first_joint()
    edit, words = URDF_CASES[case]
    urdf = _urdf(tmp_path, *edit(jname, parent))
    out = tmp_path / "imported"
    m = Model.__new__(Model)
    m.dir = tmp_path / "m"
    m.dir.mkdir()
    p, _ = start_cli(m, Expect(), sitedir, ["import-urdf", str(urdf), "--out", str(out)])
    with pytest.raises(ModelError) as ei:
        kinlog.synthesize(str(urdf), query="fpk")
    stdout, stderr = p.communicate(timeout=60)
    assert p.returncode == 2 and "Traceback" not in stderr, stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("kinlog: error: "), stderr
    msg = lines[0][len("kinlog: error: "):]
    assert not out.exists() and not [x for x in tmp_path.iterdir() if x.name.startswith(".imported")]
    joint_iri = f"https://w3id.org/kinlog/robots/{quote(_robot_name(), safe='-._~')}/joint/{quote(jname, safe='-._~')}"
    assert msg.startswith(f"{urdf}: joint '{jname}'"), msg      # the URDF's name, not the IRI kinlog gives it
    for w in words:
        assert w in msg, msg
    assert str(ei.value) == msg and ei.value.node_id == joint_iri
    assert not no_network


# -- undefined terms outside kinlog's own contexts are a warning -------------------------------------------

def test_undefined_term_in_foreign_context_is_a_warning(tmp_path):
    """A document that uses a context kinlog does not own (here the project's geometry context served under
    another URL) keeps JSON-LD's behaviour: the undefined term is ignored, with one warning naming it."""
    m = Model(tmp_path / "model")
    ctx = tmp_path / "ctx"
    shutil.copytree(ROOT / "metamodels", ctx)
    m.edit(MNT, lambda doc: doc.update({"@context": ["https://example.org/ctx/geometry.jsonld"] + doc["@context"][1:]}))
    m.update(MNT, "rob:world-frame", polarity=1)
    with pytest.warns(KinlogWarning) as rec:
        syn = pipeline.synthesize(m.models(), m.qdir / "fpk.jsonld", context_map={"https://example.org/ctx/": ctx})
    assert syn.ir["joints"]
    msgs = [str(w.message) for w in rec if issubclass(w.category, KinlogWarning)]
    assert len(msgs) == 1 and msgs[0].startswith(str(m.path(MNT))) and "polarity" in msgs[0], msgs


def test_upstream_models_still_load():
    """Upstream comp-rob2b models carry terms their contexts do not define ("polarity", "of" on inertias):
    they load with warnings, not errors."""
    from kinlog.translator.load import load_models
    files = upstream_files()
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        loaded = load_models(files + [DATA / "upstream-gen3-fpk.jsonld"], UPSTREAM_CONTEXTS)
    assert len(loaded.graph) > 500
    assert any("polarity" in str(w.message) for w in rec if issubclass(w.category, KinlogWarning))


def test_cli_named_query_on_jsonld_model(tmp_path):
    """`--query fpk` (a name, not a file) on a JSON-LD model: the root frame comes from the model."""
    out = tmp_path / "out"
    r = subprocess.run([PY, "-m", "kinlog", "--quiet", "synth", *map(str, sorted(GEN3.glob("*.jsonld"))),
                        "--query", "fpk", "--out", str(out), "--no-compile"],
                       cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    ir = json.loads((out / "ir.json").read_text())
    assert ir["function"].endswith("_fpk") and len(ir["joints"]) == 7


def test_api_named_query_on_jsonld_model():
    """kinlog.synthesize(models, query="fpk") on JSON-LD: the API finds the root frame by rule."""
    solver = kinlog.synthesize(sorted(GEN3.glob("*.jsonld")), query="fpk")
    assert len(solver.joints) == 7 and any(k.startswith("pose_") for k in solver.outputs)


def test_api_named_query_uses_the_context_map():
    solver = kinlog.synthesize(upstream_files(), query="fpk", context_map=UPSTREAM_CONTEXTS)
    assert len(solver.joints) == 7
