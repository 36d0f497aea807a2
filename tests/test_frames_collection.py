"""Every named frame of example-robot-data's URDFs (Pinocchio's BODY, JOINT and FIXED_JOINT frames, and
`universe`) by its name: kinlog's Jacobian and pose of the frame named so equal Pinocchio's
getFrameJacobian and data.oMf, 1e-9 relative, on a fixed base (Jacobians in LOCAL) and on a floating base
(pin.JointModelFreeFlyer(), Jacobians in WORLD); vectors pass unchanged.

One solver per robot and base computes every frame at once: a jacobian query of all frame names, with
their poses as outputs too (outputs=[("pose", name)]); a frame with two names (a link and its joint) is
one output answering to both. Identical models (the same kinematics under two files, e.g. a joint-limited
twin) are compared once. Synthesis runs in a process pool (KINLOG_SWEEP_JOBS, default 2), SHACL
validation is skipped as in tests/test_collection.py, and solvers are cached by content; the cold sweep's
time is logged in KINLOG_CACHE/sweep/frames-sweep.log (nothing here is timed).

The floating base is compared on the robots of at most FLOATING_FRAMES named frames (the free flyer's
columns and poses are the same for every frame; the larger robots' frames are compared on the fixed base):
the floating half of the larger robots was a quarter of the sweep's time, in a test run near CI's limit.

The form of the C: the kernels form (policy specialize: kernels). What is tested here, which frame a name
selects and its Jacobian and pose, is decided in the IR, before the form; the scalar form is the kernels'
own arithmetic recorded and folded (tests/test_specialize.py), compared on frames by tests/test_frames.py
and on the collection's RNEA and ABA by tests/test_collection.py. The scalar form costs twice the time
here (the all-frames solver of z1, solo12, so101: 1.3-1.7 s against 0.6-0.85 s in the kernels form; its
trace's compile and rules), and a large robot's (g1: 78 frames, 13,600 output entries in one function)
had made the sweep 4,900 process-seconds, most of it gcc on those functions. In the kernels form the cold
sweep is 156 process-seconds (80 s on two cores, alone).
"""
import hashlib
import os
import time
import warnings
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np
import pytest

from kinlog.targets import example_robot_data

try:
    ROBOTS = example_robot_data()
except FileNotFoundError:
    ROBOTS = None
TOL = 1e-9
STATES = 3
BASES = ("fixed", "floating")
FLOATING_FRAMES = 40


def _model(path, base):
    import pinocchio as pin
    return pin.buildModelFromUrdf(str(path), *([pin.JointModelFreeFlyer()] if base == "floating" else []))


def _digest(model):
    """The kinematics Pinocchio read: frames (name, type, parent, placement) and joints (type, placement)."""
    h = hashlib.sha256()
    for f in model.frames:
        h.update(f"{f.name}|{f.type}|{f.parentJoint}|{np.round(f.placement.homogeneous, 12).tobytes().hex()}".encode())
    for j in range(1, model.njoints):
        h.update(f"{model.joints[j].shortname()}|{np.round(model.jointPlacements[j].homogeneous, 12).tobytes().hex()}"
                 .encode())
    return h.hexdigest()


def _files():
    """The collection's URDFs that Pinocchio loads, one per distinct model (KINLOG_SWEEP_ONLY=word,...)."""
    if ROBOTS is None:
        return []
    only = [w for w in os.environ.get("KINLOG_SWEEP_ONLY", "").split(",") if w]
    seen, out = set(), []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for p in sorted(ROBOTS.rglob("*.urdf")):
            rel = str(p.relative_to(ROBOTS))
            if only and not any(w in rel for w in only):
                continue
            try:
                model = _model(p, "fixed")
            except Exception:  # noqa: BLE001 - Pinocchio cannot load it: test_collection.py covers the refusal
                continue
            d = _digest(model)
            if d not in seen:
                seen.add(d)
                out.append(rel)
                _NAMES[rel] = len(set(f.name for f in model.frames))
    return out


_NAMES = {}      # file -> its number of distinct frame names (_files)


def _cases():
    """(file, base): every distinct model on the fixed base, those of at most FLOATING_FRAMES names floating."""
    return [(rel, base) for rel in _files() for base in BASES if base == "fixed" or _NAMES[rel] <= FLOATING_FRAMES]


def _ambiguous(model):
    """The names Pinocchio gives two different frames (on different joints or at different placements)."""
    seen = {}
    for f in model.frames:
        seen.setdefault(f.name, set()).add((f.parentJoint, np.round(f.placement.homogeneous, 12).tobytes()))
    return {n for n, frames in seen.items() if len(frames) > 1}


def _layout(model, solver):
    """(Pinocchio's configuration -> kinlog's q, kinlog's velocity index of each of Pinocchio's): joint
    by joint, by name (the orders may differ: test_collection.py compares through the same mapping); a
    continuous joint's (cos, sin) as its angle where kinlog takes one."""
    pin_joint = {model.names[j]: model.joints[j] for j in range(1, model.njoints)}
    kin = solver.ir["joints"]
    assert sorted(j["name"] for j in kin) == sorted(pin_joint), "Pinocchio's joints"
    cols = np.empty(model.nv, dtype=int)
    for j in kin:
        jm = pin_joint[j["name"]]
        cols[jm.idx_v:jm.idx_v + jm.nv] = np.arange(j["idx_v"], j["idx_v"] + j["nv"])

    def q_of(q):
        out = np.empty(solver.interface["nq"])
        for j in kin:
            jm = pin_joint[j["name"]]
            x = q[jm.idx_q:jm.idx_q + jm.nq]
            out[j["idx_q"]:j["idx_q"] + j["nq"]] = [np.arctan2(x[1], x[0])] if jm.nq == 2 and j["nq"] == 1 else x
        return out
    return q_of, cols


