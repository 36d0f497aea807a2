"""The dual-arm case study (case_study/dual_arm.py, `make case-study-dual-arm`), a short run: two Gen3 arms
(instances of one model) on a parked mobile base carry a box; the plant is the system's closed-chain
forward dynamics, the controller its closed-chain inverse dynamics (the box's wrench shared by the
welds, plus a regulated squeeze). Both are the solvers tests/test_system_closed.py checks against
Pinocchio; here they run together in C: the box follows its trajectory, the squeeze its set point,
and the plant's proof bundle verifies."""
import json

import numpy as np
import pytest

from kinlog.datalog import checker

SECONDS = 0.6


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    from case_study import dual_arm
    out = tmp_path_factory.mktemp("dual-arm")
    sim, irs = dual_arm.prepare(out, proofs=("plant",))
    csv, summary = dual_arm.simulate(sim, out, SECONDS)
    with open(csv) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    return {"out": out, "irs": irs, "summary": summary, "col": {n: data[:, i] for i, n in enumerate(names)},
            "names": names, "rows": data.shape[0], "dual_arm": dual_arm}


def test_the_system_is_two_instances_of_one_gen3_and_a_box(run):
    joints = [j["name"] for j in run["irs"]["plant"]["joints"]]
    assert joints == [f"{p}/joint{k}" for p in ("left", "right") for k in range(1, 8)] + ["box/root_joint"]
    assert [j["name"] for j in run["irs"]["id"]["joints"]] == joints
    plant_out = {v["term"] for v in run["irs"]["plant"]["variables"].values() if v["role"] == "output"}
    assert sum(t.startswith("grasp_wrench(") for t in plant_out) == 2


def test_the_box_tracks_and_the_squeeze_follows(run):
    c, s = run["col"], run["summary"]
    assert run["rows"] == round(SECONDS / run["dual_arm"].SCENARIO["period"])
    ep = np.linalg.norm(np.stack([c["ep_x"], c["ep_y"], c["ep_z"]]), axis=0)
    eo = np.linalg.norm(np.stack([c["eo_x"], c["eo_y"], c["eo_z"]]), axis=0)
    assert ep.max() < 1e-5 and eo.max() < 1e-4, (ep.max(), eo.max())
    assert np.max(np.abs(c["squeeze"] - c["squeeze_ref"])) < 1e-6
    assert s["max_grasp_gap_m"] < 1e-6            # the welds drift only by the integration's error
    box_z = c["box_z"]
    assert box_z[-1] > box_z[0] + 1e-4, "the box is lifted"
    assert all(s["ns_per_period"][k] > 0 for k in ("plant_forward_dynamics", "controller_inverse_dynamics"))


def test_the_plants_proof_bundle_verifies(run):
    assert checker.main([str(run["out"] / "plant" / "proofs"), "--rules", str(run["dual_arm"].ROOT / "rules")]) == 0


def test_the_summary_is_json_with_each_solvers_cost(run):
    s = json.loads((run["out"] / "summary.json").read_text())
    assert set(s["ns_per_period"]) == {"plant_forward_dynamics", "controller_inverse_dynamics", "controller_fpk",
                                       "controller_jacobian", "controller_fak", "controller_total"}


def test_the_grasps_carry_the_box(run):
    """At t = 0 the box is at rest, level, and starts along its reference: the two grasp forces (the
    plant's wrenches, moved from the handles' axes, x-rotated by +-90 degrees, to the world's) sum to
    m (a_ref - g); the squeeze cancels between them."""
    c, sc = run["col"], run["dual_arm"].SCENARIO
    w = 2 * np.pi / sc["trajectory_period"]
    a_ref = np.array(sc["amplitude"]) * w * w / 2
    rx = lambda a: np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])  # noqa: E731
    f = sum(rx(sign * np.pi / 2) @ np.array([c[f"{side}_wrench_f{k}"][0] for k in "xyz"])
            for side, sign in (("left", 1), ("right", -1)))
    np.testing.assert_allclose(f, 3.0 * (a_ref - np.array([0, 0, -9.81])), rtol=1e-6, atol=1e-6)
