"""SHACL validation of the merged model graph against metamodels/*.shacl.ttl (cached by translator/cache.py).

A violation becomes a ModelError naming the file, the focus node's @id, the path and the shape's message.
"""
import hashlib
import json
from pathlib import Path

from rdflib import Graph, Namespace, RDF

from kinlog.base.errors import ModelError
from kinlog.translator.contexts import PROJECT_METAMODELS
from kinlog.translator.patching import ScopedPatch

SH = Namespace("http://www.w3.org/ns/shacl#")


def shapes_files():
    return sorted(PROJECT_METAMODELS.glob("*.shacl.ttl"))


def digest(loaded, shapes):
    """What a validation result depends on: the shapes and the graph. A graph of whole files loaded
    together (translator/load.py Loaded.fingerprints: each file's RDF) is named by their digests in
    order, which say its triples without a pass over them (a sort of 125,000 N-Triples lines for
    1000 joints, ~1 s); any other graph by its sorted N-Triples."""
    h = hashlib.sha256()
    for f in shapes:
        h.update(f.read_bytes())
    fingerprints = getattr(loaded, "fingerprints", {})
    if loaded.files and all(f in fingerprints for f in loaded.files) and _whole_files(loaded):
        return files_digest(loaded.files, fingerprints, shapes)
    for line in sorted(t.n3() for t in _triples(loaded.graph)):
        h.update(line.encode())
    return h.hexdigest()


def files_digest(files, fingerprints, shapes):
    """digest() of a graph that is exactly these files' triples (translator/load.py fingerprints)."""
    h = hashlib.sha256()
    for f in shapes:
        h.update(f.read_bytes())
    h.update(b"files\0")
    for f in files:
        h.update(f"{f}\0{fingerprints[f]}\0".encode())
    return h.hexdigest()


def _whole_files(loaded):
    """Whether the graph is exactly its files' triples (a subset of a load is; a query graph with the
    triples it borrows from other files is not): every triple's origin is one of its files."""
    files = set(loaded.files)
    return len(loaded.origin) == len(loaded.triples) and all(loc[0] in files for loc in loaded.origin.values())


def _triples(g):
    for s, p, o in g:
        yield _T(s, p, o)


class _T:
    __slots__ = ("s", "p", "o")

    def __init__(self, s, p, o):
        self.s, self.p, self.o = s, p, o

    def n3(self):
        return f"{self.s.n3()} {self.p.n3()} {self.o.n3()}"


def _sparql_parse_cache():
    """rdflib parses and translates each SPARQL query text once (installed by the ScopedPatch
    `_SPARQL_PARSE_CACHE` around each validation).

    Why: pyshacl hands every SPARQL-based constraint to rdflib as text once per focus node, and rdflib
    re-parses it each time (pyparsing): 175 parses took 8 of 13 s on the Gen3 and grow with the number
    of joints, so a large (or hostile) model made validation take minutes. A translated query is reusable
    with different initBindings (that is what rdflib's prepareQuery is for), so results are unchanged.
    Per thread: evaluating a translated query writes into it (rdflib's Expr.ctx)."""
    import threading
    from rdflib.plugins.sparql import processor
    from rdflib.plugins.sparql.algebra import translateQuery
    from rdflib.plugins.sparql.parser import parseQuery
    orig = processor.SPARQLProcessor.query
    local = threading.local()

    def query(proc, q, initBindings=None, initNs=None, base=None, DEBUG=False):
        if isinstance(q, str):
            cache = local.__dict__.setdefault("cache", {})
            key = (q, base, tuple(sorted((initNs or {}).items())))
            if key not in cache:
                with _written_order():
                    cache[key] = translateQuery(parseQuery(q), base, initNs)
            q = cache[key]
        return orig(proc, q, initBindings, initNs, base, DEBUG)

    from rdflib.plugins.sparql import evaluate
    from pyshacl.constraints.core.logical_constraints import OrConstraintComponent
    from pyshacl.constraints.core.shape_based_constraints import NodeConstraintComponent, PropertyConstraintComponent
    from pyshacl.helper.sparql_query_helper import SPARQLQueryHelper
    from pyshacl.constraints.sparql.sparql_based_constraints import SPARQLBasedConstraint
    from kinlog.translator import sparql_screen
    screen = {(SPARQLBasedConstraint, "_evaluate_sparql_constraint"): sparql_screen.screened(SPARQLBasedConstraint)} \
        if sparql_screen.available() else {}
    return {**screen, (processor.SPARQLProcessor, "query"): query,
            (evaluate, "evalBGP"): _bound_first(evaluate.evalBGP),
            (OrConstraintComponent, "_evaluate_or_constraint"): _first_passing_or(OrConstraintComponent),
            (PropertyConstraintComponent, "_evaluate_property_shape"): _property_shape_once(PropertyConstraintComponent),
            (NodeConstraintComponent, "_evaluate_node_shape"): _node_shape_once(NodeConstraintComponent),
            (SPARQLQueryHelper, "pre_bind_variables"): _prebound_once(SPARQLQueryHelper)}


