"""The table form of a long schedule: one loop over rows that name a switch case and its operands.

codegen/lower.py's context, rendered step by step, is rewritten here when the schedule is longer than
TABLE_ABOVE closures (emit.py calls tabulate after lower).
"""
import re

from kinlog.codegen.c_text import code as c_code, code_tree, identifier
from kinlog.codegen.lower import IDENTIFIER, unused_inputs

# A schedule longer than TABLE_ABOVE closures is emitted as a table that one loop runs: each row is a
# closure of the IR, in schedule order, naming the case of a switch that computes it and its operands'
# offsets. Closures of the same operator and joint variant differ only in their operands, so the
# switch has one case per distinct statement text (55 for a 1000-joint ABA of 6000 closures) and the
# compiler's time no longer grows with the model. Measured on a 1000-joint ABA: compile_solver 39 s
# wall as straight-line functions of 128 closures compiled in parallel, 1.8-2.0 s as a table (with
# gcc's strlen pass off, codegen/build.py); 0.7 % more instructions per call (callgrind), wall time
# within this machine's noise (the straight-line code, 1.5 MB, does not fit the caches either). Below the limit (every bench case: Talos's RNEA and ABA
# have ~270 closures) a solver stays one straight-line function.
TABLE_ABOVE = 512
ENUM_CHUNK = 1000       # enumerators per enum: C99 guarantees 1023 in one enumeration

# In a rendered step: a comment, an identifier (with the `->` or `.` before a member, and an integer
# index after it), or a number
_OPERAND = re.compile(r"/\*.*?\*/|cache->(?P<member>[A-Za-z_]\w*)"
                      r"|\bout->(?P<outm>[A-Za-z_]\w*)(?:\[(?P<outi>\d+)\])?"
                      r"|(?P<field>->|\.)?(?P<name>[A-Za-z_]\w*)(?:\[(?P<index>\d+)\])?"
                      r"|(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?", re.S)
_FLOAT = re.compile(r"(?:\d+\.\d*|\.\d+|\d+[eE])")
_LOOP_NAMES = {"w_", "k_", "a_", "r_", "c_", "cache_", "o_"}      # the table loop's own variables (table.c.j2)


def _operands(text, variables, constants, arrays, outputs=None):
    """(the statement text with its operands as slots a_[0], a_[1], ..., the operands): a workspace
    variable becomes (w_ + a_[i]), a constant (k_ + a_[i]), a member of a split solver's cache
    (cache_ + a_[i]), an element of the output struct o_[a_[i]] (outputs: {member: its offset}: the
    struct is doubles only, so its members are one array; one case serves every frame's Jacobian), a
    floating literal k_[a_[i]] (its value pooled in k_), the integer index of an input array or cos/sin
    array a_[i]. Comments go (the table's rows name their closures)."""
    slots = []

    def slot(m):
        if m.group("member") is not None:
            slots.append(("cache", m.group("member")))
            return f"(cache_ + a_[{len(slots) - 1}])"
        if m.group("outm") is not None:
            if outputs is None or m.group("outm") not in outputs:
                return m.group(0)
            at = outputs[m.group("outm")] + int(m.group("outi") or 0)
            slots.append(("index", str(at)))
            return f"o_[a_[{len(slots) - 1}]]" if m.group("outi") is not None else f"(o_ + a_[{len(slots) - 1}])"
        name = m.group("name")
        if name is None:
            t = m.group(0)
            if t.startswith("/*"):
                return ""
            if _FLOAT.match(t):
                slots.append(("literal", t))
                return f"k_[a_[{len(slots) - 1}]]"
            return t
        field, index = m.group("field"), m.group("index")
        rest = "" if index is None else f"[{index}]"
        if field is None and name in variables:
            slots.append(("w", name))
            return f"(w_ + a_[{len(slots) - 1}]){rest}"
        if field is None and name in constants:
            slots.append(("k", name))
            return f"(k_ + a_[{len(slots) - 1}]){rest}"
        if index is not None and (field is not None or name in arrays):
            slots.append(("index", index))
            return f"{field or ''}{name}[a_[{len(slots) - 1}]]"
        return m.group(0)

    return _OPERAND.sub(slot, text), slots


