"""The partial derivatives of frames' velocities and accelerations (queries frame_velocity_derivatives,
frame_acceleration_derivatives) against Pinocchio's getFrameVelocityDerivatives and
getFrameAccelerationDerivatives after computeForwardKinematicsDerivatives, in LOCAL and WORLD, 1e-9
relative, on ur5, panda, kinova, solo12 (fixed and floating), talos (floating base: the free flyer's columns in
Pinocchio's tangent convention) and dm_control's humanoid with ball joints; and, independently of
Pinocchio, against central differences of kinlog's own frame velocities (jacobian: v = J qd) along
q (+) h e_k (pin.integrate, the tangent convention).

With ball joints, Pinocchio 4.1's WORLD a_partial_dq disagrees with central differences of its own
getFrameAcceleration(WORLD) (its LOCAL one, and kinlog's, agree with them): there the oracle is Pinocchio's
LOCAL derivative moved to WORLD, d(Ad a_L)/dq_k = Ad da_L/dq_k + J_k xm (Ad a_L), with J = its WORLD
Jacobian, exact and from Pinocchio's quantities alone."""
import numpy as np
import pinocchio as pin
import pytest

import kinlog
from kin_cases import CASES, Case, output_of, output_terms, rel_error
from kinlog.base.errors import ModelError
from kinlog.targets import urdf_path

TOL = 1e-9
REFERENCES = {"world": pin.WORLD, "local": pin.LOCAL}
VELOCITY = ("dv_dq", "dv_dv")
ACCELERATION = ("dv_dq", "da_dq", "da_dv", "da_da")


class Robot(Case):
    def __init__(self, case, tmp_path_factory):
        super().__init__(case, tmp_path_factory)
        self.vel = {ref: self.synthesize("frame_velocity_derivatives", frames=self.frames, reference=ref)
                    for ref in REFERENCES}
        self.acc = {ref: self.synthesize("frame_acceleration_derivatives", frames=self.frames, reference=ref)
                    for ref in REFERENCES}
        self.balls = any(j["kind"] == "spherical" for j in self.vel["world"].ir["joints"])


@pytest.fixture(scope="module", params=CASES)
def robot(request, tmp_path_factory):
    return Robot(request.param, tmp_path_factory)


@pytest.mark.parametrize("ref", sorted(REFERENCES))
def test_velocity_derivatives_are_pinocchios(robot, ref):
    m, d, L = robot.model, robot.data, robot.layout
    s = robot.vel[ref]
    assert s.inputs == ["q", "qd"] and output_terms(s) == sorted(list(VELOCITY) * len(robot.frames))
    for q, v, a in robot.states(4000):
        out = s(q=q, qd=v)
        pin.computeForwardKinematicsDerivatives(m, d, *robot.to_pin(q, v, a))
        for f in robot.frames:
            expected = pin.getFrameVelocityDerivatives(m, d, robot.frame_id(f), REFERENCES[ref])
            for name, e in zip(VELOCITY, expected):
                got = out[output_of(s, name, f)].reshape(6, m.nv)
                err = rel_error(got, L.cols_from_pin(e))
                assert err < TOL, f"{robot.name} {name}({f}) {ref}: {err}"


@pytest.mark.parametrize("ref", sorted(REFERENCES))
def test_acceleration_derivatives_are_pinocchios(robot, ref):
    m, d, L = robot.model, robot.data, robot.layout
    s = robot.acc[ref]
    assert s.inputs == ["q", "qd", "qdd"] and output_terms(s) == sorted(list(ACCELERATION) * len(robot.frames))
    for q, v, a in robot.states(4100):
        out = s(q=q, qd=v, qdd=a)
        pin.computeForwardKinematicsDerivatives(m, d, *robot.to_pin(q, v, a))
        for f in robot.frames:
            expected = list(pin.getFrameAccelerationDerivatives(m, d, robot.frame_id(f), REFERENCES[ref]))
            if ref == "world" and robot.balls:
                expected[1] = _world_from_local(m, d, robot.frame_id(f))
            for name, e in zip(ACCELERATION, expected):
                got = out[output_of(s, name, f)].reshape(6, m.nv)
                err = rel_error(got, L.cols_from_pin(e))
                assert err < TOL, f"{robot.name} {name}({f}) {ref}: {err}"


def _world_from_local(m, d, fid):
    """WORLD d a / dq from Pinocchio's LOCAL one (data after computeForwardKinematicsDerivatives)."""
    _vq, aq_local, _av, _aa = pin.getFrameAccelerationDerivatives(m, d, fid, pin.LOCAL)
    pin.updateFramePlacements(m, d)
    ad = d.oMf[fid].action
    oa = pin.getFrameAcceleration(m, d, fid, pin.WORLD)
    J = pin.getFrameJacobian(m, d, fid, pin.WORLD)
    return ad @ aq_local + np.array([pin.Motion(J[:, k]).action @ oa.vector for k in range(m.nv)]).T


def test_velocity_derivatives_are_differences_of_the_velocity(robot):
    """dv/dq by central differences of v(F) = J(q) qd from kinlog's own Jacobian (local), the
    configuration moved along the tangent space (q (+) h e_k), and dv/dqd = J: on the robots whose
    joints have several DoF (a free flyer, ball joints), where the tangent convention matters."""
    if not any(j["nv"] > 1 for j in robot.vel["world"].ir["joints"]):
        pytest.skip(f"{robot.name} has one-DoF joints only (Pinocchio's derivatives above cover it)")
    m, L = robot.model, robot.layout
    jac = robot.synthesize("jacobian", frames=robot.frames, reference="local")
    assert jac.joints == robot.vel["local"].joints
    s, h = robot.vel["local"], 1e-6
    q, v, _a = robot.states(4200, n=1)[0]
    out, J = s(q=q, qd=v), jac(q=q)
    pq = L.q_to_pin(q)

    def kq(p):               # a Pinocchio configuration in kinlog's layout (the slices by name)
        out = np.empty(L.kq)
        for ik, nk, ip, npin in L.slices:
            out[ik:ik + nk] = p[ip:ip + npin] if nk == npin else np.arctan2(p[ip + 1], p[ip])
        return out
    for f in robot.frames:
        key = output_of(jac, "jac", f)
        assert rel_error(out[output_of(s, "dv_dv", f)], J[key]) < TOL
        cols = []
        for k in range(m.nv):
            e = np.zeros(m.nv)
            e[L.pv[k]] = h         # kinlog's DoF k (Pinocchio's L.pv[k])
            plus, minus = jac(q=kq(pin.integrate(m, pq, e)))[key], jac(q=kq(pin.integrate(m, pq, -e)))[key]
            cols.append((plus.reshape(6, -1) @ v - minus.reshape(6, -1) @ v) / (2 * h))
        fd = np.array(cols).T
        assert rel_error(out[output_of(s, "dv_dq", f)].reshape(6, m.nv), fd) < 1e-6, f"{robot.name} {f}"


def test_local_world_aligned_refused():
    with pytest.raises(ModelError, match="world and local"):
        kinlog.synthesize(urdf_path("ur5"), query="frame_velocity_derivatives", frames=["tool0"],
                          reference="local_world_aligned")
