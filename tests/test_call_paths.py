"""One argument check for both ways a solver is called: the compiled entry point (kinlog/native/call.c)
and ctypes (kinlog/api.py, for split solvers, solvers with more than 64 inputs, or no Python headers)
refuse the same calls with the same error and message, accept the same inputs with the same answers,
and a batch of zero rows gives (0, n) arrays without calling C."""
import numpy as np
import pytest

import kinlog
from kinlog.base.errors import CallError, ShapeError

from conftest import assert_close

URDF = """<robot name="calls">
  <link name="base"/>
  <link name="a"><inertial><mass value="1.2"/><origin xyz="0.1 0 0.3"/>
    <inertia ixx="0.05" iyy="0.06" izz="0.02" ixy="0.001" ixz="0" iyz="0.002"/></inertial></link>
  <link name="b"><inertial><mass value="0.8"/><origin xyz="0 0.05 0.25"/>
    <inertia ixx="0.03" iyy="0.02" izz="0.01" ixy="0" ixz="0.001" iyz="0"/></inertial></link>
  <joint name="hip" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="5"/></joint>
  <joint name="knee" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.6"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="5"/></joint>
</robot>
"""


@pytest.fixture(scope="module")
def urdf(tmp_path_factory):
    p = tmp_path_factory.mktemp("calls") / "calls.urdf"
    p.write_text(URDF)
    return p


@pytest.fixture(scope="module")
def rnea(urdf, private_cache):
    s = kinlog.synthesize(urdf, query="rnea")
    assert type(s._call).__name__ == "Caller"          # the compiled path; s._ctypes_call is the other
    return s


@pytest.fixture(scope="module")
def split(urdf, private_cache):
    """A split ABA solver: called through ctypes only (it passes its cache to C)."""
    return kinlog.synthesize(urdf, query="aba", policies={"articulated_inertia": "cached"})


@pytest.fixture(scope="module")
def pin_model(urdf):
    import pinocchio as pin
    return pin.buildModelFromUrdf(str(urdf))


def outcome(f, args, kw):
    try:
        return {k: v.tolist() for k, v in f(*args, **kw).items()}
    except (CallError, ShapeError) as e:
        return type(e), str(e)


