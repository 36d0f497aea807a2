"""Independent proof checker for kinlog proof bundles.

    python -m kinlog.datalog.checker BUNDLE [--rules DIR] [--quiet]

Exit status 0: every proof step and IR invariant verified; 1: rejected (each failing step is
printed with its fact and rule file:line); 2: the bundle cannot be read.

This module deliberately shares no code with the explainer (datalog/syntax.py,
datalog/provenance.py) or the engine (clingo): it has its own tokenizer, parser, term model,
term order and bottom-up evaluator.  The only thing it shares with the explainer is the on-disk
bundle format (see docs/proofs.md).  It uses only the Python standard library.

Ground terms here are tagged tuples:
    ("n", int)  ("s", str)  ("f", name, (args...))  ("inf",)  ("sup",)
Non-ground terms add ("v", name), ("_",), ("op", o, a, b), ("neg", a) and ("f", name, args)
with non-ground args.
"""

import hashlib
import json
import os
import sys

INF, SUP = ("inf",), ("sup",)
AGGS = ("#count", "#sum", "#min", "#max")
CMPS = ("=", "!=", "<", "<=", ">", ">=")


class Reject(Exception):
    pass


class Undef(Exception):
    pass


# ------------------------------------------------------------------ scanner
def scan(text, fname):
    """Tokens (kind, value, line, start, end). Comments and whitespace dropped."""
    toks = []
    i, n, line = 0, len(text), 1
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
            i += 1
        elif c in " \t\r":
            i += 1
        elif c == "%":
            if text.startswith("%*", i):
                j = text.find("*%", i + 2)
                if j < 0:
                    raise Reject(f"{fname}:{line}: unterminated block comment")
                line += text.count("\n", i, j)
                i = j + 2
            else:
                j = text.find("\n", i)
                i = n if j < 0 else j
        elif c == '"':
            j = i + 1
            buf = []
            while True:
                if j >= n or text[j] == "\n":
                    raise Reject(f"{fname}:{line}: unterminated string")
                ch = text[j]
                if ch == '"':
                    break
                if ch == "\\":
                    e = text[j + 1] if j + 1 < n else ""
                    if e not in ('"', "\\", "n"):
                        raise Reject(f"{fname}:{line}: unsupported escape \\{e}")
                    buf.append("\n" if e == "n" else e)
                    j += 2
                else:
                    buf.append(ch)
                    j += 1
            toks.append(("str", "".join(buf), line, i, j + 1))
            i = j + 1
        elif c.isdigit():
            j = i
            while j < n and text[j].isdigit():
                j += 1
            toks.append(("num", int(text[i:j]), line, i, j))
            i = j
        elif c.isalpha() or c == "_" or c == "#":
            j = i + 1
            while j < n and (text[j].isalnum() or text[j] in "_'"):
                j += 1
            w = text[i:j]
            if c == "#":
                if w not in AGGS + ("#show", "#const", "#program", "#inf", "#sup"):
                    raise Reject(f"{fname}:{line}: unsupported directive {w}")
                kind = "dir"
            else:
                core = w.lstrip("_")
                if not core:
                    kind = "anon" if w == "_" else None
                elif core[0].isupper():
                    kind = "var"
                elif core[0].islower():
                    kind = "id"
                else:
                    kind = None
                if kind is None:
                    raise Reject(f"{fname}:{line}: bad identifier {w!r}")
            toks.append((kind, w, line, i, j))
            i = j
        else:
            two = text[i:i + 2]
            if two in (":-", "!=", "<=", ">="):
                toks.append(("p", two, line, i, i + 2))
                i += 2
            elif two in ("..", "**", "=="):
                raise Reject(f"{fname}:{line}: unsupported operator {two}")
            elif c in "(),.;:{}=<>+-*/\\":
                toks.append(("p", c, line, i, i + 1))
                i += 1
            else:
                raise Reject(f"{fname}:{line}: unexpected character {c!r}")
    toks.append(("eof", None, line, n, n))
    return toks


