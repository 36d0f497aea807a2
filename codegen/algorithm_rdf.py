"""The synthesized algorithm as an RDF model (JSON-LD), and back.

    doc = ir_to_jsonld(ir)          # JSON-LD document (dict): data, closures, an algo:Schedule
    ir2 = jsonld_to_ir(doc)         # the IR again: emit.render(ir2) == emit.render(ir), byte for byte
    g   = jsonld_to_graph(doc)      # an rdflib Graph (PyLD expansion, offline loader), for SPARQL
    ir3 = graph_to_ir(g)            # the IR of a (possibly manipulated) graph

Vocabulary: comp-rob2b's algorithm metamodel (https://comp-rob2b.github.io/metamodels/algorithm#) for
the schedule -- an `algo:Schedule` whose `algo:trigger-chain` is an RDF list of closures, in the order
they run -- and kinlog's own `kl:` terms (https://w3id.org/kinlog/vocab#) for what upstream lacks:

    kl:Algorithm   kl:function kl:robot kl:query kl:solver kl:root kl:ir-version
                   kl:schedule (-> algo:Schedule) kl:data (-> kl:Data) kl:closure (-> kl:Closure)
                   kl:joint (RDF list of kl:Joint) kl:frame-depth, kl:edge-class (traversal facts)
    kl:Data        kl:name kl:quantity kl:size kl:role (input|output|constant|local) kl:term
                   kl:derived-from kl:joint kl:index kl:initial-value (RDF list of numbers)
                   kl:about (derived, never read back: the model entities the term names)
    kl:Closure     kl:name kl:operator (an IRI in https://w3id.org/kinlog/operators#) kl:term
                   kl:argument (-> kl:Argument: kl:role, kl:data, kl:element) kl:variant
                   (-> kl:Variant: kl:key, kl:int-value | kl:string-value | kl:axis kl:sign kl:direction)
                   kl:reads kl:writes (-> kl:Data) kl:order-sweep kl:order-level kl:order-rank
                   kl:about (derived, never read back)
                   kl:derivation (-> kl:position, kl:text: the derived_from atoms in order)
                   kl:template (the macro that prints a closure: its calls' statement block or its form,
                   rules/templates.lp)

IRIs are derived from the IR's stable names: <https://w3id.org/kinlog/algorithms/FUNCTION/data/NAME>,
.../closure/NAME, .../closure/NAME/arg/ROLE, .../schedule. Numbers keep their exact value (doubles are
written with Python's shortest round-trip repr as xsd:double lexical forms; integers stay integers).
IR keys this module does not know are carried as JSON literals (kl:ir-extra), so the round trip stays
lossless while the IR grows.

The graph is the model: what the IR is rebuilt from. Editing it (a constant's kl:initial-value, the
trigger chain) changes the generated code accordingly; the IR's `schedule` is the trigger chain.
"""
import json
import re
import warnings

from pyld import jsonld
from rdflib import RDF, XSD, Graph, Literal, Namespace
from rdflib.collection import Collection

from kinlog.translator.contexts import OfflineLoader, context_map

ALGO = Namespace("https://comp-rob2b.github.io/metamodels/algorithm#")
KL = Namespace("https://w3id.org/kinlog/vocab#")
OP = Namespace("https://w3id.org/kinlog/operators#")
BASE = "https://w3id.org/kinlog/algorithms/"

CONTEXT = {
    "algo": str(ALGO),
    "kl": str(KL),
    "op": str(OP),
    "xsd": str(XSD),
    "Schedule": "algo:Schedule",
    "trigger-chain": {"@id": "algo:trigger-chain", "@type": "@id", "@container": "@list"},
}

TOP_KEYS = ("kinlog_ir", "robot", "query", "function", "solver", "root", "joints", "variables", "closures",
            "schedule", "traversal")
VAR_KEYS = ("quantity", "size", "role", "term", "derived_from", "joint", "index", "init")
CLOSURE_KEYS = ("operator", "args", "variant", "term", "reads", "writes", "order", "derived_from", "template")
_IRI_IN_TERM = re.compile(r'"((?:[^"\\]|\\.)*)"')


