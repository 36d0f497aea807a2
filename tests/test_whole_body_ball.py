"""Ball (spherical) joints in the whole-body queries: crba, jacobian (WORLD, LOCAL, LOCAL_WORLD_ALIGNED),
com, rnea_derivatives, aba_derivatives, minv, the regressor and hybrid dynamics (hd, with contacts and
with external wrenches) against Pinocchio's crba, getFrameJacobian, centerOfMass / jacobianCenterOfMass,
computeRNEADerivatives, computeABADerivatives, computeMinverse, computeJointTorqueRegressor,
constraintDynamics and aba with fext, 1e-9 relative (matrices: to their largest entry), on
dm_control's humanoid with ball abdomen, hips and shoulders on its free joint and on test_ball_joint.py's
models (ball joints between hinges; under a free body). The Pinocchio models are built from MuJoCo's
compiled numbers with JointModelSpherical (tests/ball_models.py), checked against MuJoCo's mj_rne first.
A ball joint's columns (3) and derivative columns are Pinocchio's: its v is the child's angular velocity
in child axes, d/dq in the tangent convention (q (+) dx = q exp(dx))."""
import numpy as np
import pinocchio as pin
import pytest

import ball_models as balls
from conftest import out_name
from kin_cases import output_of, rel_error
from pin_oracle import constraint_dynamics

TOL = 1e-9
FRAMES = {"humanoid": ["left_hand", "right_foot", "head"], "chain": ["b3", "pendulum"], "float": ["lower", "tail"]}
REFERENCES = {"world": pin.WORLD, "local": pin.LOCAL, "local_world_aligned": pin.LOCAL_WORLD_ALIGNED}


class Model:
    def __init__(self, name, tmp_path_factory):
        self.name = name
        self.path = balls.write_model(name, tmp_path_factory.mktemp(name))
        mj = balls.rigid_body_model(self.path)
        self.model = balls.pinocchio_model(mj)
        assert balls.check_against_mujoco(mj, self.model) < 1e-12, "the oracle is MuJoCo's robot"
        self.data = self.model.createData()
        self.frames = FRAMES[name]
        self.s = {q: balls.synthesize(self.path, q) for q in ("crba", "com", "rnea_derivatives", "aba_derivatives",
                                                             "minv", "regressor")}
        for ref in REFERENCES:
            self.s["jacobian-" + ref] = balls.synthesize(self.path, "jacobian", frames=self.frames, reference=ref)
        self.layout = balls.Layout(self.model, self.s["crba"])
        for s in self.s.values():
            assert s.joints == self.s["crba"].joints

    def states(self, seed, n=4):
        r = np.random.default_rng(seed)
        return [self.layout.state(r) for _ in range(n)]

    def square(self, A):
        """A Pinocchio nv x nv matrix in kinlog's rows and columns."""
        p = self.layout.pv
        return np.asarray(A)[np.ix_(p, p)]


@pytest.fixture(scope="module", params=balls.MODELS)
def model(request, tmp_path_factory):
    return Model(request.param, tmp_path_factory)


def _pin(model, q, *vs):
    return (model.layout.q_to_pin(q),) + tuple(model.layout.v_to_pin(v) for v in vs)


def test_model_has_ball_joints(model):
    kinds = [j["kind"] for j in model.s["crba"].ir["joints"]]
    assert kinds.count("spherical") >= 2, kinds


def test_crba(model):
    m, d, n = model.model, model.data, model.model.nv
    for q, _v, _a in model.states(5000):
        M = pin.crba(m, d, _pin(model, q)[0])
        M = np.triu(M) + np.triu(M, 1).T
        got = model.s["crba"](q=q)["mass_matrix"].reshape(n, n)
        assert np.array_equal(got, got.T)
        assert rel_error(got, model.square(M)) < TOL, f"{model.name} M"