def _bound_first(orig):
    """rdflib's evalBGP, each step matching next the pattern with the most terms bound by then.

    Why: rdflib orders a group's patterns once, before any of them is matched, by the terms bound at
    that moment, so in `$this kc:between-attachments ?f1 . ?b geom:simplices ?f1 ; a geom:RigidBody`
    the pattern `?b a geom:RigidBody` (one unbound term then) comes before `?b geom:simplices ?f1` (two
    then, one once ?f1 is bound) and lists every rigid body of the robot for each joint: that query
    alone grew as N^2 (33 ms a joint at 100 joints). Choosing again after each match, preferring a
    pattern joined to what is already bound, makes every step an index lookup. The order of a conjunction does not change its
    answers. evalBGP matches bgp[0] and recurses on the rest through this module-level name, so
    moving the best pattern to the front at each call is enough."""
    from rdflib import Variable

    def cost(ctx, t):
        # fewest unbound terms first; among those, the most variables bound by earlier matches (a
        # value reached from $this selects far fewer triples than a class or property alone does)
        unbound = sum(ctx[n] is None for n in t)
        return unbound, -sum(isinstance(n, Variable) and ctx[n] is not None for n in t)

    def evalBGP(ctx, bgp):
        if len(bgp) > 1:
            best = min(range(len(bgp)), key=lambda i: cost(ctx, bgp[i]))
            if best:
                bgp = [bgp[best], *bgp[:best], *bgp[best + 1:]]
        return orig(ctx, bgp)
    return evalBGP


def _first_passing_or(cls):
    """pyshacl's sh:or, stopping at the first member shape a value conforms to, and trying each member
    on all the values still open at once.

    Why: pyshacl checks a value against every member, and each member it fails builds a validation
    report (with its node rendered as text) that sh:or then drops: kls:Number (sh:or of three
    datatypes) did that twice for each of the model's numbers, 15-20% of validation; and each check is a
    whole shape validation of one value (its constraints built again), ~0.1 ms a number. A value that
    conforms to one member satisfies sh:or whatever the others say; a member that all the open values
    conform to (validated together: SHACL validates focus nodes one by one, so all conform exactly when
    each does) closes them all at once, otherwise that member is tried on each open value alone. A
    value conforming to no member is checked against all of them as before, so results and reports are
    unchanged. pyshacl raises a member's failure (ValidationFailure) as it meets it; members are kept
    in the order written here, so which member is tried first does not depend on set order."""
    orig = cls._evaluate_or_constraint

    def _evaluate_or_constraint(self, executor, or_c, target_graph, focus_value_nodes, _evaluation_path):
        sg = self.shape.sg
        members = [m for m in sg.graph.items(or_c) if not sg.is_filtered_out_shape(m)]
        shapes = [self.shape.get_other_shape(m) for m in members]
        if not shapes or not all(shapes):
            return orig(self, executor, or_c, target_graph, focus_value_nodes, _evaluation_path)
        open_ = list(dict.fromkeys(v for vs in focus_value_nodes.values() for v in vs))
        for s in shapes:
            if not open_:
                break
            if len(open_) > 1 and s.validate(executor, target_graph, focus=open_, _evaluation_path=_evaluation_path[:])[0]:
                open_ = []
                break
            open_ = [v for v in open_
                     if not s.validate(executor, target_graph, focus=v, _evaluation_path=_evaluation_path[:])[0]]
        failed = set(open_)
        reports, non_conformant = [], False
        for f, value_nodes in focus_value_nodes.items():
            for v in value_nodes:
                if v in failed:
                    non_conformant = True
                    reports.append(self.make_v_result(target_graph, f, value_node=v))
        return non_conformant, reports
    return _evaluate_or_constraint


