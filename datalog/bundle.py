"""Proof bundles: everything an independent checker needs to re-verify an IR.

Layout of a bundle directory::

    BUNDLE/manifest.json   {"format": "kinlog-proof-bundle", "version": 1,
                            "rules": [{"file": "traversal.lp", "sha256": ...}, ...],
                            "facts": {"file": "facts.lp", "sha256": ...},
                            "sources": "sources.json", "ir": "ir.json", "proofs": "proofs.json",
                            "targets": [atom, ...]}
    BUNDLE/rules/<file>    the rule text exactly as evaluated
    BUNDLE/facts.lp        the input facts
    BUNDLE/sources.json    {input atom text: {"file","graph","id","property"}}
    BUNDLE/ir.json         the IR
    BUNDLE/proofs.json     {"nodes": {fact: node}, "roots": [fact, ...]}

A derived node is ``{"fact", "height", "rule": {"file","line","text"}, "substitution",
"premises": [fact, ...], "negated": [...], "aggregates": [...]}``; premises name other nodes
(each fact has one node: shared sub-proofs are stored once).  A leaf is
``{"fact", "input": true, "source"}``.
"""

from __future__ import annotations

import hashlib
import json
import os

from .provenance import Explainer, _load_rule_sources

FORMAT = "kinlog-proof-bundle"
VERSION = 1


def sha256(text):
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def ir_targets(ir):
    """Every atom an IR element (a closure, variable, joint, the schedule or an up-front cos/sin) names in
    its ``derived_from``."""
    out = []

    def add(df):
        if isinstance(df, str):
            out.append(df)
        elif isinstance(df, (list, tuple)):
            out.extend(df)

    for section in ("closures", "variables"):
        for _name, el in sorted((ir.get(section) or {}).items()):
            if isinstance(el, dict):
                add(el.get("derived_from"))
    for j in ir.get("joints") or ():
        if isinstance(j, dict):
            add(j.get("derived_from"))
    for df in ir.get("schedule_derived_from", ()) or ():
        add(df)
    for t in ir.get("trig") or ():
        if isinstance(t, dict):
            add(t.get("derived_from"))
    seen = set()
    return [a for a in out if not (a in seen or seen.add(a))]


def write_bundle(path, rule_files, facts_text, sources, ir_json, targets=None, model=None,
                 explainer=None, numbers=None):
    """Write a proof bundle directory at ``path``.

    ``rule_files``: paths (named by basename) or ``(name, text)`` pairs.  ``targets``: atoms to
    prove (default: every ``derived_from`` atom of the IR; IR atoms are always added).
    ``model``: optional clingo model to cross-check.  ``numbers``: the model's numeric records by element
    @id (the translator's tables), from which the checker re-folds the IR's constants.  Returns a summary dict.
    """
    rule_sources = _load_rule_sources(rule_files)
    ex = explainer or Explainer(rule_sources, facts_text, sources, model=model)
    ir = json.loads(ir_json) if isinstance(ir_json, str) else ir_json
    tg = list(targets or [])
    for a in ir_targets(ir or {}):
        if a not in tg:
            tg.append(a)
    dag = ex.explain_dag(tg)
    os.makedirs(os.path.join(path, "rules"), exist_ok=True)
    names = [n for n, _t in rule_sources]
    if len(set(names)) != len(names):
        raise ValueError(f"rule file names are not unique: {names}")
    for name, text in rule_sources:
        with open(os.path.join(path, "rules", name), "w", encoding="utf-8", newline="") as f:
            f.write(text)
    facts_text = facts_text or ""

    def dump(name, obj):
        with open(os.path.join(path, name), "w", encoding="utf-8") as f:
            json.dump(obj, f, indent=1, sort_keys=True, ensure_ascii=False)
            f.write("\n")

    with open(os.path.join(path, "facts.lp"), "w", encoding="utf-8", newline="") as f:
        f.write(facts_text)
    dump("sources.json", dict(sources or {}))
    numbers_text = None
    if numbers is not None:
        numbers_text = json.dumps(numbers, indent=1, sort_keys=True, ensure_ascii=False) + "\n"
        with open(os.path.join(path, "numbers.json"), "w", encoding="utf-8", newline="") as f:
            f.write(numbers_text)
    dump("ir.json", ir)
    # one node per line: compact, yet diff- and grep-friendly
    with open(os.path.join(path, "proofs.json"), "w", encoding="utf-8") as f:
        f.write('{"roots": ' + json.dumps(dag["roots"], ensure_ascii=False) + ',\n "nodes": {\n')
        items = sorted(dag["nodes"].items())
        for k, (fact, node) in enumerate(items):
            f.write(json.dumps(fact, ensure_ascii=False) + ": "
                    + json.dumps(node, sort_keys=True, ensure_ascii=False, separators=(",", ":"))
                    + (",\n" if k + 1 < len(items) else "\n"))
        f.write("}}\n")
    manifest = {
        "format": FORMAT,
        "version": VERSION,
        "rules": [{"file": n, "sha256": sha256(t)} for n, t in rule_sources],
        "facts": {"file": "facts.lp", "sha256": sha256(facts_text)},
        "sources": "sources.json",
        "ir": "ir.json",
        "proofs": "proofs.json",
        "targets": dag["roots"],
        "warnings": list((ir or {}).get("warnings", [])),
        **({"numbers": {"file": "numbers.json", "sha256": sha256(numbers_text)}} if numbers_text is not None else {}),
    }
    dump("manifest.json", manifest)
    return {"path": path, "targets": len(dag["roots"]), "nodes": len(dag["nodes"])}


