"""MJCF ball joints as kinlog's spherical joint (Pinocchio's JointModelSpherical).

Two independent oracles, random states with random unit quaternions, 1e-9 relative:
  - MuJoCo on the MJCF itself: RNEA against mj_rne (armature, damping, springs zeroed), ABA against
    M^-1 (tau - bias) from mj_fullM and mj_rne. Layouts (docs/imports.md): a ball joint's MuJoCo qpos is
    [qw qx qy qz], kinlog's q [qx qy qz qw]; qvel, qacc and qfrc are the same (angular velocity,
    acceleration and torque in the body's axes; checked against mj_objectVelocity below). A free joint
    converts as in tests/test_mjcf_free.py.
  - Pinocchio, with the same robot built here from MuJoCo's compiled numbers by pin.Model.addJoint
    (JointModelSpherical, JointModelRevoluteUnaligned, JointModelFreeFlyer): kinlog's vectors pass to it
    unchanged (the layout claim): FAK, RNEA (also with parameters: runtime and kinematics: cached), nle,
    gravity and ABA.
The whole-body queries with ball joints are checked in tests/test_whole_body_ball.py (crba, jacobian, com,
the derivatives, minv, regressor) and tests/test_coriolis.py, test_centroidal.py, test_energy.py,
test_impulse.py, hybrid dynamics (hd) in tests/test_whole_body_ball.py."""
import warnings

import numpy as np
import pytest

import kinlog
from kinlog.base.errors import KinlogWarning, ModelError

mujoco = pytest.importorskip("mujoco")
pin = pytest.importorskip("pinocchio")
from mj_oracle import dynamics, rigid_body_model  # noqa: E402 (after the importorskip)
TOL = 1e-9
FREE, BALL, HINGE = (int(mujoco.mjtJoint.mjJNT_FREE), int(mujoco.mjtJoint.mjJNT_BALL),
                     int(mujoco.mjtJoint.mjJNT_HINGE))

pytestmark = pytest.mark.usefixtures("private_cache")

# a ball joint between hinges, one under the world, anchors off the body origins
CHAIN = """<mujoco model="ballchain">
  <option gravity="0.3 -0.4 -9.81"/>
  <worldbody>
    <body name="b1" pos="0.1 0 0.5" euler="10 20 30">
      <joint name="hip" type="hinge" axis="0 1 0.2" pos="0.02 0 0"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0.05" size="0.04"/>
      <body name="b2" pos="0.3 0 0.05" euler="5 -10 15">
        <joint name="shoulder" type="ball" pos="0.01 0.02 -0.01"/>
        <geom type="box" size="0.1 0.04 0.03" pos="0.1 0.01 0"/>
        <body name="b3" pos="0.2 0 0">
          <joint name="elbow" type="hinge" axis="1 0 0"/>
          <geom type="sphere" size="0.05" pos="0.05 0.02 0.01"/>
        </body>
      </body>
    </body>
    <body name="pendulum" pos="-0.5 0.2 1" quat="0.9 0.3 0.1 0.2">
      <joint name="pivot" type="ball" pos="0 0 0.05"/>
      <geom type="capsule" fromto="0 0 0 0.05 0.1 -0.4" size="0.03"/>
    </body>
  </worldbody>
</mujoco>
"""

# a ball joint under a free body, and a hinge under that ball joint
FLOAT = """<mujoco model="ballfloat">
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="torso" pos="0 0 1" quat="0.9 0.1 -0.2 0.3">
      <freejoint name="root"/>
      <geom type="box" size="0.2 0.1 0.05" pos="0.02 0.01 0"/>
      <body name="upper" pos="0.2 0.05 0" euler="0 30 10">
        <joint name="ball" type="ball" pos="0 0.01 0"/>
        <geom type="capsule" fromto="0 0 0 0.3 0 -0.1" size="0.03"/>
        <body name="lower" pos="0.3 0 -0.1">
          <joint name="knee" type="hinge" axis="0 1 0"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.3" size="0.025"/>
        </body>
      </body>
      <body name="tail" pos="-0.2 0 0">
        <joint name="tailball" type="ball"/>
        <geom type="sphere" size="0.04" pos="-0.1 0 0.02"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


def _model(tmp_path, text):
    f = tmp_path / "model.xml"
    f.write_text(text)
    return f, rigid_body_model(f)


def _names(m):
    return [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(m.njnt)]


def _rot(quat_wxyz):
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, np.asarray(quat_wxyz, float))
    return R.reshape(3, 3)


def _slices(solver):
    """name -> (kind, idx_q, nq, idx_v, nv) of kinlog's joint arrays."""
    return {j["name"]: (j["kind"], j["idx_q"], j["nq"], j["idx_v"], j["nv"]) for j in solver.ir["joints"]}


