"""dyn2b/momentum.h, energy.h and contact.h against 6x6 Pluecker formulas and dense linear algebra in numpy
(through libdyn2b.so): root-frame twists and column rates, a body's velocity variation dY/dt = v x* Y - Y v x
and Pinocchio's Coriolis operator B = (dY/dt + . x* Y v) / 2, the Coriolis entries, the centroidal columns
and momenta, the energies, and the impulse solves around M = L L^T."""
import ctypes

import numpy as np
import pytest

from test_dyn2b import M13_to_6x6, _RESTYPE, crf, crm, lib, pose, rodrigues, skew  # noqa: F401

TOL = 1e-12


def _rng(seed):
    return np.random.default_rng(seed)


def _inertia(r):
    m = r.uniform(0.5, 3.0)
    c = r.uniform(-0.3, 0.3, 3)
    A = r.uniform(-1, 1, (3, 3))
    C = skew(c)
    I = A @ A.T + 0.1 * np.eye(3) + m * C @ C.T
    return np.concatenate([I.ravel(), m * c, [m]])


def _pose(r):
    ax = r.normal(size=3)
    return pose(rodrigues(ax / np.linalg.norm(ax), r.uniform(-3, 3)), r.uniform(-1, 1, 3))


def _close(a, b, tol=TOL):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape
    assert np.max(np.abs(a - b)) <= tol * max(1.0, np.max(np.abs(b))), f"\n{a}\n{b}"


def _variation(M, v):
    """A and h of a body: A = v x* I - I v x (dY/dt), h = I v; B = (A + X(h)) / 2, X(h) x = x x* h."""
    I = M13_to_6x6(M)
    h = I @ v
    A = crf(v) @ I - I @ crm(v)
    X = np.column_stack([crf(e) @ h for e in np.eye(6)])
    return A, h, 0.5 * (A + X)


@pytest.mark.parametrize("seed", range(5))
def test_world_twist_and_column_rates(lib, seed):
    r = _rng(seed)
    for n in (1, 3, 6):
        col, qd, vp = r.normal(size=6 * n), r.normal(size=n), r.normal(size=6)
        v, v0, dcol = np.zeros(6), np.zeros(6), np.zeros(6 * n)
        lib.world_twist(n, vp, col, qd, v)
        _close(v, vp + col.reshape(n, 6).T @ qd)
        lib.world_twist_rest(n, col, qd, v0)
        _close(v0, col.reshape(n, 6).T @ qd)
        lib.world_dcols(n, v, col, dcol)
        _close(dcol.reshape(n, 6), (crm(v) @ col.reshape(n, 6).T).T)


@pytest.mark.parametrize("seed", range(5))
def test_variation_and_coriolis_operator(lib, seed):
    """V = [P; h] and its actions: A x, B x (dFdv's body part) and B^T x (its angular part only)."""
    r = _rng(seed)
    M, v = _inertia(r), r.normal(size=6)
    V = np.zeros(15)
    lib.world_variation(M, v, V)
    A, h, B = _variation(M, v)
    _close(V[9:], h)
    P = V[:9].reshape(3, 3)
    _close(P, P.T)
    _close(A[3:, 3:], np.zeros((3, 3)))         # the variation's lower right block vanishes
    for n in (1, 3, 6):
        col, dcol = r.normal(size=6 * n), r.normal(size=6 * n)
        G, D, F, H = np.zeros(6 * n), np.zeros(6 * n), np.zeros(6 * n), np.zeros(3 * n)
        lib.inertia_cols(n, M, col, G)
        lib.variation_cols(n, M, V, col, dcol, D)
        lib.coriolis_cols(n, M, V, col, dcol, F, H)
        I, C, dC = M13_to_6x6(M), col.reshape(n, 6).T, dcol.reshape(n, 6).T
        _close(G.reshape(n, 6).T, I @ C)
        _close(D.reshape(n, 6).T, I @ dC + A @ C)
        _close(F.reshape(n, 6).T, I @ dC + B @ C)
        BT = B.T @ C
        _close(BT[3:], np.zeros((3, n)))           # B^T x has no linear part
        _close(H.reshape(n, 3).T, BT[:3])
    Vsum = V.copy()
    lib.variation_add(V, Vsum)
    _close(Vsum, 2 * V)


