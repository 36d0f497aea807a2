"""Tests of the dyn2b C kernels through ctypes.

Every kernel is compared with (a) an independent numpy implementation of
Featherstone's 6x6 Pluecker formulas written here and (b) pinocchio where it
has an equivalent.  pinocchio orders screws [linear; angular], dyn2b
[angular; linear]: `sw` swaps the halves.  Whole-robot FK/RNEA/ABA assembled
from the kernels (the call sequence the code generator emits) are checked
against pinocchio on random kinematic trees.
"""

import ctypes
import subprocess

import numpy as np
import pinocchio as pin
import pytest

from conftest import ROOT
SO = ROOT / "build" / "dyn2b" / "libdyn2b.so"
TOL = 1e-12

# functions not returning void
_RESTYPE = {
    "screw_dot": ctypes.c_double,
    "aba_u": ctypes.c_double,
    "aba_qdd": ctypes.c_double,
    "solve_spd": ctypes.c_int,
    "cholesky_solve": ctypes.c_int,
    "solve_general": ctypes.c_int,
}
for _k in ("revolute", "prismatic"):
    for _s in ("", "_x", "_y", "_z"):
        _RESTYPE[f"joint_torque_{_k}{_s}"] = ctypes.c_double

_DP = ctypes.POINTER(ctypes.c_double)
_IP = ctypes.POINTER(ctypes.c_int)


def _arg(a):
    if a is None:
        return None
    if isinstance(a, (ctypes.c_double, ctypes.c_int)):
        return ctypes.byref(a)  # scalar output (double *D)
    if isinstance(a, np.ndarray):
        # outputs are written in place: never silently copy
        assert a.flags.c_contiguous, "pass C-contiguous arrays"
        if a.dtype == np.float64:
            return a.ctypes.data_as(_DP)
        if a.dtype == np.int32:
            return a.ctypes.data_as(_IP)
        raise TypeError(a.dtype)
    if isinstance(a, (int, np.integer)) and not isinstance(a, bool):
        return ctypes.c_int(int(a))  # only sizes are ints in the API
    return ctypes.c_double(float(a))


class Dyn2b:
    """lib.pose_compose(A, B, C) calls dyn2b_pose_compose."""

    def __init__(self, cdll):
        self._c = cdll

    def __getattr__(self, name):
        f = getattr(self._c, "dyn2b_" + name)
        f.restype = _RESTYPE.get(name)

        def call(*args):
            return f(*[_arg(a) for a in args])

        return call


