"""Pinocchio's model of a system of robots, built by hand with appendModel (the oracle of
tests/test_system*.py and of the dual-arm case study's test), and the maps between its vectors and
kinlog's, by joint name (so they hold whatever each side's joint order and q layout).

    sys = PinSystem([("base", base_model, None, pose, False), ("left", arm, "base/mount_left", pose, False),
                     ("box", box_model_with_free_flyer, None, pose, True)])
    sys.q_kinlog(solver, q_pin), sys.v_kinlog(solver, v_pin), sys.v_pin(solver, v_kinlog)
"""
import numpy as np
import pinocchio as pin

from kinlog.translator.system import rpy_matrix


def se3(pose):
    """[x, y, z, roll, pitch, yaw] as a pin.SE3 (URDF's rpy)."""
    return pin.SE3(np.array(rpy_matrix(*pose[3:])), np.array(pose[:3], dtype=float))


def prefixed(model, prefix):
    """A copy of `model` whose joints and frames are named PREFIX/name (the system's names)."""
    m = model.copy()
    for j in range(1, m.njoints):
        m.names[j] = f"{prefix}/{m.names[j]}"
    for f in m.frames:
        f.name = f"{prefix}/{f.name}"
    return m


class PinSystem:
    """parts: [(prefix, Pinocchio model, parent frame "PREFIX/FRAME" or None (the world), pose, floating)]
    in the system's order; a floating part's model starts with its free flyer (root_joint)."""

    def __init__(self, parts, gravity=(0.0, 0.0, -9.81)):
        m = pin.Model()
        for prefix, model, parent, pose, _floating in parts:
            frame = 0 if parent is None else m.getFrameId(parent)
            assert frame < len(m.frames), f"no frame {parent}"
            placement = se3(pose) if pose is not None else pin.SE3.Identity()
            m = pin.appendModel(m, prefixed(model, prefix), frame, placement)
        m.gravity = pin.Motion(np.array(gravity, dtype=float), np.zeros(3))
        self.model, self.data = m, m.createData()

    def joint(self, name):
        j = self.model.getJointId(name)
        assert j < self.model.njoints, f"Pinocchio has no joint {name}"
        return self.model.joints[j]

    def q_kinlog(self, solver, q):
        """kinlog's q (solver.joints order, its layout per joint) of Pinocchio's configuration q."""
        out = []
        for j in solver.ir["joints"]:
            jm = self.joint(j["name"])
            x = q[jm.idx_q:jm.idx_q + jm.nq]
            out += [np.arctan2(x[1], x[0])] if j["nq"] == 1 and jm.nq == 2 else list(x)
        return np.array(out)

    def v_index(self, solver):
        """Pinocchio's velocity index of each of kinlog's velocity coordinates."""
        out = []
        for j in solver.ir["joints"]:
            jm = self.joint(j["name"])
            assert jm.nv == j["nv"], j["name"]
            out += list(range(jm.idx_v, jm.idx_v + jm.nv))
        return np.array(out, dtype=int)

    def v_kinlog(self, solver, v):
        return np.asarray(v)[self.v_index(solver)]

    def v_pin(self, solver, v):
        out = np.empty(self.model.nv)
        out[self.v_index(solver)] = v
        return out

    def matrix_kinlog(self, solver, M):
        """An nv x nv matrix of Pinocchio's in kinlog's joint order."""
        i = self.v_index(solver)
        return np.asarray(M)[np.ix_(i, i)]

    def random_q(self, rng):
        q = pin.randomConfiguration(self.model, -np.pi * np.ones(self.model.nq), np.pi * np.ones(self.model.nq))
        for j in range(1, self.model.njoints):      # a free flyer's position within a metre
            jm = self.model.joints[j]
            if jm.nq == 7:
                q[jm.idx_q:jm.idx_q + 3] = rng.uniform(-1, 1, 3)
                quat = rng.normal(size=4)
                q[jm.idx_q + 3:jm.idx_q + 7] = quat / np.linalg.norm(quat)
            elif jm.nq == 1:
                q[jm.idx_q] = rng.uniform(-np.pi, np.pi)
        return q


def constraint_models(sys, grasps):
    """Pinocchio's RigidConstraintModels of grasps [(kind, end effector frame, object frame)]: joint 1
    the object's frame, joint 2 the end effector's, LOCAL, zero Baumgarte gains."""
    m = sys.model
    cms = pin.StdVec_RigidConstraintModel()
    for kind, ee, obj in grasps:
        fo, fw = m.frames[m.getFrameId(obj)], m.frames[m.getFrameId(ee)]
        t = pin.ContactType.CONTACT_6D if kind == "weld" else pin.ContactType.CONTACT_3D
        cm = pin.RigidConstraintModel(t, m, fo.parentJoint, fo.placement, fw.parentJoint, fw.placement, pin.LOCAL)
        cm.setBaumgarteCorrectorParameters(pin.BaumgarteCorrectorParameters(0.0, 0.0))
        cms.append(cm)
    cds = pin.StdVec_RigidConstraintData()
    for cm in cms:
        cds.append(cm.createData())
    pin.initConstraintDynamics(m, sys.data, cms, cds)
    return cms, cds


