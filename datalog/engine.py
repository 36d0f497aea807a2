"""Run rules/*.lp on the input facts with clingo and read back the derived relations.

The rules are stratified Datalog, so the program has exactly one model. Atoms come back as Python
values: strings (IRIs), ints, `Sym` constants, and `Fn(name, args)` function terms.
"""
import time
from dataclasses import dataclass
from pathlib import Path

import clingo

from kinlog.errors import KinlogError

RULES_DIR = Path(__file__).resolve().parent.parent / "rules"


class Sym(str):
    """A clingo constant such as `revolute`."""

    def __repr__(self):
        return f"Sym({str(self)!r})"


@dataclass(frozen=True)
class Fn:
    """A clingo function term such as pose("...")."""
    name: str
    args: tuple

    def __str__(self):
        return f"{self.name}({','.join(term_text(a) for a in self.args)})"


def term_text(t):
    if isinstance(t, Sym):
        return str(t)
    if isinstance(t, str):
        return '"' + t.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(t, tuple):
        return "(" + ",".join(term_text(a) for a in t) + ("," if len(t) == 1 else "") + ")"
    return str(t)


def atom_text(pred, args):
    return f"{pred}({','.join(term_text(a) for a in args)})" if args else pred


def to_py(sym):
    if sym.type == clingo.SymbolType.Number:
        return sym.number
    if sym.type == clingo.SymbolType.String:
        return sym.string
    if sym.type == clingo.SymbolType.Function:
        args = tuple(to_py(a) for a in sym.arguments)
        if not sym.name:
            return args
        return Fn(sym.name, args) if args else Sym(sym.name)
    raise KinlogError(f"unexpected clingo symbol {sym}")


def rule_files(rules_dir=RULES_DIR):
    return sorted(Path(rules_dir).glob("*.lp"))


class Model:
    """The derived relations: pred -> set of argument tuples."""

    def __init__(self, relations, stats):
        self.relations = relations
        self.stats = stats

    def get(self, pred):
        return self.relations.get(pred, set())

    def atoms(self):
        for pred, rows in self.relations.items():
            for args in rows:
                yield pred, args


def run(facts_text, rules_dir=RULES_DIR, files=None):
    """Ground and solve the rules with the facts; return the unique model."""
    t0 = time.perf_counter()
    ctl = clingo.Control(["--warn=none"])
    files = list(files) if files is not None else rule_files(rules_dir)
    try:
        for f in files:
            ctl.load(str(f))
        ctl.add("base", [], facts_text)
        ctl.ground([("base", [])])
    except RuntimeError as e:
        raise KinlogError(f"rules failed to ground: {e}") from None
    t1 = time.perf_counter()
    relations = {}
    models = 0
    with ctl.solve(yield_=True) as handle:
        for m in handle:
            models += 1
            for sym in m.symbols(atoms=True):
                relations.setdefault(sym.name, set()).add(tuple(to_py(a) for a in sym.arguments))
    if models != 1:
        raise KinlogError(f"rules have {models} models; a stratified program has exactly one")
    return Model(relations, {"ground_s": t1 - t0, "solve_s": time.perf_counter() - t1,
                             "atoms": sum(len(v) for v in relations.values())})
