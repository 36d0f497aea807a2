"""SPARQL-based SHACL constraints screened by Oxigraph before pyshacl (rdflib) evaluates them.

pyshacl asks rdflib, for every focus node, the constraint's query with $this pre-bound to it; a
constraint reports exactly the focus nodes whose query has solutions. rdflib's engine is interpreted
Python: a kinematic tree's twenty constraints cost about 20 ms a joint, most of validation. Here each
constraint's query is first asked of Oxigraph (Rust) over a copy of the data graph, and only the focus
nodes it finds solutions for go on to pyshacl, which builds their results as before (messages, bound
variables). A model that conforms never reaches rdflib's SPARQL.

Two ways of asking, both equal to pre-binding (`mode`, decided on rdflib's algebra of the query):
- once for all focus nodes, with $this free, keeping the focus nodes among the answers' $this. That
  is the pre-bound answer when $this is bound by a triple pattern in every solution before anything
  else reads it (_bound); then a solution with $this = f is exactly a solution of the query with f put
  for $this.
- otherwise (e.g. $this only inside FILTER NOT EXISTS), once per focus node with Oxigraph's
  `substitutions`, which are SHACL's pre-binding (SEP-0007).
A query with an EXISTS pattern that does not name $this is left to rdflib (see _anchored_exists).

A query Oxigraph cannot parse, or a graph it cannot hold, goes to rdflib as before. Without pyoxigraph
installed nothing changes.
"""
import hashlib
import json
import threading


try:
    import pyoxigraph as ox
except ImportError:          # optional: rdflib evaluates every query, as before
    ox = None

_THIS = "this"
_lock = threading.Lock()


def available():
    return ox is not None


# -- when $this can stay free ------------------------------------------------------------------------------
# rdflib algebra nodes whose evaluation is understood here; anything else (sub-selects, MINUS, GRAPH,
# VALUES, aggregates, ...) keeps the query per focus node.
_SPINE = ("Filter", "Extend", "LeftJoin", "Join", "Union", "BGP", "Project")


def _mentions(node, var):
    """Whether `var` occurs anywhere in an algebra node (its expressions and EXISTS patterns included)."""
    from rdflib.plugins.sparql.parserutils import CompValue
    stack = [node]
    while stack:
        n = stack.pop()
        if n == var and type(n) is type(var):
            return True
        if isinstance(n, CompValue):
            stack.extend(n.values())
        elif isinstance(n, (list, tuple, set)):
            stack.extend(n)
        elif isinstance(n, dict):
            stack.extend(n.values())
    return False


def _bound(p, x):
    """Every solution of p binds x by a triple pattern, and each part of p that reads x is evaluated
    with x bound (expressions, EXISTS, the right side of OPTIONAL or a join), so that the solutions of
    p with x = c are the solutions of p with c put for x."""
    name = getattr(p, "name", None)
    if name not in _SPINE:
        return False
    if name == "BGP":
        return any(x in t for t in p.triples)
    if name == "Project":
        return x in p.PV and _bound(p.p, x)
    if name == "Filter":
        return _bound(p.p, x)                   # the expression sees x bound in every solution
    if name == "Extend":
        return p.var != x and _bound(p.p, x)
    if name == "LeftJoin":                       # its expression is evaluated on the merged solution
        return _bound(p.p1, x) and _inner(p.p2, x)
    if name == "Join":
        return (_bound(p.p1, x) and _inner(p.p2, x)) or (_bound(p.p2, x) and _inner(p.p1, x))
    if name == "Union":
        return _bound(p.p1, x) and _bound(p.p2, x)
    return False


def _inner(p, x):
    """A part evaluated on its own and joined on shared variables with solutions that bind x: the
    same as with x put in when it does not read x, or is itself bound in x."""
    return not _mentions(p, x) or _bound(p, x)


