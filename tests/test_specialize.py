"""Scalar specialization (codegen/scalar.py, rules/scalar/specialize.lp, policy specialize): the default
solvers are straight-line scalar C with what synthesis knows folded; they compute what the dense kernels
compute.

The default path is covered against Pinocchio by every oracle test, and here explicitly (UR5 and Panda
RNEA, CRBA, ABA, Panda's derivatives, each checked to be scalar); also: the specialized solver against the
dense one (policy specialize=kernels), the tracer's programs against the C kernels they record, the
folding rules on small programs, what the folding must find in a real model (a leaf's articulated
inertia is a constant, so its 1/D is), and the proof bundle of the classes."""
import ctypes
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

import kinlog
from kinlog.codegen import scalar

from conftest import DATA, assert_close, rng

ROOT = Path(__file__).resolve().parent.parent
SO = ROOT / "build" / "dyn2b" / "libdyn2b.so"
needs_cxx = pytest.mark.skipif(shutil.which(scalar.cxx()) is None, reason="no C++ compiler to trace with")
needs_clang = pytest.mark.skipif("clang" not in scalar.compiler_id(scalar.cxx()),
                                 reason="traces are not compiled with clang (no precompiled prelude)")


def _states(n, nj, seed=3):
    g = rng(seed)
    return g.uniform(-3, 3, (n, nj)), g.uniform(-2, 2, (n, nj)), g.uniform(-2, 2, (n, nj))


def _source(solver):
    return (Path(solver.directory) / f"{solver.name}.c").read_text()


@pytest.fixture(scope="module")
def solvers(private_cache):
    return {(q, p): kinlog.synthesize(DATA / "gen3.urdf", query=q, policies={"specialize": p})
            for q in ("rnea", "aba") for p in ("scalar", "kernels")}


@needs_cxx
def test_default_solver_is_scalar_and_readable(solvers, private_cache):
    default = kinlog.synthesize(DATA / "gen3.urdf", query="aba")
    text = _source(default)
    assert text == _source(solvers[("aba", "scalar")])
    # no dense kernel is called: only the joint angles' cos/sin
    assert set(re.findall(r"\bdyn2b_\w+(?=\()", text)) <= {"dyn2b_sincos", "dyn2b_sincos2"}
    # each block names its closure (the IR's, so its proof)
    closures = set(re.findall(r"/\* \d+: (\w+) \*/", text))
    assert closures and closures <= set(default.ir["closures"])
    assert "dyn2b_aba_reduce" in _source(solvers[("aba", "kernels")])


@needs_cxx
@pytest.mark.parametrize("query,inputs,output", [("rnea", ("q", "qd", "qdd"), "tau"),
                                                  ("aba", ("q", "qd", "tau"), "qdd")])
def test_scalar_equals_dense_kernels(solvers, query, inputs, output):
    s, d = solvers[(query, "scalar")], solvers[(query, "kernels")]
    X = dict(zip(inputs, _states(200, len(s.joints))))
    assert_close(s(**X)[output], d(**X)[output], rtol=1e-13, atol=1e-13, what=f"{query} scalar vs kernels")


@needs_cxx
def test_leaf_articulated_inertia_is_constant(solvers):
    """A leaf's articulated inertia is its rigid-body inertia, a model constant: its U, D and 1/D are
    folded, so its projection computes u = tau - S^T pA alone (no division); a joint with children
    divides by its D at run time."""
    s = solvers[("aba", "scalar")]
    blocks = {}
    for m in re.finditer(r"/\* \d+: (\w+) \*/\n((?:    const double .*\n)*)", _source(s)):
        blocks.setdefault(m.group(1), []).extend(m.group(2).splitlines())
    ir = s.ir
    parents = {c["args"]["parent_ia"] for c in ir["closures"].values() if c["operator"] == "aba_to_parent"}
    projections = {n: c for n, c in ir["closures"].items() if c["operator"] == "aba_project"}
    leaves = [n for n, c in projections.items() if c["args"]["ia"] not in parents]
    inner = [n for n, c in projections.items() if c["args"]["ia"] in parents]
    assert leaves and inner
    for n in leaves:
        assert not any(" / " in line for line in blocks.get(n, [])), f"{n}: 1/D of a constant inertia at run time"
    assert all(any(" / " in line for line in blocks.get(n, [])) for n in inner)


# -- the folding rules on small programs ----------------------------------------------------------------

def _run(nodes, outs):
    p, results = scalar.specialize([n + (0,) for n in nodes], outs)
    return p, results


