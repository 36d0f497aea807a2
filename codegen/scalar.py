"""Scalar specialization: a solver's closures as straight-line scalar C, with what synthesis knows folded.

The dense solver calls dyn2b's 6-vector and 6x6 kernels on operands whose entries are often known before
a line of C is written: zero, one, a sign, a model constant, or equal to another entry. This module takes
the scalar program the kernels compute (recorded by running the dense solver's own C once on symbolic
doubles, dyn2b/tools/trace.hpp) and rewrites it entry by entry:

- constants: an operation whose operands are all constants is evaluated now, in IEEE doubles, as the
  kernel would at run time (the same operation on the same operands, so the same bits);
- x * 0 = 0, x * 1 = x, x + 0 = x, x - x = 0, 0 / x = 0: structural zeros and ones (for finite inputs;
  the sign of a zero result is not kept, as in any symbolic simplifier);
- signs: -(a b) = (-a) b, a + (-b) = a - b; a negation is carried with the value and printed where used;
- equal entries: an operation on the same operands as an earlier one is that one (symmetric 6x6
  products, a pose entry two kernels both compute);
- only the entries an output needs are computed.

Model constants (the static arrays of the dense solver) are snapped first (base/snap.py): an entry within
SNAP of 0, 1 or -1 is that number. rpy multiples of pi/2 leave cos(pi/2) = 6.1e-17 in a rotation; SNAP is 4 ulp of 1
(8.9e-16), far below any physical constant of a robot model in SI units, and applies to model
constants only (never to a value computed from the solver's inputs).
"""
import hashlib
import json
import math
import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

from kinlog.base.paths import DYN2B_INCLUDE
from kinlog.base.snap import snap
from kinlog.codegen.build import compiler_version

_TRACE_HPP = DYN2B_INCLUDE.parent / "tools" / "trace.hpp"
_MARK = re.compile(r"^    /\* (\d+): (.*) \*/$", re.M)


class Untraceable(Exception):
    """The dense C has no scalar program (control flow on a value, e.g. a pivot test of a constraint
    solve) or cannot be traced here (no C++ compiler): the solver stays dense."""


# -- the trace ------------------------------------------------------------------------------------------

def trace(source, header, fn, inputs, out_size, work):
    """Run the dense solver's C (`source`, its header text `header`) on symbolic doubles. Returns (nodes,
    outputs, closure names): nodes as (op, a, b, value, closure index), outputs the node of each output
    entry in the order of the output struct."""
    work = Path(work)
    names = {}

    def mark(m):
        names[int(m.group(1))] = m.group(2)
        return f"    kl_trace::closure() = {m.group(1)};"
    body = _MARK.sub(mark, source)
    (work / f"{fn}.h").write_text(header)
    (work / f"{fn}.c").write_text(body)
    args = []
    setup = []
    for k, (name, size) in enumerate(inputs):
        setup.append(f"    static kl_sym in{k}[{size}];\n"
                     f"    for (int j = 0; j < {size}; ++j) in{k}[j] = kl_sym::of(kl_trace::add('i', {k}, j, 0.0));")
        args.append(f"in{k}")
    main = (f'{_prelude()}#include "{fn}.c"\n#undef double\n'
            f"int main(void)\n{{\n" + "\n".join(setup) + f"\n    static {fn}_out out;\n"
            f"    kl_trace::closure() = -2;\n    {fn}({', '.join(args + ['&out'])});\n"
            f"    kl_trace_write(stdout, (const kl_sym *)(const void *)&out, {out_size});\n    return 0;\n}}\n")
    (work / "trace.cpp").write_text(main)
    exe = work / "trace"
    r = _compile(work / "trace.cpp", exe)
    if r.returncode:
        raise Untraceable(f"the dense C does not compile as a trace:\n{r.stderr[-3000:]}")
    r = subprocess.run([str(exe)], capture_output=True, text=True)
    if r.returncode in (3, 4):
        raise Untraceable(r.stderr.strip())
    if r.returncode:
        raise RuntimeError(f"trace failed ({r.returncode}): {r.stderr[-2000:]}")
    lines = r.stdout.split("\n")
    n, m = map(int, lines[0].split())
    nodes = []
    for line in lines[1:1 + n]:
        op, a, b, v, c = line.split()
        nodes.append((op, int(a), int(b), float.fromhex(v), int(c)))
    outs = [int(x) for x in lines[1 + n:1 + n + m]]
    return nodes, outs, names


