"""The robots of the whole-body dynamics tests (test_centroidal.py, test_coriolis.py, test_energy.py,
test_impulse.py) and their Pinocchio models: URDF robots with a fixed or a floating base
(buildModelFromUrdf, with pin.JointModelFreeFlyer()), and MJCF models with ball joints built joint by
joint with JointModelSpherical (test_ball_joint.py). Layout maps kinlog's joint arrays to Pinocchio's by
joint name, each joint's slices of q and of v."""
import warnings

import numpy as np
import pinocchio as pin
import pytest

import kinlog
from kinlog.base.errors import KinlogWarning
from kinlog.targets import urdf_path

# (id, robot, floating base): every robot the issue names, fixed and floating where it floats
URDF_CASES = [("ur5", "ur5", False), ("panda", "panda", False), ("kinova", "kinova", False),
              ("solo12", "solo12", False), ("talos", "talos", False), ("solo12_ff", "solo12", True),
              ("talos_ff", "talos", True)]
BALL_CASES = ["ball_chain", "ball_float"]


class Layout:
    """kinlog's q, v (solver.ir["joints"]: each joint's idx_q, nq, idx_v, nv) <-> Pinocchio's, by name."""

    def __init__(self, model, solver):
        joints = solver.ir["joints"]
        assert sorted(j["name"] for j in joints) == sorted(model.names[1:]), "same joints as Pinocchio"
        self.model, self.nq, self.nv = model, model.nq, model.nv
        assert solver.interface["nv"] == model.nv
        self.kinds = [(j["kind"], j["idx_q"], j["nq"]) for j in joints]
        self.kq = solver.interface["nq"]
        self.pv = np.empty(model.nv, int)          # kinlog v index -> Pinocchio's
        self.slices = []
        for j in joints:
            pj = model.joints[model.getJointId(j["name"])]
            assert pj.nv == j["nv"] and (pj.nq == j["nq"] or (pj.nq, j["nq"]) == (2, 1))   # 2: continuous
            self.slices.append((j["idx_q"], j["nq"], pj.idx_q, pj.nq))
            self.pv[j["idx_v"]:j["idx_v"] + j["nv"]] = np.arange(pj.idx_v, pj.idx_v + pj.nv)

    def q_to_pin(self, qk):
        out = np.empty(self.nq)
        for ik, nk, ip, npin in self.slices:
            if (nk, npin) == (1, 2):           # an angle as Pinocchio's continuous joint's (cos, sin)
                out[ip], out[ip + 1] = np.cos(qk[ik]), np.sin(qk[ik])
            else:
                out[ip:ip + npin] = qk[ik:ik + nk]
        return out

    def q_from_pin(self, qp):
        out = np.empty(self.kq)
        for ik, nk, ip, npin in self.slices:
            if (nk, npin) == (1, 2):
                out[ik] = np.arctan2(qp[ip + 1], qp[ip])
            else:
                out[ik:ik + nk] = qp[ip:ip + npin]
        return out

    def v_to_pin(self, vk):
        out = np.empty(self.nv)
        out[self.pv] = vk
        return out

    def v_from_pin(self, vp):
        return vp[self.pv]

    def m_from_pin(self, Mp):
        """A Pinocchio nv x nv matrix in kinlog's rows and columns."""
        return Mp[np.ix_(self.pv, self.pv)]

    def integrate(self, qk, vk):
        """q (+) v, Pinocchio's integrate (the free flyer's and ball joints' exponential map)."""
        return self.q_from_pin(pin.integrate(self.model, self.q_to_pin(qk), self.v_to_pin(vk)))

    def state(self, r):
        """A random kinlog q (unit quaternions for free flyers and ball joints), v and a."""
        q = np.zeros(self.kq)
        for kind, iq, nq in self.kinds:
            if kind in ("free", "spherical"):
                u = r.normal(size=4)
                q[iq + nq - 4:iq + nq] = u / np.linalg.norm(u)
                q[iq:iq + nq - 4] = r.uniform(-1, 1, nq - 4)
            elif nq == 2:                      # a continuous joint as (cos, sin)
                x = r.uniform(-np.pi, np.pi)
                q[iq:iq + 2] = np.cos(x), np.sin(x)
            else:
                q[iq] = r.uniform(-np.pi, np.pi)
        return q, r.uniform(-2, 2, self.nv), r.uniform(-5, 5, self.nv)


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

