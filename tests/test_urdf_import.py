"""translator/urdf.py: URDF -> kinlog JSON-LD.

The geometry of the output is checked by an independent reading of the produced JSON (plain json +
numpy, no translator, no JSON-LD processor): chaining the static poses and the joint motions about
the declared axes must reproduce Pinocchio's frame placements at random q.
"""
import json
import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from kinlog.translator.urdf import UrdfError, import_urdf  # noqa: E402

try:
    from kinlog.base.errors import ModelError
except Exception:  # pragma: no cover
    ModelError = UrdfError

ERD = ROOT / ".venv/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots"
URDFS = {
    "ur5": ERD / "ur_description/urdf/ur5_robot.urdf",
    "panda": ERD / "panda_description/urdf/panda.urdf",
    "kinova": ERD / "kinova_description/robots/kinova.urdf",
    "solo12": ERD / "solo_description/robots/solo12.urdf",
    "talos": ERD / "talos_data/robots/talos_full_v2.urdf",
    "gen3": ROOT / "tests/data/gen3.urdf",
}
# (links, movable joints, fixed joints) of each URDF, counted by hand from the files
COUNTS = {
    "ur5": (11, 6, 4),
    "panda": (13, 9, 3),
    "kinova": (13, 6, 6),
    "solo12": (17, 12, 4),
    "talos": (60, 44, 15),
    "gen3": (8, 7, 0),
}


def _have(name):
    if not URDFS[name].exists():
        pytest.skip(f"{URDFS[name]} absent (example-robot-data not installed in .venv)")
    return URDFS[name]


# ---------------------------------------------------------------- independent reader of the output
class Model:
    """The produced JSON-LD read as plain JSON: nodes by full IRI."""

    def __init__(self, path):
        doc = json.loads(Path(path).read_text())
        ctx = doc["@context"]
        self.prefixes = {}
        for c in ctx:
            if isinstance(c, dict):
                self.prefixes.update(c)
        self.nodes = {}
        for n in doc["@graph"]:
            self.nodes[self.iri(n["@id"])] = n

    def iri(self, s):
        p, _, rest = s.partition(":")
        return self.prefixes[p] + rest if p in self.prefixes and not rest.startswith("//") else s

    def types(self, n):
        t = n["@type"]
        return [t] if isinstance(t, str) else t

    def of_type(self, t):
        return [(i, n) for i, n in self.nodes.items() if t in self.types(n)]

    def ref(self, n, key):
        v = n.get(key)
        if v is None:
            return None
        return [self.iri(x) for x in v] if isinstance(v, list) else self.iri(v)


def rot(axis, q):
    a = np.asarray(axis, float)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(q) * K + (1 - math.cos(q)) * K @ K


def placements(m: Model, qs: dict, root_frame: str):
    """World (root-frame) placements of every frame: {frame IRI: 4x4}."""
    static = []  # (of, wrt, X)
    for cid, c in m.of_type("PoseCoordinate"):
        pose = m.nodes[m.ref(c, "of-pose")]
        X = np.eye(4)
        X[:3, :3] = np.array([c["direction-cosine-x"], c["direction-cosine-y"], c["direction-cosine-z"]]).T
        X[:3, 3] = [c["x"], c["y"], c["z"]]
        assert m.ref(c, "as-seen-by") == m.ref(pose, "with-respect-to")
        static.append((m.ref(pose, "of"), m.ref(pose, "with-respect-to"), X))
    dircoords = {(m.ref(d, "of-vector"), m.ref(d, "as-seen-by")): [d["x"], d["y"], d["z"]]
                 for _, d in m.of_type("DirectionCoordinate")}
    moving = []  # (child frame, parent frame, axis in parent frame, kind, joint IRI)
    for jid, j in m.of_type("Joint"):
        f1, f2 = m.ref(j, "between-attachments")
        off = m.nodes[m.ref(j, "origin-offset")]
        origin = {m.ref(m.nodes[f], "origin"): f for f in (f1, f2)}
        child, parent = origin[m.ref(off, "of")], origin[m.ref(off, "with-respect-to")]
        lines = m.ref(m.nodes[m.ref(j, "common-axis")], "lines")
        axis = None
        for v in lines:
            for k, e in (("vector-x", [1, 0, 0]), ("vector-y", [0, 1, 0]), ("vector-z", [0, 0, 1])):
                if m.ref(m.nodes[parent], k) == v:
                    axis = e
            if (v, parent) in dircoords:
                axis = dircoords[(v, parent)]
        assert axis is not None, f"joint {jid}: no axis on the parent side"
        kind = "prismatic" if "PrismaticJoint" in m.types(j) else "revolute"
        moving.append((child, parent, axis, kind, jid))
    T = {root_frame: np.eye(4)}
    for _ in range(len(static) + len(moving) + 1):
        for of, wrt, X in static:
            if wrt in T and of not in T:
                T[of] = T[wrt] @ X
        for child, parent, axis, kind, jid in moving:
            if parent in T and child not in T:
                M = np.eye(4)
                if kind == "revolute":
                    M[:3, :3] = rot(axis, qs[jid])
                else:
                    M[:3, 3] = np.asarray(axis, float) * qs[jid]
                T[child] = T[parent] @ M
    return T