def _random_mujoco_state(m, r):
    q = m.qpos0.copy()
    for j in range(m.njnt):
        a = m.jnt_qposadr[j]
        if m.jnt_type[j] == FREE:
            u = r.normal(size=4)
            q[a:a + 3], q[a + 3:a + 7] = r.uniform(-1, 1, 3), u / np.linalg.norm(u)
        elif m.jnt_type[j] == BALL:
            u = r.normal(size=4)
            q[a:a + 4] = u / np.linalg.norm(u)
        else:
            q[a] = r.uniform(-np.pi, np.pi)
    return q, r.uniform(-2, 2, m.nv), r.uniform(-5, 5, m.nv)


def _to_kinlog(m, solver, q, qd, qdd, f):
    """MuJoCo's (qpos, qvel, qacc, qfrc) in kinlog's layout."""
    sl = _slices(solver)
    nq, nv = solver.interface["nq"], solver.interface["nv"]
    assert (nq, nv) == (m.nq, m.nv)
    kq, kqd, kqdd, kf = np.zeros(nq), np.zeros(nv), np.zeros(nv), np.zeros(nv)
    for j, n in enumerate(_names(m)):
        kind, iq, _nq, iv, _nv = sl[n]
        a, v = m.jnt_qposadr[j], m.jnt_dofadr[j]
        if m.jnt_type[j] == BALL:
            assert (kind, _nq, _nv) == ("spherical", 4, 3)
            kq[iq:iq + 4] = np.r_[q[a + 1:a + 4], q[a]]
            kqd[iv:iv + 3], kqdd[iv:iv + 3], kf[iv:iv + 3] = qd[v:v + 3], qdd[v:v + 3], f[v:v + 3]
        elif m.jnt_type[j] == FREE:
            R = _rot(q[a + 3:a + 7])
            w, vb = qd[v + 3:v + 6], R.T @ qd[v:v + 3]
            kq[iq:iq + 7] = np.r_[q[a:a + 3], q[a + 4:a + 7], q[a + 3]]
            kqd[iv:iv + 6] = np.r_[vb, w]
            kqdd[iv:iv + 6] = np.r_[R.T @ qdd[v:v + 3] - np.cross(w, vb), qdd[v + 3:v + 6]]
            kf[iv:iv + 6] = np.r_[R.T @ f[v:v + 3], f[v + 3:v + 6]]
        else:
            kq[iq], kqd[iv], kqdd[iv], kf[iv] = q[a], qd[v], qdd[v], f[v]
    return kq, kqd, kqdd, kf


def _rel(a, b):
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b)) / (1 + np.abs(np.asarray(b)))))