def _anchored_exists(node, x):
    """Whether every EXISTS / NOT EXISTS in the node reads only triple patterns that name x (plus
    filters): Oxigraph evaluates such a pattern by an index lookup once x is known, but one that starts
    from other variables (`?b geom:simplices ?p ; a geom:RigidBody`) by a scan per outer solution, which
    made a 1000-joint tree's constraints quadratic. Those stay with rdflib (linear, see _bound_first)."""
    from rdflib.plugins.sparql.parserutils import CompValue
    stack = [node]
    while stack:
        n = stack.pop()
        if isinstance(n, CompValue):
            if n.name in ("Builtin_EXISTS", "Builtin_NOTEXISTS"):
                if not _anchored_group(n.graph, x):
                    return False
            stack.extend(n.values())
        elif isinstance(n, (list, tuple, set)):
            stack.extend(n)
    return True


def _anchored_group(p, x):
    """An EXISTS pattern (rdflib's algebra of it) whose every triple pattern names x."""
    name = getattr(p, "name", None)
    if name == "BGP":
        return all(x in t for t in p.triples)
    if name == "Join":
        return _anchored_group(p.p1, x) and _anchored_group(p.p2, x)
    if name in ("Filter", "Extend"):
        return _anchored_group(p.p, x) and _anchored_exists(p.expr, x)
    return False


def mode(text):
    """How the screen asks the query text: "free" (once, $this free; see _bound), "each" (once per focus
    node with $this substituted) or "rdflib" (not screened: pyshacl's own evaluation per focus node).
    Remembered per text, in the process and in a file beside this module (see _Verdicts), so that a
    validation normally parses no SPARQL with rdflib for the screened constraints."""
    # pyshacl writes the PREFIX lines in no fixed order; they do not change the query's structure
    lines = text.splitlines()
    canonical = "\n".join(sorted(l for l in lines if l.startswith("PREFIX ")) + [l for l in lines if not l.startswith("PREFIX ")])
    key = hashlib.sha256(canonical.encode()).hexdigest()
    with _lock:
        verdict = _VERDICTS.get(key)
    if verdict is None:
        from rdflib import Variable
        from rdflib.plugins.sparql.algebra import translateQuery
        from rdflib.plugins.sparql.parser import parseQuery
        x = Variable(_THIS)
        try:
            q = translateQuery(parseQuery(text))
            if q.algebra.name != "SelectQuery" or not _anchored_exists(q.algebra, x):
                verdict = "rdflib"
            else:
                verdict = "free" if _bound(q.algebra.p, x) else "each"
        except Exception:            # rdflib will report its own error when it evaluates the query
            verdict = "rdflib"
        with _lock:
            _VERDICTS.put(key, verdict)
    return verdict


class _Verdicts:
    """mode's answers by query text, kept in the cache (cache/sparql, sealed) so that a process does not pay an
    rdflib parse of every constraint (0.6 s). The file is named by rdflib's version and this module's
    code, the answers depend on nothing else; it is JSON of words (not code), written whole by rename;
    a cache that cannot be written just parses each time."""

    def __init__(self):
        self._known = None

    def _file(self):
        from pathlib import Path
        from kinlog.base.paths import cache_dir
        from kinlog.base.versions import installed_version
        here = Path(__file__)
        key = hashlib.sha256(installed_version("rdflib").encode() + b"\0" + here.read_bytes()).hexdigest()[:24]
        return cache_dir("sparql") / f"free-this.{key}.verdicts"

    def _load(self):
        if self._known is None:
            try:
                from kinlog.base import seal
                doc = json.loads(seal.read(self._file()) or b"{}")
                self._known = {k: v for k, v in doc.items() if v in ("free", "each", "rdflib")}
            except (ValueError, AttributeError):
                self._known = {}
        return self._known

    def get(self, key):
        return self._load().get(key)

    def put(self, key, verdict):
        known = self._load()
        known[key] = verdict
        from kinlog.base import seal
        seal.write(self._file(), json.dumps(known, sort_keys=True))


_VERDICTS = _Verdicts()


# -- the data graph in Oxigraph ----------------------------------------------------------------------------

def _term(t):
    from rdflib import BNode, URIRef
    if isinstance(t, URIRef):
        return ox.NamedNode(str(t))
    if isinstance(t, BNode):
        return ox.BlankNode(str(t))
    if t.language:
        return ox.Literal(str(t), language=t.language)
    return ox.Literal(str(t), datatype=ox.NamedNode(str(t.datatype)) if t.datatype is not None else None)


