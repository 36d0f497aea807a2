"""dJ/dt of frames (query jacobian_dot) against Pinocchio's getFrameJacobianTimeVariation after
computeJointJacobiansTimeVariation in WORLD, LOCAL and LOCAL_WORLD_ALIGNED, and the classical
acceleration of frames (fak's kl:classical-acceleration-of) against getFrameClassicalAcceleration in
LOCAL and LOCAL_WORLD_ALIGNED, 1e-9 relative, on ur5, panda, kinova, solo12 (fixed and floating), talos (floating
base) and dm_control's humanoid with ball joints. Mimic joints (Pinocchio's mimic=True) in jacobian, com and jacobian_dot. Identities between kinlog's own
solvers:
dJ qd + J qdd = the classical acceleration of FAK (local_world_aligned; local: the spatial acceleration,
the classical one less [w x v; 0]). Mimic joints' dJ/dt: WORLD against Pinocchio, LOCAL and LOCAL_WORLD_ALIGNED
against central differences of Pinocchio's frame Jacobian (Pinocchio 4.1's time variation of those two
does not fold its mimic columns as its Jacobian does: it disagrees with the differences of its own J)."""
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import kinlog
from kin_cases import CASES, Case, output_of, output_terms, rel_error
from kinlog.base.errors import ModelError, QueryError
from kinlog.pipeline import frame_iris, import_models
from kinlog.targets import urdf_path

TOL = 1e-9
REFERENCES = {"world": pin.WORLD, "local": pin.LOCAL, "local_world_aligned": pin.LOCAL_WORLD_ALIGNED}
CLASSICAL = ("local", "local_world_aligned")


class Robot(Case):
    def __init__(self, case, tmp_path_factory):
        super().__init__(case, tmp_path_factory)
        # dJ/dt alone in world, with J (outputs J, dJ) in the references of the classical accelerations
        self.jdot = {ref: self.synthesize("jacobian_dot", frames=self.frames, reference=ref,
                                          outputs=["J", "dJ"] if ref in CLASSICAL else None) for ref in REFERENCES}
        self.fak = {ref: self._fak(ref) for ref in CLASSICAL}

    def _fak(self, ref):
        """fak with the classical accelerations of the frames (outputs by the frames' IRIs, as jacobian_dot's)."""
        iris = [v["term"][len('jac_dot("'):-2] for v in self.jdot["world"].ir["variables"].values()
                if v["role"] == "output"]
        return self.synthesize("fak", outputs=[("classical_acceleration", i) for i in sorted(iris)], reference=ref)


@pytest.fixture(scope="module", params=CASES)
def robot(request, tmp_path_factory):
    return Robot(request.param, tmp_path_factory)


@pytest.mark.parametrize("ref", sorted(REFERENCES))
def test_jacobian_dot_is_pinocchios(robot, ref):
    m, d, L = robot.model, robot.data, robot.layout
    s = robot.jdot[ref]
    assert s.inputs == ["q", "qd"]
    assert output_terms(s) == sorted(["jac_dot"] * len(robot.frames) + (["jac"] * len(robot.frames)
                                                                          if ref in CLASSICAL else []))
    for q, v, _a in robot.states(3000):
        out = s(q=q, qd=v)
        pin.computeJointJacobiansTimeVariation(m, d, *robot.to_pin(q, v))
        pin.updateFramePlacements(m, d)
        for f in robot.frames:
            expected = L.cols_from_pin(pin.getFrameJacobianTimeVariation(m, d, robot.frame_id(f), REFERENCES[ref]))
            got = out[output_of(s, "jac_dot", f)].reshape(6, m.nv)
            assert rel_error(got, expected) < TOL, f"{robot.name} dJ/dt({f}) {ref}: {rel_error(got, expected)}"


@pytest.mark.parametrize("ref", CLASSICAL)
def test_classical_acceleration_is_pinocchios(robot, ref):
    m, d = robot.model, robot.data
    s = robot.fak[ref]
    for q, v, a in robot.states(3100):
        out = s(q=q, qd=v, qdd=a)
        pin.forwardKinematics(m, d, *robot.to_pin(q, v, a))
        pin.updateFramePlacements(m, d)
        for f in robot.frames:
            expected = pin.getFrameClassicalAcceleration(m, d, robot.frame_id(f), REFERENCES[ref]).vector
            got = out[output_of(s, "classical_acc", f)]
            assert rel_error(got, expected) < TOL, f"{robot.name} classical acceleration of {f} {ref}"


@pytest.mark.parametrize("ref", CLASSICAL)
def test_jdot_qd_plus_j_qdd_is_the_frames_acceleration(robot, ref):
    """The identity between kinlog's solvers: in local_world_aligned, dJ qd + J qdd is the classical
    acceleration (the acceleration of the frame's origin, and the angular acceleration); in local it is the
    spatial acceleration, which is the classical one less w x v in the linear rows (v, w = J qd)."""
    s = robot.jdot[ref]
    for q, v, a in robot.states(3200):
        jd, cl = s(q=q, qd=v), robot.fak[ref](q=q, qd=v, qdd=a)
        for f in robot.frames:
            J = jd[output_of(s, "jac", f)].reshape(6, -1)
            got = jd[output_of(s, "jac_dot", f)].reshape(6, -1) @ v + J @ a
            if ref == "local":
                twist = J @ v
                got[:3] += np.cross(twist[3:], twist[:3])
            expected = cl[output_of(robot.fak[ref], "classical_acc", f)]
            assert rel_error(got, expected) < TOL, f"{robot.name} dJ qd + J qdd of {f} {ref}"