# ---------------------------------------------------------------------------------------- IR -> JSON-LD
def _num(x):
    if isinstance(x, bool):
        raise TypeError("booleans are not numbers here")
    if isinstance(x, int):
        return x
    return {"@value": repr(float(x)), "@type": "xsd:double"}


def _ref(iri):
    return {"@id": iri}


def _extras(d, known):
    return [{"kl:key": k, "kl:json": json.dumps(d[k], sort_keys=True)} for k in sorted(d) if k not in known]


def _variant(iri, key, x):
    node = {"@id": iri, "@type": "kl:Variant", "kl:key": key}
    if isinstance(x, bool) or not isinstance(x, (int, str, dict)):
        node["kl:json"] = json.dumps(x, sort_keys=True)
    elif isinstance(x, int):
        node["kl:int-value"] = x
    elif isinstance(x, str):
        node["kl:string-value"] = x
    elif set(x) in ({"axis", "sign"}, {"axis", "sign", "direction"}) and isinstance(x["sign"], int):
        node["kl:axis"] = x["axis"]
        node["kl:sign"] = x["sign"]
        if "direction" in x:
            node["kl:direction"] = {"@list": [_num(v) for v in x["direction"]]}
    else:
        node["kl:json"] = json.dumps(x, sort_keys=True)
    return node


def ir_to_jsonld(ir):
    """The IR as a JSON-LD document (a dict, ready for json.dumps)."""
    fn = ir["function"]
    base = f"{BASE}{fn}/"
    data_iri = lambda n: f"{base}data/{n}"          # noqa: E731
    closure_iri = lambda n: f"{base}closure/{n}"    # noqa: E731
    graph = []
    algo = {"@id": base.rstrip("/"), "@type": "kl:Algorithm", "kl:ir-version": ir["kinlog_ir"],
            "kl:robot": ir["robot"], "kl:query": ir["query"], "kl:function": fn, "kl:solver": ir["solver"],
            "kl:root": _ref(ir["root"]), "kl:schedule": _ref(base + "schedule"),
            "kl:joint": {"@list": [
                {"@id": f"{base}joint/{j.get('c_name', j['name'])}", "@type": "kl:Joint", "kl:name": j["name"],
                 "kl:iri": _ref(j["iri"]), "kl:index": j["index"],
                 **({"kl:kind": j["kind"]} if j.get("kind") is not None else {}),
                 **({"kl:extra": _extras(j, ("name", "iri", "kind", "index"))}
                    if _extras(j, ("name", "iri", "kind", "index")) else {})}
                for j in ir["joints"]]},
            "kl:data": [_ref(data_iri(n)) for n in sorted(ir["variables"])],
            "kl:closure": [_ref(closure_iri(n)) for n in sorted(ir["closures"])]}
    trav = ir.get("traversal", {})
    algo["kl:frame-depth"] = [{"kl:name": k, "kl:depth": v} for k, v in sorted(trav.get("depth", {}).items())]
    algo["kl:edge-class"] = [{"kl:name": k, "kl:class": v} for k, v in sorted(trav.get("edge_class", {}).items())]
    extra = _extras(ir, TOP_KEYS)
    if set(trav) - {"depth", "edge_class"}:
        extra.append({"kl:key": "traversal.other",
                      "kl:json": json.dumps({k: v for k, v in trav.items() if k not in ("depth", "edge_class")},
                                            sort_keys=True)})
    if "traversal" not in ir:
        extra.append({"kl:key": "traversal.absent", "kl:json": "true"})
    if extra:
        algo["kl:ir-extra"] = extra
    graph.append(algo)
    graph.append({"@id": base + "schedule", "@type": "Schedule",
                  "trigger-chain": [closure_iri(c) for c in ir["schedule"]]})

    for n in sorted(ir["variables"]):
        v = ir["variables"][n]
        node = {"@id": data_iri(n), "@type": "kl:Data", "kl:name": n, "kl:quantity": v["quantity"],
                "kl:size": v["size"], "kl:role": v["role"], "kl:term": v["term"],
                "kl:derived-from": v["derived_from"]}
        if "joint" in v:
            node["kl:joint"] = v["joint"]
        if "index" in v:
            node["kl:index"] = v["index"]
        if "init" in v:
            node["kl:initial-value"] = {"@list": [_num(x) for x in v["init"]]}
        about = sorted(set(_IRI_IN_TERM.findall(v["term"])))
        if about:
            node["kl:about"] = [_ref(a) for a in about if ":" in a]
        if _extras(v, VAR_KEYS):
            node["kl:extra"] = _extras(v, VAR_KEYS)
        graph.append(node)

    for n in sorted(ir["closures"]):
        c = ir["closures"][n]
        ci = closure_iri(n)
        args = []
        for role, a in sorted(c["args"].items()):
            arg = {"@id": f"{ci}/arg/{role}", "@type": "kl:Argument", "kl:role": role}
            if isinstance(a, dict):
                arg["kl:data"] = _ref(data_iri(a["var"]))
                arg["kl:element"] = a["index"]
            else:
                arg["kl:data"] = _ref(data_iri(a))
            args.append(arg)
        node = {"@id": ci, "@type": "kl:Closure", "kl:name": n, "kl:operator": _ref(str(OP[c["operator"]])),
                "kl:term": c["term"], "kl:argument": args,
                "kl:variant": [_variant(f"{ci}/variant/{k}", k, x) for k, x in sorted(c["variant"].items())],
                "kl:reads": [_ref(data_iri(r)) for r in c["reads"]],
                "kl:writes": [_ref(data_iri(w)) for w in c["writes"]],
                "kl:order-sweep": c["order"][0], "kl:order-level": c["order"][1], "kl:order-rank": c["order"][2],
                "kl:derivation": [{"kl:position": i, "kl:text": t} for i, t in enumerate(c["derived_from"])]}
        if "template" in c:
            node["kl:template"] = c["template"]
        about = sorted(a for a in set(_IRI_IN_TERM.findall(c["term"])) if ":" in a)
        if about:
            node["kl:about"] = [_ref(a) for a in about]
        if _extras(c, CLOSURE_KEYS):
            node["kl:extra"] = _extras(c, CLOSURE_KEYS)
        graph.append(node)
    return {"@context": CONTEXT, "@graph": graph}