# What every trace includes first: its doubles are kl_sym, and every dyn2b header is read as C++ on them
# (a solver's own #includes of them are then skipped by their guards).
def _prelude():
    return ("".join(f"#include <{h}>\n" for h in ("cmath", "cstdio", "cstdlib", "cstring", "cstdint", "cstddef"))
            + f'#include "{_TRACE_HPP}"\n#define double kl_sym\n#define restrict\n'
            + "".join(f'#include "dyn2b/{h.name}"\n' for h in _headers()))


def _headers():
    return sorted((DYN2B_INCLUDE / "dyn2b").glob("*.h"))


def _cxxflags():
    # no exceptions: the trace exits on what it cannot record (its code for a Panda ABA compiles in 0.2 s
    # instead of 0.32 s without the unwinding tables)
    return ["-std=gnu++17", "-O0", "-w", "-fno-exceptions", f"-I{DYN2B_INCLUDE}"]


def cxx():
    """The C++ compiler traces are compiled with: $CXX, else clang++, else g++. Parsing the dyn2b headers
    on kl_sym is most of a trace's compile (0.6 of 0.9 s for a Panda ABA); clang reads them once into a
    precompiled header that it loads lazily (the trace then compiles and links in 0.35 s), where g++'s
    25 MB one costs as much to load as the headers to parse."""
    return os.environ.get("CXX") or shutil.which("clang++") or "g++"


def compiler_id(cc):
    """The compiler's name and version line: the order in which it evaluates an operation's operands
    (unspecified in C) is the order of the trace's nodes, so a trace is the compiler's own."""
    first_line = compiler_version(cc).split("\n", 1)[0]
    return f"{cc} {first_line}"


def _compile(source, exe):
    """Compile the trace program `source` to `exe`: through the precompiled prelude when the compiler is
    clang, else (or when that fails) in full. The completed process, or Untraceable without a compiler."""
    cc = cxx()
    tail = [f"-I{Path(source).parent}", str(source), "-o", str(exe)]
    if "clang" in compiler_id(cc):
        try:
            r = _with_pch(cc, lambda pch: subprocess.run([cc, *_cxxflags(), "-include-pch", pch, *tail],
                                                         capture_output=True, text=True))
            if r is not None and r.returncode == 0:
                return r
        except OSError:
            pass
    try:
        return subprocess.run([cc, *_cxxflags(), *tail], capture_output=True, text=True)
    except OSError as e:
        raise Untraceable(f"no C++ compiler: {e}") from None


def _with_pch(cc, use):
    """use(path of the precompiled prelude), the prelude compiled once per compiler, flags and header
    text into the cache (kind trace-pch, a sealed entry: the compiler loads only a file whose hash is the
    one sealed). Built from standard input, the precompiled header names no file of its own, and
    (-fno-pch-timestamp) no header's time: the entry's key is their text. None when it cannot be built."""
    from kinlog.base import seal
    from kinlog.base.paths import cache_dir
    h = hashlib.sha256()
    prelude, flags = _prelude(), _cxxflags()
    for part in [compiler_id(cc), *flags, prelude, _TRACE_HPP.read_text(), *(f.read_text() for f in _headers())]:
        h.update(hashlib.sha256(part.encode()).digest())

    def build(d):
        r = subprocess.run([cc, *flags, "-x", "c++-header", "-", "-Xclang", "-fno-pch-timestamp",
                            "-o", str(Path(d) / "prelude.pch")], input=prelude, capture_output=True, text=True)
        if r.returncode:
            raise _NoPch(r.stderr[-2000:])

    def opened(entry):
        with entry.opened("prelude.pch") as path:
            return use(path)
    try:
        return seal.cached(cache_dir("trace-pch") / h.hexdigest(), build, opened)[0]
    except _NoPch:
        return None


