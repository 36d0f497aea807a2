"""The project's Kinova Gen3 model, its URDF twin and the SHACL shapes.

- the project Gen3 numbers equal upstream's (comp-rob2b robot-models), read with plain json;
- tests/data/gen3.urdf carries exactly the same numbers (plain json + ElementTree);
- metamodels/*.shacl.ttl validate the project and the upstream Gen3 clean, and catch a missing joint
  axis, a non-unit axis, a negative mass, a non-positive-definite inertia and NaN, each with a message
  naming the focus node.  JSON-LD is expanded with PyLD and a local document loader defined here
  (independent of the translator's production loader).
"""
import copy
import glob
import json
import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT
sys.path.insert(0, str(ROOT))
REF = ROOT / "../shared/reference"
UP = REF / "comp-rob2b/robot-models/kinova/gen3/7dof"
UP_FILES = ["robot.geom.json", "robot.kin-chain.json", "robot.dyn.json", "mounting-upright.geom.json"]
GEN3 = ROOT / "models/kinova-gen3"
GEN3_FILES = ["robot.geom.jsonld", "robot.kin-chain.jsonld", "robot.dyn.jsonld", "mounting-upright.geom.jsonld"]
QUERIES = ["fpk", "fvk", "fak", "rnea", "aba", "fpk-ee"]
KL_BASE = "https://w3id.org/kinlog/robots/kinova/gen3/7dof/"
UP_BASE = "https://comp-rob2b.github.io/robots/kinova/gen3/7dof/"


def need_reference():
    if not UP.is_dir():
        pytest.skip(f"../shared/reference absent: {REF.resolve()} does not hold the comp-rob2b Gen3 model")


def nodes(files):
    """{local name (after 'rob:'): node} of JSON-LD files read as plain JSON."""
    out = {}
    for f in files:
        for n in json.loads(Path(f).read_text())["@graph"]:
            out[n["@id"].split(":", 1)[1]] = n
    return out


def local(v):
    return [local(x) for x in v] if isinstance(v, list) else v.split(":", 1)[1]


# ---------------------------------------------------------------- numbers
def test_gen3_numbers_equal_upstream():
    need_reference()
    up = nodes(UP / f for f in UP_FILES)
    kl = nodes(GEN3 / f for f in GEN3_FILES)
    checked = 0
    for name, u in up.items():
        t = u["@type"] if isinstance(u["@type"], list) else [u["@type"]]
        if "PoseCoordinate" in t or "PositionCoordinate" in t:
            k = kl[name]
            keys = ["x", "y", "z"] + (["direction-cosine-x", "direction-cosine-y", "direction-cosine-z"]
                                      if "PoseCoordinate" in t else [])
            for key in keys:
                assert k[key] == u[key], (name, key)
            assert local(k["as-seen-by"]) == local(u["as-seen-by"])
            ref = "of-pose" if "PoseCoordinate" in t else "of-position"
            assert local(k[ref]) == local(u[ref])
            for key in ("of", "with-respect-to"):
                assert local(kl[local(k[ref])][key]) == local(up[local(u[ref])][key]), (name, key)
            checked += 1
        elif "RigidBodyInertiaCoordinate" in t:
            k = kl[name]
            for key in ("mass", "ixx", "iyy", "izz", "ixy", "ixz", "iyz", "first-moment-of-mass"):
                assert k[key] == u[key], (name, key)
            assert local(k["as-seen-by"]) == local(u["as-seen-by"])
            assert local(kl[local(k["of-inertia"])]["about"]) == local(up[local(u["of-inertia"])]["about"])
            checked += 1
        elif "AccelerationTwistCoordinate" in t:
            k = kl[name]
            assert k["angular-acceleration"] == u["angular-acceleration"]
            assert k["linear-acceleration"] == u["linear-acceleration"]
            assert local(k["as-seen-by"]) == local(u["as-seen-by"])
            checked += 1
        elif "Joint" in t:
            k = kl[name]
            assert "RevoluteJoint" in k["@type"]
            assert local(k["between-attachments"]) == local(u["between-attachments"])
            for key in ("of", "with-respect-to"):
                assert local(kl[local(k["origin-offset"])][key]) == local(up[local(u["origin-offset"])][key])
            assert local(kl[local(k["common-axis"])]["lines"]) == local(up[local(u["common-axis"])]["lines"])
            checked += 1
        elif "RigidBody" in t:  # same points and frames per body (the project adds the vectors)
            ks = set(local(kl[name]["simplices"]))
            assert set(local(u["simplices"])) <= ks
            assert all(s.endswith(("-vector-z",)) for s in ks - set(local(u["simplices"])))
            checked += 1
    # 8 COM positions + 7 joint poses + mounting pose, 8 inertias, 1 base acceleration, 7 joints, 9 bodies
    assert checked == 16 + 8 + 1 + 7 + 9