# ---------------------------------------------------------------- tests
@pytest.mark.parametrize("name", sorted(URDFS))
def test_import_counts_and_json(name, tmp_path):
    urdf = _have(name)
    files = import_urdf(urdf, tmp_path / name)
    assert all(p.exists() for p in files)
    docs = [json.loads(p.read_text()) for p in files]  # valid JSON
    robot = [p for p in files if p.parent == tmp_path / name]
    assert len(robot) == 1
    queries = sorted(p.name for p in files if p.parent.name == "queries")
    assert len(queries) == 5 and all(q.endswith((".jsonld")) for q in queries)
    m = Model(robot[0])
    links, movable, fixed = COUNTS[name]
    xml = ET.parse(urdf).getroot()
    assert len(xml.findall("link")) == links
    assert len(m.of_type("RigidBody")) == links
    assert len(m.of_type("Joint")) == movable
    assert len(m.of_type("RevoluteJoint")) + len(m.of_type("PrismaticJoint")) == movable
    # a pose per joint frame, plus the identity pose of every fixed joint
    assert len(m.of_type("Pose")) == movable + 2 * fixed
    assert len(m.of_type("RigidBodyInertia")) == len(
        [ln for ln in xml.findall("link") if ln.find("inertial") is not None
         and float(ln.find("inertial/mass").get("value")) > 0])
    # every point, frame and vector is in exactly one body
    owner = {}
    for bid, b in m.of_type("RigidBody"):
        for s in m.ref(b, "simplices"):
            assert s not in owner, f"{s} in two bodies"
            owner[s] = bid
    for t in ("Point", "Frame", "Vector"):
        for i, _ in m.of_type(t):
            assert i in owner, f"{t} {i} is in no body"
    for j_id, j in m.of_type("Joint"):
        f1, f2 = m.ref(j, "between-attachments")
        assert owner[f1] != owner[f2]
    for d in docs[1:]:
        q = d["@graph"][0]
        assert q["@type"] == "Query" and q["solver"] in ("FPK", "FVK", "FAK", "RNEA", "ABA")


@pytest.mark.parametrize("name", sorted(URDFS))
def test_deterministic(name, tmp_path):
    urdf = _have(name)
    a = import_urdf(urdf, tmp_path / "a")
    b = import_urdf(urdf, tmp_path / "b")
    assert [p.relative_to(tmp_path / "a") for p in a] == [p.relative_to(tmp_path / "b") for p in b]
    for pa, pb in zip(a, b):
        assert pa.read_bytes() == pb.read_bytes()


