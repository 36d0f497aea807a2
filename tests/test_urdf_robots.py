"""FVK, FAK and RNEA on real robots from example-robot-data, imported from URDF, against Pinocchio
built from the same URDF (100 random q, qd, qdd; 1e-9 relative). q is Pinocchio's (continuous joints:
cos, sin), in kinlog's arrays by joint name (the identity: kinlog's joint order is Pinocchio's)."""
import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import assert_close, out_name, pin_config, q_order, rng
from kinlog.targets import urdf_path

N = 100
ROBOTS = ["ur5", "panda", "kinova", "solo12", "talos"]



def _child_link(model, j):
    for f in model.frames:
        if f.parentJoint == j and f.type == pin.FrameType.BODY:
            return f.name
    raise AssertionError(f"no body frame for joint {model.names[j]}")


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request):
    name = request.param
    model = pin.buildModelFromUrdf(str(urdf_path(name)))
    solvers = {q: kinlog.synthesize(urdf_path(name), query=q, robot=name) for q in ("fvk", "fak", "rnea")}
    return name, model, solvers


def _perm(model, solver):
    """Index of each Pinocchio velocity coordinate in kinlog's joint arrays."""
    names = [model.names[j] for j in range(1, model.njoints)]
    assert sorted(solver.joints) == sorted(names), "same joints as Pinocchio"
    return np.array([solver.joints.index(n) for n in names])


def _state(model, solver, perm, r):
    """Pinocchio's (q, qd, qdd) and the same in kinlog's arrays."""
    q = pin_config(model, r.uniform(-np.pi, np.pi, model.nv))
    qd, qdd = r.uniform(-2, 2, model.nv), r.uniform(-5, 5, model.nv)
    k = np.empty_like(q), np.empty_like(qd), np.empty_like(qdd)
    for dst, src, p in zip(k, (q, qd, qdd), (q_order(model, solver), perm, perm)):
        dst[p] = src
    return (q, qd, qdd), k


def test_rnea(robot):
    name, model, solvers = robot
    s = solvers["rnea"]
    perm = _perm(model, s)
    data = model.createData()
    for i in range(N):
        (q, qd, qdd), k = _state(model, s, perm, rng(i))
        tau = pin.rnea(model, data, q, qd, qdd)
        out = s(q=k[0], qd=k[1], qdd=k[2])["tau"]
        assert_close(out[perm], tau, rtol=1e-9, atol=1e-9, what=f"{name} RNEA")


def test_fvk_fak(robot):
    name, model, solvers = robot
    fvk, fak = solvers["fvk"], solvers["fak"]
    perm = _perm(model, fak)
    data = model.createData()
    for i in range(N):
        (q, qd, qdd), k = _state(model, fak, perm, rng(500 + i))
        pin.forwardKinematics(model, data, q, qd, qdd)
        v, a = fvk(q=k[0], qd=k[1]), fak(q=k[0], qd=k[1], qdd=k[2])
        for j in range(1, model.njoints):
            link = _child_link(model, j)       # the outputs are named by Pinocchio's frame names
            assert_close(v[out_name("twist", link)], data.v[j].vector, rtol=1e-9, atol=1e-10,
                         what=f"{name} twist {link}")
            assert_close(a[out_name("acc", link)], data.a[j].vector, rtol=1e-9, atol=1e-10, what=f"{name} acc {link}")
            assert_close(a[out_name("pose", link)][:3, 3], data.oMi[j].translation, rtol=1e-9, atol=1e-12,
                         what=f"{name} pose {link}")