# ------------------------------------------------------------------- parser
class Parser:
    def __init__(self, text, fname, consts):
        self.t = scan(text, fname)
        self.k = 0
        self.fname = fname
        self.text = text
        self.consts = consts
        self.rules = []

    def cur(self):
        return self.t[self.k]

    def fail(self, msg, tok=None):
        tok = tok or self.cur()
        raise Reject(f"{self.fname}:{tok[2]}: {msg}")

    def isp(self, v):
        tok = self.t[self.k]
        return tok[0] == "p" and tok[1] == v

    def eat(self, v):
        if not self.isp(v):
            self.fail(f"expected {v!r}")
        self.k += 1

    def run(self):
        while self.cur()[0] != "eof":
            self.stmt()
        return self.rules

    def stmt(self):
        tok = self.cur()
        if tok[0] == "dir":
            self.k += 1
            if tok[1] == "#show":
                while not self.isp("."):
                    if self.cur()[0] == "eof":
                        self.fail("unterminated #show")
                    self.k += 1
                self.k += 1
            elif tok[1] == "#program":
                nm = self.cur()
                if nm[1] != "base":
                    self.fail("only #program base is supported")
                self.k += 1
                self.eat(".")
            elif tok[1] == "#const":
                nm = self.cur()
                if nm[0] != "id":
                    self.fail("bad #const")
                self.k += 1
                self.eat("=")
                v = self.term()
                self.eat(".")
                try:
                    v = ev(v, {})
                except (Undef, KeyError):
                    self.fail("#const value is not ground")
                self.consts.setdefault(nm[1], v)
            else:
                self.fail(f"unexpected {tok[1]}")
            return
        if self.isp(":-"):
            self.fail("integrity constraints are not supported")
        head = self.atom()
        body = []
        if self.isp(":-"):
            self.k += 1
            body.append(self.lit())
            while self.isp(",") or self.isp(";"):
                self.k += 1
                body.append(self.lit())
        if not self.isp("."):
            self.fail("expected '.' at end of rule")
        end = self.cur()
        self.k += 1
        text = " ".join(self.text[tok[3]:end[4]].split())
        self.rules.append({"head": head, "body": body, "file": self.fname, "line": tok[2], "text": text})

    def atom(self):
        tok = self.cur()
        if tok[0] != "id" or tok[1] == "not":
            self.fail("expected an atom")
        self.k += 1
        args = ()
        if self.isp("("):
            self.k += 1
            args = self.args(")")
        return (tok[1], args)

    def args(self, close):
        out = []
        if self.isp(close):
            self.k += 1
            return tuple(out)
        out.append(self.term())
        while self.isp(","):
            self.k += 1
            out.append(self.term())
        self.eat(close)
        return tuple(out)

    def lit(self):
        tok = self.cur()
        if tok[0] == "id" and tok[1] == "not":
            self.k += 1
            a = self.atom()
            if self.cur()[0] == "p" and self.cur()[1] in CMPS:
                self.fail("negated comparison not supported")
            return ("not", a)
        if tok[0] == "dir" and tok[1] in AGGS:
            return self.agg(None)
        lhs = self.term()
        nt = self.cur()
        if nt[0] == "p" and nt[1] in CMPS:
            self.k += 1
            if self.cur()[0] == "dir" and self.cur()[1] in AGGS:
                return self.agg((lhs, nt[1]))
            return ("cmp", nt[1], lhs, self.term())
        if lhs[0] == "f" and lhs[1]:
            return ("pos", (lhs[1], lhs[2]))
        self.fail("expected a literal", tok)

    def agg(self, lg):
        fn = self.cur()[1]
        self.k += 1
        self.eat("{")
        elems = []
        if not self.isp("}"):
            while True:
                terms = []
                if not self.isp(":"):
                    terms.append(self.term())
                    while self.isp(","):
                        self.k += 1
                        terms.append(self.term())
                conds = []
                if self.isp(":"):
                    self.k += 1
                    while True:
                        c = self.lit()
                        if c[0] == "agg":
                            self.fail("nested aggregate")
                        conds.append(c)
                        if not self.isp(","):
                            break
                        self.k += 1
                elems.append((tuple(terms), tuple(conds)))
                if not self.isp(";"):
                    break
                self.k += 1
        self.eat("}")
        rg = None
        if self.cur()[0] == "p" and self.cur()[1] in CMPS:
            op = self.cur()[1]
            self.k += 1
            rg = (op, self.term())
        if lg is None and rg is None:
            self.fail("aggregate without bound")
        return ("agg", fn[1:], tuple(elems), lg, rg)

    def term(self):
        a = self.factor()
        while self.cur()[0] == "p" and self.cur()[1] in "+-" and len(self.cur()[1]) == 1:
            op = self.cur()[1]
            self.k += 1
            a = ("op", op, a, self.factor())
        return a

    def factor(self):
        a = self.unary()
        while self.cur()[0] == "p" and self.cur()[1] in ("*", "/", "\\"):
            op = self.cur()[1]
            self.k += 1
            a = ("op", op, a, self.unary())
        return a

    def unary(self):
        if self.isp("-"):
            self.k += 1
            inner = self.unary()
            if inner[0] == "n":
                return ("n", -inner[1])
            if inner[0] == "f" and not inner[2] and inner[1]:
                self.fail("classical negation is not supported")
            return ("neg", inner)
        return self.prim()

    def prim(self):
        tok = self.cur()
        self.k += 1
        kind, v = tok[0], tok[1]
        if kind == "num":
            return ("n", v)
        if kind == "str":
            return ("s", v)
        if kind == "var":
            return ("v", v)
        if kind == "anon":
            return ("_",)
        if kind == "dir" and v in ("#inf", "#sup"):
            return INF if v == "#inf" else SUP
        if kind == "id":
            if self.isp("("):
                self.k += 1
                return ("f", v, self.args(")"))
            if v in self.consts:
                return self.consts[v]
            return ("f", v, ())
        if kind == "p" and v == "(":
            if self.isp(")"):
                self.k += 1
                return ("f", "", ())
            items = [self.term()]
            trailing = False
            while self.isp(","):
                self.k += 1
                if self.isp(")"):
                    trailing = True
                    break
                items.append(self.term())
            self.eat(")")
            if len(items) == 1 and not trailing:
                return items[0]
            return ("f", "", tuple(items))
        self.k -= 1
        self.fail(f"unexpected token {v!r}")


def parse_rules(files):
    """files: [(name, text)] -> list of rule dicts (constants substituted)."""
    consts = {}
    # #const definitions are global: collect them first
    for name, text in files:
        toks = scan(text, name)
        for i, tk in enumerate(toks):
            if tk[0] == "dir" and tk[1] == "#const":
                p = Parser(text, name, consts)
                p.k = i
                p.stmt()
    rules = []
    for name, text in files:
        rules.extend(Parser(text, name, consts).run())
    return rules


def parse_ground_atom(text):
    rules = Parser(text.strip().rstrip(".") + ".", "<atom>", {}).run()
    if len(rules) != 1 or rules[0]["body"]:
        raise Reject(f"not an atom: {text!r}")
    name, args = rules[0]["head"]
    try:
        return (name, tuple(ev(a, {}) for a in args))
    except (Undef, KeyError):
        raise Reject(f"not a ground atom: {text!r}")


# -------------------------------------------------------------- term model
def ev(t, s):
    k = t[0]
    if k in ("n", "s", "inf", "sup"):
        return t
    if k == "v":
        return s[t[1]]
    if k == "f":
        return ("f", t[1], tuple(ev(a, s) for a in t[2]))
    if k == "op":
        a, b = ev(t[2], s), ev(t[3], s)
        if a[0] != "n" or b[0] != "n":
            raise Undef()
        x, y, o = a[1], b[1], t[1]
        if o == "+":
            return ("n", x + y)
        if o == "-":
            return ("n", x - y)
        if o == "*":
            return ("n", x * y)
        if y == 0:
            raise Undef()
        q = abs(x) // abs(y)
        q = q if (x < 0) == (y < 0) else -q  # truncating division, as clingo
        return ("n", q) if o == "/" else ("n", x - q * y)
    if k == "neg":
        a = ev(t[1], s)
        if a[0] != "n":
            raise Undef()
        return ("n", -a[1])
    raise Undef()  # anonymous variable


def vars_of(t, out):
    k = t[0]
    if k == "v":
        out.add(t[1])
    elif k == "f":
        for a in t[2]:
            vars_of(a, out)
    elif k == "op":
        vars_of(t[2], out)
        vars_of(t[3], out)
    elif k == "neg":
        vars_of(t[1], out)
    return out


def has_anon(t):
    k = t[0]
    if k == "_":
        return True
    if k == "f":
        return any(has_anon(a) for a in t[2])
    if k == "op":
        return has_anon(t[2]) or has_anon(t[3])
    if k == "neg":
        return has_anon(t[1])
    return False


def arith_free(t):
    k = t[0]
    if k in ("op", "neg"):
        return False
    if k == "f":
        return all(arith_free(a) for a in t[2])
    return True


def unify(p, g, s):
    """Match pattern p against ground g, extending dict s; False if no match."""
    k = p[0]
    if k == "v":
        if p[1] in s:
            return s[p[1]] == g
        s[p[1]] = g
        return True
    if k == "_":
        return True
    if k == "f":
        if g[0] != "f" or g[1] != p[1] or len(g[2]) != len(p[2]):
            return False
        return all(unify(a, b, s) for a, b in zip(p[2], g[2]))
    if k in ("op", "neg"):
        try:
            return ev(p, s) == g
        except (Undef, KeyError):
            return False
    return p == g


