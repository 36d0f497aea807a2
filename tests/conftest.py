"""Shared fixtures: paths, the upstream reference (skipped with a reason when absent), oracles."""
import re
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
# the interpreter of the installation users get (make test: .venv), for the tests' subprocesses
PY = str(ROOT / ".venv" / "bin" / "python") if (ROOT / ".venv" / "bin" / "python").exists() else sys.executable

REFERENCE = (ROOT / ".." / "shared" / "reference" / "comp-rob2b").resolve()
UPSTREAM_GEN3 = REFERENCE / "robot-models" / "kinova" / "gen3" / "7dof"
UPSTREAM_CONTEXTS = {"https://comp-rob2b.github.io/metamodels/": str(REFERENCE / "metamodels")}
GEN3 = ROOT / "models" / "kinova-gen3"
QUERIES = ROOT / "models" / "queries"
DATA = ROOT / "tests" / "data"


def write_tree_urdf(path, n, seed=0):
    """A random n-joint tree URDF at path (bench/gentree.py: x/y/z/unaligned axes, prismatic and fixed
    joints), returned."""
    if str(ROOT / "bench") not in sys.path:
        sys.path.insert(0, str(ROOT / "bench"))
    import gentree
    return gentree.write_tree_urdf(path, n, seed=seed)


def gen3_files():
    return sorted(GEN3.glob("*.jsonld"))


def upstream_files():
    if not UPSTREAM_GEN3.exists():
        pytest.skip(f"../shared/reference absent ({UPSTREAM_GEN3} not found): upstream model tests need it")
    return sorted(UPSTREAM_GEN3.glob("*.json"))


@pytest.fixture(scope="session")
def gen3_pin():
    """Pinocchio's model of the Gen3 from the project's URDF with the same parameters (the oracle)."""
    import pinocchio as pin
    model = pin.buildModelFromUrdf(str(DATA / "gen3.urdf"))
    return model


def rng(seed=0):
    return np.random.default_rng(seed)


def out_name(prefix, frame):
    """The output (or input) of a frame by its name: pose_<frame>, twist_<frame>, acc_<frame>, jac_<frame>,
    fext_<frame> (characters that are no C identifier's become '_')."""
    return f"{prefix}_{re.sub(r'[^A-Za-z0-9_]', '_', frame)}"


def pose12(M):
    """A Pinocchio SE3 in the C layout of a pose: R row-major, then p."""
    return np.concatenate([np.asarray(M.rotation).reshape(9), np.asarray(M.translation)])


def pose44(M):
    """A Pinocchio SE3 as the Python API gives a pose: the 4 x 4 homogeneous matrix."""
    return np.asarray(M.homogeneous)


def assert_close(actual, expected, rtol=1e-9, atol=1e-12, what=""):
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    err = np.max(np.abs(actual - expected) / (atol + rtol * np.abs(expected))) if actual.size else 0
    assert np.allclose(actual, expected, rtol=rtol, atol=atol), f"{what}: max scaled error {err}\n{actual}\n{expected}"


@pytest.fixture(scope="module")
def private_cache(tmp_path_factory):
    """Solver, SHACL, fact and RDF caches in a temporary directory, for this process and its subprocesses
    (every cache folder is read from KINLOG_CACHE when it is used: kinlog/base/paths.py)."""
    cache = tmp_path_factory.mktemp("kinlog-cache")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("KINLOG_CACHE", str(cache))
        yield cache


def pin_config(model, x):
    """Pinocchio's configuration with every one-DoF joint at x[idx_v] (x in Pinocchio's velocity order):
    a continuous joint's two entries are (cos, sin) of its angle (JointModelRevoluteUnbounded). kinlog's
    q is this vector, passed unchanged."""
    out = []
    for j in range(1, model.njoints):
        jm = model.joints[j]
        if jm.nq == jm.nv == 0:                 # a mimic follower (mimic=True) has no coordinates
            continue
        assert jm.nv == 1 and jm.nq in (1, 2), f"{model.names[j]}: not a one-DoF joint"
        a = x[jm.idx_v]
        out += [np.cos(a), np.sin(a)] if jm.nq == 2 else [a]
    return np.array(out)


def q_order(model, solver):
    """Index in kinlog's q of each entry of Pinocchio's q, joint by joint by name (the solver's layout in
    interface.json): kinlog_q[q_order(model, s)] = pin_q. The identity when kinlog's joint order is
    Pinocchio's (a URDF's solvers)."""
    at = {j["joint"]: (j["idx_q"], j["nq"]) for j in solver.interface["layout"]}
    out = []
    for j in range(1, model.njoints):
        if model.joints[j].nq == 0:             # a mimic follower
            continue
        k, n = at[model.names[j]]
        assert n == model.joints[j].nq, f"{model.names[j]}: nq {n} in kinlog, {model.joints[j].nq} in Pinocchio"
        out += range(k, k + n)
    return np.array(out, dtype=int)