# ---------------------------------------------------------------------------------------- JSON-LD -> RDF
def jsonld_to_graph(doc, extra_context_map=None):
    """Expand with PyLD (remote contexts resolve offline through the project's context map; never the
    network) and load the expanded document into an rdflib Graph."""
    loader = OfflineLoader(context_map(extra_context_map))
    expanded = jsonld.expand(doc, {"documentLoader": loader})
    g = Graph()
    with warnings.catch_warnings():      # rdflib's JSON-LD parser warns about its own ConjunctiveGraph use
        warnings.simplefilter("ignore", DeprecationWarning)
        g.parse(data=json.dumps(expanded), format="json-ld")
    return g


def graph_to_jsonld(g):
    """A graph (e.g. after a SPARQL UPDATE) as a JSON-LD document that jsonld_to_ir reads."""
    return json.loads(g.serialize(format="json-ld"))


# ---------------------------------------------------------------------------------------- RDF -> IR
class ModelError(ValueError):
    pass


def _py(lit):
    if not isinstance(lit, Literal):
        return str(lit)
    if lit.datatype == XSD.double or lit.datatype == XSD.decimal or lit.datatype == XSD.float:
        return float(str(lit))
    if lit.datatype in (XSD.integer, XSD.int, XSD.long):
        return int(str(lit))
    return str(lit)


def _one(g, s, p, required=True):
    vals = list(g.objects(s, p))
    if len(vals) > 1:
        raise ModelError(f"{s} has {len(vals)} values for {p}")
    if not vals:
        if required:
            raise ModelError(f"{s} has no {p}")
        return None
    return vals[0]


