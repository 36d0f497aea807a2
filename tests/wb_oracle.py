"""The robots of the whole-body dynamics tests (test_centroidal.py, test_coriolis.py, test_energy.py,
test_impulse.py) and their Pinocchio models: URDF robots with a fixed or a floating base
(buildModelFromUrdf, with pin.JointModelFreeFlyer()), and MJCF models with ball joints built joint by
joint with JointModelSpherical (test_ball_joint.py). Layout maps kinlog's joint arrays to Pinocchio's by
joint name, each joint's slices of q and of v."""
import warnings

import pinocchio as pin
import pytest

import kinlog
from kinlog.base.errors import KinlogWarning
from kinlog.targets import urdf_path

from ball_models import Layout  # noqa: F401 - the whole-body tests' joint layout

# (id, robot, floating base): every robot the issue names, fixed and floating where it floats
URDF_CASES = [("ur5", "ur5", False), ("panda", "panda", False), ("kinova", "kinova", False),
              ("solo12", "solo12", False), ("talos", "talos", False), ("solo12_ff", "solo12", True),
              ("talos_ff", "talos", True)]
BALL_CASES = ["ball_chain", "ball_float"]
# the cases the whole-body tests run: Talos on its floating base only (talos_ff: the same 44-joint tree, its
# fixed-base twin was a tenth of the suite's time over the twelve files that ran both); pin_model keeps both
CASES = [c[0] for c in URDF_CASES if c[0] != "talos"] + BALL_CASES


def pin_model(case, tmp_path_factory=None):
    """(description file, floating base, Pinocchio model) of a case of URDF_CASES or BALL_CASES."""
    for cid, robot, ff in URDF_CASES:
        if cid == case:
            path = urdf_path(robot)
            model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer()) if ff \
                else pin.buildModelFromUrdf(str(path))
            return path, ff, model
    pytest.importorskip("mujoco")
    import test_ball_joint as tb
    f = tmp_path_factory.mktemp(case) / "model.xml"
    f.write_text(tb.CHAIN if case == "ball_chain" else tb.FLOAT)
    return f, False, tb._pinocchio(tb.rigid_body_model(f))


def synthesize(path, ff, query, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", KinlogWarning)       # accepted inertias of the upstream models
        return kinlog.synthesize(path, query=query, floating_base=ff, **kw)