def tabulate(ctx, code):
    """ctx["table"]: for a long schedule, the tables its functions' loops run; None otherwise (for a
    split schedule, rules/stages.lp, both functions are tabulated when the two are long together).
    code(step): the C text of the step's statements (codegen/emit.py renders them; a lowered step also
    carries arguments its macro does not print, so what a closure reads is taken from its text).

    - k_: the constants and the literals the statements print, static, shared by the functions.
    - per function, w_: its variables at fixed offsets, on its stack (a split solver's
      cache members are at their offsets in the cache, all doubles); cases: one per distinct statement
      text with its operands as slots, in order of first use; rows: one per closure, in schedule
      order, its case then its operands' offsets or indices. An enum names every offset."""
    split = ctx.get("split")
    if len(ctx["steps"]) <= TABLE_ABOVE:
        ctx["table"] = None
        if split:
            split["update_fn"]["table"] = split["solve_fn"]["table"] = None
        return ctx
    constants = {c["name"]: c for c in ctx["constants"]}
    cache = {c["name"]: c for c in split["cache"]} if split else {}
    if split:
        fns = [dict(split["update_fn"], fn=identifier(f"{ctx['fn']}_update"),
                    params=[i["name"] for i in split["update_inputs"]] + ["cache"],
                    cache_decl=c_code("double *const cache_ = (double *)(void *)cache;")),
               dict(split["solve_fn"], fn=ctx["fn"], params=["cache"] + [i["name"] for i in ctx["inputs"]] + ["out"],
                    cache_decl=c_code("const double *const cache_ = (const double *)(const void *)cache;"))]
    else:
        fns = [{"fn": ctx["fn"], "steps": ctx["steps"], "locals": ctx["locals"], "trig_n": ctx["trig_n"],
                "params": [i["name"] for i in ctx["inputs"]] + ["out"], "cache_decl": None}]
    literals, used_k = {}, {}
    outputs = {o["name"]: o["offset"] for o in ctx["outputs"]}
    tables = [_table(f, code, constants, cache, literals, used_k, outputs) for f in fns]
    # a variable two functions use sits at the same offset in both (its enum is one): those first
    count, size = {}, {}
    for t in tables:
        for name, v in t["w_used"].items():
            count[name], size[name] = count.get(name, 0) + 1, v["size"]
    shared, off = [], 0
    for name in sorted(n for n, c in count.items() if c > 1):
        shared.append({"name": identifier(name), "offset": off, "size": size[name]})
        off += size[name]
    for t in tables:
        own, end = [], off
        for name in sorted(n for n in t["w_used"] if count[n] == 1):
            own.append({"name": identifier(name), "offset": end, "size": size[name]})
            end += size[name]
        t.update(w_size=max(end, 1), w_enums=_chunks(own), stack_kib=-(-8 * (max(end, 1) + 2 * t["trig_n"]) // 1024))
    names = set(constants) | {v["name"] for v in ctx["locals"]} | set(cache) | {i["name"] for i in ctx["inputs"]}
    assert not names & set(literals.values()), "a literal's name is taken"
    k, koff = [], 0
    for c in sorted(used_k.values(), key=lambda c: c["name"]):
        k.append({"name": c["name"], "offset": koff, "size": c["size"], "init": c["init"], "doc": c["quantity"]})
        koff += c["size"]
    for text, name in literals.items():
        k.append({"name": identifier(name), "offset": koff, "size": 1, "init": c_code(text), "doc": c_code("literal")})
        koff += 1
    if not k:                           # C has no empty array
        k.append({"name": identifier("K_none_"), "offset": 0, "size": 1, "init": c_code("0.0"),
                  "doc": c_code("no constants")})
        koff = 1
    cache_enums = _chunks([{"name": c["name"], "offset": c["offset"], "size": c["size"]} for c in cache.values()
                           if any(c["name"] in t["cache_used"] for t in tables)])
    ctx["table"] = {"k": k, "k_size": koff, "k_enums": _chunks(k), "cache_enums": cache_enums,
                    "shared_enums": _chunks(shared), "functions": tables,
                    "stack_kib": max(t["stack_kib"] for t in tables)}
    if split:
        split["update_fn"]["table"], split["solve_fn"]["table"] = tables
    ctx["constants"] = []               # in k_
    return ctx


def _chunks(items):
    return [items[j:j + ENUM_CHUNK] for j in range(0, len(items), ENUM_CHUNK)]


def _table(f, code, constants, cache, literals, used_k, outputs):
    """One function's table (see tabulate); literals and used_k collect what k_ must hold."""
    variables = {v["name"]: v for v in f["locals"]}
    arrays = set(f["params"]) | ({"cq_", "sq_"} if f["trig_n"] else set())
    cases, rows, used_w, used_cache, cells = {}, [], {}, set(), 0
    for index, step in enumerate(f["steps"]):
        source = code(step)
        assert not _LOOP_NAMES & set(IDENTIFIER.findall(source)), f"{step['name']} names the table loop's own variables"
        text, slots = _operands(source, variables, constants, arrays, outputs if "out" in f["params"] else None)
        case = cases.setdefault(text, {"id": len(cases), "code": text, "slots": len(slots), "count": 0,
                                       "operator": step["operator"]})
        case["count"] += 1
        cells += 1 + len(slots)
        for kind, name in slots:
            if kind == "w":
                used_w[name] = variables[name]
            elif kind == "k":
                used_k[name] = constants[name]
            elif kind == "cache":
                assert name in cache, f"{step['name']}: cache member {name} unknown"
                used_cache.add(name)
            elif kind == "literal":
                literals.setdefault(name, f"K_literal{len(literals)}")
        rows.append({"index": index, "name": step["name"],
                     "cells": c_code(", ".join([str(case["id"])] + [literals[n] if kind == "literal" else n
                                                                  for kind, n in slots]))})
    used = set(IDENTIFIER.findall("".join(cases)))
    out_decl = "double *const o_ = (double *)(void *)out;" if "o_" in used else None
    unused = unused_inputs(f["params"], used | ({"out"} if out_decl else set()), f["trig_n"]) \
        + [v for v in ("k_", "cache_") if v not in used and (v == "k_" or f["cache_decl"])]
    return {"fn": f["fn"], "rows_name": identifier(f"{f['fn']}_rows"), "rows": rows, "cells": cells,
            "cases": [dict(c, code=c_code(_indent(c["code"], 8))) for c in cases.values()],
            "w_used": used_w, "cache_used": used_cache, "trig_n": f["trig_n"], "unused": code_tree(unused),
            "cache_decl": f["cache_decl"], "out_decl": c_code(out_decl) if out_decl else None,
            "trig_calls": [c_code(f"dyn2b_sincos_n({f['trig_n']}, q, sq_, cq_)")] if f["trig_n"] else []}


def _indent(text, n):
    return "".join((" " * n + line if line.strip() else line) for line in text.splitlines(True))
