"""Run rules/*.lp on the input facts with clingo and read back the derived relations.

The rules are stratified Datalog, so the program has exactly one model. Atoms come back as Python
values: strings (IRIs), ints, `Sym` constants, and `Fn(name, args)` function terms.
"""
import time
from pathlib import Path

import clingo

from datalog.terms import Fn, Sym, atom_text, term_text  # noqa: F401 (the term language, re-exported)
from kinlog.errors import KinlogError

RULES_DIR = Path(__file__).resolve().parent.parent / "rules"


_NUMBER, _STRING, _FUNCTION = clingo.SymbolType.Number, clingo.SymbolType.String, clingo.SymbolType.Function


def to_py(sym, memo=None):
    """A clingo symbol as a Python value; `memo` shares the conversion of repeated subterms (IRIs recur
    in thousands of atoms, and every access to a clingo symbol is a call into the C library)."""
    if memo is not None:
        hit = memo.get(sym)
        if hit is not None:
            return hit
    t = sym.type
    if t == _NUMBER:
        out = sym.number
    elif t == _STRING:
        out = sym.string
    elif t == _FUNCTION:
        args = tuple(to_py(a, memo) for a in sym.arguments)
        name = sym.name
        out = (Fn(name, args) if args else Sym(name)) if name else args
    else:
        raise KinlogError(f"unexpected clingo symbol {sym}")
    if memo is not None:
        memo[sym] = out
    return out


def rule_files(rules_dir=RULES_DIR):
    return sorted(Path(rules_dir).glob("*.lp"))


class Model:
    """The derived relations: pred -> set of argument tuples, converted from clingo's symbols on first
    use (converting every atom costs ~10 us each; a synthesis reads a few relations of many)."""

    def __init__(self, symbols, stats):
        self._symbols = symbols          # pred -> [clingo.Symbol]
        self._relations = {}
        self._memo = {}
        self.stats = stats

    def get(self, pred):
        if pred not in self._relations:
            memo = self._memo
            self._relations[pred] = {tuple(to_py(a, memo) for a in sym.arguments) for sym in self._symbols.get(pred, ())}
        return self._relations[pred]

    @property
    def relations(self):
        return {p: self.get(p) for p in self._symbols}

    def atoms(self):
        for pred in self._symbols:
            for args in self.get(pred):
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
    symbols = {}
    models = 0
    with ctl.solve(yield_=True) as handle:
        for m in handle:
            models += 1
            for sym in m.symbols(atoms=True):
                symbols.setdefault(sym.name, []).append(sym)
    if models != 1:
        raise KinlogError(f"rules have {models} models; a stratified program has exactly one")
    return Model(symbols, {"ground_s": t1 - t0, "solve_s": time.perf_counter() - t1,
                           "atoms": sum(len(v) for v in symbols.values())})
