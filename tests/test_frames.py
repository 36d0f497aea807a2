"""Frames by name mean Pinocchio's frames of that name (links: BODY frames; joints: JOINT and FIXED_JOINT
frames on the child side; MJCF sites: OP_FRAME), in every query that takes frames; outputs are named by
frame, stably; every solver takes its query's inputs. Oracle: Pinocchio's data.oMf, getFrameJacobian,
getFrameVelocity and getFrameAcceleration, vectors unchanged, 1e-9 relative."""
import json
import subprocess
import sys
import warnings

import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import assert_close, out_name, pose44, rng
from kinlog.base.errors import QueryError
from kinlog.targets import urdf_path

TOL = 1e-9


def _frame_state(model, seed):
    r = rng(seed)
    return pin.randomConfiguration(model), r.uniform(-2, 2, model.nv), r.uniform(-5, 5, model.nv)


def test_joint_names_are_pinocchios_joint_frames():
    """The issue's example: panda_joint7's LOCAL Jacobian has joint 7's column [0 0 0 0 0 1], and the
    poses of panda_joint1 ... panda_joint7 are Pinocchio's JOINT frames (which move with their joint)."""
    path = urdf_path("panda")
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    joints = [f"panda_joint{k}" for k in range(1, 8)]
    jac = kinlog.synthesize(path, query="jacobian", frames=["panda_joint7"], reference="local")
    fpk = kinlog.synthesize(path, query="fpk", frames=joints)
    assert list(jac.outputs) == ["jac_panda_joint7"] and sorted(fpk.outputs) == sorted(f"pose_{j}" for j in joints)
    for i in range(10):
        q, _qd, _qdd = _frame_state(model, 2610 + i)
        J = jac(q=q)["jac_panda_joint7"].reshape(6, model.nv)
        assert_close(J[:, 6], [0, 0, 0, 0, 0, 1], rtol=0, atol=1e-15, what="joint 7's own column")
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        fid = model.getFrameId("panda_joint7", pin.FrameType.JOINT)
        assert_close(J, pin.getFrameJacobian(model, data, fid, pin.LOCAL), rtol=TOL, atol=1e-12, what="J(joint7)")
        out = fpk(q=q)
        for j in joints:
            assert_close(out[f"pose_{j}"], pose44(data.oMf[model.getFrameId(j, pin.FrameType.JOINT)]), rtol=TOL,
                         atol=1e-12, what=f"pose of {j}")


@pytest.fixture(scope="module")
def ur5():
    path = urdf_path("ur5")
    model = pin.buildModelFromUrdf(str(path))
    names = list(dict.fromkeys(f.name for f in model.frames))
    return path, model, {q: kinlog.synthesize(path, query=q, frames=names) for q in ("fvk", "fak")}


def test_twists_and_accelerations_of_every_frame(ur5):
    """fvk and fak by frame name: Pinocchio's getFrameVelocity / getFrameAcceleration (LOCAL, spatial),
    [linear; angular] as Pinocchio's Motion, and the pose."""
    path, model, s = ur5
    data = model.createData()
    for i in range(10):
        q, qd, qdd = _frame_state(model, 2620 + i)
        pin.forwardKinematics(model, data, q, qd, qdd)
        pin.updateFramePlacements(model, data)
        v, a = s["fvk"](q=q, qd=qd), s["fak"](q=q, qd=qd, qdd=qdd)
        for k, f in enumerate(model.frames):
            tw = pin.getFrameVelocity(model, data, k, pin.LOCAL).vector
            acc = pin.getFrameAcceleration(model, data, k, pin.LOCAL).vector
            assert_close(v[out_name("twist", f.name)], tw, rtol=TOL, atol=1e-12, what=f"twist {f.name}")
            assert_close(a[out_name("acc", f.name)], acc, rtol=TOL, atol=1e-11, what=f"acc {f.name}")
            assert_close(a[out_name("pose", f.name)], pose44(data.oMf[k]), rtol=TOL, atol=1e-12, what=f"pose {f.name}")


def test_a_frame_named_twice_is_one_member_answering_to_both(ur5):
    """A URDF joint's frame is its child link's: asked for by both names, one C member (the first name's),
    both names in interface.json and the Python outputs; the header says the other name."""
    path, model, _s = ur5
    s = kinlog.synthesize(path, query="jacobian", frames=["wrist_3_link", "wrist_3_joint"])
    h = (s.directory / f"{s.name}.h").read_text()
    assert "double jac_wrist_3_link[" in h and "double jac_wrist_3_joint[" not in h
    assert "also named jac_wrist_3_joint" in h
    alias = next(o for o in s.interface["outputs"] if o["name"] == "jac_wrist_3_joint")
    assert alias["alias_of"] == "jac_wrist_3_link"
    out = s(q=rng(2630).uniform(-3, 3, 6))
    assert np.array_equal(out["jac_wrist_3_link"], out["jac_wrist_3_joint"])


