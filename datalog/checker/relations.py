"""Relations as indexed stores, and the bottom-up evaluator of one rule."""

from .errors import INF, Reject, SUP, Undef
from .terms import arith_free, ev, ground_pattern, has_anon, holds, order_key, unify, vars_of


class Store:
    def __init__(self):
        self.rows = {}   # pred -> set(args)
        self.idx = {}    # (pred, positions) -> {key: [args]}
        self._of = {}    # pred -> [(positions, its index)]: the indexes a new row of pred goes into

    def get(self, pred):
        return self.rows.get(pred, ())

    def add(self, pred, args):
        rows = self.rows.setdefault(pred, set())
        if args in rows:
            return False
        rows.add(args)
        for pos, ix in self._of.get(pred, ()):
            ix.setdefault(tuple(args[i] for i in pos), []).append(args)
        return True

    def reset(self, pred, rows):
        """pred's rows replaced by `rows`, its indexes dropped (built again when asked)."""
        self.rows[pred] = rows
        for pos, _ix in self._of.pop(pred, ()):
            del self.idx[(pred, pos)]

    def find(self, pred, pos, key):
        if not pos:
            return self.rows.get(pred, ())
        ix = self.idx.get((pred, pos))
        if ix is None:
            ix = {}
            for a in self.rows.get(pred, ()):
                ix.setdefault(tuple(a[i] for i in pos), []).append(a)
            self.idx[(pred, pos)] = ix
            self._of.setdefault(pred, []).append((pos, ix))
        return ix.get(key, ())


