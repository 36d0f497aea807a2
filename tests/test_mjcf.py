"""MJCF models read through MuJoCo's compiler, against MuJoCo itself: RNEA against mj_rne
(armature, damping, springs and gravity compensation zeroed; gravity as in the model), ABA against
M^-1 (tau - bias) from mj_fullM and mj_rne; random states, 1e-9 relative. The joints are MuJoCo's, in
MuJoCo's order, so MuJoCo's qpos, qvel, qacc and qfrc pass to kinlog unchanged. Free joints (the floating
base) are compared in tests/test_mjcf_free.py and ball joints in tests/test_ball_joint.py, which convert
MuJoCo's layouts; MuJoCo's errors come through with the file."""
import json
import warnings
from pathlib import Path

import numpy as np
import pytest

import kinlog
from kinlog.base.errors import KinlogWarning, ModelError
from kinlog.cli import main

mujoco = pytest.importorskip("mujoco")
dm_control = pytest.importorskip("dm_control")
from mj_oracle import dynamics, rigid_body_model as _oracle_model  # noqa: E402 (after the importorskip)
SUITE = Path(dm_control.__file__).parent / "suite"
TOL = 1e-9


def _names(m):
    return [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) or f"joint{j}" for j in range(m.njnt)]


def compare(path, states=4, seed=0):
    """Largest relative errors of kinlog's RNEA and ABA against MuJoCo over random states, MuJoCo's
    d.qpos, d.qvel (and qacc, qfrc) passed to kinlog as they are: a model of hinge and slide joints has
    MuJoCo's joint order and layout. One call takes the states as a batch, the others one by one."""
    m = _oracle_model(path)
    d = mujoco.MjData(m)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", KinlogWarning)       # tendons/actuators not modelled
        rnea, aba = kinlog.synthesize(path, query="rnea"), kinlog.synthesize(path, query="aba")
    assert rnea.joints == aba.joints == _names(m)         # MuJoCo's order, m.joint(i)
    r = np.random.default_rng(seed)
    err = {"rnea": 0.0, "aba": 0.0}
    batch = {k: [] for k in ("q", "qd", "qdd", "tau", "acc")}
    for _ in range(states):
        q = r.uniform(-np.pi, np.pi, m.nq)
        for j in range(m.njnt):
            if m.jnt_limited[j]:
                q[m.jnt_qposadr[j]] = r.uniform(*m.jnt_range[j])
        qd, qdd = r.uniform(-2, 2, m.nv), r.uniform(-5, 5, m.nv)
        tau, ref_acc = dynamics(m, d, q, qd, qdd)
        out = rnea(q=d.qpos, qd=d.qvel, qdd=d.qacc)["tau"]
        err["rnea"] = max(err["rnea"], _rel(out, tau))
        acc = aba(q=d.qpos, qd=d.qvel, tau=tau)["qdd"]
        err["aba"] = max(err["aba"], _rel(acc, ref_acc))
        for k, v in zip(batch, (q, qd, qdd, tau, ref_acc)):
            batch[k].append(v)
    b = {k: np.array(v) for k, v in batch.items()}
    err["rnea"] = max(err["rnea"], _rel(rnea(q=b["q"], qd=b["qd"], qdd=b["qdd"])["tau"], b["tau"]))
    err["aba"] = max(err["aba"], _rel(aba(q=b["q"], qd=b["qd"], tau=b["tau"])["qdd"], b["acc"]))
    return err


def _rel(got, want):
    return float(np.max(np.abs(got - want) / (1 + np.abs(want)), initial=0.0))


def _kinds(path):
    m = mujoco.MjModel.from_xml_path(str(path))
    return {int(t) for t in m.jnt_type}, m.nv


FLOATING = {int(mujoco.mjtJoint.mjJNT_FREE), int(mujoco.mjtJoint.mjJNT_BALL)}
SUITE_FILES = sorted(p.name for p in SUITE.glob("*.xml"))


