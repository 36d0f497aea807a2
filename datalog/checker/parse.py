"""The parser: rules as tagged tuples, pools and intervals expanded (one rule per choice), ground atoms."""

from .errors import AGGS, CMPS, INF, Reject, SUP, Undef
from .scan import scan
from .terms import ev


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
        # pools (p(a; b), (a; b)) and intervals (lo..hi) stand for one rule per choice (as gringo expands
        # them): in the head, where an interval is allowed too, and in positive body atoms
        for l in body:
            if l[0] != "pos" and _has_pool(l):
                self.fail("a pool or interval may stand only in the head or in a positive body atom", tok)
            if l[0] == "pos" and _has_pool(l, ranges_only=True):
                self.fail("an interval may stand only in the head", tok)
        alternatives = [[x] for x in _expand_atom(head, self, tok)]
        for l in body:
            opts = [("pos", a) for a in _expand_atom(l[1], self, tok)] if l[0] == "pos" else [l]
            alternatives = [alt + [o] for alt in alternatives for o in opts]
        for alt in alternatives:
            self.rules.append({"head": alt[0], "body": alt[1:], "file": self.fname, "line": tok[2], "text": text})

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
        """The argument tuple; p(a, b; c, d) is the pool of the tuples (a, b) and (c, d)."""
        out, alts = [], []
        if self.isp(close):
            self.k += 1
            return tuple(out)
        out.append(self.term())
        while self.isp(",") or self.isp(";"):
            if self.isp(";"):
                alts.append(tuple(out))
                out = []
                self.k += 1
                out.append(self.term())
                continue
            self.k += 1
            out.append(self.term())
        self.eat(close)
        if alts:
            alts.append(tuple(out))
            if len({len(a) for a in alts}) != 1:
                self.fail("the tuples of a pool differ in length")
            return (("argpool", tuple(alts)),)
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
        if self.isp(".."):
            self.k += 1
            a = ("range", a, self.term())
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
            if self.isp(";") and len(items) == 1 and not trailing:      # (a; b; ...): a pool of terms
                while self.isp(";"):
                    self.k += 1
                    items.append(self.term())
                self.eat(")")
                return ("pool", tuple(items))
            self.eat(")")
            if len(items) == 1 and not trailing:
                return items[0]
            return ("f", "", tuple(items))
        self.k -= 1
        self.fail(f"unexpected token {v!r}")


def _has_pool(x, ranges_only=False):
    """Whether a literal or term (the parser's tuples) holds a pool or an interval (only an interval)."""
    if isinstance(x, tuple) and x and x[0] in ("pool", "argpool", "range"):
        return x[0] == "range" or not ranges_only or any(_has_pool(y, ranges_only) for y in x[1:])
    return isinstance(x, tuple) and any(_has_pool(y, ranges_only) for y in x if isinstance(y, tuple))


def _expand_term(t, parser, tok):
    """The terms a term with pools and intervals stands for, in order (gringo's)."""
    k = t[0]
    if k == "pool":
        return [y for a in t[1] for y in _expand_term(a, parser, tok)]
    if k == "range":
        try:
            lo, hi = ev(t[1], {}), ev(t[2], {})
        except (Undef, KeyError):
            parser.fail("an interval's bounds must be ground integers", tok)
        if lo[0] != "n" or hi[0] != "n":
            parser.fail("an interval's bounds must be integers", tok)
        return [("n", i) for i in range(lo[1], hi[1] + 1)]
    if k == "f":
        return [("f", t[1], combo) for combo in _expand_args(t[2], parser, tok)]
    if k == "op":
        return [("op", t[1], a, b) for a in _expand_term(t[2], parser, tok) for b in _expand_term(t[3], parser, tok)]
    if k == "neg":
        return [("neg", a) for a in _expand_term(t[1], parser, tok)]
    return [t]


def _expand_args(args, parser, tok):
    if len(args) == 1 and args[0][0] == "argpool":
        return [c for alt in args[0][1] for c in _expand_args(alt, parser, tok)]
    out = [()]
    for a in args:
        out = [c + (x,) for c in out for x in _expand_term(a, parser, tok)]
    return out


def _expand_atom(atom, parser, tok):
    return [(atom[0], args) for args in _expand_args(atom[1], parser, tok)]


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