def _property_shape_once(cls):
    """pyshacl's sh:property, validating the property shape once on all the focus nodes.

    Why: pyshacl validates a property shape once per focus node, and each such validation sets the
    shape up again (its constraint components built, its parameters looked up in a list): for a
    1000-joint robot that is thousands of set-ups per property shape, most of the time of the core
    constraints. SHACL validates a shape's focus nodes one by one (every constraint component reports
    per focus node), so validating them together gives the union of their reports, which is what sh:property
    collects. Only when the focus nodes are distinct (else pyshacl would report a node twice) and the
    shape is well-formed and not recursive; otherwise pyshacl's own loop runs, with its errors."""
    orig = cls._evaluate_property_shape

    def _evaluate_property_shape(self, executor, prop_shape, target_graph, focus_value_nodes, potentially_recursive,
                                 _evaluation_path):
        found = self.shape.get_other_shape(prop_shape)
        values = [v for vs in focus_value_nodes.values() for v in vs]
        if (not found or not found.is_property_shape or (potentially_recursive and found in potentially_recursive)
                or len(set(values)) != len(values)):
            return orig(self, executor, prop_shape, target_graph, focus_value_nodes, potentially_recursive,
                        _evaluation_path)
        ok, reports = found.validate(executor, target_graph, focus=values, _evaluation_path=_evaluation_path[:])
        return not ok, reports
    return _evaluate_property_shape


def _node_shape_once(cls):
    """pyshacl's sh:node, first validating the node shape once on all the value nodes together.

    Why: as for sh:property, pyshacl validates the shape once per value (kls:Number once per number of
    the model, ~0.1 ms each for the set-up alone). All values conform together exactly when each does
    (SHACL validates focus nodes one by one), and then sh:node reports nothing; otherwise pyshacl's own
    loop runs and builds its reports as before."""
    orig = cls._evaluate_node_shape

    def _evaluate_node_shape(self, executor, node_shape, target_graph, focus_value_nodes, potentially_recursive,
                             _evaluation_path):
        found = self.shape.get_other_shape(node_shape)
        values = list(dict.fromkeys(v for vs in focus_value_nodes.values() for v in vs))
        if found and not found.is_property_shape and not (potentially_recursive and found in potentially_recursive) \
                and len(values) > 1:
            ok, reports = found.validate(executor, target_graph, focus=values, _evaluation_path=_evaluation_path[:])
            if ok and not reports:
                return False, []
        return orig(self, executor, node_shape, target_graph, focus_value_nodes, potentially_recursive,
                    _evaluation_path)
    return _evaluate_node_shape


def _prebound_once(cls):
    """pyshacl's pre-binding of a SPARQL constraint's variables, worked out once per constraint.

    Why: for every focus node pyshacl checks the constraint's text against eleven regular expressions
    (no MINUS, VALUES, SERVICE; which of $this, $value, $PATH, ... it uses), some of which backtrack
    over the whole multi-line text: 0.1 ms a check, a quarter of validation time at 100 joints. The
    text and the shape do not change between focus nodes, and the answer depends on the focus node only
    through the binding of $this (and on the value node only through whether there is one, whose binding
    is the value itself). A constraint the checks reject is not remembered, so it raises every time, as
    before."""
    orig = cls.pre_bind_variables
    memo = {}

    def pre_bind_variables(self, thisnode, valuenode=None, extravars=None):
        if extravars:
            return orig(self, thisnode, valuenode, extravars)
        key = (id(self), bool(valuenode))
        hit = memo.get(key)
        if hit is None or hit[0] is not self:
            binds, text = orig(self, thisnode, valuenode)
            hit = memo[key] = (self, text, list(binds), binds.get("currentShape"))
            return binds, text
        _self, text, names, shape = hit
        values = {"this": thisnode, "value": valuenode, "currentShape": shape}
        return {n: values[n] for n in names}, text
    return pre_bind_variables