def test_snap_only_within_the_stated_tolerance():
    # the translator classifies rotations (signed permutations, rules/calls.lp) with the scalar form's snap
    from kinlog.translator.facts import _signed_permutation
    c = math.cos(math.pi / 2)
    assert _signed_permutation([[1.0, 0.0, 0.0], [0.0, c, -1.0], [0.0, 1.0, c]])
    assert not _signed_permutation([[1.0, 0.0, 0.0], [0.0, 1e-12, -1.0], [0.0, 1.0, 1e-12]])
    assert scalar.snap(math.cos(math.pi / 2)) == 0.0
    assert scalar.snap(1.0 - 2.0 ** -52) == 1.0 and scalar.snap(-1.0 + 2.0 ** -52) == -1.0
    for x in (1e-12, 1e-15, 0.5, 1.0 + 1e-14, -0.999999):
        assert scalar.snap(x) == x


def test_trace_cache_follows_the_kernels_bodies(tmp_path, monkeypatch):
    """A trace is the dyn2b kernels' arithmetic: changing a kernel's body (not its name, so not the dense
    C that calls it) must not reuse the trace recorded with the old body."""
    include = tmp_path / "include"
    shutil.copytree(scalar.DYN2B_INCLUDE, include)
    monkeypatch.setattr(scalar, "DYN2B_INCLUDE", include)
    monkeypatch.setenv("KINLOG_CACHE", str(tmp_path / "cache"))
    built = []

    def build():
        built.append(1)
        return [("x",)], 1, "facts"
    assert scalar._cached(["dense C"], build) == ([("x",)], 1, "facts") and len(built) == 1
    scalar._cached(["dense C"], build)
    assert len(built) == 1                                   # a hit
    header = include / "dyn2b" / "aba.h"
    header.write_text(header.read_text() + "\n/* another body */\n")
    scalar._cached(["dense C"], build)
    assert len(built) == 2                                   # the changed header is a miss


def test_structural_zeros_ones_signs_and_equal_entries():
    # x = input, k = literals; the trace's node layout (op, a, b, value)
    nodes = [("i", 0, 0, 0.0), ("i", 0, 1, 0.0), ("k", 0, 0, 0.0), ("k", 0, 0, 1.0), ("k", 0, 0, -1.0),
             ("*", 0, 2, 0.0),      # 5: x0 * 0 = 0
             ("*", 0, 3, 0.0),      # 6: x0 * 1 = x0
             ("*", 1, 4, 0.0),      # 7: x1 * -1 = -x1
             ("+", 6, 7, 0.0),      # 8: x0 + (-x1) = x0 - x1
             ("*", 0, 1, 0.0),      # 9: x0 x1
             ("*", 1, 0, 0.0),      # 10: x1 x0 = node 9
             ("-", 9, 10, 0.0),     # 11: 0
             ("n", 8, 0, 0.0),      # 12: -(x0 - x1)
             ("m", 0, 0, 6.123233995736766e-17),   # 13: a model constant cos(pi/2): 0
             ("*", 13, 0, 0.0)]     # 14: 0
    p, r = _run(nodes, [5, 6, 7, 8, 10, 11, 12, 14])
    assert r[0] == 0.0 and r[5] == 0.0 and r[7] == 0.0
    assert p.ops[r[1] >> 1][0] == "i" and not r[1] & 1
    assert p.ops[r[2] >> 1][0] == "i" and r[2] & 1
    assert p.ops[r[3] >> 1][0] == "-" and not r[3] & 1
    assert r[4] >> 1 == p.memo[("*", *sorted((r[1], r[2] & ~1)))] >> 1
    assert r[6] == r[3] ^ 1
    assert sum(op not in "i" for op, *_ in p.ops) == 2          # x0 - x1 and x0 x1: nothing else is computed


def test_constants_fold_as_the_kernel_computes_them():
    nodes = [("m", 0, 0, 0.1), ("m", 0, 0, 0.2), ("+", 0, 1, 0.0), ("/", 2, 0, 0.0)]
    _p, r = _run(nodes, [2, 3])
    assert r == [0.1 + 0.2, (0.1 + 0.2) / 0.1]           # IEEE doubles, the same operations in order


# -- the tracer records the C kernels' own programs ----------------------------------------------------

def _evaluate(nodes, outs, inputs):
    val = []
    for op, a, b, v, _c in nodes:
        val.append(v if op in "km" else inputs[a][b] if op == "i" else
                   val[a] + val[b] if op == "+" else val[a] - val[b] if op == "-" else
                   val[a] * val[b] if op == "*" else val[a] / val[b] if op == "/" else
                   -val[a] if op == "n" else math.sqrt(val[a]) if op == "r" else None)
    return [val[o] for o in outs]


KERNELS = {     # kernel: argument sizes in order, the output last (1: a double); whether it adds to its output
    "dyn2b_abi_to_parent_acc": ((12, 36, 36), True),
    "dyn2b_rnea_body_wrench": ((13, 6, 6, 6), False),
    "dyn2b_aba_bias_to_parent": ((12, 6, 36, 6, 6, 1, 6), True),
    "dyn2b_twist_to_child": ((12, 6, 6), False),
}


