"""The centroidal query against Pinocchio: Ag (ccrba, computeCentroidalMap), hg (computeCentroidalMomentum),
dAg (dccrba) and dhg (computeCentroidalMomentumTimeVariation), 1e-9 relative, on ur5, panda, kinova,
solo12 with a fixed base, solo12 and talos_full_v2 with a floating base, and two MJCF models with
ball joints (Pinocchio's JointModelSpherical). Independent identities between kinlog's own outputs:
Ag v = hg, and d(Ag v)/dt = Ag a + dAg v = dhg by central differences of hg along q(t) = q (+) t v,
v(t) = v + t a. Both computations are checked: Ag and hg alone (the default, from subtree inertias in the
segments' frames) and with dAg and dhg (from the bodies' inertias in root axes, rules/world.lp)."""
import numpy as np
import pinocchio as pin
import pytest

from conftest import assert_close, rng
from wb_oracle import CASES, Layout, pin_model, synthesize

STATES = 3


@pytest.fixture(scope="module", params=CASES)
def robot(request, tmp_path_factory):
    path, ff, model = pin_model(request.param, tmp_path_factory)
    s = synthesize(path, ff, "centroidal", outputs=["Ag", "hg", "dAg", "dhg"])
    local = synthesize(path, ff, "centroidal")
    return request.param, model, s, Layout(model, s), local


def test_interface(robot):
    _case, model, s, _lay, local = robot
    assert local.inputs == ["q", "qd"] and sorted(local.outputs) == ["Ag", "hg"]
    assert s.inputs == ["q", "qd", "qdd"]
    assert {n: o["size"] for n, o in s.outputs.items()} == {"Ag": 6 * model.nv, "hg": 6, "dAg": 6 * model.nv,
                                                           "dhg": 6}


def test_against_pinocchio(robot):
    case, model, s, lay, local = robot
    data = model.createData()
    r = rng(301)
    for _ in range(STATES):
        q, v, a = lay.state(r)
        qp, vp, ap = lay.q_to_pin(q), lay.v_to_pin(v), lay.v_to_pin(a)
        out = s(q=q, qd=v, qdd=a)
        Ag = pin.ccrba(model, data, qp, vp)[:, lay.pv]
        hg = data.hg.vector.copy()
        assert_close(out["Ag"].reshape(6, model.nv), Ag, what=f"{case} Ag")
        assert_close(out["Ag"].reshape(6, model.nv), pin.computeCentroidalMap(model, data, qp)[:, lay.pv])
        assert_close(out["hg"], hg, what=f"{case} hg")
        alone = local(q=q, qd=v)
        assert_close(alone["Ag"].reshape(6, model.nv), Ag, what=f"{case} Ag alone")
        assert_close(alone["hg"], hg, what=f"{case} hg alone")
        assert_close(out["hg"], pin.computeCentroidalMomentum(model, data, qp, vp).vector)
        assert_close(out["dAg"].reshape(6, model.nv), pin.dccrba(model, data, qp, vp)[:, lay.pv], what=f"{case} dAg")
        assert_close(out["dhg"], pin.computeCentroidalMomentumTimeVariation(model, data, qp, vp, ap).vector,
                     what=f"{case} dhg")
        assert np.abs(Ag).max() > 1e-3 and np.abs(out["dhg"]).max() > 1e-3     # not trivially zero


def test_identities(robot):
    """Ag v = hg; the rate of change of hg along a motion is Ag a + dAg v (central differences)."""
    case, model, s, lay, _local = robot
    r = rng(302)
    h = 1e-6
    for _ in range(STATES):
        q, v, a = lay.state(r)
        out = s(q=q, qd=v, qdd=a)
        Ag, dAg = out["Ag"].reshape(6, model.nv), out["dAg"].reshape(6, model.nv)
        assert_close(Ag @ v, out["hg"], what=f"{case} Ag v")
        plus = s(q=lay.integrate(q, h * v), qd=v + h * a, qdd=a)["hg"]
        minus = s(q=lay.integrate(q, -h * v), qd=v - h * a, qdd=a)["hg"]
        rate = (plus - minus) / (2 * h)
        scale = np.abs(rate).max()
        assert np.abs(Ag @ a + dAg @ v - rate).max() < 1e-6 * (1 + scale), case
        assert_close(Ag @ a + dAg @ v, out["dhg"], what=f"{case} dhg = Ag a + dAg v")


def test_default_outputs_and_inputs():
    """By default Ag and hg (inputs q, qd); Ag alone takes q only."""
    path, ff, _model = pin_model("ur5")
    s = synthesize(path, ff, "centroidal")
    assert sorted(s.outputs) == ["Ag", "hg"] and s.inputs == ["q", "qd"]
    only = synthesize(path, ff, "centroidal", outputs=["Ag"])
    assert list(only.outputs) == ["Ag"] and only.inputs == ["q"]
