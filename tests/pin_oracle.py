"""kinlog's RNEA and ABA on a URDF against Pinocchio's buildModelFromUrdf (fixed base), random states.

Shared by tests/test_import_fidelity.py and tests/test_collection.py."""
import numpy as np
import pinocchio as pin

import kinlog


def q_config(model, q):
    """Joint positions in Pinocchio's velocity order as its configuration (continuous joints: cos, sin)."""
    out = []
    for j in range(1, model.njoints):
        x = q[model.joints[j].idx_v:model.joints[j].idx_v + model.joints[j].nv]
        out += [np.cos(x[0]), np.sin(x[0])] if model.joints[j].nq == 2 else list(x)
    return np.array(out)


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
    r = np.random.default_rng(seed)
    err = {"rnea": 0.0, "aba": 0.0}
    for _ in range(states):
        q, qd, qdd = (r.uniform(-np.pi, np.pi, model.nv), r.uniform(-2, 2, model.nv), r.uniform(-5, 5, model.nv))
        lo, hi = model.lowerPositionLimit, model.upperPositionLimit
        for j in range(1, model.njoints):   # prismatic joints inside their limits (finite ones)
            jm = model.joints[j]
            if jm.nq == 1 and np.isfinite(lo[jm.idx_q]) and np.isfinite(hi[jm.idx_q]) and hi[jm.idx_q] > lo[jm.idx_q]:
                q[jm.idx_v] = r.uniform(lo[jm.idx_q], hi[jm.idx_q])
        tau = pin.rnea(model, data, q_config(model, q), qd, qdd)
        k = [np.empty(model.nv) for _ in range(3)]
        for dst, src in zip(k, (q, qd, qdd)):
            dst[p] = src
        if model.nv == 0:     # nothing to compute: no inputs, no outputs
            assert rnea.inputs == [] and aba.inputs == [] and rnea() == {} and aba() == {}
            continue
        out = rnea(q=k[0], qd=k[1], qdd=k[2])["tau"][p]
        err["rnea"] = max(err["rnea"], float(np.max(np.abs(out - tau) / (1 + np.abs(tau)))))
        tk = np.empty(model.nv)
        tk[p] = tau
        acc = aba(q=k[0], qd=k[1], tau=tk)["qdd"][p]
        ref = pin.aba(model, data, q_config(model, q), qd, tau)
        err["aba"] = max(err["aba"], float(np.max(np.abs(acc - ref) / (1 + np.abs(ref)))))
    return err