def order_key(g):
    k = g[0]
    if k == "inf":
        return (0,)
    if k == "n":
        return (1, g[1])
    if k == "f" and not g[2]:
        return (2, g[1])
    if k == "s":
        return (3, g[1])
    if k == "f":
        return (4, len(g[2]), g[1], tuple(order_key(a) for a in g[2]))
    return (5,)


def holds(op, a, b):
    if op == "=":
        return a == b
    if op == "!=":
        return a != b
    x, y = order_key(a), order_key(b)
    return {"<": x < y, "<=": x <= y, ">": x > y, ">=": x >= y}[op]


def show(g):
    k = g[0]
    if k == "n":
        return str(g[1])
    if k == "s":
        return '"' + g[1].replace("\\", "\\\\").replace("\n", "\\n").replace('"', '\\"') + '"'
    if k == "inf":
        return "#inf"
    if k == "sup":
        return "#sup"
    if k == "f":
        name, args = g[1], g[2]
        if not args:
            return name if name else "()"
        body = ",".join(show(a) for a in args)
        if not name:
            return "(" + body + ("," if len(args) == 1 else "") + ")"
        return name + "(" + body + ")"
    if k == "v":
        return g[1]
    if k == "_":
        return "_"
    return "?"


def show_pattern(t, s):
    k = t[0]
    if k == "v" and t[1] in s:
        return show(s[t[1]])
    if k == "f":
        name, args = t[1], t[2]
        if not args:
            return name if name else "()"
        body = ",".join(show_pattern(a, s) for a in args)
        if not name:
            return "(" + body + ("," if len(args) == 1 else "") + ")"
        return name + "(" + body + ")"
    if k in ("op", "neg"):
        try:
            return show(ev(t, s))
        except (Undef, KeyError):
            return "?"
    return show(t)


def show_atom(name, args):
    return name if not args else name + "(" + ",".join(show(a) for a in args) + ")"


def ground_pattern(t, s):
    """Apply s; arithmetic evaluated; anonymous variables stay. Raises Undef/KeyError."""
    k = t[0]
    if k == "v":
        return s[t[1]]
    if k == "f":
        return ("f", t[1], tuple(ground_pattern(a, s) for a in t[2]))
    if k in ("op", "neg"):
        return ev(t, s)
    return t


# ----------------------------------------------------------- relations
class Store:
    def __init__(self):
        self.rows = {}   # pred -> set(args)
        self.idx = {}    # (pred, positions) -> {key: [args]}

    def get(self, pred):
        return self.rows.get(pred, ())

    def add(self, pred, args):
        rows = self.rows.setdefault(pred, set())
        if args in rows:
            return False
        rows.add(args)
        for (p, pos), ix in self.idx.items():
            if p == pred:
                ix.setdefault(tuple(args[i] for i in pos), []).append(args)
        return True

    def find(self, pred, pos, key):
        if not pos:
            return self.rows.get(pred, ())
        ix = self.idx.get((pred, pos))
        if ix is None:
            ix = {}
            for a in self.rows.get(pred, ()):
                ix.setdefault(tuple(a[i] for i in pos), []).append(a)
            self.idx[(pred, pos)] = ix
        return ix.get(key, ())


def lit_vars(l):
    out = set()
    if l[0] in ("pos", "not"):
        for a in l[1][1]:
            vars_of(a, out)
    elif l[0] == "cmp":
        vars_of(l[2], out)
        vars_of(l[3], out)
    return out


def global_vars(rule):
    g = set()
    for a in rule["head"][1]:
        vars_of(a, g)
    for l in rule["body"]:
        if l[0] == "agg":
            if l[3]:
                vars_of(l[3][0], g)
            if l[4]:
                vars_of(l[4][1], g)
        else:
            g |= lit_vars(l)
    return g


class Evaluator:
    """Solve rule bodies against a Store.  Literal order is chosen dynamically per binding."""

    def __init__(self, store, where):
        self.store = store
        self.where = where   # file:line for error messages
        self.negstore = None

    def solve(self, lits, s, gvars, delta=None):
        """Yield every extension of binding s satisfying all lits.  delta=(i, rows) restricts lit i."""
        if delta is not None:
            i, rows = delta
            name, args = lits[i][1]
            rest = lits[:i] + lits[i + 1:]
            for row in rows:
                s2 = dict(s)
                if len(row) == len(args) and all(unify(a, v, s2) for a, v in zip(args, row)):
                    yield from self.solve(rest, s2, gvars)
            return
        if not lits:
            yield s
            return
        best = None
        for j, l in enumerate(lits):
            kind = l[0]
            if kind == "cmp":
                _, op, a, b = l
                ga = vars_of(a, set()) <= s.keys() and not has_anon(a)
                gb = vars_of(b, set()) <= s.keys() and not has_anon(b)
                if ga and gb:
                    best = (j, "test")
                    break
                if op == "=" and (ga and arith_free(b) or gb and arith_free(a)):
                    best = (j, "bind")
                    break
            elif kind == "not":
                if lit_vars(l) <= s.keys():
                    best = (j, "not")
                    break
            elif kind == "agg":
                inner = set()
                for terms, conds in l[2]:
                    for t in terms:
                        vars_of(t, inner)
                    for c in conds:
                        inner |= lit_vars(c)
                if (inner & gvars) <= s.keys() and self._guards_ready(l, s):
                    best = (j, "agg")
                    break
        if best is None:
            score = None
            for j, l in enumerate(lits):
                if l[0] != "pos":
                    continue
                args = l[1][1]
                ok = all(arith_free(a) or vars_of(a, set()) <= s.keys() for a in args)
                if not ok:
                    continue
                nb = sum(1 for a in args if vars_of(a, set()) <= s.keys() and not has_anon(a))
                if score is None or nb > score:
                    best, score = (j, "pos"), nb
        if best is None:
            raise Reject(f"{self.where}: unsafe rule (cannot order literals {lits})")
        j, how = best
        l = lits[j]
        rest = lits[:j] + lits[j + 1:]
        if how == "test":
            try:
                if holds(l[1], ev(l[2], s), ev(l[3], s)):
                    yield from self.solve(rest, s, gvars)
            except Undef:
                pass
        elif how == "bind":
            _, op, a, b = l
            ga = vars_of(a, set()) <= s.keys() and not has_anon(a)
            pat, val = (b, a) if ga else (a, b)
            try:
                g = ev(val, s)
            except Undef:
                return
            s2 = dict(s)
            if unify(pat, g, s2):
                yield from self.solve(rest, s2, gvars)
        elif how == "not":
            if not self.present(l[1], s, self.negstore or self.store):
                yield from self.solve(rest, s, gvars)
        elif how == "agg":
            for s2 in self.agg_bind(l, s, gvars):
                yield from self.solve(rest, s2, gvars)
        else:
            name, args = l[1]
            pos, key, pats = [], [], []
            try:
                for i, a in enumerate(args):
                    if vars_of(a, set()) <= s.keys() and not has_anon(a):
                        pos.append(i)
                        key.append(ev(a, s))
                    else:
                        pats.append((i, a))
            except Undef:
                return
            for row in self.store.find((name, len(args)), tuple(pos), tuple(key)):
                s2 = dict(s)
                if all(unify(a, row[i], s2) for i, a in pats):
                    yield from self.solve(rest, s2, gvars)

    def present(self, atom, s, store):
        name, args = atom
        pos, key, pats = [], [], []
        try:
            for i, a in enumerate(args):
                if has_anon(a):
                    pats.append((i, ground_pattern(a, s)))
                else:
                    pos.append(i)
                    key.append(ev(a, s))
        except Undef:
            return True  # undefined: the literal does not hold (clingo drops the instance)
        for row in store.find((name, len(args)), tuple(pos), tuple(key)):
            if all(unify(p, row[i], {}) for i, p in pats):
                return True
        return False

    @staticmethod
    def _guards_ready(l, s):
        for g in (l[3] and (l[3][0], l[3][1]), l[4] and (l[4][1], l[4][0])):
            if not g:
                continue
            t, op = g
            if vars_of(t, set()) <= s.keys():
                continue
            if op != "=" or not arith_free(t):
                return False
        return True

    def agg_value(self, l, s, gvars):
        _, fn, elems, lg, rg = l
        tuples = set()
        base = {v: s[v] for v in gvars if v in s}
        for terms, conds in elems:
            for s2 in self.solve(list(conds), dict(base), gvars | set().union(*[lit_vars(c) for c in conds]) if conds else gvars):
                try:
                    tuples.add(tuple(ev(t, s2) for t in terms))
                except Undef:
                    pass
        if fn == "count":
            v = ("n", len(tuples))
        elif fn == "sum":
            v = ("n", sum(t[0][1] for t in tuples if t and t[0][0] == "n"))
        else:
            ws = [t[0] for t in tuples if t]
            if not ws:
                v = SUP if fn == "min" else INF
            else:
                v = (min if fn == "min" else max)(ws, key=order_key)
        return tuples, v

    def agg_bind(self, l, s, gvars):
        _, v = self.agg_value(l, s, gvars)
        s2 = dict(s)
        for side, g in (("l", l[3]), ("r", l[4])):
            if not g:
                continue
            t, op = (g[0], g[1]) if side == "l" else (g[1], g[0])
            if vars_of(t, set()) <= s2.keys():
                try:
                    tv = ev(t, s2)
                except Undef:
                    return
                if not (holds(op, tv, v) if side == "l" else holds(op, v, tv)):
                    return
            elif not unify(t, v, s2):
                return
        yield s2


