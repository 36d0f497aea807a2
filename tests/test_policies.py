"""Computational policies chosen in the query, each checked against the default solver or
against Pinocchio / numpy.

* the plumbing: policies={...} in the API, --policy NAME=VALUE on the CLI, kl:Policy nodes in a query
  file; a default equal to the solver without policies; clear errors for unknown names and values;
* articulated_inertia: cached splits ABA into <fn>_update(q, cache) and <fn>(cache, q, qd, tau, out);
* kinematics: cached splits RNEA / FVK / FAK the same way (the poses at the update).
"""
import json
import os
import subprocess

import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import DATA, PY, QUERIES, ROOT, assert_close, gen3_files, rng
from kinlog import pipeline
from kinlog.base.errors import KinlogError, QueryError

N = 30


def states(seed, n=N, nv=7):
    r = rng(seed)
    for _ in range(n):
        yield r.uniform(-np.pi, np.pi, nv), r.uniform(-2, 2, nv), r.uniform(-20, 20, nv)


@pytest.fixture(scope="module")
def aba_plain():
    return kinlog.synthesize(gen3_files(), query=QUERIES / "aba.jsonld")


@pytest.fixture(scope="module")
def aba_cached():
    return kinlog.synthesize(gen3_files(), query=QUERIES / "aba.jsonld", policies={"articulated_inertia": "cached"})


# ---------------------------------------------------------------- plumbing

def test_policy_facts_reach_the_rules():
    syn = pipeline.synthesize(gen3_files(), QUERIES / "aba.jsonld", robot="gen3",
                              policies={"articulated_inertia": "cached"})
    got = {(str(n), str(v)) for n, v in syn.model.get("policy")}
    assert ("articulated_inertia", "cached") in got
    assert ("kinematics", "recomputed") in got              # the default of a policy not chosen
    assert syn.ir["policies"]["articulated_inertia"] == "cached"


def test_default_policy_is_todays_solver():
    plain = pipeline.synthesize(gen3_files(), QUERIES / "aba.jsonld", robot="gen3")
    chosen = pipeline.synthesize(gen3_files(), QUERIES / "aba.jsonld", robot="gen3",
                                 policies={"articulated_inertia": "recomputed", "kinematics": "recomputed"})
    assert plain.files["gen3_aba.c"] == chosen.files["gen3_aba.c"]
    assert plain.files["gen3_aba.h"] == chosen.files["gen3_aba.h"]


@pytest.mark.parametrize("policies, words", [
    ({"articulated_inertia": "sometimes"}, ["sometimes"]),
    ({"no_such_policy": "cached"}, ["no_such_policy"]),
])
def test_unknown_policy_is_a_clear_error(policies, words):
    with pytest.raises(KinlogError) as e:
        pipeline.synthesize(gen3_files(), QUERIES / "aba.jsonld", robot="gen3", policies=policies,
                            validate_models=False)
    for w in words:
        assert w in str(e.value)


@pytest.mark.parametrize("text", ["Cached", "damped(x)", "damped(1e-3", "a b"])
def test_policy_syntax(text):
    with pytest.raises(QueryError):
        pipeline.parse_policies({"constraint_solve": text})


def test_parse_policies_parameter():
    assert pipeline.parse_policies({"constraint_solve": "damped(1e-6)"}) == {"constraint_solve": ("damped", 1e-6)}
    assert pipeline.parse_policies({"articulated_inertia": " cached "}) == {"articulated_inertia": ("cached", None)}


def test_shacl_rejects_an_unknown_value_in_a_query_file(tmp_path):
    q = json.loads((QUERIES / "aba.jsonld").read_text())
    q["@graph"][0]["policy"] = ["q:aba-policy"]
    q["@graph"].append({"@id": "q:aba-policy", "@type": "Policy", "policy-name": "articulated_inertia",
                        "policy-value": "kl:often"})
    f = tmp_path / "aba-often.jsonld"
    f.write_text(json.dumps(q))
    with pytest.raises(KinlogError) as e:
        pipeline.synthesize(gen3_files(), f, robot="gen3")
    assert "policy" in str(e.value)