def test_jacobian_dot_computes_only_the_chains(robot):
    """A frame's dJ/dt has one column step per joint supporting it (demand-driven, as jacobian's), and
    root twists are computed for the frames' chains only."""
    s = robot.jdot["world"]
    m, chains = robot.model, set()
    for f in robot.frames:
        out = output_of(s, "jac_dot", f)
        cols = [c for c in s.ir["closures"].values() if c["operator"] == "jacobian_dot_column"
                and c["args"]["out"]["var"] == out]
        j, chain = m.frames[robot.frame_id(f)].parentJoint, []
        while j > 0:
            chain.append(j)
            j = m.parents[j]
        assert len(cols) == len(chain), f
        chains |= set(chain)
    twists = [c for c in s.ir["closures"].values() if c["operator"] == "root_twist"]
    assert len(twists) == len(chains), "root twists of the chains only"


# -- mimic joints ------------------------------------------------------------------------------------------

MIMIC = Path(__file__).resolve().parent / "data" / "mimic_chain.urdf"


@pytest.mark.parametrize("urdf,frames", [(MIMIC, ["l3", "l4", "l5", "l6"]),
                                         ("panda", ["panda_leftfinger", "panda_rightfinger"])])
def test_mimic_columns_fold_onto_leaders(urdf, frames):
    path = urdf_path(urdf) if isinstance(urdf, str) else urdf
    m = pin.buildModelFromUrdf(str(path), mimic=True)
    d = m.createData()
    r, h = np.random.default_rng(3300), 1e-6
    for ref, rf in REFERENCES.items():
        jac = kinlog.synthesize(path, query="jacobian", frames=frames, reference=ref, mimic=True)
        jd = kinlog.synthesize(path, query="jacobian_dot", frames=frames, reference=ref, mimic=True)
        assert jd.joints == [m.names[i] for i in range(1, m.njoints) if m.joints[i].nv > 0]   # Pinocchio's q, v
        for _ in range(3):
            q, v = r.uniform(-1.5, 1.5, m.nq), r.uniform(-2, 2, m.nv)
            out, outd = jac(q=q), jd(q=q, qd=v)
            pin.computeJointJacobiansTimeVariation(m, d, q, v)
            pin.updateFramePlacements(m, d)
            for f in frames:
                fid = m.getFrameId(f)
                J = out[output_of(jac, "jac", f)].reshape(6, m.nv)
                assert rel_error(J, pin.getFrameJacobian(m, d, fid, rf)) < TOL, f"J({f}) {ref} with mimic joints"
                got = outd[output_of(jd, "jac_dot", f)].reshape(6, m.nv)
                if ref == "world":
                    expected = pin.getFrameJacobianTimeVariation(m, d, fid, rf)
                    assert rel_error(got, expected) < TOL, f"dJ/dt({f}) {ref} with mimic joints"
                else:
                    plus, minus = m.createData(), m.createData()
                    pin.computeJointJacobians(m, plus, q + h * v)
                    pin.computeJointJacobians(m, minus, q - h * v)
                    pin.updateFramePlacements(m, plus)
                    pin.updateFramePlacements(m, minus)
                    fd = (pin.getFrameJacobian(m, plus, fid, rf) - pin.getFrameJacobian(m, minus, fid, rf)) / (2 * h)
                    assert rel_error(got, fd) < 1e-7, f"dJ/dt({f}) {ref} with mimic joints vs central differences"
    com = kinlog.synthesize(path, query="com", mimic=True)
    for _ in range(3):
        q = r.uniform(-1.5, 1.5, m.nq)
        out = com(q=q)
        Jc = pin.jacobianCenterOfMass(m, d, q)
        assert rel_error(out["jcom"].reshape(3, m.nv), Jc) < TOL and rel_error(out["com"], d.com[0]) < TOL


# -- the query's interface ---------------------------------------------------------------------------------

def test_bad_reference_and_solver_refused(tmp_path):
    path = urdf_path("ur5")
    with pytest.raises(ModelError, match="classical"):
        kinlog.synthesize(path, query="rnea", outputs=[("classical_acceleration", _iri(tmp_path, "tool0"))])
    with pytest.raises(ModelError, match="local_world_aligned"):
        kinlog.synthesize(path, query="fak", outputs=[("classical_acceleration", _iri(tmp_path, "tool0"))],
                          reference="world")
    with pytest.raises(QueryError, match="frames="):
        kinlog.synthesize(path, query="rnea", frames=["tool0"])


def _iri(tmp_path, name):
    models, _robot = import_models([urdf_path("ur5")], tmp_path / "ur5")
    return frame_iris(models, [name])[0]
