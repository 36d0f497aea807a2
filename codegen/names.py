"""Stable C identifiers derived from model IRIs (never random): the same model gives the same names."""
import functools
import hashlib
import re

from kinlog.codegen.c_text import KEYWORDS
from kinlog.datalog.engine import Fn, Sym, term_text


@functools.lru_cache(maxsize=1 << 16)    # IRIs recur in many terms (32,000 calls on a 1000-joint tree)
def local_name(iri, segments=1):
    """The last `segments` path or fragment segments of an IRI, as a C identifier fragment."""
    parts = [p for p in re.split(r"[/#:]", str(iri).rstrip("/#")) if p] or ["x"]
    if parts[-1] == "root":      # a link's own frame (<...>/link/L/root): "root" alone names no link
        segments = max(segments, 2)
    tail = "_".join(parts[-segments:])
    tail = re.sub(r"[^A-Za-z0-9]+", "_", tail).strip("_") or "x"
    return ("n" + tail) if tail[0].isdigit() else tail


@functools.lru_cache(maxsize=1 << 16)
def _scoped_name(iri, segments, spaces):
    """local_name, with the instance prefix first for an IRI under an instance's namespace."""
    for ns, prefix in spaces:
        if iri.startswith(ns):
            return f"{prefix}_{local_name(iri[len(ns):], segments)}"
    return local_name(iri, segments)


def term_name(t, segments=1, spaces=()):
    """A term as an identifier fragment; spaces: ((namespace, prefix), ...) of a system's instances,
    longest namespace first (translator/system.py), so that a name says whose it is (left_link7_root)."""
    if isinstance(t, Fn):
        return "_".join([t.name] + [term_name(a, segments, spaces) for a in t.args])
    if isinstance(t, Sym):
        return str(t)
    if isinstance(t, int):
        return f"m{-t}" if t < 0 else str(t)
    if isinstance(t, tuple):
        return "_".join(term_name(a, segments, spaces) for a in t)
    return _scoped_name(str(t), segments, spaces) if spaces else local_name(t, segments)


class Namer:
    """Assigns each term a unique identifier from its IRIs' last path segments, using as many
    segments as it takes to tell colliding terms apart; a short hash of the term is the last resort.
    spaces: a system's instance namespaces and prefixes (term_name)."""

    def __init__(self, terms, spaces=()):
        self.names = {}
        self.spaces = tuple(sorted(spaces, key=lambda x: (-len(x[0]), x)))
        self._assign(set(terms), 1)

    def _assign(self, terms, segments):
        by_name = {}
        for t in terms:
            by_name.setdefault(_not_keyword(term_name(t, segments, self.spaces)), set()).add(t)
        for name, ts in by_name.items():
            if len(ts) == 1:
                self.names[next(iter(ts))] = name
            elif segments < 6:
                self._assign(ts, segments + 1)
            else:
                for t in ts:
                    self.names[t] = f"{name}_{hashlib.sha1(term_text(t).encode()).hexdigest()[:6]}"

    def __getitem__(self, t):
        return self.names[t]


def _not_keyword(name):
    """A name that is a C keyword (a joint called `for`) with an underscore after it."""
    return name + "_" if name in KEYWORDS else name


def c_identifier(text):
    s = re.sub(r"[^A-Za-z0-9]+", "_", text).strip("_").lower() or "x"
    return ("k" + s) if s[0].isdigit() else s


def own_names(iris, prefixes=None):
    """{IRI: the model's own name}: the IRI's last path segment, percent-decoded (a URDF joint 'j.0'
    is rob:joint/j.0, 'a b' rob:joint/a%20b). Where two IRIs share it, as many trailing segments as
    it takes, joined by '/'. Not a C identifier: those come from Namer.
    prefixes: {IRI: instance prefix} for the IRIs of a system's instances (translator/system.py): each
    one's name is PREFIX/its own name among its instance's IRIs."""
    if prefixes:
        groups = {}
        for i in iris:
            groups.setdefault(prefixes.get(i), []).append(i)
        out = {}
        for prefix, group in groups.items():
            names = own_names(group)
            out.update({i: n if prefix is None else f"{prefix}/{n}" for i, n in names.items()})
        return out
    from urllib.parse import unquote

    def tail(iri, k):
        parts = [p for p in re.split(r"[/#]", str(iri).rstrip("/#")) if p] or [str(iri)]
        return "/".join(unquote(p) for p in parts[-k:])

    out, todo, k = {}, set(iris), 1
    while todo:
        by = {}
        for i in todo:
            by.setdefault(tail(i, k), []).append(i)
        todo = set()
        for name, group in by.items():
            if len(group) == 1 or k >= 32:
                for i in group:
                    out[i] = name if len(group) == 1 else str(i)
            else:
                todo |= set(group)
        k += 1
    return out