class Delta:
    """The rows a semi-naive round added to one relation, looked up like a Store's (find)."""

    def __init__(self, rows):
        self.rows = rows
        self._idx = {}

    def __len__(self):
        return len(self.rows)

    def find(self, _pred, pos, key):
        if not pos:
            return self.rows
        ix = self._idx.get(pos)
        if ix is None:
            ix = self._idx[pos] = {}
            for a in self.rows:
                ix.setdefault(tuple(a[i] for i in pos), []).append(a)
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
    """Solve rule bodies against a Store.  Literal order is chosen per bound-variable set (_compile)."""

    def __init__(self, store, where, plans=None):
        self.store = store
        self.where = where   # file:line for error messages
        self.negstore = None
        # (literals, bound variables, ...) -> the order they are solved in (_compile): one rule's, kept by its caller
        self._plans = {} if plans is None else plans

    def solve(self, lits, s, gvars, delta=None):
        """Yield every extension of binding s satisfying all lits.  delta=(i, rows) restricts lit i to
        the rows (a Delta, or any collection of argument tuples)."""
        di = None if delta is None else delta[0]
        key = (tuple(map(id, lits)), frozenset(s), frozenset(gvars), di)
        plan = self._plans.get(key)
        if plan is None:
            first = None if di is None else self._pos_step(lits[di], s.keys())
            plan = self._plans[key] = (first, self._compile(lits, s.keys(), gvars, di))
        first, steps = plan
        if delta is None:
            yield from self._run(steps, 0, s)
            return
        rows = delta[1] if isinstance(delta[1], Delta) else Delta(delta[1])
        yield from self._match(first, rows.find, steps, s)

    def _compile(self, lits, bound, gvars, first=None):
        """The literals in the order they are solved from the bound variables `bound` (after literal
        `first`, matched by the caller): each step (how, literal, what it needs) as _choose picks it. The
        choice depends only on which variables are bound, and which are after each step does not depend
        on the values (a positive literal binds its variables, a binding its pattern's, an aggregate its
        guard's), so the order is fixed once per literal list and bound set. The literals are the parsed
        rules' own objects, alive for the run."""
        lits = list(lits)
        bound = set(bound)
        if first is not None:
            bound |= lit_vars(lits[first])
            del lits[first]
        steps = []
        while lits:
            j, how, extra = self._choose(lits, bound, gvars)
            l = lits.pop(j)
            if how == "pos":
                extra = self._pos_step(l, bound)
                bound |= lit_vars(l)
            elif how == "bind":
                bound |= vars_of(extra[0], set())
            elif how == "agg":
                extra = gvars                   # the rule's variables the aggregate's elements share
                for g in (l[3] and l[3][0], l[4] and l[4][1]):
                    if g:
                        vars_of(g, bound)
            steps.append((how, l, extra))
        return tuple(steps)

    def _run(self, steps, k, s):
        if k == len(steps):
            yield s
            return
        how, l, extra = steps[k]
        k += 1
        if how == "pos":
            yield from self._match(extra, self.store.find, steps, s, k)
        elif how == "test":
            try:
                if holds(l[1], ev(l[2], s), ev(l[3], s)):
                    yield from self._run(steps, k, s)
            except Undef:
                pass
        elif how == "bind":
            pat, val = extra
            try:
                g = ev(val, s)
            except Undef:
                return
            s2 = dict(s)
            if unify(pat, g, s2):
                yield from self._run(steps, k, s2)
        elif how == "not":
            if not self.present(l[1], s, self.negstore or self.store):
                yield from self._run(steps, k, s)
        else:
            for s2 in self.agg_bind(l, s, extra):
                yield from self._run(steps, k, s2)

    @staticmethod
    def _pos_step(l, bound):
        """How a positive literal is matched with the variables `bound` bound: (pred, the argument
        positions it is looked up by and their terms, the names of those terms when all are variables,
        the positions assigned a fresh variable, the positions unified)."""
        name, args = l[1]
        pos, keyterms, pats = [], [], []
        for i, a in enumerate(args):
            if vars_of(a, set()) <= bound and not has_anon(a):
                pos.append(i)
                keyterms.append(a)
            else:
                pats.append((i, a))
        # a pattern that is a variable occurring nowhere else in the literal is assigned, not unified
        counts = {}
        for _i, a in pats:
            for v in vars_of(a, set()):
                counts[v] = counts.get(v, 0) + 1
        fast = tuple((i, a[1]) for i, a in pats if a[0] == "v" and counts[a[1]] == 1)
        fast_at = {i for i, _n in fast}
        slow = tuple((i, a) for i, a in pats if i not in fast_at)
        names = tuple(a[1] for a in keyterms) if all(a[0] == "v" for a in keyterms) else None
        return (name, len(args)), tuple(pos), tuple(keyterms), names, fast, slow

    def _match(self, step, find, steps, s, k=0):
        """The rows `find(pred, positions, key)` gives for a positive literal (a _pos_step), each
        extending s, then the steps from k."""
        pred, pos, keyterms, names, fast, slow = step
        try:
            key = tuple(s[n] for n in names) if names is not None else tuple(ev(a, s) for a in keyterms)
        except Undef:
            return
        for row in find(pred, pos, key):
            s2 = dict(s)
            for i, n in fast:
                s2[n] = row[i]
            if slow and not all(unify(a, row[i], s2) for i, a in slow):
                continue
            yield from self._run(steps, k, s2)

    def _choose(self, lits, bound, gvars):
        best = None
        for j, l in enumerate(lits):
            kind = l[0]
            if kind == "cmp":
                _, op, a, b = l
                ga = vars_of(a, set()) <= bound and not has_anon(a)
                gb = vars_of(b, set()) <= bound and not has_anon(b)
                if ga and gb:
                    return j, "test", None
                if op == "=" and (ga and arith_free(b) or gb and arith_free(a)):
                    return j, "bind", ((b, a) if ga else (a, b))
            elif kind == "not":
                if lit_vars(l) <= bound:
                    return j, "not", None
            elif kind == "agg":
                inner = set()
                for terms, conds in l[2]:
                    for t in terms:
                        vars_of(t, inner)
                    for c in conds:
                        inner |= lit_vars(c)
                if (inner & gvars) <= bound and self._guards_ready(l, bound):
                    return j, "agg", None
        score = None
        for j, l in enumerate(lits):
            if l[0] != "pos":
                continue
            args = l[1][1]
            ok = all(arith_free(a) or vars_of(a, set()) <= bound for a in args)
            if not ok:
                continue
            nb = sum(1 for a in args if vars_of(a, set()) <= bound and not has_anon(a))
            if score is None or nb > score:
                best, score = j, nb
        if best is None:
            raise Reject(f"{self.where}: unsafe rule (cannot order literals {lits})")
        return best, "pos", None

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
    def _guards_ready(l, bound):
        for g in (l[3] and (l[3][0], l[3][1]), l[4] and (l[4][1], l[4][0])):
            if not g:
                continue
            t, op = g
            if vars_of(t, set()) <= bound:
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
