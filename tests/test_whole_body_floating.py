"""Whole-body queries with a floating base (floating_base=True: a free flyer from the world to the root
link) on solo12 and talos_full_v2 against Pinocchio's buildModelFromUrdf(urdf, pin.JointModelFreeFlyer()):
crba (pin.crba, both triangles), jacobian of the feet in WORLD, LOCAL and LOCAL_WORLD_ALIGNED (computeFrameJacobian), com
(centerOfMass, jacobianCenterOfMass, data.mass[0]), nle and gravity, 1e-9 relative on random states with
random unit quaternions. Rows and columns are velocity DoFs: the base's six first, each joint's block
at its idx_v (mapped to Pinocchio's v order by name, test_floating_base.Layout)."""
import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import assert_close, rng
from kinlog.errors import ModelError
from kinlog.targets import urdf_path
from test_floating_base import Layout, random_state
from test_whole_body import REFERENCES, _leaf_links

N = 10
ROBOTS = ["solo12", "talos"]


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request):
    name = request.param
    model = pin.buildModelFromUrdf(str(urdf_path(name)), pin.JointModelFreeFlyer())
    frames = [f for f in _leaf_links(model)]
    solvers = {q: kinlog.synthesize(urdf_path(name), query=q, robot=name + "_ff", floating_base=True)
               for q in ("crba", "com", "nle", "gravity")}
    for ref in REFERENCES:
        solvers["jacobian-" + ref] = kinlog.synthesize(urdf_path(name), query="jacobian", robot=name + "_ff",
                                                       floating_base=True, frames=frames, reference=ref)
    return name, model, frames, solvers


def _states(model, lay, seed):
    r = rng(seed)
    for _ in range(N):
        q, qd, _qdd, _tau, _quat = random_state(r, lay.nq, lay.nv, continuous=lay.continuous)
        yield q, qd


def test_crba(robot):
    _name, model, _frames, solvers = robot
    s = solvers["crba"]
    lay = Layout(model, s)
    data = model.createData()
    for q, _qd in _states(model, lay, 161):
        out = s(q=q)
        M = out["mass_matrix"]
        Mp = pin.crba(model, data, lay.q_to_pin(q))
        Mp = np.triu(Mp) + np.triu(Mp, 1).T
        assert_close(M, Mp[np.ix_(lay.pv, lay.pv)])


@pytest.mark.parametrize("ref", sorted(REFERENCES))
def test_jacobian(robot, ref):
    _name, model, frames, solvers = robot
    s = solvers["jacobian-" + ref]
    lay = Layout(model, s)
    data = model.createData()
    outs = {}
    for n, v in s.ir["variables"].items():
        if v["role"] == "output" and v["quantity"] == "jacobian":
            iri = v["term"][len('jac("'):-2]
            outs[next(f for f in frames if iri.endswith((f"/{f}/root", f"{f}-root")))] = n
    assert sorted(outs) == sorted(frames)
    for q, _qd in _states(model, lay, 162):
        out = s(q=q)
        qp = lay.q_to_pin(q)
        for link, n in outs.items():
            Jp = pin.computeFrameJacobian(model, data, qp, model.getFrameId(link, pin.FrameType.BODY),
                                          REFERENCES[ref])
            J = out[n]
            assert_close(J, Jp[:, lay.pv])
            assert np.abs(J[:, :6]).max() > 0.1          # the base moves every frame


def test_com(robot):
    _name, model, _frames, solvers = robot
    s = solvers["com"]
    lay = Layout(model, s)
    data = model.createData()
    for q, _qd in _states(model, lay, 163):
        out = s(q=q)
        qp = lay.q_to_pin(q)
        Jp = pin.jacobianCenterOfMass(model, data, qp)
        assert_close(np.asarray(out["com"]), pin.centerOfMass(model, data, qp))
        assert isinstance(out["mass"], float)
        assert_close(out["mass"], data.mass[0])
        assert_close(out["jcom"], Jp[:, lay.pv])


def test_nle_gravity(robot):
    _name, model, _frames, solvers = robot
    lay = Layout(model, solvers["nle"])
    data = model.createData()
    for q, qd in _states(model, lay, 164):
        qp, vp = lay.q_to_pin(q), lay.v_to_pin(qd)
        assert_close(np.asarray(solvers["nle"](q=q, qd=qd)["tau"]),
                     lay.v_from_pin(pin.nonLinearEffects(model, data, qp, vp)))
        assert_close(np.asarray(solvers["gravity"](q=q)["tau"]),
                     lay.v_from_pin(pin.computeGeneralizedGravity(model, data, qp)))


def test_free_flyer_below_a_joint_refused(tmp_path):
    """CRBA of a free flyer that another joint moves is refused (a model error naming the file and the
    joint: rules/composite.lp free_flyer_not_base), never computed wrong."""
    base = urdf_path("ur5").read_text()
    urdf = tmp_path / "nested.urdf"
    urdf.write_text(base.replace("</robot>", """
  <link name="drone"><inertial><mass value="1.0"/><origin xyz="0 0 0"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="drone_joint" type="floating"><parent link="wrist_3_link"/><child link="drone"/></joint>
</robot>"""))
    with pytest.raises(ModelError, match="free flyer") as e:
        kinlog.synthesize(urdf, query="crba", robot="nested")
    assert str(urdf) in str(e.value) and "joint drone_joint" in str(e.value)
