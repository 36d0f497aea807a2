"""Hybrid dynamics (Vereshchagin) on the Gen3: drivers are external wrenches, feed-forward torques and
Cartesian acceleration constraints. Oracles: Pinocchio's aba (with f_ext) and an independent numpy KKT
solve of the constrained dynamics built from Pinocchio's crba, rnea and Jacobians."""
import json

import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import QUERIES, assert_close, gen3_files, pin_screw, rng

N = 100
ROB = "https://w3id.org/kinlog/robots/kinova/gen3/7dof/"


def _query(tmp_path, name, drivers):
    """An HD query for the project Gen3 with the given drivers [(kind, link, direction or None)]."""
    ctx = json.loads((QUERIES / "achd.jsonld").read_text())["@context"]
    nodes, ids = [], []
    for k, (kind, link, direction) in enumerate(drivers):
        node = {"@id": f"q:{name}-{k}-{link}", "@type": kind, "acts-on": f"rob:{link}-root"}
        if direction is not None:
            node["direction"] = list(direction)
        nodes.append(node)
        ids.append(node["@id"])
    q = {"@id": f"q:{name}", "@type": "Query", "solver": "HybridDynamics", "root": "rob:world-frame",
         "base-acceleration": "rob:acceleration-twist-coord-link0-wrt-world-body", "driver": ids}
    path = tmp_path / f"{name}.jsonld"
    path.write_text(json.dumps({"@context": ctx, "@graph": [q] + nodes}))
    return path


def _wrench_pin(w):
    """kinlog wrench [torque; force] -> pin.Force (linear first)."""
    return pin.Force(np.asarray(w[3:]), np.asarray(w[:3]))


def _kkt(model, data, q, qd, tau, A, beta, link, fext=None):
    """Independent constrained dynamics: M qdd - Jc^T nu = tau - h + J_k^T f,  Jc qdd = beta - A^T drift."""
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    h = pin.rnea(model, data, q, qd, np.zeros(model.nv))
    pin.computeJointJacobians(model, data, q)

    def jac(j):
        J = pin.getJointJacobian(model, data, j, pin.LOCAL)
        return np.vstack([J[3:], J[:3]])              # [angular; linear] rows, like kinlog
    pin.forwardKinematics(model, data, q, qd, np.zeros(model.nv))
    R = data.oMi[link].rotation
    drift = pin_screw(data.a[link]) + np.concatenate([np.zeros(3), R.T @ np.array([0, 0, 9.81])])
    rhs = tau - h
    for j, w in (fext or {}).items():
        rhs = rhs + jac(j).T @ w
    Jc = A.T @ jac(link)
    m = A.shape[1]
    K = np.block([[M, -Jc.T], [Jc, np.zeros((m, m))]])
    sol = np.linalg.solve(K, np.concatenate([rhs, beta - A.T @ drift]))
    return sol[:model.nv], sol[model.nv:], Jc, drift


def test_no_constraints_equals_aba(gen3_pin, tmp_path):
    hd = kinlog.synthesize(gen3_files(), query=_query(tmp_path, "hd-none", []))
    aba = kinlog.synthesize(gen3_files(), query=QUERIES / "aba.jsonld")
    for i in range(N):
        r = rng(6000 + i)
        q, qd, tau = r.uniform(-np.pi, np.pi, 7), r.uniform(-2, 2, 7), r.uniform(-20, 20, 7)
        assert_close(hd(q=q, qd=qd, tau=tau)["qdd"], aba(q=q, qd=qd, tau=tau)["qdd"], rtol=1e-12, atol=1e-12,
                     what="HD without drivers = ABA")


def test_external_wrenches_equal_pinocchio_aba_fext(gen3_pin, tmp_path):
    hd = kinlog.synthesize(gen3_files(), query=_query(
        tmp_path, "hd-ext", [("ExternalWrench", "link3", None), ("ExternalWrench", "link5", None)]))
    data = gen3_pin.createData()
    names = sorted(n for n in hd.inputs if n.startswith("fext_"))
    assert len(names) == 2
    for i in range(N):
        r = rng(7000 + i)
        q, qd, tau = r.uniform(-np.pi, np.pi, 7), r.uniform(-2, 2, 7), r.uniform(-20, 20, 7)
        w3, w5 = r.uniform(-10, 10, 6), r.uniform(-10, 10, 6)
        f = [pin.Force.Zero() for _ in range(gen3_pin.njoints)]
        f[3], f[5] = _wrench_pin(w3), _wrench_pin(w5)
        expected = pin.aba(gen3_pin, data, q, qd, tau, f)
        got = hd(q=q, qd=qd, tau=tau, **{names[0]: w3, names[1]: w5})["qdd"]
        assert_close(got, expected, rtol=1e-9, atol=1e-9, what="HD with external wrenches")


