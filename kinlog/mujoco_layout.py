"""MuJoCo's joint-space layout beside kinlog's, for a solver synthesized from an MJCF model.

    layout = Layout(solver.ir["joints"])
    q, qd, qdd, tau = layout.from_mujoco(d.qpos, d.qvel, d.qacc, qfrc)
    qpos, qvel, qacc, qfrc = layout.to_mujoco(q, qd, qdd, tau)

kinlog's joints are MuJoCo's, in MuJoCo's order (each recorded its index m.joint(i), kl:joint-index), so
a joint's slices sit at MuJoCo's jnt_qposadr and jnt_dofadr, and hinge and slide entries are the same
numbers. Free and ball joints differ (translator/mjcf.py), with R the body's orientation:

  ball   MuJoCo qpos [qw qx qy qz]      kinlog q [qx qy qz qw]; velocity, acceleration, torque the same
  free   MuJoCo qpos [p, qw qx qy qz]   kinlog q [p, qx qy qz qw]
         qvel [v (world axes), w]       qd   [R^T v, w]                 (w in body axes in both)
         qacc [a (world axes), dw]      qdd  [R^T a - w x R^T v, dw]
         qfrc [f (world axes), n]       tau  [R^T f, n]                 (n in body axes in both)

Arrays are one state (n,) or a batch (N, n); quaternions are normalized for R (as MuJoCo's kinematics
does), while q carries the quaternion as given.
"""
from collections import namedtuple

import numpy as np

from kinlog.base.errors import CallError, QueryError, ShapeError

KinlogState = namedtuple("KinlogState", "q qd qdd tau")
MujocoState = namedtuple("MujocoState", "qpos qvel qacc qfrc")

# kinlog's joint kind -> (MuJoCo's, nq, nv)
KINDS = {"revolute": ("hinge", 1, 1), "prismatic": ("slide", 1, 1), "spherical": ("ball", 4, 3),
         "free": ("free", 7, 6)}