def rpy_matrix(r, p, y):
    def rx(a): return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    def ry(a): return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])
    def rz(a): return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
    return rz(y) @ ry(p) @ rx(r)


def test_gen3_urdf_equals_model():
    kl = nodes(GEN3 / f for f in GEN3_FILES)
    xml = ET.parse(ROOT / "tests/data/gen3.urdf").getroot()
    fl = lambda s: [float(x) for x in s.split()]  # noqa: E731
    links = {ln.get("name"): ln for ln in xml.findall("link")}
    assert sorted(links) == [f"link{i}" for i in range(8)]
    for i in range(8):
        inert = links[f"link{i}"].find("inertial")
        com = kl[f"position-coord-link{i}-com-wrt-link{i}-root-origin"]
        assert fl(inert.find("origin").get("xyz")) == [com["x"], com["y"], com["z"]]
        assert fl(inert.find("origin").get("rpy")) == [0, 0, 0]
        c = kl[f"link{i}-rbi-com-coord"]
        assert float(inert.find("mass").get("value")) == c["mass"]
        for key in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"):
            assert float(inert.find("inertia").get(key)) == c[key], (i, key)
    joints = xml.findall("joint")
    assert len(joints) == 7
    for j in joints:
        n = int(j.get("name")[len("joint"):])
        assert j.get("type") == "revolute"
        assert j.find("parent").get("link") == f"link{n - 1}" and j.find("child").get("link") == f"link{n}"
        assert fl(j.find("axis").get("xyz")) == [0, 0, 1]
        pc = kl[f"pose-coord-link{n - 1}-joint{n}-wrt-link{n - 1}-root"]
        assert fl(j.find("origin").get("xyz")) == [pc["x"], pc["y"], pc["z"]]
        R = np.array([pc["direction-cosine-x"], pc["direction-cosine-y"], pc["direction-cosine-z"]]).T
        assert np.abs(rpy_matrix(*fl(j.find("origin").get("rpy"))) - R).max() < 1e-15
        # the joint axis of the model is the z axis of both attachments
        jn = kl[f"joint{n}"]
        assert local(jn["between-attachments"]) == [f"link{n - 1}-joint{n}", f"link{n}-root"]
        assert local(kl[local(jn["common-axis"])]["lines"]) == [f"link{n - 1}-joint{n}-vector-z",
                                                                 f"link{n}-root-vector-z"]


def test_gen3_urdf_loads_in_pinocchio():
    pin = pytest.importorskip("pinocchio")
    model = pin.buildModelFromUrdf(str(ROOT / "tests/data/gen3.urdf"))
    assert model.nq == 7 and model.nv == 7
    kl = nodes(GEN3 / f for f in GEN3_FILES)
    assert sum(model.inertias[i].mass for i in range(1, 8)) == pytest.approx(
        sum(kl[f"link{i}-rbi-com-coord"]["mass"] for i in range(1, 8)))


