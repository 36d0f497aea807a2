"""The explainer: minimal-height proof trees for derived atoms.

An own bottom-up evaluator over :mod:`datalog.syntax`'s AST (clingo is only
used, optionally, to cross-check the model).  Evaluation is by strongly
connected component of the predicate dependency graph, in dependency order;
inside a component it is semi-naive and *level-wise by global proof height*:
round ``h`` derives exactly the atoms whose best proof has height ``h``, where

    height(input fact)  = 0
    height(rule instance) = 1 + max(height of its positive premises)   (max {} = 0)

Negated literals and aggregates do not contribute to the height: they are
evaluated against the complete relations of lower components (and, for a
component with negation inside it, against the component's own unique model,
computed first by the alternating fixpoint).  The first rule instance found
for an atom in its round is recorded as its proof.

Public API::

    ex = Explainer(rule_files, facts_text, sources=None, model=None)
    ex.atoms()               -> set[str]            # the whole model
    ex.height(atom)          -> int
    ex.explain(atom)         -> dict                # nested proof tree
    ex.explain_dag(atoms)    -> {"nodes": {...}, "roots": {...}}
    explain(rule_files, facts_text, atom, sources=None, model=None) -> dict
"""

from __future__ import annotations

import os
from collections import defaultdict

from . import syntax as S
from .syntax import (INF, SUP, Agg, Anon, BinOp, Cmp, DatalogError, Fn, Lit, Neg, Undefined, Val, Var,
                     atom_str, compare, evaluate, match, term_key, term_str)


class ModelMismatch(Exception):
    pass


# ------------------------------------------------------------------ relations
def _put(idx, key, args):
    lst = idx.get(key)
    if lst is None:
        idx[key] = [args]
    else:
        lst.append(args)


class Relation:
    __slots__ = ("facts", "buckets", "indexes", "hindexes")

    def __init__(self):
        self.facts = {}  # args -> height
        self.buckets = defaultdict(list)  # height -> [args]
        self.indexes = {}  # positions -> {key: [args]}
        self.hindexes = {}  # positions -> {(key, height): [args]}: the semi-naive delta by key

    def add(self, args, h):
        self.facts[args] = h
        self.buckets[h].append(args)
        for pos, idx in self.indexes.items():
            _put(idx, tuple(args[p] for p in pos), args)
        for pos, idx in self.hindexes.items():
            _put(idx, (tuple(args[p] for p in pos), h), args)

    def lookup(self, pos, key):
        if not pos:
            return self.facts.keys()
        idx = self.indexes.get(pos)
        if idx is None:
            idx = self.indexes[pos] = {}
            for args in self.facts:
                _put(idx, tuple(args[p] for p in pos), args)
        return idx.get(key, ())

    def lookup_at(self, pos, key, h):
        """The facts of height h whose positions pos hold key."""
        idx = self.hindexes.get(pos)
        if idx is None:
            idx = self.hindexes[pos] = {}
            for args, ah in self.facts.items():
                _put(idx, (tuple(args[p] for p in pos), ah), args)
        return idx.get((key, h), ())

    def max_height(self):
        return max(self.buckets) if self.buckets else -1


_EMPTY = Relation()


def _has_unbound_arith(t, bound):
    c = t.__class__
    if c in (BinOp, Neg):
        return not t.vars() <= bound or S.has_anon(t)
    if c is Fn:
        return any(_has_unbound_arith(a, bound) for a in t.args)
    return False


def _ground(t, bound):
    return t.vars() <= bound and not S.has_anon(t)


