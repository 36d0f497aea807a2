"""End to end on the Kinova Gen3: JSON-LD -> facts -> rules -> IR -> C -> numbers, against Pinocchio.

Both the project's own model and the upstream files (when ../shared/reference is present) are checked
for every frame's pose, every segment's twist and acceleration, and RNEA torques, at random states.
"""
import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import (DATA, QUERIES, UPSTREAM_CONTEXTS, assert_close, gen3_files, pose44, rng,
                      upstream_files)

N = 100


def _variants():
    return ["project", "upstream"]


def _synth(variant, query):
    if variant == "project":
        return kinlog.synthesize(gen3_files(), query=QUERIES / f"{query}.jsonld")
    return kinlog.synthesize(upstream_files(), query=DATA / f"upstream-gen3-{query}.jsonld",
                             context_map=UPSTREAM_CONTEXTS)


def _frames_expected(model, data):
    """Pinocchio's placement of each kinlog frame: linkN-root = body frame of link N,
    linkN-jointM = joint M's placement before its rotation, world-frame and link0-root = identity."""
    out = {"world_frame": pin.SE3.Identity(), "link0_root": pin.SE3.Identity()}
    for j in range(1, model.njoints):
        name = model.names[j]                     # jointK
        k = int(name[len("joint"):])
        out[f"link{k}_root"] = data.oMi[j]
        out[f"link{k - 1}_joint{k}"] = data.oMi[model.parents[j]] * model.jointPlacements[j]
    return out


@pytest.mark.parametrize("variant", _variants())
def test_fpk_every_frame(variant, gen3_pin):
    solver = _synth(variant, "fpk")
    data = gen3_pin.createData()
    expected_names = None
    for i in range(N):
        q = rng(i).uniform(-np.pi, np.pi, 7)
        out = solver(q=q)
        pin.forwardKinematics(gen3_pin, data, q)
        exp = _frames_expected(gen3_pin, data)
        poses = {k[len("pose_"):]: v for k, v in out.items()}
        expected_names = expected_names or set(exp) - {"world_frame"}
        assert set(poses) == expected_names, "FPK must output every frame but the root"
        for f, M in exp.items():
            if f in poses:
                assert_close(poses[f], pose44(M), rtol=0, atol=1e-12, what=f"pose of {f}")


@pytest.mark.parametrize("variant", _variants())
def test_fvk_fak_twists_and_accelerations(variant, gen3_pin):
    fvk, fak = _synth(variant, "fvk"), _synth(variant, "fak")
    data = gen3_pin.createData()
    for i in range(N):
        r = rng(1000 + i)
        q, qd, qdd = r.uniform(-np.pi, np.pi, 7), r.uniform(-2, 2, 7), r.uniform(-5, 5, 7)
        pin.forwardKinematics(gen3_pin, data, q, qd, qdd)
        v_out, a_out = fvk(q=q, qd=qd), fak(q=q, qd=qd, qdd=qdd)
        for j in range(1, gen3_pin.njoints):
            k = int(gen3_pin.names[j][len("joint"):])
            assert_close(v_out[f"twist_link{k}_root"], data.v[j].vector, what=f"twist of link{k}")
            assert_close(a_out[f"acc_link{k}_root"], data.a[j].vector, what=f"acceleration of link{k}")
            assert_close(a_out[f"pose_link{k}_root"], pose44(data.oMi[j]), what=f"pose of link{k}")


@pytest.mark.parametrize("variant", _variants())
def test_rnea_matches_pinocchio(variant, gen3_pin):
    solver = _synth(variant, "rnea")
    assert solver.joints == [f"joint{k}" for k in range(1, 8)]
    data = gen3_pin.createData()
    for i in range(N):
        r = rng(2000 + i)
        q, qd, qdd = r.uniform(-np.pi, np.pi, 7), r.uniform(-2, 2, 7), r.uniform(-5, 5, 7)
        tau = pin.rnea(gen3_pin, data, q, qd, qdd)
        assert_close(solver(q=q, qd=qd, qdd=qdd)["tau"], tau, what="RNEA torques")


@pytest.mark.parametrize("variant", _variants())
def test_single_pose_query_needs_fewer_closures(variant, gen3_pin):
    full, ee = _synth(variant, "fpk"), _synth(variant, "fpk-ee")
    assert len(ee.ir["schedule"]) < len(full.ir["schedule"])
    assert set(ee.outputs) == {"pose_link7_root"}
    data = gen3_pin.createData()
    for i in range(20):
        q = rng(3000 + i).uniform(-np.pi, np.pi, 7)
        pin.forwardKinematics(gen3_pin, data, q)
        assert_close(ee(q=q)["pose_link7_root"], pose44(data.oMi[7]), rtol=0, atol=1e-12, what="EE pose")