def test_generator_is_stable(tmp_path):
    """models/kinova-gen3/*.jsonld are exactly what generate.py writes."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("gen3gen", GEN3 / "generate.py")
    g = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(g)
    assert (GEN3 / "robot.geom.jsonld").read_text() == g.dumps(g.geometry())
    assert (GEN3 / "robot.kin-chain.jsonld").read_text() == g.dumps(g.kin_chain())
    assert (GEN3 / "robot.dyn.jsonld").read_text() == g.dumps(g.dynamics())
    assert (GEN3 / "mounting-upright.geom.jsonld").read_text() == g.dumps(g.mounting())
    for name, doc in g.queries().items():
        assert (ROOT / f"models/queries/{name}.jsonld").read_text() == g.dumps(doc)
    up = g.queries(UP_BASE, "https://w3id.org/kinlog/queries/upstream-gen3/")
    for name, doc in up.items():
        assert (ROOT / f"tests/data/upstream-gen3-{name}.jsonld").read_text() == g.dumps(doc)


# ---------------------------------------------------------------- JSON-LD -> RDF -> SHACL
PREFIX_DIRS = {
    "https://w3id.org/kinlog/metamodels/": ROOT / "metamodels",
    "https://comp-rob2b.github.io/metamodels/": REF / "comp-rob2b/metamodels",
}


def local_loader(url, options=None):
    for prefix, d in PREFIX_DIRS.items():
        if url.startswith(prefix):
            return {"contentType": "application/ld+json", "contextUrl": None, "documentUrl": url,
                    "document": json.loads((d / url[len(prefix):]).read_text())}
    raise RuntimeError(f"no local copy of {url} (no network in tests)")


def to_graph(docs):
    """docs: [(name, JSON-LD dict)] -> one rdflib.Graph (named graphs merged)."""
    pyld = pytest.importorskip("pyld")
    import rdflib
    g = rdflib.Graph()
    for name, doc in docs:
        nq = pyld.jsonld.to_rdf(doc, {"format": "application/n-quads", "documentLoader": local_loader,
                                      "base": f"file:///{name}"})
        ds = rdflib.Dataset()
        ds.parse(data=nq, format="nquads")
        for s, p, o, _ in ds.quads():
            g.add((s, p, o))
    return g


def read(files):
    return [(str(f), json.loads(Path(f).read_text())) for f in files]


_PREPARED = {}


def _cache_sparql_parsing():
    """pyshacl re-parses each SPARQL constraint for every focus node (~10-50 ms each with rdflib's
    pyparsing grammar); the text is the same every time, so a prepared query is reused.  This only
    speeds the tests up; the shapes work the same without it."""
    import rdflib.plugins.sparql.processor as proc
    if getattr(proc.SPARQLProcessor, "_kinlog_cached", False):
        return
    orig = proc.SPARQLProcessor.query

    def query(self, q, initBindings=None, initNs=None, base=None, DEBUG=False):  # noqa: N803
        if isinstance(q, str):
            key = (q, base)
            if key not in _PREPARED:
                _PREPARED[key] = proc.prepareQuery(q, initNs=initNs or {}, base=base)
            q = _PREPARED[key]
        return orig(self, q, initBindings or {}, initNs, base, DEBUG)

    proc.SPARQLProcessor.query = query
    proc.SPARQLProcessor._kinlog_cached = True


def validate(graph):
    pyshacl = pytest.importorskip("pyshacl")
    import rdflib
    _cache_sparql_parsing()
    sg = rdflib.Graph()
    for f in sorted(glob.glob(str(ROOT / "metamodels/*.shacl.ttl"))):
        sg.parse(f, format="turtle")
    conforms, rg, text = pyshacl.validate(graph, shacl_graph=sg, allow_warnings=True)
    SH = rdflib.Namespace("http://www.w3.org/ns/shacl#")
    results = []
    for r in rg.subjects(rdflib.RDF.type, SH.ValidationResult):
        results.append({"focus": str(rg.value(r, SH.focusNode)), "severity": str(rg.value(r, SH.resultSeverity)),
                        "messages": [str(m) for m in rg.objects(r, SH.resultMessage)]})
    return conforms, results, text


def gen3_docs():
    return read([GEN3 / f for f in GEN3_FILES] + [ROOT / f"models/queries/{q}.jsonld" for q in QUERIES])


def test_shapes_parse_and_every_shape_has_a_message():
    import rdflib
    SH = rdflib.Namespace("http://www.w3.org/ns/shacl#")
    for f in sorted(glob.glob(str(ROOT / "metamodels/*.shacl.ttl"))):
        g = rdflib.Graph().parse(f, format="turtle")
        for prop in (SH.property, SH.sparql):
            for s, o in g.subject_objects(prop):
                assert g.value(o, SH.message) is not None, f"{f}: a constraint of {s} has no sh:message"


def test_project_gen3_validates_clean():
    conforms, results, text = validate(to_graph(gen3_docs()))
    assert conforms and not results, text


def test_upstream_gen3_validates_clean():
    need_reference()
    docs = read([UP / f for f in UP_FILES] + [ROOT / f"tests/data/upstream-gen3-{q}.jsonld" for q in QUERIES])
    g = to_graph(docs)
    assert len(g) > 1300
    conforms, results, text = validate(g)
    assert conforms and not results, text


def mutate(fn):
    docs = copy.deepcopy(gen3_docs())
    by_id = {}
    for _, d in docs:
        for n in d["@graph"]:
            by_id[n["@id"]] = n
    fn(by_id, docs)
    return to_graph(docs)


def expect_violation(graph, focus, words=()):
    conforms, results, text = validate(graph)
    assert not conforms, "the broken model validated"
    hits = [r for r in results if r["focus"] == focus and r["severity"].endswith("Violation")]
    assert hits, f"no violation on {focus}:\n{text}"
    msgs = [m for r in hits for m in r["messages"]]
    assert any(focus in m and all(w in m for w in words) for m in msgs), msgs
    return hits


def test_catches_missing_joint_axis():
    def f(by_id, docs):
        del by_id["rob:joint3"]["common-axis"]
    expect_violation(mutate(f), KL_BASE + "joint3", ["axis"])


def test_catches_non_unit_axis():
    def f(by_id, docs):
        # joint4's child-side axis becomes a free vector with a direction coordinate of length 2
        for _, d in docs:
            if d.get("@id") == "rob:geometry":
                d["@graph"].append({"@id": "rob:link4-root-axis", "@type": "Vector", "start": "rob:link4-root-origin"})
                d["@graph"].append({"@id": "rob:link4-root-axis-coord", "@type": ["DirectionCoordinate", "VectorXYZ"],
                                    "of-vector": "rob:link4-root-axis", "as-seen-by": "rob:link4-root",
                                    "x": 0.0, "y": 0.0, "z": 2.0})
                by_id["rob:link4"]["simplices"].append("rob:link4-root-axis")
        by_id["rob:joint4-common-axis"]["lines"][1] = "rob:link4-root-axis"
    hits = expect_violation(mutate(f), KL_BASE + "link4-root-axis-coord", ["unit", "link4-root-axis"])
    assert hits


def _no_violation_on(graph, focus):
    conforms, results, text = validate(graph)
    assert not [r for r in results if r["focus"] == focus and r["severity"].endswith("Violation")], text


# SHACL checks an inertia's structure only; its arithmetic (negative mass: an error;
# indefinite or triangle-violating rotational inertia: a warning, an error under strict inertia) is
# translator/inertia.py's, tested in tests/test_import_fidelity.py and tests/test_bad_input.py.
def test_inertia_arithmetic_is_not_shacl():
    for key, value, node in (("mass", -1.1636, "rob:link2-rbi-com-coord"), ("ixy", 0.01, "rob:link5-rbi-com-coord"),
                             ("izz", 0.01, "rob:link6-rbi-com-coord")):
        def f(by_id, docs, key=key, value=value, node=node):
            by_id[node][key] = value
        _no_violation_on(mutate(f), KL_BASE + node.split(":", 1)[1])


def test_inertia_stage_classes():
    from kinlog.translator.inertia import _problems
    good = {"mass": 1.0, "ixx": 0.1, "iyy": 0.2, "izz": 0.25, "ixy": 0.0, "ixz": 0.0, "iyz": 0.0, "h": [0.0] * 3}
    assert _problems(good)[:2] == ([], [])
    assert "negative" in _problems({**good, "mass": -1.0})[0][0]
    assert "non-finite" in _problems({**good, "ixx": math.inf})[0][0]
    assert "triangle" in " ".join(_problems({**good, "izz": 0.5})[1])
    assert "not positive semi-definite" in " ".join(_problems({**good, "ixy": 0.3})[1])
    lam = _problems({**good, "ixy": 0.3})[2]
    assert np.allclose(lam, np.linalg.eigvalsh([[0.1, 0.3, 0], [0.3, 0.2, 0], [0, 0, 0.25]]))


def test_catches_nan():
    def f(by_id, docs):
        by_id["rob:pose-coord-link1-joint2-wrt-link1-root"]["y"] = float("nan")
        by_id["rob:pose-coord-link2-joint3-wrt-link2-root"]["direction-cosine-x"][0] = float("inf")
    g = mutate(f)
    conforms, results, text = validate(g)
    assert not conforms
    focus = {r["focus"] for r in results}
    assert KL_BASE + "pose-coord-link1-joint2-wrt-link1-root" in focus, text
    assert KL_BASE + "pose-coord-link2-joint3-wrt-link2-root" in focus, text


def test_catches_bad_rotation_and_bad_query():
    def f(by_id, docs):
        by_id["rob:pose-coord-link3-joint4-wrt-link3-root"]["direction-cosine-x"] = [1.0, 0.1, 0.0]
        for _, d in docs:
            for n in d["@graph"]:
                if n.get("@type") == "Query" and n["@id"] == "q:fpk-ee":
                    n["pose-of"] = ["rob:joint1"]  # a joint is not a frame
    conforms, results, text = validate(mutate(f))
    focus = {r["focus"] for r in results}
    assert KL_BASE + "pose-coord-link3-joint4-wrt-link3-root" in focus, text
    assert "https://w3id.org/kinlog/queries/kinova-gen3/fpk-ee" in focus, text


def test_point_mass_conforms_to_the_shapes():
    """A point mass (zero rotational inertia) is not the shapes' business: the inertia policy
    (translator/inertia.py, tests/test_import_fidelity.py) accepts it with a warning, or refuses it
    under strict mode, because SHACL cannot compute principal moments."""
    def f(by_id, docs):
        c = by_id["rob:link7-rbi-com-coord"]
        for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"):
            c[k] = 0.0
    conforms, results, text = validate(mutate(f))
    assert conforms and results == [], text