# --------------------------------------------------------- stratification
def sccs(nodes, succ):
    """Tarjan; components returned dependencies-first."""
    index, low, on, st, out = {}, {}, set(), [], []
    cnt = [0]

    def visit(v):
        index[v] = low[v] = cnt[0]
        cnt[0] += 1
        st.append(v)
        on.add(v)
        for w in succ.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = set()
            while True:
                w = st.pop()
                on.discard(w)
                comp.add(w)
                if w == v:
                    break
            out.append(comp)

    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, 10000))
    try:
        for v in sorted(nodes):
            if v not in index:
                visit(v)
    finally:
        sys.setrecursionlimit(old)
    return out


def body_preds(rule):
    """[(pred, kind)] kind in pos / not / agg."""
    out = []
    for l in rule["body"]:
        if l[0] in ("pos", "not"):
            out.append(((l[1][0], len(l[1][1])), l[0]))
        elif l[0] == "agg":
            for _terms, conds in l[2]:
                for c in conds:
                    if c[0] in ("pos", "not"):
                        out.append(((c[1][0], len(c[1][1])), "agg"))
    return out


class Model:
    """Re-derive the relations of the given predicates (and their dependencies)."""

    def __init__(self, rules, facts, wanted):
        self.rules = rules
        by_head = {}
        succ = {}
        nodes = set(p for p, _ in facts)
        for r in rules:
            hp = (r["head"][0], len(r["head"][1]))
            by_head.setdefault(hp, []).append(r)
            nodes.add(hp)
            for bp, _k in body_preds(r):
                succ.setdefault(hp, set()).add(bp)
                nodes.add(bp)
        self.by_head = by_head
        # dependency closure of wanted
        need, todo = set(), list(wanted)
        while todo:
            p = todo.pop()
            if p in need:
                continue
            need.add(p)
            todo.extend(succ.get(p, ()))
        self.comps = sccs(nodes, succ)
        self.comp_of = {p: i for i, c in enumerate(self.comps) for p in c}
        self.selfneg = set()
        for r in rules:
            hp = (r["head"][0], len(r["head"][1]))
            for bp, k in body_preds(r):
                if k != "pos" and self.comp_of[bp] == self.comp_of[hp]:
                    if k == "agg":
                        raise Reject(f"{r['file']}:{r['line']}: not stratified: aggregate over "
                                     f"{bp[0]}/{bp[1]} inside the recursive component of {hp[0]}/{hp[1]}")
                    self.selfneg.add(self.comp_of[hp])
        self.store = Store()
        for p, a in facts:
            self.store.add(p, a)
        for i, comp in enumerate(self.comps):
            if comp & need:
                self._component(i)

    def _fixpoint(self, comp, rules, base_rows, negstore):
        store = self.store
        for p in comp:
            store.rows[p] = set(base_rows.get(p, ()))
            for key in [k for k in store.idx if k[0] == p]:
                del store.idx[key]
        delta = {}
        first = True
        while True:
            new = {}
            for r in rules:
                ev_ = Evaluator(store, f"{r['file']}:{r['line']}")
                ev_.negstore = negstore
                gv = global_vars(r)
                body = r["body"]
                runs = []
                if first:
                    runs.append(None)
                else:
                    for i, l in enumerate(body):
                        if l[0] == "pos" and (l[1][0], len(l[1][1])) in comp:
                            rows = delta.get((l[1][0], len(l[1][1])))
                            if rows:
                                runs.append((i, rows))
                for d in runs:
                    for s in ev_.solve(list(body), {}, gv, d):
                        try:
                            args = tuple(ev(a, s) for a in r["head"][1])
                        except Undef:
                            continue
                        hp = (r["head"][0], len(args))
                        if args not in store.rows[hp]:
                            new.setdefault(hp, set()).add(args)
            if not new:
                break
            for p, rows in new.items():
                for a in rows:
                    store.add(p, a)
            delta = new
            first = False
        return {p: set(store.rows.get(p, ())) for p in comp}

    def _component(self, i):
        comp = self.comps[i]
        rules = [r for p in sorted(comp) for r in self.by_head.get(p, ())]
        if not rules:
            return
        base = {p: set(self.store.rows.get(p, ())) for p in comp}
        if i not in self.selfneg:
            self._fixpoint(comp, rules, base, None)
            return
        # negation inside the component: alternating fixpoint, must be total
        def gamma(interp):
            neg = Store()
            for p, rows in self.store.rows.items():
                if p not in comp:
                    neg.rows[p] = rows
            for p, rows in interp.items():
                neg.rows[p] = set(rows)
            return self._fixpoint(comp, rules, base, neg)

        under = {p: set() for p in comp}
        while True:
            over = gamma(under)
            under2 = gamma(over)
            if under2 == under:
                break
            under = under2
        if over != under:
            r = rules[0]
            raise Reject(f"{r['file']}:{r['line']}: not stratified: negation inside the recursive component "
                         f"{sorted(p[0] + '/' + str(p[1]) for p in comp)} and no unique (well-founded, "
                         "total) model")
        final = gamma(under)
        if final != under:
            raise Reject("internal: alternating fixpoint did not reproduce its model")

    def has(self, pred, args):
        return args in self.store.rows.get(pred, ())


