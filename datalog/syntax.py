"""Parser, term model and term order for kinlog's rule subset (explainer side).

This module is used by :mod:`datalog.provenance` (the explainer) only.  The
independent proof checker (:mod:`datalog.checker`) has its own parser and
evaluator and does not import this module.

Ground terms are plain Python values:

* integers        -> ``int``
* strings         -> ``str``
* constants       -> ``(name,)``            (a function of arity 0)
* functions       -> ``(name, a1, ..., an)``; tuples have the name ``""``
* ``#inf``/``#sup`` -> :data:`INF` / :data:`SUP`

An atom ``p(t1,..,tn)`` is stored as the pair ``(("p", n), (t1,..,tn))``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field


class DatalogError(Exception):
    """A syntax or semantic error; the message starts with ``file:line:``."""

    def __init__(self, file, line, msg):
        self.file, self.line, self.msg = file, line, msg
        super().__init__(f"{file}:{line}: {msg}")


class _Special:
    __slots__ = ("name", "rank")

    def __init__(self, name, rank):
        self.name, self.rank = name, rank

    def __repr__(self):
        return self.name

    def __reduce__(self):
        return (_special, (self.name,))


INF = _Special("#inf", 0)
SUP = _Special("#sup", 6)


def _special(name):
    return INF if name == "#inf" else SUP


# ---------------------------------------------------------------- term order
def term_key(v):
    """Sort key reproducing clingo's total term order.

    #inf < integers < constants (arity-0 functions, by name) < strings
    < functions of arity >= 1 (by arity, then name, then arguments) < #sup.
    """
    t = type(v)
    if t is int:
        return (1, v)
    if t is str:
        return (3, v)
    if t is tuple:
        if len(v) == 1:
            return (2, v[0])
        return (4, len(v) - 1, v[0], tuple(term_key(a) for a in v[1:]))
    if v is INF:
        return (0,)
    if v is SUP:
        return (6,)
    raise TypeError(f"not a term: {v!r}")


def compare(op, a, b):
    if op == "=":
        return a == b
    if op == "!=":
        return a != b
    if type(a) is int and type(b) is int:
        ka, kb = a, b
    else:
        ka, kb = term_key(a), term_key(b)
    if op == "<":
        return ka < kb
    if op == "<=":
        return ka <= kb
    if op == ">":
        return ka > kb
    if op == ">=":
        return ka >= kb
    raise ValueError(op)


# ------------------------------------------------------------------ printing
def _escape(s):
    return s.replace("\\", "\\\\").replace("\n", "\\n").replace('"', '\\"')


def term_str(v):
    """Render a ground term exactly as clingo prints it."""
    t = type(v)
    if t is int:
        return str(v)
    if t is str:
        return '"' + _escape(v) + '"'
    if t is tuple:
        name = v[0]
        if len(v) == 1:
            return name if name else "()"
        inner = ",".join(term_str(a) for a in v[1:])
        if not name and len(v) == 2:
            return "(" + inner + ",)"
        return name + "(" + inner + ")"
    if isinstance(v, _Special):
        return v.name
    raise TypeError(f"not a term: {v!r}")


def atom_str(pred, args):
    name = pred[0]
    if not args:
        return name
    return name + "(" + ",".join(term_str(a) for a in args) + ")"


# ----------------------------------------------------------------------- AST
class Undefined(Exception):
    """Arithmetic on non-integers or division by zero (clingo drops the instance)."""


@dataclass(frozen=True)
class Val:
    v: object

    def vars(self):
        return set()


@dataclass(frozen=True)
class Var:
    name: str

    def vars(self):
        return {self.name}


@dataclass(frozen=True)
class Anon:
    """The anonymous variable ``_`` (each occurrence is distinct)."""

    uid: int

    def vars(self):
        return set()


@dataclass(frozen=True)
class Fn:
    name: str
    args: tuple

    def vars(self):
        s = set()
        for a in self.args:
            s |= a.vars()
        return s


@dataclass(frozen=True)
class BinOp:
    op: str
    l: object
    r: object

    def vars(self):
        return self.l.vars() | self.r.vars()


@dataclass(frozen=True)
class Neg:
    t: object

    def vars(self):
        return self.t.vars()


@dataclass(frozen=True)
class Pool:
    """``(a; b)`` or the argument tuples of ``p(a, b; c, d)`` (``args=True``): one rule per choice."""

    alts: tuple
    args: bool = False

    def vars(self):      # "#pool": never folded to a value (the parser expands it)
        out = {"#pool"}
        for a in self.alts:
            for t in (a if self.args else (a,)):
                out |= t.vars()
        return out


@dataclass(frozen=True)
class Range:
    """``lo..hi``: one rule per integer from lo to hi."""

    lo: object
    hi: object

    def vars(self):
        return {"#pool"} | self.lo.vars() | self.hi.vars()


def has_anon(t):
    if isinstance(t, Anon):
        return True
    if isinstance(t, Fn):
        return any(has_anon(a) for a in t.args)
    if isinstance(t, (BinOp,)):
        return has_anon(t.l) or has_anon(t.r)
    if isinstance(t, Neg):
        return has_anon(t.t)
    return False


def is_pattern(t):
    """True if the term contains no arithmetic (can be matched / unified)."""
    if isinstance(t, (Val, Var, Anon)):
        return True
    if isinstance(t, Fn):
        return all(is_pattern(a) for a in t.args)
    return False


def _div(a, b):
    if b == 0:
        raise Undefined()
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b >= 0) else -q


def _mod(a, b):
    if b == 0:
        raise Undefined()
    return a - b * _div(a, b)


def evaluate(t, b):
    """Evaluate term ``t`` under binding ``b`` (all variables must be bound)."""
    c = t.__class__
    if c is Val:
        return t.v
    if c is Var:
        return b[t.name]
    if c is Fn:
        return (t.name,) + tuple(evaluate(a, b) for a in t.args)
    if c is BinOp:
        x, y = evaluate(t.l, b), evaluate(t.r, b)
        if type(x) is not int or type(y) is not int:
            raise Undefined()
        op = t.op
        if op == "+":
            return x + y
        if op == "-":
            return x - y
        if op == "*":
            return x * y
        if op == "/":
            return _div(x, y)
        return _mod(x, y)
    if c is Neg:
        x = evaluate(t.t, b)
        if type(x) is not int:
            raise Undefined()
        return -x
    raise Undefined()  # Anon


def match(t, v, b):
    """Match pattern ``t`` against ground value ``v``; extend ``b`` in place.

    Returns False on mismatch (``b`` may then be partially extended: callers
    pass a fresh copy).  Arithmetic sub-terms must be fully bound.
    """
    c = t.__class__
    if c is Val:
        return t.v == v
    if c is Var:
        n = t.name
        if n in b:
            return b[n] == v
        b[n] = v
        return True
    if c is Anon:
        return True
    if c is Fn:
        if type(v) is not tuple or len(v) != len(t.args) + 1 or v[0] != t.name:
            return False
        for a, x in zip(t.args, v[1:]):
            if not match(a, x, b):
                return False
        return True
    try:
        return evaluate(t, b) == v
    except Undefined:
        return False


def term_src(t):
    """Render a (possibly non-ground) term in rule syntax."""
    c = t.__class__
    if c is Val:
        return term_str(t.v)
    if c is Var:
        return t.name
    if c is Anon:
        return "_"
    if c is Fn:
        inner = ",".join(term_src(a) for a in t.args)
        if not t.name:
            return "(" + inner + ("," if len(t.args) == 1 else "") + ")"
        return t.name + ("(" + inner + ")" if t.args else "")
    if c is BinOp:
        return "(" + term_src(t.l) + t.op + term_src(t.r) + ")"
    if c is Neg:
        return "-" + term_src(t.t)
    raise TypeError(t)


def ground_src(t, b):
    """Render a term with the binding applied; unbound/anonymous stay symbolic."""
    c = t.__class__
    if c is Var and t.name in b:
        return term_str(b[t.name])
    if c is Fn:
        inner = ",".join(ground_src(a, b) for a in t.args)
        if not t.name:
            return "(" + inner + ("," if len(t.args) == 1 else "") + ")"
        return t.name + ("(" + inner + ")" if t.args else "")
    if c in (BinOp, Neg):
        try:
            return term_str(evaluate(t, b))
        except (KeyError, Undefined):
            pass
    return term_src(t)


@dataclass
class Atom:
    name: str
    args: tuple

    @property
    def pred(self):
        return (self.name, len(self.args))

    def vars(self):
        s = set()
        for a in self.args:
            s |= a.vars()
        return s

    def src(self):
        if not self.args:
            return self.name
        return self.name + "(" + ",".join(term_src(a) for a in self.args) + ")"

    def ground_src(self, b):
        if not self.args:
            return self.name
        return self.name + "(" + ",".join(ground_src(a, b) for a in self.args) + ")"


@dataclass
class Lit:
    """Positive (``neg=False``) or default-negated atom literal."""

    atom: Atom
    neg: bool = False

    def vars(self):
        return self.atom.vars()

    def src(self):
        return ("not " if self.neg else "") + self.atom.src()


@dataclass
class Cmp:
    op: str
    l: object
    r: object

    def vars(self):
        return self.l.vars() | self.r.vars()

    def src(self):
        return term_src(self.l) + self.op + term_src(self.r)


@dataclass
class AggElem:
    terms: tuple
    cond: tuple  # of Lit / Cmp

    def vars(self):
        s = set()
        for t in self.terms:
            s |= t.vars()
        for c in self.cond:
            s |= c.vars()
        return s

    def src(self):
        s = ",".join(term_src(t) for t in self.terms)
        if self.cond:
            s += ":" + ",".join(c.src() for c in self.cond)
        return s


@dataclass
class Agg:
    func: str  # count, sum, min, max
    elems: tuple
    lguard: tuple | None  # (term, op): term op AGG
    rguard: tuple | None  # (op, term): AGG op term

    def elem_vars(self):
        s = set()
        for e in self.elems:
            s |= e.vars()
        return s

    def guard_vars(self):
        s = set()
        if self.lguard:
            s |= self.lguard[0].vars()
        if self.rguard:
            s |= self.rguard[1].vars()
        return s

    def vars(self):
        return self.elem_vars() | self.guard_vars()

    def src(self):
        s = ""
        if self.lguard:
            s += term_src(self.lguard[0]) + self.lguard[1]
        s += "#" + self.func + "{" + ";".join(e.src() for e in self.elems) + "}"
        if self.rguard:
            s += self.rguard[0] + term_src(self.rguard[1])
        return s


@dataclass
class Rule:
    head: Atom
    body: list
    file: str
    line: int
    text: str
    index: int = 0  # position of the rule in the program
    ground_head: tuple | None = None  # for facts

    def src(self):
        if not self.body:
            return self.head.src() + "."
        return self.head.src() + " :- " + ", ".join(l.src() for l in self.body) + "."


@dataclass
class Program:
    rules: list = field(default_factory=list)
    consts: dict = field(default_factory=dict)
    shows: list = field(default_factory=list)  # (name, arity) of `#show p/n.`
    show_all_default: bool = True


# --------------------------------------------------------------------- lexer
_TOKEN_RE = re.compile(
    r"""
    (?P<ws>[ \t\r]+)
  | (?P<nl>\n)
  | (?P<bcomment>%\*)
  | (?P<comment>%[^\n]*)
  | (?P<string>"(?:[^"\\\n]|\\.)*")
  | (?P<number>[0-9]+)
  | (?P<directive>\#[a-z]+)
  | (?P<var>_*[A-Z][A-Za-z0-9_']*)
  | (?P<id>_*[a-z][A-Za-z0-9_']*)
  | (?P<anon>_)
  | (?P<op>:-|!=|<=|>=|==|\.\.|\*\*|[-+*/\\(),.;:{}=<>|&@^?~\[\]!'])
""",
    re.VERBOSE,
)

_DIRECTIVES = {"#count", "#sum", "#min", "#max", "#show", "#const", "#program", "#inf", "#sup"}
_CMP = {"=", "!=", "<", "<=", ">", ">="}


@dataclass
class Tok:
    kind: str
    val: str
    line: int
    pos: int


def tokenize(text, file):
    toks = []
    line = 1
    i = 0
    n = len(text)
    while i < n:
        m = _TOKEN_RE.match(text, i)
        if not m:
            raise DatalogError(file, line, f"unexpected character {text[i]!r}")
        kind = m.lastgroup
        val = m.group(kind)
        if kind == "nl":
            line += 1
        elif kind == "bcomment":
            j = text.find("*%", m.end())
            if j < 0:
                raise DatalogError(file, line, "unterminated %* comment")
            line += text.count("\n", i, j + 2)
            i = j + 2
            continue
        elif kind in ("ws", "comment"):
            pass
        else:
            if kind == "directive" and val not in _DIRECTIVES:
                raise DatalogError(file, line, f"unsupported directive {val}")
            if kind == "op" and val in ("**", "|", "&", "@", "^", "?", "~", "[", "]", "!", "'"):
                raise DatalogError(file, line, f"unsupported construct {val!r}")
            if kind == "op" and val == "==":
                raise DatalogError(file, line, "unsupported operator '==' (use '=')")
            toks.append(Tok(kind, val, line, m.start()))
        i = m.end()
    toks.append(Tok("eof", "", line, n))
    return toks


def unescape(lit, file, line):
    out = []
    i = 1
    end = len(lit) - 1
    while i < end:
        ch = lit[i]
        if ch == "\\":
            nx = lit[i + 1]
            if nx == "n":
                out.append("\n")
            elif nx == "\\":
                out.append("\\")
            elif nx == '"':
                out.append('"')
            else:
                raise DatalogError(file, line, f"unsupported string escape \\{nx}")
            i += 2
        else:
            out.append(ch)
            i += 1
    return "".join(out)


# -------------------------------------------------------------------- parser
class _Parser:
    def __init__(self, text, file, prog, anon_counter):
        self.text = text
        self.file = file
        self.toks = tokenize(text, file)
        self.i = 0
        self.prog = prog
        self.anon = anon_counter

    # helpers
    def peek(self, k=0):
        return self.toks[self.i + k]

    def next(self):
        t = self.toks[self.i]
        self.i += 1
        return t

    def err(self, msg, tok=None):
        tok = tok or self.peek()
        return DatalogError(self.file, tok.line, msg)

    def expect(self, val):
        t = self.next()
        if t.val != val or t.kind in ("string",):
            raise self.err(f"expected {val!r}, found {t.val or 'end of file'!r}", t)
        return t

    def at(self, val):
        t = self.peek()
        return t.kind in ("op", "directive", "id") and t.val == val

    # statements
    def parse(self):
        while self.peek().kind != "eof":
            self.statement()

    def skip_statement(self):
        while True:
            t = self.next()
            if t.kind == "eof":
                raise self.err("unterminated statement", t)
            if t.kind == "op" and t.val == ".":
                return

    def statement(self):
        t = self.peek()
        if t.kind == "directive":
            if t.val == "#show":
                self.next()
                if self.at("."):
                    self.next()
                    self.prog.show_all_default = True
                    return
                if self.peek().kind == "id" and self.peek(1).val == "/" and self.peek(2).kind == "number" \
                        and self.peek(3).val == ".":
                    self.prog.shows.append((self.peek().val, int(self.peek(2).val)))
                    self.i += 4
                    return
                self.skip_statement()
                return
            if t.val == "#program":
                self.next()
                name = self.next()
                if name.val != "base":
                    raise self.err(f"unsupported #program {name.val} (only base)", name)
                self.expect(".")
                return
            if t.val == "#const":
                self.next()
                name = self.next()
                if name.kind != "id":
                    raise self.err("expected constant name after #const", name)
                self.expect("=")
                term = self.term()
                self.expect(".")
                try:
                    value = evaluate(term, {})
                except (Undefined, KeyError):
                    raise self.err("#const value must be ground", name)
                self.prog.consts.setdefault(name.val, value)
                return
            raise self.err(f"unexpected {t.val}")
        start = t
        if t.kind == "op" and t.val == ":-":
            raise self.err("integrity constraints are not supported (derive error(...) facts instead)")
        head = self.head_atom()
        body = []
        if self.at(":-"):
            self.next()
            body.append(self.literal())
            while self.at(",") or self.at(";"):
                self.next()
                body.append(self.literal())
        end = self.peek()
        if not self.at("."):
            if self.at(";") or self.at("|"):
                raise self.err("disjunctive heads are not supported")
            raise self.err(f"expected '.' at end of rule, found {end.val or 'end of file'!r}")
        self.next()
        text = " ".join(self.text[start.pos:end.pos + 1].split())
        # pools and intervals: one rule per choice (gringo's expansion), in the head (an interval only
        # there) and in positive body atoms
        for lit in body:
            pooled = _pooled(lit.atom.args if isinstance(lit, Lit) else _lit_terms(lit))
            if pooled and not (isinstance(lit, Lit) and not lit.neg):
                raise self.err("a pool or interval may stand only in the head or in a positive body atom", start)
            if pooled and _pooled(lit.atom.args, ranges=True):
                raise self.err("an interval may stand only in the head", start)
        alternatives = [[h] for h in self.expand_atom(head, start)]
        for lit in body:
            opts = [Lit(a, False) for a in self.expand_atom(lit.atom, start)] \
                if isinstance(lit, Lit) and not lit.neg else [lit]
            alternatives = [alt + [o] for alt in alternatives for o in opts]
        for alt in alternatives:
            self.prog.rules.append(Rule(alt[0], alt[1:], self.file, start.line, text, len(self.prog.rules)))

    def expand_atom(self, atom, tok):
        return [Atom(atom.name, args) for args in self.expand_args(atom.args, tok)]

    def expand_args(self, args, tok):
        if len(args) == 1 and isinstance(args[0], Pool) and args[0].args:
            return [c for alt in args[0].alts for c in self.expand_args(alt, tok)]
        out = [()]
        for a in args:
            out = [c + (x,) for c in out for x in self.expand_term(a, tok)]
        return out

    def expand_term(self, t, tok):
        if isinstance(t, Pool):
            return [y for a in t.alts for y in self.expand_term(a, tok)]
        if isinstance(t, Range):
            lo, hi = t.lo, t.hi
            if not (isinstance(lo, Val) and isinstance(hi, Val) and type(lo.v) is int and type(hi.v) is int):
                raise self.err("an interval's bounds must be integers", tok)
            return [Val(i) for i in range(lo.v, hi.v + 1)]
        if isinstance(t, Fn):
            return [_mkfn(t.name, list(c)) for c in self.expand_args(t.args, tok)]
        if isinstance(t, BinOp):
            return [_fold(BinOp(t.op, a, b)) for a in self.expand_term(t.l, tok) for b in self.expand_term(t.r, tok)]
        if isinstance(t, Neg):
            return [_fold(Neg(a)) for a in self.expand_term(t.t, tok)]
        return [t]

    def head_atom(self):
        t = self.peek()
        if t.kind == "directive" and t.val in ("#count", "#sum", "#min", "#max"):
            raise self.err("aggregates in rule heads are not supported")
        if t.kind == "op" and t.val == "{":
            raise self.err("choice rules are not supported")
        if t.kind == "op" and t.val == "-":
            raise self.err("classical negation is not supported")
        if t.kind == "id" and t.val == "not":
            raise self.err("negation in rule heads is not supported")
        return self.atom()

    def atom(self):
        t = self.next()
        if t.kind != "id" or t.val == "not":
            raise self.err(f"expected an atom, found {t.val or 'end of file'!r}", t)
        args = ()
        if self.at("("):
            self.next()
            args = self.term_list(")")
        return Atom(t.val, tuple(args))

    def term_list(self, close):
        args = []
        if self.at(close):
            self.next()
            return args
        args.append(self.term())
        alts = []
        while self.at(",") or self.at(";"):
            if self.next().val == ";":             # p(a, b; c, d): a pool of argument tuples
                alts.append(tuple(args))
                args = []
            args.append(self.term())
        self.expect(close)
        if alts:
            alts.append(tuple(args))
            if len({len(a) for a in alts}) != 1:
                raise self.err("the tuples of a pool differ in length")
            return [Pool(tuple(alts), args=True)]
        return args

    def literal(self):
        t = self.peek()
        if t.kind == "id" and t.val == "not":
            self.next()
            if self.at("not"):
                raise self.err("double negation is not supported")
            a = self.atom()
            if self.peek().kind == "op" and self.peek().val in _CMP:
                raise self.err("negated comparisons are not supported")
            return Lit(a, True)
        if t.kind == "directive" and t.val in ("#count", "#sum", "#min", "#max"):
            return self.aggregate(None)
        if t.kind == "op" and t.val == "-":
            if self.peek(1).kind == "id" and self.peek(2).val in ("(", ",", ".", ";", ":"):
                raise self.err("classical negation is not supported")
        lhs = self.term()
        op = self.peek()
        if op.kind == "op" and op.val in _CMP:
            self.next()
            nt = self.peek()
            if nt.kind == "directive" and nt.val in ("#count", "#sum", "#min", "#max"):
                return self.aggregate((lhs, op.val))
            rhs = self.term()
            if self.peek().kind == "op" and self.peek().val in _CMP:
                raise self.err("chained comparisons are not supported")
            return Cmp(op.val, lhs, rhs)
        if isinstance(lhs, Fn) and lhs.name:
            return Lit(Atom(lhs.name, lhs.args), False)
        if isinstance(lhs, Val) and type(lhs.v) is tuple and lhs.v[0]:
            return Lit(Atom(lhs.v[0], tuple(Val(a) for a in lhs.v[1:])), False)
        raise self.err(f"expected a literal, found {term_src(lhs)!r}", t)

    def aggregate(self, lguard):
        t = self.next()
        func = t.val[1:]
        self.expect("{")
        elems = []
        if not self.at("}"):
            elems.append(self.agg_elem())
            while self.at(";"):
                self.next()
                elems.append(self.agg_elem())
        self.expect("}")
        rguard = None
        op = self.peek()
        if op.kind == "op" and op.val in _CMP:
            self.next()
            rguard = (op.val, self.term())
        if lguard is None and rguard is None:
            raise self.err(f"aggregate #{func} without a bound", t)
        return Agg(func, tuple(elems), lguard, rguard)

    def agg_elem(self):
        terms = []
        if not self.at(":"):
            terms.append(self.term())
            while self.at(","):
                self.next()
                terms.append(self.term())
        cond = []
        if self.at(":"):
            self.next()
            cond.append(self.cond_literal())
            while self.at(","):
                self.next()
                cond.append(self.cond_literal())
        return AggElem(tuple(terms), tuple(cond))

    def cond_literal(self):
        t = self.peek()
        if t.kind == "directive" and t.val in ("#count", "#sum", "#min", "#max"):
            raise self.err("nested aggregates are not supported")
        lit = self.literal()
        return lit

    # terms
    def term(self):
        t = self.mul()
        while self.peek().kind == "op" and self.peek().val in ("+", "-"):
            op = self.next().val
            t = _fold(BinOp(op, t, self.mul()))
        if self.at(".."):
            self.next()
            t = Range(t, self.term())
        return t

    def mul(self):
        t = self.unary()
        while self.peek().kind == "op" and self.peek().val in ("*", "/", "\\"):
            op = self.next().val
            t = _fold(BinOp(op, t, self.unary()))
        return t

    def unary(self):
        if self.at("-"):
            tok = self.next()
            inner = self.unary()
            if isinstance(inner, Val) and type(inner.v) is tuple:
                raise self.err("classical negation / negated constants are not supported", tok)
            return _fold(Neg(inner))
        return self.primary()

    def primary(self):
        t = self.next()
        k = t.kind
        if k == "number":
            return Val(int(t.val))
        if k == "string":
            return Val(unescape(t.val, self.file, t.line))
        if k == "var":
            return Var(t.val)
        if k == "anon":
            self.anon[0] += 1
            return Anon(self.anon[0])
        if k == "directive" and t.val in ("#inf", "#sup"):
            return Val(INF if t.val == "#inf" else SUP)
        if k == "id":
            if t.val == "not":
                raise self.err("unexpected 'not'", t)
            if self.at("("):
                self.next()
                args = self.term_list(")")
                return _mkfn(t.val, args)
            return Val((t.val,))
        if k == "op" and t.val == "(":
            if self.at(")"):
                self.next()
                return Val(("",))
            first = self.term()
            if self.at(")"):
                self.next()
                return first
            if self.at(";"):                       # (a; b; ...): a pool of terms
                alts = [first]
                while self.at(";"):
                    self.next()
                    alts.append(self.term())
                self.expect(")")
                return Pool(tuple(alts))
            args = [first]
            while self.at(","):
                self.next()
                if self.at(")"):
                    break
                args.append(self.term())
            self.expect(")")
            return _mkfn("", args)
        raise self.err(f"unexpected {t.val or 'end of file'!r}", t)


def _pooled(terms, ranges=False):
    """Whether the terms hold a pool or an interval (ranges: an interval)."""
    for t in terms:
        if isinstance(t, Range) or (isinstance(t, Pool) and not ranges):
            return True
        if isinstance(t, Pool) and any(_pooled(a if t.args else (a,), ranges) for a in t.alts):
            return True
        if isinstance(t, Fn) and _pooled(t.args, ranges):
            return True
        if isinstance(t, BinOp) and _pooled((t.l, t.r), ranges):
            return True
        if isinstance(t, Neg) and _pooled((t.t,), ranges):
            return True
    return False


def _lit_terms(lit):
    """The terms of a comparison or an aggregate (for the check that they hold no pool)."""
    if isinstance(lit, Cmp):
        return (lit.l, lit.r)
    if isinstance(lit, Agg):
        out = [g[0] for g in (lit.lguard,) if g] + [g[1] for g in (lit.rguard,) if g]
        for e in lit.elems:
            out += list(e.terms)
            for c in e.cond:
                out += list(c.atom.args if isinstance(c, Lit) else _lit_terms(c))
        return tuple(out)
    return ()


def _mkfn(name, args):
    if all(isinstance(a, Val) for a in args):
        return Val((name,) + tuple(a.v for a in args))
    return Fn(name, tuple(args))


def _fold(t):
    if not t.vars() and not has_anon(t):
        try:
            return Val(evaluate(t, {}))
        except Undefined:
            return t
    return t


# ---------------------------------------------------------- const substitution
def _subst_value(v, consts):
    if type(v) is tuple:
        if len(v) == 1 and v[0] in consts:
            return consts[v[0]]
        return (v[0],) + tuple(_subst_value(a, consts) for a in v[1:])
    return v


def _subst_term(t, consts):
    c = t.__class__
    if c is Val:
        return Val(_subst_value(t.v, consts))
    if c is Fn:
        return _mkfn(t.name, [_subst_term(a, consts) for a in t.args])
    if c is BinOp:
        return _fold(BinOp(t.op, _subst_term(t.l, consts), _subst_term(t.r, consts)))
    if c is Neg:
        return _fold(Neg(_subst_term(t.t, consts)))
    return t


def _subst_atom(a, consts):
    return Atom(a.name, tuple(_subst_term(x, consts) for x in a.args))


def _subst_lit(l, consts):
    if isinstance(l, Lit):
        return Lit(_subst_atom(l.atom, consts), l.neg)
    if isinstance(l, Cmp):
        return Cmp(l.op, _subst_term(l.l, consts), _subst_term(l.r, consts))
    if isinstance(l, Agg):
        elems = tuple(AggElem(tuple(_subst_term(t, consts) for t in e.terms),
                              tuple(_subst_lit(c, consts) for c in e.cond)) for e in l.elems)
        lg = (_subst_term(l.lguard[0], consts), l.lguard[1]) if l.lguard else None
        rg = (l.rguard[0], _subst_term(l.rguard[1], consts)) if l.rguard else None
        return Agg(l.func, elems, lg, rg)
    raise TypeError(l)


def parse_program(sources):
    """Parse ``[(file_name, text), ...]`` into one :class:`Program`.

    ``#const`` definitions apply to all files (as in clingo); the first
    definition of a name wins.
    """
    prog = Program()
    anon = [0]
    for name, text in sources:
        _Parser(text, name, prog, anon).parse()
    if prog.consts:
        # constants may refer to other constants
        for k in list(prog.consts):
            prog.consts[k] = _subst_value(prog.consts[k], prog.consts)
        for r in prog.rules:
            r.head = _subst_atom(r.head, prog.consts)
            r.body = [_subst_lit(l, prog.consts) for l in r.body]
    for r in prog.rules:
        if not r.body:
            try:
                r.ground_head = tuple(evaluate(a, {}) for a in r.head.args)
            except (KeyError, Undefined):
                raise DatalogError(r.file, r.line, "fact is not ground") from None
    return prog


def parse_facts(text, file="facts.lp"):
    """Parse a facts file: returns a list of ``(pred, args)`` ground atoms."""
    prog = parse_program([(file, text)])
    out = []
    for r in prog.rules:
        if r.body:
            raise DatalogError(file, r.line, "facts file may only contain ground facts")
        out.append((r.head.pred, r.ground_head))
    return out


def parse_atom(text):
    """Parse one ground atom as clingo prints it, e.g. ``joint("https://x/j1")``."""
    prog = parse_program([("<atom>", text.strip().rstrip(".") + ".")])
    if len(prog.rules) != 1 or prog.rules[0].body:
        raise DatalogError("<atom>", 1, f"not a ground atom: {text!r}")
    r = prog.rules[0]
    return r.head.pred, r.ground_head
