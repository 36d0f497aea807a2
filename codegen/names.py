"""Stable C identifiers derived from model IRIs (never random): the same model gives the same names."""
import hashlib
import re

from datalog.engine import Fn, Sym, term_text


def local_name(iri):
    """The last path or fragment segment of an IRI, as a C identifier fragment."""
    tail = re.split(r"[/#:]", str(iri).rstrip("/#"))[-1] or "x"
    tail = re.sub(r"[^A-Za-z0-9]+", "_", tail).strip("_") or "x"
    return ("n" + tail) if tail[0].isdigit() else tail


def term_name(t):
    if isinstance(t, Fn):
        return "_".join([t.name] + [term_name(a) for a in t.args])
    if isinstance(t, Sym):
        return str(t)
    if isinstance(t, int):
        return f"m{-t}" if t < 0 else str(t)
    if isinstance(t, tuple):
        return "_".join(term_name(a) for a in t)
    return local_name(t)


class Namer:
    """Assigns each term a unique identifier; collisions get a short hash of the full term."""

    def __init__(self, terms):
        by_name = {}
        for t in terms:
            by_name.setdefault(term_name(t), set()).add(t)
        self.names = {}
        for name, ts in by_name.items():
            for t in ts:
                if len(ts) == 1:
                    self.names[t] = name
                else:
                    self.names[t] = f"{name}_{hashlib.sha1(term_text(t).encode()).hexdigest()[:6]}"

    def __getitem__(self, t):
        return self.names[t]


def c_identifier(text):
    s = re.sub(r"[^A-Za-z0-9]+", "_", text).strip("_").lower() or "x"
    return ("k" + s) if s[0].isdigit() else s
