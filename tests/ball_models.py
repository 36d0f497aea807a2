"""Models with ball (spherical) joints for the whole-body kinematics tests, and their Pinocchio models.

- "humanoid": dm_control's suite humanoid (MJCF through MuJoCo's compiler) with its abdomen, hips and
  shoulders as ball joints (each pair or triple of hinges at one anchor made one ball joint; the second
  ankle hinge dropped, so that every body has one joint at most), on its free joint.
- "chain", "float": test_ball_joint.py's models (ball joints between hinges; under a free body).

The Pinocchio model is built joint by joint from MuJoCo's compiled numbers (pin.JointModelSpherical,
JointModelRevoluteUnaligned, JointModelFreeFlyer; bodies without a joint welded to their parent's), with a
BODY frame per body under its MJCF name; check_against_mujoco() confirms it is MuJoCo's robot (mj_rne).
Layout maps kinlog's joint arrays to Pinocchio's by joint name (each joint's slices of q and v)."""
import re
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest

import kinlog
from kinlog.base.errors import KinlogWarning

mujoco = pytest.importorskip("mujoco")
pin = pytest.importorskip("pinocchio")
FREE, BALL, HINGE = (int(mujoco.mjtJoint.mjJNT_FREE), int(mujoco.mjtJoint.mjJNT_BALL),
                     int(mujoco.mjtJoint.mjJNT_HINGE))
MODELS = ("humanoid", "chain", "float")


def humanoid_text():
    """dm_control's humanoid.xml with ball joints (see the module's docstring); its includes resolve
    against a copy of the suite's common/ folder next to the file written (write_model)."""
    dm_control = pytest.importorskip("dm_control")
    t = (Path(dm_control.__file__).parent / "suite" / "humanoid.xml").read_text()
    t = re.sub(r"<actuator>.*?</actuator>", "", t, flags=re.S)         # motors of the merged hinges
    t = re.sub(r'<joint name="abdomen_z"[^>]*/>', '<joint name="abdomen" type="ball" pos="0 0 .065"/>', t)
    t = re.sub(r'<joint name="abdomen_y"[^>]*/>', "", t)
    for side in ("right", "left"):
        t = re.sub(rf'<joint name="{side}_hip_x"[^>]*/>', f'<joint name="{side}_hip" type="ball"/>', t)
        t = re.sub(rf'<joint name="{side}_hip_[yz]"[^>]*/>', "", t)
        t = re.sub(rf'<joint name="{side}_shoulder1"[^>]*/>', f'<joint name="{side}_shoulder" type="ball"/>', t)
        t = re.sub(rf'<joint name="{side}_shoulder2"[^>]*/>', "", t)
        t = re.sub(rf'<joint name="{side}_ankle_x"[^>]*/>', "", t)
    assert t.count('type="ball"') == 5
    return t


def write_model(name, directory):
    """The MJCF file of model `name` written into `directory`."""
    directory = Path(directory)
    if name == "humanoid":
        import dm_control
        common = directory / "common"
        if not common.exists():
            shutil.copytree(Path(dm_control.__file__).parent / "suite" / "common", common)
        text = humanoid_text()
    else:
        import test_ball_joint as tb
        text = tb.CHAIN if name == "chain" else tb.FLOAT
    f = directory / f"ball_{name}.xml"
    f.write_text(text)
    return f


def rigid_body_model(path):
    from mj_oracle import rigid_body_model as rb
    return rb(path)


def _rot(quat_wxyz):
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, np.asarray(quat_wxyz, float))
    return R.reshape(3, 3)


def _se3(R, p):
    return pin.SE3(np.asarray(R, float), np.asarray(p, float))


def _axis_angle(a, angle):
    return pin.AngleAxis(angle, np.asarray(a, float) / np.linalg.norm(a)).matrix()


def pinocchio_model(m):
    """MuJoCo's compiled model m as a Pinocchio model: one joint per body with one (a body without a
    joint welded to its parent's joint), a BODY frame per body named as in the MJCF."""
    model = pin.Model()
    model.gravity = pin.Motion(np.asarray(m.opt.gravity, float), np.zeros(3))
    jid, place = {0: 0}, {0: pin.SE3.Identity()}    # body -> (the joint moving it, its frame in the joint's)
    for b in range(1, m.nbody):
        parent = int(m.body_parentid[b])
        T = place[parent] * _se3(_rot(m.body_quat[b]), m.body_pos[b])
        n = int(m.body_jntnum[b])
        assert n <= 1, "one joint per body"
        if n == 0:
            jid[b], place[b] = jid[parent], T
        else:
            j = int(m.body_jntadr[b])
            name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j)
            p = np.asarray(m.jnt_pos[j], float)
            if m.jnt_type[j] == FREE:
                assert parent == 0
                jm, at, p = pin.JointModelFreeFlyer(), pin.SE3.Identity(), np.zeros(3)
            elif m.jnt_type[j] == BALL:
                jm, at = pin.JointModelSpherical(), T * _se3(np.eye(3), p)
            else:
                assert m.jnt_type[j] == HINGE
                a = np.asarray(m.jnt_axis[j], float)
                ref = float(m.qpos0[m.jnt_qposadr[j]])
                jm, at = pin.JointModelRevoluteUnaligned(a), T * _se3(_axis_angle(a, -ref), p)
            jid[b] = model.addJoint(jid[parent], jm, at, name)
            place[b] = _se3(np.eye(3), -p)
        inertia = pin.Inertia(float(m.body_mass[b]), np.asarray(m.body_ipos[b], float),
                              _rot(m.body_iquat[b]) @ np.diag(m.body_inertia[b]) @ _rot(m.body_iquat[b]).T)
        model.appendBodyToJoint(jid[b], inertia, place[b])
        model.addFrame(pin.Frame(mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b), jid[b], place[b],
                                 pin.FrameType.BODY))
    return model


