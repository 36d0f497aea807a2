"""The joint-torque regressor query (rules/regressor.lp): tau = Y(q, qd, qdd) pi.

Y against Pinocchio's computeJointTorqueRegressor (its parameter order: Inertia::toDynamicParameters,
ten per body about the body frame's origin), 1e-9 relative on random states; Y pi against kinlog's own
RNEA with pi the model's inertias (from the parameters=runtime solver's defaults) and against Pinocchio
with pi the URDF's; and the regressor of other inertias: Y pi' = Pinocchio's RNEA of a model with pi'."""
import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import DATA, assert_close, gen3_files, pin_config, rng
from kinlog.targets import urdf_path

N = 20
ROBOTS = ["gen3-urdf", "gen3", "ur5", "panda", "kinova"]     # kinova: continuous joints (cos, sin)


def _model(name):
    return {"gen3": gen3_files(), "gen3-urdf": DATA / "gen3.urdf"}.get(name) or urdf_path(name)


def _pin_model(name):
    return pin.buildModelFromUrdf(str(DATA / "gen3.urdf" if name.startswith("gen3") else urdf_path(name)))


class Robot:
    def __init__(self, name):
        self.model = _pin_model(name)
        self.data = self.model.createData()
        self.reg = kinlog.synthesize(_model(name), query="regressor", robot=name.replace("-", "_"))
        self.rnea = kinlog.synthesize(_model(name), query="rnea", robot=name.replace("-", "_"),
                                      policies={"parameters": "runtime"})
        names = [self.model.names[j] for j in range(1, self.model.njoints)]
        assert self.reg.joints == names, "joints in Pinocchio's order"
        self.nv = self.model.nv

    def state(self, seed):
        """Pinocchio's q (continuous joints: cos, sin), qd, qdd; kinlog takes them unchanged."""
        r = rng(seed)
        return pin_config(self.model, r.uniform(-np.pi, np.pi, self.nv)), r.uniform(-2, 2, self.nv), \
            r.uniform(-20, 20, self.nv)

    def Y(self, q, qd, qdd):
        out = self.reg(q=q, qd=qd, qdd=qdd)["regressor"]
        assert out.shape == (self.nv, 10 * self.nv), out.shape
        return out

    def pi_kinlog(self):
        """kinlog's segment inertias (params[] of the runtime-parameter RNEA) in Pinocchio's order."""
        p = self.rnea.default_params()
        members = {m["term"]: m for m in self.rnea.parameters["members"] if m["quantity"] == "rigid_body_inertia"}
        out = []
        for j in self.reg.ir["joints"]:
            seg = next(t for t in members if _segment_of(self.rnea.ir, j["iri"]) == t[len("inertia("):-1])
            m = p[members[seg]["offset"]:members[seg]["offset"] + 13]
            out += [m[12], *m[9:12], m[0], m[1], m[4], m[2], m[5], m[8]]
        return np.array(out)


def _segment_of(ir, joint_iri):
    """The segment term the joint moves: RNEA's torque(J) closure reads wrench(R)."""
    for c in ir["closures"].values():
        if c["operator"] == "joint_torque" and c["term"] == f'torque("{joint_iri}")':
            return ir["variables"][c["args"]["wrench"]]["term"][len("wrench("):-1]
    raise AssertionError(f"no segment for {joint_iri}")


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request):
    return Robot(request.param)


def test_regressor_matches_pinocchio(robot):
    for seed in range(N):
        q, qd, qdd = robot.state(seed)
        Yp = pin.computeJointTorqueRegressor(robot.model, robot.data, q, qd, qdd)
        assert_close(robot.Y(q, qd, qdd), Yp, rtol=1e-9, atol=1e-9 * max(1.0, np.abs(Yp).max()),
                     what=f"Y seed {seed}")


def test_parameter_order_is_pinocchios(robot):
    """pi from the model's inertias in the documented order equals Pinocchio's toDynamicParameters."""
    pi_pin = np.concatenate([robot.model.inertias[j].toDynamicParameters() for j in range(1, robot.model.njoints)])
    assert_close(robot.pi_kinlog(), pi_pin, rtol=1e-9, atol=1e-12, what="pi")


