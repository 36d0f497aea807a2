"""Compile generated solvers: C99, -Wall -Wextra -Werror, against dyn2b (headers + libdyn2b.a + BLAS/LAPACK)."""
import os
import subprocess
from pathlib import Path

from kinlog.errors import BuildError

ROOT = Path(__file__).resolve().parent.parent
DYN2B_INC = ROOT / "dyn2b" / "include"
DYN2B_LIB = ROOT / "build" / "dyn2b" / "libdyn2b.a"
CC = os.environ.get("CC", "gcc")
CFLAGS = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "-fPIC"]
LDLIBS = ["-llapack", "-lblas", "-lm"]


def _run(cmd, cwd=None):
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        raise BuildError(f"{' '.join(map(str, cmd))} failed:\n{r.stdout}{r.stderr}")
    return r


def ensure_dyn2b():
    """Build libdyn2b.a if missing (make knows when it is stale)."""
    _run(["make", "-s", "-C", str(ROOT), "-f", "dyn2b/dyn2b.mk", "dyn2b"])


def compile_shared(c_file, out_so, extra_flags=()):
    ensure_dyn2b()
    _run([CC, *CFLAGS, *extra_flags, "-shared", f"-I{DYN2B_INC}", f"-I{Path(c_file).parent}",
          str(c_file), "-o", str(out_so), str(DYN2B_LIB), *LDLIBS])
    return Path(out_so)


def compile_program(sources, out_exe, extra_flags=()):
    ensure_dyn2b()
    _run([CC, *CFLAGS, *extra_flags, f"-I{DYN2B_INC}", *[f"-I{Path(s).parent}" for s in sources],
          *map(str, sources), "-o", str(out_exe), str(DYN2B_LIB), *LDLIBS])
    return Path(out_exe)