# ---------------------------------------------------------------- plan steps
class Scan:
    """Positive atom: index lookup on bound args, match the rest."""

    __slots__ = ("lit", "pred", "pos", "keyterms", "keyparts", "rest", "fresh", "unify", "mode", "bind_all")

    def __init__(self, lit, bound, mode):
        self.lit = lit
        atom = lit.atom if isinstance(lit, Lit) else lit
        self.pred = atom.pred
        pos, keyterms, rest = [], [], []
        for i, t in enumerate(atom.args):
            if _ground(t, bound):
                pos.append(i)
                keyterms.append(t)
            elif not isinstance(t, Anon):
                rest.append((i, t))
        self.pos, self.keyterms, self.rest = tuple(pos), tuple(keyterms), tuple(rest)
        self.mode = mode  # None (complete), "lt", "le", "eq"
        # the key's parts when it is variables and values only: (True, a variable's name) or (False, the
        # value); of the rest, the positions that bind a variable occurring once in the atom (assigned, not
        # matched) and the others (matched)
        self.keyparts = tuple((True, t.name) if isinstance(t, Var) else (False, t.v) for t in keyterms) \
            if all(isinstance(t, (Var, Val)) for t in keyterms) else None
        count = {}
        for _i, t in rest:
            for v in t.vars():
                count[v] = count.get(v, 0) + 1
        self.fresh = tuple((i, t.name) for i, t in rest if isinstance(t, Var) and count[t.name] == 1)
        self.unify = tuple((i, t) for i, t in rest if not (isinstance(t, Var) and count[t.name] == 1))


class Plan:
    __slots__ = ("steps", "delta")

    def __init__(self, steps, delta):
        self.steps, self.delta = steps, delta


class CompiledRule:
    def __init__(self, rule):
        self.rule = rule
        self.pos_idx = [i for i, l in enumerate(rule.body) if isinstance(l, Lit) and not l.neg]
        self.global_vars = set(rule.head.vars())
        for l in rule.body:
            if isinstance(l, Agg):
                self.global_vars |= l.guard_vars()
            else:
                self.global_vars |= l.vars()
        self.plans = {}