# ------------------------------------------------------------------ text form
def _leaf_line(node):
    src = node.get("source") or {}
    if not src:
        return f"{node['fact']}   [input]"
    return (f"{node['fact']}   [input {src.get('file')} @{src.get('id')} "
            f"property {src.get('property')}" + (f" graph {src['graph']}" if src.get("graph") else "") + "]")


def explain_text(proof, nodes=None):
    """A readable indented tree.

    ``proof``: a nested tree from :meth:`Explainer.explain`, a DAG ``{"nodes","roots"}`` (all
    roots are printed), or a fact text together with ``nodes``.  Shared sub-proofs of a DAG are
    printed once and referenced afterwards.
    """
    lines = []
    if isinstance(proof, dict) and "nodes" in proof and "roots" in proof:
        nodes = proof["nodes"]
        roots = proof["roots"]
    elif isinstance(proof, str):
        roots = [proof]
    else:
        roots = [proof]
    shown = set()

    def get(p):
        if isinstance(p, dict):
            return p
        return nodes[p]

    def emit(p, depth):
        node = get(p)
        ind = "  " * depth
        fact = node["fact"]
        if node.get("input"):
            lines.append(ind + _leaf_line(node))
            return
        if nodes is not None and fact in shown:
            lines.append(ind + f"{fact}   (proved above)")
            return
        shown.add(fact)
        r = node["rule"]
        h = f" height {node['height']}" if "height" in node else ""
        lines.append(ind + f"{fact}   [{r['file']}:{r['line']}{h}]  {r['text']}")
        sub = node.get("substitution") or {}
        if sub:
            lines.append(ind + "  with " + ", ".join(f"{k}={v}" for k, v in sub.items()))
        for n in node.get("negated") or ():
            lines.append(ind + f"  not {n}   (absent)")
        for a in node.get("aggregates") or ():
            els = a.get("elements") or []
            shown_els = ", ".join(els[:8]) + (f", ... ({len(els)} elements)" if len(els) > 8 else "")
            lines.append(ind + f"  {a['literal']}  value {a['value']} over {{{shown_els}}}")
        for q in node.get("premises") or ():
            emit(q, depth + 1)

    for r in roots:
        emit(r, 0)
    return "\n".join(lines)