def test_acceleration_constraints_equal_numpy_kkt(gen3_pin, tmp_path):
    hd = kinlog.synthesize(gen3_files(), query=QUERIES / "achd.jsonld")
    data = gen3_pin.createData()
    # achd.jsonld: constraints ee-x (index 0) and ee-z (index 1) sorted by IRI; a push on link4.
    A = np.zeros((6, 2))
    A[3, 0] = 1.0   # q:achd-ee-x: unit force along x
    A[5, 1] = 1.0   # q:achd-ee-z: unit force along z
    fname = next(n for n in hd.inputs if n.startswith("fext_"))
    for i in range(N):
        r = rng(8000 + i)
        q, qd, tau = r.uniform(-np.pi, np.pi, 7), r.uniform(-2, 2, 7), r.uniform(-20, 20, 7)
        beta, w = r.uniform(-3, 3, 2), r.uniform(-10, 10, 6)
        qdd_k, nu_k, Jc, drift = _kkt(gen3_pin, data, q, qd, tau, A, beta, 7, {4: w})
        if np.linalg.cond(Jc @ Jc.T) > 1e8:
            continue                                  # near a singular configuration
        out = hd(q=q, qd=qd, tau=tau, beta=beta, **{fname: w})
        assert_close(out["qdd"], qdd_k, rtol=1e-9, atol=1e-8, what="HD qdd vs KKT")
        assert_close(out["nu"], nu_k, rtol=1e-9, atol=1e-8, what="HD constraint forces vs KKT")
        residual = Jc @ out["qdd"] + A.T @ drift - beta
        assert np.max(np.abs(residual)) < 1e-9, f"constraint not met: {residual}"


def test_drivers_are_decomposed_in_the_ir(gen3_pin, tmp_path):
    """One propagated force per driver instance and segment on its path; recomposition = the sum."""
    two = kinlog.synthesize(gen3_files(), query=_query(
        tmp_path, "hd-two", [("ExternalWrench", "link6", None), ("ExternalWrench", "link6", None)]))
    one = kinlog.synthesize(gen3_files(), query=_query(tmp_path, "hd-one", [("ExternalWrench", "link6", None)]))
    props = [t for t in (v["term"] for v in two.ir["variables"].values()) if t.startswith("d(")]
    # each of the 2 drivers on link6 is carried separately to link5 ... link1 (5 each); the fixed root
    # segment needs no force, so demand leaves it out
    assert len(props) == 10, props
    drivers = {t.split(",")[0] for t in props}
    assert len(drivers) == 2
    # each is a slice of its segment's preallocated list: link1..link5 hold 2 wrenches each
    var = {v["term"]: v for v in two.ir["variables"].values()}
    slices = {}
    for t in props:
        slices.setdefault(var[t]["list"], []).append(var[t]["offset"])
    assert sorted(len(o) for o in slices.values()) == [2] * 5 and all(sorted(o) == [0, 6] for o in slices.values())
    assert all(two.ir["variables"][lst]["size"] == 12 for lst in slices)
    names = sorted(n for n in two.inputs if n.startswith("fext_"))
    for i in range(20):
        r = rng(9000 + i)
        q, qd, tau = r.uniform(-np.pi, np.pi, 7), r.uniform(-2, 2, 7), r.uniform(-20, 20, 7)
        w1, w2 = r.uniform(-10, 10, 6), r.uniform(-10, 10, 6)
        got = two(q=q, qd=qd, tau=tau, **{names[0]: w1, names[1]: w2})["qdd"]
        summed = one(q=q, qd=qd, tau=tau, **{next(n for n in one.inputs if n.startswith("fext_")): w1 + w2})["qdd"]
        assert_close(got, summed, rtol=1e-10, atol=1e-10, what="recomposed drivers = summed driver")


def test_rnea_with_external_wrench(gen3_pin, tmp_path):
    """RNEA with an external wrench driver: tau = rnea(q, qd, qdd) - J^T f, as Pinocchio's rnea with f_ext."""
    path = _query(tmp_path, "rnea-ext", [("ExternalWrench", "link7", None)])
    doc = json.loads(path.read_text())
    doc["@graph"][0]["solver"] = "RNEA"
    path.write_text(json.dumps(doc))
    s = kinlog.synthesize(gen3_files(), query=path)
    name = next(n for n in s.inputs if n.startswith("fext_"))
    data = gen3_pin.createData()
    for i in range(N):
        r = rng(9500 + i)
        q, qd, qdd, w = r.uniform(-np.pi, np.pi, 7), r.uniform(-2, 2, 7), r.uniform(-5, 5, 7), r.uniform(-10, 10, 6)
        f = [pin.Force.Zero() for _ in range(gen3_pin.njoints)]
        f[7] = _wrench_pin(w)
        assert_close(s(q=q, qd=qd, qdd=qdd, **{name: w})["tau"], pin.rnea(gen3_pin, data, q, qd, qdd, f),
                     rtol=1e-9, atol=1e-9, what="RNEA with f_ext")
