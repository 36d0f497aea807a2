"""Joint vectors pass between kinlog and Pinocchio unchanged: solver.joints is Pinocchio's joint order
(depth first from the root, a link's children by joint name), with a free flyer first."""
import numpy as np
import pytest

import kinlog
from kinlog.targets import urdf_path

from conftest import assert_close


@pytest.mark.parametrize("robot", ["solo12", "talos", "panda", "ur5"])
def test_solver_joints_are_pinocchios_order(robot, private_cache):
    import pinocchio as pin
    s = kinlog.synthesize(urdf_path(robot), query="rnea")
    model = pin.buildModelFromUrdf(str(urdf_path(robot)))
    assert s.joints == list(model.names)[1:]


def test_floating_base_vectors_pass_unchanged(private_cache):
    import pinocchio as pin
    s = kinlog.synthesize(urdf_path("solo12"), query="rnea", floating_base=True)
    model = pin.buildModelFromUrdf(str(urdf_path("solo12")), pin.JointModelFreeFlyer())
    data = model.createData()
    assert s.joints == list(model.names)[1:]
    rng = np.random.default_rng(4)
    for _ in range(5):
        quat = rng.normal(size=4)
        q = np.concatenate([rng.uniform(-1, 1, 3), quat / np.linalg.norm(quat), rng.uniform(-2, 2, model.nq - 7)])
        v, a = rng.normal(size=model.nv), rng.normal(size=model.nv)
        assert_close(s(q=q, qd=v, qdd=a)["tau"], pin.rnea(model, data, q, v, a), what="tau, vectors as they are")


def _link(name):
    return (f'<link name="{name}"><inertial><mass value="1"/>'
            '<inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>')


def _joint(name, parent, child, kind="revolute", xyz="0.1 0 0"):
    limit = '<limit lower="-1" upper="1" effort="1" velocity="1"/>' if kind != "fixed" else ""
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{xyz}"/><axis xyz="0 0 1"/>{limit}</joint>')


# Pinocchio walks links depth first, a link's child joints by name, fixed ones included: "a_fixed" comes
# before "b", so the joint below the fixed one ("z") comes before "b". Siblings named "leg.1", "leg:1",
# "leg 1" sort by their own names (percent-encoding them in IRIs would reorder them).
BRANCHES = ("<robot name='branches'>" + "".join(_link(n) for n in "base A B C D E F G".split())
            + _joint("b", "base", "B") + _joint("a_fixed", "base", "A", "fixed") + _joint("z", "A", "C")
            + _joint("leg:1", "B", "D") + _joint("leg.1", "B", "E") + _joint("leg 1", "B", "F")
            + _joint("y", "C", "G") + "</robot>")


def test_depth_first_by_name_through_fixed_joints(tmp_path, private_cache):
    import pinocchio as pin
    f = tmp_path / "branches.urdf"
    f.write_text(BRANCHES)
    s = kinlog.synthesize(f, query="rnea")
    model = pin.buildModelFromUrdf(str(f))
    assert s.joints == list(model.names)[1:] == ["z", "y", "b", "leg 1", "leg.1", "leg:1"]
    assert [j["idx_v"] for j in s.ir["joints"]] == [model.joints[i].idx_v for i in range(1, model.njoints)]
    data = model.createData()
    rng = np.random.default_rng(2)
    q, v, a = (rng.uniform(-1, 1, model.nv) for _ in range(3))
    assert_close(s(q=q, qd=v, qdd=a)["tau"], pin.rnea(model, data, q, v, a), what="tau, vectors as they are")
    # the derivative matrices are in the same order (entries at(J_row, J_column), placed by idx_v)
    d = kinlog.synthesize(f, query="rnea_derivatives")
    assert d.joints == s.joints
    pin.computeRNEADerivatives(model, data, q, v, a)
    n = model.nv
    assert_close(d(q=q, qd=v, qdd=a)["dtau_dq"].reshape(n, n), data.dtau_dq, what="dtau/dq")
    m = kinlog.synthesize(f, query="minv")
    assert_close(m(q=q)["minv"].reshape(n, n), pin.computeMinverse(model, data, q), what="M^-1")


def _indexed(tmp_path, index):
    """The Panda's JSON-LD with kl:joint-index on its joints (index: {joint name: value})."""
    import json
    from kinlog.translator.urdf import import_urdf
    files = import_urdf(urdf_path("panda"), tmp_path / "panda")
    doc = json.loads(files[0].read_text())
    for n in doc["@graph"]:
        name = n["@id"].rsplit("/", 1)[-1]
        if n["@id"].startswith("rob:joint/") and name in index:
            n["joint-index"] = index[name]
    files[0].write_text(json.dumps(doc))
    return files[0]


def test_recorded_index_gives_the_order(tmp_path, private_cache):
    """A model that records its joint order (kl:joint-index, as the MJCF importer writes it) keeps it."""
    order = ["panda_joint3", "panda_finger_joint2", "panda_joint1", "panda_joint7", "panda_joint2",
             "panda_joint5", "panda_finger_joint1", "panda_joint4", "panda_joint6"]
    f = _indexed(tmp_path / "all", {n: i for i, n in enumerate(order)})
    s = kinlog.synthesize(f, query="rnea")
    assert s.joints == order
    assert [j["source_index"] for j in s.ir["joints"]] == list(range(9))
    # joints without an index come first, in Pinocchio's order, then the indexed ones by index
    arm = [n for n in order if "finger" not in n]
    f = _indexed(tmp_path / "arm", {n: i for i, n in enumerate(arm)})
    s = kinlog.synthesize(f, query="rnea")
    assert s.joints == ["panda_finger_joint1", "panda_finger_joint2"] + arm


@pytest.mark.parametrize("index, words", [
    ({"panda_joint1": 0, "panda_joint2": 0}, ["same kl:joint-index", "panda_joint"]),
    ({"panda_joint1": 0, "panda_joint2": 5}, ["panda_joint2", "not below 2"]),
    ({"panda_joint1": 1}, ["panda_joint1", "not below 1"]),
    ({"panda_joint1": -1}, ["joint-index", "non-negative"]),
    ({"panda_joint1": 1.5}, ["joint-index", "non-negative"]),
])
def test_bad_recorded_index_is_refused(tmp_path, private_cache, index, words, capsys):
    from kinlog.cli import main
    f = _indexed(tmp_path, index)
    out = tmp_path / "out"
    assert main(["--quiet", "synth", str(f), "--query", "rnea", "--out", str(out), "--no-compile"]) == 2
    err = capsys.readouterr().err
    assert all(w in err for w in words) and str(f) in err, err
    assert not out.exists()
