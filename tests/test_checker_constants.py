"""The proof checker's own arithmetic for re-folding constants (datalog/checker/constants.py) against
numpy: the pseudo-inverse of a grasp map, full rank and rank-deficient (two point contacts cannot resist a
rotation about the line through them)."""
import numpy as np
import pytest

from conftest import rng
from kinlog.datalog.checker.constants import _pinv


def _rotation(r):
    q, _ = np.linalg.qr(r.normal(size=(3, 3)))
    return q * np.sign(np.linalg.det(q))


def _grasp_map(r, kinds):
    """G (6 x 6 n) of grasps at random poses, the columns a point contact carries (its forces) only."""
    cols = []
    for kind in kinds:
        R, p = _rotation(r), r.uniform(-0.5, 0.5, 3)
        px = np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]])
        block = np.zeros((6, 6))
        block[:3, :3], block[:3, 3:], block[3:, 3:] = R, px @ R, R
        cols.append(block[:, 3:] if kind == "point" else block)
    return np.hstack(cols)


@pytest.mark.parametrize("kinds", [("weld",), ("weld", "weld"), ("point",), ("point", "point"),
                                   ("point", "point", "point"), ("weld", "point")])
def test_pinv_is_numpys(kinds):
    r = rng(51)
    for _ in range(5):
        G = _grasp_map(r, kinds)
        got = np.array(_pinv(G.tolist()))
        want = np.linalg.pinv(G)
        assert got.shape == want.shape
        assert np.max(np.abs(got - want)) <= 1e-12 * max(1.0, np.max(np.abs(want))), kinds
    if kinds == ("point", "point"):
        assert np.linalg.matrix_rank(G) == 5


def test_every_folding_rule_of_the_rules_is_refolded():
    """Every rule K of a constant(V, K) the rules derive is one the checker re-computes: a new folding rule
    in codegen/ir.py needs its own re-folding in the checker, or its literals would go unchecked."""
    from conftest import ROOT
    from kinlog.datalog.checker.constants import REFOLDED
    from kinlog.datalog.checker.parse import parse_rules
    files = sorted((ROOT / "rules").rglob("*.lp")) + sorted((ROOT / "extensions" / "rules").rglob("*.lp"))
    kinds = set()
    for r in parse_rules([(f.name, f.read_text()) for f in files]):
        name, args = r["head"][0], r["head"][1]
        if name == "constant" and len(args) == 2 and args[1][0] == "f":
            kinds.add(args[1][1])
    assert kinds and kinds <= set(REFOLDED), sorted(kinds - set(REFOLDED))
    assert {"static_chain", "segment_inertia", "grasp_map"} <= kinds