class _NoPch(Exception):
    """The compiler could not precompile the prelude (the trace then compiles in full)."""


# -- the rewrite: classes derived by rules/scalar/specialize.lp -----------------------------------------------
# The printed program: a value is a float (a constant) or an int 2 * node + s (node of the program,
# s = 1: negated).

# not in the main program (rules/*.lp): run per solver, on its trace
RULES = Path(__file__).resolve().parent.parent / "rules" / "scalar" / "specialize.lp"
_OPS = {"+": "add", "-": "sub", "*": "mul", "/": "div"}
_UNARY = {"n": "neg", "r": "sqrt", "s": "sin", "c": "cos", "p": "pivot"}
_EVAL = {"+": lambda a, b: a + b, "-": lambda a, b: a - b, "*": lambda a, b: a * b, "/": lambda a, b: a / b,
         "n": lambda a: -a, "r": math.sqrt, "s": math.sin, "c": math.cos,
         "p": lambda a: a if a > 0 else math.nan}
_PRINTED = {"add": "+", "sub": "-", "mul": "*", "div": "/", "sqrt": "r", "sin": "s", "cos": "c", "pivot": "p"}


def _key(x):
    """A memo key's operand: a constant apart from a node reference (2.0 == 2 in Python)."""
    return ("k", x) if isinstance(x, float) else x


class Program:
    """The printed program: ops (op, a, b, closure) over values; an operation on the same operands as
    an earlier one is that one (the printer's common subexpressions, e.g. U_i U_j and U_j U_i)."""

    def __init__(self):
        self.ops = []
        self.origin = []        # the trace node each op prints (its C name tN, its classes' atoms)
        self.memo = {}

    def node(self, op, a, b, closure, origin=-1):
        if op in "+*" and b is not None:
            a, b = sorted((a, b), key=lambda x: (isinstance(x, float), x))
        key = (op, _key(a), _key(b))
        got = self.memo.get(key)
        if got is None:
            self.ops.append((op, a, b, closure))
            self.origin.append(origin)
            got = self.memo[key] = 2 * (len(self.ops) - 1)
        return got


def _class(x):
    return "zero" if x == 0.0 else "one" if x == 1.0 else "minus_one" if x == -1.0 else "other"


def facts(nodes, outs):
    """(the t_* facts of rules/scalar/specialize.lp for a trace, the values of its constant nodes). A constant
    is evaluated as the kernels compute it, in IEEE doubles, operation by operation; a model constant is
    snapped first (snap). An operation on the same operands as an earlier one (commuted for + and *:
    U_i U_j and U_j U_i of a symmetric product) is recorded as that one (t_same), not again."""
    values, lines, seen, canon = {}, [], {}, {}
    for i, (op, a, b, v, _c) in enumerate(nodes):
        if op == "i":
            lines.append(f"t_in({i}).")
            continue
        if op in "km":
            lines.append(f"t_lit({i}).")
            values[i] = snap(v) if op == "m" else v
        else:
            if op not in _OPS and op not in _UNARY:
                raise ValueError(f"trace node {op}")
            a = canon.get(a, a)
            b = canon.get(b, b) if op in _OPS else None
            key = (op,) + (tuple(sorted((a, b))) if op in "+*" else (a, b))
            first = seen.setdefault(key, i)
            if first != i:
                canon[i] = first
                lines.append(f"t_same({i},{first}).")
                if first in values:
                    values[i] = values[first]
                continue
            if op in _OPS:
                lines.append(f"t_op({i},{_OPS[op]},{a},{b}).")
                if a in values and b in values:
                    values[i] = _constant(op, values[a], values[b])
            else:
                lines.append(f"t_un({i},{_UNARY[op]},{a}).")
                if a in values:
                    values[i] = _constant(op, values[a])
        if i in values:
            if not math.isfinite(values[i]):
                raise Untraceable(f"a constant of the solver is not finite (node {i})")
            lines.append(f"t_kv({i},{_class(values[i])}).")
    lines += [f"t_out({k},{n})." for k, n in enumerate(outs)]
    return "\n".join(lines) + "\n", values


