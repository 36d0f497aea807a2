"""The quadrupeds of example-robot-data with a floating base ("and on the
quadrupeds of the collection once the import issue lets them load"): RNEA, ABA and CRBA of
kinlog.synthesize(urdf, floating_base=True) against Pinocchio's buildModelFromUrdf(urdf,
pin.JointModelFreeFlyer()), random states with random unit quaternions, 1e-9 relative.

solo12 and talos_full_v2 have their own, fuller tests (test_floating_base.py, test_whole_body_floating.py).
SHACL validation is skipped here (validate=False), as in the collection sweep: the importer's output
conforming is tested elsewhere, and what is compared is the numbers."""
import warnings

import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import assert_close, rng
from kinlog.targets import example_robot_data
from test_floating_base import Layout, random_state

try:
    ROBOTS = example_robot_data()
except FileNotFoundError:
    ROBOTS = None
FILES = ["a1_description/urdf/a1.urdf", "anymal_b_simple_description/robots/anymal.urdf",
         "anymal_c_simple_description/urdf/anymal.urdf", "b1_description/urdf/b1.urdf",
         "go1_description/urdf/go1.urdf", "go2_description/urdf/go2.urdf",
         "hyq_description/robots/hyq_no_sensors.urdf", "laikago_description/urdf/laikago.urdf",
         "solo_description/robots/solo.urdf"]
STATES = 4


@pytest.fixture(scope="module", params=FILES)
def robot(request):
    if ROBOTS is None:
        pytest.skip("example-robot-data is not installed")
    path = ROBOTS / request.param
    if not path.exists():
        pytest.skip(f"{request.param} is not in this example-robot-data")
    model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")          # the published inertias' warnings: tested elsewhere
        solvers = {q: kinlog.synthesize(path, query=q, floating_base=True, validate=False)
                   for q in ("rnea", "aba", "crba")}
    return request.param, model, solvers


def test_rnea_aba_crba(robot):
    name, model, solvers = robot
    data = model.createData()
    L = Layout(model, solvers["rnea"])
    for i in range(STATES):
        q, qd, qdd, tau, _ = random_state(rng(700 + i), solvers["rnea"].interface["nq"], model.nv)
        qp, vp = L.q_to_pin(q), L.v_to_pin(qd)
        assert_close(solvers["rnea"](q=q, qd=qd, qdd=qdd)["tau"],
                     L.v_from_pin(pin.rnea(model, data, qp, vp, L.v_to_pin(qdd))),
                     rtol=1e-9, atol=1e-9, what=f"{name} floating RNEA")
        assert_close(solvers["aba"](q=q, qd=qd, tau=tau)["qdd"],
                     L.v_from_pin(pin.aba(model, data, qp, vp, L.v_to_pin(tau))),
                     rtol=1e-9, atol=1e-8, what=f"{name} floating ABA")
        M = solvers["crba"](q=q)["mass_matrix"]
        assert M.shape == (model.nv, model.nv)
        Mp = pin.crba(model, data, qp)
        Mp = np.triu(Mp) + np.triu(Mp, 1).T
        assert_close(M, Mp[np.ix_(L.pv, L.pv)], rtol=1e-9, atol=1e-9, what=f"{name} floating CRBA")
