"""Analytical derivatives with a floating base: rnea_derivatives and aba_derivatives with
floating_base=True against Pinocchio's computeRNEADerivatives / computeABADerivatives on
buildModelFromUrdf(urdf, JointModelFreeFlyer()) (solo12, talos_full_v2), random states with random unit
quaternions, 1e-9 relative to the matrix's largest entry; against central finite differences of
kinlog's own floating-base RNEA, q moved along the tangent space by an integration written here in
numpy (Pinocchio's convention: base pose times exp(x)); and M = dtau/dqdd on request against pin.crba.

The derivative convention is Pinocchio's: d/dq columns are w.r.t. the tangent space (nv of them)."""
import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import DATA, QUERIES, gen3_files, rng
from kinlog.errors import KinlogError
from kinlog.targets import urdf_path
from test_floating_base import Layout, random_state

RTOL = 1e-9
STATES = {"solo12": 8, "talos": 3}


def close(actual, expected, what, rtol=RTOL):
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    assert actual.shape == expected.shape, f"{what}: shape {actual.shape}, expected {expected.shape}"
    scale = max(1.0, float(np.max(np.abs(expected))))
    err = float(np.max(np.abs(actual - expected))) / scale
    assert err <= rtol, f"{what}: max error {err:.3g} relative to the largest entry {scale:.3g}"


_CACHE = {}


def floating(name, query, **kw):
    key = (name, query, repr(kw))
    if key not in _CACHE:
        model = pin.buildModelFromUrdf(str(urdf_path(name)), pin.JointModelFreeFlyer())
        s = kinlog.synthesize(urdf_path(name), query=query, robot=name + "_ff", floating_base=True, **kw)
        _CACHE[key] = model, s, Layout(model, s)
    return _CACHE[key]


def pin_mat(L, m):
    """A Pinocchio nv x nv matrix in kinlog's joint order."""
    return m[np.ix_(L.pv, L.pv)]


@pytest.mark.parametrize("name", ["solo12", "talos"])
def test_rnea_derivatives_match_pinocchio(name):
    model, s, L = floating(name, "rnea_derivatives")
    data, nv = model.createData(), model.nv
    assert s.interface["nv"] == nv and s.outputs["dtau_dq"]["size"] == nv * nv
    for i in range(STATES[name]):
        q, qd, qdd, _tau, _ = random_state(rng(17500 + i), s.interface["nq"], nv)
        out = s(q=q, qd=qd, qdd=qdd)
        dq, dv, _ = pin.computeRNEADerivatives(model, data, L.q_to_pin(q), L.v_to_pin(qd), L.v_to_pin(qdd))
        close(out["tau"], L.v_from_pin(data.tau), f"{name} floating tau")
        close(out["dtau_dq"], pin_mat(L, dq), f"{name} floating dtau/dq")
        close(out["dtau_dqd"], pin_mat(L, dv), f"{name} floating dtau/dqd")


@pytest.mark.parametrize("name", ["solo12", "talos"])
def test_aba_derivatives_match_pinocchio(name):
    model, s, L = floating(name, "aba_derivatives")
    data, nv = model.createData(), model.nv
    for i in range(STATES[name]):
        q, qd, _qdd, tau, _ = random_state(rng(17600 + i), s.interface["nq"], nv)
        out = s(q=q, qd=qd, tau=tau)
        pin.computeABADerivatives(model, data, L.q_to_pin(q), L.v_to_pin(qd), L.v_to_pin(tau))
        minv = np.triu(data.Minv) + np.triu(data.Minv, 1).T      # Pinocchio fills the upper triangle
        close(out["qdd"], L.v_from_pin(data.ddq), f"{name} floating qdd")
        close(out["dqdd_dq"], pin_mat(L, data.ddq_dq), f"{name} floating dqdd/dq")
        close(out["dqdd_dqd"], pin_mat(L, data.ddq_dv), f"{name} floating dqdd/dqd")
        close(out["minv"], pin_mat(L, minv), f"{name} floating Minv")


