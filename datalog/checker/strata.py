"""Stratification and the model: every relation used under negation or in an aggregate, complete."""

import sys

from .errors import Reject, Undef
from .terms import ev
from .relations import Delta, Evaluator, Store, global_vars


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
        self._plans = {}     # id(rule) -> its literal plans (relations.Evaluator): self.rules keeps them alive
        self._shapes = {}    # id(rule) -> (its variables, its literals in its own component): _shape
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
            store.reset(p, set(base_rows.get(p, ())))
        delta = {}
        first = True
        while True:
            new = {}
            for r in rules:
                gv, recursive = self._shape(r, comp)
                body = r["body"]
                runs = []
                if first:
                    runs.append(None)
                else:
                    for i, p in recursive:
                        rows = delta.get(p)
                        if rows:
                            runs.append((i, rows))
                if not runs:
                    continue
                ev_ = Evaluator(store, f"{r['file']}:{r['line']}", self._plans.setdefault(id(r), {}))
                ev_.negstore = negstore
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
            delta = {p: Delta(rows) for p, rows in new.items()}     # indexed once per round, for every rule
            first = False
        return {p: set(store.rows.get(p, ())) for p in comp}

    def _shape(self, r, comp):
        """(the rule's variables, [(i, pred)] its positive body literals of the component `comp`): the
        literals a semi-naive round restricts to the last round's rows."""
        got = self._shapes.get(id(r))
        if got is None:
            got = self._shapes[id(r)] = (global_vars(r), [
                (i, (l[1][0], len(l[1][1]))) for i, l in enumerate(r["body"])
                if l[0] == "pos" and (l[1][0], len(l[1][1])) in comp])
        return got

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
