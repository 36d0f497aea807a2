"""Stable C identifiers derived from model IRIs (never random): the same model gives the same names."""
import functools
import hashlib
import re

from kinlog.datalog.engine import Fn, Sym, term_text


@functools.lru_cache(maxsize=1 << 16)    # IRIs recur in many terms (32,000 calls on a 1000-joint tree)
def local_name(iri, segments=1):
    """The last `segments` path or fragment segments of an IRI, as a C identifier fragment."""
    parts = [p for p in re.split(r"[/#:]", str(iri).rstrip("/#")) if p] or ["x"]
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
            by_name.setdefault(term_name(t, segments, self.spaces), set()).add(t)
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