def _val(g, s, p, required=True):
    v = _one(g, s, p, required)
    return None if v is None else _py(v)


def _list(g, head):
    return [_py(x) if isinstance(x, Literal) else x for x in Collection(g, head)]


def _name(g, node):
    n = _one(g, node, KL["name"], required=False)
    return str(n) if n is not None else str(node).rsplit("/", 1)[-1]


def _apply_extras(g, s, d, prop="extra"):
    for e in g.objects(s, KL[prop]):
        d[str(_one(g, e, KL["key"]))] = json.loads(str(_one(g, e, KL["json"])))


def graph_to_ir(g):
    """The IR of an algorithm graph (exactly one kl:Algorithm)."""
    algos = list(g.subjects(RDF.type, KL.Algorithm))
    if len(algos) != 1:
        raise ModelError(f"expected exactly one kl:Algorithm, found {len(algos)}")
    a = algos[0]
    ir = {"kinlog_ir": _val(g, a, KL["ir-version"]), "robot": _val(g, a, KL["robot"]), "query": _val(g, a, KL["query"]),
          "function": _val(g, a, KL["function"]), "solver": _val(g, a, KL["solver"]), "root": str(_one(g, a, KL["root"]))}
    joints = []
    for j in _list(g, _one(g, a, KL["joint"])):
        entry = {"name": _val(g, j, KL["name"]), "iri": str(_one(g, j, KL["iri"])), "kind": _val(g, j, KL["kind"], False),
                 "index": _val(g, j, KL["index"])}
        _apply_extras(g, j, entry)
        joints.append(entry)
    ir["joints"] = joints

    variables = {}
    for d in g.objects(a, KL["data"]):
        n = _name(g, d)
        v = {"quantity": _val(g, d, KL["quantity"]), "size": _val(g, d, KL["size"]), "role": _val(g, d, KL["role"]),
             "term": _val(g, d, KL["term"]), "derived_from": _val(g, d, KL["derived-from"])}
        for key, p in (("joint", KL["joint"]), ("index", KL["index"])):
            x = _val(g, d, p, required=False)
            if x is not None:
                v[key] = x
        init = _one(g, d, KL["initial-value"], required=False)
        if init is not None:
            v["init"] = _list(g, init)
        _apply_extras(g, d, v)
        variables[n] = v
    ir["variables"] = {n: variables[n] for n in sorted(variables, key=lambda n: variables[n]["term"])}

    closures = {}
    for c in g.objects(a, KL["closure"]):
        n = _name(g, c)
        args = {}
        for arg in g.objects(c, KL["argument"]):
            role = _val(g, arg, KL["role"])
            var = _name(g, _one(g, arg, KL["data"]))
            el = _val(g, arg, KL["element"], required=False)
            args[role] = {"var": var, "index": el} if el is not None else var
        variant = {}
        for x in g.objects(c, KL["variant"]):
            key = _val(g, x, KL["key"])
            if _one(g, x, KL["json"], False) is not None:
                variant[key] = json.loads(str(_one(g, x, KL["json"])))
            elif _one(g, x, KL["int-value"], False) is not None:
                variant[key] = _val(g, x, KL["int-value"])
            elif _one(g, x, KL["string-value"], False) is not None:
                variant[key] = _val(g, x, KL["string-value"])
            else:
                axis = {"axis": _val(g, x, KL["axis"])}
                direction = _one(g, x, KL["direction"], False)
                if direction is not None:
                    axis["direction"] = _list(g, direction)
                axis["sign"] = _val(g, x, KL["sign"])
                variant[key] = axis
        derivation = sorted((_val(g, d, KL["position"]), _val(g, d, KL["text"])) for d in g.objects(c, KL["derivation"]))
        entry = {"operator": str(_one(g, c, KL["operator"])).rsplit("#", 1)[-1],
                 "args": {r: args[r] for r in sorted(args)},
                 "variant": {k: variant[k] for k in sorted(variant)},
                 "term": _val(g, c, KL["term"]),
                 "reads": sorted(_name(g, r) for r in g.objects(c, KL["reads"])),
                 "writes": sorted(_name(g, w) for w in g.objects(c, KL["writes"])),
                 "order": [_val(g, c, KL["order-sweep"]), _val(g, c, KL["order-level"]), _val(g, c, KL["order-rank"])],
                 "derived_from": [t for _i, t in derivation]}
        template = _one(g, c, KL["template"], False)
        if template is not None:
            entry["template"] = str(template)
        _apply_extras(g, c, entry)
        closures[n] = entry
    ir["closures"] = {n: closures[n] for n in sorted(closures, key=lambda n: closures[n]["term"])}

    sched = _one(g, a, KL["schedule"])
    chain = _one(g, sched, ALGO["trigger-chain"])
    ir["schedule"] = [_name(g, c) for c in Collection(g, chain)]
    missing = [n for n in ir["schedule"] if n not in closures]
    if missing:
        raise ModelError(f"the trigger chain names closures the algorithm does not have: {', '.join(missing)}")

    traversal = {"depth": {}, "edge_class": {}}
    for d in g.objects(a, KL["frame-depth"]):
        traversal["depth"][_val(g, d, KL["name"])] = _val(g, d, KL["depth"])
    for d in g.objects(a, KL["edge-class"]):
        traversal["edge_class"][_val(g, d, KL["name"])] = _val(g, d, KL["class"])
    traversal = {k: dict(sorted(v.items())) for k, v in traversal.items()}
    extras = {}
    _apply_extras(g, a, extras, "ir-extra")      # the algorithm's own extras (ir_to_jsonld: kl:ir-extra)
    traversal.update(extras.pop("traversal.other", {}))
    if not extras.pop("traversal.absent", False):
        ir["traversal"] = traversal
    ir.update(extras)
    return ir


