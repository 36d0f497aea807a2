"""The checks of a bundle: rule text, proof steps, and the IR's elements against their proofs."""

import hashlib
import json
import os

from .constants import Refolder
from .errors import Reject, Undef
from .parse import parse_ground_atom, parse_rules
from .terms import ev, ground_pattern, holds, order_key, show, show_atom, show_pattern, unify
from .relations import Evaluator, global_vars
from .strata import Model, body_preds


class Checker:
    def __init__(self, bundle, rules_dir=None):
        self.bundle = bundle
        self.rules_dir = rules_dir
        self.failures = []
        self.notes = []
        self._atoms, self._terms = {}, {}     # text -> parsed: a proof names most atoms many times

    def atom_of(self, text):
        """parse_ground_atom(text), parsed once per text (a pure function of it; a Reject is not kept)."""
        hit = self._atoms.get(text)
        if hit is None:
            hit = self._atoms[text] = parse_ground_atom(text)
        return hit

    def term_of(self, text):
        hit = self._terms.get(text)
        if hit is None:
            hit = self._terms[text] = parse_term(text)
        return hit

    def of(self, pred, first):
        """The re-derived rows of pred whose first argument is `first` (an index built once per relation:
        the checks ask it per closure, and a scan per closure is quadratic in the schedule)."""
        return self.model.store.find(pred, (0,), (first,))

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
        self.numbers = None
        if "numbers" in m:              # the model's numbers: the constants are re-folded from them
            text = self.read(m["numbers"]["file"])
            if hashlib.sha256(text.encode("utf-8")).hexdigest() != m["numbers"]["sha256"]:
                self.fail("numbers file: sha256 does not match the manifest")
            self.numbers = json.loads(text)

    # relations the checker needs complete
    def wanted(self):
        w = set()
        for r in self.rules:
            for bp, k in body_preds(r):
                if k != "pos":
                    w.add(bp)
        for p in (("reads", 2), ("writes", 2), ("shown", 1), ("input", 1), ("constant", 2),
                  ("needed_closure", 1), ("parameter", 1), ("ext_constant", 3), ("call", 4), ("kernel", 3),
                  ("trig", 1), ("idx_q", 2), ("idx_v", 2), ("nv", 1), ("variant", 3), ("jsign", 2),
                  ("template_axis", 2), ("tree_stmt", 3), ("tree_term", 4), ("static_offset", 4),
                  ("segment_inertia", 7), ("mimic_leader", 2), ("dof_parent", 2), ("grasp_row", 3),
                  ("kkt_row", 3), ("grasp_slot", 3)):
            if any((r["head"][0], len(r["head"][1])) == p for r in self.rules):
                w.add(p)
        return w

    def run(self):
        self.load()
        facts = [((n, len(a)), a) for n, a in self.facts]
        self.model = Model(self.rules, facts, self.wanted())
        self.layout()
        self.check_proofs()
        self.check_ir()
        if isinstance(self.ir, dict):
            self.check_trig()
            self.check_constants()
        return not self.failures

    def layout(self):
        """The joint arrays' layout as this checker's own evaluation of the rules derives it (joint_order.lp:
        idx_q, idx_v per joint, nv): element offsets and q indices in the IR are checked against it."""
        def starts(pred):
            return {r[0][1]: r[1][1] for r in self.model.store.get((pred, 2)) if r[0][0] == "s" and r[1][0] == "n"}
        self.q_start, self.v_start = starts("idx_q"), starts("idx_v")
        self.nv = next((r[0][1] for r in self.model.store.get(("nv", 1)) if r[0][0] == "n"), 0)   # support.lp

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
                parsed[key] = self.atom_of(key)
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
        rules = [r for r in cands if r["text"] == ref.get("text")]
        if not rules:
            if cands:
                raise Reject(f"rule at {ref.get('file')}:{ref.get('line')} is {cands[0]['text']!r}, "
                             f"the proof cites {ref.get('text')!r}")
            raise Reject(f"no rule at {ref.get('file')}:{ref.get('line')}")
        # a rule with a pool or an interval is one rule per choice: the step is an instance of one of them
        for i, rule in enumerate(rules):
            try:
                return self.check_rule_step(node, atom, rule)
            except Reject:
                if i == len(rules) - 1:
                    raise

    def check_rule_step(self, node, atom, rule):
        nodes = self.proofs.get("nodes", {})
        gv = global_vars(rule)
        sub = node.get("substitution") or {}
        if set(sub) != gv:
            raise Reject(f"substitution binds {sorted(sub)}, the rule's variables are {sorted(gv)}")
        s = {}
        for v, txt in sub.items():
            s[v] = self.term_of(txt)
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
                pa = self.atom_of(p)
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
            a = self.atom_of(text)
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
        want = _joint_offset(self.v_start, self.nv, idx) if idx is not None else None
        if want is None or want != offset:
            self.fail(f"{where}: argument {rname} is at offset {offset} in the IR, but {show(var)} is at "
                      f"{want if want is not None else 'no joint-space position'}")

    def check_calls(self, where, c, C, atoms, vterm):
        """The closure's calls (rules/calls.lp): each IR call is a verified call(C, K, Kernel, Args) atom
        whose arguments are the IR's (with the unit axis of a verified call_axis atom at its place), of a
        catalogued kernel of that many parameters (kernel/3), its
        results verified ret(C, K, Out, Sign) atoms; and the closure has every call the rules derive."""
        calls = c.get("calls")
        if calls is None and not any(a[0] in ("call", "ret") for _t, a in atoms):
            if self.of(("call", 4), C):
                self.fail(f"{where}: the rules derive calls for this closure, the IR lists none")
            return
        calls = calls if isinstance(calls, list) else []
        q_start = self.q_start
        seen_calls, seen_rets = set(), set()
        # call_axis(C, K, I, V): call K takes the unit axis V as its parameter I, besides the call's Args
        axes = {a[1][1][1]: (a[1][2][1], a[1][3]) for _t, a in atoms if a[0] == "call_axis" and len(a[1]) == 4
                and a[1][0] == C and a[1][1][0] == "n" and a[1][2][0] == "n"}
        for t, a in atoms:
            if a[0] == "call" and len(a[1]) == 4:
                Cc, K, kernel, targs = a[1]
                k = K[1] if K[0] == "n" else None
                if Cc != C or not isinstance(k, int) or not 1 <= k <= len(calls) or not isinstance(calls[k - 1], dict):
                    self.fail(f"{where}: {t} names no call of this closure")
                    continue
                ic = calls[k - 1]
                if show(kernel) != ic.get("kernel"):
                    self.fail(f"{where}: call {k} is {ic.get('kernel')} in the IR but {show(kernel)} in {t}")
                items = targs[2] if targs[0] == "f" and targs[1] == "" else None
                if items is not None and k in axes:
                    i, v = axes[k]
                    items = (*items[:i], ("f", "v", (v,)), *items[i:])
                iargs = ic.get("args") if isinstance(ic.get("args"), list) else None
                if items is None or iargs is None or len(items) != len(iargs) or \
                        not all(self.call_arg(x, y, vterm, q_start) for x, y in zip(iargs, items)):
                    self.fail(f"{where}: call {k}'s arguments {iargs} differ from {t}")
                arity = [row[2] for row in self.of(("kernel", 3), kernel)]
                if items is not None and arity != [("n", len(items))]:
                    self.fail(f"{where}: {t}: {show(kernel)} is not a catalogued kernel of {len(items)} parameters "
                              f"(kernel/3: {[show(x) for x in arity]})")
                seen_calls.add(k)
            elif a[0] == "ret" and len(a[1]) == 4:
                Cc, K, out, sign = a[1]
                k = K[1] if K[0] == "n" else None
                rets = calls[k - 1].get("ret") if isinstance(k, int) and 1 <= k <= len(calls) \
                    and isinstance(calls[k - 1], dict) else None
                match = [i for i, r in enumerate(rets or []) if isinstance(r, dict) and r.get("sign") == sign[1]
                         and sign[0] == "n" and self.call_arg(r.get("out"), out, vterm, q_start)]
                if Cc != C or not match:
                    self.fail(f"{where}: {t} names no result of this closure's calls")
                else:
                    seen_rets.add((k, match[0]))
        for k, ic in enumerate(calls, 1):
            if k not in seen_calls:
                self.fail(f"{where}: call {k} ({ic.get('kernel') if isinstance(ic, dict) else ic}) is not backed "
                          "by a verified call atom")
            for i, _r in enumerate((ic.get("ret") or []) if isinstance(ic, dict) else []):
                if (k, i) not in seen_rets:
                    self.fail(f"{where}: result {i} of call {k} is not backed by a verified ret atom")
        derived = {row[1] for row in self.of(("call", 4), C)}
        if derived != {("n", k) for k in range(1, len(calls) + 1)}:
            self.fail(f"{where}: the IR lists {len(calls)} calls, the rules derive steps "
                      f"{sorted(show(x) for x in derived)}")

    def call_arg(self, x, g, vterm, q_start):
        """IR call argument x ({"v": ...}, {"e": ...}, ...; lower.py prints them) is the argument term g."""
        if not isinstance(x, dict) or len(x) != 1 or g[0] != "f":
            return False
        (kind, val), = x.items()
        if g[1] != kind or (kind != "tmp" and not g[2]):
            return False
        sub = g[2]
        if kind == "v":
            return len(sub) == 1 and vterm.get(val) == show(sub[0])
        if kind == "e":
            if len(sub) != 2 or not isinstance(val, dict) or vterm.get(val.get("var")) != show(sub[0]):
                return False
            idx = val.get("index")
            if not (sub[1] == ("n", idx) if isinstance(idx, int) else show(sub[1]) == idx):
                return False
            return "offset" not in val or _joint_offset(self.v_start, self.nv, sub[1]) == val["offset"]
        if kind in ("neg", "addr", "ptr"):
            return len(sub) == 1 and self.call_arg(val, sub[0], vterm, q_start)
        if kind in ("cq", "sq"):
            return len(sub) == 1 and sub[0][0] == "s" and q_start.get(sub[0][1]) == val
        if kind == "n":
            return len(sub) == 1 and sub[0] == ("n", val)
        if kind == "tmp":
            return len(sub) == 1 and show(sub[0]) == val
        if kind == "mul":
            return len(sub) == 2 and isinstance(val, list) and len(val) == 2 and \
                all(self.call_arg(a, b, vterm, q_start) for a, b in zip(val, sub))
        return False

    def check_template(self, where, c, C, atoms, has_templates, vterm):
        """The macro that prints a closure (the statement block of its calls, or the macro of a closure
        without calls) is its one verified template(C, M) atom (rules/templates.lp), as the IR says; the sign
        it prints is its one verified jsign(C, S) atom, and a general axis it passes its template_axis(C, V)."""
        tm = [a for _t, a in atoms if a[0] == "template" and len(a[1]) == 2]
        if any(a[1][0] != C for a in tm):
            self.fail(f"{where}: a template atom is about another closure than {show(C)}")
        elif "template" in c or has_templates:
            if len(tm) != 1:
                self.fail(f"{where}: derived_from must name exactly one verified template(C, Macro) atom")
            elif not tmatch_symbol(tm[0][1][1], c.get("template")):
                self.fail(f"{where}: template {c.get('template')!r} but the proof says {show(tm[0][1][1])}")
        if "template" in c and not c.get("calls"):
            self.check_variants(where, c, C, atoms)
        for rel, field, same in (("jsign", "sign", tmatch),
                                 ("template_axis", "axis", lambda x, y: show(x) == vterm.get(y, y))):
            proven = [a[1][1] for _t, a in atoms if a[0] == rel and len(a[1]) == 2 and a[1][0] == C]
            if field in c and (len(proven) != 1 or not same(proven[0], c[field])):
                self.fail(f"{where}: {field} {c[field]!r} is not backed by exactly one verified {rel}(C, _) atom "
                          f"({', '.join(show(x) for x in proven) or 'none'})")
            elif field not in c and self.of((rel, 2), C):
                self.fail(f"{where}: the rules derive {rel} for {show(C)}, the IR has no {field}")

    def check_tree_statements(self, where, c, C, atoms):
        """A closure's statements unrolled over the DoF tree (rules/impulse_tree.lp): each IR statement is a
        verified tree_stmt(C, Key, S) atom, each term of its sum a verified tree_term(C, Key, P, T) atom, in
        the order of Key and P, and the IR has every statement and term the rules derive for C."""
        listed = c.get("stmts")
        stmts, terms = {}, {}
        for t, a in atoms:
            if a[0] in ("tree_stmt", "tree_term") and a[1] and a[1][0] != C:
                self.fail(f"{where}: {t} is about another closure than {show(C)}")
            elif a[0] == "tree_stmt" and len(a[1]) == 3:
                stmts[json_key(a[1][1])] = as_json(a[1][2])
            elif a[0] == "tree_term" and len(a[1]) == 4:
                terms[json_key(a[1][1]), json_key(a[1][2])] = as_json(a[1][3])
        n_stmts, n_terms = len(self.of(("tree_stmt", 3), C)), len(self.of(("tree_term", 4), C))
        if listed is None:
            if n_stmts:
                self.fail(f"{where}: the rules derive {n_stmts} tree statements for this closure, the IR lists none")
            return
        listed = listed if isinstance(listed, list) else []
        keys, n_listed_terms = [], 0
        for i, st in enumerate(listed):
            st = st if isinstance(st, dict) else {}
            key = json_key(st.get("key"))
            keys.append(key)
            if key not in stmts or stmts[key] != st.get("stmt"):
                self.fail(f"{where}: statement {i} {st.get('stmt')!r} (key {st.get('key')}) is not a verified "
                          "tree_stmt atom")
            pos = [json_key(p) for p, _t in (x for x in st.get("terms") or [] if isinstance(x, list) and len(x) == 2)]
            for p, term in (x for x in st.get("terms") or [] if isinstance(x, list) and len(x) == 2):
                n_listed_terms += 1
                if terms.get((key, json_key(p))) != term:
                    self.fail(f"{where}: statement {i}'s term {term!r} at {p} is not a verified tree_term atom")
            if not all(isinstance(p, int) for p in pos) or pos != sorted(pos):
                self.fail(f"{where}: statement {i}'s terms are not in the order of their positions")
        if not all(isinstance(k, tuple) and all(isinstance(x, int) for x in k) for k in keys) or keys != sorted(keys):
            self.fail(f"{where}: the statements are not in the order of their keys")
        if len(listed) != n_stmts or n_listed_terms != n_terms:
            self.fail(f"{where}: the IR lists {len(listed)} statements and {n_listed_terms} terms, the rules "
                      f"derive {n_stmts} and {n_terms}")

    def check_variants(self, where, c, C, atoms):
        """A templated closure's variants (what its macro prints from: kind, axis, sign, sizes, ...) are
        its verified variant(C, Key, Value) atoms, one per key, and every variant the rules derive for C."""
        proven = {}
        for _t, a in atoms:
            if a[0] == "variant" and len(a[1]) == 3:
                if a[1][0] != C:
                    self.fail(f"{where}: {show_atom(*a)} is about another closure than {show(C)}")
                else:
                    proven.setdefault(show(a[1][1]), []).append(a[1][2])
        ir_var = c.get("variant") if isinstance(c.get("variant"), dict) else {}
        for k, v in sorted(ir_var.items()):
            xs = proven.get(k, [])
            if len(xs) != 1 or not variant_match(xs[0], v):
                self.fail(f"{where}: variant {k}={v!r} is not backed by exactly one verified variant atom "
                          f"({', '.join(show(x) for x in xs) or 'none'})")
        derived = {show(row[1]) for row in self.of(("variant", 3), C)}
        for k in sorted(derived - set(ir_var)):
            self.fail(f"{where}: the rules derive variant {k} for {show(C)}, the IR has none")

    def check_constants(self):
        """Each constant's values (what the C prints as its literals) are the model's numbers folded by its
        verified constant(V, K) atom's rule, re-computed here (constants.py) to 1e-12 of the largest value;
        constants of rules this checker does not re-fold are counted in self.unfolded."""
        self.refolded, self.unfolded = 0, 0
        if self.numbers is None:
            return
        refold = Refolder(self.model.store, self.numbers)
        for name, v in sorted((self.ir.get("variables") or {}).items()):
            if not isinstance(v, dict) or v.get("role") not in ("constant", "parameter"):
                continue
            try:
                a = self.atom_of(v.get("derived_from"))
                if v["role"] == "parameter":     # a runtime parameter: its default is its constant's value
                    a = ("constant", self.of(("constant", 2), self.term_of(v.get("term")))[-1])
            except (Reject, IndexError, TypeError):
                continue                    # check_ir names it
            if a[0] != "constant" or len(a[1]) != 2:
                continue
            try:
                want = refold.fold(a[1][0], a[1][1], v.get("size"))
            except (KeyError, ValueError, TypeError, ZeroDivisionError) as e:
                self.fail(f"IR variables.{name}: its constant cannot be re-folded from the model's numbers ({e})")
                continue
            if want is None:
                self.unfolded += 1
                continue
            self.refolded += 1
            got = v.get("init")
            if not isinstance(got, list) or len(got) != len(want) or \
                    not all(isinstance(x, (int, float)) for x in got):
                self.fail(f"IR variables.{name}: init {got!r} is not the {len(want)} numbers its constant folds to")
                continue
            tol = 1e-12 * max([1.0] + [abs(x) for x in want])
            bad = [i for i, (x, y) in enumerate(zip(got, want)) if not abs(x - y) <= tol]
            if bad:
                i = bad[0]
                self.fail(f"IR variables.{name}: init[{i}] = {got[i]!r}, but the model's numbers fold by "
                          f"{show(a[1][1])} to {want[i]!r}")

    def check_trig(self):
        """The IR's up-front cos/sin (trig): each a verified trig(J) atom at J's first entry of q, and every
        derived trig(J) of a joint of the IR is there."""
        listed = self.ir.get("trig") or []
        q_start = self.q_start
        have = set()
        for i, t in enumerate(listed):
            where = f"IR trig[{i}]"
            a = self.proved(t.get("derived_from") if isinstance(t, dict) else None, where)
            if a is None:
                continue
            if a[0] != "trig" or len(a[1]) != 1 or a[1][0][0] != "s":
                self.fail(f"{where}: derived_from must name a trig(J) atom")
            elif q_start.get(a[1][0][1]) != t.get("q_index"):
                self.fail(f"{where}: q index {t.get('q_index')}, but {a[1][0][1]} starts at q[{q_start.get(a[1][0][1])}]")
            else:
                have.add(a[1][0][1])
        for row in self.model.store.get(("trig", 1)):
            if row[0][0] == "s" and row[0][1] in q_start and row[0][1] not in have:
                self.fail(f"IR trig: the rules derive trig({show(row[0])}), the IR does not list it")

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
        for i, j in enumerate(ir.get("joints") or []):      # the slices the C indexes q, qd, qdd, tau by
            if not isinstance(j, dict):
                continue
            for key, start in (("idx_q", self.q_start), ("idx_v", self.v_start)):
                if key in j and start.get(j.get("iri")) != j[key]:
                    self.fail(f"IR joints[{i}] ({j.get('iri')}): {key} {j[key]}, but the rules derive "
                              f"{start.get(j.get('iri'), 'none')}")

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
        has_templates = any((x["head"][0], len(x["head"][1])) == ("template", 2) for x in self.rules)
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
            self.check_calls(where, c, C, atoms, vterm)
            self.check_template(where, c, C, atoms, has_templates, vterm)
            self.check_tree_statements(where, c, C, atoms)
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
                    a = self.atom_of(t)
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


