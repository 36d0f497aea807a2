"""Cooperative closed chains: a box (a free-flying rigid body) held by two arms of a system, by welds or
point contacts (rules/grasps.lp). Forward dynamics (query aba) gives qdd and each grasp's wrench;
inverse dynamics (query rnea, rules/grasp_inverse.lp) the joint torques for a desired motion, the
box's wrench shared by the grasps (minimum norm plus the internal wrenches asked for).

Oracles, on random states of the grasps' manifold (tests/system_oracle.py project) moving as the
grasps allow: Pinocchio's constraintDynamics with 6D / 3D RigidConstraintModels between each end
effector and the box (zero Baumgarte gains); a numpy KKT solve over Pinocchio's M, h and frame
Jacobians; and the box's own Newton-Euler equation, which the grasp wrenches must satisfy."""
import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import DATA, GEN3, ROOT, assert_close, rng
from kinlog.targets import urdf_path
from system_oracle import PinSystem, consistent_velocity, constraint_models, grasp_constraints, project

DUAL = ROOT / "models" / "dual-arm"
BOX = [0.5, 0.0, 1.0, 0.0, 0.0, 0.1]
N = 12


class Carry:
    """base + two arms + the box (floating), the box's handles held by the arms' end effectors."""

    def __init__(self, kind, left, right, pin_left, pin_right, seeds):
        self.kind = kind
        ee = {"left": left[1], "right": right[1]}
        self.grasps = [(kind, f"{side}/{ee[side]}", f"box/{side}_handle") for side in ("left", "right")]
        self.spec = kinlog.system({"base": DUAL / "base.urdf", "left": (left[0], None, "base/mount_left"),
                                   "right": (right[0], None, "base/mount_right"),
                                   "box": kinlog.Instance(DUAL / "box.urdf", BOX, floating=True)},
                                  grasps=self.grasps)
        box = pin.buildModelFromUrdf(str(DUAL / "box.urdf"), pin.JointModelFreeFlyer())
        self.pin = PinSystem([("base", pin.buildModelFromUrdf(str(DUAL / "base.urdf")), None, None, False),
                              ("left", pin_left, "base/mount_left", None, False),
                              ("right", pin_right, "base/mount_right", None, False),
                              ("box", box, None, BOX, True)])
        self.cms, self.cds = constraint_models(self.pin, self.grasps)
        m = self.pin.model
        q0 = pin.neutral(m)
        for side, seed in zip(("left", "right"), seeds):
            for k, x in enumerate(seed):
                jm = m.joints[m.getJointId(f"{side}/{pin_joint_names(m, side)[k]}")]
                q0[jm.idx_q] = x
        self.q0 = project(self.pin, self.cms, self.cds, q0)
        assert self.q0 is not None, "no grasping configuration near the seed"
        self.fd = kinlog.synthesize(self.spec, query="aba")
        self.id = kinlog.synthesize(self.spec, query="rnea")

    def states(self, n, seed):
        """n (q, v, tau) on the manifold, moving as the grasps allow, with random joint torques."""
        r, m, out = rng(seed), self.pin.model, []
        while len(out) < n:
            q = project(self.pin, self.cms, self.cds, pin.integrate(m, self.q0, r.uniform(-0.25, 0.25, m.nv)))
            if q is None:
                continue
            v = consistent_velocity(self.pin, self.grasps, q, r)
            tau = r.uniform(-4, 4, m.nv)
            tau[m.joints[m.getJointId("box/root_joint")].idx_v:][:6] = 0.0       # nothing drives the box
            out.append((q, v, tau))
        return out

    def inverse(self, q, v, qdd, internal):
        P, s = self.pin, self.id
        out = s(q=P.q_kinlog(s, q), qd=P.v_kinlog(s, v), qdd=P.v_kinlog(s, qdd),
                **{f"grasp_internal_{side}": internal[side] for side in ("left", "right")})
        return P.v_pin(s, out["tau"]), {side: out[f"grasp_wrench_{side}"] for side in ("left", "right")}

    def kinlog(self, q, v, tau):
        P, s = self.pin, self.fd
        out = s(q=P.q_kinlog(s, q), qd=P.v_kinlog(s, v), tau=P.v_kinlog(s, tau))
        return P.v_pin(s, out["qdd"]), {side: out[f"grasp_wrench_{side}"] for side in ("left", "right")}