def _mujoco_errors(f, m, states, seed=0):
    d = mujoco.MjData(m)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", KinlogWarning)
        rnea, aba = kinlog.synthesize(f, query="rnea"), kinlog.synthesize(f, query="aba")
    assert aba.joints == rnea.joints == _names(m)             # MuJoCo's order
    r = np.random.default_rng(seed)
    err = {"rnea": 0.0, "aba": 0.0, "from_mujoco": 0.0, "to_mujoco": 0.0}
    for _ in range(states):
        q, qd, qdd = _random_mujoco_state(m, r)
        tau, acc = dynamics(m, d, q, qd, qdd)
        kq, kqd, kqdd, ktau = _to_kinlog(m, rnea, q, qd, qdd, tau)
        err["rnea"] = max(err["rnea"], _rel(rnea(q=kq, qd=kqd, qdd=kqdd)["tau"], ktau))
        _, _, kacc, _ = _to_kinlog(m, rnea, q, qd, acc, tau)
        err["aba"] = max(err["aba"], _rel(aba(q=kq, qd=kqd, tau=ktau)["qdd"], kacc))
        # the solver's own conversion is this file's, and to_mujoco undoes it
        got = rnea.from_mujoco(q, qd, qdd, tau)
        err["from_mujoco"] = max(err["from_mujoco"], *(_rel(a, b) for a, b in zip(got, (kq, kqd, kqdd, ktau))))
        err["to_mujoco"] = max(err["to_mujoco"], *(_rel(a, b) for a, b in zip(rnea.to_mujoco(*got), (q, qd, qdd, tau))))
    return err


@pytest.mark.parametrize("text", [CHAIN, FLOAT], ids=["chain", "under_free_body"])
def test_against_mujoco(tmp_path, text):
    f, m = _model(tmp_path, text)
    assert BALL in set(int(t) for t in m.jnt_type)
    err = _mujoco_errors(f, m, states=6)
    assert max(err.values()) < TOL, err


def test_ball_velocity_is_mujocos_body_angular_velocity(tmp_path):
    """The layout claim, from MuJoCo: a ball joint's qvel is the body's angular velocity relative to its
    parent, in the body's axes (mj_objectVelocity, local; the parent here is the world)."""
    _f, m = _model(tmp_path, CHAIN)
    d = mujoco.MjData(m)
    b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "pendulum")
    j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "pivot")
    r = np.random.default_rng(3)
    for _ in range(5):
        d.qpos[:], d.qvel[:], _qdd = _random_mujoco_state(m, r)
        mujoco.mj_forward(m, d)
        local = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_XBODY, b, local, 1)
        v = m.jnt_dofadr[j]
        np.testing.assert_allclose(local[:3], d.qvel[v:v + 3], rtol=1e-12, atol=1e-12)
        # orientation: the body's model orientation composed with the joint's quaternion
        a = m.jnt_qposadr[j]
        np.testing.assert_allclose(d.xmat[b].reshape(3, 3), _rot(m.body_quat[b]) @ _rot(d.qpos[a:a + 4]),
                                   rtol=0, atol=1e-12)


# -- Pinocchio, the same robot built joint by joint ----------------------------------------------------

def _se3(R, p):
    return pin.SE3(np.asarray(R, float), np.asarray(p, float))


def _pinocchio(m):
    """The MuJoCo model as a Pinocchio model (one joint per body, as the models above), from MuJoCo's
    compiled numbers: body placement T_PB Trans(jnt_pos), the joint, then the body at Trans(-jnt_pos)."""
    model = pin.Model()
    model.gravity = pin.Motion(np.asarray(m.opt.gravity, float), np.zeros(3))
    pid, anchor = {0: 0}, {0: np.zeros(3)}   # MuJoCo body -> Pinocchio joint moving it, its jnt_pos
    for b in range(1, m.nbody):
        assert m.body_jntnum[b] == 1
        j = int(m.body_jntadr[b])
        parent = pid[int(m.body_parentid[b])]
        name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j)
        # the parent joint's frame is the parent body's at Trans(parent's jnt_pos)
        T = _se3(np.eye(3), -anchor[int(m.body_parentid[b])]) * _se3(_rot(m.body_quat[b]), m.body_pos[b])
        if m.jnt_type[j] == FREE:
            jm, place, p = pin.JointModelFreeFlyer(), pin.SE3.Identity(), np.zeros(3)
        else:
            p = np.asarray(m.jnt_pos[j], float)
            place = T * _se3(np.eye(3), p)
            if m.jnt_type[j] == BALL:
                jm = pin.JointModelSpherical()
            else:
                assert m.jnt_type[j] == HINGE
                jm = pin.JointModelRevoluteUnaligned(np.asarray(m.jnt_axis[j], float))
        jid = model.addJoint(parent, jm, place, name)
        inertia = pin.Inertia(float(m.body_mass[b]), np.asarray(m.body_ipos[b], float),
                              _rot(m.body_iquat[b]) @ np.diag(m.body_inertia[b]) @ _rot(m.body_iquat[b]).T)
        model.appendBodyToJoint(jid, inertia, _se3(np.eye(3), -p))
        pid[b], anchor[b] = jid, p
    return model


