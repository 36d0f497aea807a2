"""FPK asked only for link frames: joint poses fused with their constant offsets (literals) and the
joint motion about/along x, y, z, for revolute and prismatic joints, against Pinocchio's oMi."""
import sys

import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import ROOT, assert_close, pose44, q_pin, rng
from kinlog.targets import urdf_path

sys.path.insert(0, str(ROOT / "bench"))
from gentree import write_tree_urdf  # noqa: E402  (random trees: x/y/z/unaligned axes, prismatic joints)

pytestmark = pytest.mark.usefixtures("private_cache")


def _link_poses(urdf, name):
    model = pin.buildModelFromUrdf(str(urdf))
    solver0 = kinlog.synthesize(urdf, query="fpk", robot=name)
    links = sorted(n for n in solver0.outputs if n.endswith("_root") and not n.endswith("joint_root"))
    base = solver0.ir["joints"][0]["iri"].rsplit("joint/", 1)[0]
    outputs = []
    for j in range(1, model.njoints):
        child = next(f.name for f in model.frames if f.parentJoint == j and f.type == pin.FrameType.BODY)
        outputs.append(("pose", f"{base}link/{child}/root"))
    solver = kinlog.synthesize(urdf, query="fpk", robot=name, outputs=outputs)
    assert len(solver.ir["schedule"]) < len(solver0.ir["schedule"]) and links
    return model, solver


@pytest.mark.parametrize("name", ["ur5", "panda", "solo12", "tree"])
def test_link_poses(name, tmp_path):
    if name == "tree":
        urdf = tmp_path / "tree.urdf"
        write_tree_urdf(urdf, 40, seed=3)
    else:
        urdf = urdf_path(name)
    model, solver = _link_poses(urdf, name)
    data = model.createData()
    names = [model.names[j] for j in range(1, model.njoints)]
    perm = np.array([solver.joints.index(n) for n in names])
    for i in range(50):
        q = rng(i).uniform(-1.5, 1.5, model.nv)
        k = np.empty_like(q)
        k[perm] = q
        out = solver(q=k)
        pin.forwardKinematics(model, data, q_pin(model, q))
        for j in range(1, model.njoints):
            child = next(f.name for f in model.frames if f.parentJoint == j and f.type == pin.FrameType.BODY)
            key = next(n for n in out if n.endswith(f"{child}_root"))
            assert_close(out[key], pose44(data.oMi[j]), rtol=0, atol=1e-12, what=f"{name} {child}")
