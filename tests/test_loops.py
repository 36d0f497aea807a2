"""Kinematic loops: a planar four-bar and a five-bar (models/fourbar, models/fivebar).

The traversal cuts each loop at a joint (a back or cross edge); FPK reports the loop-closure error of
every cut joint, checked against planar geometry computed here by hand."""
import numpy as np
import pytest

import kinlog
from conftest import ROOT, rng

FOURBAR = ROOT / "models" / "fourbar"
A, B, C, D = 0.3, 0.9, 0.6, 0.8           # crank, coupler, rocker lengths; ground pivot distance


def _files(name):
    return sorted((ROOT / "models" / name).glob("*.jsonld"))


def _circle_intersection(p, r1, q, r2, upper=True):
    d = np.linalg.norm(q - p)
    a = (r1 ** 2 - r2 ** 2 + d ** 2) / (2 * d)
    h = np.sqrt(r1 ** 2 - a ** 2)
    m = p + a * (q - p) / d
    perp = np.array([-(q - p)[1], (q - p)[0]]) / d
    return m + (h if upper else -h) * perp


@pytest.fixture(scope="module")
def fpk():
    return kinlog.synthesize(_files("fourbar"), query=FOURBAR / "queries" / "fpk.jsonld", robot="fourbar")


def test_the_loop_is_cut_at_a_joint(fpk):
    classes = fpk.ir["traversal"]["edge_class"]
    cuts = sorted(e for e, c in classes.items() if c != "tree")
    assert cuts == ["jc"], classes
    assert classes["jc"] in ("back", "cross")
    assert sorted(fpk.joints) == ["ja", "jb", "jd"], "the cut joint is not an input"
    assert "loop_error_jc" in fpk.outputs


def _q(fpk, qa, qb, qd):
    q = np.zeros(3)
    q[fpk.joints.index("ja")], q[fpk.joints.index("jb")], q[fpk.joints.index("jd")] = qa, qb, qd
    return q


def test_loop_error_is_zero_when_consistent(fpk):
    for i in range(50):
        qa = rng(i).uniform(-np.pi, np.pi)
        b = A * np.array([np.cos(qa), np.sin(qa)])
        d = np.array([D, 0.0])
        if not (abs(B - C) < np.linalg.norm(d - b) < B + C):
            continue
        c = _circle_intersection(b, B, d, C)
        qb = np.arctan2(*(c - b)[::-1]) - qa
        qd = -np.arctan2(*(d - c)[::-1])
        err = fpk(q=_q(fpk, qa, qb, qd))["loop_error_jc"]
        assert np.max(np.abs(err)) < 1e-12, err


def test_loop_error_is_the_analytic_gap_otherwise(fpk):
    for i in range(50):
        qa, qb, qd = rng(100 + i).uniform(-np.pi, np.pi, 3)
        tip = A * np.array([np.cos(qa), np.sin(qa)]) + B * np.array([np.cos(qa + qb), np.sin(qa + qb)])
        rocker_root = np.array([D, 0.0]) - C * np.array([np.cos(-qd), np.sin(-qd)])
        gap = rocker_root - tip
        err = fpk(q=_q(fpk, qa, qb, qd))["loop_error_jc"]
        np.testing.assert_allclose(err[:3], 0.0, atol=1e-14)      # parallel axes: no misalignment
        np.testing.assert_allclose(err[3:], [gap[0], gap[1], 0.0], rtol=1e-12, atol=1e-14)


def test_fivebar_has_one_cut_and_two_ground_joints():
    s = kinlog.synthesize(_files("fivebar"), query=ROOT / "models" / "fivebar" / "queries" / "fpk.jsonld",
                          robot="fivebar")
    cuts = [e for e, c in s.ir["traversal"]["edge_class"].items() if c != "tree"]
    assert len(cuts) == 1 and len(s.joints) == 4
    assert f"loop_error_{cuts[0]}" in s.outputs
