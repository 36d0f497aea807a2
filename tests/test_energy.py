"""The energy query against Pinocchio's computeKineticEnergy, computePotentialEnergy and
computeMechanicalEnergy (its sign and zero: -sum of m g . c, zero at the root's origin), 1e-9 relative,
on ur5, panda, kinova and solo12 with a fixed base, solo12 and talos_full_v2 with a floating
base, and two MJCF models with ball joints. Independently: the mechanical energy of an unactuated robot
falling under gravity, integrated by RK4 over kinlog's ABA, stays constant."""
import numpy as np
import pinocchio as pin
import pytest

from conftest import assert_close, rng
from wb_oracle import CASES, Layout, pin_model, synthesize

STATES = 3


@pytest.fixture(scope="module", params=CASES)
def robot(request, tmp_path_factory):
    path, ff, model = pin_model(request.param, tmp_path_factory)
    s = synthesize(path, ff, "energy")
    return request.param, path, ff, model, s, Layout(model, s)


def test_against_pinocchio(robot):
    case, _path, _ff, model, s, lay = robot
    assert s.inputs == ["q", "qd"]
    assert sorted(s.outputs) == ["kinetic_energy", "mechanical_energy", "potential_energy"]
    data = model.createData()
    r = rng(321)
    for _ in range(STATES):
        q, v, _a = lay.state(r)
        qp, vp = lay.q_to_pin(q), lay.v_to_pin(v)
        out = s(q=q, qd=v)
        assert_close(out["kinetic_energy"], [pin.computeKineticEnergy(model, data, qp, vp)], what=f"{case} T")
        assert_close(out["potential_energy"], [pin.computePotentialEnergy(model, data, qp)], what=f"{case} V")
        assert_close(out["mechanical_energy"], [pin.computeMechanicalEnergy(model, data, qp, vp)],
                     what=f"{case} E")
        assert out["kinetic_energy"] > 0 and out["potential_energy"] != 0


def test_potential_only_reads_q(robot):
    _case, path, ff, _model, s, lay = robot
    pot = synthesize(path, ff, "energy", outputs=["potential_energy"])
    assert pot.inputs == ["q"] and list(pot.outputs) == ["potential_energy"]
    q, v, _a = lay.state(rng(322))
    np.testing.assert_array_equal(pot(q=q)["potential_energy"], s(q=q, qd=v)["potential_energy"])


@pytest.mark.parametrize("case", ["ur5", "solo12_ff", "ball_float"])
def test_free_fall_conserves_energy(case, tmp_path_factory):
    """1000 steps of 0.2 ms (RK4 on q (+) v) of the unactuated robot from a random state: E(t) = E(0)."""
    path, ff, model = pin_model(case, tmp_path_factory)
    energy, aba = synthesize(path, ff, "energy"), synthesize(path, ff, "aba")
    lay = Layout(model, aba)
    q, v, _a = lay.state(rng(323))
    v *= 0.5
    tau = np.zeros(model.nv)

    def acc(q, v):
        return aba(q=q, qd=v, tau=tau)["qdd"]
    dt = 2e-4
    e0 = energy(q=q, qd=v)["mechanical_energy"]
    t0, v0 = energy(q=q, qd=v)["kinetic_energy"], v.copy()
    for _ in range(1000):
        a1 = acc(q, v)
        v2 = v + dt / 2 * a1
        a2 = acc(lay.integrate(q, dt / 2 * v), v2)
        v3 = v + dt / 2 * a2
        a3 = acc(lay.integrate(q, dt / 2 * v2), v3)
        v4 = v + dt * a3
        a4 = acc(lay.integrate(q, dt * v3), v4)
        q = lay.integrate(q, dt / 6 * (v + 2 * v2 + 2 * v3 + v4))
        v = v + dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
    out = energy(q=q, qd=v)
    assert abs(out["kinetic_energy"] - t0) > 1e-2 * abs(t0), "the robot fell (energy moved between T and V)"
    assert np.abs(v - v0).max() > 1e-2
    assert abs(out["mechanical_energy"] - e0) < 1e-7 * (abs(e0) + abs(t0)), (out["mechanical_energy"], e0)