@pytest.mark.parametrize("name", ["ur5", "panda", "kinova", "solo12", "talos", "gen3"])
def test_geometry_matches_pinocchio(name, tmp_path):
    pin = pytest.importorskip("pinocchio")
    urdf = _have(name)
    files = import_urdf(urdf, tmp_path / name)
    m = Model(files[0])
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    xml = ET.parse(urdf).getroot()
    children = {j.find("child").get("link") for j in xml.findall("joint")}
    root_link = [ln.get("name") for ln in xml.findall("link") if ln.get("name") not in children][0]
    base = m.prefixes["rob"]
    rng = np.random.default_rng(7)
    for _ in range(5):
        q = np.zeros(model.nq)
        qs = {}
        for jid in range(1, model.njoints):
            jm, jn = model.joints[jid], model.names[jid]
            th = rng.uniform(-math.pi, math.pi) if "P" not in jm.shortname() else rng.uniform(-0.5, 0.5)
            if jm.nq == 2:  # revolute unbounded (URDF continuous): cos, sin
                q[jm.idx_q:jm.idx_q + 2] = [math.cos(th), math.sin(th)]
            else:
                q[jm.idx_q] = th
            qs[base + "joint/" + jn] = th
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        T = placements(m, qs, base + f"link/{root_link}/root")
        for ln in xml.findall("link"):
            lname = ln.get("name")
            fid = model.getFrameId(lname, pin.BODY)
            assert fid < len(model.frames), lname
            got = T[base + f"link/{lname}/root"]
            ref = data.oMf[fid]
            assert np.abs(got[:3, :3] - ref.rotation).max() < 1e-12, lname
            assert np.abs(got[:3, 3] - ref.translation).max() < 1e-12, lname


def test_inertias_match_pinocchio_gen3(tmp_path):
    """gen3 has no fixed joints, so Pinocchio's body inertias are the links' own."""
    pin = pytest.importorskip("pinocchio")
    files = import_urdf(URDFS["gen3"], tmp_path / "gen3")
    m = Model(files[0])
    model = pin.buildModelFromUrdf(str(URDFS["gen3"]))
    base = m.prefixes["rob"]
    for i in range(8):
        ref = model.inertias[i] if i > 0 else None  # joint i carries link i
        c = m.nodes[base + f"link/link{i}/inertia-coord"]
        p = m.nodes[base + f"link/link{i}/com/position-coord"]
        assert m.ref(c, "as-seen-by") == base + f"link/link{i}/root"
        if ref is None:  # link0 is the fixed base: Pinocchio keeps it on the universe
            continue
        assert c["mass"] == pytest.approx(ref.mass, abs=0)
        assert np.allclose([p["x"], p["y"], p["z"]], ref.lever, atol=1e-15)
        I = np.array([[c["ixx"], c["ixy"], c["ixz"]], [c["ixy"], c["iyy"], c["iyz"]], [c["ixz"], c["iyz"], c["izz"]]])
        assert np.allclose(I, ref.inertia, atol=1e-15)


def test_axes_principal_and_free(tmp_path):
    """+x/+y/+z use the frame axes; -y (panda finger) uses free vectors with direction coordinates."""
    files = import_urdf(_have("panda"), tmp_path / "panda")
    m = Model(files[0])
    base = m.prefixes["rob"]
    j1 = m.nodes[base + "joint/panda_joint1"]
    lines = m.ref(m.nodes[m.ref(j1, "common-axis")], "lines")
    assert lines == [base + "link/panda_link0/joint/panda_joint1/vector-z", base + "link/panda_link1/root/vector-z"]
    f2 = m.nodes[base + "joint/panda_finger_joint2"]
    assert "PrismaticJoint" in m.types(f2)
    assert m.ref(f2, "mimics") == base + "joint/panda_finger_joint1"
    lines = m.ref(m.nodes[m.ref(f2, "common-axis")], "lines")
    assert [ln.rsplit("/", 1)[1] for ln in lines] == ["axis", "axis"]
    coords = [d for _, d in m.of_type("DirectionCoordinate") if m.ref(d, "of-vector") in lines]
    assert len(coords) == 2 and all([d["x"], d["y"], d["z"]] == [0.0, -1.0, 0.0] for d in coords)
    assert f2["lower-limit"] == 0.0 and f2["upper-limit"] == 0.04


def test_continuous_and_limits(tmp_path):
    files = import_urdf(_have("kinova"), tmp_path / "kinova")
    m = Model(files[0])
    cont = [n for _, n in m.of_type("Joint") if n.get("continuous")]
    assert len(cont) == 3
    assert all("lower-limit" not in n and "RevoluteJoint" in m.types(n) for n in cont)