def _constant(op, *operands):
    """The value of an operation on constants, NaN where Python raises for what IEEE makes infinite or NaN
    (a massless leaf's 1/D, the sqrt of a negative constant): facts() refuses any constant not finite."""
    try:
        return _EVAL[op](*operands)
    except (ZeroDivisionError, OverflowError, ValueError):
        return math.nan


def derive(facts_text):
    """The model of rules/scalar/specialize.lp on a trace's facts (kinlog.datalog.engine)."""
    from kinlog.datalog import engine
    return engine.run(facts_text, files=[RULES])


def specialize(nodes, outs, facts_values=None):
    """(program, output values): the live cores of the trace in the classes the rules derive, with
    constants as literals and equal operations merged."""
    text, values = facts_values or facts(nodes, outs)
    model = derive(text)
    rep, core = {}, {}
    for n, r, sign in model.get("s_rep"):
        if rep.setdefault(n, (r, sign)) != (r, sign):
            raise Untraceable(f"node {n} of the trace has two classes")
    for n, op, x, y in model.get("s_core"):
        if core.setdefault(n, (str(op), x, y)) != (str(op), x, y):
            raise Untraceable(f"node {n} of the trace has two cores")
    val = {n: (c, sign) for n, c, sign in model.get("s_val")}
    zero = {n for (n,) in model.get("s_zero")}
    live = {n for (n,) in model.get("s_live")}
    p = Program()
    ref = {}

    def operand(t):
        if str(getattr(t, "name", t)) == "none":
            return None
        if t.name == "k":
            c, sign = t.args
            return float(values[c]) * sign
        r, sign = t.args
        return ref[r] ^ (sign < 0)

    for n in sorted(live):
        op, a, b, v, c = nodes[n]
        if op == "i":
            ref[n] = p.node("i", a, b, c)
            continue
        if n not in core:
            raise Untraceable(f"node {n} ({op}) of the trace has no class")
        kind, x, y = core[n]
        ref[n] = p.node(_PRINTED[kind], operand(x), operand(y), c, n)

    def result(n):
        if n in zero:
            return 0.0
        if n in values:
            return float(values[n])
        if n in val:
            c, sign = val[n]
            return float(values[c]) * sign
        if n not in rep:
            raise Untraceable(f"output node {n} has no class")
        r, sign = rep[n]
        return ref[r] ^ (sign < 0)
    return p, [result(n) for n in outs]


def live(p, results):
    keep = [False] * len(p.ops)
    stack = [r >> 1 for r in results if not isinstance(r, float)]
    while stack:
        n = stack.pop()
        if keep[n]:
            continue
        keep[n] = True
        op, a, b, _c = p.ops[n]
        if op == "i":
            continue
        for x in (a, b):
            if x is not None and not isinstance(x, float):
                stack.append(x >> 1)
    return keep


def _lit(x):
    if not math.isfinite(x):
        raise ValueError("a constant that is not finite")
    return repr(float(x))


def _order(p, results, keep):
    """The live nodes in the order they are printed: KINLOG_SCALAR_ORDER=trace keeps the kernels' order,
    the default computes each value just before its first use, depth first from the outputs in order
    (short live ranges: fewer values spilled to the stack)."""
    if os.environ.get("KINLOG_SCALAR_ORDER") == "trace":
        return [n for n in range(len(p.ops)) if keep[n]]
    done = [False] * len(p.ops)
    order = []
    for r in results:
        if isinstance(r, float):
            continue
        stack = [(r >> 1, False)]
        while stack:
            n, expanded = stack.pop()
            if done[n]:
                continue
            op, a, b, _c = p.ops[n]
            if expanded or op == "i":
                done[n] = True
                order.append(n)
                continue
            stack.append((n, True))
            for x in (b, a):
                if x is not None and not isinstance(x, float) and op != "i" and not done[x >> 1]:
                    stack.append((x >> 1, False))
    return order


