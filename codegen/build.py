"""Compile generated solvers: C99, -Wall -Wextra -Werror -pedantic, with the dyn2b files they use.

dyn2b is mostly static inline kernels in headers; the few functions defined in dyn2b/src (BLAS/LAPACK
wrappers) are compiled in only when a solver calls them, and only then are BLAS and LAPACK linked. The
kernel catalogue (rules/kernels.lp) says which files a self-contained package (codegen/package.py) must carry.
"""
import functools
import os
import re
import subprocess
import tempfile
from pathlib import Path

from kinlog.base.errors import BuildError, KinlogError
from kinlog.base.paths import DYN2B, DYN2B_INCLUDE, RULES

CC = os.environ.get("CC", "gcc")
OPT = "-O2"
CFLAGS = ["-std=c99", OPT, "-Wall", "-Wextra", "-Werror", "-pedantic", "-fPIC"]
# KINLOG_OPT replaces OPT: a solver's numbers do not depend on it (IEEE doubles, no -ffast-math, no fma
# contraction on x86-64 without -march; tests/test_opt_levels.py compares them bit for bit), only its
# speed and its compile time do: a 44-DoF scalar CRBA compiles in 5.7 s at -O2, 1.0 s at -O0, and runs
# 15 % more instructions at -O1. `make test` compiles at -O0; benchmarks and packages at -O2.
OPT_LEVELS = ("-O0", "-O1", "-O2", "-O3", "-Os", "-Og")
# gcc only: its strlen pass has nothing to do in a solver (no strings: the same machine code for every
# Gen3 solver) but folds loads from a long solver's constant table (table_form.py tabulate): 40 % of a
# 1000-joint ABA's compile and 360 MB of the compiler's memory.
GCC_FLAGS = ["-fno-optimize-strlen"]
BLAS_LDLIBS = ["-llapack", "-lblas"]

CATALOGUE = RULES / "kernels.lp"          # dyn2b/tools/kernels.py writes it from the headers
_KERNEL = re.compile(r'kernel\((dyn2b_\w+), "([\w.]+)", (\d+)\)\.')
_SOURCE = re.compile(r'kernel_source\((dyn2b_\w+), "([\w.]+)"\)\.')
_INCLUDE = re.compile(r'^#include\s+"([\w.]+)"', re.M)
_CALLED = re.compile(r"\bdyn2b_\w+")


@functools.lru_cache(maxsize=1)
def dyn2b_index():
    """{kernel: header file name} and {dyn2b/src file: [kernels it defines]} from the kernel catalogue
    (rules/kernels.lp: kernel/3, kernel_source/2 facts, one a line)."""
    headers, sources = {}, {}
    for n, line in enumerate(CATALOGUE.read_text().splitlines(), 1):
        if not line or line.startswith("%") or line.startswith(("joint_kernel(", "axis_param(")):
            continue
        if m := _KERNEL.fullmatch(line):
            headers[m.group(1)] = m.group(2)
        elif m := _SOURCE.fullmatch(line):
            sources.setdefault(m.group(2), []).append(m.group(1))
        else:
            raise KinlogError(f"{CATALOGUE}:{n}: not a kernel catalogue fact: {line!r}")
    return headers, sources


def header_closure(names):
    """The dyn2b headers (file names) that `names` include, transitively, with themselves."""
    todo, seen = list(names), set()
    while todo:
        h = todo.pop()
        if h not in seen:
            seen.add(h)
            todo += _INCLUDE.findall((DYN2B_INCLUDE / "dyn2b" / h).read_text())
    return sorted(seen)


def headers_for(functions):
    """The dyn2b headers that declare `functions` (a name ending in '_' stands for every name it begins)."""
    index, _ = dyn2b_index()
    out = set()
    for f in functions:
        out |= {h for n, h in index.items() if n == f or (f.endswith("_") and n.startswith(f))}
    return sorted(out)


def sources_for(c_texts):
    """The dyn2b/src files whose functions the C texts call."""
    _, sources = dyn2b_index()
    called = set()
    for text in c_texts:
        called |= set(_CALLED.findall(text))
    return [DYN2B / "src" / s for s, defined in sources.items() if called & set(defined)]


def opt_level():
    """The optimization level solvers are compiled at: $KINLOG_OPT, else OPT."""
    level = os.environ.get("KINLOG_OPT", "").strip() or OPT
    if level not in OPT_LEVELS:
        raise KinlogError(f"KINLOG_OPT={level!r} is not an optimization level kinlog compiles at "
                          f"(one of {', '.join(OPT_LEVELS)}; unset, {OPT})")
    return level


@functools.lru_cache(maxsize=None)
def compiler_version(cc):
    try:
        return subprocess.run([cc, "--version"], capture_output=True, text=True).stdout
    except OSError:
        return ""


def _cflags(cc):
    version = compiler_version(cc)
    gcc = "Free Software Foundation" in version and "clang" not in version
    return [opt_level() if f == OPT else f for f in CFLAGS] + (GCC_FLAGS if gcc else [])


def toolchain_id():
    """What a compiled solver depends on besides its sources, for cache keys: the compiler (its name
    and version) and the flags."""
    return "\0".join([CC, compiler_version(CC).split("\n", 1)[0], *_cflags(CC)])


def _run(cmd, cwd=None):
    try:
        r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    except FileNotFoundError:
        raise KinlogError(f"no C compiler: '{cmd[0]}' is not on PATH; set CC to a C99 compiler, or install one "
                          "(Debian/Ubuntu: apt-get install gcc)") from None
    if r.returncode != 0:
        raise BuildError(f"{' '.join(map(str, cmd))} failed:\n{r.stdout}{r.stderr}")
    return r


def _link_inputs(sources):
    """The dyn2b sources the given ones call but do not include, and the libraries to link."""
    given = {Path(s).resolve() for s in sources}
    needed = sources_for(Path(s).read_text() for s in sources)
    return [str(s) for s in needed if s.resolve() not in given], (BLAS_LDLIBS if needed else []) + ["-lm"]


def compile_solver(c_file, out_so, demo_c, out_exe, extra_flags=()):
    """The solver's shared library and its demo program from one compile of the solver: the object is
    linked into both (the demo stands alone, with no run-time path to the library). Compiling the
    solver twice was half the C time of a synthesis."""
    srcs, libs = _link_inputs([c_file])
    inc = [f"-I{DYN2B_INCLUDE}", f"-I{Path(c_file).parent}"]
    with tempfile.TemporaryDirectory(dir=Path(out_so).parent) as tmp:
        obj = Path(tmp) / (Path(c_file).stem + ".o")
        flags = [*_cflags(CC), *extra_flags]
        _run([CC, *flags, *inc, "-c", str(c_file), "-o", str(obj)])
        _run([CC, *flags, "-shared", *inc, str(obj), *srcs, "-o", str(out_so), *libs])
        _run([CC, *flags, *inc, str(demo_c), str(obj), *srcs, "-o", str(out_exe), *libs])
    return Path(out_so), Path(out_exe)


def compile_program(sources, out_exe, extra_flags=()):
    srcs, libs = _link_inputs(sources)
    _run([CC, *_cflags(CC), *extra_flags, f"-I{DYN2B_INCLUDE}", *[f"-I{Path(s).parent}" for s in sources],
          *map(str, sources), *srcs, "-o", str(out_exe), *libs])
    return Path(out_exe)