def _pin_slices(model):
    return {model.names[j]: (model.joints[j].idx_q, model.joints[j].nq, model.joints[j].idx_v, model.joints[j].nv)
            for j in range(1, model.njoints)}


def _perm(model, solver):
    """Pinocchio's vectors from kinlog's, by joint name: index arrays into kinlog's q and v."""
    sl, ps = _slices(solver), _pin_slices(model)
    assert sorted(sl) == sorted(ps)
    iq, iv = np.zeros(model.nq, int), np.zeros(model.nv, int)
    for n, (pq, nq, pv, nv) in ps.items():
        _kind, kq, knq, kv, knv = sl[n]
        assert (knq, knv) == (nq, nv), n
        iq[pq:pq + nq], iv[pv:pv + nv] = range(kq, kq + nq), range(kv, kv + nv)
    return iq, iv


def _random_kinlog_state(solver, r):
    nq, nv = solver.interface["nq"], solver.interface["nv"]
    q = np.zeros(nq)
    for kind, iq, n, _iv, _nv in _slices(solver).values():
        if kind in ("spherical", "free"):
            u = r.normal(size=4)
            q[iq + n - 4:iq + n] = u / np.linalg.norm(u)
            q[iq:iq + n - 4] = r.uniform(-1, 1, n - 4)
        else:
            q[iq] = r.uniform(-np.pi, np.pi)
    return q, r.uniform(-2, 2, nv), r.uniform(-5, 5, nv)


@pytest.mark.parametrize("text", [CHAIN, FLOAT], ids=["chain", "under_free_body"])
def test_against_pinocchio(tmp_path, text):
    f, m = _model(tmp_path, text)
    model = _pinocchio(m)
    data = model.createData()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", KinlogWarning)
        s = {q: kinlog.synthesize(f, query=q) for q in ("rnea", "nle", "gravity", "aba")}
        # the joints' frames by name (Pinocchio's JOINT frames, on the child side)
        s["fak"] = kinlog.synthesize(f, query="fak", frames=[model.names[j] for j in range(1, model.njoints)])
        # policies whose steps at a spherical joint are the default ones
        params = kinlog.synthesize(f, query="rnea", policies={"parameters": "runtime"})
        cached = kinlog.synthesize(f, query="rnea", policies={"kinematics": "cached"})
    iq, iv = _perm(model, s["rnea"])
    r = np.random.default_rng(7)
    for _ in range(6):
        q, qd, qdd = _random_kinlog_state(s["rnea"], r)
        pq, pv, pa = q[iq], qd[iv], qdd[iv]
        tau = pin.rnea(model, data, pq, pv, pa)
        assert _rel(s["rnea"](q=q, qd=qd, qdd=qdd)["tau"][iv], tau) < TOL
        assert _rel(params(q=q, qd=qd, qdd=qdd, params=params.default_params())["tau"][iv], tau) < TOL
        cached.update(q=q)
        assert _rel(cached(q=q, qd=qd, qdd=qdd)["tau"][iv], tau) < TOL
        assert _rel(s["nle"](q=q, qd=qd)["tau"][iv], pin.nonLinearEffects(model, data, pq, pv)) < TOL
        assert _rel(s["gravity"](q=q)["tau"][iv], pin.computeGeneralizedGravity(model, data, pq)) < TOL
        ktau = r.uniform(-3, 3, len(qd))
        acc = pin.aba(model, data, pq, pv, ktau[iv])
        assert _rel(s["aba"](q=q, qd=qd, tau=ktau)["qdd"][iv], acc) < TOL
        # FAK: poses, twists and accelerations of the joint frames (Pinocchio's LOCAL quantities)
        pin.forwardKinematics(model, data, pq, pv, pa)
        out = s["fak"](q=q, qd=qd, qdd=qdd)
        for jid in range(1, model.njoints):
            n = model.names[jid]
            M = data.oMi[jid]
            assert _rel(out["pose_" + n], M.homogeneous) < TOL
            assert _rel(out["twist_" + n], data.v[jid].vector) < TOL
            assert _rel(out["acc_" + n], data.a[jid].vector) < TOL