def jsonld_to_ir(doc, extra_context_map=None):
    """The IR of a JSON-LD algorithm document (as written by ir_to_jsonld, possibly edited)."""
    return graph_to_ir(jsonld_to_graph(doc, extra_context_map))


# ---------------------------------------------------------------------------------------- statistics
STATS_PREFIXES = f"PREFIX algo: <{ALGO}>\nPREFIX kl: <{KL}>\nPREFIX rdf: <{RDF}>\n"

CLOSURES_PER_OPERATOR = STATS_PREFIXES + """
SELECT ?operator (COUNT(?c) AS ?closures) WHERE {
    ?schedule a algo:Schedule ; algo:trigger-chain/rdf:rest*/rdf:first ?c .
    ?c kl:operator ?operator .
} GROUP BY ?operator ORDER BY DESC(?closures) ?operator
"""

DATA_BYTES = STATS_PREFIXES + """
SELECT (SUM(?size * 8) AS ?bytes) (COUNT(?d) AS ?variables) WHERE {
    ?algorithm a kl:Algorithm ; kl:data ?d .
    ?d kl:size ?size .
}
"""

DATA_BYTES_PER_ROLE = STATS_PREFIXES + """
SELECT ?role (SUM(?size * 8) AS ?bytes) WHERE {
    ?algorithm a kl:Algorithm ; kl:data ?d .
    ?d kl:size ?size ; kl:role ?role .
} GROUP BY ?role ORDER BY ?role
"""


def statistics(g):
    """{'closures_per_operator': {op: n}, 'data_bytes': n, 'variables': n, 'bytes_per_role': {role: n}}
    -- SPARQL over the algorithm graph (scheduled closures only)."""
    per_op = {str(r.operator).rsplit("#", 1)[-1]: int(r.closures) for r in g.query(CLOSURES_PER_OPERATOR)}
    row = next(iter(g.query(DATA_BYTES)))
    per_role = {str(r.role): int(r.bytes) for r in g.query(DATA_BYTES_PER_ROLE)}
    return {"closures_per_operator": per_op, "data_bytes": int(row.bytes or 0), "variables": int(row.variables),
            "bytes_per_role": per_role}