def pin_joint_names(m, side):
    return [m.names[j].split("/", 1)[1] for j in range(1, m.njoints) if m.names[j].startswith(side + "/")]


@pytest.fixture(scope="module")
def weld():
    """The same model twice (the Gen3 URDF), welded to the box."""
    gen3 = pin.buildModelFromUrdf(str(DATA / "gen3.urdf"))
    bent = [0.0, 0.6, 0.0, 1.8, 0.0, 0.8, 0.0]
    return Carry("weld", (DATA / "gen3.urdf", "link7"), (DATA / "gen3.urdf", "link7"), gen3, gen3, (bent, bent))


@pytest.fixture(scope="module")
def point():
    """Two different models (the Gen3 from JSON-LD, the Panda from URDF), by point contacts."""
    gen3 = pin.buildModelFromUrdf(str(DATA / "gen3.urdf"))
    panda = pin.buildModelFromUrdf(str(urdf_path("panda")))
    return Carry("point", (GEN3, "link7"), (urdf_path("panda"), "panda_hand"), gen3, panda,
                 ([0.0, 0.6, 0.0, 1.8, 0.0, 0.8, 0.0], [0.0, 0.3, 0.0, -1.8, 0.0, 2.0, 0.8, 0.02, 0.02]))


def _wrench(kinlog_wrench):
    """kinlog's [torque; force] as Pinocchio's [force; torque]."""
    w = np.asarray(kinlog_wrench)
    return np.concatenate([w[3:], w[:3]])


@pytest.mark.parametrize("case", ["weld", "point"])
def test_forward_dynamics_equals_pinocchios_constraint_dynamics(case, request):
    c = request.getfixturevalue(case)
    m, d = c.pin.model, c.pin.data
    assert c.fd.joints[-1] == "box/root_joint" and c.fd.joints[0] == "left/joint1"
    for q, v, tau in c.states(N, 1):
        a = pin.constraintDynamics(m, d, q, v, tau, c.cms, c.cds)
        qdd, w = c.kinlog(q, v, tau)
        assert_close(qdd, a, rtol=1e-9, atol=1e-8, what=f"{case} qdd")
        for side, cd in zip(("left", "right"), c.cds):
            lam = _wrench(w[side])
            if case == "point":
                assert np.all(w[side][:3] == 0.0), "a point contact passes no torque"
                lam = lam[:3]
            assert_close(lam, cd.contact_force.vector[:lam.size], rtol=1e-8, atol=1e-7, what=f"{case} {side} wrench")