# Around each validation: Oxigraph's screen of the SPARQL constraints (translator/sparql_screen.py),
# rdflib's SPARQL parse cache, its pattern order per match (_bound_first), pyshacl's first-passing sh:or,
# its shapes validated once on all value nodes and its pre-binding worked out once; none of them changes
# a result.
_SPARQL_PARSE_CACHE = ScopedPatch(_sparql_parse_cache)

_ORDER_LOCK = __import__("threading").Lock()


class _written_order:
    """Translate a shape's query with its triple patterns in the order written.

    Why: rdflib orders a group's patterns by how many variables each has when the query is translated,
    before pyshacl binds $this, so `?b a geom:RigidBody ; geom:simplices ?p` starts from every rigid body
    and each focus node's check costs the size of the robot (validation grew as N^2). The shapes write
    each pattern after the one that binds its variables ($this first, then what it reaches), which is
    an index lookup per step. The order of a conjunction does not change its answers."""

    def __enter__(self):
        from rdflib.plugins.sparql import algebra
        _ORDER_LOCK.acquire()
        self._orig, algebra.reorderTriples = algebra.reorderTriples, list
        return self

    def __exit__(self, *exc):
        from rdflib.plugins.sparql import algebra
        algebra.reorderTriples = self._orig
        _ORDER_LOCK.release()


# The shapes' messages name terms with these prefixes (metamodels/*.shacl.ttl); so do ours.
PREFIXES = {
    "kl": "https://w3id.org/kinlog/vocab#",
    "geom": "https://comp-rob2b.github.io/metamodels/geometry/structural-entities#",
    "geom-rel": "https://comp-rob2b.github.io/metamodels/geometry/spatial-relations#",
    "geom-coord": "https://comp-rob2b.github.io/metamodels/geometry/coordinates#",
    "kc": "https://comp-rob2b.github.io/metamodels/kinematic-chain/structural-entities#",
    "dyn-ent": "https://comp-rob2b.github.io/metamodels/newtonian-rigid-body-dynamics/structural-entities#",
    "dyn-coord": "https://comp-rob2b.github.io/metamodels/newtonian-rigid-body-dynamics/coordinates#",
    "xsd": "http://www.w3.org/2001/XMLSchema#",
}


def compact(term):
    """A vocabulary IRI as the shapes' messages write it (kl:policy-value); any other term as it is."""
    text = str(term)
    for prefix, ns in PREFIXES.items():
        if text.startswith(ns) and len(text) > len(ns):
            return f"{prefix}:{text[len(ns):]}"
    return text


def _detail(loaded, node, path, value, file):
    """What the shape's message leaves out: the offending value, and for a property given more than once
    (e.g. the same @id in two files with different numbers) every value with the file that states it."""
    from rdflib import URIRef
    if node is None or path is None:
        return f" (given: {compact(value)})" if value is not None and str(value) != str(node) else ""
    values = sorted(set(loaded.graph.objects(node, URIRef(path))), key=str)
    if len(values) > 1:
        def src(v):
            f = loaded.origin.get((node, URIRef(path), v), (None, None))[0]
            return f" in {Path(f).name}" if f is not None else ""
        return " - conflicting values: " + ", ".join(f"{compact(v)}{src(v)}" for v in values)
    if value is not None and str(value) != str(node):
        return f" (given: {compact(value)})"
    return ""