@pytest.mark.parametrize("name", SUITE_FILES)
def test_dm_control_suite(name):
    """Every model of dm_control's suite: solver.joints is MuJoCo's joint order. Models of hinge and slide
    joints: RNEA and ABA with MuJoCo's vectors as they are equal MuJoCo's; models with free or ball joints
    are compared in tests/test_mjcf_free.py (solver.from_mujoco / to_mujoco)."""
    path = SUITE / name
    kinds, nv = _kinds(path)
    if kinds & FLOATING:
        pytest.skip("a free or ball joint: its order and numbers are compared in tests/test_mjcf_free.py "
                    "(through solver.from_mujoco / to_mujoco)")
    if nv == 0:
        s = kinlog.synthesize(path, query="rnea")
        assert s.joints == [] and s() == {}
        return
    err = compare(path)
    assert err["rnea"] < TOL and err["aba"] < TOL, err


def test_suite_orders_differ_from_pinocchios_walk():
    """The order is MuJoCo's, not the depth-first walk by name that a URDF gets: ball_in_cup's cup joints
    come first in MuJoCo, the ball's first by name."""
    s = kinlog.synthesize(SUITE / "ball_in_cup.xml", query="fpk")
    assert s.joints == ["cup_x", "cup_z", "ball_x", "ball_z"]
    assert [j["source_index"] for j in s.ir["joints"]] == [0, 1, 2, 3]


MULTI = """<mujoco model="multi">
  <compiler angle="degree"/>
  <option gravity="0.3 -1.2 -9.0"/>
  <default><joint damping="0.4" armature="0.02" frictionloss="0.1" stiffness="3"/><geom density="800"/></default>
  <worldbody>
    <body name="fixed_top" pos="0.3 0 1" euler="10 20 30">
      <geom type="box" size="0.1 0.2 0.05"/>
      <body name="arm" pos="0 0.1 0.2" quat="0.9 0.1 0.3 -0.2">
        <joint name="j.0" type="hinge" axis="0.3 1 0.2" pos="0.05 0 0.02" ref="25"/>
        <joint name="j__1" type="slide" axis="1 0 0.5" ref="0.1" range="-0.3 0.4" limited="true"/>
        <joint name="j2" type="hinge" axis="0 0 1" pos="0 0.1 0" ref="-40"/>
        <geom type="capsule" fromto="0 0 0 0.3 0.1 0" size="0.03"/>
        <body name="welded" pos="0.3 0.1 0" euler="0 90 0">
          <geom type="sphere" size="0.05" pos="0.02 0 0.03"/>
          <body name="tip" pos="0 0 0.1">
            <joint name="j3" type="hinge" axis="1 0 0"/>
            <geom type="ellipsoid" size="0.03 0.05 0.08" pos="0 0.05 0" euler="30 0 10"/>
          </body>
        </body>
      </body>
    </body>
    <body name="second" pos="-0.5 0 0.5">
      <joint name="slider" type="slide" axis="0 0 1" ref="-0.2"/>
      <geom type="cylinder" size="0.05 0.1" pos="0.01 0.02 0"/>
    </body>
  </worldbody>
  <actuator><motor joint="j3"/></actuator>
</mujoco>
"""


def test_hinge_slide_ref_fixed_bodies_several_top_level(tmp_path):
    f = tmp_path / "multi.xml"
    f.write_text(MULTI)
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        kinlog.synthesize(f, query="fpk")
    msgs = [str(w.message) for w in seen if issubclass(w.category, KinlogWarning)]
    assert len(msgs) == 1 and "1 actuator(s) not modelled" in msgs[0] and str(f) in msgs[0], msgs
    err = compare(f, states=6)
    assert err["rnea"] < TOL and err["aba"] < TOL, err
    # the joint parameters are kept in the JSON-LD as MuJoCo compiled them
    out = tmp_path / "model"
    files, _ = kinlog.pipeline.import_models([f], out)
    doc = json.loads(files[0].read_text())
    j0 = next(n for n in doc["@graph"] if n["@id"] == "rob:joint/j.0")
    assert j0["armature"] == 0.02 and j0["damping"] == 0.4 and j0["friction-loss"] == 0.1
    assert abs(j0["reference-position"] - np.radians(25)) < 1e-15 and j0["spring-stiffness"] == 3.0
    j1 = next(n for n in doc["@graph"] if n["@id"] == "rob:joint/j__1")
    assert (j1["lower-limit"], j1["upper-limit"]) == (-0.3, 0.4)