def test_inertial_rotation(tmp_path):
    """A rotated inertial frame is folded into the inertia coordinate (seen by the link frame)."""
    urdf = tmp_path / "r.urdf"
    urdf.write_text("""<robot name="r">
  <link name="a"><inertial><origin xyz="0.1 0.2 0.3" rpy="0 0 1.5707963267948966"/>
    <mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/></inertial></link>
  <link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="1 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>""")
    files = import_urdf(urdf, tmp_path / "out")
    m = Model(files[0])
    base = m.prefixes["rob"]
    c = m.nodes[base + "link/a/inertia-coord"]
    assert c["ixx"] == pytest.approx(2) and c["iyy"] == pytest.approx(1) and c["izz"] == 3
    assert abs(c["ixy"]) < 1e-15
    p = m.nodes[base + "link/a/com/position-coord"]
    assert [p["x"], p["y"], p["z"]] == [0.1, 0.2, 0.3]
    d = [n for _, n in m.of_type("DirectionCoordinate")]
    assert len(d) == 2 and all(abs(n["x"] - math.sqrt(0.5)) < 1e-15 for n in d)
    assert base + "link/b/inertia" not in m.nodes  # no <inertial>: massless


BAD = {
    "missing parent": ('<joint name="j1" type="revolute"><parent link="nope"/><child link="b"/>'
                       '<limit lower="0" upper="1" effort="1" velocity="1"/></joint>', ["j1", "nope"]),
    "non-numeric": ('<joint name="j2" type="revolute"><parent link="a"/><child link="b"/>'
                    '<origin xyz="0 zero 0"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>',
                    ["j2", "not numeric"]),
    "nan": ('<joint name="j3" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>'
            '<limit lower="nan" upper="1" effort="1" velocity="1"/></joint>', ["j3", "finite"]),
    "planar": ('<joint name="j4" type="planar"><parent link="a"/><child link="b"/></joint>',
               ["j4", "planar"]),
    "zero axis": ('<joint name="j5" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/>'
                  '<limit lower="0" upper="1" effort="1" velocity="1"/></joint>', ["j5", "zero"]),
    "no limit": ('<joint name="j6" type="revolute"><parent link="a"/><child link="b"/></joint>', ["j6", "limit"]),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_errors_name_file_and_element(case, tmp_path):
    joint, words = BAD[case]
    urdf = tmp_path / "bad.urdf"
    urdf.write_text(f'<robot name="bad"><link name="a"/><link name="b"/>{joint}</robot>')
    out = tmp_path / "out"
    with pytest.raises(UrdfError) as e:
        import_urdf(urdf, out)
    assert isinstance(e.value, ModelError)
    text = str(e.value)
    assert str(urdf) in text
    for w in words:
        assert w in text, text
    assert not out.exists(), "partial output left behind"
    assert not any(p.name.startswith(".out.") for p in tmp_path.iterdir())


def test_bad_link_inertial(tmp_path):
    urdf = tmp_path / "bad.urdf"
    urdf.write_text('<robot name="bad"><link name="heavy"><inertial><mass value="-1"/>'
                    '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>')
    with pytest.raises(UrdfError, match=r"link 'heavy'.*negative"):
        import_urdf(urdf, tmp_path / "out")


def test_no_partial_output_into_existing_dir(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("x")
    urdf = tmp_path / "bad.urdf"
    urdf.write_text('<robot name="bad"><link name="a"/><joint name="j" type="fixed">'
                    '<parent link="a"/><child link="missing"/></joint></robot>')
    with pytest.raises(UrdfError, match="joint 'j'"):
        import_urdf(urdf, out)
    assert sorted(p.name for p in out.iterdir()) == ["keep.txt"]
    files = import_urdf(_have("gen3"), out)  # a good import next to existing files
    assert (out / "keep.txt").exists() and all(p.exists() for p in files)
    assert sorted(p.name for p in out.iterdir()) == ["gen3.jsonld", "keep.txt", "queries"]