@pytest.mark.parametrize("seed", range(3))
def test_coriolis_entries(lib, seed):
    r = _rng(seed)
    nv = 9
    for nr, nc in ((1, 1), (3, 1), (1, 6), (6, 3)):
        colA, F = r.normal(size=6 * nr), r.normal(size=6 * nc)
        out = np.full(nv * nv, 7.0)
        lib.coriolis_entries_up(nr, nc, colA, F, out[nv + 2:], nv)
        C = out.reshape(nv, nv)
        _close(C[1:1 + nr, 2:2 + nc], colA.reshape(nr, 6) @ F.reshape(nc, 6).T)
        assert C[0, 0] == 7.0 and (nc + 2 >= nv or C[1, 2 + nc] == 7.0)       # nothing else written
        G, H = r.normal(size=6 * nr), r.normal(size=3 * nr)
        col, dcol = r.normal(size=6 * nc), r.normal(size=6 * nc)
        out = np.zeros(nv * nv)
        lib.coriolis_entries_down(nr, nc, G, H, col, dcol, out, nv)
        ref = G.reshape(nr, 6) @ dcol.reshape(nc, 6).T + H.reshape(nr, 3) @ col.reshape(nc, 6)[:, :3].T
        _close(out.reshape(nv, nv)[:nr, :nc], ref)


@pytest.mark.parametrize("seed", range(5))
def test_centroidal(lib, seed):
    """[f; n + f x com] of momenta; Ag's and dAg's columns stored row by row in Pinocchio's order."""
    r = _rng(seed)
    Y = _inertia(r)
    com, mass = np.zeros(3), np.zeros(1)
    lib.inertia_com(Y, com, mass)
    _close(com, Y[9:12] / Y[12])
    _close(mass, Y[12:])
    h, hg = r.normal(size=6), np.zeros(6)
    lib.centroidal_momentum(h, com, hg)
    _close(hg, np.r_[h[3:], h[:3] - np.cross(com, h[3:])])
    n, stride = 3, 8
    G, D, qd, qdd = r.normal(size=6 * n), r.normal(size=6 * n), r.normal(size=n), r.normal(size=n)
    acc = h.copy()
    lib.momentum_acc(n, G, qd, acc)
    _close(acc, h + G.reshape(n, 6).T @ qd)
    acc = h.copy()
    lib.momentum_rate_acc(n, G, D, qd, qdd, acc)
    _close(acc, h + G.reshape(n, 6).T @ qdd + D.reshape(n, 6).T @ qd)
    out = np.zeros(6 * stride)
    lib.centroidal_cols(n, G, com, out[2:], stride)
    Ag = out.reshape(6, stride)[:, 2:2 + n]
    for k in range(n):
        g = G[6 * k:6 * k + 6]
        _close(Ag[:, k], np.r_[g[3:], g[:3] - np.cross(com, g[3:])])
    lib.centroidal_dcols(n, D, G, com, h, mass, out, stride)
    vcom = h[3:] / mass[0]
    for k in range(n):
        d, g = D[6 * k:6 * k + 6], G[6 * k:6 * k + 6]
        _close(out.reshape(6, stride)[:, k], np.r_[d[3:], d[:3] + np.cross(d[3:], com) + np.cross(g[3:], vcom)])


@pytest.mark.parametrize("seed", range(5))
def test_energies(lib, seed):
    r = _rng(seed)
    M, v, X, a0 = _inertia(r), r.normal(size=6), _pose(r), r.normal(size=6)
    e = np.array([0.25])
    lib.kinetic_energy_acc(M, v, e)
    _close(e, [0.25 + 0.5 * v @ M13_to_6x6(M) @ v])
    e = np.array([0.5])
    lib.potential_energy_acc(X, M, a0, e)
    R, p = X[:9].reshape(3, 3), X[9:]
    com = p + R @ (M[9:12] / M[12])
    _close(e, [0.5 + M[12] * a0[3:] @ com])
    out = np.zeros(1)
    lib.energy_sum(np.array([1.5]), np.array([-0.25]), out)
    assert out[0] == 1.25