@pytest.fixture(scope="module")
def lib():
    r = subprocess.run(["make", "-C", str(ROOT / "dyn2b"), "shared"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    return Dyn2b(ctypes.CDLL(str(SO)))


# ---------------------------------------------------------------- numpy refs

def skew(a):
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def rodrigues(axis, q):
    K = skew(axis)
    return np.eye(3) + np.sin(q) * K + (1 - np.cos(q)) * K @ K


def pose(R, p):
    return np.concatenate([np.asarray(R).ravel(), p]).astype(float)


def unpose(X):
    return X[:9].reshape(3, 3), X[9:]


def X_to_child(X):
    """Featherstone's ^cX_p for X = X_p_c: [[E, 0], [-E rx, E]], E = R^T."""
    R, p = unpose(X)
    E = R.T
    Z = np.zeros((3, 3))
    return np.block([[E, Z], [-E @ skew(p), E]])


def X_to_parent(X):
    return np.linalg.inv(X_to_child(X))


def XF_to_parent(X):
    return X_to_child(X).T


def XF_to_child(X):
    return X_to_parent(X).T


def crm(v):
    W, V, Z = skew(v[:3]), skew(v[3:]), np.zeros((3, 3))
    return np.block([[W, Z], [V, W]])


def crf(v):
    return -crm(v).T


def mcI(m, c, Ic):
    """Featherstone's spatial inertia about the origin (RBDA eq. 2.63)."""
    C = skew(c)
    return np.block([[Ic + m * C @ C.T, m * C], [m * C.T, m * np.eye(3)]])


def M13_to_6x6(M):
    I, h, m = M[:9].reshape(3, 3), M[9:12], M[12]
    H = skew(h)
    return np.block([[I, H], [H.T, m * np.eye(3)]])


def sw(x):
    """[ang; lin] <-> [lin; ang] (vectors) or the 6x6 congruence."""
    x = np.asarray(x)
    if x.ndim == 1:
        return np.concatenate([x[3:], x[:3]])
    P = np.block([[np.zeros((3, 3)), np.eye(3)], [np.eye(3), np.zeros((3, 3))]])
    return P @ x @ P


def to_se3(X):
    R, p = unpose(X)
    return pin.SE3(R, p)


# ---------------------------------------------------------------- random data

@pytest.fixture
def rng(request):
    return np.random.default_rng(abs(hash(request.node.name)) % 2**32)


def runit(rng):
    a = rng.normal(size=3)
    return a / np.linalg.norm(a)


def rrot(rng):
    return rodrigues(runit(rng), rng.uniform(-np.pi, np.pi))


def rpose(rng):
    return pose(rrot(rng), rng.normal(size=3))


def rspd3(rng):
    # principal moments satisfying the triangle inequality, random orientation
    d = rng.uniform(0.5, 1.5, size=3)
    R = rrot(rng)
    return R @ np.diag(d) @ R.T


N_RANDOM = 25
AXES = {"x": np.array([1.0, 0, 0]), "y": np.array([0, 1.0, 0]),
        "z": np.array([0, 0, 1.0])}


def close(a, b, tol=TOL):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape
    err = np.max(np.abs(a - b)) if a.size else 0.0
    assert err <= tol * max(1.0, np.max(np.abs(b))), f"max err {err:.3g}\n{a}\n{b}"


# ---------------------------------------------------------------- poses

def test_pose_compose_inverse(lib, rng):
    for _ in range(N_RANDOM):
        A, B = rpose(rng), rpose(rng)
        C = np.zeros(12)
        lib.pose_compose(A, B, C)
        RA, pA = unpose(A)
        RB, pB = unpose(B)
        close(C, pose(RA @ RB, RA @ pB + pA))
        close(C, pose((to_se3(A) * to_se3(B)).rotation,
                      (to_se3(A) * to_se3(B)).translation))
        lib.pose_inverse(A, C)
        close(C, pose(to_se3(A).inverse().rotation, to_se3(A).inverse().translation))
        lib.pose_compose_inverse(A, B, C)
        ref = to_se3(A).actInv(to_se3(B))
        close(C, pose(ref.rotation, ref.translation))
    I = np.zeros(12)
    lib.pose_identity(I)
    close(I, pose(np.eye(3), np.zeros(3)))


def test_joint_poses(lib, rng):
    X = np.zeros(12)
    for _ in range(N_RANDOM):
        a, q = runit(rng), rng.uniform(-4, 4)
        lib.revolute_pose(a, q, X)
        close(X, pose(rodrigues(a, q), np.zeros(3)))
        close(X[:9], pin.exp3(a * q).ravel())
        lib.prismatic_pose(a, q, X)
        close(X, pose(np.eye(3), q * a))
        for k, e in AXES.items():
            getattr(lib, "revolute_pose_" + k)(q, X)
            close(X, pose(rodrigues(e, q), np.zeros(3)))
            getattr(lib, "prismatic_pose_" + k)(q, X)
            close(X, pose(np.eye(3), q * e))


def test_fused_compose_joint(lib, rng):
    C = np.zeros(12)
    for _ in range(N_RANDOM):
        A, a, q = rpose(rng), runit(rng), rng.uniform(-4, 4)
        RA, pA = unpose(A)
        lib.pose_compose_revolute(A, a, q, C)
        close(C, pose(RA @ rodrigues(a, q), pA))
        lib.pose_compose_prismatic(A, a, q, C)
        close(C, pose(RA, RA @ (q * a) + pA))
        for k, e in AXES.items():
            getattr(lib, "pose_compose_revolute_" + k)(A, q, C)
            close(C, pose(RA @ rodrigues(e, q), pA))
            getattr(lib, "pose_compose_prismatic_" + k)(A, q, C)
            close(C, pose(RA, RA @ (q * e) + pA))


# ---------------------------------------------------------------- screws

def test_screw_transforms(lib, rng):
    out = np.zeros(6)
    for _ in range(N_RANDOM):
        X, s = rpose(rng), rng.normal(size=6)
        M = to_se3(X)
        lib.twist_to_child(X, s, out)
        close(out, X_to_child(X) @ s)
        close(out, sw(M.actInv(pin.Motion(sw(s))).vector))
        lib.twist_to_parent(X, s, out)
        close(out, X_to_parent(X) @ s)
        close(out, sw(M.act(pin.Motion(sw(s))).vector))
        lib.wrench_to_parent(X, s, out)
        close(out, XF_to_parent(X) @ s)
        close(out, sw(M.act(pin.Force(sw(s))).vector))
        lib.wrench_to_child(X, s, out)
        close(out, XF_to_child(X) @ s)
        close(out, sw(M.actInv(pin.Force(sw(s))).vector))
        acc = rng.normal(size=6)
        ref = acc + XF_to_parent(X) @ s
        lib.wrench_to_parent_acc(X, s, acc)
        close(acc, ref)


def test_power_invariance(lib, rng):
    vc, fp = np.zeros(6), np.zeros(6)
    for _ in range(N_RANDOM):
        X, vp, fc = rpose(rng), rng.normal(size=6), rng.normal(size=6)
        lib.twist_to_child(X, vp, vc)
        lib.wrench_to_parent(X, fc, fp)
        assert abs(fc @ vc - fp @ vp) < TOL * 10


def test_cross_products(lib, rng):
    out = np.zeros(6)
    for _ in range(N_RANDOM):
        v, m = rng.normal(size=6), rng.normal(size=6)
        lib.screw_cross_motion(v, m, out)
        close(out, crm(v) @ m)
        close(out, sw(pin.Motion(sw(v)).cross(pin.Motion(sw(m))).vector))
        lib.screw_cross_force(v, m, out)
        close(out, crf(v) @ m)
        close(out, sw(pin.Motion(sw(v)).cross(pin.Force(sw(m))).vector))


def test_screw_elementwise(lib, rng):
    a, b, out = rng.normal(size=6), rng.normal(size=6), np.zeros(6)
    lib.screw_add(a, b, out)
    close(out, a + b)
    ref = out + 0.3 * a
    lib.screw_scale_add(0.3, a, out)
    close(out, ref)
    lib.screw_copy(b, out)
    close(out, b)
    lib.screw_zero(out)
    assert not out.any()
    assert abs(lib.screw_dot(a, b) - a @ b) < TOL


def test_joint_screws(lib, rng):
    for _ in range(N_RANDOM):
        v, a, qd = rng.normal(size=6), runit(rng), rng.normal()
        axes = [("", a)] + [("_" + k, e) for k, e in AXES.items()]
        for suffix, e in axes:
            args = (e,) if suffix == "" else ()
            for kind, S in (("revolute", np.r_[e, 0, 0, 0]),
                            ("prismatic", np.r_[0, 0, 0, e])):
                t = rng.normal(size=6)
                ref = t + S * qd
                getattr(lib, f"twist_add_{kind}{suffix}")(*args, qd, t)
                close(t, ref)
                acc = rng.normal(size=6)
                ref = acc + crm(v) @ (S * qd)
                getattr(lib, f"acc_add_joint_bias_{kind}{suffix}")(v, *args, qd, acc)
                close(acc, ref)
                f = rng.normal(size=6)
                tau = getattr(lib, f"joint_torque_{kind}{suffix}")(*args, f)
                assert abs(tau - S @ f) < TOL


# ---------------------------------------------------------------- inertia

def rinertia(rng):
    m, c, Ib, R = rng.uniform(0.5, 3), rng.normal(size=3), rspd3(rng), rrot(rng)
    return m, c, Ib, R


def test_inertia_from_com(lib, rng):
    M = np.zeros(13)
    for _ in range(N_RANDOM):
        m, c, Ib, R = rinertia(rng)
        lib.inertia_from_com(m, c, Ib, R, M)
        close(M13_to_6x6(M), mcI(m, c, R @ Ib @ R.T))
        close(M13_to_6x6(M), sw(pin.Inertia(m, c, R @ Ib @ R.T).matrix()))
        lib.inertia_from_com(m, c, Ib, None, M)  # NULL R = aligned frames
        close(M13_to_6x6(M), mcI(m, c, Ib))


def test_inertia_products(lib, rng):
    M, f = np.zeros(13), np.zeros(6)
    for _ in range(N_RANDOM):
        m, c, Ib, R = rinertia(rng)
        lib.inertia_from_com(m, c, Ib, R, M)
        I6 = mcI(m, c, R @ Ib @ R.T)
        pI = pin.Inertia(m, c, R @ Ib @ R.T)
        v, a = rng.normal(size=6), rng.normal(size=6)
        lib.inertia_mul_twist(M, a, f)
        close(f, I6 @ a)
        close(f, sw((pI * pin.Motion(sw(a))).vector))
        lib.rnea_body_wrench(M, v, a, f)
        close(f, I6 @ a + crf(v) @ I6 @ v)
        # pinocchio's RNEA body term: I a + v x* (I v)
        Mv = pin.Motion(sw(v))
        close(f, sw((pI * pin.Motion(sw(a)) + Mv.cross(pI * Mv)).vector))


def test_inertia_to_parent(lib, rng):
    Mc, Mp = np.zeros(13), np.zeros(13)
    for _ in range(N_RANDOM):
        m, c, Ib, R = rinertia(rng)
        lib.inertia_from_com(m, c, Ib, R, Mc)
        X = rpose(rng)
        lib.inertia_to_parent(X, Mc, Mp)
        ref = XF_to_parent(X) @ M13_to_6x6(Mc) @ X_to_child(X)
        close(M13_to_6x6(Mp), ref)
        pI = to_se3(X).act(pin.Inertia(m, c, R @ Ib @ R.T))
        close(M13_to_6x6(Mp), sw(pI.matrix()))
        # lumping across a fixed joint: parent body + moved child body
        m2, c2, Ib2, R2 = rinertia(rng)
        Mb, Msum = np.zeros(13), np.zeros(13)
        lib.inertia_from_com(m2, c2, Ib2, R2, Mb)
        lib.inertia_add(Mb, Mp, Msum)
        ref = pin.Inertia(m2, c2, R2 @ Ib2 @ R2.T) + pI
        close(M13_to_6x6(Msum), sw(ref.matrix()))


# ---------------------------------------------------------------- ABA kernels

def test_abi_kernels(lib, rng):
    M, IA, IAp = np.zeros(13), np.zeros(36), np.zeros(36)
    for _ in range(N_RANDOM):
        m, c, Ib, R = rinertia(rng)
        lib.inertia_from_com(m, c, Ib, R, M)
        lib.abi_from_rbi(M, IA)
        close(IA.reshape(6, 6), mcI(m, c, R @ Ib @ R.T))
        X = rpose(rng)
        # articulated inertias are symmetric: the kernels read the upper triangle only, so a
        # garbage lower triangle must not change the result
        G = rng.normal(size=(6, 6))
        Gs = np.triu(G) + np.triu(G, 1).T
        ref = XF_to_parent(X) @ Gs @ XF_to_parent(X).T
        lib.abi_to_parent(X, G.ravel().copy(), IAp)
        close(IAp.reshape(6, 6), ref)
        assert np.array_equal(IAp.reshape(6, 6), IAp.reshape(6, 6).T)
        acc = rng.normal(size=36)
        ref_acc = acc.reshape(6, 6) + ref
        lib.abi_to_parent_acc(X, G.ravel().copy(), acc)
        close(acc.reshape(6, 6), ref_acc)


def test_aba_project_reduce_bias(lib, rng):
    U, D, Ia = np.zeros(6), ctypes.c_double(), np.zeros(36)
    for _ in range(N_RANDOM):
        A = rng.normal(size=(6, 6))
        IA = (A @ A.T + 6 * np.eye(6)).ravel()
        a = runit(rng)
        for name, S in (("revolute", np.r_[a, 0, 0, 0]), ("prismatic", np.r_[0, 0, 0, a])):
            for fn, first in (("aba_project", S), ("aba_project_" + name, a)):
                U[:] = 0
                getattr(lib._c, "dyn2b_" + fn)(_arg(IA), _arg(first), _arg(U),
                                               ctypes.byref(D))
                close(U, IA.reshape(6, 6) @ S)
                assert abs(D.value - S @ IA.reshape(6, 6) @ S) < TOL * 10
            for k, e in AXES.items():  # axis-aligned fast paths
                Se = np.r_[e, 0, 0, 0] if name == "revolute" else np.r_[0, 0, 0, e]
                U[:] = 0
                getattr(lib._c, f"dyn2b_aba_project_{name}_{k}")(
                    _arg(IA), _arg(U), ctypes.byref(D))
                close(U, IA.reshape(6, 6) @ Se)
                assert abs(D.value - Se @ IA.reshape(6, 6) @ Se) < TOL
            lib.aba_project(IA, S, U, D)
            Dinv = 1.0 / D.value
            lib.aba_reduce(IA, U, Dinv, Ia)
            close(Ia.reshape(6, 6), IA.reshape(6, 6) - np.outer(U, U) * Dinv)
            close(Ia.reshape(6, 6) @ S, np.zeros(6))
            pA, tau = rng.normal(size=6), rng.normal()
            u = lib.aba_u(S, tau, pA)
            assert abs(u - (tau - S @ pA)) < TOL
            X, c = rpose(rng), rng.normal(size=6)
            pAp = rng.normal(size=6)
            ref = pAp + XF_to_parent(X) @ (pA + Ia.reshape(6, 6) @ c + U * u * Dinv)
            lib.aba_bias_to_parent(X, pA, Ia, c, U, u * Dinv, pAp)
            close(pAp, ref)
            ap, acc = rng.normal(size=6), np.zeros(6)
            lib.aba_accel_from_parent(X, ap, c, acc)
            close(acc, X_to_child(X) @ ap + c)
            qdd = lib.aba_qdd(U, u, Dinv, acc)
            assert abs(qdd - (u - U @ acc) * Dinv) < TOL


def test_aba_bias_init(lib, rng):
    M, pA = np.zeros(13), np.zeros(6)
    m, c, Ib, R = rinertia(rng)
    lib.inertia_from_com(m, c, Ib, R, M)
    I6 = mcI(m, c, R @ Ib @ R.T)
    v, fext = rng.normal(size=6), rng.normal(size=6)
    lib.aba_bias_init(M, v, fext, pA)
    close(pA, crf(v) @ I6 @ v - fext)
    lib.aba_bias_init(M, v, None, pA)
    close(pA, crf(v) @ I6 @ v)


# ---------------------------------------------------------------- collections

@pytest.mark.parametrize("name,ref", [
    ("screws_to_parent", XF_to_parent), ("wrenches_to_child", XF_to_child),
    ("twists_to_parent", X_to_parent), ("twists_to_child", X_to_child)])
def test_batched_screw_maps(lib, rng, name, ref):
    for n in (1, 2, 7):
        X = rpose(rng)
        F = rng.normal(size=(n, 6))  # C order (n,6) == 6 x n column-major
        out = np.full((n, 6), np.nan)
        getattr(lib, name)(n, X, F, out)
        close(out, (ref(X) @ F.T).T)


def test_solves(lib, rng):
    for n in (1, 3, 8):
        A = rng.normal(size=(n, n))
        S = A @ A.T + n * np.eye(n)
        b = rng.normal(size=n)
        Sc, x = S.T.copy(), b.copy()  # .T: column-major buffer (copy: overwritten)
        assert lib.solve_spd(n, Sc, x) == 0
        close(x, np.linalg.solve(S, b), 1e-10)
        Sc, x = S.T.copy(), b.copy()
        assert lib.cholesky_solve(n, Sc, x) == 0
        close(x, np.linalg.solve(S, b), 1e-10)
        close(np.tril(Sc.T), np.linalg.cholesky(S), 1e-10)     # the factor left in A, as dposv's
        Ac, x, ipiv = A.T.copy(), b.copy(), np.zeros(n, np.int32)
        assert lib.solve_general(n, Ac, x, ipiv) == 0
        close(x, np.linalg.solve(A, b), 1e-9)
    Z = np.zeros((3, 3))
    assert lib.solve_general(3, Z.copy(), np.ones(3), np.zeros(3, np.int32)) > 0
    assert lib.solve_spd(3, -np.eye(3), np.ones(3)) > 0
    assert lib.cholesky_solve(3, -np.eye(3), np.ones(3)) == 1
    assert lib.cholesky_solve(2, np.array([[1.0, 2.0], [2.0, 1.0]]), np.ones(2)) == 2   # indefinite
    assert lib.cholesky_solve(1, np.array([[np.nan]]), np.ones(1)) == 1


# ---------------------------------------------------------------- whole robots

JOINT_KINDS = ["RX", "RY", "RZ", "RU", "PX", "PY", "PZ", "PU"]


def random_tree(rng, n):
    """pinocchio model + the same robot as a list of dyn2b joint records."""
    model = pin.Model()
    bodies = []
    for i in range(n):
        kind = JOINT_KINDS[i % len(JOINT_KINDS)] if i < len(JOINT_KINDS) \
            else JOINT_KINDS[rng.integers(len(JOINT_KINDS))]
        axis = runit(rng) if kind[1] == "U" else AXES[kind[1].lower()]
        if kind == "RU":
            jm = pin.JointModelRevoluteUnaligned(axis)
        elif kind == "PU":
            jm = pin.JointModelPrismaticUnaligned(axis)
        else:
            jm = getattr(pin, "JointModel" + kind)()
        parent = int(rng.integers(0, i + 1))  # 0 = fixed base; gives branches
        Xtree = pose(rrot(rng), 0.5 * rng.normal(size=3))
        jid = model.addJoint(parent, jm, to_se3(Xtree), f"j{i}")
        m, c, Ib, R = rinertia(rng)
        model.appendBodyToJoint(jid, pin.Inertia(m, c, R @ Ib @ R.T), pin.SE3.Identity())
        M = np.zeros(13)
        bodies.append(dict(kind=kind, axis=axis, parent=parent, Xtree=Xtree,
                           M=M, inertia=(m, c, Ib, R)))
    return model, bodies


class Robot:
    """FK / RNEA / ABA written as the straight-line kernel calls the code
    generator emits (fast paths for axis-aligned joints)."""

    def __init__(self, lib, bodies, gravity=9.81):
        self.lib, self.b = lib, bodies
        self.a0 = np.array([0, 0, 0, 0, 0, gravity])  # -g, g along -z
        for b in bodies:
            m, c, Ib, R = b["inertia"]
            lib.inertia_from_com(m, c, Ib, R, b["M"])

    def _S(self, b):
        a = b["axis"]
        return np.r_[a, 0, 0, 0] if b["kind"][0] == "R" else np.r_[0, 0, 0, a]

    def _call(self, stem, b, *args):
        """axis-aligned joint: the _x/_y/_z fast path of `stem`"""
        kind = "revolute" if b["kind"][0] == "R" else "prismatic"
        return getattr(self.lib, f"{stem}_{kind}_{b['kind'][1].lower()}")(*args)

    def joint_pose(self, b, q):
        X = np.zeros(12)
        if b["kind"][1] == "U":
            kind = "revolute" if b["kind"][0] == "R" else "prismatic"
            getattr(self.lib, f"pose_compose_{kind}")(b["Xtree"], b["axis"], q, X)
        else:
            self._call("pose_compose", b, b["Xtree"], q, X)
        return X

    def twist_add(self, b, qd, t):
        if b["kind"][1] == "U":
            kind = "revolute" if b["kind"][0] == "R" else "prismatic"
            getattr(self.lib, f"twist_add_{kind}")(b["axis"], qd, t)
        else:
            self._call("twist_add", b, qd, t)

    def bias(self, b, v, qd, a):
        if b["kind"][1] == "U":
            kind = "revolute" if b["kind"][0] == "R" else "prismatic"
            getattr(self.lib, f"acc_add_joint_bias_{kind}")(v, b["axis"], qd, a)
        else:
            self._call("acc_add_joint_bias", b, v, qd, a)

    def torque(self, b, f):
        if b["kind"][1] == "U":
            kind = "revolute" if b["kind"][0] == "R" else "prismatic"
            return getattr(self.lib, f"joint_torque_{kind}")(b["axis"], f)
        return self._call("joint_torque", b, f)

    def fk(self, q):
        lib, W = self.lib, []
        for i, b in enumerate(self.b):
            X = self.joint_pose(b, q[i])
            if b["parent"] == 0:
                W.append(X)
            else:
                Wi = np.zeros(12)
                lib.pose_compose(W[b["parent"] - 1], X, Wi)
                W.append(Wi)
        return W

    def rnea(self, q, qd, qdd):
        lib, n = self.lib, len(self.b)
        X = [self.joint_pose(b, q[i]) for i, b in enumerate(self.b)]
        v, a, f = np.zeros((n, 6)), np.zeros((n, 6)), np.zeros((n, 6))
        zero = np.zeros(6)
        for i, b in enumerate(self.b):
            p = b["parent"] - 1
            lib.twist_to_child(X[i], v[p] if p >= 0 else zero, v[i])
            self.twist_add(b, qd[i], v[i])
            lib.twist_to_child(X[i], a[p] if p >= 0 else self.a0, a[i])
            self.twist_add(b, qdd[i], a[i])
            self.bias(b, v[i], qd[i], a[i])
            lib.rnea_body_wrench(b["M"], v[i], a[i], f[i])
        tau = np.zeros(n)
        for i in reversed(range(n)):
            b = self.b[i]
            tau[i] = self.torque(b, f[i])
            if b["parent"] > 0:
                lib.wrench_to_parent_acc(X[i], f[i], f[b["parent"] - 1])
        return tau

    def aba(self, q, qd, tau):
        lib, n = self.lib, len(self.b)
        X = [self.joint_pose(b, q[i]) for i, b in enumerate(self.b)]
        v, c, pA = np.zeros((n, 6)), np.zeros((n, 6)), np.zeros((n, 6))
        IA, U, a = np.zeros((n, 36)), np.zeros((n, 6)), np.zeros((n, 6))
        D, u, qdd, Ia = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(36)
        Dc, zero = ctypes.c_double(), np.zeros(6)
        for i, b in enumerate(self.b):
            p = b["parent"] - 1
            lib.twist_to_child(X[i], v[p] if p >= 0 else zero, v[i])
            self.twist_add(b, qd[i], v[i])
            self.bias(b, v[i], qd[i], c[i])
            lib.abi_from_rbi(b["M"], IA[i])
            lib.aba_bias_init(b["M"], v[i], None, pA[i])
        for i in reversed(range(n)):
            b, S = self.b[i], self._S(self.b[i])
            kind = "revolute" if b["kind"][0] == "R" else "prismatic"
            if b["kind"][1] == "U":
                getattr(lib, f"aba_project_{kind}")(IA[i], b["axis"], U[i], Dc)
                u[i] = lib.aba_u(S, tau[i], pA[i])
            else:
                self._call("aba_project", b, IA[i], U[i], Dc)
                u[i] = tau[i] - self.torque(b, pA[i])
            D[i] = Dc.value
            if b["parent"] > 0:
                p = b["parent"] - 1
                lib.aba_reduce(IA[i], U[i], 1.0 / D[i], Ia)
                lib.abi_to_parent_acc(X[i], Ia, IA[p])
                lib.aba_bias_to_parent(X[i], pA[i], Ia, c[i], U[i], u[i] / D[i], pA[p])
        for i, b in enumerate(self.b):
            p = b["parent"] - 1
            lib.aba_accel_from_parent(X[i], a[p] if p >= 0 else self.a0, c[i], a[i])
            qdd[i] = lib.aba_qdd(U[i], u[i], 1.0 / D[i], a[i])
            self.twist_add(b, qdd[i], a[i])
        return qdd


@pytest.mark.parametrize("seed", range(4))
def test_robot_vs_pinocchio(lib, seed):
    rng = np.random.default_rng(1000 + seed)
    n = 10
    model, bodies = random_tree(rng, n)
    data = model.createData()
    robot = Robot(lib, bodies)
    for _ in range(5):
        q, qd = rng.uniform(-2, 2, n), rng.normal(size=n)
        qdd, tau = rng.normal(size=n), rng.normal(size=n)
        pin.forwardKinematics(model, data, q)
        for i, W in enumerate(robot.fk(q)):
            oMi = data.oMi[i + 1]
            close(W, pose(oMi.rotation, oMi.translation))
        close(robot.rnea(q, qd, qdd), pin.rnea(model, data, q, qd, qdd))
        close(robot.aba(q, qd, tau), pin.aba(model, data, q, qd, tau))


def test_robot_reference_is_sensitive(lib):
    """Guard against a vacuous robot comparison: a wrong sign of gravity or
    a wrong joint axis must be detected by the same checks."""
    rng = np.random.default_rng(7)
    model, bodies = random_tree(rng, 6)
    data = model.createData()
    q, qd, tau = rng.uniform(-2, 2, 6), rng.normal(size=6), rng.normal(size=6)
    ref = pin.aba(model, data, q, qd, tau)
    assert np.max(np.abs(Robot(lib, bodies, gravity=-9.81).aba(q, qd, tau) - ref)) > 1e-3
    bodies[3]["axis"] = -bodies[3]["axis"]
    bodies[3]["kind"] = bodies[3]["kind"][0] + "U"
    assert np.max(np.abs(Robot(lib, bodies).aba(q, qd, tau) - ref)) > 1e-3


# ---------------------------------------------------------------- C unit test

def test_c_unit_tests():
    r = subprocess.run(["make", "-C", str(ROOT / "dyn2b"), "test"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert " 0 failed" in r.stdout