def validate(loaded, shapes=None):
    """Raise ModelError for the first violation (all of them listed in the message's tail)."""
    shapes = shapes_files() if shapes is None else shapes
    if not shapes:
        return
    ok, report = _run(loaded, shapes)
    if not ok:
        problems = []
        for r in sorted(report.subjects(RDF.type, SH.ValidationResult), key=str):
            sev = report.value(r, SH.resultSeverity)
            if sev is not None and sev != SH.Violation:
                continue
            focus = report.value(r, SH.focusNode)
            path = report.value(r, SH.resultPath)
            msg = report.value(r, SH.resultMessage)
            value = report.value(r, SH.value)
            problems.append((str(focus), str(path) if path is not None else None, str(msg), value))
        if problems:
            problems.sort(key=lambda x: (x[0], x[1] or "", x[2]))   # path is None for SPARQL constraints
            focus, path, msg, value = problems[0]
            node = next((s for s in loaded.graph.subjects() if str(s) == focus), None)
            file, _ = loaded.where(node)
            more = f" (and {len(problems) - 1} more violation{'s' if len(problems) > 2 else ''})" if len(problems) > 1 else ""
            # the property, unless the shape's message names it already
            prop = f" (property {compact(path)})" if path and compact(path) not in msg else ""
            raise ModelError(file, focus, f"{msg}{prop}" + _detail(loaded, node, path, value, file) + more)


def conforms(loaded, shapes=None, focus_nodes=None):
    """Whether the graph conforms (Warnings do not count), checking only `focus_nodes` when given
    (pyshacl's focus_nodes: those nodes against the shapes that target them)."""
    shapes = shapes_files() if shapes is None else shapes
    if not shapes or focus_nodes is not None and not focus_nodes:
        return True
    return _run(loaded, shapes, focus_nodes)[0]


def _run(loaded, shapes, focus_nodes=None):
    import pyshacl  # slow import; only on a cache miss

    sg = _shapes_graph(shapes)
    extra = {"focus_nodes": list(focus_nodes)} if focus_nodes else {}
    with _SPARQL_PARSE_CACHE:
        ok, report, _text = pyshacl.validate(loaded.graph, shacl_graph=sg, inference="none",
                                             advanced=True, allow_warnings=True, inplace=True, **extra)
    return ok, report


_SHAPES = {}


def _shapes_graph(shapes):
    """A fresh rdflib Graph of the shapes files' triples.

    Why: parsing the five Turtle files is 0.1-0.2 s, paid twice per synthesis (the robot, then the
    query) and again by every process. Their triples are kept per process and, as JSON rows of terms
    (not code), in the cache (cache/shapes, sealed; a cache that cannot be written parses each time),
    named by the files' bytes, rdflib's version and this module; each validation gets its own copy. The triples are those rdflib's parser gives (blank nodes keep
    their labels), so the shapes are the same."""
    from rdflib import BNode, Literal, URIRef
    from kinlog.base.versions import installed_version
    h = hashlib.sha256(installed_version("rdflib").encode() + b"\0" + Path(__file__).read_bytes())
    for f in shapes:
        h.update(str(f).encode() + b"\0" + Path(f).read_bytes() + b"\0")
    key = h.hexdigest()[:24]
    rows = _SHAPES.get(key)
    if rows is None:
        from kinlog.base import seal
        from kinlog.base.paths import cache_dir
        entry = cache_dir("shapes") / f"{key}.rows"
        try:
            rows = json.loads(seal.read(entry) or b"")
        except ValueError:
            sg = Graph()
            for f in shapes:
                sg.parse(f, format="turtle")

            def row(t):
                if isinstance(t, URIRef):
                    return ["u", str(t)]
                if isinstance(t, BNode):
                    return ["b", str(t)]
                return ["l", str(t), str(t.datatype) if t.datatype is not None else None, t.language]
            rows = [[row(t) for t in triple] for triple in sg]
            seal.write(entry, json.dumps(rows))
        _SHAPES[key] = rows
    memo = {}

    def term(r):
        k = tuple(r)
        t = memo.get(k)
        if t is None:
            if r[0] == "u":
                t = URIRef(r[1])
            elif r[0] == "b":
                t = BNode(r[1])
            else:
                t = Literal(r[1], datatype=URIRef(r[2]) if r[2] is not None and not r[3] else None, lang=r[3])
            memo[k] = t
        return t
    g = Graph()
    g.addN((term(a), term(b), term(c), g) for a, b, c in rows)
    return g