def _joint_offset(start, nv, idx):
    """The array position of a joint-space element index: at(J1, J2) is the block at J1's rows and J2's
    columns of an nv x nv matrix, col(J) J's first column in the first row, row_block(J, K, W) as
    ir._element. Rows and columns count velocity DoFs: a joint's block starts at its idx_v (`start`, as the
    checker derives it)."""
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


def tmatch_symbol(g, value):
    """A ground term that is the constant `value` (a macro name)."""
    return isinstance(value, str) and show(g) == value


def as_json(g):
    """A checker term as the IR writes a derived term (codegen/ir.py json_term): an integer as it is, a
    constant by its name, f(a, ...) as {"f": [a, ...]}, a tuple as a list, a string as {"str": text}."""
    if g[0] == "n":
        return g[1]
    if g[0] == "s":
        return {"str": g[1]}
    if g[0] == "f":
        name, args = g[1], g[2]
        if not args:
            return name if name else []
        items = [as_json(a) for a in args]
        return {name: items} if name else items
    return show(g)


def json_key(x):
    """A JSON value (or a checker term through as_json) as a comparable, hashable key: a tuple of ints
    compares as the IR's order of keys (integer tuples, lexicographically)."""
    if isinstance(x, tuple) and x and isinstance(x[0], str):
        x = as_json(x)
    if isinstance(x, list):
        return tuple(json_key(y) for y in x)
    if isinstance(x, dict):
        return tuple(sorted((k, json_key(v)) for k, v in x.items()))
    return x


def tmatch(g, value):
    """A ground term that is the IR's value: a number, or a constant or string by its text."""
    if isinstance(value, bool):
        return False
    if isinstance(value, int):
        return g == ("n", value)
    if isinstance(value, str):
        return show(g) == value or (g[0] == "s" and g[1] == value)
    return False


def variant_match(g, value):
    """A variant's value in the IR (ir.py build_ir) as the ground term it was read from: a number, a
    constant or string (a joint's IRI), principal(Axis, Sign) as {"axis", "sign"}, dir(D) as
    {"axis": "general", ...} (its direction is a folded number, which the checker does not check)."""
    if not isinstance(value, dict):
        return tmatch(g, value)
    if value.get("axis") == "general":
        return show(g).startswith("dir(") and value.get("sign") == 1
    return show(g) == f"principal({value.get('axis')},{value.get('sign')})"