def test_ball_joints_supported_where_derived(tmp_path, capsys):
    """A ball joint is a spherical joint (compared in tests/test_ball_joint.py); a query without its
    spherical steps (a policy's) is refused with a clear error, exit 2 and no output."""
    f = tmp_path / "ball.xml"
    f.write_text('<mujoco><worldbody><body name="b"><joint name="jj" type="ball"/>'
                 '<geom size="0.1"/></body></worldbody></mujoco>')
    out = tmp_path / "ball-out"
    assert main(["--quiet", "synth", str(f), "--query", "rnea", "--out", str(out)]) == 0
    iface = json.loads((out / "interface.json").read_text())
    assert (iface["nq"], iface["nv"]) == (4, 3)
    header = next(out.glob("*.h")).read_text()
    assert "q[0..3], qd/qdd/tau[0..2]: jj (spherical;" in header and "JointModelSpherical" in header
    assert main(["--quiet", "synth", str(f), "--query", "crba", "--out", str(tmp_path / "crba-out")]) == 0
    assert main(["--quiet", "synth", str(f), "--query", "hd", "--wrench", "b", "--out", str(tmp_path / "hd")]) == 0
    out = tmp_path / "cached-out"     # ABA's cached articulated inertia has no spherical steps
    assert main(["--quiet", "synth", str(f), "--query", "aba", "--policy", "articulated_inertia=cached",
                 "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "aba" in err and "spherical (ball) joints" in err and "jj" in err and not out.exists()


def test_mujoco_error_passed_through(tmp_path, capsys):
    f = tmp_path / "bad.xml"
    f.write_text('<mujoco><worldbody><body name="b"><joint type="hinge"/><geom type="nosuchgeom"/></body>'
                 '</worldbody></mujoco>')
    with pytest.raises(ModelError, match="MuJoCo cannot compile it") as e:
        kinlog.synthesize(f, query="rnea")
    assert e.value.file == str(f) and "nosuchgeom" in str(e.value)
    out = tmp_path / "out"
    assert main(["--quiet", "synth", str(f), "--query", "rnea", "--out", str(out)]) == 2
    msg = capsys.readouterr().err
    assert msg.startswith(f"kinlog: error: {f}") and "nosuchgeom" in msg
    assert not out.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["bad.xml"]


@pytest.mark.skipif(not (SUITE.parent / "third_party" / "kinova").exists(), reason="dm_control third_party absent")
def test_dm_control_third_party_kinova():
    files = sorted((SUITE.parent / "third_party" / "kinova").glob("*.xml"))
    assert files
    for f in files:
        kinds, nv = _kinds(f)
        if kinds & FLOATING or nv == 0:
            continue
        err = compare(f, states=3)
        assert err["rnea"] < TOL and err["aba"] < TOL, (f.name, err)


@pytest.mark.parametrize("name", ["ball_in_cup.xml", "cheetah.xml"])
def test_matrices_in_mujocos_order(name):
    """The joint-space matrices are in MuJoCo's order too (their entries at(J_row, J_column), placed by
    the joints' idx_v, rules/joint_order.lp): crba's M equals mj_fullM and minv's M^-1 its inverse,
    d.qpos passed unchanged. Both models order their joints unlike the depth-first walk by name."""
    path = SUITE / name
    m = _oracle_model(path)
    d = mujoco.MjData(m)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", KinlogWarning)
        crba, minv = kinlog.synthesize(path, query="crba"), kinlog.synthesize(path, query="minv")
    assert crba.joints == minv.joints == _names(m)
    r = np.random.default_rng(3)
    for _ in range(3):
        d.qpos[:] = r.uniform(-1, 1, m.nq)
        mujoco.mj_forward(m, d)
        M = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, M)
        assert _rel(crba(q=d.qpos)["mass_matrix"].reshape(m.nv, m.nv), M) < TOL
        assert _rel(minv(q=d.qpos)["minv"].reshape(m.nv, m.nv), np.linalg.inv(M)) < TOL