def test_regressor_times_parameters_is_rnea(robot):
    pi = robot.pi_kinlog()
    params = robot.rnea.default_params()
    for seed in range(N):
        q, qd, qdd = robot.state(100 + seed)
        tau = robot.rnea(q=q, qd=qd, qdd=qdd, params=params)["tau"]
        assert_close(robot.Y(q, qd, qdd) @ pi, tau, rtol=1e-9, atol=1e-9 * max(1.0, np.abs(tau).max()),
                     what=f"Y pi vs RNEA seed {seed}")


def test_other_parameters(robot):
    """Y does not depend on the inertias: Y pi' is Pinocchio's RNEA of the model with inertias pi'."""
    r = rng(7)
    model = robot.model.copy()
    pis = []
    for j in range(1, model.njoints):
        m, c = r.uniform(0.5, 3.0), r.uniform(-0.1, 0.1, 3)
        A = r.normal(size=(3, 3))
        model.inertias[j] = pin.Inertia(m, c, A @ A.T * 0.01 + np.eye(3) * 0.01)
        pis.append(model.inertias[j].toDynamicParameters())
    data = model.createData()
    for seed in range(5):
        q, qd, qdd = robot.state(200 + seed)
        tau = pin.rnea(model, data, q, qd, qdd)
        assert_close(robot.Y(q, qd, qdd) @ np.concatenate(pis), tau, rtol=1e-9,
                     atol=1e-9 * max(1.0, np.abs(tau).max()), what=f"seed {seed}")


@pytest.mark.parametrize("name", ["solo12", "talos"])
def test_regressor_with_a_floating_base(name):
    """With a free flyer (floating_base=True): Pinocchio's computeJointTorqueRegressor of its model with
    JointModelFreeFlyer, nv x 10 (njoints - 1), the base's six rows [force; torque] and its ten columns
    first; and Y pi = Pinocchio's RNEA (gravity -9.81 z)."""
    import ball_models
    model = pin.buildModelFromUrdf(str(urdf_path(name)), pin.JointModelFreeFlyer())
    data = model.createData()
    reg = ball_models.synthesize(urdf_path(name), "regressor", floating_base=True)   # talos: accepted inertias
    layout = ball_models.Layout(model, reg)
    assert reg.joints == [model.names[j] for j in range(1, model.njoints)], "Pinocchio's joint order"
    pi = np.concatenate([model.inertias[j].toDynamicParameters() for j in range(1, model.njoints)])
    r = rng(300)
    for _ in range(5):
        q, qd, qdd = layout.state(r)
        Y = reg(q=q, qd=qd, qdd=qdd)["regressor"].reshape(model.nv, 10 * (model.njoints - 1))
        Yp = pin.computeJointTorqueRegressor(model, data, layout.q_to_pin(q), qd, qdd)
        assert_close(Y, Yp, rtol=1e-9, atol=1e-9 * max(1.0, np.abs(Yp).max()), what=f"{name} floating Y")
        tau = pin.rnea(model, data, layout.q_to_pin(q), qd, qdd)
        assert_close(Y @ pi, tau, rtol=1e-9, atol=1e-9 * max(1.0, np.abs(tau).max()), what=f"{name} Y pi")



def test_regressor_proofs_verify(tmp_path):
    from conftest import ROOT
    from kinlog import pipeline
    from kinlog.datalog.checker import check_bundle
    files = gen3_files()
    qpath = tmp_path / "regressor.jsonld"
    pipeline.named_query(qpath, "regressor", files, default_gravity=True)
    # the kernels form: the scalar form's bundle (proofs/scalar) is test_specialize.py's
    syn = pipeline.synthesize(files, qpath, robot="gen3", query="regressor", policies={"specialize": "kernels"})
    pipeline.write_outputs(syn, tmp_path / "reg", compile_lib=False, proofs=True)
    ok, failures, _ = check_bundle(str(tmp_path / "reg" / "proofs"), [str(ROOT / "rules")])
    assert ok, failures[:5]
