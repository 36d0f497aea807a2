"""dyn2b/deriv.h kernels against 6x6 Pluecker formulas in numpy, and the joint-motion
derivative they rest on against central differences of the joint transform itself."""
import numpy as np
import pytest

from test_dyn2b import (M13_to_6x6, X_to_child, XF_to_parent, crf, crm, lib, pose, rodrigues,  # noqa: F401
                        _RESTYPE)

_RESTYPE.update({"minv_u": __import__("ctypes").c_double, "minv_row": __import__("ctypes").c_double})
TOL = 1e-12


def _rng(seed):
    return np.random.default_rng(seed)


def _inertia(r):
    m = r.uniform(0.5, 3.0)
    c = r.uniform(-0.3, 0.3, 3)
    A = r.uniform(-1, 1, (3, 3))
    Ic = A @ A.T + 0.1 * np.eye(3)
    C = np.array([[0, -c[2], c[1]], [c[2], 0, -c[0]], [-c[1], c[0], 0]])
    I = Ic + m * C @ C.T
    return np.concatenate([I.ravel(), m * c, [m]])


def _pose(r):
    ax = r.normal(size=3)
    return pose(rodrigues(ax / np.linalg.norm(ax), r.uniform(-3, 3)), r.uniform(-1, 1, 3))


def _subspace(r):
    S = np.zeros(6)
    S[r.integers(0, 6)] = r.choice([-1.0, 1.0])
    return S


@pytest.mark.parametrize("seed", range(5))
def test_body_wrench_derivative(lib, seed):
    r = _rng(seed)
    M, v, dv, da = _inertia(r), r.normal(size=6), r.normal(size=6), r.normal(size=6)
    I = M13_to_6x6(M)
    out = np.zeros(6)
    lib.body_wrench_derivative(M, v, dv, da, out)
    assert np.allclose(out, I @ da + crf(dv) @ I @ v + crf(v) @ I @ dv, atol=TOL, rtol=TOL)


@pytest.mark.parametrize("seed", range(5))
def test_seeds_and_outward(lib, seed):
    r = _rng(seed)
    S, v, a, X = _subspace(r), r.normal(size=6), r.normal(size=6), _pose(r)
    dv, da = np.zeros(6), np.zeros(6)
    lib.seed_position(S, v, a, dv, da)
    assert np.allclose(dv, crm(v) @ S, atol=TOL) and np.allclose(da, crm(a) @ S, atol=TOL)
    lib.seed_velocity(S, v, dv, da)
    assert np.allclose(dv, S, atol=TOL) and np.allclose(da, crm(v) @ S, atol=TOL)
    dvp, dap, qd = r.normal(size=6), r.normal(size=6), r.normal()
    lib.derivative_outward(X, S, qd, dvp, dap, dv, da)
    Xc = X_to_child(X)
    assert np.allclose(dv, Xc @ dvp, atol=TOL)
    assert np.allclose(da, Xc @ dap + qd * crm(Xc @ dvp) @ S, atol=TOL)


@pytest.mark.parametrize("seed", range(5))
def test_seed_to_parent_is_the_derivative_of_the_force_transform(lib, seed):
    """d/dq [X(q)* F] for X(q) = C . J(q), J a revolute or prismatic joint along S: central differences
    of the 6x6 force transform (h = 1e-6, agreement to 1e-7) against dyn2b's X* (dF + S x* F)."""
    r = _rng(seed)
    C, F, q = _pose(r), r.normal(size=6), r.uniform(-2, 2)
    k = int(r.integers(0, 6))
    S = np.zeros(6)
    S[k] = 1.0
    axis = np.eye(3)[k % 3]

    def X_of(t):
        R0, p0 = C[:9].reshape(3, 3), C[9:]
        if k < 3:
            Rj, pj = rodrigues(axis, t), np.zeros(3)
        else:
            Rj, pj = np.eye(3), t * axis
        return pose(R0 @ Rj, R0 @ pj + p0)

    h = 1e-6
    fd = (XF_to_parent(X_of(q + h)) @ F - XF_to_parent(X_of(q - h)) @ F) / (2 * h)
    out = np.zeros(6)
    lib.derivative_seed_to_parent(X_of(q), S, F, np.zeros(6), out)
    assert np.allclose(out, fd, atol=1e-7, rtol=1e-7)
    dF = r.normal(size=6)
    lib.derivative_seed_to_parent(X_of(q), S, F, dF, out)
    assert np.allclose(out, fd + XF_to_parent(X_of(q)) @ dF, atol=1e-7, rtol=1e-7)
    # and the motion side the outward sweep uses: d/dq (X m) = (X m) x S
    m = r.normal(size=6)
    fdm = (X_to_child(X_of(q + h)) @ m - X_to_child(X_of(q - h)) @ m) / (2 * h)
    assert np.allclose(fdm, crm(X_to_child(X_of(q)) @ m) @ S, atol=1e-7, rtol=1e-7)


@pytest.mark.parametrize("seed", range(5))
def test_minv_kernels(lib, seed):
    r = _rng(seed)
    S, X, F, U = _subspace(r), _pose(r), r.normal(size=6), r.normal(size=6)
    Dinv, mu = r.uniform(0.1, 2.0), r.normal()
    assert abs(lib.minv_u(S, Dinv, F) + Dinv * S @ F) < TOL
    out = np.zeros(6)
    lib.minv_column_to_parent(X, F, U, mu, out)
    assert np.allclose(out, XF_to_parent(X) @ (F + U * mu), atol=TOL)
    lib.minv_column_to_parent(X, None, U, mu, out)
    assert np.allclose(out, XF_to_parent(X) @ (U * mu), atol=TOL)
    ap, a = r.normal(size=6), np.zeros(6)
    m = lib.minv_row(X, ap, S, U, Dinv, mu, a)
    x = X_to_child(X) @ ap
    assert abs(m - (mu - Dinv * U @ x)) < TOL and np.allclose(a, x + S * m, atol=TOL)
    m = lib.minv_row(None, None, S, None, 0.0, mu, a)
    assert m == mu and np.allclose(a, S * mu, atol=TOL)


def test_mat_neg_mul_and_zero(lib):
    r = _rng(9)
    A, B = r.normal(size=(5, 5)), r.normal(size=(5, 5))
    C = np.zeros((5, 5))
    lib.mat_neg_mul(5, np.ascontiguousarray(A), np.ascontiguousarray(B), C)
    assert np.allclose(C, -A @ B, atol=TOL)
    lib.zero_n(25, C)
    assert not C.any()
