"""MJCF free joints as kinlog's floating base (Pinocchio's free flyer), against MuJoCo.

RNEA against mj_rne (armature, damping, springs, gravity compensation zeroed), ABA against
M^-1 (tau - bias) from mj_fullM and mj_rne; random states (random base poses and velocities),
1e-9 relative. The joints are MuJoCo's in MuJoCo's order; the states are converted by the solvers'
from_mujoco and to_mujoco, and that conversion against this file's own (Layout), which follows the
layouts (docs/imports.md):

  MuJoCo  qpos [x y z, qw qx qy qz]   qvel [v (world axes), w (body axes)]   qfrc [f (world), n (body)]
  kinlog  q    [x y z, qx qy qz qw]   qd   [R^T v, w] (body axes)            tau  [R^T f, n] (body)
          qdd  [R^T a - w x R^T v, dw]     (a = d/dt v, MuJoCo's qacc; R the body's orientation)

The conversion itself is checked against MuJoCo's own body velocity (mj_objectVelocity)."""
import warnings
from pathlib import Path

import numpy as np
import pytest

import kinlog
from kinlog.base.errors import KinlogWarning
from kinlog.cli import main

mujoco = pytest.importorskip("mujoco")
dm_control = pytest.importorskip("dm_control")
from mj_oracle import dynamics, rigid_body_model as _oracle_model  # noqa: E402 (after the importorskip)
SUITE = Path(dm_control.__file__).parent / "suite"
TOL = 1e-9
FREE, BALL = int(mujoco.mjtJoint.mjJNT_FREE), int(mujoco.mjtJoint.mjJNT_BALL)

# The suite's solvers are cached by content in the session's cache (KINLOG_CACHE; make test: build/), as
# tests/test_mjcf.py's, so a second run only loads them.

SMALL = """<mujoco model="floating">
  <option gravity="0.2 -0.5 -9.81"/>
  <worldbody>
    <body name="torso" pos="0.1 0.2 1" quat="0.9 0.1 0.2 0.3">
      <freejoint name="root"/>
      <geom type="box" size="0.2 0.1 0.05" pos="0.02 0.01 0"/>
      <body name="arm" pos="0.2 0 0" euler="10 0 20">
        <joint name="shoulder" type="hinge" axis="0 1 0.3" pos="0.01 0 0" ref="15"/>
        <geom type="capsule" fromto="0 0 0 0.3 0 0.1" size="0.03"/>
        <body name="fore" pos="0.3 0 0.1">
          <joint name="slide" type="slide" axis="1 0 0" ref="0.05"/>
          <geom type="sphere" size="0.05" pos="0.05 0.02 0"/>
        </body>
      </body>
    </body>
    <body name="ball" pos="1 0 0.3"><freejoint name="ball_root"/><geom type="sphere" size="0.1" pos="0.01 0 0"/></body>
  </worldbody>
</mujoco>
"""


def _rot(quat_wxyz):
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, np.asarray(quat_wxyz, float))
    return R.reshape(3, 3)


class Layout:
    """kinlog's slices of each MuJoCo joint (solver.joints order; a free flyer 7 / 6 long), and the
    conversions of states and forces between the two layouts."""

    def __init__(self, m, solver):
        self.m = m
        names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) or f"joint{j}" for j in range(m.njnt)]
        assert sorted(solver.joints) == sorted(names), (solver.joints, names)
        size = {n: (7, 6) if m.jnt_type[j] == FREE else (1, 1) for j, n in enumerate(names)}
        start, aq, av = {}, 0, 0
        for n in solver.joints:
            start[n] = (aq, av)
            aq, av = aq + size[n][0], av + size[n][1]
        assert (aq, av) == (solver.interface["nq"], solver.interface["nv"]) == (m.nq, m.nv)
        self.slots = [(j, start[n]) for j, n in enumerate(names)]

    def to_kinlog(self, q, qd, qdd=None, f=None):
        m = self.m
        kq, kqd, kqdd, kf = np.zeros(m.nq), np.zeros(m.nv), np.zeros(m.nv), np.zeros(m.nv)
        for j, (iq, iv) in self.slots:
            a, v = m.jnt_qposadr[j], m.jnt_dofadr[j]
            if m.jnt_type[j] != FREE:
                kq[iq], kqd[iv] = q[a], qd[v]
                kqdd[iv] = qdd[v] if qdd is not None else 0.0
                kf[iv] = f[v] if f is not None else 0.0
                continue
            R = _rot(q[a + 3:a + 7])
            w, vb = qd[v + 3:v + 6], R.T @ qd[v:v + 3]
            kq[iq:iq + 7] = np.r_[q[a:a + 3], q[a + 4:a + 7], q[a + 3]]
            kqd[iv:iv + 6] = np.r_[vb, w]
            if qdd is not None:
                kqdd[iv:iv + 6] = np.r_[R.T @ qdd[v:v + 3] - np.cross(w, vb), qdd[v + 3:v + 6]]
            if f is not None:
                kf[iv:iv + 6] = np.r_[R.T @ f[v:v + 3], f[v + 3:v + 6]]
        return kq, kqd, kqdd, kf