def test_output_names_are_stable():
    """jac_<frame> for one frame or two: adding a frame renames no member; a str is one frame."""
    path = urdf_path("ur5")
    one = kinlog.synthesize(path, query="jacobian", frames="tool0")
    two = kinlog.synthesize(path, query="jacobian", frames=["tool0", "ee_link"])
    assert list(one.outputs) == ["jac_tool0"]
    assert sorted(two.outputs) == ["jac_ee_link", "jac_tool0"]
    for s in (one, two):
        assert "double jac_tool0[" in (s.directory / f"{s.name}.h").read_text()
    q = rng(2640).uniform(-3, 3, 6)
    assert np.array_equal(one(q=q)["jac_tool0"], two(q=q)["jac_tool0"])


def test_header_and_interface_name_each_outputs_frame(ur5):
    path, _model, _s = ur5
    s = kinlog.synthesize(path, query="jacobian", frames=["tool0"], reference="local_world_aligned")
    o = s.interface["outputs"][0]
    assert o["frame_name"] == "tool0" and o["reference"] == "local_world_aligned" and o["frame"].endswith("/root")
    h = (s.directory / f"{s.name}.h").read_text()
    assert f"frame tool0 <{o['frame']}>" in h and "LOCAL_WORLD_ALIGNED" in h
    assert "6-vectors [linear; angular] for motions, [force; torque] for forces" in h.split("*/")[0]
    assert s.interface["conventions"]["frames"].startswith("by name, Pinocchio's frame")
    p = kinlog.synthesize(path, query="fpk", frames="tool0")
    assert p.interface["outputs"][0]["reference"] == "root"


def test_a_frame_no_joint_moves_takes_q():
    """The Jacobian (and pose) of a frame fixed to the base takes q, ignores it, and batches like any."""
    path = urdf_path("ur5")
    for query in ("jacobian", "fpk"):
        s = kinlog.synthesize(path, query=query, frames=["base_link", "universe"])
        assert s.inputs == ["q"], s.inputs
        assert f"void {s.name}(const double q[6]," in (s.directory / f"{s.name}.h").read_text()
        one = s(q=np.zeros(6))
        batch = s(q=rng(2650).uniform(-3, 3, (5, 6)))
        for k, v in one.items():
            assert batch[k].shape == (5, v.size) and np.all(batch[k] == v)
    out = kinlog.synthesize(path, query="fpk", frames="universe")(q=np.zeros(6))
    assert np.array_equal(out["pose_universe"], pose44(pin.SE3.Identity()))


def test_the_joint_placement_is_reachable_by_its_iri():
    """The parent-side placement of a joint (no frame of Pinocchio's) by its IRI: oMi[parent] * placement."""
    path = urdf_path("ur5")
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    probe = kinlog.synthesize(path, query="fpk", frames="tool0")
    base = probe.interface["outputs"][0]["frame"].rsplit("link/", 1)[0]
    iri = f"{base}link/forearm_link/joint/wrist_1_joint"
    s = kinlog.synthesize(path, query="fpk", frames=[iri])
    (key,) = s.outputs
    assert s.interface["outputs"][0]["frame"] == iri and key == "pose_joint_wrist_1_joint"
    j = model.getJointId("wrist_1_joint")
    for i in range(5):
        q = rng(2660 + i).uniform(-3, 3, 6)
        pin.forwardKinematics(model, data, q)
        assert_close(s(q=q)[key], pose44(data.oMi[model.parents[j]] * model.jointPlacements[j]), rtol=TOL,
                     atol=1e-12, what="joint placement")


URDF = """<robot name="spaced">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="upper arm"><inertial><origin xyz="0.1 0 0"/><mass value="2"/>
    <inertia ixx="0.1" iyy="0.2" izz="0.3" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="hand"><inertial><mass value="0.5"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="wrist"><inertial><mass value="0.1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="shoulder joint" type="revolute"><parent link="base"/><child link="upper arm"/>
    <origin xyz="0 0 0.3" rpy="0.1 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="{joint}" type="revolute"><parent link="upper arm"/><child link="wrist"/>
    <origin xyz="0.4 0 0" rpy="0 0.2 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="tool" type="fixed"><parent link="wrist"/><child link="hand"/><origin xyz="0.1 0.05 0"/></joint>
</robot>"""