def emit(p, results, out_lvalues, input_names, closure_names):
    """The C statements of the specialized program (a list of lines)."""
    keep = live(p, results)
    name = {}
    trig = {}
    lines = []

    def ref(x):
        if isinstance(x, float):
            return _lit(x) if x >= 0 else f"({_lit(x)})"
        t = name[x >> 1]
        return f"(-{t})" if x & 1 else t

    def plain(x):                           # an operand of a binary operation (a node's is positive)
        return (_lit(x) if x >= 0 else f"({_lit(x)})") if isinstance(x, float) else name[x >> 1]

    # cos/sin of the joint angles that are entries of q, up front as the dense solver has them (pairs of
    # neighbouring angles share one dyn2b_sincos2); an angle computed in the solver (a mimic joint's) at
    # its place
    angles = set()
    for n, (op, a, b, c) in enumerate(p.ops):
        if keep[n] and op in "sc":
            src = p.ops[a >> 1]
            if src[0] == "i" and input_names[src[1]] == "q" and not a & 1:
                angles.add(src[2])
    if angles:
        from kinlog.codegen.lower import _sincos_calls
        size = max(angles) + 1
        lines.append(f"    double cq_[{size}], sq_[{size}];")
        lines += [f"    {call};" for call in _sincos_calls(angles)]
    last = None
    for n in _order(p, results, keep):
        op, a, b, c = p.ops[n]
        if not keep[n]:
            continue
        if op == "i":
            name[n] = f"{input_names[a]}[{b}]"
            continue
        if op in "sc":                      # cos/sin of an angle: one pair per angle
            src = p.ops[a >> 1]
            if src[0] == "i" and input_names[src[1]] == "q" and not a & 1:
                name[n] = f"{'sq_' if op == 's' else 'cq_'}[{src[2]}]"
                continue
            q = ref(a)
            if q not in trig:
                k = len(trig)
                trig[q] = (f"s{k}", f"c{k}")
                lines.append(f"    double s{k}, c{k};")
                lines.append(f"    dyn2b_sincos({q}, &s{k}, &c{k});")
            name[n] = trig[q][0 if op == "s" else 1]
            continue
        if c != last and c >= 0:
            lines.append((c, closure_names[c]))
            last = c
        t = f"t{p.origin[n]}"
        name[n] = t
        if op == "r":
            e = f"sqrt({ref(a)})"
        elif op == "p":
            e = f"dyn2b_pivot({ref(a)})"
        else:
            e = f"{plain(a)} {op} {plain(b)}"
        lines.append(f"    const double {t} = {e};")
    k = 0
    while k < len(results):                 # the outputs: a run of structural zeros as one dyn2b_zero_n
        o, i = out_lvalues[k]
        run = 1
        if _is_zero(results[k]):
            while (k + run < len(results) and out_lvalues[k + run] == (o, i + run)
                   and _is_zero(results[k + run])):
                run += 1
        if run >= ZERO_RUN:
            lines.append(f"    dyn2b_zero_n({run}, out->{o} + {i});")
        else:
            lines += [f"    out->{o}[{i + j}] = {ref(results[k + j])};" for j in range(run)]
        k += run
    return lines, sum(keep)


# A run of at least this many consecutive output entries that are structurally zero (rules/scalar/
# specialize.lp, s_zero) is printed as one dyn2b_zero_n call, which gcc expands to a few vector stores:
# one store per zero made gcc's time on an output struct grow with its entries (Talos's Jacobian of
# its four leaves, 5,000 lines of which 2,800 zero stores: 9.2 s at -O2, 2.5 s with runs, 30 % less
# machine code).
ZERO_RUN = 4


