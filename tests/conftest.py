"""Shared fixtures: paths, the upstream reference (skipped with a reason when absent), oracles."""
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent

REFERENCE = (ROOT / ".." / "shared" / "reference" / "comp-rob2b").resolve()
UPSTREAM_GEN3 = REFERENCE / "robot-models" / "kinova" / "gen3" / "7dof"
UPSTREAM_CONTEXTS = {"https://comp-rob2b.github.io/metamodels/": str(REFERENCE / "metamodels")}
GEN3 = ROOT / "models" / "kinova-gen3"
QUERIES = ROOT / "models" / "queries"
DATA = ROOT / "tests" / "data"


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


def pin_screw(m):
    """Pinocchio's Motion/Force ([linear; angular]) as kinlog's [angular; linear]."""
    v = np.asarray(m.vector if hasattr(m, "vector") else m)
    return np.concatenate([v[3:], v[:3]])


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


def q_pin(model, q):
    """Joint angles in Pinocchio's velocity order as Pinocchio's configuration (continuous joints: cos, sin)."""
    out = []
    for j in range(1, model.njoints):
        x = q[model.joints[j].idx_v]
        out += [np.cos(x), np.sin(x)] if model.joints[j].nq == 2 else [x]
    return np.array(out)