ok = np.array([0.3, -0.2])
BAD = {   # name: (positional inputs, keyword inputs, error type, message after "calls_rnea")
    "threads=0": ((), dict(q=ok, qd=ok, qdd=ok, threads=0), ShapeError, ": threads must be at least 1, got 0"),
    "threads=-1": ((), dict(q=ok, qd=ok, qdd=ok, threads=-1), ShapeError, ": threads must be at least 1, got -1"),
    "threads='2'": ((), dict(q=ok, qd=ok, qdd=ok, threads="2"), CallError, ": threads must be an integer, not str '2'"),
    "threads=1.5": ((), dict(q=ok, qd=ok, qdd=ok, threads=1.5), CallError,
                    ": threads must be an integer, not float 1.5"),
    "threads=True": ((), dict(q=ok, qd=ok, qdd=ok, threads=True), CallError,
                     ": threads must be an integer, not bool True"),
    "given twice": ((ok,), dict(q=ok, qd=ok, qdd=ok), CallError, ": q given twice"),
    "too many": ((ok, ok, ok, ok), {}, CallError, " takes at most 3 inputs in order, got 4"),
    "unknown": ((), dict(q=ok, qd=ok, qdd=ok, tau=ok), CallError,
                " takes the inputs ('q', 'qd', 'qdd') (and threads=); not 'tau'"),
    "missing": ((), dict(q=ok, qd=ok), CallError, " needs input qdd (2 values, or (N, 2) for a batch)"),
    "float128": ((), dict(q=ok.astype(np.longdouble), qd=ok, qdd=ok), CallError,
                 ": q must hold real numbers (float64), not dtype float128"),
    "complex": ((), dict(q=ok, qd=ok.astype(complex), qdd=ok), CallError,
                ": qd must hold real numbers (float64), not dtype complex128"),
    "object": ((), dict(q=ok, qd=ok, qdd=ok.astype(object)), CallError,
               ": qdd must hold real numbers (float64), not dtype object"),
    "strings": ((), dict(q=["1", "2"], qd=ok, qdd=ok), CallError,
                ": q must hold real numbers (float64), not dtype <U1"),
    "complex list": ((), dict(q=[1j, 0.0], qd=ok, qdd=ok), CallError,
                     ": q must hold real numbers (float64), not dtype complex128"),
    "a scalar": ((), dict(q=1.0, qd=ok, qdd=ok), ShapeError, ": q has shape (), expected (2,) or (N, 2)"),
    "wrong size": ((), dict(q=np.zeros(3), qd=ok, qdd=ok), ShapeError, ": q has shape (3,), expected (2,) or (N, 2)"),
    "rows differ": ((), dict(q=np.zeros((3, 2)), qd=np.zeros((2, 2)), qdd=np.zeros((3, 2))), ShapeError,
                    ": qd has 2 rows but q has 3 (-1: one state); all inputs are one state or all a batch of "
                    "the same N"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_both_paths_refuse_alike(rnea, case):
    args, kw, error, message = BAD[case]
    want = (error, "calls_rnea" + message)
    assert outcome(rnea, args, kw) == want
    assert outcome(rnea._ctypes_call, args, kw) == want


@pytest.mark.parametrize("case", ["threads=0", "threads='2'", "given twice", "float128", "object"])
def test_a_split_solver_refuses_alike(split, case):
    split.update(q=ok)
    args, kw, error, message = BAD[case]
    kw = {("tau" if k == "qdd" else k): v for k, v in kw.items()}      # ABA takes tau for qdd
    assert outcome(split, args, kw) == (error, "calls_aba" + message.replace("qdd", "tau"))


def test_accepted_inputs_give_the_same_answers(rnea, pin_model):
    import pinocchio as pin
    data = pin_model.createData()
    for q, qd, qdd in [(np.array([1, 2], dtype=np.uint64), np.array([0.5, 1.5], dtype=np.float16), [1, -1]),
                       (np.array([0.25, -0.5], dtype=np.float32), [True, False], np.array([2, -3], dtype=np.int8))]:
        want = pin.rnea(pin_model, data, np.asarray(q, float), np.asarray(qd, float), np.asarray(qdd, float))
        for call in (rnea, rnea._ctypes_call):
            assert_close(call(q=q, qd=qd, qdd=qdd, threads=np.int64(2))["tau"], want, what="tau")


def test_a_zero_row_batch_gives_empty_arrays_without_calling_c(rnea, split, monkeypatch):
    empty = np.zeros((0, 2))
    for call in (rnea, rnea._ctypes_call):
        out = call(q=empty, qd=empty, qdd=empty, threads=3)
        assert {k: v.shape for k, v in out.items()} == {"tau": (0, 2)}

    def not_called(*a):
        raise AssertionError("C was called for an empty batch")
    monkeypatch.setattr(rnea, "_ffi", not_called)
    assert rnea._ctypes_call(q=empty, qd=empty, qdd=empty)["tau"].shape == (0, 2)
    split.update(q=ok)
    monkeypatch.setattr(split, "_ffi", not_called)
    assert {k: v.shape for k, v in split(q=empty, qd=empty, tau=empty).items()} == {"qdd": (0, 2)}


def test_batches_and_threads_agree_on_both_paths(rnea, pin_model):
    import pinocchio as pin
    r = np.random.default_rng(5)
    Q, QD, QDD = (r.uniform(-2, 2, (7, 2)) for _ in range(3))
    data = pin_model.createData()
    want = np.array([pin.rnea(pin_model, data, q, qd, qdd) for q, qd, qdd in zip(Q, QD, QDD)])
    for call in (rnea, rnea._ctypes_call):
        for threads in (None, 1, 3, 100):
            assert_close(call(Q, QD, QDD, threads=threads)["tau"], want, what="tau")