def body_names(m):
    return [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b) for b in range(1, m.nbody)]


def check_against_mujoco(m, model, states=2, seed=0):
    """The largest relative difference of Pinocchio's RNEA on `model` from MuJoCo's mj_rne on m (the
    oracle's oracle): both see the same robot."""
    from mj_oracle import dynamics
    d, data = mujoco.MjData(m), model.createData()
    r, err = np.random.default_rng(seed), 0.0
    for _ in range(states):
        q = m.qpos0.copy()
        for j in range(m.njnt):
            a = m.jnt_qposadr[j]
            if m.jnt_type[j] == FREE:
                u = r.normal(size=4)
                q[a:a + 3], q[a + 3:a + 7] = r.uniform(-1, 1, 3), u / np.linalg.norm(u)
            elif m.jnt_type[j] == BALL:
                u = r.normal(size=4)
                q[a:a + 4] = u / np.linalg.norm(u)
            else:
                q[a] = r.uniform(-1, 1)
        qd, qdd = r.uniform(-2, 2, m.nv), r.uniform(-3, 3, m.nv)
        tau, _acc = dynamics(m, d, q, qd, qdd)
        pq, pv, pa, ptau = [], [], [], []
        for j in range(m.njnt):       # MuJoCo's layout as Pinocchio's (test_mjcf_free.py's conversion)
            a, v = m.jnt_qposadr[j], m.jnt_dofadr[j]
            if m.jnt_type[j] == FREE:
                R = _rot(q[a + 3:a + 7])
                w, vb = qd[v + 3:v + 6], R.T @ qd[v:v + 3]
                pq += list(q[a:a + 3]) + list(q[a + 4:a + 7]) + [q[a + 3]]
                pv += list(vb) + list(w)
                pa += list(R.T @ qdd[v:v + 3] - np.cross(w, vb)) + list(qdd[v + 3:v + 6])
                ptau += list(R.T @ tau[v:v + 3]) + list(tau[v + 3:v + 6])
            elif m.jnt_type[j] == BALL:
                pq += list(q[a + 1:a + 4]) + [q[a]]
                pv, pa, ptau = pv + list(qd[v:v + 3]), pa + list(qdd[v:v + 3]), ptau + list(tau[v:v + 3])
            else:
                pq, pv, pa, ptau = pq + [q[a]], pv + [qd[v]], pa + [qdd[v]], ptau + [tau[v]]
        got = pin.rnea(model, data, np.array(pq), np.array(pv), np.array(pa))
        err = max(err, float(np.max(np.abs(got - ptau) / (1 + np.abs(ptau)))))
    return err


class Layout:
    """kinlog's q, v (solver.ir["joints"]: each joint's idx_q, nq, idx_v, nv) <-> Pinocchio's, by name."""

    def __init__(self, model, solver):
        joints = solver.ir["joints"]
        movable = [j for j in joints if "mimics" not in j]
        names = [model.names[i] for i in range(1, model.njoints) if model.joints[i].nv > 0]
        assert sorted(j["name"] for j in movable) == sorted(names), "same joints as Pinocchio"
        self.model, self.nq, self.nv = model, model.nq, model.nv
        self.kq, self.kv = solver.interface["nq"], solver.interface["nv"]
        assert self.kv == model.nv
        self.kinds = [(j["kind"], j["idx_q"], j["nq"]) for j in movable]
        self.pv = np.empty(model.nv, int)          # kinlog v index -> Pinocchio's
        self.slices = []
        for j in movable:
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

    def v_to_pin(self, vk):
        out = np.empty(self.nv)
        out[self.pv] = vk
        return out

    def q_from_pin(self, qp):
        out = np.empty(self.kq)
        for ik, nk, ip, npin in self.slices:
            if (nk, npin) == (1, 2):
                out[ik] = np.arctan2(qp[ip + 1], qp[ip])
            else:
                out[ik:ik + nk] = qp[ip:ip + npin]
        return out

    def v_from_pin(self, vp):
        return vp[self.pv]

    def cols_from_pin(self, A):
        """A Pinocchio matrix with nv columns in kinlog's column order."""
        return np.asarray(A)[..., self.pv]

    def m_from_pin(self, Mp):
        """A Pinocchio nv x nv matrix in kinlog's rows and columns."""
        return Mp[np.ix_(self.pv, self.pv)]

    def integrate(self, qk, vk):
        """q (+) v, Pinocchio's integrate (the free flyer's and ball joints' exponential map)."""
        import pinocchio as pin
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


def synthesize(path, query, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", KinlogWarning)       # accepted inertias of the upstream models
        return kinlog.synthesize(path, query=query, **kw)
