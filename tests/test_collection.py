"""Every URDF of example-robot-data through kinlog's RNEA and ABA against Pinocchio's
buildModelFromUrdf (fixed base), random states, 1e-9 relative.

Each file either matches, or is refused with the reason this test names and asserts:
  - Pinocchio cannot load it either (kinlog must refuse it too, with a ModelError), or
  - it has a floating or planar joint (EXPECTED_REFUSALS): fixed-base kinlog refuses those until the
    floating-base work lands (then the entry goes and the file must match).
SHACL validation is skipped (validate=False, the CLI's --no-validate): it is most of a cold synthesis
(seconds to minutes per robot and query), the importer's output conforming is tested by
tests/test_urdf_import.py, and what is compared here is the numbers; the inertia policy and the rules'
checks still run. Synthesis runs in a process pool (KINLOG_SWEEP_JOBS, default 2); solvers are cached by content
(kinlog.synthesize), so a second run only loads libraries; the cold sweep's time is logged in
KINLOG_CACHE/sweep/collection-sweep.log (nothing here is timed).

Files that Pinocchio reads as the same model (names, joints, placements, inertias: 8 of the 68 it loads,
e.g. ur5_joint_limited_robot.urdf, panda_collision.urdf) are compared once, as tests/test_frames_collection.py
does. The form of the C: a robot of at most SCALAR_DOF degrees of freedom (34 of the 61 models compared:
arms, hands, legs, quadrupeds) is compared in the default scalar form (policy specialize), a larger one
in the kernels form of the same IR; the scalar ABA of a 30-to-100-DoF robot is 15-50 s of gcc each, half
of the cold sweep's 610 s on two cores, and the scalar form costs about twice the kernels' at any size
(dm_control's humanoid, 27 DoF, CRBA: 2.3 s against 1.1 s). The scalar form
of the large robots is compared by tests/test_urdf_robots.py and tests/test_aba.py (Talos), and
measured by make bench.
"""
import hashlib
import os
import warnings
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import pytest

from kinlog.targets import example_robot_data

try:
    ROBOTS = example_robot_data()
except FileNotFoundError:
    ROBOTS = None
TOL = 1e-9
STATES = 4
FLOATING = "type 'floating' is not supported"
PLANAR = "type 'planar' is not supported"
# file (relative to example-robot-data/robots) -> words the refusal must contain
# (none today: the collection's two files that mention a floating joint, g1_29dof*, have it only in
# an XML comment; Pinocchio and kinlog load them and match)
EXPECTED_REFUSALS = {}
SCALAR_DOF = 12


def _digest(model):
    """What Pinocchio read: each joint's name, type, parent, placement and body inertia."""
    import numpy as np
    h = hashlib.sha256()
    for j in range(1, model.njoints):
        h.update(f"{model.names[j]}|{model.joints[j].shortname()}|{model.parents[j]}|"
                 f"{np.round(model.jointPlacements[j].homogeneous, 12).tobytes().hex()}|"
                 f"{np.round(model.inertias[j].toDynamicParameters(), 12).tobytes().hex()}".encode())
    return h.hexdigest()


def _files():
    """Every URDF of the collection, one per model Pinocchio reads the same (a joint-limited or
    collision-mesh twin is compared once; a file Pinocchio cannot load is kept: its refusal is tested);
    KINLOG_SWEEP_ONLY=word,word: only paths containing one of them."""
    files = sorted(str(p.relative_to(ROBOTS)) for p in ROBOTS.rglob("*.urdf")) if ROBOTS else []
    only = [w for w in os.environ.get("KINLOG_SWEEP_ONLY", "").split(",") if w]
    files = [f for f in files if any(w in f for w in only)] if only else files
    if not files:
        return []
    import pinocchio as pin
    seen, out = set(), []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for f in files:
            try:
                d = _digest(pin.buildModelFromUrdf(str(ROBOTS / f)))
            except Exception:  # noqa: BLE001 - Pinocchio cannot load it: compared as a refusal
                d = f
            if d not in seen:
                seen.add(d)
                out.append(f)
    return out


def _sweep_one(rel):
    """(kind, detail) for one file: ('pinocchio', message) when Pinocchio cannot load it, then
    ('refused', message) or ('compared', {'rnea': e, 'aba': e})."""
    import pinocchio as pin
    from kinlog.base.errors import KinlogError
    from pin_oracle import max_rel_errors
    path = ROBOTS / rel
    try:
        model = pin.buildModelFromUrdf(str(path))
    except Exception as e:  # noqa: BLE001 - any Pinocchio failure is "cannot load"
        model, pin_error = None, f"{type(e).__name__}: {e}"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            if model is None:
                import kinlog
                kinlog.synthesize(path, query="rnea", validate=False)
                return ("pinocchio", pin_error, None)
            form = "scalar" if model.nv <= SCALAR_DOF else "kernels"
            return ("compared", max_rel_errors(path, states=STATES, model=model, validate=False,
                                               policies={"specialize": form}), None)
        except (KinlogError, OSError, ValueError) as e:
            return ("refused", str(e), None if model is not None else pin_error)


@pytest.fixture(scope="module")
def sweep():
    if ROBOTS is None:
        pytest.skip("example-robot-data is not installed")
    jobs = int(os.environ.get("KINLOG_SWEEP_JOBS", "2"))
    files = FILES
    if jobs <= 1:
        return dict(zip(files, map(_sweep_one, files)))
    import multiprocessing
    ctx = multiprocessing.get_context("spawn")        # no forked clingo / rdflib state
    tests = str(Path(__file__).parent)
    # each result is logged as it comes (KINLOG_CACHE/collection-sweep.log): a long cold run shows progress
    from kinlog.base.paths import cache_dir
    log = cache_dir("sweep") / "collection-sweep.log"
    log.parent.mkdir(parents=True, exist_ok=True)
    t0, out = time.perf_counter(), {}
    with ProcessPoolExecutor(jobs, mp_context=ctx, initializer=_init, initargs=(tests,)) as pool, \
            open(log, "a") as f:
        futures = {pool.submit(_sweep_one, rel): rel for rel in files}
        for fut in as_completed(futures):
            out[futures[fut]] = fut.result()
            kind, detail, _pin = out[futures[fut]]
            f.write(f"{time.perf_counter() - t0:8.1f} s  {futures[fut]}: {kind} {str(detail)[:200]}\n")
            f.flush()
    return out


def _init(tests):
    import sys
    sys.path.insert(0, tests)


FILES = _files()


@pytest.mark.parametrize("rel", FILES or ["(example-robot-data absent)"])
def test_collection_file(sweep, rel):
    kind, detail, pin_error = sweep[rel]
    if rel in EXPECTED_REFUSALS:
        assert kind == "refused" and EXPECTED_REFUSALS[rel] in detail, (kind, detail)
        return
    if kind == "refused" and pin_error is not None:
        return                          # Pinocchio cannot load it either: refused by both
    assert kind != "pinocchio", f"{rel}: Pinocchio refuses it ({detail}) but kinlog accepted it"
    assert kind == "compared", f"{rel}: refused without an expected reason: {detail}"
    assert detail["rnea"] < TOL and detail["aba"] < TOL, f"{rel}: {detail}"


def test_expected_refusals_exist(sweep):
    """The expected-refusal list names real files of the collection (no stale entries)."""
    assert set(EXPECTED_REFUSALS) <= set(sweep)