def test_names_are_matched_as_written(tmp_path):
    """A link named with a space works as written (no percent-encoding); the output is pose_upper_arm."""
    path = tmp_path / "spaced.urdf"
    path.write_text(URDF.format(joint="wrist joint"))
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    names = ["upper arm", "shoulder joint", "hand", "wrist", "wrist joint", "tool", "universe"]
    s = kinlog.synthesize(path, query="fpk", frames=names)
    assert sorted(s.outputs) == sorted(out_name("pose", n) for n in names)
    for i in range(5):
        q = rng(2670 + i).uniform(-3, 3, 2)
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        out = s(q=q)
        for n in names:
            assert_close(out[out_name("pose", n)], pose44(data.oMf[model.getFrameId(n)]), rtol=TOL, atol=1e-12,
                         what=n)
    r = subprocess.run([sys.executable, "-m", "kinlog", "synth", str(path), "--query", "fpk", "--frame", "upper arm",
                        "--out", str(tmp_path / "cli")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert [o["name"] for o in json.loads((tmp_path / "cli" / "interface.json").read_text())["outputs"]] == \
        ["pose_upper_arm"]


def test_a_name_of_two_frames_is_an_error_naming_both(tmp_path):
    """Link "hand" and joint "hand" (whose child is another link) are two frames: the name is refused."""
    path = tmp_path / "dup.urdf"
    path.write_text(URDF.format(joint="hand"))
    two = r"frame 'hand': names two frames \(link hand, link wrist\)"    # the IRIs in the URDF's terms
    with pytest.raises(QueryError, match=two):
        kinlog.synthesize(path, query="jacobian", frames=["hand"])
    with pytest.raises(QueryError, match="no frame of the model"):
        kinlog.synthesize(path, query="jacobian", frames=["elbow"])
    with pytest.raises(QueryError, match="frames= is for the"):
        kinlog.synthesize(path, query="rnea", frames=["wrist"])


MJCF = ["cartpole.xml", "acrobot.xml", "pendulum.xml", "reacher.xml", "finger.xml"]


@pytest.mark.parametrize("xml", MJCF)
def test_mjcf_frames_are_pinocchios(xml):
    """MJCF: bodies, joints, sites (and B_fixed of a welded body) by the names Pinocchio's MJCF parser
    gives its frames, where its joints are MuJoCo's (it merges a body's joints into one composite joint):
    poses and LOCAL Jacobians against buildModelFromMJCF's frames; finger.xml's spinner has a joint
    Pinocchio does not read, so only frames off it are compared there."""
    dm = pytest.importorskip("dm_control")
    from pathlib import Path
    path = Path(dm.__file__).parent / "suite" / xml
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = pin.buildModelFromMJCF(str(path))
    data = model.createData()
    seen = {}
    for f in model.frames:
        seen.setdefault(f.name, set()).add((f.parentJoint, np.round(f.placement.homogeneous, 12).tobytes()))
    names = [n for n in seen if len(seen[n]) == 1]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fpk = kinlog.synthesize(path, query="fpk", frames=names)
        jac = kinlog.synthesize(path, query="jacobian", frames=[n for n in names if n != "universe"],
                                reference="local")
        for n in seen:
            if len(seen[n]) > 1:
                with pytest.raises(QueryError, match="names two frames"):
                    kinlog.synthesize(path, query="fpk", frames=[n])
    pin_joints = [model.names[j] for j in range(1, model.njoints)]
    col = {n: fpk.joints.index(n) for n in pin_joints}
    for i in range(5):
        qp = rng(2680 + i).uniform(-1, 1, model.nq)
        q = np.zeros(fpk.interface["nq"])
        for j, n in enumerate(pin_joints):
            q[col[n]] = qp[j]
        pin.computeJointJacobians(model, data, qp)
        pin.updateFramePlacements(model, data)
        p, J = fpk(q=q), jac(q=q)
        for k, f in enumerate(model.frames):
            if f.name not in names:
                continue
            assert_close(p[out_name("pose", f.name)], pose44(data.oMf[k]), rtol=TOL, atol=1e-12, what=f"{xml} {f.name}")
            if f.name != "universe":
                Jk = J[out_name("jac", f.name)].reshape(6, -1)[:, [col[n] for n in pin_joints]]
                Jp = np.reshape(pin.getFrameJacobian(model, data, k, pin.LOCAL), (6, -1))
                assert_close(Jk, Jp, rtol=TOL, atol=1e-12, what=f"{xml} J({f.name})")