def constraint_error(sys, cms, cds, q):
    """The grasps' position errors at q: per 6D grasp the relative pose's log (6), per 3D the gap (3),
    in the object frame's axes; zero on the constraint manifold."""
    m, d = sys.model, sys.data
    pin.forwardKinematics(m, d, q)
    err = []
    for cm in cms:
        oMc1 = d.oMi[cm.joint1_id] * cm.joint1_placement
        oMc2 = d.oMi[cm.joint2_id] * cm.joint2_placement
        c1Mc2 = oMc1.inverse() * oMc2
        err.append(pin.log6(c1Mc2).vector if cm.type == pin.ContactType.CONTACT_6D else c1Mc2.translation)
    return np.concatenate(err)


def project(sys, cms, cds, q, iterations=100, tol=1e-12):
    """A configuration near q on the grasps' manifold, or None: Levenberg-Marquardt on constraint_error
    with its Jacobian by central differences over Pinocchio's tangent space (slow, exact enough)."""
    m = sys.model
    lam = 1e-3
    e = constraint_error(sys, cms, cds, q)
    for _ in range(iterations):
        if np.max(np.abs(e)) < tol:
            return q
        h = 1e-6
        J = np.empty((e.size, m.nv))
        for k in range(m.nv):
            dx = np.zeros(m.nv)
            dx[k] = h
            J[:, k] = (constraint_error(sys, cms, cds, pin.integrate(m, q, dx))
                       - constraint_error(sys, cms, cds, pin.integrate(m, q, -dx))) / (2 * h)
        step = -np.linalg.solve(J.T @ J + lam * np.eye(m.nv), J.T @ e)
        q_new = pin.integrate(m, q, step)
        e_new = constraint_error(sys, cms, cds, q_new)
        if np.linalg.norm(e_new) < np.linalg.norm(e):
            q, e, lam = q_new, e_new, max(lam / 10, 1e-12)
        else:
            lam *= 10
    return q if np.max(np.abs(e)) < tol else None


def grasp_constraints(sys, grasps, q, v):
    """(Jc, gamma) of grasps [(kind, end effector frame, object frame)] at (q, v), qdd = 0: the rows of the
    relative twist of the object frame O w.r.t. the end effector W in O's axes, Jc = J_O - X_OW J_W
    (LOCAL frame Jacobians, rows [linear; angular]; a point contact's linear rows), and the drift
    gamma = v_O x rel - (a_O - X_OW a_W), so that Jc qdd = gamma keeps the relative motion zero."""
    m, d = sys.model, sys.data
    pin.forwardKinematics(m, d, q, v, np.zeros(m.nv))
    pin.computeJointJacobians(m, d, q)
    pin.updateFramePlacements(m, d)
    rows, gammas = [], []
    for kind, ee, obj in grasps:
        fo, fw = m.getFrameId(obj), m.getFrameId(ee)
        X = (d.oMf[fo].inverse() * d.oMf[fw]).action             # motion: W's coordinates -> O's
        vO, vW = pin.getFrameVelocity(m, d, fo, pin.LOCAL), pin.getFrameVelocity(m, d, fw, pin.LOCAL)
        aO, aW = pin.getFrameAcceleration(m, d, fo, pin.LOCAL), pin.getFrameAcceleration(m, d, fw, pin.LOCAL)
        Jc = pin.getFrameJacobian(m, d, fo, pin.LOCAL) - X @ pin.getFrameJacobian(m, d, fw, pin.LOCAL)
        rel = pin.Motion(vO.vector - X @ vW.vector)
        gamma = vO.cross(rel).vector - (aO.vector - X @ aW.vector)
        n = 6 if kind == "weld" else 3
        rows.append(Jc[:n])
        gammas.append(gamma[:n])
    return np.vstack(rows), np.concatenate(gammas)


def consistent_velocity(sys, grasps, q, rng, scale=1.0):
    """A random velocity the grasps allow at q (the null space of their constraint Jacobian)."""
    J, _gamma = grasp_constraints(sys, grasps, q, np.zeros(sys.model.nv))
    _u, s, vt = np.linalg.svd(J)
    rank = int(np.sum(s > 1e-10 * s[0]))
    null = vt[rank:].T
    return null @ rng.uniform(-scale, scale, null.shape[1])