# ------------------------------------------------------------------ checks
class Checker:
    def __init__(self, bundle, rules_dir=None):
        self.bundle = bundle
        self.rules_dir = rules_dir
        self.failures = []
        self.notes = []

    def fail(self, msg):
        self.failures.append(msg)

    def read(self, name):
        with open(os.path.join(self.bundle, name), encoding="utf-8", newline="") as f:
            return f.read()

    def load(self):
        m = json.loads(self.read("manifest.json"))
        if m.get("format") != "kinlog-proof-bundle" or m.get("version") != 1:
            raise Reject("manifest: not a kinlog-proof-bundle version 1")
        self.manifest = m
        files = []
        for ent in m["rules"]:
            name = ent["file"]
            if os.path.basename(name) != name:
                raise Reject(f"manifest: rule file name {name!r} must be a plain file name")
            text = self.read(os.path.join("rules", name))
            digest = hashlib.sha256(text.encode("utf-8")).hexdigest()
            if digest != ent["sha256"]:
                self.fail(f"rule file {name}: sha256 {digest} does not match the manifest {ent['sha256']}")
            files.append((name, text))
        if self.rules_dir is not None:
            dirs = self.rules_dir if isinstance(self.rules_dir, list) else [self.rules_dir]
            where = {}
            for d in reversed(dirs):            # the first directory holding a name wins
                for f in os.listdir(d):
                    if f.endswith(".lp"):
                        where[f] = os.path.join(d, f)
            disk = sorted(where)
            names = [n for n, _ in files]
            for n in sorted(set(disk) - set(names)):
                self.fail(f"rule file {n}: on disk in {', '.join(dirs)} but not in the bundle")
            for n, text in files:
                p = where.get(n, os.path.join(dirs[0], n))
                if not os.path.exists(p):
                    self.fail(f"rule file {n}: in the bundle but not in {self.rules_dir}")
                    continue
                with open(p, encoding="utf-8", newline="") as f:
                    dtext = f.read()
                if dtext != text:
                    dl = dtext.splitlines()
                    bl = text.splitlines()
                    line = next((k + 1 for k, (a, b) in enumerate(zip(dl, bl)) if a != b), min(len(dl), len(bl)) + 1)
                    self.fail(f"rule file {n}:{line}: differs from {p} (edited after synthesis)")
        facts_text = self.read(m["facts"]["file"])
        if hashlib.sha256(facts_text.encode("utf-8")).hexdigest() != m["facts"]["sha256"]:
            self.fail("facts file: sha256 does not match the manifest")
        self.rules = parse_rules(files)
        self.by_loc = {}
        for r in self.rules:
            self.by_loc.setdefault((r["file"], r["line"]), []).append(r)
        frules = parse_rules([(m["facts"]["file"], facts_text)])
        self.facts = set()
        for r in frules:
            if r["body"]:
                raise Reject(f"{r['file']}:{r['line']}: facts file contains a rule")
            try:
                self.facts.add((r["head"][0], tuple(ev(a, {}) for a in r["head"][1])))
            except (Undef, KeyError):
                raise Reject(f"{r['file']}:{r['line']}: fact is not ground")
        self.sources = json.loads(self.read(m["sources"]))
        self.ir = json.loads(self.read(m["ir"]))
        self.proofs = json.loads(self.read(m["proofs"]))

    # relations the checker needs complete
    def wanted(self):
        w = set()
        for r in self.rules:
            for bp, k in body_preds(r):
                if k != "pos":
                    w.add(bp)
        for p in (("reads", 2), ("writes", 2), ("shown", 1), ("input", 1), ("constant", 2),
                  ("needed_closure", 1), ("parameter", 1), ("ext_constant", 3)):
            if any((r["head"][0], len(r["head"][1])) == p for r in self.rules):
                w.add(p)
        return w

    def run(self):
        self.load()
        facts = [((n, len(a)), a) for n, a in self.facts]
        self.model = Model(self.rules, facts, self.wanted())
        self.check_proofs()
        self.check_ir()
        return not self.failures

    # ------------------------------------------------------------ proofs
    def check_proofs(self):
        nodes = self.proofs.get("nodes", {})
        self.verified = {}
        local_ok = {}
        parsed = {}
        for key, node in nodes.items():
            try:
                if node.get("fact") != key:
                    raise Reject(f"node key {key!r} names fact {node.get('fact')!r}")
                parsed[key] = parse_ground_atom(key)
                self.check_step(node, parsed[key])
                local_ok[key] = True
            except Reject as e:
                local_ok[key] = False
                where = ""
                if isinstance(node, dict) and node.get("rule"):
                    where = f" [{node['rule'].get('file')}:{node['rule'].get('line')}]"
                self.fail(f"step {key}{where}: {e}")
        # well-foundedness and transitive verification (iterative DFS)
        state = {}
        for root in nodes:
            if root in state:
                continue
            stack = [(root, iter(nodes[root].get("premises") or ()))]
            state[root] = "open"
            while stack:
                k, it = stack[-1]
                pushed = False
                for q in it:
                    if q not in nodes:
                        continue  # reported by check_step
                    if state.get(q) == "open":
                        self.fail(f"step {k}: premise {q} is part of a cyclic proof")
                        local_ok[k] = False
                        continue
                    if q not in state:
                        state[q] = "open"
                        stack.append((q, iter(nodes[q].get("premises") or ())))
                        pushed = True
                        break
                if pushed:
                    continue
                stack.pop()
                state[k] = "done"
                ok = local_ok.get(k, False) and all(self.verified.get(q, False)
                                                     for q in nodes[k].get("premises") or ())
                if local_ok.get(k) and not ok:
                    bad = [q for q in nodes[k].get("premises") or () if not self.verified.get(q, False)]
                    self.fail(f"step {k}: premise(s) not verified: {', '.join(bad)}")
                self.verified[k] = ok
        for t in self.manifest.get("targets", []):
            if not self.verified.get(t):
                self.fail(f"target {t}: no verified proof")

    def check_step(self, node, atom):
        nodes = self.proofs.get("nodes", {})
        if node.get("input"):
            if node.get("premises"):
                raise Reject("an input leaf has premises")
            if atom not in self.facts:
                raise Reject("leaf is not an input fact of the bundle")
            want = self.sources.get(node["fact"])
            if node.get("source") != want:
                raise Reject(f"leaf source {node.get('source')} differs from sources.json {want}")
            if want is None:
                self.notes.append(f"input fact {node['fact']} has no source entry")
            return
        ref = node.get("rule") or {}
        cands = self.by_loc.get((ref.get("file"), ref.get("line")), [])
        rule = next((r for r in cands if r["text"] == ref.get("text")), None)
        if rule is None:
            if cands:
                raise Reject(f"rule at {ref.get('file')}:{ref.get('line')} is {cands[0]['text']!r}, "
                             f"the proof cites {ref.get('text')!r}")
            raise Reject(f"no rule at {ref.get('file')}:{ref.get('line')}")
        gv = global_vars(rule)
        sub = node.get("substitution") or {}
        if set(sub) != gv:
            raise Reject(f"substitution binds {sorted(sub)}, the rule's variables are {sorted(gv)}")
        s = {}
        for v, txt in sub.items():
            s[v] = parse_term(txt)
        try:
            head = (rule["head"][0], tuple(ev(a, s) for a in rule["head"][1]))
        except Undef:
            raise Reject("head is undefined under the substitution")
        if head != atom:
            raise Reject(f"the substitution grounds the head to {show_atom(*head)}, not {node['fact']}")
        prem = list(node.get("premises") or ())
        pos = [l for l in rule["body"] if l[0] == "pos"]
        if len(prem) != len(pos):
            raise Reject(f"{len(prem)} premises for {len(pos)} positive body atoms")
        ev_ = Evaluator(self.model.store, f"{rule['file']}:{rule['line']}")
        negs = []
        for l, p in zip(pos, prem):
            name, args = l[1]
            try:
                pa = parse_ground_atom(p)
            except Reject as e:
                raise Reject(f"premise {p!r}: {e}")
            pat = tuple(ground_pattern(a, s) for a in args) if True else None
            if pa[0] != name or len(pa[1]) != len(args) or not all(unify(x, y, {}) for x, y in zip(pat, pa[1])):
                raise Reject(f"premise {p} does not match body atom {name}({','.join(show_pattern(a, s) for a in args)})")
            if p not in nodes:
                if pa in self.facts:
                    self.verified[p] = True
                    continue
                raise Reject(f"premise {p} has no proof and is not an input fact")
        aggs_seen = []
        for idx, l in enumerate(rule["body"]):
            k = l[0]
            if k == "not":
                name, args = l[1]
                txt = name if not args else name + "(" + ",".join(show_pattern(a, s) for a in args) + ")"
                negs.append(txt)
                if ev_.present(l[1], s, self.model.store):
                    raise Reject(f"negated atom not {txt} is present in the re-derived relation")
            elif k == "cmp":
                try:
                    ok = holds(l[1], ev(l[2], s), ev(l[3], s))
                except Undef:
                    ok = False
                if not ok:
                    raise Reject(f"comparison {show_pattern(l[2], s)}{l[1]}{show_pattern(l[3], s)} does not hold")
            elif k == "agg":
                tuples, v = ev_.agg_value(l, s, gv)
                for side, g in (("l", l[3]), ("r", l[4])):
                    if not g:
                        continue
                    t, op = (g[0], g[1]) if side == "l" else (g[1], g[0])
                    try:
                        tv = ev(t, s)
                    except Undef:
                        raise Reject("aggregate bound undefined")
                    ok = holds(op, tv, v) if side == "l" else holds(op, v, tv)
                    if not ok:
                        raise Reject(f"aggregate #{l[1]} is {show(v)} over the complete relation; "
                                     f"bound {show(tv)} {op} fails")
                aggs_seen.append((idx, tuples, v))
        if list(node.get("negated") or []) != negs:
            raise Reject(f"negated list {node.get('negated')} differs from the rule's {negs}")
        listed = node.get("aggregates") or []
        if len(listed) != len(aggs_seen):
            raise Reject("aggregate list does not match the rule's aggregates")
        for a, (idx, tuples, v) in zip(listed, aggs_seen):
            if a.get("value") != show(v):
                raise Reject(f"aggregate value {a.get('value')} differs from the re-computed {show(v)}")
            els = sorted("(" + ",".join(show(x) for x in t) + ")" for t in tuples)
            if sorted(a.get("elements") or []) != els:
                raise Reject("aggregate elements differ from the re-computed set")
        if "height" in node:
            hs = [nodes[p].get("height", 0) if p in nodes and not nodes[p].get("input") else 0 for p in prem]
            if node["height"] != 1 + max(hs, default=0):
                raise Reject(f"height {node['height']} is not 1 + max(premise heights) = {1 + max(hs, default=0)}")

    # ---------------------------------------------------------------- IR
    def proved(self, text, where):
        if not isinstance(text, str):
            self.fail(f"{where}: derived_from entry {text!r} is not an atom text")
            return None
        try:
            a = parse_ground_atom(text)
        except Reject as e:
            self.fail(f"{where}: {e}")
            return None
        key = show_atom(*a)
        if not self.verified.get(key):
            self.fail(f"{where}: {text} has no verified proof in the bundle")
            return None
        return a

    def check_offset(self, where, rname, var, offset):
        """An element's array position follows from its index and the IR's joint order."""
        idx = var[2][1] if var[0] == "f" and len(var[2]) == 2 else None
        want = _joint_offset(self.ir, idx) if idx is not None else None
        if want is None or want != offset:
            self.fail(f"{where}: argument {rname} is at offset {offset} in the IR, but {show(var)} is at "
                      f"{want if want is not None else 'no joint-space position'}")

    def check_ir(self):
        ir = self.ir
        if not isinstance(ir, dict):
            self.fail("IR is not an object")
            return
        variables = ir.get("variables") or {}
        closures = ir.get("closures") or {}
        schedule = ir.get("schedule") or []
        vterm = {n: v.get("term") for n, v in variables.items() if isinstance(v, dict)}
        st = self.model.store

        def tmatch(g, value):
            if isinstance(value, bool):
                return False
            if isinstance(value, int):
                return g == ("n", value)
            if isinstance(value, str):
                return show(g) == value or (g[0] == "s" and g[1] == value)
            return False

        # variables
        for name, v in sorted(variables.items()):
            where = f"IR variables.{name}"
            df = v.get("derived_from")
            for t in ([df] if isinstance(df, str) else list(df or [])):
                a = self.proved(t, where)
                if a is None:
                    continue
                if a[0] == "var" and len(a[1]) == 3:
                    if show(a[1][0]) != v.get("term"):
                        self.fail(f"{where}: {t} is about {show(a[1][0])}, the IR says {v.get('term')}")
                    if "quantity" in v and not tmatch(a[1][1], v["quantity"]):
                        self.fail(f"{where}: quantity {v['quantity']} differs from {t}")
                    if "size" in v and not tmatch(a[1][2], v["size"]):
                        self.fail(f"{where}: size {v['size']} differs from {t}")
                elif a[0] == "constant" and len(a[1]) == 2:
                    if show(a[1][0]) != v.get("term"):
                        self.fail(f"{where}: {t} is about {show(a[1][0])}, the IR says {v.get('term')}")
            term = v.get("term")
            if term is None:
                continue
            try:
                g = parse_term(term)
            except Reject as e:
                self.fail(f"{where}: bad term: {e}")
                continue
            role = v.get("role")
            # an extension's constant (extensions/pipeline.py folds ext_constant inputs into constants)
            ext_c = role == "constant" and any(row[0] == g for row in st.get(("ext_constant", 3)))
            if role == "parameter" and (g,) not in st.get(("parameter", 1)):     # policy_parameters.lp
                self.fail(f"{where}: role 'parameter' but parameter({term}) is not derived")
            # an output is what the interface shows (rules/interface.lp)
            for pred, r in ((("shown", 1), "output"), (("input", 1), "input")):
                if ext_c and r == "input":
                    continue
                if pred in self.model.store.rows or any((x["head"][0], len(x["head"][1])) == pred for x in self.rules):
                    if (role == r) != ((g,) in st.get(pred)):
                        self.fail(f"{where}: role {role!r} but {r}({term}) is "
                                  f"{'derived' if (g,) in st.get(pred) else 'not derived'}")
            if any((x["head"][0], len(x["head"][1])) == ("constant", 2) for x in self.rules):
                isc = any(row[0] == g for row in st.get(("constant", 2))) or ext_c
                if (role in ("constant", "parameter")) != isc and role != "output":
                    self.fail(f"{where}: role {role!r} but constant({term},_) is {'derived' if isc else 'not derived'}")

        # joints: each at the place of the joint arrays that its proven joint_order(J, I) gives
        if any((x["head"][0], len(x["head"][1])) == ("joint_order", 2) for x in self.rules):
            for k, j in enumerate(ir.get("joints") or []):
                where = f"IR joints[{k}]"
                a = self.proved(j.get("derived_from"), where) if isinstance(j, dict) else None
                if a is None:
                    continue
                if a[0] != "joint_order" or len(a[1]) != 2:
                    self.fail(f"{where}: derived_from must name a joint_order(J, I) atom")
                elif not (tmatch(a[1][0], j.get("iri")) and tmatch(a[1][1], j.get("index")) and j.get("index") == k):
                    self.fail(f"{where}: {j.get('iri')} at index {j.get('index')}, but the proof says "
                              f"{show(a[1][0])} at {show(a[1][1])}")

        # closures
        cterm = {}
        writers = {}
        need_rw = any((x["head"][0], len(x["head"][1])) == ("reads", 2) for x in self.rules)
        for name, c in sorted(closures.items()):
            where = f"IR closures.{name}"
            df = c.get("derived_from")
            atoms = []
            for t in ([df] if isinstance(df, str) else list(df or [])):
                a = self.proved(t, where)
                if a is not None:
                    atoms.append((t, a))
            cl = [a for t, a in atoms if a[0] == "closure" and len(a[1]) == 2]
            if len(cl) != 1:
                self.fail(f"{where}: derived_from must name exactly one verified closure(C, Operator) atom")
                continue
            C = cl[0][1][0]
            cterm[name] = C
            if "term" in c and show(C) != c["term"]:
                self.fail(f"{where}: closure atom is about {show(C)}, the IR says {c['term']}")
            if not tmatch(cl[0][1][1], c.get("operator")):
                self.fail(f"{where}: operator {c.get('operator')!r} but the proof says {show(cl[0][1][1])}")
            args = dict(c.get("args") or {})
            backed = set()
            for t, a in atoms:
                if a[0] == "arg" and len(a[1]) == 3:
                    Cc, role, var = a[1]
                    rname = role[1] if role[0] in ("s",) else show(role)
                    if Cc != C:
                        self.fail(f"{where}: {t} is about closure {show(Cc)}, not {show(C)}")
                    elif rname not in args:
                        self.fail(f"{where}: {t}: the IR has no argument {rname}")
                    elif isinstance(args[rname], dict):      # element of an array variable
                        want = f"elem({vterm.get(args[rname].get('var'))},{args[rname].get('index')})"
                        if want != show(var):
                            self.fail(f"{where}: argument {rname} is {want} in the IR but {show(var)} in {t}")
                        elif "offset" in args[rname]:
                            self.check_offset(where, rname, var, args[rname]["offset"])
                    elif vterm.get(args[rname], args[rname]) != show(var) and not tmatch(var, args[rname]):
                        self.fail(f"{where}: argument {rname} is {args[rname]} "
                                  f"({vterm.get(args[rname])}) in the IR but {show(var)} in {t}")
                    backed.add(rname)
                elif a[0] == "order" and a[1] and a[1][0] != C:
                    self.fail(f"{where}: {t} is about closure {show(a[1][0])}, not {show(C)}")
                elif a[0] == "order" and "order" in c:
                    want = c["order"]
                    if len(want) != len(a[1]) - 1 or not all(tmatch(x, y) for x, y in zip(a[1][1:], want)):
                        self.fail(f"{where}: order {want} differs from {t}")
            for rname in sorted(set(args) - backed):
                self.fail(f"{where}: argument {rname}={args[rname]} is not backed by a verified arg atom")
            if need_rw:
                for rel, field in ((("reads", 2), "reads"), (("writes", 2), "writes")):
                    derived = sorted(show(row[1]) for row in st.get(rel) if row[0] == C)
                    listed = sorted(vterm.get(x, x) for x in c.get(field) or [])
                    if derived != listed:
                        self.fail(f"{where}: {field} {c.get(field)} differ from the derived "
                                  f"{rel[0]}({show(C)},V): {derived}")
            for v in c.get("writes") or []:
                writers.setdefault(v, []).append(name)
        if any((x["head"][0], len(x["head"][1])) == ("needed_closure", 1) for x in self.rules):
            needed = {show(row[0]) for row in st.get(("needed_closure", 1))}
            have = {show(C) for C in cterm.values()}
            for m in sorted(needed - have):
                self.fail(f"IR closures: needed closure {m} is missing")
            for m in sorted(have - needed):
                self.fail(f"IR closures: {m} is not a needed closure")

        # schedule
        if sorted(schedule) != sorted(closures):
            missing = sorted(set(closures) - set(schedule))
            extra = sorted(set(schedule) - set(closures))
            dup = sorted({x for x in schedule if schedule.count(x) > 1})
            self.fail(f"IR schedule: not a permutation of the closures (missing {missing}, unknown {extra}, "
                      f"repeated {dup})")
        sd = ir.get("schedule_derived_from")
        keys = []
        for i, name in enumerate(schedule):
            c = closures.get(name) or {}
            df = c.get("derived_from")
            alls = list([df] if isinstance(df, str) else df or [])
            if sd:
                alls += [sd[i]] if i < len(sd) and isinstance(sd[i], str) else list(sd[i] if i < len(sd) else [])
            key = None
            for t in alls:
                try:
                    a = parse_ground_atom(t)
                except Reject:
                    continue
                if a[0] == "schedule" and len(a[1]) == 2:
                    if not self.verified.get(show_atom(*a)):
                        self.fail(f"IR schedule[{i}] {name}: {t} has no verified proof")
                    elif a[1][1] != ("n", i) and a[1][1] != ("n", i + 1):
                        self.fail(f"IR schedule[{i}] {name}: position {i} but {t}")
                    key = ("index", a[1][1])
                elif a[0] == "order" and key is None:
                    if not self.verified.get(show_atom(*a)):
                        self.fail(f"IR schedule[{i}] {name}: {t} has no verified proof")
                    key = ("order", tuple(order_key(x) for x in a[1][1:]), show(a[1][0]))
            if key is None:
                self.fail(f"IR schedule[{i}] {name}: not backed by a verified order(...) or schedule(...) atom")
            keys.append(key)
        for i in range(1, len(keys)):
            a, b = keys[i - 1], keys[i]
            if a and b and a[0] == b[0] and not a[1:] < b[1:]:
                self.fail(f"IR schedule[{i - 1}..{i}]: {schedule[i - 1]} before {schedule[i]} contradicts their "
                          f"derived order keys")
        if keys and all(k and k[0] == "index" for k in keys):
            idx = [k[1][1] for k in keys]
            if idx != list(range(idx[0], idx[0] + len(idx))) or idx[0] not in (0, 1):
                self.fail(f"IR schedule: indices {idx} are not dense")

        # (a) every read is an input/constant or written earlier (by all of its non-accumulating writers)
        done = set()
        written_by = {}
        for i, name in enumerate(schedule):
            c = closures.get(name) or {}
            reads = c.get("reads") or []
            writes = set(c.get("writes") or [])
            for v in reads:
                role = (variables.get(v) or {}).get("role")
                if role in ("input", "constant", "parameter"):
                    continue
                if v not in variables:
                    self.fail(f"IR schedule[{i}] {name}: reads undeclared variable {v}")
                    continue
                earlier = written_by.get(v, [])
                if v in writes:
                    # accumulator: some other writer (its initialiser) must run first
                    if not earlier:
                        self.fail(f"IR schedule[{i}] {name}: accumulates into {v} before anything wrote it")
                    continue
                if not earlier:
                    self.fail(f"IR schedule[{i}] {name}: reads {v} before any closure writes it")
                    continue
                late = [w for w in writers.get(v, []) if w not in done and w != name]
                if late:
                    self.fail(f"IR schedule[{i}] {name}: reads {v} before its writer(s) {', '.join(late)}")
            for v in writes:
                role = (variables.get(v) or {}).get("role")
                if role in ("input", "constant", "parameter"):
                    self.fail(f"IR schedule[{i}] {name}: writes {role} variable {v}")
                written_by.setdefault(v, []).append(name)
            done.add(name)
        # (b) outputs are produced
        for v, ent in sorted(variables.items()):
            if ent.get("role") == "output" and v not in writers:
                self.fail(f"IR variables.{v}: output is written by no closure")