def random_state(m, r):
    q = m.qpos0.copy()
    for j in range(m.njnt):
        a = m.jnt_qposadr[j]
        if m.jnt_type[j] == FREE:
            u = r.normal(size=4)
            q[a:a + 3], q[a + 3:a + 7] = r.uniform(-1, 1, 3), u / np.linalg.norm(u)
        else:
            q[a] = r.uniform(*m.jnt_range[j]) if m.jnt_limited[j] else r.uniform(-np.pi, np.pi)
    return q, r.uniform(-2, 2, m.nv), r.uniform(-5, 5, m.nv)


def compare(path, states=3, seed=0):
    """Largest relative errors of kinlog's RNEA and ABA against MuJoCo, MuJoCo's vectors converted by the
    solvers' own from_mujoco and to_mujoco (one call a batch of the states, the others one by one). The
    conversion is checked against this file's Layout on the way."""
    m = _oracle_model(path)
    d = mujoco.MjData(m)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", KinlogWarning)       # tendons/actuators not modelled
        rnea, aba = kinlog.synthesize(path, query="rnea"), kinlog.synthesize(path, query="aba")
    assert any(j["kind"] in ("free", "spherical") for j in rnea.ir["joints"])
    names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) or f"joint{j}" for j in range(m.njnt)]
    assert rnea.joints == aba.joints == names                   # MuJoCo's order
    assert [(j["idx_q"], j["idx_v"]) for j in rnea.ir["joints"]] == \
        [(int(m.jnt_qposadr[i]), int(m.jnt_dofadr[i])) for i in range(m.njnt)]     # MuJoCo's addresses
    lay = Layout(m, rnea)
    r = np.random.default_rng(seed)
    err = {"rnea": 0.0, "aba": 0.0, "layout": 0.0}
    rows = []
    for _ in range(states):
        q, qd, qdd = random_state(m, r)
        tau, acc = dynamics(m, d, q, qd, qdd)
        rows.append((q, qd, qdd, tau, acc))
        k = rnea.from_mujoco(d.qpos, d.qvel, d.qacc, tau)
        err["layout"] = max(err["layout"], *(_rel(a, b) for a, b in zip(k, lay.to_kinlog(q, qd, qdd, tau))))
        err["layout"] = max(err["layout"], *(_rel(a, b) for a, b in zip(rnea.to_mujoco(*k), (q, qd, qdd, tau))))
        out = rnea.to_mujoco(k.q, tau=rnea(q=k.q, qd=k.qd, qdd=k.qdd)["tau"]).qfrc
        err["rnea"] = max(err["rnea"], _rel(out, tau))
        ka = aba.from_mujoco(d.qpos, d.qvel, qfrc=tau)
        got = aba.to_mujoco(ka.q, ka.qd, aba(q=ka.q, qd=ka.qd, tau=ka.tau)["qdd"]).qacc
        err["aba"] = max(err["aba"], _rel(got, acc))
    q, qd, qdd, tau, acc = (np.array(c) for c in zip(*rows))
    k = rnea.from_mujoco(q, qd, qdd)
    err["rnea"] = max(err["rnea"], _rel(rnea.to_mujoco(k.q, tau=rnea(q=k.q, qd=k.qd, qdd=k.qdd)["tau"]).qfrc, tau))
    ka = aba.from_mujoco(q, qd, qfrc=tau)
    err["aba"] = max(err["aba"], _rel(aba.to_mujoco(ka.q, ka.qd, aba(q=ka.q, qd=ka.qd, tau=ka.tau)["qdd"]).qacc, acc))
    return err


def _rel(got, want):
    return float(np.max(np.abs(got - want) / (1 + np.abs(want)), initial=0.0))