@pytest.mark.parametrize("ref", sorted(REFERENCES))
def test_jacobian(model, ref):
    m, d = model.model, model.data
    s = model.s["jacobian-" + ref]
    for q, _v, _a in model.states(5100):
        out = s(q=q)
        pin.computeJointJacobians(m, d, _pin(model, q)[0])
        pin.updateFramePlacements(m, d)
        for f in model.frames:
            J = pin.getFrameJacobian(m, d, m.getFrameId(f), REFERENCES[ref])
            got = out[output_of(s, "jac", f)].reshape(6, m.nv)
            assert rel_error(got, model.layout.cols_from_pin(J)) < TOL, f"{model.name} J({f}) {ref}"


def test_com(model):
    m, d = model.model, model.data
    for q, _v, _a in model.states(5200):
        out = model.s["com"](q=q)
        pq = _pin(model, q)[0]
        Jc = pin.jacobianCenterOfMass(m, d, pq)
        pin.centerOfMass(m, d, pq)
        assert rel_error(out["com"], d.com[0]) < TOL and rel_error(out["mass"], [d.mass[0]]) < TOL
        assert rel_error(out["jcom"].reshape(3, m.nv), model.layout.cols_from_pin(Jc)) < TOL, f"{model.name} Jcom"


def test_rnea_derivatives(model):
    m, d, n = model.model, model.data, model.model.nv
    for q, v, a in model.states(5300):
        out = model.s["rnea_derivatives"](q=q, qd=v, qdd=a)
        dq, dv, _M = pin.computeRNEADerivatives(m, d, *_pin(model, q, v, a))
        assert rel_error(out["tau"], model.layout.cols_from_pin(d.tau)) < TOL
        assert rel_error(out["dtau_dq"].reshape(n, n), model.square(dq)) < TOL, f"{model.name} dtau/dq"
        assert rel_error(out["dtau_dqd"].reshape(n, n), model.square(dv)) < TOL, f"{model.name} dtau/dqd"


def test_aba_derivatives_and_minv(model):
    m, d, n = model.model, model.data, model.model.nv
    for q, v, tau in model.states(5400):
        out = model.s["aba_derivatives"](q=q, qd=v, tau=tau)
        dq, dv, Minv = pin.computeABADerivatives(m, d, *_pin(model, q, v, tau))
        Minv = model.square(np.triu(Minv) + np.triu(Minv, 1).T)
        assert rel_error(out["qdd"], model.layout.cols_from_pin(d.ddq)) < TOL
        assert rel_error(out["dqdd_dq"].reshape(n, n), model.square(dq)) < TOL, f"{model.name} dqdd/dq"
        assert rel_error(out["dqdd_dqd"].reshape(n, n), model.square(dv)) < TOL, f"{model.name} dqdd/dqd"
        assert rel_error(out["minv"].reshape(n, n), Minv) < TOL, f"{model.name} M^-1 (aba_derivatives)"
        mi = model.s["minv"](q=q)["minv"].reshape(n, n)
        expected = pin.computeMinverse(m, d, _pin(model, q)[0])
        assert rel_error(mi, model.square(np.triu(expected) + np.triu(expected, 1).T)) < TOL, f"{model.name} minv"


def test_rnea_derivatives_are_differences_of_rnea(model):
    """dtau/dq in the tangent convention by central differences of kinlog's own RNEA (tau of
    rnea_derivatives) along q (+) h e_k (pin.integrate): independent of Pinocchio's derivatives."""
    m, n, L, h = model.model, model.model.nv, model.layout, 1e-6
    s = model.s["rnea_derivatives"]
    q, v, a = model.states(5500, n=1)[0]
    pq = L.q_to_pin(q)

    def kq(p):
        out = np.empty(L.kq)
        for ik, nk, ip, npin in L.slices:
            out[ik:ik + nk] = p[ip:ip + npin]
        return out
    cols = []
    for k in range(n):
        e = np.zeros(n)
        e[L.pv[k]] = h
        plus, minus = s(q=kq(pin.integrate(m, pq, e)), qd=v, qdd=a), s(q=kq(pin.integrate(m, pq, -e)), qd=v, qdd=a)
        cols.append((plus["tau"] - minus["tau"]) / (2 * h))
    assert rel_error(s(q=q, qd=v, qdd=a)["dtau_dq"].reshape(n, n), np.array(cols).T) < 1e-6