# -- the solver's own names ------------------------------------------------------------------------------
# What a solver <fn> = <robot>_<query> defines with external linkage, or declares in its header (the table's
# <fn>_k and rows are static, but share the solver's file with the headers it includes).
SYMBOL_SUFFIXES = ("", "_batch", "_ffi", "_update", "_update_ffi", "_default_params", "_out", "_cache", "_k",
                   "_rows", "_update_rows")
# Name spaces taken by what a solver is compiled and linked with, or run beside: dyn2b, BLAS/LAPACK, and
# the POSIX function families (POSIX.1-2017 2.2.2) whose members have the robot_query shape.
RESERVED_PREFIXES = {"dyn2b_": "dyn2b's", "cblas_": "CBLAS's", "lapack_": "LAPACK's", "lapacke_": "LAPACKE's",
                     "pthread_": "POSIX threads'", "sched_": "POSIX scheduling's", "sem_": "POSIX semaphores'",
                     "shm_": "POSIX shared memory's", "mq_": "POSIX message queues'", "aio_": "POSIX aio's",
                     "lio_": "POSIX aio's", "posix_": "POSIX's", "clock_": "POSIX clocks'", "timer_": "POSIX timers'"}


# The longest solver name: its files (lib<fn>.so, cmake/<fn>ConfigVersion.cmake, ...) stay well inside a
# file name's 255 bytes, its symbols inside what any linker keeps.
MAX_FUNCTION_NAME = 128


def function_name(robot, query):
    """The solver's C name <robot>_<query>, checked against the names it must not take: a KinlogError
    that says which name collides and how to choose another (docs/security.md, Names)."""
    from kinlog.base.errors import KinlogError
    fn = f"{robot}_{query}"
    if len(fn) > MAX_FUNCTION_NAME:
        raise KinlogError(f"the solver's name {fn[:60]}... (robot '{robot[:40]}...', query '{query[:40]}') is "
                          f"{len(fn)} characters long, over {MAX_FUNCTION_NAME}; choose a shorter robot or query "
                          "name (CLI: --robot NAME or --name NAME; API: robot=\"NAME\")")
    for suffix in SYMBOL_SUFFIXES:
        problem = reserved(fn + suffix)
        if problem:
            raise KinlogError(f"the solver's name {fn} (robot '{robot}', query '{query}') cannot be used: its "
                              f"symbol {fn + suffix} {problem}; choose another robot or query name (CLI: "
                              "--robot NAME or --name NAME; API: robot=\"NAME\")")
    return fn


def reserved(name):
    """Why a C name with external linkage may not be `name` (None when it may)."""
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
        return "is not a C identifier"
    if name in KEYWORDS:
        return "is a C keyword"
    if name.startswith("_") or "__" in name:
        return "is reserved to the C implementation (a leading underscore or a double underscore)"
    if name.endswith("_t"):
        return "ends in _t, which POSIX reserves for its types"
    for prefix, owner in RESERVED_PREFIXES.items():
        if name.startswith(prefix):
            return f"lies in {owner} name space ({prefix}...)"
    if _runtime_symbol(name):
        return "is already defined by the C library"
    return None


@functools.lru_cache(maxsize=1024)
def _runtime_symbol(name):
    """Whether the C library or the maths library defines `name` (their symbols are in every program that
    loads a solver). Looked up in those libraries, not in this process's global scope, so the answer does
    not depend on what else the process has loaded."""
    for lib in _system_libraries():
        try:
            getattr(lib, name)
            return True
        except AttributeError:
            pass
    return False


@functools.lru_cache(maxsize=1)
def _system_libraries():
    import ctypes
    out = []
    for short, soname in (("c", "libc.so.6"), ("m", "libm.so.6"), ("pthread", "libpthread.so.0"),
                          ("dl", "libdl.so.2"), ("rt", "librt.so.1")):
        try:
            out.append(ctypes.CDLL(soname))
        except OSError:             # not glibc: the C and maths libraries by their own names
            import ctypes.util
            found = ctypes.util.find_library(short) if short in ("c", "m") else None
            if found:
                out.append(ctypes.CDLL(found))
    return out