def _key(t):
    """An rdflib or Oxigraph node as comparable text (kind and lexical value)."""
    kind = type(t).__name__
    if kind in ("URIRef", "NamedNode"):
        return ("iri", str(t.value) if kind == "NamedNode" else str(t))
    if kind in ("BNode", "BlankNode"):
        return ("bnode", str(t.value) if kind == "BlankNode" else str(t))
    return None                 # a literal focus node: asked per node


def store(graph):
    """An in-memory Oxigraph store of the graph's triples, with rdflib's own lexical forms (so that a
    literal is the term rdflib matches); each distinct term converted once."""
    memo = {}

    def term(t):
        hit = memo.get(id(t))
        if hit is None:
            hit = memo[id(t)] = (t, _term(t))      # t kept alive: its id is not reused meanwhile
        return hit[1]
    s = ox.Store()
    s.extend([ox.Quad(term(a), term(b), term(c)) for a, b, c in graph.triples((None, None, None))])
    return s


def screened(cls):
    """A replacement of pyshacl's SPARQLBasedConstraint._evaluate_sparql_constraint that hands pyshacl
    only the focus nodes Oxigraph finds solutions for (see the module's docstring)."""
    orig = cls._evaluate_sparql_constraint
    stores = {}
    lock = threading.Lock()

    def store_for(graph):
        with lock:
            hit = stores.get(id(graph))
            if hit is None or hit[0] is not graph:
                st = store(graph)
                hit = stores[id(graph)] = (graph, st, len(st))
            return hit[1], hit[2]

    def _evaluate_sparql_constraint(self, sparql_constraint, target_graph, f_v_dict):
        if not f_v_dict:
            return orig(self, sparql_constraint, target_graph, f_v_dict)
        how = _mode(sparql_constraint, f_v_dict)
        if how == "rdflib" and len(f_v_dict) >= SMALL:
            return orig(self, sparql_constraint, target_graph, f_v_dict)
        try:
            st, size = store_for(target_graph)
            small = how != "rdflib" or len(f_v_dict) * size <= SMALL * 10_000
            kept = _with_solutions(sparql_constraint, st, f_v_dict, how) if small else f_v_dict
        except (SyntaxError, ValueError, TypeError, OSError):
            kept = f_v_dict          # Oxigraph cannot say (a term it refuses, a query it cannot parse): rdflib answers
        if not kept:
            return False, []
        return orig(self, sparql_constraint, target_graph, kept)
    return _evaluate_sparql_constraint


# A query left to rdflib (mode "rdflib") is still asked of Oxigraph per focus node when there are few
# focus nodes in a small graph (under SMALL x 10,000 focus nodes times triples): Oxigraph's scan per
# solution costs little there, and rdflib would first parse the query (~0.1 s each, most of a small
# robot's validation).
SMALL = 200


def _mode(helper, f_v_dict):
    binds, text = helper.pre_bind_variables(next(iter(f_v_dict)))    # raises pyshacl's own error for a bad query
    return mode(helper.apply_prefixes(text))


def _with_solutions(helper, st, f_v_dict, how):
    """The focus nodes (with their value nodes) whose pre-bound query has solutions in the store; how:
    the query's mode (_mode)."""
    binds, text = helper.pre_bind_variables(next(iter(f_v_dict)))
    text = helper.apply_prefixes(text)
    keys = {f: _key(f) for f in f_v_dict}
    if set(binds) == {_THIS} and None not in keys.values() and how == "free":
        answered = {_key(row[_THIS]) for row in st.query(text) if row[_THIS] is not None}
        return {f: v for f, v in f_v_dict.items() if keys[f] in answered}
    kept = {}
    for f, value_nodes in f_v_dict.items():
        binds, text = helper.pre_bind_variables(f)
        rows = st.query(helper.apply_prefixes(text), substitutions={ox.Variable(k): _term(v) for k, v in binds.items()})
        if next(iter(rows), None) is not None:
            kept[f] = value_nodes
    return kept
