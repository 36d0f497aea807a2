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
