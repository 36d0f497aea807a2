"""dyn2b/deriv.h kernels of the root-coordinate RNEA derivatives (rules/derivatives_world.lp) and the dense
inverse of M (minverse.lp with a free flyer), against 6x6 Pluecker formulas and numpy."""
import numpy as np
import pytest

from test_dyn2b import M13_to_6x6, X_to_parent, XF_to_parent, crf, crm, lib, skew  # noqa: F401
from test_dyn2b_deriv import _inertia, _pose

TOL = 1e-12


def _B6(Y6, ov):
    """The velocity variation of a body wrench as a 6x6, column by column from its definition
    B x = x x* (Y ov) + ov x* (Y x) - Y (ov x x)."""
    h = Y6 @ ov
    return np.array([crf(x) @ h + crf(ov) @ Y6 @ x - Y6 @ crm(ov) @ x for x in np.eye(6)]).T


@pytest.mark.parametrize("seed", range(5))
def test_world_body(lib, seed):
    r = np.random.default_rng(900 + seed)
    P, I, v, a = _pose(r), _inertia(r), r.normal(size=6), r.normal(size=6)
    ov, oa, Y, B, F = np.zeros(6), np.zeros(6), np.zeros(13), np.zeros(12), np.zeros(6)
    lib.world_body(P, I, v, a, ov, oa, Y, B, F)
    Ad = X_to_parent(P)
    assert np.allclose(ov, Ad @ v, atol=TOL) and np.allclose(oa, Ad @ a, atol=TOL)
    Y6 = M13_to_6x6(Y)
    assert np.allclose(Y6, XF_to_parent(P) @ M13_to_6x6(I) @ np.linalg.inv(Ad), atol=1e-11)
    assert np.allclose(F, Y6 @ oa + crf(ov) @ Y6 @ ov, atol=1e-11)
    B6 = _B6(Y6, ov)
    # the closed form: only the angular half of x acts, [B11 x_ang; 2 x_ang x f]
    assert np.allclose(B6[:, 3:], 0, atol=1e-11)
    assert np.allclose(B6[:3, :3], B[:9].reshape(3, 3), atol=1e-11)
    assert np.allclose(B6[3:, :3], -2 * skew(B[9:]), atol=1e-11)


@pytest.mark.parametrize("seed", range(5))
def test_world_seed_and_force(lib, seed):
    r = np.random.default_rng(910 + seed)
    J, ovp, oap, ov, F = (r.normal(size=6) for _ in range(5))
    dv, da, dav = np.zeros(6), np.zeros(6), np.zeros(6)
    lib.world_seed(J, ovp, oap, ov, dv, da, dav)
    assert np.allclose(dv, crm(ovp) @ J, atol=TOL)
    assert np.allclose(da, crm(oap) @ J + crm(ovp) @ dv, atol=TOL)
    assert np.allclose(dav, crm(ov) @ J + dv, atol=TOL)
    lib.world_seed_rest(J, oap, ov, dv, da, dav)
    assert np.allclose(dv, 0) and np.allclose(da, crm(oap) @ J, atol=TOL) and np.allclose(dav, crm(ov) @ J, atol=TOL)
    # a composite of two bodies: Y and B sum
    Ys, Bs, Fs = [], [], []
    for _ in range(2):
        P, I, v, a = _pose(r), _inertia(r), r.normal(size=6), r.normal(size=6)
        o1, o2, Y, B, Fb = np.zeros(6), np.zeros(6), np.zeros(13), np.zeros(12), np.zeros(6)
        lib.world_body(P, I, v, a, o1, o2, Y, B, Fb)
        Ys.append(Y)
        Bs.append(B)
        Fs.append(Fb)
    Yp, Bp, Fp = Ys[0].copy(), Bs[0].copy(), Fs[0].copy()
    lib.world_composite_up(Ys[1], Bs[1], Fs[1], Yp, Bp, Fp)
    assert np.allclose(Yp, Ys[0] + Ys[1]) and np.allclose(Bp, Bs[0] + Bs[1]) and np.allclose(Fp, Fs[0] + Fs[1])
    dv, da, dav = (r.normal(size=6) for _ in range(3))
    dfq, dfv, fa, bj = np.zeros(6), np.zeros(6), np.zeros(6), np.zeros(3)
    lib.world_force(J, Yp, Bp, F, dv, da, dav, dfq, dfv, fa, bj)
    Y6 = M13_to_6x6(Yp)
    B6 = np.zeros((6, 6))
    B6[:3, :3], B6[3:, :3] = Bp[:9].reshape(3, 3), -2 * skew(Bp[9:])
    assert np.allclose(dfq, Y6 @ da + B6 @ dv + crf(J) @ F, atol=1e-11)
    assert np.allclose(dfv, Y6 @ dav + B6 @ J, atol=1e-11)
    assert np.allclose(fa, Y6 @ J, atol=1e-11)
    assert np.allclose(bj, (B6.T @ J)[:3], atol=1e-11) and np.allclose((B6.T @ J)[3:], 0)


@pytest.mark.parametrize("n", [1, 6, 18])
def test_spd_inverse(lib, n):
    r = np.random.default_rng(920 + n)
    A = r.normal(size=(n, n))
    A = A @ A.T + n * np.eye(n)
    L, out = np.zeros(n * n), np.zeros(n * n)
    lib.spd_inverse(n, A.ravel().copy(), L, out)
    assert np.allclose(out.reshape(n, n) @ A, np.eye(n), atol=1e-11)