# -------------------------------------------------------------- stratification
def _sccs(nodes, edges):
    """Tarjan (iterative). edges: node -> iterable of successors. Returns SCCs in dependency order
    (a component comes after every component it depends on)."""
    index, low, onstack, stack, out = {}, {}, set(), [], []
    counter = [0]
    for root in nodes:
        if root in index:
            continue
        work = [(root, iter(edges.get(root, ())))]
        index[root] = low[root] = counter[0]
        counter[0] += 1
        stack.append(root)
        onstack.add(root)
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    onstack.add(w)
                    work.append((w, iter(edges.get(w, ()))))
                    advanced = True
                    break
                if w in onstack:
                    low[v] = min(low[v], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    onstack.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                out.append(comp)
    return out


def _pred_str(p):
    return f"{p[0]}/{p[1]}"


def _cycle_message(kind, rule, u, v, comp, pos_edges):
    """A cycle u -kind-> v ->* u within comp, naming rules file:line."""
    # BFS from v back to u over edges within comp
    prev = {v: None}
    queue = [v]
    while queue:
        x = queue.pop(0)
        if x == u:
            break
        for (y, r) in pos_edges.get(x, ()):
            if y in comp and y not in prev:
                prev[y] = (x, r)
                queue.append(y)
    path = []
    x = u
    while prev.get(x):
        px, r = prev[x]
        path.append(f"{_pred_str(px)} -> {_pred_str(x)} ({r.file}:{r.line})")
        x = px
    path.reverse()
    head = f"{_pred_str(u)} -{kind}-> {_pred_str(v)} ({rule.file}:{rule.line})"
    return "not stratified: " + kind + " inside a recursive component: " + "; ".join([head] + path)


# ------------------------------------------------------------------ explainer
def _load_rule_sources(rule_files):
    out = []
    for rf in rule_files:
        if isinstance(rf, (tuple, list)):
            out.append((rf[0], rf[1]))
        else:
            with open(rf, encoding="utf-8") as f:
                out.append((os.path.basename(rf), f.read()))
    return out


class Explainer:
    """Evaluate a rule program bottom-up, recording minimal-height proofs.

    ``rule_files``: paths (named by basename) or ``(name, text)`` pairs.
    ``facts_text``: input facts (ground facts in rule syntax).
    ``sources``: ``{atom text: {"file","graph","id","property"}}`` for input facts.
    ``model``: optional iterable of atoms (``str`` or ``clingo.Symbol``) computed by clingo;
    compared with the evaluator's model (``ModelMismatch`` if different).  With
    ``shown_only=True`` the comparison is restricted to the ``#show p/n`` signatures.
    """

    def __init__(self, rule_files, facts_text="", sources=None, model=None, shown_only=False,
                 facts_name="facts.lp"):
        self.rule_sources = _load_rule_sources(rule_files)
        self.prog = S.parse_program(self.rule_sources)
        self.sources = dict(sources or {})
        self.facts_name = facts_name
        self.input = S.parse_facts(facts_text or "", facts_name)
        self.rel = defaultdict(Relation)
        self.input_set = set()
        self.prov = {}  # (pred, args) -> (crule, binding, matched)
        self._agg_cache = {}
        self._compile()
        self._evaluate()
        if model is not None:
            self.check_model(model, shown_only)

    # ---------------------------------------------------------- compilation
    def _compile(self):
        rules = [CompiledRule(r) for r in self.prog.rules]
        self.crules = rules
        heads = defaultdict(list)
        edges = defaultdict(set)
        pos_edges = defaultdict(list)
        special = []  # (kind, rule, head pred, body pred)
        preds = set()
        for cr in rules:
            r = cr.rule
            hp = r.head.pred
            heads[hp].append(cr)
            preds.add(hp)
            for l in r.body:
                if isinstance(l, Lit):
                    edges[hp].add(l.atom.pred)
                    preds.add(l.atom.pred)
                    if l.neg:
                        special.append(("negation", r, hp, l.atom.pred))
                    else:
                        pos_edges[l.atom.pred].append((hp, r))
                elif isinstance(l, Agg):
                    for e in l.elems:
                        for c in e.cond:
                            if isinstance(c, Lit):
                                edges[hp].add(c.atom.pred)
                                preds.add(c.atom.pred)
                                special.append(("aggregate", r, hp, c.atom.pred))
                                pos_edges[c.atom.pred].append((hp, r))
            for l in r.body:
                if isinstance(l, Lit) and l.neg:
                    pos_edges[l.atom.pred].append((hp, r))
        for (p, _a) in self.input:
            preds.add(p)
        comps = _sccs(sorted(preds), edges)
        comp_of = {}
        for i, c in enumerate(comps):
            for p in c:
                comp_of[p] = i
        self.comps = comps
        self.comp_of = comp_of
        self.heads = heads
        # stratification check
        self.local_neg = set()  # components with negation inside (need alternating fixpoint)
        for kind, r, hp, bp in special:
            if comp_of[hp] == comp_of[bp]:
                comp = set(comps[comp_of[hp]])
                if kind == "aggregate":
                    raise DatalogError(r.file, r.line, _cycle_message(kind, r, hp, bp, comp, pos_edges))
                self.local_neg.add(comp_of[hp])
                self._neg_cycle = (r, hp, bp, comp, pos_edges)
        # planning
        for cr in rules:
            comp = comp_of[cr.rule.head.pred]
            cr.comp = comp
            if not cr.pos_idx:
                cr.plans[None] = self._plan(cr, None)
            for d in cr.pos_idx:
                cr.plans[d] = self._plan(cr, d)
            for l in cr.rule.body:
                if isinstance(l, Agg):
                    self._plan_agg(cr, l)

    def _plan(self, cr, delta):
        r = cr.rule
        body = r.body
        bound = set()
        steps = []
        remaining = list(range(len(body)))
        pos_order = {i: k for k, i in enumerate(cr.pos_idx)}

        def mode_for(i):
            if delta is None:
                return "le"
            if i == delta:
                return "eq"
            return "lt" if pos_order[i] < pos_order[delta] else "le"

        if delta is not None and not any(_has_unbound_arith(t, bound) for t in body[delta].atom.args):
            lit = body[delta]
            steps.append(("scan", delta, Scan(lit, bound, "eq")))
            bound |= lit.vars()
            remaining.remove(delta)
        steps.extend(self._plan_rest(r, body, remaining, bound, mode_for, cr.global_vars))
        missing = r.head.vars() - bound
        if missing:
            raise DatalogError(r.file, r.line, f"unsafe variables {', '.join(sorted(missing))} in head")
        return Plan(steps, delta)

    def _plan_rest(self, r, body, remaining, bound, mode_for, global_vars, agg_local=False):
        steps = []
        remaining = list(remaining)
        while remaining:
            pick = None
            for i in remaining:  # cheap filters first
                l = body[i]
                if isinstance(l, Cmp):
                    lg, rg = _ground(l.l, bound), _ground(l.r, bound)
                    if lg and rg:
                        pick = ("cmp", i, l)
                        break
                    if l.op == "=":
                        if lg and S.is_pattern(l.r) and not _has_unbound_arith(l.r, bound):
                            pick = ("unify", i, (l.r, l.l))
                            break
                        if rg and S.is_pattern(l.l) and not _has_unbound_arith(l.l, bound):
                            pick = ("unify", i, (l.l, l.r))
                            break
                elif isinstance(l, Lit) and l.neg:
                    if l.vars() <= bound and not any(_has_unbound_arith(t, bound) for t in l.atom.args):
                        pick = ("neg", i, Scan(l, bound, None))
                        break
                elif isinstance(l, Agg):
                    gv = (l.elem_vars() & global_vars)
                    if gv <= bound:
                        g = self._agg_guard_mode(l, bound)
                        if g is not None:
                            pick = ("agg", i, (l, tuple(sorted(gv)), g))
                            break
            if pick is None:
                best, best_score = None, None
                for i in remaining:
                    l = body[i]
                    if isinstance(l, Lit) and not l.neg:
                        if any(_has_unbound_arith(t, bound) for t in l.atom.args):
                            continue
                        nb = sum(1 for t in l.atom.args if _ground(t, bound))
                        score = (nb == len(l.atom.args), nb)
                        if best_score is None or score > best_score:
                            best, best_score = i, score
                if best is not None:
                    pick = ("scan", best, Scan(body[best], bound, mode_for(best) if mode_for else None))
            if pick is None:
                unsafe = set()
                for i in remaining:
                    unsafe |= body[i].vars() - bound
                lits = "; ".join(body[i].src() for i in remaining)
                raise DatalogError(r.file, r.line, f"unsafe or unsupported literal(s) {lits}"
                                   + (f" (unbound: {', '.join(sorted(unsafe))})" if unsafe else ""))
            kind, i, payload = pick
            remaining.remove(i)
            steps.append(pick)
            l = body[i]
            if kind in ("scan", "unify"):
                bound |= l.vars()
            elif kind == "agg":
                bound |= l.guard_vars()
        return steps

    @staticmethod
    def _agg_guard_mode(l, bound):
        """Return guard handling: list of (side, op, term, assign) or None if not yet evaluable."""
        out = []
        for side, g in (("l", l.lguard), ("r", l.rguard)):
            if g is None:
                continue
            term, op = (g[0], g[1]) if side == "l" else (g[1], g[0])
            if _ground(term, bound):
                out.append((side, op, term, False))
            elif op == "=" and S.is_pattern(term) and not _has_unbound_arith(term, bound):
                out.append((side, op, term, True))
            else:
                return None
        return tuple(out)

    def _plan_agg(self, cr, agg):
        gv = agg.elem_vars() & cr.global_vars
        plans = []
        for e in agg.elems:
            steps = self._plan_rest(cr.rule, list(e.cond), range(len(e.cond)), set(gv), None,
                                    cr.global_vars | e.vars())
            bound = set(gv)
            for c in e.cond:
                bound |= c.vars() if not (isinstance(c, Lit) and c.neg) else set()
            for t in e.terms:
                if not t.vars() <= bound:
                    raise DatalogError(cr.rule.file, cr.rule.line,
                                       f"unsafe variables in aggregate element {e.src()}")
            plans.append((e, steps))
        agg_plans = getattr(cr, "agg_plans", {})
        agg_plans[id(agg)] = plans
        cr.agg_plans = agg_plans

    # ------------------------------------------------------------ evaluation
    def _lookup_rel(self, pred):
        r = self.cur.get(pred)
        if r is not None:
            return r
        return self.rel.get(pred, _EMPTY)

    def _neg_rel(self, pred):
        if self.neg_src is not None:
            r = self.neg_src.get(pred)
            if r is not None:
                return r
        return self.rel.get(pred, _EMPTY)

    def _run(self, steps, k, b, matched, h, out, body):
        if k == len(steps):
            out(b, matched)
            return
        kind, i, p = steps[k]
        if kind == "scan":
            rel = self._lookup_rel(p.pred) if body is not None else self.rel.get(p.pred, _EMPTY)
            parts = p.keyparts
            if parts is not None:
                key = tuple([b[x] if var else x for var, x in parts])
            else:
                try:
                    key = tuple(evaluate(t, b) for t in p.keyterms)
                except Undefined:
                    return
            mode = p.mode
            if mode == "eq":
                cands = rel.buckets.get(h - 1, ()) if not p.pos else rel.lookup_at(p.pos, key, h - 1)
            else:
                cands = rel.lookup(p.pos, key)
            facts = rel.facts
            fresh, unify = p.fresh, p.unify
            nk = k + 1
            for args in cands:
                if mode == "le":
                    if facts[args] > h - 1:
                        continue
                elif mode == "lt":
                    if facts[args] >= h - 1:
                        continue
                if fresh or unify:
                    nb = dict(b)
                    for pi, n in fresh:
                        nb[n] = args[pi]
                    ok = True
                    for (pi, t) in unify:
                        if not match(t, args[pi], nb):
                            ok = False
                            break
                    if not ok:
                        continue
                else:
                    nb = b
                if matched is not None:
                    matched[i] = (p.pred, args)
                self._run(steps, nk, nb, matched, h, out, body)
            return
        if kind == "neg":
            rel = self._neg_rel(p.pred)
            try:
                key = tuple(evaluate(t, b) for t in p.keyterms)
            except Undefined:
                return
            cands = rel.lookup(p.pos, key)
            if p.rest:
                for args in cands:
                    nb = dict(b)
                    if all(match(t, args[pi], nb) for (pi, t) in p.rest):
                        return
            elif cands:
                return
            self._run(steps, k + 1, b, matched, h, out, body)
            return
        if kind == "cmp":
            try:
                if not compare(p.op, evaluate(p.l, b), evaluate(p.r, b)):
                    return
            except Undefined:
                return
            self._run(steps, k + 1, b, matched, h, out, body)
            return
        if kind == "unify":
            pat, expr = p
            try:
                v = evaluate(expr, b)
            except Undefined:
                return
            nb = dict(b)
            if match(pat, v, nb):
                self._run(steps, k + 1, nb, matched, h, out, body)
            return
        if kind == "agg":
            agg, gv, guards = p
            value = self._aggregate(self._cur_rule, agg, gv, b)[1]
            nb = b
            for side, op, term, assign in guards:
                if assign:
                    nb = dict(nb)
                    if not match(term, value, nb):
                        return
                else:
                    try:
                        tv = evaluate(term, nb)
                    except Undefined:
                        return
                    ok = compare(op, tv, value) if side == "l" else compare(op, value, tv)
                    if not ok:
                        return
            self._run(steps, k + 1, nb, matched, h, out, body)
            return
        raise AssertionError(kind)

    def _aggregate(self, cr, agg, gv, b):
        key = (id(agg), tuple(b[v] for v in gv))
        res = self._agg_cache.get(key)
        if res is not None:
            return res
        tuples = set()
        for e, steps in cr.agg_plans[id(agg)]:
            def collect(bb, _m, e=e):
                try:
                    tuples.add(tuple(evaluate(t, bb) for t in e.terms))
                except Undefined:
                    pass
            self._run(steps, 0, {v: b[v] for v in gv}, None, 0, collect, None)
        f = agg.func
        if f == "count":
            value = len(tuples)
        elif f == "sum":
            value = sum(t[0] for t in tuples if t and type(t[0]) is int)
        elif f == "min":
            ws = [t[0] for t in tuples if t]
            value = min(ws, key=term_key) if ws else SUP
        else:
            ws = [t[0] for t in tuples if t]
            value = max(ws, key=term_key) if ws else INF
        res = (tuples, value)
        self._agg_cache[key] = res
        return res

    def _eval_component(self, ci, neg_src, record):
        """Least fixpoint of component ci, negation against complete lower relations and neg_src."""
        comp = self.comps[ci]
        self.neg_src = neg_src
        cur = {}
        for p in comp:
            cur[p] = Relation()
        for (p, args) in self.input:
            if p in cur and args not in cur[p].facts:
                cur[p].add(args, 0)
        self.cur = cur
        crs = [cr for p in comp for cr in self.heads.get(p, ())]
        prov = {}
        lower_max = -1
        for cr in crs:
            for i in cr.pos_idx:
                bp = cr.rule.body[i].atom.pred
                if bp not in cur:
                    lower_max = max(lower_max, self.rel.get(bp, _EMPTY).max_height())
        h = 1
        new_prev = True
        while new_prev or h - 1 <= lower_max:
            pending = {}
            for cr in crs:
                self._cur_rule = cr
                hp = cr.rule.head.pred
                hrel = cur[hp]
                head_args = cr.rule.head.args

                def out(b, matched, cr=cr, hrel=hrel, hp=hp, head_args=head_args):
                    try:
                        args = tuple(evaluate(t, b) for t in head_args)
                    except Undefined:
                        return
                    if args in hrel.facts or (hp, args) in pending:
                        return
                    pending[(hp, args)] = (cr, b, dict(matched) if matched is not None else None)

                if not cr.pos_idx:
                    if h == 1:
                        self._run(cr.plans[None].steps, 0, {}, {} if record else None, h, out, True)
                    continue
                for d in cr.pos_idx:
                    bp = cr.rule.body[d].atom.pred
                    rel = self._lookup_rel(bp)
                    if not rel.buckets.get(h - 1):
                        continue
                    self._run(cr.plans[d].steps, 0, {}, {} if record else None, h, out, True)
            for (hp, args), pv in pending.items():
                cur[hp].add(args, h)
                if record:
                    prov[(hp, args)] = pv
            new_prev = bool(pending)
            h += 1
        self.cur = {}
        self.neg_src = None
        return cur, prov

    def _evaluate(self):
        for (p, args) in self.input:
            self.input_set.add((p, args))
        for ci, comp in enumerate(self.comps):
            if not any(p in self.heads for p in comp):
                for p in comp:
                    self.rel[p] = Relation()
                for (p, args) in self.input:
                    if p in comp and args not in self.rel[p].facts:
                        self.rel[p].add(args, 0)
                continue
            if ci in self.local_neg:
                # alternating fixpoint (well-founded model); must be total
                under = {p: Relation() for p in comp}
                while True:
                    over, _ = self._eval_component(ci, under, False)
                    under2, _ = self._eval_component(ci, over, False)
                    if all(under2[p].facts.keys() == under[p].facts.keys() for p in comp):
                        break
                    under = under2
                if not all(over[p].facts.keys() == under[p].facts.keys() for p in comp):
                    r, hp, bp, compset, pos_edges = self._neg_cycle
                    raise DatalogError(r.file, r.line, _cycle_message("negation", r, hp, bp, compset, pos_edges)
                                       + " (and the program is not locally stratified: no unique model)")
                cur, prov = self._eval_component(ci, under, True)
                assert all(cur[p].facts.keys() == under[p].facts.keys() for p in comp)
            else:
                cur, prov = self._eval_component(ci, None, True)
            for p, r in cur.items():
                self.rel[p] = r
            self.prov.update(prov)

    # ------------------------------------------------------------- queries
    def atoms(self):
        out = set()
        for p, r in self.rel.items():
            for args in r.facts:
                out.add(atom_str(p, args))
        return out

    def check_model(self, model, shown_only=False):
        theirs = set(str(a) for a in model)
        mine = self.atoms()
        if shown_only and self.prog.shows:
            sig = set(self.prog.shows)
            mine = {a for a in mine if S.parse_atom(a)[0] in sig}
        if theirs != mine:
            extra = sorted(mine - theirs)
            missing = sorted(theirs - mine)
            raise ModelMismatch(
                f"explainer model differs from clingo's: {len(extra)} atoms only in the explainer "
                f"{extra[:10]}, {len(missing)} only in clingo {missing[:10]}")

    def _key(self, atom):
        if isinstance(atom, tuple):
            return atom
        return S.parse_atom(str(atom))

    def has(self, atom):
        p, args = self._key(atom)
        return args in self.rel.get(p, _EMPTY).facts

    def height(self, atom):
        p, args = self._key(atom)
        r = self.rel.get(p)
        if r is None or args not in r.facts:
            raise KeyError(f"{atom} is not in the model")
        return r.facts[args]

    def _node(self, key):
        """One proof step for key, premises given as atom texts."""
        p, args = key
        text = atom_str(p, args)
        r = self.rel.get(p)
        if r is None or args not in r.facts:
            raise KeyError(f"{text} is not in the model")
        if r.facts[args] == 0 and key in self.input_set:
            return {"fact": text, "input": True, "source": self.sources.get(text)}, []
        cr, b, matched = self.prov[key]
        rule = cr.rule
        premises, negated, aggs = [], [], []
        for i, l in enumerate(rule.body):
            if isinstance(l, Lit) and not l.neg:
                premises.append(matched[i])
            elif isinstance(l, Lit):
                negated.append(l.atom.ground_src(b))
            elif isinstance(l, Agg):
                gv = tuple(sorted(l.elem_vars() & cr.global_vars))
                tuples, value = self._aggregate(cr, l, gv, b)
                aggs.append({
                    "index": i,
                    "literal": l.src(),
                    "elements": sorted(("(" + ",".join(term_str(x) for x in t) + ")" for t in tuples)),
                    "value": term_str(value),
                })
        subst = {v: term_str(b[v]) for v in sorted(cr.global_vars) if v in b}
        node = {
            "fact": text,
            "height": r.facts[args],
            "rule": {"file": rule.file, "line": rule.line, "text": rule.text},
            "substitution": subst,
            "premises": [atom_str(*pk) for pk in premises],
            "negated": negated,
            "aggregates": aggs,
        }
        return node, premises

    def explain(self, atom):
        """Nested proof tree of minimal height for ``atom``."""
        memo = {}

        def build(key):
            if key in memo:
                return memo[key]
            node, prem = self._node(key)
            if not node.get("input"):
                node["premises"] = [build(pk) for pk in prem]
            memo[key] = node
            return node

        return build(self._key(atom))

    def explain_dag(self, atoms):
        """Proofs of several atoms with shared sub-proofs stored once.

        Returns ``{"nodes": {fact: node}, "roots": [fact, ...]}`` where each node's
        ``premises`` lists fact texts (keys of ``nodes``)."""
        nodes = {}
        roots = []
        stack = []
        for a in atoms:
            key = self._key(a)
            roots.append(atom_str(*key))
            stack.append(key)
        while stack:
            key = stack.pop()
            text = atom_str(*key)
            if text in nodes:
                continue
            node, prem = self._node(key)
            nodes[text] = node
            stack.extend(pk for pk in prem if atom_str(*pk) not in nodes)
        return {"nodes": nodes, "roots": roots}


def explain(rule_files, facts_text, atom, sources=None, model=None):
    return Explainer(rule_files, facts_text, sources, model).explain(atom)