@pytest.mark.parametrize("case", ["weld", "point"])
def test_forward_dynamics_equals_a_kkt_solve(case, request):
    """[M -Jc^T; Jc 0] [qdd; lambda] = [tau - h; gamma], Jc the relative Jacobian of the box's handle
    w.r.t. the end effector (rows [linear; angular]; a point contact's linear rows), gamma its drift."""
    c = request.getfixturevalue(case)
    m, d = c.pin.model, c.pin.data
    for q, v, tau in c.states(N, 2):
        Jc, gamma = grasp_constraints(c.pin, c.grasps, q, v)
        M = pin.crba(m, d, q)
        M = np.triu(M) + np.triu(M, 1).T
        h = pin.nonLinearEffects(m, d, q, v)
        k = Jc.shape[0]
        sol = np.linalg.solve(np.block([[M, -Jc.T], [Jc, np.zeros((k, k))]]), np.concatenate([tau - h, gamma]))
        qdd, w = c.kinlog(q, v, tau)
        assert_close(qdd, sol[:m.nv], rtol=1e-9, atol=1e-8, what=f"{case} qdd vs KKT")
        lam = np.concatenate([_wrench(w[s])[:k // 2] for s in ("left", "right")])
        assert_close(lam, sol[m.nv:], rtol=1e-8, atol=1e-7, what=f"{case} wrenches vs KKT")


@pytest.mark.parametrize("case", ["weld", "point"])
def test_grasp_wrenches_are_the_boxs_newton_euler(case, request):
    """sum of the handles' wrenches on the box (moved to the box's frame) = I (a - g) + v x* I v."""
    c = request.getfixturevalue(case)
    m, d = c.pin.model, c.pin.data
    box = m.getJointId("box/root_joint")
    jm = m.joints[box]
    inertia = m.inertias[box]
    for q, v, tau in c.states(N, 3):
        qdd, w = c.kinlog(q, v, tau)
        pin.forwardKinematics(m, d, q)
        pin.updateFramePlacements(m, d)
        vb, ab = pin.Motion(v[jm.idx_v:jm.idx_v + 6]), pin.Motion(qdd[jm.idx_v:jm.idx_v + 6])
        g = pin.Motion(d.oMi[box].rotation.T @ m.gravity.linear, np.zeros(3))
        need = inertia * (ab - g) + vb.cross(inertia * vb)
        total = np.zeros(6)
        for side in ("left", "right"):
            handle = m.frames[m.getFrameId(f"box/{side}_handle")].placement     # in the box's joint frame
            total += handle.act(pin.Force(_wrench(w[side]))).vector
        assert_close(total, need.vector, rtol=1e-9, atol=1e-8, what=f"{case} Newton-Euler of the box")


def test_fpk_checks_the_grasps(weld):
    """FPK's loop errors of the welds: zero on the manifold; off it, the handle-to-end-effector gap and
    the rotation between the frames (in the world's axes)."""
    c = weld
    fpk = kinlog.synthesize(c.spec, query="fpk")
    m, d = c.pin.model, c.pin.data
    keys = {side: next(n for n in fpk.outputs if n.startswith("loop_error") and n.endswith(side))
            for side in ("left", "right")}
    q, _v, _t = c.states(1, 4)[0]
    out = fpk(q=c.pin.q_kinlog(fpk, q))
    for side in ("left", "right"):
        assert np.max(np.abs(out[keys[side]])) < 1e-10, out[keys[side]]
    q = pin.integrate(m, q, rng(5).uniform(-0.1, 0.1, m.nv))
    out = fpk(q=c.pin.q_kinlog(fpk, q))
    pin.framesForwardKinematics(m, d, q)
    for side in ("left", "right"):
        Mo, Mw = d.oMf[m.getFrameId(f"box/{side}_handle")], d.oMf[m.getFrameId(f"{side}/link7")]
        A = Mw.rotation @ Mo.rotation.T
        mis = 0.5 * np.array([A[2, 1] - A[1, 2], A[0, 2] - A[2, 0], A[1, 0] - A[0, 1]])
        assert_close(out[keys[side]], np.concatenate([mis, Mo.translation - Mw.translation]), rtol=1e-9,
                     atol=1e-12, what=f"loop error {side}")


def test_the_default_solve_is_cholesky(weld):
    solve = [c for c in weld.fd.ir["closures"].values() if c["operator"] == "constraint_solve"]
    assert len(solve) == 1 and solve[0]["variant"]["method"] == "spd" and solve[0]["variant"]["m"] == 12


@pytest.mark.parametrize("case", ["weld", "point"])
def test_inverse_dynamics_inverts_forward_dynamics(case, request):
    """With forward dynamics' grasp wrenches as the internal ones asked for, inverse dynamics at its
    qdd gives back the torques and the wrenches (they are the distribution plus an internal part), and
    nothing left on the box's free flyer."""
    c = request.getfixturevalue(case)
    m = c.pin.model
    box = m.joints[m.getJointId("box/root_joint")].idx_v
    for q, v, tau in c.states(N, 6):
        qdd, w = c.kinlog(q, v, tau)
        tau_id, w_id = c.inverse(q, v, qdd, w)
        assert_close(tau_id, tau, rtol=1e-9, atol=1e-9, what=f"{case} torques")
        assert np.max(np.abs(tau_id[box:box + 6])) < 1e-9, "the grasps carry the box"
        for side in ("left", "right"):
            assert_close(w_id[side], w[side], rtol=1e-9, atol=1e-9, what=f"{case} {side} wrench")


def _grasp_matrix(c):
    """Each handle's wrench ([force; torque] in its frame) moved to the box's frame, side by side."""
    m = c.pin.model
    return np.hstack([m.frames[m.getFrameId(f"box/{side}_handle")].placement.toActionMatrixInverse().T
                      for side in ("left", "right")])


@pytest.mark.parametrize("case", ["weld", "point"])
def test_inverse_dynamics_minimum_norm_and_squeeze(case, request):
    """Without internal wrenches: tau = M qdd + h - Jc^T lambda (numpy), the box's Newton-Euler holds, and
    lambda is the minimum-norm one (no part in G's null space). A squeeze along the handles' z axes
    (into the box) is internal: it adds to lambda as it is and to tau as -Jc^T squeeze."""
    c = request.getfixturevalue(case)
    m, d = c.pin.model, c.pin.data
    G = _grasp_matrix(c)
    carried = [k for k in range(12) if c.kind == "weld" or k % 6 < 3]
    G = G[:, carried]
    null = np.linalg.svd(G)[2][np.linalg.matrix_rank(G):]
    zero = {side: np.zeros(6) for side in ("left", "right")}
    squeeze = {side: np.array([0, 0, 0, 0, 0, 15.0]) for side in ("left", "right")}
    for q, v, tau in c.states(N, 7):
        qdd, _w = c.kinlog(q, v, tau)
        tau0, w0 = c.inverse(q, v, qdd, zero)
        lam = np.concatenate([_wrench(w0[s]) for s in ("left", "right")])[carried]
        assert np.max(np.abs(null @ lam)) < 1e-9 * (1 + np.max(np.abs(lam))), "minimum norm"
        Jc, _gamma = grasp_constraints(c.pin, c.grasps, q, v)
        M = pin.crba(m, d, q)
        M = np.triu(M) + np.triu(M, 1).T
        h = pin.nonLinearEffects(m, d, q, v)
        assert_close(tau0, M @ qdd + h - Jc.T @ lam, rtol=1e-9, atol=1e-9, what=f"{case} tau = M qdd + h - Jc^T lambda")
        tau1, w1 = c.inverse(q, v, qdd, squeeze)
        for side in ("left", "right"):
            assert_close(w1[side], w0[side] + squeeze[side], rtol=1e-9, atol=1e-9, what=f"{case} squeeze {side}")
        sq = np.concatenate([_wrench(squeeze[s]) for s in ("left", "right")])[carried]
        assert_close(tau1, tau0 - Jc.T @ sq, rtol=1e-9, atol=1e-9, what=f"{case} squeeze torques")


@pytest.fixture(scope="module")
def weld_kkt(weld):
    return kinlog.synthesize(weld.spec, query="aba", policies={"closed_chain": "kkt"})


def test_the_kkt_policy_gives_the_same_dynamics(weld, weld_kkt):
    """closed_chain=kkt (the Schur complement of the KKT system, M^-1 from the CRBA) against the default
    hybrid sweeps and Pinocchio's constraintDynamics."""
    assert weld_kkt.ir["policies"] == {**weld_kkt.ir["policies"], "closed_chain": "kkt"}
    ops = {c["operator"] for c in weld_kkt.ir["closures"].values()}
    assert "kkt_solve" in ops and "constraint_solve" not in ops
    m, d = weld.pin.model, weld.pin.data
    P, s = weld.pin, weld_kkt
    for q, v, tau in weld.states(N, 8):
        out = s(q=P.q_kinlog(s, q), qd=P.v_kinlog(s, v), tau=P.v_kinlog(s, tau))
        a = pin.constraintDynamics(m, d, q, v, tau, weld.cms, weld.cds)
        assert_close(P.v_pin(s, out["qdd"]), a, rtol=1e-9, atol=1e-8, what="kkt qdd")
        qdd, w = weld.kinlog(q, v, tau)
        for side in ("left", "right"):
            assert_close(out[f"grasp_wrench_{side}"], w[side], rtol=1e-8, atol=1e-7, what=f"kkt {side} wrench")


def test_an_arm_welded_to_a_fixed_object():
    """The object mounted rigidly (on the world): its grasp's side sits at the root, the arm's 7 joints
    keep one degree of freedom; against constraintDynamics."""
    arm_pose = [0.0, 0.25, 0.6, 0.0, 0.0, 0.0]
    spec = kinlog.system({"left": (DATA / "gen3.urdf", arm_pose), "box": (DUAL / "box.urdf", BOX)},
                         grasps=[("weld", "left/link7", "box/left_handle")])
    fd = kinlog.synthesize(spec, query="aba")
    grasps = [("weld", "left/link7", "box/left_handle")]
    S = PinSystem([("left", pin.buildModelFromUrdf(str(DATA / "gen3.urdf")), None, arm_pose, False),
                   ("box", pin.buildModelFromUrdf(str(DUAL / "box.urdf")), None, BOX, False)])
    cms, cds = constraint_models(S, grasps)
    m, d = S.model, S.data
    q0 = pin.neutral(m)
    q0[:7] = [0.0, 0.6, 0.0, 1.8, 0.0, 0.8, 0.0]
    q0 = project(S, cms, cds, q0)
    r = rng(9)
    for _ in range(N):
        q = project(S, cms, cds, pin.integrate(m, q0, r.uniform(-0.2, 0.2, m.nv)))
        if q is None:
            continue
        v, tau = consistent_velocity(S, grasps, q, r), r.uniform(-3, 3, m.nv)
        a = pin.constraintDynamics(m, d, q, v, tau, cms, cds)
        out = fd(q=S.q_kinlog(fd, q), qd=S.v_kinlog(fd, v), tau=S.v_kinlog(fd, tau))
        assert_close(S.v_pin(fd, out["qdd"]), a, rtol=1e-9, atol=1e-8, what="qdd")
        assert_close(_wrench(out["grasp_wrench_left"]), cds[0].contact_force.vector, rtol=1e-8, atol=1e-7,
                     what="wrench")


def test_the_one_direction_at_a_time_path(weld, tmp_path):
    """Grasps beside a joint loop or an acceleration constraint go through drivers.lp one row at a time
    (grasp_blocks.lp's condition); forced here by its guard fact on the weld system, the same dynamics."""
    from kinlog import pipeline, systems
    from kinlog.api import Solver
    from kinlog.translator.tables import Source
    files, _origins = systems.compose(weld.spec, tmp_path / "model")
    query = pipeline.named_query(tmp_path / "aba.jsonld", "aba", files, default_gravity=True)

    def scalar_path(_loaded, facts):
        facts.add(Source("test", "", "", ""), "blocks_unsupported")
    syn = pipeline.synthesize(files, query, robot="scalar", query="aba", fact_hooks=(scalar_path,))
    ops = {c["operator"] for c in syn.ir["closures"].values()}
    assert "constraint_coupling" in ops and "block_coupling" not in ops
    pipeline.write_outputs(syn, tmp_path / "solver")
    s, P = Solver(tmp_path / "solver"), weld.pin
    for q, v, tau in weld.states(4, 10):
        out = s(q=P.q_kinlog(s, q), qd=P.v_kinlog(s, v), tau=P.v_kinlog(s, tau))
        qdd, w = weld.kinlog(q, v, tau)
        assert_close(P.v_pin(s, out["qdd"]), qdd, rtol=1e-9, atol=1e-8, what="one row at a time: qdd")
        assert_close(out["grasp_wrench_left"], w["left"], rtol=1e-8, atol=1e-7, what="one row at a time: wrench")
