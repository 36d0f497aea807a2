"""Analytical derivatives of inverse and forward dynamics: rnea_derivatives, aba_derivatives
and minv against Pinocchio's computeRNEADerivatives, computeABADerivatives and computeMinverse, against
central finite differences of kinlog's own RNEA and ABA, and against the identities
dqdd/dx = -M^-1 dtau/dx and M^-1 M = I.

Matrices are n x n row-major in solver.joints order (rows outputs, columns inputs); Pinocchio's are in
its own joint order, so both are permuted by joint name. Tolerance against Pinocchio: 1e-9 relative to
the matrix's largest entry (entries near zero are compared at that scale, not their own)."""
import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import DATA, QUERIES, gen3_files, pin_config, q_order, rng
from kinlog.targets import urdf_path

ROBOTS = ["gen3", "ur5", "panda", "kinova", "talos", "solo12"]
N = 10
RTOL = 1e-9


def _pin_model(name):
    return pin.buildModelFromUrdf(str(DATA / "gen3.urdf" if name == "gen3" else urdf_path(name)))


def _solver(name, query):
    if name == "gen3":
        return kinlog.synthesize(gen3_files(), query=QUERIES / f"{query.replace('_', '-')}.jsonld")
    return kinlog.synthesize(urdf_path(name), query=query, robot=name)


class Robot:
    """One robot: Pinocchio's model and the map between its joint order and kinlog's."""

    def __init__(self, name):
        self.name = name
        self.model = _pin_model(name)
        self.data = self.model.createData()
        self.n = self.model.nv
        self.rnea_d = _solver(name, "rnea_derivatives")
        self.aba_d = _solver(name, "aba_derivatives")
        names = [self.model.names[j] for j in range(1, self.model.njoints)]
        self.perm = np.array([self.rnea_d.joints.index(x) for x in names])   # pin index -> kinlog index
        self.qperm = q_order(self.model, self.rnea_d)                        # the same for q
        assert self.aba_d.joints == self.rnea_d.joints

    def k(self, x):
        """A Pinocchio-ordered joint vector in kinlog's order: q (nq entries) or qd, qdd, tau (nv)."""
        out = np.empty_like(x)
        out[self.qperm if len(x) == self.model.nq else self.perm] = x
        return out

    def mat(self, m):
        """A kinlog n x n matrix in Pinocchio's joint order."""
        assert m.shape == (self.n, self.n), m.shape
        return m[np.ix_(self.perm, self.perm)]

    def state(self, seed):
        """Pinocchio's q (continuous joints: cos, sin), qd, and a third vector."""
        r = rng(seed)
        return pin_config(self.model, r.uniform(-np.pi, np.pi, self.n)), r.uniform(-2, 2, self.n), \
            r.uniform(-3, 3, self.n)


_ROBOTS = {}


def robot(name):
    if name not in _ROBOTS:
        _ROBOTS[name] = Robot(name)
    return _ROBOTS[name]


def close(actual, expected, what, rtol=RTOL):
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    assert actual.shape == expected.shape, f"{what}: shape {actual.shape}, expected {expected.shape}"
    scale = max(1.0, float(np.max(np.abs(expected))))
    err = float(np.max(np.abs(actual - expected))) / scale
    assert err <= rtol, f"{what}: max error {err:.3g} relative to the largest entry {scale:.3g}"


def minv_full(data):
    """Pinocchio fills the upper triangle of Minv only."""
    return np.triu(data.Minv) + np.triu(data.Minv, 1).T


@pytest.mark.parametrize("name", ROBOTS)
def test_rnea_derivatives_match_pinocchio(name):
    r = robot(name)
    for i in range(N):
        q, qd, qdd = r.state(17000 + i)
        out = r.rnea_d(q=r.k(q), qd=r.k(qd), qdd=r.k(qdd))
        dq, dv, _da = pin.computeRNEADerivatives(r.model, r.data, q, qd, qdd)
        close(out["tau"][r.perm], r.data.tau, f"{name} tau")
        close(r.mat(out["dtau_dq"]), dq, f"{name} dtau/dq")
        close(r.mat(out["dtau_dqd"]), dv, f"{name} dtau/dqd")