def _joint_offset(ir, idx):
    """The array position of a joint-space element index: at(J1, J2) is the block at J1's rows and J2's
    columns of an nv x nv matrix, col(J) J's first column in the first row, row_block(J, K, W) as ir._element. Rows and columns count
    velocity DoFs: a joint's block starts at the sum of the nv of the joints before it in the IR's list."""
    joints = [j for j in ir.get("joints") or [] if isinstance(j, dict)]
    start, nv = {}, 0
    for j in sorted(joints, key=lambda j: j.get("index", 0)):
        start[j.get("iri")] = nv
        nv += j.get("nv", 1)
    if idx[0] == "f" and idx[1] == "row_block" and len(idx[2]) == 3 and idx[2][2][0] == "n":
        # row_block(J, K, W): J's row, the W columns of K's block, of an nv x W nv matrix (regressor.lp)
        (a, j), (b, k), (_, w) = idx[2]
        if a == "s" and b == "s" and j in start and k in start and isinstance(w, int):
            return start[j] * w * nv + w * start[k]
        return None
    if idx[0] != "f" or not all(a[0] == "s" and a[1] in start for a in idx[2]):
        return None
    if idx[1] == "at" and len(idx[2]) == 2:
        return start[idx[2][0][1]] * nv + start[idx[2][1][1]]
    if idx[1] == "col" and len(idx[2]) == 1:
        return start[idx[2][0][1]]
    return None


