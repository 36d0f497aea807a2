"""SHACL validation of the merged model graph against metamodels/*.shacl.ttl (cached by translator/cache.py).

A violation becomes a ModelError naming the file, the focus node's @id, the path and the shape's message.
"""
import hashlib
from pathlib import Path

from rdflib import Graph, Namespace, RDF

from kinlog.base.errors import ModelError
from kinlog.translator.contexts import PROJECT_METAMODELS
from kinlog.translator.patching import ScopedPatch

SH = Namespace("http://www.w3.org/ns/shacl#")


def shapes_files():
    return sorted(PROJECT_METAMODELS.glob("*.shacl.ttl"))


def digest(loaded, shapes):
    """What a validation result depends on: the shapes and the graph (as sorted N-Triples)."""
    h = hashlib.sha256()
    for f in shapes:
        h.update(f.read_bytes())
    for line in sorted(t.n3() for t in _triples(loaded.graph)):
        h.update(line.encode())
    return h.hexdigest()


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

    return {(processor.SPARQLProcessor, "query"): query}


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


def _detail(loaded, node, path, value, file):
    """What the shape's message leaves out: the offending value, and for a property given more than once
    (e.g. the same @id in two files with different numbers) every value with the file that states it."""
    from rdflib import URIRef
    if node is None or path is None:
        return f" [value {value}]" if value is not None and str(value) != str(node) else ""
    values = sorted(set(loaded.graph.objects(node, URIRef(path))), key=str)
    if len(values) > 1:
        def src(v):
            f = loaded.origin.get((node, URIRef(path), v), (None, None))[0]
            return f" in {Path(f).name}" if f is not None else ""
        return " - conflicting values: " + ", ".join(f"{v}{src(v)}" for v in values)
    if value is not None and str(value) != str(node):
        return f" [value {value}]"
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
            raise ModelError(file, focus, f"{msg}" + (f" [path {path}]" if path else "")
                             + _detail(loaded, node, path, value, file) + more)


def conforms(loaded, shapes=None, focus_nodes=None):
    """Whether the graph conforms (Warnings do not count), checking only `focus_nodes` when given
    (pyshacl's focus_nodes: those nodes against the shapes that target them)."""
    shapes = shapes_files() if shapes is None else shapes
    if not shapes or focus_nodes is not None and not focus_nodes:
        return True
    return _run(loaded, shapes, focus_nodes)[0]


def _run(loaded, shapes, focus_nodes=None):
    import pyshacl  # slow import; only on a cache miss

    sg = Graph()
    for f in shapes:
        sg.parse(f, format="turtle")
    extra = {"focus_nodes": list(focus_nodes)} if focus_nodes else {}
    with _SPARQL_PARSE_CACHE:
        ok, report, _text = pyshacl.validate(loaded.graph, shacl_graph=sg, inference="none",
                                             advanced=True, allow_warnings=True, inplace=True, **extra)
    return ok, report