def _is_zero(x):
    """A constant +0.0 (a -0.0 keeps its own store: the bytes dyn2b_zero_n writes are +0.0's)."""
    return isinstance(x, float) and x == 0.0 and math.copysign(1.0, x) > 0


# The dyn2b header a scalar body includes: trig.h (sincos), and through it common.h (dyn2b_zero_n,
# dyn2b_pivot).
HEADERS = ["trig.h"]


# -- the solver ----------------------------------------------------------------------------------------

# The scalar form's bound, in closures: above it the policy's default is kernels (a table for a long
# schedule). Talos's CRBA, the largest bench case, has 691; the specialized C of a schedule this long
# compiles in seconds, while a 1000-joint ABA (6000 closures) would be ~10^5 statements.
SCALAR_UPTO = 1500
# The scalar form's bound, in printed statements: gcc's time on one straight-line function grows faster
# than its length (register allocation over every value live at once), so a specialized body longer than
# this stays dense (kernels; a table for a long schedule). Measured at -O3 on this machine: see
# bench/README.md, "Specialization".
SCALAR_STATEMENTS_UPTO = 20000
# and in traced operations, checked before the rules run on them: a longer trace stays dense without
# deriving its classes, which for a trace this long cost seconds and gave a body over the bound in every
# case measured. Measured (trace operations -> printed statements, the rules' time): the bench's largest,
# Talos ABA 28,431 -> 12,619 and Panda aba_derivatives 25,995 -> 13,320, stay scalar; dm_control's
# humanoid rnea_derivatives 41,202 -> 28,714 (3.7 s), minv 44,714 -> 38,347 (4.6 s), aba_derivatives
# 183,500 -> 120,109 (16.8 s) and Talos rnea_derivatives 75,038 -> 52,479 (7.0 s) were over
# SCALAR_STATEMENTS_UPTO after the rules. A statement per 2-4 operations (Talos CRBA: 21,082 -> 5,499)
# leaves a trace at this bound 10,000-20,000 statements.
TRACE_NODES_UPTO = 40000


def applies(ctx):
    """Whether the solver is specialized (policy specialize, rules/policy_specialize.lp): scalar unless
    the query chose kernels, for a schedule of at most SCALAR_UPTO closures in one function (no split
    schedule, no runtime parameters)."""
    if (ctx["ir"].get("policies") or {}).get("specialize", "scalar") != "scalar":
        return False
    return not ctx.get("split") and not ctx.get("params") and len(ctx["steps"]) <= SCALAR_UPTO


def _specialized(ctx, dense_c, header):
    """(lines, number of live nodes, the trace's facts) for the dense solver text `dense_c`, cached."""
    fn = ctx["fn"]
    inputs = [(i["name"], i["size"]) for i in ctx["inputs"]]
    lvalues = []
    for o in ctx["outputs"]:
        lvalues += [(o["name"], i) for i in range(o["size"])]
    names = dict(enumerate(ir_schedule(ctx)))

    def build():
        with tempfile.TemporaryDirectory(prefix="kinlog-trace-") as work:
            nodes, outs, _names = trace(dense_c, header, fn, inputs, ctx["out_size"], work)
        if len(nodes) > TRACE_NODES_UPTO:
            raise Untraceable(f"{len(nodes)} scalar operations: more than the scalar form's bound")
        text, values = facts(nodes, outs)
        p, results = specialize(nodes, outs, (text, values))
        lines, n = emit(p, results, lvalues, [i[0] for i in inputs], names)
        return lines, n, text
    return _cached([dense_c, header, json.dumps(lvalues), json.dumps(names)], build)


