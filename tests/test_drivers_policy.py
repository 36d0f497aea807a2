"""Policy drivers: final | eager (rules/policy_drivers.lp): where a motion driver's contribution
enters the hybrid-dynamics sweeps. final (the default) propagates each external wrench on its own and
joins it to the joint accelerations in the final sweep; eager takes it off its segment's bias force in
the outward sweep. Both give the same accelerations (1e-10) and Pinocchio's aba with f_ext; the IR shows
where each driver enters."""
import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import QUERIES, ROOT, assert_close, gen3_files, rng
from kinlog import pipeline
from test_hybrid import _kkt, _query

N = 100


@pytest.fixture(scope="module")
def achd():
    return {p: kinlog.synthesize(gen3_files(), query=QUERIES / "achd.jsonld", policies={"drivers": p})
            for p in ("final", "eager")}


def _inputs(solver, r):
    q, qd, tau = r.uniform(-np.pi, np.pi, 7), r.uniform(-2, 2, 7), r.uniform(-20, 20, 7)
    fname = next(n for n in solver.inputs if n.startswith("fext_"))
    return {"q": q, "qd": qd, "tau": tau, "beta": r.uniform(-3, 3, 2), fname: r.uniform(-10, 10, 6)}


def test_eager_and_final_give_the_same_accelerations(achd):
    for i in range(N):
        kw = _inputs(achd["final"], rng(19000 + i))
        a, b = achd["final"](**kw), achd["eager"](**kw)
        scale = max(1.0, np.abs(a["qdd"]).max())
        assert_close(b["qdd"], a["qdd"], rtol=1e-10, atol=1e-10 * scale, what=f"qdd state {i}")
        assert_close(b["nu"], a["nu"], rtol=1e-10, atol=1e-10 * max(1.0, np.abs(a["nu"]).max()), what="nu")


def test_eager_against_the_kkt_oracle(achd, gen3_pin):
    """eager on its own against the independent constrained dynamics (test_hybrid's numpy KKT solve)."""
    data = gen3_pin.createData()
    f7, f4 = gen3_pin.getFrameId("link7"), gen3_pin.getFrameId("link4")
    rows = [(f7, np.eye(6)[0], False), (f7, np.eye(6)[2], False)]     # achd.jsonld's ee-x, ee-z (by IRI)
    fname = next(n for n in achd["eager"].inputs if n.startswith("fext_"))
    checked = 0
    for i in range(N):
        kw = _inputs(achd["eager"], rng(19500 + i))
        qdd, nu, Jc = _kkt(gen3_pin, data, kw["q"], kw["qd"], kw["tau"], rows, kw["beta"], {f4: kw[fname]})
        if np.linalg.cond(Jc @ Jc.T) > 1e8:
            continue
        out = achd["eager"](**kw)
        assert_close(out["qdd"], qdd, rtol=1e-9, atol=1e-8, what="eager qdd vs KKT")
        checked += 1
    assert checked > N // 2


def test_eager_external_wrenches_equal_pinocchio(gen3_pin, tmp_path):
    hd = kinlog.synthesize(gen3_files(), query=_query(
        tmp_path, "hd-eager", [("ExternalWrench", "link3", None), ("ExternalWrench", "link5", None)]),
        policies={"drivers": "eager"})
    data = gen3_pin.createData()
    names = sorted(n for n in hd.inputs if n.startswith("fext_"))
    for i in range(N):
        r = rng(19700 + i)
        q, qd, tau = r.uniform(-np.pi, np.pi, 7), r.uniform(-2, 2, 7), r.uniform(-20, 20, 7)
        w3, w5 = r.uniform(-10, 10, 6), r.uniform(-10, 10, 6)
        f = [pin.Force.Zero() for _ in range(gen3_pin.njoints)]
        f[3], f[5] = pin.Force(w3), pin.Force(w5)
        assert_close(hd(q=q, qd=qd, tau=tau, **{names[0]: w3, names[1]: w5})["qdd"],
                     pin.aba(gen3_pin, data, q, qd, tau, f), rtol=1e-9, atol=1e-9, what="eager HD vs aba f_ext")


def _entering(ir, driver):
    """The closures that read the driver's wrench in its segment (fseg, which the input fext becomes:
    rules/external.lp) or its propagated force d(driver, R), with their sweep (1 outward, 2 inward, 3
    final) and the variable they write."""
    fext = next(n for n, v in ir["variables"].items() if v["role"] == "input" and v["term"] == f'fext("{driver}")')
    fseg = next(n for n, v in ir["variables"].items() if v["term"] == f'fseg("{driver}")')
    assert [c["writes"] for c in ir["closures"].values() if fext in c["reads"]] == [[fseg]]
    props = {n for n, v in ir["variables"].items() if v["term"].startswith(f'd("{driver}"')} | {fseg}
    return [(c["operator"], c["order"][0], c["writes"]) for c in ir["closures"].values()
            if set(c["reads"]) & props]


def test_the_ir_shows_where_each_driver_enters(achd):
    driver = "https://w3id.org/kinlog/queries/kinova-gen3/achd-push-link4"
    eager = _entering(achd["eager"].ir, driver)
    # eager: one step, outward, onto link4's bias force
    assert [(op, sweep) for op, sweep, _w in eager] == [("wrench_subtract", 1)], eager
    assert achd["eager"].ir["variables"][eager[0][2][0]]["term"].startswith("pa(")
    final = _entering(achd["final"].ir, driver)
    # final: projected at link4 and at each of its three moving ancestors, inward, carried to each parent
    assert {op for op, _s, _w in final} == {"joint_project", "driver_to_parent"}
    assert {s for _o, s, _w in final} == {2}
    assert sum(op == "joint_project" for op, _s, _w in final) == 4
    ops_final = {c["operator"] for c in achd["final"].ir["closures"].values()}
    assert "add_scalar" in ops_final           # ut(R) += sd(I, R): joins qdd in the final sweep via ut


def test_default_is_final():
    plain = pipeline.synthesize(gen3_files(), QUERIES / "achd.jsonld", robot="gen3", validate_models=False)
    final = pipeline.synthesize(gen3_files(), QUERIES / "achd.jsonld", robot="gen3", validate_models=False,
                                policies={"drivers": "final"})
    assert plain.files["gen3_achd.c"] == final.files["gen3_achd.c"]


def test_eager_with_cached_articulated_inertia(achd):
    split = kinlog.synthesize(gen3_files(), query=QUERIES / "achd.jsonld",
                              policies={"drivers": "eager", "articulated_inertia": "cached"})
    for i in range(20):
        kw = _inputs(achd["final"], rng(19900 + i))
        split.update(q=kw["q"])
        assert_close(split(**kw)["qdd"], achd["final"](**kw)["qdd"], rtol=1e-10,
                     atol=1e-10 * max(1.0, np.abs(achd["final"](**kw)["qdd"]).max()), what="eager + cached")


def test_eager_proofs_verify(tmp_path):
    from kinlog.datalog.checker import check_bundle
    syn = pipeline.synthesize(gen3_files(), QUERIES / "achd.jsonld", robot="gen3", validate_models=False,
                              policies={"drivers": "eager"})
    pipeline.write_outputs(syn, tmp_path / "hd", compile_lib=False, proofs=True)
    ok, failures, _ = check_bundle(str(tmp_path / "hd" / "proofs"), [str(ROOT / "rules")])
    assert ok, failures[:5]