def test_velocity_conversion_is_mujocos(tmp_path):
    """The layout claim, from MuJoCo itself: qvel's linear part is the body origin's velocity in world
    axes, its angular part the body's angular velocity in body axes (mj_objectVelocity, local)."""
    f = tmp_path / "floating.xml"
    f.write_text(SMALL)
    m = _oracle_model(f)
    d = mujoco.MjData(m)
    r = np.random.default_rng(1)
    for _ in range(5):
        d.qpos[:], d.qvel[:], _qdd = random_state(m, r)
        mujoco.mj_forward(m, d)
        b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "torso")
        local = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_XBODY, b, local, 1)   # body frame: [w; v], body axes
        R = d.xmat[b].reshape(3, 3)
        np.testing.assert_allclose(local[:3], d.qvel[3:6], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(local[3:], R.T @ d.qvel[0:3], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(d.xpos[b], d.qpos[0:3], rtol=0, atol=1e-12)
        np.testing.assert_allclose(R, _rot(d.qpos[3:7]), rtol=0, atol=1e-12)


def test_small_model_two_free_bodies(tmp_path):
    f = tmp_path / "floating.xml"
    f.write_text(SMALL)
    err = compare(f, states=6)
    assert max(err.values()) < TOL, err
    s = kinlog.synthesize(f, query="rnea")
    free = [j for j in s.ir["joints"] if j["kind"] == "free"]
    assert sorted(j["name"] for j in free) == ["ball_root", "root"] and all(j["nq"] == 7 for j in free)


def _suite_free():
    out = []
    for p in sorted(SUITE.glob("*.xml")):
        kinds = {int(t) for t in mujoco.MjModel.from_xml_path(str(p)).jnt_type}
        if kinds & {FREE, BALL}:         # the others: tests/test_mjcf.py, vectors as they are
            out.append(p.name)
    return out


@pytest.mark.parametrize("name", _suite_free())
def test_dm_control_suite_free(name):
    """dm_control's suite models with a free joint (humanoid, humanoid_CMU, quadruped, fish, dog): MuJoCo's
    joint order, and RNEA and ABA through from_mujoco / to_mujoco."""
    err = compare(SUITE / name, states=2)
    assert max(err.values()) < TOL, err


def test_ball_joint_with_free_joint(tmp_path, capsys):
    """A ball joint below a free joint: both are supported (the numbers: tests/test_ball_joint.py); a
    policy without spherical steps refuses the ball joint by name, exit 2 and no output."""
    f = tmp_path / "ball.xml"
    f.write_text('<mujoco><worldbody><body name="b"><freejoint name="root"/><geom size="0.1"/>'
                 '<body name="c" pos="0.2 0 0"><joint name="jj" type="ball"/><geom size="0.05"/></body>'
                 '</body></worldbody></mujoco>')
    s = kinlog.synthesize(f, query="rnea")
    assert {j["name"]: (j["kind"], j["nq"], j["nv"]) for j in s.ir["joints"]} == \
        {"root": ("free", 7, 6), "jj": ("spherical", 4, 3)}
    out = tmp_path / "out"
    assert main(["--quiet", "synth", str(f), "--query", "jacobian", "--frame", "c", "--out", str(out)]) == 0
    assert main(["--quiet", "synth", str(f), "--query", "hd", "--wrench", "c", "--out", str(tmp_path / "hd")]) == 0
    out = tmp_path / "cached-out"     # ABA's cached articulated inertia has no spherical steps
    assert main(["--quiet", "synth", str(f), "--query", "aba", "--policy", "articulated_inertia=cached",
                 "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "jj" in err and "spherical (ball) joints" in err and not out.exists()


HINGES = """<mujoco model="hinges"><worldbody>
  <body name="b" pos="0 0 1"><joint name="z_first" type="hinge" axis="0 1 0"/><geom size="0.1" pos="0.1 0 0"/>
    <body name="c" pos="0.2 0 0"><joint name="a_second" type="slide" axis="1 0 0"/><geom size="0.05"/></body>
  </body></worldbody></mujoco>
"""


def test_from_mujoco_refuses_what_is_not_mujocos_layout(tmp_path):
    """A floating base added to an MJCF model comes first (no MuJoCo index), MuJoCo's joints follow in
    MuJoCo's order; such a solver, like a URDF's, has no MuJoCo layout and says so. Bad arrays are refused
    with the solver's name."""
    from kinlog.base.errors import CallError, QueryError, ShapeError
    f = tmp_path / "hinges.xml"
    f.write_text(HINGES)
    s = kinlog.synthesize(f, query="rnea")
    assert s.joints == ["z_first", "a_second"]
    got = s.from_mujoco([0.1, 0.2], [0.3, 0.4])
    assert np.array_equal(got.q, [0.1, 0.2]) and np.array_equal(got.qd, [0.3, 0.4]) and got.qdd is None
    with pytest.raises(CallError, match="qacc needs qvel"):
        s.from_mujoco([0.1, 0.2], qacc=[0.0, 0.0])
    with pytest.raises(ShapeError, match=r"qvel has shape \(3,\)"):
        s.from_mujoco([0.1, 0.2], [0.3, 0.4, 0.5])
    with pytest.raises(ShapeError, match="rows"):
        s.from_mujoco(np.zeros((3, 2)), np.zeros((2, 2)))
    ff = kinlog.synthesize(f, query="rnea", floating_base=True)
    assert ff.joints[1:] == ["z_first", "a_second"] and ff.ir["joints"][0]["kind"] == "free"
    with pytest.raises(QueryError, match="no MuJoCo index"):
        ff.from_mujoco(np.zeros(2))
    urdf = kinlog.synthesize(Path(__file__).parent / "data" / "gen3.urdf", query="fpk")
    with pytest.raises(QueryError, match="MJCF"):
        urdf.to_mujoco(np.zeros(7))
