"""The coriolis query against Pinocchio's computeCoriolisMatrix (its factorization), 1e-9 relative, on
ur5, panda, kinova, solo12 with a fixed base, solo12 and talos_full_v2 with a floating base,
and two MJCF models with ball joints. Independent identities with kinlog's own solvers: C v + g = nle
(the nle and gravity queries), and dM/dt = C + C^T with dM/dt by central differences of the crba query
along q(t) = q (+) t v."""
import numpy as np
import pinocchio as pin
import pytest

from conftest import assert_close, rng
from wb_oracle import CASES, Layout, pin_model, synthesize

STATES = 3


@pytest.fixture(scope="module", params=CASES)
def robot(request, tmp_path_factory):
    path, ff, model = pin_model(request.param, tmp_path_factory)
    solvers = {q: synthesize(path, ff, q) for q in ("coriolis", "nle", "gravity", "crba")}
    return request.param, model, solvers, Layout(model, solvers["coriolis"])


def test_against_pinocchio(robot):
    case, model, s, lay = robot
    assert s["coriolis"].inputs == ["q", "qd"] and list(s["coriolis"].outputs) == ["C"]
    data = model.createData()
    r = rng(311)
    for _ in range(STATES):
        q, v, _a = lay.state(r)
        C = s["coriolis"](q=q, qd=v)["C"].reshape(model.nv, model.nv)
        Cp = pin.computeCoriolisMatrix(model, data, lay.q_to_pin(q), lay.v_to_pin(v))
        assert_close(C, lay.m_from_pin(Cp), what=f"{case} C")
        assert np.abs(C - C.T).max() > 1e-6          # C is not symmetric: Pinocchio's factor, not dM/dt / 2


def test_identities(robot):
    case, model, s, lay = robot
    r = rng(312)
    h = 1e-6
    n = model.nv
    for _ in range(STATES):
        q, v, _a = lay.state(r)
        C = s["coriolis"](q=q, qd=v)["C"].reshape(n, n)
        nle, g = s["nle"](q=q, qd=v)["tau"], s["gravity"](q=q)["tau"]
        assert_close(C @ v + g, nle, what=f"{case} C v + g = nle")
        Mp = pin.crba(model, model.createData(), lay.q_to_pin(q))
        assert_close(s["crba"](q=q)["mass_matrix"].reshape(n, n), lay.m_from_pin(np.triu(Mp) + np.triu(Mp, 1).T),
                     what=f"{case} M")                      # (the ball-joint models' first crba oracle)
        M = {k: s["crba"](q=lay.integrate(q, k * h * v))["mass_matrix"].reshape(n, n) for k in (1, -1)}
        dM = (M[1] - M[-1]) / (2 * h)
        assert np.abs(C + C.T - dM).max() < 1e-6 * (1 + np.abs(dM).max()), case