def parse_term(text):
    a = parse_ground_atom(f"t({text})")
    return a[1][0]


def check_bundle(bundle, rules_dir=None):
    """Return (ok, failures, notes)."""
    c = Checker(bundle, rules_dir)
    try:
        ok = c.run()
    except Reject as e:
        c.failures.append(str(e))
        ok = False
    return ok, c.failures, c.notes


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    rules_dir = None
    quiet = False
    pos = []
    while argv:
        a = argv.pop(0)
        if a == "--rules":
            if not argv:
                print("usage: python -m kinlog.datalog.checker BUNDLE [--rules DIR] [--quiet]", file=sys.stderr)
                return 2
            rules_dir = (rules_dir or []) + [argv.pop(0)]
        elif a in ("-q", "--quiet"):
            quiet = True
        else:
            pos.append(a)
    if len(pos) != 1:
        print("usage: python -m kinlog.datalog.checker BUNDLE [--rules DIR] [--quiet]", file=sys.stderr)
        return 2
    try:
        c = Checker(pos[0], rules_dir)
        ok = c.run()
    except Reject as e:
        print(f"REJECTED: {e}")
        return 1
    except (OSError, ValueError, KeyError) as e:
        print(f"cannot read bundle {pos[0]}: {e}", file=sys.stderr)
        return 2
    if not ok:
        for f in c.failures:
            print("FAIL " + f)
        print(f"REJECTED: {len(c.failures)} failing step(s)")
        return 1
    if not quiet:
        for n in c.notes[:20]:
            print("note: " + n)
        n = len(c.proofs.get("nodes", {}))
        print(f"VERIFIED: {n} proof nodes, {len(c.ir.get('closures') or {})} closures, "
              f"{len(c.ir.get('schedule') or [])} schedule positions, "
              f"{len(c.ir.get('variables') or {})} variables")
    return 0


if __name__ == "__main__":
    sys.exit(main())