# -- central differences along the tangent space -------------------------------------------------------

def _quat_mul(a, b):
    """Hamilton product of quaternions (x, y, z, w)."""
    av, aw, bv, bw = a[:3], a[3], b[:3], b[3]
    return np.concatenate([aw * bv + bw * av + np.cross(av, bv), [aw * bw - av @ bv]])


def _rot(quat):
    x, y, z, w = quat / np.linalg.norm(quat)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def _hat(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def integrate(q, dx):
    """q (+) dx in kinlog's layout (base first): the base pose times exp([lin; ang]), in the base frame;
    the one-DoF joints add. exp of a twist: rotation exp(w^), translation V(w) lin."""
    lin, w, th = dx[:3], dx[3:6], np.linalg.norm(dx[3:6])
    W = _hat(w)
    if th < 1e-12:
        V = np.eye(3) + W / 2
        dquat = np.concatenate([w / 2, [1.0]])
    else:
        V = np.eye(3) + (1 - np.cos(th)) / th ** 2 * W + (th - np.sin(th)) / th ** 3 * W @ W
        dquat = np.concatenate([np.sin(th / 2) * w / th, [np.cos(th / 2)]])
    out = q.copy()
    out[:3] = q[:3] + _rot(q[3:7]) @ (V @ lin)
    out[3:7] = _quat_mul(q[3:7], dquat)
    out[7:] = q[7:] + dx[6:]
    return out


# h = 1e-6: truncation O(h^2) and rounding O(eps |tau| / h) leave about 1e-7 of the largest entry; the
# check asks for 1e-5 of it.
FD_H, FD_RTOL = 1e-6, 1e-5


def test_integrate_is_pinocchios():
    """The numpy integration above is pin.integrate on the free flyer (so the differences below are
    along Pinocchio's tangent space)."""
    model, s, L = floating("solo12", "rnea_derivatives")
    for i in range(3):
        q, _qd, _, _, _ = random_state(rng(17700 + i), s.interface["nq"], model.nv)
        dx = rng(17710 + i).uniform(-0.5, 0.5, model.nv)
        close(L.q_to_pin(integrate(q, dx)), pin.integrate(model, L.q_to_pin(q), L.v_to_pin(dx)),
              "integrate vs pin.integrate", 1e-12)


def test_finite_differences_of_kinlogs_own_floating_rnea():
    model, s, L = floating("solo12", "rnea_derivatives")
    rnea = kinlog.synthesize(urdf_path("solo12"), query="rnea", robot="solo12_ff", floating_base=True)
    nv = model.nv
    for i in range(2):
        q, qd, qdd, _tau, _ = random_state(rng(17800 + i), s.interface["nq"], nv)
        d = s(q=q, qd=qd, qdd=qdd)
        cols_q, cols_v = [], []
        for j in range(nv):
            e = np.zeros(nv)
            e[j] = FD_H
            cols_q.append((rnea(q=integrate(q, e), qd=qd, qdd=qdd)["tau"]
                           - rnea(q=integrate(q, -e), qd=qd, qdd=qdd)["tau"]) / (2 * FD_H))
            cols_v.append((rnea(q=q, qd=qd + e, qdd=qdd)["tau"] - rnea(q=q, qd=qd - e, qdd=qdd)["tau"]) / (2 * FD_H))
        close(d["dtau_dq"], np.array(cols_q).T, "solo12 floating dtau/dq vs central differences",
              FD_RTOL)
        close(d["dtau_dqd"], np.array(cols_v).T, "solo12 floating dtau/dqd vs central differences",
              FD_RTOL)


def test_identities_floating():
    """dqdd/dx = -M^-1 dtau/dx at qdd = ABA's, and M^-1 M = I with M requested from rnea_derivatives."""
    model, a_s, L = floating("solo12", "aba_derivatives")
    _m, r_s, _L = floating("solo12", "rnea_derivatives", outputs=["tau", "dtau_dq", "dtau_dqd", "M"])
    nv = model.nv
    for i in range(2):
        q, qd, _qdd, tau, _ = random_state(rng(17900 + i), a_s.interface["nq"], nv)
        a = a_s(q=q, qd=qd, tau=tau)
        d = r_s(q=q, qd=qd, qdd=a["qdd"])
        close(d["tau"], tau, "rnea(aba(tau))")
        minv = a["minv"]
        close(a["dqdd_dq"], -minv @ d["dtau_dq"], "dqdd/dq = -Minv dtau/dq")
        close(a["dqdd_dqd"], -minv @ d["dtau_dqd"], "dqdd/dqd = -Minv dtau/dqd")
        close(minv @ d["mass_matrix"], np.eye(nv), "Minv M = I", 1e-8)


# -- M = dtau/dqdd on request -------------------------------------------------------------------------

def test_mass_matrix_on_request_floating():
    model, s, L = floating("solo12", "rnea_derivatives", outputs=["tau", "dtau_dq", "dtau_dqd", "M"])
    data, nv = model.createData(), model.nv
    assert set(s.outputs) == {"tau", "dtau_dq", "dtau_dqd", "mass_matrix"}
    for i in range(4):
        q, qd, qdd, _tau, _ = random_state(rng(18000 + i), s.interface["nq"], nv)
        out = s(q=q, qd=qd, qdd=qdd)
        M = pin.crba(model, data, L.q_to_pin(q))
        M = np.triu(M) + np.triu(M, 1).T
        close(out["mass_matrix"], pin_mat(L, M), "solo12 floating M")
        dq, _dv, _ = pin.computeRNEADerivatives(model, data, L.q_to_pin(q), L.v_to_pin(qd), L.v_to_pin(qdd))
        close(out["dtau_dq"], pin_mat(L, dq), "solo12 floating dtau/dq beside M")


def test_mass_matrix_on_request_fixed_base():
    """Gen3 (the URDF twin of the project model): M alone, and it is dtau/dqdd of kinlog's RNEA."""
    s = kinlog.synthesize(DATA / "gen3.urdf", query="rnea_derivatives", robot="gen3", outputs=["M"])
    assert list(s.outputs) == ["mass_matrix"]
    model = pin.buildModelFromUrdf(str(DATA / "gen3.urdf"))
    data, n = model.createData(), model.nv
    assert s.joints == [model.names[j] for j in range(1, model.njoints)]
    for i in range(4):
        q = rng(18100 + i).uniform(-np.pi, np.pi, n)
        M = pin.crba(model, data, q)
        zero = np.zeros(n)          # the query's inputs (M does not read qd, qdd)
        close(s(q=q, qd=zero, qdd=zero)["mass_matrix"], np.triu(M) + np.triu(M, 1).T, "gen3 M")


def test_mass_matrix_not_a_default_output():
    model, s, L = floating("solo12", "rnea_derivatives")
    assert set(s.outputs) == {"tau", "dtau_dq", "dtau_dqd"}


def test_unknown_named_output_is_refused():
    with pytest.raises(KinlogError, match="unknown output 'dtau_dqdd'"):
        kinlog.synthesize(DATA / "gen3.urdf", query="rnea_derivatives", robot="gen3", outputs=["dtau_dqdd"])
    with pytest.raises(KinlogError, match="unknown output 'M' of aba_derivatives"):
        kinlog.synthesize(DATA / "gen3.urdf", query="aba_derivatives", robot="gen3", outputs=["M"])


def test_header_documents_the_tangent_convention():
    _model, s, _L = floating("solo12", "aba_derivatives")
    header = (s.directory / f"{s.name}.h").read_text()
    assert "tangent space" in header and "exp(x)" in header and "pin.integrate" in header


def test_make_target_listed():
    import subprocess
    from conftest import ROOT
    r = subprocess.run(["make", "-s", "list"], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0 and "talos-ff-rnea-derivatives" in r.stdout.split(), r.stdout[-2000:]