@needs_cxx
@pytest.mark.skipif(not SO.exists(), reason="libdyn2b.so not built (make dyn2b)")
@pytest.mark.parametrize("kernel", sorted(KERNELS))
def test_traced_program_is_the_c_kernel_bit_for_bit(kernel, tmp_path):
    """The program the tracer records is the kernel's: evaluated in IEEE doubles it gives the compiled
    kernel's (libdyn2b.so) result bit for bit. An output the kernel adds to is an input too."""
    sizes, acc = KERNELS[kernel]
    ins, out = list(sizes[:-1]), sizes[-1]
    call = ", ".join(f"a{k}" if n > 1 else f"a{k}[0]" for k, n in enumerate(ins))
    if acc:
        ins.append(out)
    params = ", ".join(f"const double a{k}[{n}]" for k, n in enumerate(ins))
    init = f"    int i;\n    for (i = 0; i < {out}; ++i) out->r[i] = a{len(ins) - 1}[i];\n" if acc else ""
    header = f"typedef struct {{ double r[{out}]; }} k_out;\nvoid k({params}, k_out *out);\n"
    source = (f'#include "k.h"\n#include <dyn2b/dyn2b.h>\nvoid k({params}, k_out *out)\n{{\n{init}'
              f"    {kernel}({call}, out->r);\n}}\n")
    nodes, outs, _ = scalar.trace(source, header, "k", [(f"a{k}", n) for k, n in enumerate(ins)], out, tmp_path)
    lib = ctypes.CDLL(str(SO))
    g = rng(5)
    for _ in range(20):
        x = [g.uniform(-2, 2, n) for n in ins]
        want = x[-1].copy() if acc else np.zeros(out)
        argv = [x[k].ctypes.data_as(ctypes.POINTER(ctypes.c_double)) if n > 1 else ctypes.c_double(x[k][0])
                for k, n in enumerate(sizes[:-1])]
        getattr(lib, kernel)(*argv, want.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
        got = np.array(_evaluate(nodes, outs, x))
        assert np.array_equal(got, want), f"{kernel}: the traced program differs from the C kernel"


def _kernel_trace(kernel, tmp_path):
    """A one-kernel program (the kernel, one that does not add to its output, on inputs of its sizes) and its
    trace."""
    sizes, _acc = KERNELS[kernel]
    ins, out = list(sizes[:-1]), sizes[-1]
    call = ", ".join(f"a{k}" if n > 1 else f"a{k}[0]" for k, n in enumerate(ins))
    params = ", ".join(f"const double a{k}[{n}]" for k, n in enumerate(ins))
    header = f"typedef struct {{ double r[{out}]; }} k_out;\nvoid k({params}, k_out *out);\n"
    source = (f'#include "k.h"\n#include <dyn2b/dyn2b.h>\nvoid k({params}, k_out *out)\n{{\n'
              f"    {kernel}({call}, out->r);\n}}\n")
    tmp_path.mkdir()
    return scalar.trace(source, header, "k", [(f"a{k}", n) for k, n in enumerate(ins)], out, tmp_path)


@needs_clang
def test_the_precompiled_prelude_traces_what_a_full_compile_does(tmp_path, monkeypatch):
    """clang compiles a trace through the dyn2b headers precompiled once into the cache: the same program
    as the full compile; a precompiled header changed in the cache is not loaded (its seal) but built
    again."""
    from kinlog.base.errors import CacheWarning
    monkeypatch.setenv("KINLOG_CACHE", str(tmp_path / "cache"))
    runs = []
    real = scalar.subprocess.run

    def run(cmd, *a, **k):
        r = real(cmd, *a, **k)
        runs.append(("-include-pch" in cmd, "c++-header" in cmd, r.returncode))
        return r
    monkeypatch.setattr(scalar.subprocess, "run", run)
    kernel = "dyn2b_twist_to_child"
    with_pch = _kernel_trace(kernel, tmp_path / "a")
    assert (False, True, 0) in runs and (True, False, 0) in runs, runs     # built, then compiled through
    [pch] = (tmp_path / "cache" / "trace-pch").glob("*/prelude.pch")
    monkeypatch.setattr(scalar, "_with_pch", lambda cc, use: None)
    full = _kernel_trace(kernel, tmp_path / "b")
    assert full == with_pch
    monkeypatch.undo()
    monkeypatch.setenv("KINLOG_CACHE", str(tmp_path / "cache"))
    pch.chmod(0o600)
    data = bytearray(pch.read_bytes())
    data[len(data) // 2] ^= 1
    pch.write_bytes(bytes(data))
    with pytest.warns(CacheWarning):
        again = _kernel_trace(kernel, tmp_path / "c")
    assert again == with_pch


@needs_cxx
def test_a_trace_over_its_bound_stays_dense_before_the_rules(tmp_path, monkeypatch):
    """A trace longer than TRACE_NODES_UPTO operations is not specialized: the solver is the kernels form,
    and the rules never run on it (on the traces measured, they took seconds to find a body over the
    statement bound)."""
    monkeypatch.setenv("KINLOG_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr(scalar, "TRACE_NODES_UPTO", 100)
    ran = []
    monkeypatch.setattr(scalar, "derive", lambda *a: ran.append(a))
    s = kinlog.synthesize(DATA / "gen3.urdf", query="rnea")
    assert not _is_scalar(s) and not ran


# -- the scalar path against Pinocchio ------------------------------------------------------------------

def _is_scalar(solver):
    text = _source(solver)
    return "const double t" in text and not set(re.findall(r"\bdyn2b_\w+(?=\()", text)) - {
        "dyn2b_sincos", "dyn2b_sincos2", "dyn2b_sincos_n"}


@needs_cxx
@pytest.mark.parametrize("robot", ["ur5", "panda"])
def test_scalar_solvers_match_pinocchio(robot, private_cache):
    """The default (scalar) RNEA, CRBA and ABA of the bench's robots against Pinocchio, 1e-9."""
    import pinocchio as pin
    from kinlog.targets import urdf_path
    from pin_oracle import perm, q_config, q_perm
    path = urdf_path(robot)
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    s = {q: kinlog.synthesize(path, query=q, robot=robot, validate=False) for q in ("rnea", "crba", "aba")}
    assert all(_is_scalar(x) for x in s.values())
    p, pq = perm(model, s["rnea"]), q_perm(model, s["rnea"])
    g = rng(29)
    for _ in range(5):
        x, qd, qdd = g.uniform(-np.pi, np.pi, model.nv), g.uniform(-2, 2, model.nv), g.uniform(-5, 5, model.nv)
        q = q_config(model, x)
        kq, kqd, kqdd = np.empty(model.nq), np.empty(model.nv), np.empty(model.nv)
        kq[pq], kqd[p], kqdd[p] = q, qd, qdd
        tau = pin.rnea(model, data, q, qd, qdd)
        assert_close(s["rnea"](q=kq, qd=kqd, qdd=kqdd)["tau"][p], tau, what=f"{robot} tau")
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        got = np.asarray(s["crba"](q=kq)["mass_matrix"]).reshape(model.nv, model.nv)
        assert_close(got[np.ix_(p, p)], M, what=f"{robot} M")
        ktau = np.empty(model.nv)
        ktau[p] = tau
        assert_close(s["aba"](q=kq, qd=kqd, tau=ktau)["qdd"][p], pin.aba(model, data, q, qd, tau),
                     what=f"{robot} qdd")


@needs_cxx
def test_scalar_derivatives_match_pinocchio(private_cache):
    """Panda's default rnea_derivatives and aba_derivatives are scalar and agree with Pinocchio."""
    import test_derivatives as td
    td._ROBOTS.pop("panda", None)
    r = td.robot("panda")
    assert _is_scalar(r.rnea_d) and _is_scalar(r.aba_d)
    td.test_rnea_derivatives_match_pinocchio("panda")
    td.test_aba_derivatives_match_pinocchio("panda")


@needs_cxx
def test_scalar_proofs_verify(tmp_path, private_cache):
    """`synth --proofs` of a scalar solver writes a second bundle, proofs/scalar: rules/scalar/specialize.lp on the
    trace's facts. The independent checker verifies it, and it proves the core and liveness of every
    statement the C prints (tN is node N of the trace)."""
    import json
    from kinlog import pipeline
    from kinlog.datalog.checker import check_bundle
    from conftest import QUERIES, gen3_files
    syn = pipeline.synthesize(gen3_files(), QUERIES / "rnea.jsonld", robot="gen3", validate_models=False)
    pipeline.write_outputs(syn, tmp_path / "out", compile_lib=False, proofs=True)
    bundle = tmp_path / "out" / "proofs" / "scalar"
    ok, failures, _ = check_bundle(str(bundle), [str(ROOT / "rules" / "scalar")])
    assert ok, failures[:5]
    targets = set(json.loads((bundle / "manifest.json").read_text())["targets"])
    printed = re.findall(r"const double t(\d+) = ", (tmp_path / "out" / f"{syn.ir['function']}.c").read_text())
    assert printed
    for n in printed:
        assert f"s_live({n})" in targets and any(t.startswith(f"s_core({n},") for t in targets), n
