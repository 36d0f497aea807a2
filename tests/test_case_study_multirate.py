"""Smoke test of `make case-study-multirate` (case_study/multirate.py): a few periods of both
loops. At the first period the two runs are in the same state and the cache was just updated there, so
the commanded torques agree; between updates the multi-rate plant uses the old articulated inertias, so
the runs drift apart (slightly)."""
import numpy as np

from case_study import multirate


def test_multirate_smoke(tmp_path, private_cache):
    exe, joints = multirate.prepare(tmp_path)
    summary = multirate.simulate(exe, tmp_path / "multirate.csv", duration=0.05)
    with open(tmp_path / "multirate.csv") as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(tmp_path / "multirate.csv", delimiter=",", skiprows=1)
    assert data.shape == (50, len(names)) and summary["steps"] == 50
    col = {n: data[:, i] for i, n in enumerate(names)}
    diff = np.array([col[f"tau_diff_{j}"] for j in joints]).T
    full = np.array([col[f"tau_full_{j}"] for j in joints]).T
    multi = np.array([col[f"tau_multirate_{j}"] for j in joints]).T
    assert np.array_equal(diff, multi - full)
    assert np.all(diff[0] == 0.0)                       # same state, cache updated at it
    assert np.max(np.abs(diff[1])) < 1e-9 * max(1.0, np.abs(full[1]).max())
    assert np.max(np.abs(diff)) > 0.0                   # the old inertias are used between updates
    assert list(np.flatnonzero(col["updated"])) == list(range(0, 50, multirate.UPDATE_EVERY))
    assert summary["updates"] == 5
    assert summary["median_full_ns"] > 0 and summary["median_solve_ns"] > 0
