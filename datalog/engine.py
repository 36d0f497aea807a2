"""Run rules/*.lp on the input facts with clingo and read back the derived relations.

The rules are stratified Datalog, so the program has exactly one model. Atoms come back as Python
values: strings (IRIs), ints, `Sym` constants, and `Fn(name, args)` function terms.
"""
import time
from pathlib import Path

import clingo

from kinlog.datalog.terms import Fn, Sym, atom_text, term_text  # noqa: F401 (the term language, re-exported)
from kinlog.base.errors import KinlogError
from kinlog.base.paths import RULES

RULES_DIR = RULES


_NUMBER, _STRING, _FUNCTION = clingo.SymbolType.Number, clingo.SymbolType.String, clingo.SymbolType.Function

try:     # clingo's own cffi binding (clingo 5.x), used as its Python layer uses it; see _RawReader
    from clingo._internal import _ffi, _lib
except ImportError:      # pragma: no cover - another clingo build: the public API below still works
    _ffi = _lib = None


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


class _RawReader:
    """Reads clingo symbols through clingo's C API (the cffi binding its Python module is built on),
    keyed by the symbol's 64-bit value, which clingo interns: equal symbols have equal values.

    Why: each property of a public `clingo.Symbol` allocates a C out-parameter, and hashing one for a
    memo calls into C again; reading the 340,000 atoms of a 1000-joint tree cost 1.7 s that way and
    0.5 s this way. Same values as `to_py`."""

    def __init__(self):
        self._char = _ffi.new("char**")
        self._int = _ffi.new("int*")
        self._args = _ffi.new("clingo_symbol_t**")
        self._size = _ffi.new("size_t*")
        self._string = _ffi.string
        self._number, self._str, self._fun = (_lib.clingo_symbol_type_number, _lib.clingo_symbol_type_string,
                                              _lib.clingo_symbol_type_function)
        self.memo = {}

    def name(self, rep):
        _check(_lib.clingo_symbol_name(rep, self._char))
        return self._string(self._char[0]).decode()

    def arguments(self, rep):
        _check(_lib.clingo_symbol_arguments(rep, self._args, self._size))
        arr, n = self._args[0], self._size[0]
        return [arr[i] for i in range(n)]

    def value(self, rep):
        hit = self.memo.get(rep)
        if hit is not None:
            return hit
        t = _lib.clingo_symbol_type(rep)
        if t == self._number:
            _check(_lib.clingo_symbol_number(rep, self._int))
            out = self._int[0]
        elif t == self._str:
            _check(_lib.clingo_symbol_string(rep, self._char))
            out = self._string(self._char[0]).decode()
        elif t == self._fun:
            args = tuple(self.value(a) for a in self.arguments(rep))
            name = self.name(rep)
            out = (Fn(name, args) if args else Sym(name)) if name else args
        else:
            raise KinlogError(f"unexpected clingo symbol {clingo.symbol.Symbol(rep)}")
        self.memo[rep] = out
        return out


def rule_files(rules_dir=RULES_DIR):
    return sorted(Path(rules_dir).glob("*.lp"))


class Model:
    """The derived relations: pred -> set of argument tuples, converted from clingo's symbols on first
    use (converting every atom costs ~10 us each; a synthesis reads a few relations of many).

    `symbols` is either {pred: [symbols]} read from the model, or a _SignatureReader that reads one
    predicate's atoms from the grounder when it is first asked for (see run)."""

    def __init__(self, symbols, stats):
        self._symbols = symbols          # pred -> [clingo symbol values (_RawReader) or clingo.Symbol]
        self._raw = _RawReader() if _lib is not None else None
        self._relations = {}
        self._memo = {}
        self.stats = stats

    def get(self, pred):
        if pred not in self._relations:
            syms = self._symbols.get(pred, ())
            if _lib is not None:
                value, arguments = self._raw.value, self._raw.arguments
                self._relations[pred] = {tuple(map(value, arguments(sym))) for sym in syms}
            else:
                memo = self._memo
                self._relations[pred] = {tuple(to_py(a, memo) for a in sym.arguments) for sym in syms}
        return self._relations[pred]

    @property
    def relations(self):
        return {p: self.get(p) for p in self._symbols}

    def atoms(self):
        for pred in self._symbols:
            for args in self.get(pred):
                yield pred, args


class _SignatureReader:
    """{pred: [symbol values]} read from the grounder's atom base by signature, on first use.

    Valid when the atom base is the model: a stratified program grounds to facts only, so every
    symbolic atom is true (run checks that their numbers are equal). Why: reading all atoms of the
    model and asking each its name was ~1.5 s of a 1000-joint ABA's 410,000 atoms, and a synthesis
    reads under half of them."""

    def __init__(self, ctl):
        self._ctl = ctl                  # keeps the grounder, and so its atoms, alive
        self._atoms = ctl.symbolic_atoms._rep
        self._signatures = {}
        for name, arity, positive in ctl.symbolic_atoms.signatures:
            if positive:
                self._signatures.setdefault(name, []).append(arity)
        self._read = {}

    def __iter__(self):
        return iter(self._signatures)

    def get(self, pred, default=()):
        if pred not in self._signatures:
            return default
        if pred not in self._read:
            atoms, out = self._atoms, []
            sig, it, valid, sym = (_ffi.new("clingo_signature_t*"), _ffi.new("clingo_symbolic_atom_iterator_t*"),
                                   _ffi.new("bool*"), _ffi.new("clingo_symbol_t*"))
            for arity in self._signatures[pred]:
                _check(_lib.clingo_signature_create(pred.encode(), arity, True, sig))
                _check(_lib.clingo_symbolic_atoms_begin(atoms, sig, it))
                while _check(_lib.clingo_symbolic_atoms_is_valid(atoms, it[0], valid)) and valid[0]:
                    _check(_lib.clingo_symbolic_atoms_symbol(atoms, it[0], sym))
                    out.append(sym[0])
                    _check(_lib.clingo_symbolic_atoms_next(atoms, it[0], it))
            self._read[pred] = out
        return self._read[pred]


def _check(ok):
    if not ok:
        raise KinlogError(f"clingo: {_ffi.string(_lib.clingo_error_message()).decode()}")
    return True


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
    symbols = None
    models = 0
    with ctl.solve(yield_=True) as handle:
        for m in handle:
            models += 1
            if _lib is not None:
                size = _ffi.new("size_t*")
                _check(_lib.clingo_model_symbols_size(m._rep, _lib.clingo_show_type_atoms, size))
                atoms = size[0]
                if atoms == len(ctl.symbolic_atoms):        # every grounded atom is true: read by signature
                    symbols = _SignatureReader(ctl)
                    continue
                raw, symbols = _RawReader(), {}
                for sym in m.symbols(atoms=True):
                    rep = sym._rep
                    symbols.setdefault(raw.name(rep), []).append(rep)
            else:
                symbols = {}
                for sym in m.symbols(atoms=True):
                    symbols.setdefault(sym.name, []).append(sym)
                atoms = sum(len(v) for v in symbols.values())
    if models != 1:
        raise KinlogError(f"rules have {models} models; a stratified program has exactly one")
    return Model(symbols, {"ground_s": t1 - t0, "solve_s": time.perf_counter() - t1, "atoms": atoms})