def _sweep_one(rel, base):
    """(max relative error of the Jacobians, of the poses, number of frames compared, seconds, the form
    of the C printed) for one robot. A name Pinocchio gives two different frames (a link and a joint that
    are not its child link) is refused by kinlog, naming both: those frames are checked to be refused,
    the others compared."""
    import pinocchio as pin
    import kinlog
    from kinlog.base.errors import QueryError
    path = ROBOTS / rel
    model = _model(path, base)
    data = model.createData()
    shared = _ambiguous(model)
    names = [n for n in dict.fromkeys(f.name for f in model.frames) if n not in shared]
    ref = "local" if base == "fixed" else "world"
    fb = base == "floating"
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")          # the published inertias' warnings: tested elsewhere
        s = kinlog.synthesize(path, query="jacobian", frames=names, outputs=[("pose", n) for n in names],
                              reference=ref, floating_base=fb, validate=False, policies={"specialize": "kernels"})
        for n in sorted(shared):
            try:
                kinlog.synthesize(path, query="fpk", frames=[n], floating_base=fb, validate=False)
            except QueryError as e:
                assert "names two frames" in str(e), e
            else:
                raise AssertionError(f"{n!r} names two frames of Pinocchio's model, kinlog took one")
    seconds = time.perf_counter() - t0
    printed = "scalar" if "Scalar form (policy specialize)" in (s.directory / f"{s.name}.c").read_text() else "kernels"
    q_of, cols = _layout(model, s)
    lo = np.maximum(model.lowerPositionLimit, -np.pi)
    hi = np.minimum(model.upperPositionLimit, np.pi)
    if base == "floating":
        lo[:3], hi[:3] = -1.0, 1.0
    r = pin.ReferenceFrame.LOCAL if ref == "local" else pin.ReferenceFrame.WORLD
    err = {"jacobian": 0.0, "pose": 0.0}
    np.random.seed(2601)                         # pin.randomConfiguration draws from numpy's generator
    for _ in range(STATES):
        q = pin.randomConfiguration(model, lo, hi)
        out = s(q=q_of(q)) if s.inputs else s()
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        for k, f in enumerate(model.frames):
            key = f.name
            if key in shared:
                continue
            M = data.oMf[k]
            pose = M.homogeneous                     # the Python solver gives a pose as its 4 x 4 matrix
            if model.nv:         # without degrees of freedom there is no Jacobian (and Pinocchio's crashes)
                J = pin.getFrameJacobian(model, data, k, r)
                jac = out[_out("jac", key)].reshape(6, model.nv)[:, cols]
                err["jacobian"] = max(err["jacobian"], float(np.max(np.abs(jac - J) / (1 + np.abs(J)))))
            err["pose"] = max(err["pose"], float(np.max(np.abs(out[_out("pose", key)] - pose) / (1 + np.abs(pose)))))
    return err["jacobian"], err["pose"], sum(f.name not in shared for f in model.frames), seconds, printed


def _out(prefix, name):
    import re
    return f"{prefix}_{re.sub(r'[^A-Za-z0-9_]', '_', name)}"


def _guarded(rel, base):
    try:
        return ("compared", _sweep_one(rel, base))
    except Exception as e:  # noqa: BLE001 - reported by the test of this robot
        return ("failed", f"{type(e).__name__}: {e}")


@pytest.fixture(scope="module")
def sweep():
    if ROBOTS is None:
        pytest.skip("example-robot-data is not installed")
    jobs = int(os.environ.get("KINLOG_SWEEP_JOBS", "2"))
    todo = CASES
    if jobs <= 1:
        return {t: _guarded(*t) for t in todo}
    import multiprocessing
    from kinlog.base.paths import cache_dir
    log = cache_dir("sweep") / "frames-sweep.log"
    log.parent.mkdir(parents=True, exist_ok=True)
    out, t0 = {}, time.perf_counter()
    with ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn"), initializer=_init,
                             initargs=(str(Path(__file__).parent),)) as pool, open(log, "a") as f:
        futures = {pool.submit(_guarded, *t): t for t in todo}
        for fut in as_completed(futures):
            out[futures[fut]] = fut.result()
            kind, detail = out[futures[fut]]
            f.write(f"{time.perf_counter() - t0:8.1f} s  {futures[fut]}: {kind} {str(detail)[:200]}\n")
            f.flush()
        f.write(f"{time.perf_counter() - t0:8.1f} s  sweep of {len(todo)} done\n")
    return out


def _init(tests):
    import sys
    sys.path.insert(0, tests)


CASES = _cases()      # Pinocchio loads the collection once, for the parameters and the sweep


@pytest.mark.parametrize("rel, base", CASES or [("(example-robot-data absent)", "fixed")])
def test_every_named_frame(sweep, rel, base):
    kind, detail = sweep[(rel, base)]
    assert kind == "compared", f"{rel} ({base} base): {detail}"
    jac, pose, _frames, _seconds, _form = detail
    assert jac < TOL and pose < TOL, f"{rel} ({base} base): Jacobian {jac}, pose {pose}"


def test_the_sweep_covers_the_collection(sweep):
    """Most of the collection is compared (the distinct models Pinocchio loads), every frame type."""
    assert len({rel for rel, _b in sweep}) >= 50
    assert sum(d[2] for k, d in sweep.values() if k == "compared") > 3000
    forms = {d[4] for k, d in sweep.values() if k == "compared"}
    assert forms == {"kernels"}, forms
