"""FPK asked only for link frames: each joint pose is the parent's composed with its constant offset, then
with the joint motion in place (no pose between them), about/along x, y, z, for revolute, continuous
(kinova: cos, sin read from q) and prismatic joints, against Pinocchio's oMi, Pinocchio's q in kinlog's arrays by joint name."""
import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import assert_close, out_name, pin_config, pose44, q_order, rng, write_tree_urdf
from kinlog.targets import urdf_path

pytestmark = pytest.mark.usefixtures("private_cache")


def _link_poses(urdf, name):
    model = pin.buildModelFromUrdf(str(urdf))
    outputs = []
    for j in range(1, model.njoints):
        child = next(f.name for f in model.frames if f.parentJoint == j and f.type == pin.FrameType.BODY)
        outputs.append(("pose", child))
    solver = kinlog.synthesize(urdf, query="fpk", robot=name, outputs=outputs)
    # every pose computed is an output: the joints' parent-side frames are constant offsets, composed in place
    poses = [n for n, v in solver.ir["variables"].items() if v["quantity"] == "pose" and v["role"] != "constant"]
    assert sorted(poses) == sorted(solver.outputs), poses
    return model, solver


@pytest.mark.parametrize("name", ["ur5", "panda", "solo12", "kinova", "tree"])
def test_link_poses(name, tmp_path):
    if name == "tree":
        urdf = tmp_path / "tree.urdf"
        write_tree_urdf(urdf, 40, seed=3)
    else:
        urdf = urdf_path(name)
    model, solver = _link_poses(urdf, name)
    data = model.createData()
    names = [model.names[j] for j in range(1, model.njoints)]
    assert sorted(solver.joints) == sorted(names)
    perm = q_order(model, solver)
    for i in range(50):
        q = pin_config(model, rng(i).uniform(-1.5, 1.5, model.nv))
        k = np.empty_like(q)
        k[perm] = q
        out = solver(q=k)
        pin.forwardKinematics(model, data, q)
        for j in range(1, model.njoints):
            child = next(f.name for f in model.frames if f.parentJoint == j and f.type == pin.FrameType.BODY)
            assert_close(out[out_name("pose", child)], pose44(data.oMi[j]), rtol=0, atol=1e-12, what=f"{name} {child}")
