"""kinlog's RNEA and ABA on a URDF against Pinocchio's buildModelFromUrdf (fixed base), random states.

Shared by tests/test_import_fidelity.py and tests/test_collection.py; constraint_dynamics by the hybrid
dynamics tests (tests/test_hybrid.py, tests/test_whole_body_ball.py)."""
import numpy as np
import pinocchio as pin

import kinlog


def q_config(model, x):
    """Pinocchio's configuration with its joints at positions x (in its velocity order): continuous
    joints' entries are (cos, sin) of their angle. kinlog's q is the same vector."""
    out = []
    for j in range(1, model.njoints):
        a = x[model.joints[j].idx_v:model.joints[j].idx_v + model.joints[j].nv]
        out += [np.cos(a[0]), np.sin(a[0])] if model.joints[j].nq == 2 else list(a)
    return np.array(out)


def q_perm(model, solver):
    """Index in kinlog's q of each entry of Pinocchio's q, joint by joint by name (interface.json's layout)."""
    at = {j["joint"]: (j["idx_q"], j["nq"]) for j in solver.interface["layout"]}
    out = []
    for j in range(1, model.njoints):
        if model.joints[j].nq == 0:         # a mimic follower has no coordinates
            continue
        k, n = at[model.names[j]]
        if n != model.joints[j].nq:
            raise AssertionError(f"{model.names[j]}: nq {n} in kinlog, {model.joints[j].nq} in Pinocchio")
        out += range(k, k + n)
    return np.array(out, dtype=int)


def perm(model, solver):
    """Index of each Pinocchio velocity coordinate in kinlog's joint arrays, by the model's own names:
    the identity, since kinlog's joint order is Pinocchio's (rules/joint_order.lp)."""
    names = [model.names[j] for j in range(1, model.njoints) if model.joints[j].nv > 0]
    if solver.joints != names:
        raise AssertionError(f"joints differ from Pinocchio's, in order: kinlog {solver.joints}, Pinocchio {names}")
    return np.array([solver.joints.index(n) for n in names], dtype=int)


def max_rel_errors(path, states=5, seed=0, model=None, **synth):
    """{'rnea': e, 'aba': e}: the largest |kinlog - Pinocchio| / (1 + |Pinocchio|) over random states.
    A robot without joints compares its (empty) outputs."""
    model = model or pin.buildModelFromUrdf(str(path))
    data = model.createData()
    rnea = kinlog.synthesize(path, query="rnea", **synth)
    aba = kinlog.synthesize(path, query="aba", **synth)
    p = perm(model, rnea)
    assert list(perm(model, aba)) == list(p)
    pq = q_perm(model, rnea) if model.nv else np.zeros(0, dtype=int)
    r = np.random.default_rng(seed)
    err = {"rnea": 0.0, "aba": 0.0}
    for _ in range(states):
        x, qd, qdd = (r.uniform(-np.pi, np.pi, model.nv), r.uniform(-2, 2, model.nv), r.uniform(-5, 5, model.nv))
        lo, hi = model.lowerPositionLimit, model.upperPositionLimit
        for j in range(1, model.njoints):   # prismatic joints inside their limits (finite ones)
            jm = model.joints[j]
            if jm.nq == 1 and np.isfinite(lo[jm.idx_q]) and np.isfinite(hi[jm.idx_q]) and hi[jm.idx_q] > lo[jm.idx_q]:
                x[jm.idx_v] = r.uniform(lo[jm.idx_q], hi[jm.idx_q])
        q = q_config(model, x)              # Pinocchio's q, passed to kinlog as it is (by joint name)
        tau = pin.rnea(model, data, q, qd, qdd)
        k = [np.empty(model.nq), np.empty(model.nv), np.empty(model.nv)]
        for dst, src, perm_ in zip(k, (q, qd, qdd), (pq, p, p)):
            dst[perm_] = src
        if model.nv == 0:     # nothing to compute: no inputs, no outputs
            assert rnea.inputs == [] and aba.inputs == [] and rnea() == {} and aba() == {}
            continue
        out = rnea(q=k[0], qd=k[1], qdd=k[2])["tau"][p]
        err["rnea"] = max(err["rnea"], float(np.max(np.abs(out - tau) / (1 + np.abs(tau)))))
        tk = np.empty(model.nv)
        tk[p] = tau
        acc = aba(q=k[0], qd=k[1], tau=tk)["qdd"][p]
        ref = pin.aba(model, data, q, qd, tau)
        err["aba"] = max(err["aba"], float(np.max(np.abs(acc - ref) / (1 + np.abs(ref)))))
    return err


def constraint_dynamics(model, data, q, qd, tau, contacts):
    """(qdd, lambda_c) of pinocchio.constraintDynamics with one RigidConstraintModel per (frame name,
    "6d" | "3d"): LOCAL, zero Baumgarte gains and desired acceleration (the defaults); exact solve (no
    proximal iterations)."""
    models, datas = pin.StdVec_RigidConstraintModel(), pin.StdVec_RigidConstraintData()
    for name, kind in contacts:
        fr = model.frames[model.getFrameId(name)]
        kind = pin.ContactType.CONTACT_6D if kind == "6d" else pin.ContactType.CONTACT_3D
        cm = pin.RigidConstraintModel(kind, model, fr.parentJoint, fr.placement, pin.ReferenceFrame.LOCAL)
        assert cm.m_baumgarte_parameters.Kp == 0.0 and cm.m_baumgarte_parameters.Kd == 0.0
        assert not np.any(cm.desired_contact_acceleration.vector)
        models.append(cm)
        datas.append(cm.createData())
    pin.initConstraintDynamics(model, data, models, datas)
    qdd = pin.constraintDynamics(model, data, q, qd, tau, models, datas, pin.ProximalSettings(1e-14, 0.0, 1))
    return qdd, data.lambda_c.copy()