def test_regressor(model):
    m, d = model.model, model.data
    nb = m.njoints - 1
    order = [m.getJointId(j["name"]) - 1 for j in model.s["regressor"].ir["joints"]]   # column blocks by joint
    cols = np.concatenate([np.arange(10 * o, 10 * o + 10) for o in order])
    pi = np.concatenate([m.inertias[j].toDynamicParameters() for j in range(1, m.njoints)])
    for q, v, a in model.states(5600):
        Y = model.s["regressor"](q=q, qd=v, qdd=a)["regressor"].reshape(m.nv, 10 * nb)
        pq, pv, pa = _pin(model, q, v, a)
        Yp = pin.computeJointTorqueRegressor(m, d, pq, pv, pa)
        assert rel_error(Y, Yp[model.layout.pv][:, cols]) < TOL, f"{model.name} Y"
        tau = pin.rnea(m, d, pq, pv, pa)
        assert rel_error(Y @ pi[cols], model.layout.cols_from_pin(tau)) < TOL, f"{model.name} Y pi = tau"


# hybrid dynamics: contacts on frames below ball joints (full row rank on each model: not the pendulum, whose
# origin a 3D contact would hold at a fixed distance from its pivot), and external wrenches
HD_CONTACTS = {"humanoid": [("right_foot", "6d"), ("left_foot", "3d"), ("left_hand", "3d")],
               "chain": [("b3", "3d")], "float": [("tail", "3d"), ("lower", "3d")]}


def test_hybrid_dynamics_with_contacts(model):
    """hd with contacts against pinocchio.constraintDynamics (tests/pin_oracle.py): qdd and the contact
    forces nu (Pinocchio's lambda_c, in the order the contacts are given)."""
    m, d = model.model, model.data
    contacts = HD_CONTACTS[model.name]
    s = balls.synthesize(model.path, "hd", constraints=dict(contacts))
    n = sum(6 if k == "6d" else 3 for _f, k in contacts)
    assert s.joints == model.s["crba"].joints and s.inputs == ["q", "qd", "tau", "beta"]
    for q, v, tau in model.states(5700, n=6):
        qdd, lam = constraint_dynamics(m, d, *_pin(model, q, v, tau), contacts)
        out = s(q=q, qd=v, tau=tau, beta=np.zeros(n))
        assert rel_error(out["qdd"], model.layout.cols_from_pin(qdd)) < TOL, f"{model.name} qdd"
        assert rel_error(out["nu"], lam) < TOL, f"{model.name} contact forces"


def test_hybrid_dynamics_with_external_wrenches(model):
    """hd with wrenches on frames ([force; torque] in the frame's axes, about its origin) against pin.aba
    with fext, each wrench placed on its frame's joint."""
    m, d = model.model, model.data
    frames = model.frames
    s = balls.synthesize(model.path, "hd", wrenches=frames)
    r = np.random.default_rng(5800)
    for q, v, tau in model.states(5800, n=6):
        w = {f: r.uniform(-10, 10, 6) for f in frames}
        fext = [pin.Force.Zero() for _ in range(m.njoints)]
        for f in frames:
            fr = m.frames[m.getFrameId(f)]
            fext[fr.parentJoint] += fr.placement.act(pin.Force(w[f]))
        pq, pv, ptau = _pin(model, q, v, tau)
        expected = pin.aba(m, d, pq, pv, ptau, fext)
        got = s(q=q, qd=v, tau=tau, **{out_name("fext", f): w[f] for f in frames})["qdd"]
        assert rel_error(got, model.layout.cols_from_pin(expected)) < TOL, f"{model.name} qdd with fext"