class Layout:
    """The joints of one solver: each one's MuJoCo kind, its qpos/qvel addresses and kinlog's slices."""

    def __init__(self, ir_joints, name="solver"):
        self.name = name
        joints = [j for j in ir_joints if "mimics" not in j]
        missing = [j["name"] for j in joints if "source_index" not in j]
        if missing:
            raise QueryError(f"{name}: not a solver of an MJCF model as MuJoCo has it: the joints "
                             f"{', '.join(missing)} have no MuJoCo index (kl:joint-index); from_mujoco and "
                             "to_mujoco convert the joint arrays of MJCF models only (without floating_base=)")
        self.joints, qposadr, dofadr = [], 0, 0
        for j in sorted(joints, key=lambda j: j["source_index"]):      # MuJoCo's addresses: back to back
            kind, nq, nv = KINDS[j["kind"]]
            self.joints.append({"name": j["name"], "kind": kind, "qposadr": qposadr, "dofadr": dofadr,
                                "idx_q": j["idx_q"], "idx_v": j["idx_v"]})
            qposadr, dofadr = qposadr + nq, dofadr + nv
        self.nq, self.nv = qposadr, dofadr
        if (self.nq, self.nv) != (sum(j["nq"] for j in joints), sum(j["nv"] for j in joints)):
            raise QueryError(f"{name}: its joint arrays ({self.nq}, {self.nv}) are not MuJoCo's")

    def _array(self, what, a, size, rows):
        if a is None:
            return None, rows
        a = np.asarray(a)
        if a.dtype.kind not in "fiub":
            raise CallError(f"{self.name}: {what} must hold real numbers, not dtype {a.dtype}")
        a = np.asarray(a, dtype=np.float64)
        if not (a.shape == (size,) or (a.ndim == 2 and a.shape[1] == size)):
            raise ShapeError(f"{self.name}: {what} has shape {a.shape}, expected ({size},) or (N, {size})")
        r = -1 if a.ndim == 1 else a.shape[0]
        if rows is not None and r != rows:
            raise ShapeError(f"{self.name}: {what} has {r} rows, the others {rows} (-1: one state); all are "
                             "one state or all a batch of the same N")
        return np.atleast_2d(a), r

    def _read(self, names, arrays, sizes):
        rows, out = None, []
        for what, a, size in zip(names, arrays, sizes):
            b, rows = self._array(what, a, size, rows)
            out.append(b)
        return out, rows

    def _rotations(self, quat_wxyz):
        """R (N, 3, 3) of quaternions [w x y z] (N, 4), normalized."""
        w, x, y, z = (quat_wxyz / np.linalg.norm(quat_wxyz, axis=1, keepdims=True)).T
        return np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
                         np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
                         np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], 1)

    def from_mujoco(self, qpos, qvel=None, qacc=None, qfrc=None):
        """kinlog's (q, qd, qdd, tau) of MuJoCo's qpos, qvel, qacc, qfrc (None where not given)."""
        (qpos, qvel, qacc, qfrc), rows = self._read(("qpos", "qvel", "qacc", "qfrc"), (qpos, qvel, qacc, qfrc),
                                                    (self.nq, self.nv, self.nv, self.nv))
        if qpos is None:
            raise CallError(f"{self.name}.from_mujoco needs qpos")
        if qacc is not None and qvel is None:
            raise CallError(f"{self.name}.from_mujoco: qacc needs qvel (a free joint's acceleration in body axes "
                            "depends on its velocity)")
        q = np.empty_like(qpos)
        qd, qdd, tau = (None if a is None else np.empty_like(a) for a in (qvel, qacc, qfrc))
        for j in self.joints:
            a, v, iq, iv, kind = j["qposadr"], j["dofadr"], j["idx_q"], j["idx_v"], j["kind"]
            if kind in ("hinge", "slide"):
                q[:, iq] = qpos[:, a]
                for dst, src in ((qd, qvel), (qdd, qacc), (tau, qfrc)):
                    if src is not None:
                        dst[:, iv] = src[:, v]
                continue
            n = 3 if kind == "free" else 0          # the position before the quaternion
            q[:, iq:iq + n] = qpos[:, a:a + n]
            q[:, iq + n:iq + n + 3], q[:, iq + n + 3] = qpos[:, a + n + 1:a + n + 4], qpos[:, a + n]
            if kind == "ball":
                for dst, src in ((qd, qvel), (qdd, qacc), (tau, qfrc)):
                    if src is not None:
                        dst[:, iv:iv + 3] = src[:, v:v + 3]
                continue
            R = self._rotations(qpos[:, a + 3:a + 7])
            RT = np.transpose(R, (0, 2, 1))
            if qvel is not None:
                w, vb = qvel[:, v + 3:v + 6], np.einsum("nij,nj->ni", RT, qvel[:, v:v + 3])
                qd[:, iv:iv + 3], qd[:, iv + 3:iv + 6] = vb, w
            if qacc is not None:
                qdd[:, iv:iv + 3] = np.einsum("nij,nj->ni", RT, qacc[:, v:v + 3]) - np.cross(w, vb)
                qdd[:, iv + 3:iv + 6] = qacc[:, v + 3:v + 6]
            if qfrc is not None:
                tau[:, iv:iv + 3] = np.einsum("nij,nj->ni", RT, qfrc[:, v:v + 3])
                tau[:, iv + 3:iv + 6] = qfrc[:, v + 3:v + 6]
        return KinlogState(*(None if a is None else a[0] if rows < 0 else a for a in (q, qd, qdd, tau)))

    def to_mujoco(self, q, qd=None, qdd=None, tau=None):
        """MuJoCo's (qpos, qvel, qacc, qfrc) of kinlog's q, qd, qdd, tau (None where not given)."""
        (q, qd, qdd, tau), rows = self._read(("q", "qd", "qdd", "tau"), (q, qd, qdd, tau),
                                             (self.nq, self.nv, self.nv, self.nv))
        if q is None:
            raise CallError(f"{self.name}.to_mujoco needs q")
        if qdd is not None and qd is None:
            raise CallError(f"{self.name}.to_mujoco: qdd needs qd (a free joint's acceleration in world axes "
                            "depends on its velocity)")
        qpos = np.empty_like(q)
        qvel, qacc, qfrc = (None if a is None else np.empty_like(a) for a in (qd, qdd, tau))
        for j in self.joints:
            a, v, iq, iv, kind = j["qposadr"], j["dofadr"], j["idx_q"], j["idx_v"], j["kind"]
            if kind in ("hinge", "slide"):
                qpos[:, a] = q[:, iq]
                for dst, src in ((qvel, qd), (qacc, qdd), (qfrc, tau)):
                    if dst is not None:
                        dst[:, v] = src[:, iv]
                continue
            n = 3 if kind == "free" else 0
            qpos[:, a:a + n] = q[:, iq:iq + n]
            qpos[:, a + n], qpos[:, a + n + 1:a + n + 4] = q[:, iq + n + 3], q[:, iq + n:iq + n + 3]
            if kind == "ball":
                for dst, src in ((qvel, qd), (qacc, qdd), (qfrc, tau)):
                    if dst is not None:
                        dst[:, v:v + 3] = src[:, iv:iv + 3]
                continue
            R = self._rotations(qpos[:, a + 3:a + 7])
            if qd is not None:
                vb, w = qd[:, iv:iv + 3], qd[:, iv + 3:iv + 6]
                qvel[:, v:v + 3], qvel[:, v + 3:v + 6] = np.einsum("nij,nj->ni", R, vb), w
            if qdd is not None:
                lin = qdd[:, iv:iv + 3] + np.cross(w, vb)
                qacc[:, v:v + 3], qacc[:, v + 3:v + 6] = np.einsum("nij,nj->ni", R, lin), qdd[:, iv + 3:iv + 6]
            if tau is not None:
                qfrc[:, v:v + 3] = np.einsum("nij,nj->ni", R, tau[:, iv:iv + 3])
                qfrc[:, v + 3:v + 6] = tau[:, iv + 3:iv + 6]
        return MujocoState(*(None if a is None else a[0] if rows < 0 else a for a in (qpos, qvel, qacc, qfrc)))