def scalar_body(ctx, dense_c, header):
    """The specialized function body's lines (c_text.Code) for the dense solver text `dense_c`."""
    from kinlog.codegen.c_text import code
    lines, n_live, _facts = _specialized(ctx, dense_c, header)
    if n_live > SCALAR_STATEMENTS_UPTO:
        raise Untraceable(f"{n_live} scalar statements: more than the scalar form's bound")
    text = "\n".join(l for l in lines if isinstance(l, str))
    unused = [f"    (void){i['name']};" for i in ctx["inputs"] if not re.search(rf"\b{i['name']}\b", text)]
    return _head() + [_comment_line(l) if isinstance(l, tuple) else code(l) for l in unused + lines], n_live


def _head():
    """The body's first lines: how to read it."""
    from kinlog.codegen.c_text import comment, finalize, joined
    text = ["Scalar form (policy specialize), each block headed by its closure: tN is node N of the",
            "dense kernels' trace, computed just before its first use; its class (rules/scalar/specialize.lp)",
            "is proved in proofs/scalar of `kinlog synth --proofs`."]
    return [joined([("    /* " if k == 0 else "     * "), finalize(comment(t)), (" */" if k == len(text) - 1 else "")])
            for k, t in enumerate(text)]


def trace_facts(ctx, dense_c, header):
    """The facts rules/scalar/specialize.lp derived the solver's classes from (for its proof bundle)."""
    return _specialized(ctx, dense_c, header)[2]


def write_proofs(facts_text, directory):
    """A proof bundle (datalog/bundle.py) of the specialized solver's classes: rules/scalar/specialize.lp on its
    trace's facts, proving for every printed statement tN its core (the operation printed) and that an
    output needs it (s_live), and for every output entry its class. Checked like any bundle
    (`kinlog check-proofs DIRECTORY`)."""
    from kinlog.datalog.bundle import write_bundle
    from kinlog.datalog.provenance import Explainer
    ex = Explainer([str(RULES)], facts_text, {})
    atoms = ex.atoms()
    arg0 = re.compile(r"^(\w+)\((\d+)")
    live, outs = set(), set()
    for a in atoms:
        m = arg0.match(a)
        if m and m.group(1) == "s_live":
            live.add(m.group(2))
        elif a.startswith("t_out("):
            outs.add(a[:-1].split(",")[1])
    targets = []
    for a in sorted(atoms):
        m = arg0.match(a)
        if not m:
            continue
        pred, n = m.groups()
        if pred == "s_live" or (pred == "s_core" and n in live) or \
                (pred in ("s_rep", "s_zero", "s_val", "s_const") and n in outs):
            targets.append(a)
    return write_bundle(str(directory), [str(RULES)], facts_text, {}, {}, targets=targets, explainer=ex)


def _cached(key_parts, build):
    """build()'s (lines, count, facts), kept in the cache (kind scalar) under the hash of what determines
    it: the dense C, the dyn2b headers it includes (a kernel's body is the trace), this module's, the
    tracer's and the rules' source, and the trace's compiler. Tracing compiles the dense C once (a third
    of a second through clang's precompiled headers); a second synthesis of the same solver reads the entry."""
    from kinlog.base import seal
    from kinlog.base.paths import cache_dir
    h = hashlib.sha256()
    headers = [f.read_text() for f in _headers()]
    for part in key_parts + headers + [Path(__file__).read_text(), _TRACE_HPP.read_text(), RULES.read_text(),
                                       compiler_id(cxx()),
                                       os.environ.get("KINLOG_SCALAR_ORDER", "")]:
        h.update(hashlib.sha256(part.encode()).digest())
    entry = cache_dir("scalar") / h.hexdigest()
    got = seal.read(entry)
    if got is not None:
        lines, n, text = json.loads(got)
        return [tuple(x) if isinstance(x, list) else x for x in lines], n, text
    lines, n, text = build()
    seal.write(entry, json.dumps([lines, n, text]))
    return lines, n, text


def _comment_line(item):
    from kinlog.codegen.c_text import comment, finalize, joined
    index, name = item
    return joined([f"    /* {index}: ", finalize(comment(name)), " */"])


def ir_schedule(ctx):
    return [s["name"] for s in ctx["steps"]]