@pytest.mark.parametrize("name", ROBOTS)
def test_aba_derivatives_match_pinocchio(name):
    r = robot(name)
    for i in range(N):
        q, qd, tau = r.state(17100 + i)
        tau = 5 * tau
        out = r.aba_d(q=r.k(q), qd=r.k(qd), tau=r.k(tau))
        pin.computeABADerivatives(r.model, r.data, q, qd, tau)
        close(out["qdd"][r.perm], r.data.ddq, f"{name} qdd")
        close(r.mat(out["dqdd_dq"]), r.data.ddq_dq, f"{name} dqdd/dq")
        close(r.mat(out["dqdd_dqd"]), r.data.ddq_dv, f"{name} dqdd/dqd")
        close(r.mat(out["minv"]), minv_full(r.data), f"{name} Minv (computeABADerivatives)")
        pin.computeMinverse(r.model, r.data, q)
        close(r.mat(out["minv"]), minv_full(r.data), f"{name} Minv (computeMinverse)")


@pytest.mark.parametrize("name", ["gen3", "solo12", "panda"])
def test_minv_solver_matches_pinocchio(name):
    r = robot(name)
    s = _solver(name, "minv")
    assert s.inputs == ["q"]                  # M^-1(q) reads nothing else
    for i in range(N):
        q, _qd, _ = r.state(17200 + i)
        pin.computeMinverse(r.model, r.data, q)
        close(r.mat(s(q=r.k(q))["minv"]), minv_full(r.data), f"{name} minv")


# Central differences of kinlog's own RNEA and ABA, h = 1e-6: truncation O(h^2 |f'''|) and rounding
# O(eps |f| / h) leave about 1e-7 of the largest entry; the check asks for 1e-5 of it.
FD_H, FD_RTOL = 1e-6, 1e-5


def _central(f, x, h=FD_H):
    cols = []
    for j in range(len(x)):
        e = np.zeros_like(x)
        e[j] = h
        cols.append((f(x + e) - f(x - e)) / (2 * h))
    return np.array(cols).T


@pytest.mark.parametrize("name", ["gen3", "panda", "solo12"])
def test_finite_differences_of_kinlogs_own_dynamics(name):
    r = robot(name)
    rnea, aba = _solver(name, "rnea"), _solver(name, "aba")
    assert rnea.joints == aba.joints == r.rnea_d.joints
    for i in range(3):
        q, qd, x = r.state(17300 + i)
        q, qd, x = r.k(q), r.k(qd), r.k(x)         # all in kinlog's order here
        n = r.n
        d = r.rnea_d(q=q, qd=qd, qdd=x)
        close(d["dtau_dq"], _central(lambda y: rnea(q=y, qd=qd, qdd=x)["tau"], q),
              f"{name} dtau/dq vs central differences", FD_RTOL)
        close(d["dtau_dqd"], _central(lambda y: rnea(q=q, qd=y, qdd=x)["tau"], qd),
              f"{name} dtau/dqd vs central differences", FD_RTOL)
        tau = 5 * x
        a = r.aba_d(q=q, qd=qd, tau=tau)
        close(a["dqdd_dq"], _central(lambda y: aba(q=y, qd=qd, tau=tau)["qdd"], q),
              f"{name} dqdd/dq vs central differences", FD_RTOL)
        close(a["dqdd_dqd"], _central(lambda y: aba(q=q, qd=y, tau=tau)["qdd"], qd),
              f"{name} dqdd/dqd vs central differences", FD_RTOL)
        close(a["minv"], _central(lambda y: aba(q=q, qd=qd, tau=y)["qdd"], tau),
              f"{name} Minv vs central differences of ABA in tau", FD_RTOL)