@pytest.mark.parametrize("query,policy", [("aba", {"articulated_inertia": "cached"}), ("rnea", {"frame": "root"})])
def test_policies_without_spherical_steps_refused(tmp_path, query, policy):
    f, _m = _model(tmp_path, CHAIN)
    with pytest.raises(ModelError, match="not derived for spherical") as e:
        kinlog.synthesize(f, query=query, policies=policy)
    assert "is a spherical (ball) joint" in str(e.value) and "a policy chose it" in str(e.value)


def test_kernels():
    """dyn2b/spherical.h's ABA kernels against numpy (through libdyn2b.so): U = IA S, D^-1 = (S^T IA S)^-1,
    the reduced inertia IA - U D^-1 U^T and qdd = D^-1 (u - U^T a), S = [I3; 0]."""
    import ctypes
    import subprocess
    from conftest import ROOT
    r = subprocess.run(["make", "-C", str(ROOT / "dyn2b"), "shared"], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    lib = ctypes.CDLL(str(ROOT / "build" / "dyn2b" / "libdyn2b.so"))
    P = ctypes.POINTER(ctypes.c_double)

    def ptr(a):
        return a.ctypes.data_as(P)
    S = np.vstack([np.eye(3), np.zeros((3, 3))])
    for i in range(20):
        g = np.random.default_rng(900 + i)
        A = g.normal(size=(6, 6))
        IA = np.ascontiguousarray(A @ A.T + 0.5 * np.eye(6))
        pA, tau = g.normal(size=6), g.normal(size=3)
        U, Dinv, u = np.empty(18), np.empty(9), np.empty(3)
        lib.dyn2b_aba_project_spherical(ptr(IA), ptr(pA), ptr(tau), ptr(U), ptr(Dinv), ptr(u))
        Un = IA @ S
        np.testing.assert_allclose(U.reshape(3, 6).T, Un, rtol=0, atol=0)
        np.testing.assert_allclose(Dinv.reshape(3, 3), np.linalg.inv(S.T @ IA @ S), rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(u, tau - S.T @ pA, rtol=0, atol=1e-15)
        # identity pose X: the parent receives IA - U D^-1 U^T and pA + Ia c + U D^-1 u unchanged
        X = np.r_[np.eye(3).reshape(-1), 0.0, 0.0, 0.0]
        c, ap = g.normal(size=6), g.normal(size=6)
        IAp, pAp = np.zeros(36), np.zeros(6)
        lib.dyn2b_aba_to_parent_spherical(ptr(X), ptr(IA), ptr(pA), ptr(c), ptr(U), ptr(Dinv), ptr(u),
                                          ptr(IAp), ptr(pAp))
        Ia = IA - Un @ np.linalg.inv(S.T @ IA @ S) @ Un.T
        np.testing.assert_allclose(IAp.reshape(6, 6), Ia, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(pAp, pA + Ia @ c + Un @ np.linalg.solve(S.T @ IA @ S, u), rtol=1e-10, atol=1e-12)
        a, qdd = np.empty(6), np.empty(3)
        lib.dyn2b_aba_accel_spherical(ptr(X), ptr(ap), ptr(c), ptr(U), ptr(Dinv), ptr(u), ptr(a), ptr(qdd))
        a0 = ap + c
        qn = np.linalg.solve(S.T @ IA @ S, u - Un.T @ a0)
        np.testing.assert_allclose(qdd, qn, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(a, a0 + S @ qn, rtol=1e-10, atol=1e-12)
