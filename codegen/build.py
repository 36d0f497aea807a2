"""Compile generated solvers: C99, -Wall -Wextra -Werror -pedantic, with the dyn2b files they use.

dyn2b is mostly static inline kernels in headers; the few functions defined in dyn2b/src (BLAS/LAPACK
wrappers) are compiled in only when a solver calls them, and only then are BLAS and LAPACK linked. The
same dependency scan says which files a self-contained package (codegen/package.py) must carry.
"""
import functools
import os
import re
import subprocess
import tempfile
from pathlib import Path

from kinlog.base.errors import BuildError, KinlogError
from kinlog.base.paths import DYN2B, DYN2B_INCLUDE

DYN2B_INC = DYN2B_INCLUDE
CC = os.environ.get("CC", "gcc")
CFLAGS = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "-fPIC"]
# gcc only: its strlen pass has nothing to do in a solver (no strings: the same machine code for every
# Gen3 solver) but folds loads from a long solver's constant table (lower.py tabulate): 40 % of a
# 1000-joint ABA's compile and 360 MB of the compiler's memory.
GCC_FLAGS = ["-fno-optimize-strlen"]
BLAS_LDLIBS = ["-llapack", "-lblas"]

_DEFINED = re.compile(r"^(?:DYN2B_(?:INLINE|OUTLINE)\s+|static\s+inline\s+)?(?:const\s+)?(?:void|int|double)\s*\*?\s*(dyn2b_\w+)\s*\(", re.M)
_INCLUDE = re.compile(r'^#include\s+"([\w.]+)"', re.M)
_CALLED = re.compile(r"\bdyn2b_\w+")


@functools.lru_cache(maxsize=1)
def dyn2b_index():
    """{function: header file name} for every function dyn2b's headers define or declare, and
    {source file: [functions it defines]} for dyn2b/src (the non-inline ones)."""
    headers = {}
    for h in sorted((DYN2B_INC / "dyn2b").glob("*.h")):
        for name in _DEFINED.findall(h.read_text()):
            headers.setdefault(name, h.name)
    sources = {}
    for c in sorted((DYN2B / "src").glob("*.c")):
        if c.name != "export.c":       # export.c re-emits the inline kernels for libdyn2b.so only
            sources[c.name] = _DEFINED.findall(c.read_text())
    return headers, sources


def header_closure(names):
    """The dyn2b headers (file names) that `names` include, transitively, with themselves."""
    todo, seen = list(names), set()
    while todo:
        h = todo.pop()
        if h not in seen:
            seen.add(h)
            todo += _INCLUDE.findall((DYN2B_INC / "dyn2b" / h).read_text())
    return sorted(seen)


def headers_for(functions):
    """The dyn2b headers that define `functions` (a name ending in '_' stands for every name it begins)."""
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


@functools.lru_cache(maxsize=None)
def _cflags(cc):
    try:
        version = subprocess.run([cc, "--version"], capture_output=True, text=True).stdout
    except OSError:
        version = ""
    return CFLAGS + (GCC_FLAGS if "Free Software Foundation" in version and "clang" not in version else [])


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
    inc = [f"-I{DYN2B_INC}", f"-I{Path(c_file).parent}"]
    with tempfile.TemporaryDirectory(dir=Path(out_so).parent) as tmp:
        obj = Path(tmp) / (Path(c_file).stem + ".o")
        flags = [*_cflags(CC), *extra_flags]
        _run([CC, *flags, *inc, "-c", str(c_file), "-o", str(obj)])
        _run([CC, *flags, "-shared", *inc, str(obj), *srcs, "-o", str(out_so), *libs])
        _run([CC, *flags, *inc, str(demo_c), str(obj), *srcs, "-o", str(out_exe), *libs])
    return Path(out_so), Path(out_exe)


def compile_program(sources, out_exe, extra_flags=()):
    srcs, libs = _link_inputs(sources)
    _run([CC, *_cflags(CC), *extra_flags, f"-I{DYN2B_INC}", *[f"-I{Path(s).parent}" for s in sources],
          *map(str, sources), *srcs, "-o", str(out_exe), *libs])
    return Path(out_exe)