@pytest.mark.parametrize("name", ["gen3", "solo12", "talos"])
def test_identities(name):
    """dqdd/dx = -M^-1 dtau/dx (dtau at qdd = ABA's) and M^-1 M = I, M by columns of kinlog's RNEA
    (linear in qdd: M e_j = rnea(q, 0, e_j) - rnea(q, 0, 0))."""
    r = robot(name)
    rnea = _solver(name, "rnea")
    n = r.n
    for i in range(3):
        q, qd, x = (r.k(v) for v in r.state(17400 + i))
        a = r.aba_d(q=q, qd=qd, tau=5 * x)
        d = r.rnea_d(q=q, qd=qd, qdd=a["qdd"])
        close(d["tau"], 5 * x, f"{name} rnea(aba(tau))", 1e-9)
        minv = a["minv"]
        close(a["dqdd_dq"], -minv @ d["dtau_dq"], f"{name} dqdd/dq = -Minv dtau/dq")
        close(a["dqdd_dqd"], -minv @ d["dtau_dqd"], f"{name} dqdd/dqd = -Minv dtau/dqd")
        zero = np.zeros(n)
        g = rnea(q=q, qd=zero, qdd=zero)["tau"]
        M = np.array([rnea(q=q, qd=zero, qdd=np.eye(n)[j])["tau"] - g for j in range(n)]).T
        close(minv @ M, np.eye(n), f"{name} Minv M = I", 1e-8)
        close(minv, minv.T, f"{name} Minv symmetric", 1e-12)


def test_header_documents_the_layout():
    s = robot("gen3").aba_d
    header = (s.directory / f"{s.name}.h").read_text()
    for name in ("dqdd_dq", "dqdd_dqd", "minv"):
        line = next(x for x in header.splitlines() if f" {name}[49];" in x)
        assert "n x n row-major" in line and "[i*n + j]" in line, line


@pytest.mark.parametrize("query", ["rnea-derivatives", "aba-derivatives", "minv"])
def test_proof_bundles_verify(query, tmp_path):
    """The derivative rules (derivatives.lp, minverse.lp) are in the independent checker's subset."""
    import subprocess
    import sys
    from conftest import GEN3, ROOT
    kl = [sys.executable, "-m", "kinlog", "--quiet"]
    out = tmp_path / query
    r = subprocess.run([*kl, "synth", *map(str, sorted(GEN3.glob("*.jsonld"))), "--query",
                        str(QUERIES / f"{query}.jsonld"), "--out", str(out), "--proofs", "--no-compile",
                        # the kernels form: the scalar form's bundle (proofs/scalar) is test_specialize.py's
                        "--policy", "specialize=kernels"],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([*kl, "check-proofs", str(out / "proofs"), "--rules", str(ROOT / "rules")],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0 and "VERIFIED" in r.stdout, r.stdout + r.stderr


def test_matrix_entries_follow_the_joint_order():
    """M^-1's recursion (minverse.lp) and the RNEA derivatives name their entries by joint,
    at(J_row, J_column), placed by the joints' idx_v (rules/joint_order.lp, ir._element): the C prints the
    IR's offset, the joint order's, whatever order the recursion visits the entries in."""
    from kinlog.codegen.lower import lower
    ir = robot("gen3").aba_d.ir
    n = len(ir["joints"])
    steps = {s["name"]: s for s in lower(ir)["steps"]}
    seen = set()
    for name, c in ir["closures"].items():
        out = c["args"].get("out")
        if isinstance(out, dict) and out["var"] == "minv":
            assert out["index"].startswith("at(") and steps[name]["a"]["out"] == f"out->minv[{out['offset']}]"
            seen.add(out["offset"])
    assert seen == set(range(n * n))      # a chain: every entry is written (by the recursion or mirrored)
    at = {j["iri"]: j["idx_v"] for j in ir["joints"]}
    entries = [c["args"]["out"] for c in robot("gen3").rnea_d.ir["closures"].values()
               if isinstance(c["args"].get("out"), dict) and c["args"]["out"]["var"] == "dtau_dq"]
    assert len(entries) == n * n and sorted(e["offset"] for e in entries) == list(range(n * n))
    assert all(e["index"].startswith("at(") for e in entries) and len(at) == n