def _tree(parent):
    """{i: the DoFs at or above i} of a DoF parent array"""
    up = {}
    for i, p in enumerate(parent):
        up[i] = [i] + (up[p] if p >= 0 else [])
    return up


@pytest.mark.parametrize("seed", range(5))
def test_impulse_solves(lib, seed):
    """M = L^T L along a DoF tree (a free flyer's chain, two legs of two and three DoFs); Y = L^-T J_k^T on
    a contact's chain; the blocks of Y^T Y = J M^-1 J^T; b = -(1 + r) J_k v; v + L^-1 Y lambda."""
    r = _rng(seed)
    parent = [-1, 0, 1, 2, 3, 4, 5, 6, 5, 8, 9]
    n, up = len(parent), _tree(parent)
    Lt = np.zeros((n, n))
    for i in range(n):
        for j in up[i]:
            Lt[i, j] = r.uniform(0.5, 1.5) if i == j else r.normal()
    M = Lt.T @ Lt
    L = np.full(n * n, 99.0)                    # entries off the tree's pattern are not written
    lib.ltl_factor(n, np.array(parent, float), M.ravel().copy(), L)
    Lf = L.reshape(n, n)
    for i in range(n):
        for j in up[i]:
            _close(Lf[i, j], 1.0 / abs(Lt[i, i]) if i == j else Lt[i, j] * np.sign(Lt[i, i]))
    tips = (7, 10)                               # the ends of the two legs
    J = [np.zeros((6, n)) for _ in tips]
    for Jt, t in zip(J, tips):
        for j in up[t]:
            Jt[:, j] = r.normal(size=6)
    Y1, Y2 = np.zeros(3 * n), np.zeros(6 * n)
    P = np.array(parent, float)
    lib.contact_rows(3, n, P, tips[0], L, J[0].ravel().copy(), Y1)
    lib.contact_rows(6, n, P, tips[1], L, J[1].ravel().copy(), Y2)
    Lsign = Lt * np.sign(np.diag(Lt))[:, None]
    _close(Y1.reshape(3, n).T, np.linalg.solve(Lsign.T, J[0][:3].T))
    K = np.zeros(9 * 9)
    lib.contact_block(3, 3, n, P, tips[0], Y1, Y1, K, None, 9)
    lib.contact_block(3, 6, n, P, tips[0], Y1, Y2, K[3:], K[27:], 9)
    lib.contact_block(6, 6, n, P, tips[1], Y2, Y2, K[30:], None, 9)
    Jc = np.vstack([J[0][:3], J[1]])
    _close(K.reshape(9, 9), Jc @ np.linalg.solve(M, Jc.T), 1e-10)
    v, b = r.normal(size=n), np.zeros(9)
    lib.contact_velocity(3, n, P, tips[0], J[0].ravel().copy(), v, np.array([0.3]), b)
    lib.contact_velocity(6, n, P, tips[1], J[1].ravel().copy(), v, np.array([0.3]), b[3:])
    _close(b, -1.3 * Jc @ v)
    bad = np.zeros(3)
    lib.contact_velocity(3, n, P, tips[0], J[0].ravel().copy(), v, np.array([-0.1]), bad)
    assert np.all(np.isnan(bad))
    lam, z, after = r.normal(size=9), np.zeros(n), np.zeros(n)
    lib.contact_back(3, n, P, tips[0], Y1, lam, z)
    lib.contact_back(6, n, P, tips[1], Y2, lam[3:], z)
    lib.contact_after(n, P, L, z, v, np.array([0.5]), after)
    _close(after, v + np.linalg.solve(M, Jc.T @ lam), 1e-10)


def test_spherical_columns(lib):
    """A ball joint's three root-frame columns are those of revolute joints about its frame's axes."""
    r = _rng(9)
    X, col = _pose(r), np.zeros(18)
    lib.joint_column_spherical(X, col)
    R, p = X[:9].reshape(3, 3), X[9:]
    for k in range(3):
        _close(col[6 * k:6 * k + 6], np.r_[R[:, k], np.cross(p, R[:, k])])
