"""MuJoCo as the oracle of kinlog's RNEA and ABA on an MJCF model (tests/test_mjcf.py, test_mjcf_free.py,
test_ball_joint.py): the rigid-body model alone, and its inverse and forward dynamics at one state."""
import numpy as np
import mujoco


def rigid_body_model(path):
    """MuJoCo's compiled model with what kinlog's rigid-body solvers leave out zeroed: armature,
    damping, joint springs and gravity compensation."""
    m = mujoco.MjModel.from_xml_path(str(path))
    m.dof_armature[:] = 0.0
    m.dof_damping[:] = 0.0
    m.jnt_stiffness[:] = 0.0
    m.body_gravcomp[:] = 0.0
    return m


def dynamics(m, d, q, qd, qdd):
    """(tau, acc) in MuJoCo's layout: tau = mj_rne at (q, qd, qdd), and acc = M^-1 (tau - bias) from
    mj_fullM and the bias mj_rne(qdd = 0) (that is qdd again, computed another way: ABA's oracle)."""
    d.qpos[:], d.qvel[:] = q, qd
    mujoco.mj_forward(m, d)
    d.qacc[:] = qdd
    tau, bias = np.zeros(m.nv), np.zeros(m.nv)
    mujoco.mj_rne(m, d, 1, tau)
    mujoco.mj_rne(m, d, 0, bias)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)         # MuJoCo 3.4+: (m, d, dst)
    return tau, np.linalg.solve(M, tau - bias)
