"""Calling a solver from Python: the compiled entry point (kinlog/native/call.c), batches that equal
their rows, threads, any array layout, and errors that name the input and the shape it needs."""
import numpy as np
import pytest

import kinlog
from kinlog import native

from conftest import DATA, assert_close, rng


@pytest.fixture(scope="module")
def rnea(private_cache):
    return kinlog.synthesize(DATA / "gen3.urdf", query="rnea")


@pytest.fixture(scope="module")
def fpk(private_cache):
    return kinlog.synthesize(DATA / "gen3.urdf", query="fpk")


def _states(n, nj, seed=1):
    r = rng(seed)
    return [r.uniform(-2, 2, (n, nj)) for _ in range(3)]


def test_calls_go_through_the_compiled_entry_point(rnea):
    assert native.module() is not None, "the compiled entry point was not built"
    assert type(rnea._call).__name__ == "Caller"


def test_single_call_matches_pinocchio(rnea, gen3_pin):
    import pinocchio as pin
    data = gen3_pin.createData()
    Q, QD, QDD = _states(5, len(rnea.joints))
    for q, qd, qdd in zip(Q, QD, QDD):
        assert_close(rnea(q=q, qd=qd, qdd=qdd)["tau"], pin.rnea(gen3_pin, data, q, qd, qdd), what="tau")


def test_batch_rows_equal_single_calls_and_threads_agree(rnea):
    Q, QD, QDD = _states(101, len(rnea.joints))
    batch = rnea(q=Q, qd=QD, qdd=QDD)["tau"]
    assert batch.shape == (101, len(rnea.joints))
    for k in (0, 50, 100):
        np.testing.assert_array_equal(batch[k], rnea(q=Q[k], qd=QD[k], qdd=QDD[k])["tau"])
    for threads in (2, 3, 64):
        np.testing.assert_array_equal(rnea(q=Q, qd=QD, qdd=QDD, threads=threads)["tau"], batch)


def test_positional_inputs_in_solver_order(rnea):
    Q, QD, QDD = _states(3, len(rnea.joints))
    assert rnea.inputs == ["q", "qd", "qdd"]
    np.testing.assert_array_equal(rnea(Q, QD, QDD)["tau"], rnea(q=Q, qd=QD, qdd=QDD)["tau"])
    np.testing.assert_array_equal(rnea(Q, QD, qdd=QDD)["tau"], rnea(q=Q, qd=QD, qdd=QDD)["tau"])


def test_any_layout_and_real_dtype_is_accepted(rnea):
    nj = len(rnea.joints)
    Q, QD, QDD = _states(8, nj)
    want = rnea(q=Q, qd=QD, qdd=QDD)["tau"]
    fortran = [np.asfortranarray(a) for a in (Q, QD, QDD)]
    np.testing.assert_array_equal(rnea(q=fortran[0], qd=fortran[1], qdd=fortran[2])["tau"], want)
    wide = [np.repeat(a, 2, axis=1)[:, ::2] for a in (Q, QD, QDD)]       # strided views
    assert not wide[0].flags.c_contiguous
    np.testing.assert_array_equal(rnea(q=wide[0], qd=wide[1], qdd=wide[2])["tau"], want)
    np.testing.assert_array_equal(rnea(q=list(Q[0]), qd=tuple(QD[0]), qdd=QDD[0])["tau"], want[0])
    ints = np.arange(nj)
    np.testing.assert_array_equal(rnea(q=ints, qd=ints, qdd=ints)["tau"],
                                  rnea(q=ints.astype(float), qd=ints.astype(float), qdd=ints.astype(float))["tau"])


def test_wrong_shapes_and_dtypes_name_the_input(rnea):
    nj = len(rnea.joints)
    ok = np.zeros(nj)
    with pytest.raises(ValueError, match=rf"gen3_rnea: qd has shape \(3,\), expected \({nj},\) or \(N, {nj}\)"):
        rnea(q=ok, qd=np.zeros(3), qdd=ok)
    with pytest.raises(ValueError, match=rf"qdd has shape \(2, 3, {nj}\)"):
        rnea(q=ok, qd=ok, qdd=np.zeros((2, 3, nj)))
    with pytest.raises(TypeError, match=r"gen3_rnea: q must hold real numbers \(float64\), not dtype"):
        rnea(q=ok.astype(complex), qd=ok, qdd=ok)
    with pytest.raises(TypeError, match=r"gen3_rnea: q must hold real numbers \(float64\), not dtype <U1"):
        rnea(q=["a"] * nj, qd=ok, qdd=ok)
    with pytest.raises(TypeError, match=r"gen3_rnea: q must be an array of real numbers of shape"):
        rnea(q=[[1.0], [1.0, 2.0]], qd=ok, qdd=ok)
    with pytest.raises(TypeError, match=rf"gen3_rnea needs input qdd \({nj} values"):
        rnea(q=ok, qd=ok)
    with pytest.raises(TypeError, match=r"takes the inputs \('q', 'qd', 'qdd'\) \(and threads=\); not 'tau'"):
        rnea(q=ok, qd=ok, qdd=ok, tau=ok)
    with pytest.raises(ValueError, match=r"qd has 4 rows but q has 3"):
        rnea(q=np.zeros((3, nj)), qd=np.zeros((4, nj)), qdd=np.zeros((3, nj)))
    with pytest.raises(ValueError, match=r"qd has -1 rows but q has 3"):
        rnea(q=np.zeros((3, nj)), qd=ok, qdd=np.zeros((3, nj)))
    with pytest.raises(ValueError, match="threads must be at least 1"):
        rnea(q=ok, qd=ok, qdd=ok, threads=0)


def test_several_outputs_split_by_name_in_batches(fpk):
    nj = len(fpk.joints)
    Q = rng(3).uniform(-3, 3, (4, nj))
    batch = fpk(q=Q)
    assert set(batch) == set(fpk.outputs) and len(batch) > 1
    for name, o in fpk.outputs.items():
        assert batch[name].shape == (4, *o["shape"])
        for k in range(4):
            np.testing.assert_array_equal(batch[name][k], fpk(q=Q[k])[name])


def test_ctypes_fallback_gives_the_same_answers(rnea, fpk):
    """Where Python's headers are missing the same calls go through ctypes (one warning says so)."""
    Q, QD, QDD = _states(6, len(rnea.joints))
    for k in (None, 2):
        got = rnea._ctypes_call(q=Q if k is None else Q[k], qd=QD if k is None else QD[k],
                                qdd=QDD if k is None else QDD[k])["tau"]
        want = rnea(q=Q if k is None else Q[k], qd=QD if k is None else QD[k], qdd=QDD if k is None else QDD[k])["tau"]
        np.testing.assert_array_equal(got, want)
    for name, value in fpk._ctypes_call(q=Q[:, :len(fpk.joints)]).items():
        np.testing.assert_array_equal(value, fpk(q=Q[:, :len(fpk.joints)])[name])
    with pytest.raises(ValueError, match=r"qd has shape \(3,\)"):
        rnea._ctypes_call(q=Q[0], qd=np.zeros(3), qdd=QDD[0])
