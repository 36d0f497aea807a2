"""The robots of the whole-body kinematics tests (test_jacobian_dot.py, test_frame_derivatives.py) with
their Pinocchio models and a few frames each: URDF robots with a fixed or a floating base
(buildModelFromUrdf, with pin.JointModelFreeFlyer() and gravity -9.81 z as kinlog's floating base), and
dm_control's humanoid with ball joints (tests/ball_models.py). ball_models.Layout maps the joint arrays."""
import numpy as np
import pinocchio as pin

import ball_models as balls
from kinlog.targets import urdf_path

# (id, robot, floating base, frames by name: tool frames, feet, a link partway along a chain)
URDF_CASES = [("ur5", "ur5", False, ["tool0", "wrist_2_link"]),
              ("panda", "panda", False, ["panda_hand_tcp", "panda_leftfinger", "panda_link4"]),
              ("kinova", "kinova", False, ["j2s6s200_end_effector", "j2s6s200_link_finger_tip_1"]),
              ("solo12", "solo12", False, ["FL_FOOT", "HR_FOOT"]),
              ("talos", "talos", False, ["left_sole_link", "gripper_right_base_link", "head_2_link"]),
              ("solo12_ff", "solo12", True, ["FL_FOOT", "HR_FOOT", "base_link"]),
              ("talos_ff", "talos", True, ["left_sole_link", "gripper_right_base_link"])]
BALL_CASES = [("humanoid", "humanoid", False, ["left_hand", "right_foot", "head"])]
# Talos on its floating base only (talos_ff: the same tree; the fixed-base twin doubled its cost)
CASES = [c[0] for c in URDF_CASES + BALL_CASES if c[0] != "talos"]


class Case:
    """One robot: its description file, floating base, Pinocchio model and frames."""

    def __init__(self, case, tmp_path_factory):
        for cid, robot, ff, frames in URDF_CASES + BALL_CASES:
            if cid == case:
                break
        else:
            raise KeyError(case)
        self.name, self.floating, self.frames = case, ff, frames
        if (cid, robot, ff, frames) in BALL_CASES:
            self.path = balls.write_model(robot, tmp_path_factory.mktemp(case))
            self.model = balls.pinocchio_model(balls.rigid_body_model(self.path))
        else:
            self.path = urdf_path(robot)
            self.model = pin.buildModelFromUrdf(str(self.path), pin.JointModelFreeFlyer()) if ff \
                else pin.buildModelFromUrdf(str(self.path))
        self.data = self.model.createData()
        self.layout = None

    def synthesize(self, query, **kw):
        s = balls.synthesize(self.path, query, floating_base=self.floating, **kw)
        if self.layout is None:
            self.layout = balls.Layout(self.model, s)
        return s

    def frame_id(self, name):
        fid = self.model.getFrameId(name)
        assert fid < self.model.nframes, f"{self.name}: Pinocchio has no frame {name}"
        return fid

    def states(self, seed, n=3):
        r = np.random.default_rng(seed)
        return [self.layout.state(r) for _ in range(n)]

    def to_pin(self, q, v=None, a=None):
        L = self.layout
        return (L.q_to_pin(q),) + tuple(L.v_to_pin(x) for x in (v, a) if x is not None)


def output_of(solver, term, frame):
    """The name of `solver`'s output term(F) for the frame F named `frame` (the output variable's term
    names the frame's IRI, which ends in the link's name and /root or -root)."""
    hits = [n for n, v in solver.ir["variables"].items() if v["role"] == "output"
            and v["term"].startswith(f'{term}("')
            and v["term"].rstrip('")').endswith((f"/{frame}/root", f"{frame}-root", f"/{frame}"))]
    assert len(hits) == 1, f"{solver.name}: {term} of {frame}: {hits} of {sorted(solver.outputs)}"
    return hits[0]


def output_terms(solver):
    """The sorted function names of the solver's output terms (jac, jac_dot, ...)."""
    return sorted(v["term"].split("(")[0] for v in solver.ir["variables"].values() if v["role"] == "output")


def rel_error(actual, expected):
    """max |actual - expected| relative to the larger of 1 and the largest |expected| entry."""
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    return float(np.max(np.abs(actual - expected))) / max(1.0, float(np.max(np.abs(expected))))