def test_query_file_policy_equals_api_policy(tmp_path, aba_cached):
    q = json.loads((QUERIES / "aba.jsonld").read_text())
    q["@graph"][0]["policy"] = ["q:aba-cached"]
    q["@graph"].append({"@id": "q:aba-cached", "@type": "Policy", "policy-name": "articulated_inertia",
                        "policy-value": "cached"})
    f = tmp_path / "aba.jsonld"
    f.write_text(json.dumps(q))
    syn = pipeline.synthesize(gen3_files(), f, robot=aba_cached.ir["robot"])
    fn = aba_cached.name
    assert syn.files[f"{fn}.c"] == (aba_cached.directory / f"{fn}.c").read_text()


def test_cli_policy(tmp_path):
    env = dict(os.environ, KINLOG_CACHE=os.environ.get("KINLOG_CACHE", str(tmp_path / "cache")))
    out = tmp_path / "aba"
    r = subprocess.run([PY, "-m", "kinlog", "synth", *map(str, gen3_files()), "--query", str(QUERIES / "aba.jsonld"),
                        "--robot", "gen3", "--policy", "articulated_inertia=cached", "--no-compile", "--out", str(out)],
                       capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 0, r.stderr
    h = (out / "gen3_aba.h").read_text()
    assert "void gen3_aba_update(const double q[7], gen3_aba_cache *cache);" in h
    r = subprocess.run([PY, "-m", "kinlog", "synth", *map(str, gen3_files()), "--query", "aba", "--robot", "gen3",
                        "--policy", "articulated_inertia", "--no-compile", "--out", str(tmp_path / "bad")],
                       capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 2 and "NAME=VALUE" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "bad").exists()


# ---------------------------------------------------------------- articulated_inertia: cached

def test_cached_aba_equals_plain_aba_and_pinocchio(aba_plain, aba_cached, gen3_pin):
    data = gen3_pin.createData()
    for q, qd, tau in states(1900):
        aba_cached.update(q=q)
        got = aba_cached(q=q, qd=qd, tau=tau)["qdd"]
        assert_close(got, aba_plain(q=q, qd=qd, tau=tau)["qdd"], rtol=1e-12, atol=1e-12, what="cached vs plain ABA")
        assert_close(got, pin.aba(gen3_pin, data, q, qd, tau), rtol=1e-9, atol=1e-9, what="cached ABA vs Pinocchio")


def test_old_cache_uses_the_old_inertias(aba_plain, aba_cached):
    (q0, qd, tau), (q1, _, _) = list(states(1901, 2))
    aba_cached.update(q=q0)
    stale = aba_cached(q=q1, qd=qd, tau=tau)["qdd"]
    # the configuration-dependent part (poses, inertias, factorizations) is the one of q0 ...
    assert_close(stale, aba_plain(q=q0, qd=qd, tau=tau)["qdd"], rtol=1e-12, atol=1e-12, what="stale cache")
    # ... which is not the answer at q1; an update at q1 gives that one
    assert np.abs(stale - aba_plain(q=q1, qd=qd, tau=tau)["qdd"]).max() > 1e-3
    aba_cached.update(q=q1)
    assert_close(aba_cached(q=q1, qd=qd, tau=tau)["qdd"], aba_plain(q=q1, qd=qd, tau=tau)["qdd"],
                 rtol=1e-12, atol=1e-12, what="updated cache")


def test_cached_aba_split_follows_the_dependency_classes(aba_cached):
    ir = aba_cached.ir
    stage = {c["operator"]: set() for c in ir["closures"].values()}
    for c in ir["closures"].values():
        stage[c["operator"]].add(c["stage"])
    assert stage["aba_init_ia"] == stage["aba_factor"] == stage["aba_ia_to_parent"] == {"update"}
    assert stage["aba_init_bias"] == stage["aba_project_u"] == stage["aba_pa_to_parent"] == {"solve"}
    assert stage["aba_accel"] == stage["twist_outward"] == {"solve"}
    # the cache is what the update writes and the solve reads: inertias' factors, reduced inertias, poses
    cache = {v["quantity"] for v in ir["variables"].values() if v["role"] == "cache"}
    assert cache == {"articulated_inertia", "wrench", "scalar", "pose"}
    h = (aba_cached.directory / f"{aba_cached.name}.h").read_text()
    assert f"{aba_cached.name}_update(q, &cache)" in h and "lower rate" in h


def test_split_solver_needs_an_update_first():
    s = kinlog.synthesize(gen3_files(), query=QUERIES / "aba.jsonld", policies={"articulated_inertia": "cached"},
                          cache=True)
    fresh = type(s)(s.directory)
    with pytest.raises(RuntimeError):
        fresh(q=np.zeros(7), qd=np.zeros(7), tau=np.zeros(7))


def test_cached_aba_batch_shares_one_cache(aba_plain, aba_cached):
    (q, _, _), = list(states(1902, 1))
    r = rng(1903)
    QD, TAU = r.uniform(-2, 2, (5, 7)), r.uniform(-20, 20, (5, 7))
    aba_cached.update(q=q)
    got = aba_cached(q=np.tile(q, (5, 1)), qd=QD, tau=TAU)["qdd"]
    for k in range(5):
        assert_close(got[k], aba_plain(q=q, qd=QD[k], tau=TAU[k])["qdd"], rtol=1e-12, atol=1e-12, what="batch row")


# ---------------------------------------------------------------- kinematics: cached

def _twist_outputs(solver):
    return [("twist", v["frame"]) for v in solver.ir["variables"].values()
            if v["role"] == "output" and v["quantity"] == "twist"]


def test_cached_kinematics_rnea_reuses_the_poses(gen3_pin):
    plain = kinlog.synthesize(DATA / "gen3.urdf", query="rnea")
    cached = kinlog.synthesize(DATA / "gen3.urdf", query="rnea", policies={"kinematics": "cached"})
    assert {c["operator"] for c in cached.ir["closures"].values() if c["stage"] == "update"} <= \
        {"joint_pose", "pose_joint", "pose_compose"}
    data = gen3_pin.createData()
    for k, (q, qd, qdd) in enumerate(states(1910, 10)):
        cached.update(q=q)
        for qd2, qdd2 in ((qd, qdd), (qd[::-1], -qdd), (2 * qd, qdd + 1)):   # several evaluations at one q
            got = cached(q=q, qd=qd2, qdd=qdd2)["tau"]
            assert_close(got, plain(q=q, qd=qd2, qdd=qdd2)["tau"], rtol=1e-12, atol=1e-12, what="cached RNEA")
            assert_close(got, pin.rnea(gen3_pin, data, q, qd2, qdd2), rtol=1e-9, atol=1e-9, what="vs Pinocchio")


def test_cached_kinematics_fvk_twists():
    plain = kinlog.synthesize(DATA / "gen3.urdf", query="fvk")
    outputs = _twist_outputs(plain)
    plain = kinlog.synthesize(DATA / "gen3.urdf", query="fvk", outputs=outputs)
    cached = kinlog.synthesize(DATA / "gen3.urdf", query="fvk", outputs=outputs, policies={"kinematics": "cached"})
    for q, qd, _ in states(1911, 10):
        cached.update(q=q)
        a, b = cached(q=q, qd=qd), plain(q=q, qd=qd)
        for name in b:
            assert_close(a[name], b[name], rtol=1e-12, atol=1e-12, what=f"cached FVK {name}")


def test_cached_kinematics_pose_outputs_are_a_clear_error():
    # FVK's default outputs include the poses, which depend on q alone: they would be computed at the update
    with pytest.raises(KinlogError, match="update of a split solver"):
        kinlog.synthesize(DATA / "gen3.urdf", query="fvk", policies={"kinematics": "cached"})


# ---------------------------------------------------------------- constraint_solve

FULL = [("AccelerationConstraint", "link7", [1.0 if i == k else 0.0 for i in range(6)]) for k in range(6)]


def _constraint_space(model, data, q, qd, tau, A, beta, fext):
    """numpy: L = Jc M^-1 Jc^T and b with L nu = b, the free acceleration and M^-1 Jc^T (test_hybrid's KKT):
    rows A [linear; angular] on link7's true spatial acceleration, fext {joint: [force; torque]}."""
    pin.computeJointJacobians(model, data, q)
    Jc = A.T @ pin.getJointJacobian(model, data, 7, pin.LOCAL)
    pin.forwardKinematics(model, data, q, qd, np.zeros(model.nv))
    drift = data.a[7].vector
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    rhs = tau - pin.rnea(model, data, q, qd, np.zeros(model.nv))
    for j, w in fext.items():
        rhs = rhs + pin.getJointJacobian(model, data, j, pin.LOCAL).T @ w
    free = np.linalg.solve(M, rhs)
    MiJt = np.linalg.solve(M, Jc.T)
    return Jc @ MiJt, beta - A.T @ drift - Jc @ free, free, MiJt


@pytest.mark.parametrize("policy", ["damped(0.05)", "svd(1e-6)", "cholesky"])
def test_constraint_solve_policies_equal_numpy(policy, gen3_pin):
    s = kinlog.synthesize(gen3_files(), query=QUERIES / "achd.jsonld", policies={"constraint_solve": policy})
    data = gen3_pin.createData()
    A = np.zeros((6, 2))
    A[0, 0] = A[2, 1] = 1.0          # achd.jsonld's constraints, ordered by IRI: ee-x, ee-z
    fname = next(n for n in s.inputs if n.startswith("fext_"))
    method, param = pipeline.parse_policies({"constraint_solve": policy})["constraint_solve"]
    for i in range(20):
        r = rng(1920 + i)
        q, qd, tau = r.uniform(-np.pi, np.pi, 7), r.uniform(-2, 2, 7), r.uniform(-20, 20, 7)
        beta, w = r.uniform(-3, 3, 2), r.uniform(-10, 10, 6)
        L, b, free, MiJt = _constraint_space(gen3_pin, data, q, qd, tau, A, beta, {4: w})
        if method == "damped":
            nu = np.linalg.solve(L.T @ L + param ** 2 * np.eye(2), L.T @ b)
        elif method == "svd":
            nu = np.linalg.pinv(L, rcond=param)
            nu = nu @ b
        else:
            nu = np.linalg.solve(L, b)
        out = s(q=q, qd=qd, tau=tau, beta=beta, **{fname: w})
        assert type(out["solve_status"]) is float and out["solve_status"] == 0     # a scalar output
        assert_close(out["nu"], nu, rtol=1e-9, atol=1e-8, what=f"{policy} nu vs numpy")
        assert_close(out["qdd"], free + MiJt @ nu, rtol=1e-9, atol=1e-8, what=f"{policy} qdd vs numpy")


def test_cholesky_reports_a_singular_configuration(gen3_pin, tmp_path):
    from test_hybrid import _query
    query = _query(tmp_path, "full", FULL)         # a full Cartesian constraint on the stretched arm
    chol = kinlog.synthesize(gen3_files(), query=query, policies={"constraint_solve": "cholesky"})
    svd = kinlog.synthesize(gen3_files(), query=query, policies={"constraint_solve": "svd(1e-8)"})
    aba = kinlog.synthesize(gen3_files(), query=QUERIES / "aba.jsonld")
    assert "solve_status" in (chol.directory / f"{chol.name}.h").read_text()
    data = gen3_pin.createData()
    q, qd, tau, beta = np.zeros(7), np.zeros(7), rng(1930).uniform(-5, 5, 7), rng(1931).uniform(-1, 1, 6)
    out = chol(q=q, qd=qd, tau=tau, beta=beta)
    assert out["solve_status"] > 0                     # which pivot failed
    assert np.all(np.isfinite(out["qdd"])) and np.all(out["nu"] == 0)
    assert_close(out["qdd"], aba(q=q, qd=qd, tau=tau)["qdd"], rtol=1e-12, atol=1e-12, what="unconstrained motion")
    # the truncated SVD answers at the singularity, and counts what it cut
    A = np.eye(6)
    L, b, free, MiJt = _constraint_space(gen3_pin, data, q, qd, tau, A, beta, {})
    assert np.linalg.matrix_rank(L, tol=1e-8 * np.abs(L).max()) < 6
    out = svd(q=q, qd=qd, tau=tau, beta=beta)
    nu = np.linalg.pinv(L, rcond=1e-8) @ b
    assert out["solve_status"] == 6 - np.linalg.matrix_rank(L, tol=1e-8 * np.linalg.norm(L, 2))
    assert_close(out["nu"], nu, rtol=1e-7, atol=1e-7, what="svd nu at the singularity vs numpy")
    assert_close(out["qdd"], free + MiJt @ nu, rtol=1e-7, atol=1e-7, what="svd qdd at the singularity")
    # away from it, cholesky solves as the default does
    q = rng(1932).uniform(-1, 1, 7)
    out = chol(q=q, qd=qd, tau=tau, beta=beta)
    L, b, free, MiJt = _constraint_space(gen3_pin, data, q, qd, tau, A, beta, {})
    assert out["solve_status"] == 0
    assert_close(out["nu"], np.linalg.solve(L, b), rtol=1e-8, atol=1e-8, what="cholesky away from the singularity")


def test_damped_needs_its_parameter():
    with pytest.raises(KinlogError, match="needs a parameter"):
        pipeline.synthesize(gen3_files(), QUERIES / "achd.jsonld", robot="gen3", validate_models=False,
                            policies={"constraint_solve": "damped"})


# ---------------------------------------------------------------- the hybrid-dynamics header names its drivers

def test_hd_header_names_every_beta_nu_and_fext_entry():
    syn = pipeline.synthesize(gen3_files(), QUERIES / "achd.jsonld", robot="gen3", validate_models=False)
    h = syn.files["gen3_achd.h"]
    query = json.loads((QUERIES / "achd.jsonld").read_text())
    base = query["@context"][1]["q"]
    # the query lists ee-z before ee-x; the constraints are ordered by IRI, and the header says so
    assert [d for d in query["@graph"][0]["driver"] if "ee-" in d] == ["q:achd-ee-z", "q:achd-ee-x"]
    for arr in ("beta", "nu"):
        assert f" *   {arr}[0]: " in h and f"<{base}achd-ee-x> on frame <" in h
        line0 = next(line for line in h.splitlines() if line.startswith(f" *   {arr}[0]: "))
        line1 = next(line for line in h.splitlines() if line.startswith(f" *   {arr}[1]: "))
        assert f"<{base}achd-ee-x>" in line0 and "row [1, 0, 0, 0, 0, 0] ([linear; angular]" in line0
        assert f"<{base}achd-ee-z>" in line1 and "row [0, 0, 1, 0, 0, 0] ([linear; angular]" in line1
        assert "link7-root>" in line0 and "spatial acceleration" in line0
    fext = next(line for line in h.splitlines() if line.startswith(" *   fext_") and "external wrench" in line)
    assert f"<{base}achd-push-link4>" in fext and "link4-root>" in fext


# ---------------------------------------------------------------- parameters: runtime

def _params_for(solver, model, rnd):
    """Random other inertias for every segment and another base acceleration: kinlog's params array
    and Pinocchio's model with the same values (segment linkK <-> Pinocchio joint K on the Gen3)."""
    params = solver.default_params()
    model = model.copy()
    for m in solver.parameters["members"]:
        off, size = m["offset"], m["size"]
        if m["quantity"] == "acceleration":
            g = rnd.uniform(-3, 3, 3) + np.array([0, 0, -9.81])
            model.gravity = pin.Motion(g, np.zeros(3))
            params[off:off + 6] = np.concatenate([-g, np.zeros(3)])       # [linear; angular]
            continue
        k = int(m["term"].split("/link")[-1].split("/")[0])           # inertia(".../link/linkK/root")
        assert model.names[k] == f"joint{k}"
        mass, c = rnd.uniform(0.5, 3.0), rnd.uniform(-0.1, 0.1, 3)
        B = rnd.uniform(-0.02, 0.02, (3, 3))
        Ic = B @ B.T + 0.01 * np.eye(3)
        model.inertias[k] = pin.Inertia(mass, c, Ic)
        I0 = Ic + mass * (c @ c * np.eye(3) - np.outer(c, c))        # about the segment frame's origin
        params[off:off + size] = np.concatenate([I0.ravel(), mass * c, [mass]])
    return params, model


@pytest.mark.parametrize("query", ["rnea", "aba"])
def test_runtime_parameters(query, gen3_pin):
    folded = kinlog.synthesize(DATA / "gen3.urdf", query=query)
    runtime = kinlog.synthesize(DATA / "gen3.urdf", query=query, policies={"parameters": "runtime"})
    assert "params" in runtime.inputs and "static const double K_inertia" not in \
        (runtime.directory / f"{runtime.name}.c").read_text().split("_default_params")[0]
    h = (runtime.directory / f"{runtime.name}.h").read_text()
    assert f"void {runtime.name}_default_params(double params[" in h
    default = runtime.default_params()
    third = "qdd" if query == "rnea" else "tau"
    for k, (q, qd, x) in enumerate(states(1940, 10)):
        ins = {"q": q, "qd": qd, third: x}
        out = runtime(params=default, **ins)
        ref = folded(**ins)
        for name in ref:
            assert_close(out[name], ref[name], rtol=1e-12, atol=1e-12, what=f"runtime {query} with default params")
        params, model = _params_for(runtime, gen3_pin, rng(1950 + k))
        data = model.createData()
        got = runtime(params=params, **ins)
        expected = pin.rnea(model, data, q, qd, x) if query == "rnea" else pin.aba(model, data, q, qd, x)
        assert_close(got["tau" if query == "rnea" else "qdd"], expected, rtol=1e-9, atol=1e-9,
                     what=f"runtime {query} with other inertias vs Pinocchio")
        assert np.abs(got["tau" if query == "rnea" else "qdd"] - ref["tau" if query == "rnea" else "qdd"]).max() > 1e-6


def test_cached_hybrid_dynamics_equals_default(gen3_pin):
    plain = kinlog.synthesize(gen3_files(), query=QUERIES / "achd.jsonld")
    cached = kinlog.synthesize(gen3_files(), query=QUERIES / "achd.jsonld", policies={"articulated_inertia": "cached"})
    update_ops = {c["operator"] for c in cached.ir["closures"].values() if c["stage"] == "update"}
    assert {"aba_factor", "constraint_coupling"} <= update_ops          # inertias and the constraint matrix
    assert "constraint_solve" not in update_ops and "constraint_energy" not in update_ops
    r = rng(1960)
    for _ in range(10):
        ins = {n: r.uniform(-2, 2, size) for n, size in plain._sizes}
        cached.update(q=ins["q"])
        a, b = cached(**ins), plain(**ins)
        for name in b:
            assert_close(a[name], b[name], rtol=1e-12, atol=1e-12, what=f"cached HD {name}")


def test_cached_aba_with_runtime_parameters(aba_plain):
    s = kinlog.synthesize(gen3_files(), query=QUERIES / "aba.jsonld",
                          policies={"articulated_inertia": "cached", "parameters": "runtime"})
    assert s.update_inputs == ["q", "params"]        # the inertias are read at the update
    p = s.default_params()
    for q, qd, tau in states(1961, 5):
        s.update(q=q, params=p)
        assert_close(s(q=q, qd=qd, tau=tau, params=p)["qdd"], aba_plain(q=q, qd=qd, tau=tau)["qdd"],
                     rtol=1e-12, atol=1e-12, what="cached ABA with runtime parameters")


# ---------------------------------------------------------------- proof bundles

def test_policy_proofs_verify(tmp_path):
    from kinlog.datalog.checker import check_bundle
    syn = pipeline.synthesize(gen3_files(), QUERIES / "achd.jsonld", robot="gen3", validate_models=False,
                              policies={"articulated_inertia": "cached", "parameters": "runtime",
                                        "constraint_solve": "svd(1e-9)"})
    pipeline.write_outputs(syn, tmp_path / "hd", compile_lib=False, proofs=True)
    ok, failures, _ = check_bundle(str(tmp_path / "hd" / "proofs"), [str(ROOT / "rules")])
    assert ok, failures
    roles = {v["role"] for v in syn.ir["variables"].values()}
    assert {"cache", "parameter"} <= roles
    assert all(any(d.startswith("stage(") for d in c["derived_from"]) for c in syn.ir["closures"].values())


def test_case_study_proofs_verify_with_the_extension_rules(tmp_path):
    from kinlog.datalog.checker import check_bundle
    from kinlog.extensions import pipeline as ext
    syn = ext.case_study(logger=True)
    pipeline.write_outputs(syn, tmp_path / "control", compile_lib=False, proofs=True)
    bundle = str(tmp_path / "control" / "proofs")
    ok, failures, _ = check_bundle(bundle, [str(ROOT / "rules"), str(ROOT / "extensions" / "rules")])
    assert ok, failures
    ok, failures, _ = check_bundle(bundle, [str(ROOT / "rules")])      # the extension's rules are part of it
    assert not ok and any("ext_damping.lp" in f for f in failures)


def test_fourbar_constraint_solve_policies():
    """The planar four-bar's cut gives 5 constraints on a 3-DoF tree: L is singular everywhere (the
    in-plane constraints are redundant). cholesky says so; svd gives the unique accelerations, as the
    default's least squares and a KKT solve do; damped approaches them as lambda -> 0."""
    from test_loops import FOURBAR, _files
    files, query = _files("fourbar"), FOURBAR / "queries" / "fd.jsonld"
    default = kinlog.synthesize(files, query=query, robot="fourbar")
    svd = kinlog.synthesize(files, query=query, robot="fourbar", policies={"constraint_solve": "svd(1e-9)"})
    chol = kinlog.synthesize(files, query=query, robot="fourbar", policies={"constraint_solve": "cholesky"})
    damped = kinlog.synthesize(files, query=query, robot="fourbar", policies={"constraint_solve": "damped(1e-6)"})
    from test_loops import _consistent_state, _constraint, _pin_fourbar
    m, fo, fw = _pin_fourbar()
    d = m.createData()
    pin_index = {"ja": (0, 1.0), "jb": (1, 1.0), "jd": (2, -1.0)}
    to_kl = lambda x: np.array([pin_index[j][1] * x[pin_index[j][0]] for j in default.joints])   # noqa: E731
    for i in range(10):
        q, r = _consistent_state(i)
        Jc0, _ = _constraint(m, d, q, np.zeros(3), fo, fw)
        v = np.linalg.svd(Jc0)[2][-1] * r.uniform(-3, 3)
        ins = {"q": to_kl(q), "qd": to_kl(v), "tau": to_kl(r.uniform(-5, 5, 3))}
        ref = default(**ins)["qdd"]
        out = svd(**ins)
        assert out["solve_status"] >= 2                  # the redundant in-plane constraints are cut
        assert_close(out["qdd"], ref, rtol=1e-7, atol=1e-7, what="four-bar svd vs least squares")
        out = chol(**ins)
        assert out["solve_status"] > 0 and np.all(np.isfinite(out["qdd"]))
        assert_close(damped(**ins)["qdd"], ref, rtol=1e-4, atol=1e-4, what="four-bar damped")
