"""Load JSON-LD model files into one RDF graph (PyLD: JSON-LD 1.1 with type-scoped contexts), then
validate (SHACL) and flatten to facts. Every triple remembers the file and named graph it came from."""
import functools
import json
import math
import warnings
from pathlib import Path

from rdflib import BNode, Graph, Literal, URIRef
from rdflib.namespace import XSD

from kinlog.base.errors import KinlogWarning, ModelError
from kinlog.translator.contexts import OfflineLoader, context_map
from kinlog.translator.iris import bad_character, iri_problem, shown
from kinlog.translator.limits import check_joint_count, read_input
from kinlog.translator.patching import ScopedPatch
from kinlog.translator.triples import Triples
from kinlog.translator.vocab import KINLOG_CONTEXTS

NUMERIC = {str(XSD.double), str(XSD.decimal), str(XSD.float), str(XSD.integer), str(XSD.int), str(XSD.long)}


class Loaded:
    """The union graph of the models and, per triple, where it was stated first."""

    def __init__(self):
        self.triples = Triples()   # what flattening reads
        self.origin = {}      # (s, p, o) -> (file, graph name)
        self.files = []
        # file -> digest of its RDF as loaded (terms and rows, see _expand): what a file contributes, so
        # that the digest of a graph of whole files needs no pass over its triples (translator/validate.py)
        self.fingerprints = {}
        self.warnings = {}    # file -> the warnings its loading gave (translator/cache.py keeps a model's)
        self._graph = None

    @property
    def graph(self):
        """The triples as an rdflib Graph, built on first use (SHACL validation, extensions)."""
        if self._graph is None or len(self._graph) != len(self.triples):
            g = Graph()
            g.addN((s, p, o, g) for s, p, o in self.triples)
            self._graph = g
        return self._graph

    def where(self, s, p=None):
        """(file, graph) of the first triple about s (with predicate p if given)."""
        for (ts, tp, _), loc in self._by_subject().get(s, []):
            if p is None or tp == p:
                return loc
        return (None, None)

    def _by_subject(self):
        if getattr(self, "_index", None) is None or self._index_n != len(self.origin):
            idx = {}
            for t, loc in self.origin.items():
                idx.setdefault(t[0], []).append((t, loc))
            self._index, self._index_n = idx, len(self.origin)
        return self._index


def read_json(path):
    path = Path(path)
    data = read_input(path)
    try:
        doc = json.loads(data.decode("utf-8"))
    except UnicodeDecodeError as e:
        raise ModelError(path, None, f"not UTF-8 text: {e}")
    except json.JSONDecodeError as e:
        raise ModelError(path, None, f"invalid JSON at line {e.lineno} column {e.colno}: {e.msg}")
    except RecursionError:   # e.g. [[[[...]]]] thousands deep: json recurses per level
        raise ModelError(path, None, "invalid JSON: nested too deeply") from None
    if not isinstance(doc, (dict, list)):
        # PyLD would take a bare JSON string for a URL to fetch and report a confusing "remote context"
        raise ModelError(path, None, f"a JSON-LD document must be a JSON object or array, not {type(doc).__name__}")
    return doc


def _compact(node):
    """A PyLD RDF term as kept in rows (and the cache): an IRI as its string, a blank node as
    ["b", label], a literal as ["l", lexical form, datatype, language]."""
    kind = node["type"]
    if kind == "IRI":
        return node["value"]
    if kind == "blank node":
        return ["b", node["value"]]
    return ["l", node["value"], node.get("datatype"), node.get("language")]


def blank_label(file_index, label):
    """The label of a file's blank node in a load: blank nodes are local to their file, so the file's
    position in the load is part of it (label as PyLD gives it, `_:b0`)."""
    return f"f{file_index}{label[2:]}"


def _term(t, file_index, memo):
    """The rdflib term of a compact term; `memo` shares equal terms (IRIs recur in thousands of triples
    and building each one again was most of the conversion's time)."""
    if type(t) is str:
        hit = memo.get(t)
        if hit is None:
            hit = memo[t] = URIRef(t)
        return hit
    key = (file_index, t[1]) if t[0] == "b" else tuple(t)
    hit = memo.get(key)
    if hit is None:
        if t[0] == "b":
            hit = BNode(blank_label(file_index, t[1]))
        else:
            _, value, datatype, lang = t
            hit = Literal(value, datatype=URIRef(datatype) if datatype and not lang else None, lang=lang)
        memo[key] = hit
    return hit


def load_models(paths, extra_context_map=None, rdf_cache=None, start=0):
    """Expand every file with PyLD through the offline loader and merge the RDF. With an `rdf_cache`
    (translator/cache.py RdfCache: get(path) -> (terms, rows, warnings) or None, put(path, terms, rows,
    warnings, deps)), a file expanded before comes from it instead of PyLD. `start`: the position of
    the first file in a longer list loaded apart (translator/cache.py: a query after its robot), so its
    blank nodes are named as in a load of the whole list."""
    cmap = context_map(extra_context_map)
    out = Loaded()
    memo = {}
    for i, path in enumerate(paths, start):
        path = Path(path).resolve()
        hit = rdf_cache.get(path) if rdf_cache is not None and path.is_file() else None
        quads = _quads(*hit[:2], i, memo) if hit is not None else None
        if quads is not None:
            terms, rows, caught = hit
        else:
            terms, rows, caught, deps = _expand(path, cmap)
            if rdf_cache is not None:
                rdf_cache.put(path, terms, rows, caught, deps)
            quads = _quads(terms, rows, i, memo)
        for message in caught:
            warnings.warn(KinlogWarning(message), stacklevel=2)
        out.warnings[path] = list(caught)
        out.files.append(path)
        out.fingerprints[path] = _fingerprint(terms, rows)
        for s, p, o, g in quads:
            if out.triples.add((s, p, o)):
                out.origin[(s, p, o)] = (path, g)
    check_joint_count(out)
    return out


def triples_about(paths, nodes, rdf_cache, start=0):
    """[s, p, o, file position, file, graph name] (compact terms, see _compact) of the triples the files
    state about `nodes` (rdflib terms), from their rdf_cache entries, without converting the rest of the
    files' RDF; None when an entry is absent or does not fit together (then the caller loads).
    Why: validating a query alone needs, of the whole robot, the triples about the few nodes the query
    names (translator/cache.py _query_graph)."""
    iris = {str(n) for n in nodes if isinstance(n, URIRef)}
    blanks = {str(n) for n in nodes if isinstance(n, BNode)}
    out = []
    for i, path in enumerate(paths, start):
        path = Path(path).resolve()
        hit = rdf_cache.get(path)
        if hit is None:
            return None
        terms, rows, _ = hit
        try:
            wanted = {k for k, t in enumerate(terms)
                      if (t in iris if type(t) is str else t is not None and t[0] == "b" and blank_label(i, t[1]) in blanks)}
            out.extend([terms[s], terms[p], terms[o], i, str(path), terms[g]] for g, s, p, o in rows if s in wanted)
        except (IndexError, TypeError, ValueError, KeyError):
            return None
    return out


def quads_of(rows):
    """(s, p, o, file, graph name) of triples_about's rows, as load_models gives them; None when they do
    not fit together."""
    memo = {}
    try:
        return [(_term(s, i, memo), _term(p, i, memo), _term(o, i, memo), Path(f), g) for s, p, o, i, f, g in rows]
    except (IndexError, TypeError, ValueError, KeyError):
        return None


def _fingerprint(terms, rows):
    """A file's RDF as a digest: its terms and rows say every triple and graph name it gives (blank
    nodes by their label in the file, made distinct per position in the load, which the file order gives)."""
    import hashlib
    return hashlib.sha256(json.dumps([terms, rows], separators=(",", ":")).encode()).hexdigest()


def _quads(terms, rows, file_index, memo):
    """(s, p, o, graph name) of rows over a term list; None when they do not fit together (a damaged
    cache entry is expanded again, not trusted)."""
    try:
        nodes = [None if t is None else _term(t, file_index, memo) for t in terms]
        return [(nodes[s], nodes[p], nodes[o], terms[g]) for g, s, p, o in rows]
    except (IndexError, TypeError, ValueError, KeyError):
        return None


def _expand(path, cmap):
    """One file's RDF: its distinct terms (compact, see _compact; None for the default graph), rows
    [graph, s, p, o] of positions in that list, the warnings about it and the documents its contexts
    were read from. Every error names the file."""
    from pyld import jsonld       # here, not at the top: a load from the RDF cache never needs PyLD (0.3 s)
    doc = read_json(path)
    loader = OfflineLoader(cmap, referrer=path)
    dropped = []   # terms PyLD's expansion ignored silently (not defined by any active context)
    try:
        proc = _processor()(on_property_dropped=dropped.append)
        proc.checked_file, proc.checked_doc = path, doc
        with _PYLD_SPEEDUPS:
            dataset = proc.to_rdf(doc, {"base": path.as_uri(), "documentLoader": loader})
        for graph_name in dataset:
            if graph_name != "@default" and not graph_name.startswith("_:"):
                _check_iri(graph_name, path, doc)
    except ModelError:
        raise
    except RecursionError:   # hostile nesting; PyLD recurses per level
        raise ModelError(path, None, "JSON-LD processing failed: the document is nested too deeply") from None
    except jsonld.JsonLdError as e:
        for cause in _causes(e):
            if isinstance(cause, ModelError):
                raise cause from None
        raise ModelError(path, None, f"JSON-LD processing failed: {_jsonld_message(e)}") from None
    caught = _check_terms(doc, path, dropped, loader)
    terms, index, rows = [None], {None: 0}, []

    def ref(t):
        key = t if type(t) is str else tuple(t)
        at = index.get(key)
        if at is None:
            at = index[key] = len(terms)
            terms.append(t)
        return at
    for graph_name, triples in sorted(dataset.items()):
        g = 0 if graph_name == "@default" else ref(graph_name)
        for t in triples:
            obj = t["object"]
            if obj["type"] == "literal" and obj.get("datatype") in NUMERIC:
                # before rdflib sees it: rdflib logs a traceback for a lexical form it cannot convert
                _check_number(obj["value"], path, t["subject"]["value"], t["predicate"]["value"])
            rows.append((g, ref(_compact(t["subject"])), ref(_compact(t["predicate"])), ref(_compact(obj))))
    return terms, rows, caught, loader.read


@functools.lru_cache(maxsize=1)
def _processor():
    """PyLD's processor, which checks every IRI of a graph (translator/iris.py) before it makes triples of
    them: PyLD itself keeps an IRI with a NUL or a control character and drops one with a space."""
    from pyld import jsonld

    class Processor(jsonld.JsonLdProcessor):
        checked_file = checked_doc = None

        def _graph_to_rdf(self, graph, issuer, options):
            _check_node_map(graph, self.checked_file, self.checked_doc)
            return super()._graph_to_rdf(graph, issuer, options)
    return Processor


def _check_node_map(graph, path, doc):
    """Every IRI a PyLD node map names: node ids, properties, types, references, datatypes."""
    def value(v):
        if isinstance(v, dict):
            if "@id" in v:
                iri(v["@id"])
            if "@value" in v and isinstance(v.get("@type"), str):
                iri(v["@type"])
            for x in v.get("@list", ()):
                value(x)

    def iri(t):
        if isinstance(t, str) and not t.startswith("_:") and t not in seen:
            _check_iri(t, path, doc)
            seen.add(t)
    seen = set()
    for node_id, node in graph.items():
        iri(node_id)
        for prop, items in node.items():
            if prop == "@type":
                for t in items:
                    iri(t)
            elif not prop.startswith("@"):
                iri(prop)
                for v in items if isinstance(items, list) else [items]:
                    value(v)


def _check_iri(iri, path, doc):
    """A ModelError naming the file and the @id as written when `iri` is not an IRI (RFC 3987)."""
    problem = iri_problem(iri)
    if problem is None:
        return
    written = _as_written(doc, iri)
    more = f" (the IRI <{shown(iri)}>)" if written != iri else ""
    raise ModelError(path, shown(written), f"not a valid IRI{more}: {problem}; an IRI (RFC 3987) has no spaces, "
                                           "control characters or any of <>\"{}|\\^` (percent-encode them, "
                                           "e.g. %20 for a space)")


def _as_written(doc, iri):
    """The string of the document that became `iri`: itself, or the compact or relative form whose tail
    it ends with (the longest such tail, in document order); the IRI when none is found."""
    bad = bad_character(iri)
    best, stack = None, [doc]
    while stack:
        v = stack.pop()
        if isinstance(v, dict):
            stack.extend(reversed([x for kv in v.items() for x in kv]))
        elif isinstance(v, list):
            stack.extend(reversed(v))
        elif isinstance(v, str) and (bad is None or bad in v):
            tail = v.split(":", 1)[1] if ":" in v and not v.startswith(("http:", "https:", "file:", "urn:")) else v
            if v == iri:
                return v
            if tail and iri.endswith(tail) and (best is None or len(v) > len(best)):
                best = v
    return best or iri


def _pyld_speedups():
    """Two of PyLD's hot spots take shortcuts that give PyLD's own answers (installed by the
    ScopedPatch `_PYLD_SPEEDUPS` around each expansion).

    Why: loading a 1000-joint tree spent most of its time in PyLD, and two parts of that grow badly.
    - Duplicate check. Building the node map, PyLD asks for each value it adds whether the subject
      already has it, by comparing it with every value so far: a kinematic chain listing its 1000
      joints costs 500,000 comparisons (0.7 s), the one quadratic step of loading. Values are only
      appended there, so the ids seen so far are kept per value list and extended. The set says
      "absent" for certain; "present" is confirmed by PyLD's own comparison.
    - Absolute-IRI test. PyLD matches a regular expression against each of 360,000 IRIs, most of
      them repeats; it is a pure function of the string, so its answers are remembered."""
    from pyld import jsonld
    small = 16     # below this, PyLD's scan is as fast as the bookkeeping
    orig_has, orig_abs = jsonld.JsonLdProcessor.has_value, jsonld._is_absolute_iri
    seen = {}      # id(list) -> (the list, how many of its values are indexed, their @ids)
    absolute = {}

    def has_value(subject, prop, value):
        if type(value) is dict and len(value) == 1 and "@id" in value and prop in subject:
            vals = subject[prop]
            if isinstance(vals, dict) and "@list" in vals:
                vals = vals["@list"]
            if isinstance(vals, list) and len(vals) > small:
                entry = seen.get(id(vals))
                if entry is None or entry[0] is not vals or entry[1] > len(vals):
                    entry = (vals, 0, set())
                ids = entry[2]
                ids.update(v.get("@id") for v in vals[entry[1]:] if isinstance(v, dict))
                seen[id(vals)] = (vals, len(vals), ids)
                if value["@id"] not in ids:
                    return False
        return orig_has(subject, prop, value)

    def is_absolute_iri(v):
        if type(v) is not str:
            return orig_abs(v)
        hit = absolute.get(v)
        if hit is None:
            hit = absolute[v] = bool(orig_abs(v))
        return hit

    return {(jsonld.JsonLdProcessor, "has_value"): staticmethod(has_value),
            (jsonld, "_is_absolute_iri"): is_absolute_iri}


_PYLD_SPEEDUPS = ScopedPatch(_pyld_speedups)


def _check_number(lit, path, s, p):
    try:
        x = float(str(lit))
    except ValueError:
        raise ModelError(path, str(s), f"property {p}: '{lit}' is not a number") from None
    if not math.isfinite(x):
        raise ModelError(path, str(s), f"property {p}: {lit} is not a finite number")


# -- undefined terms -------------------------------------------------------------------------------------
# PyLD drops a key that no active context defines (JSON-LD 1.1 expansion), so a typo ("comon-axis") would
# silently remove a property. kinlog's own contexts are strict: in a document whose remote contexts are all
# the project's (inline contexts are the document's own), an undefined term or an undefined prefix is an
# error naming the term and the node's @id. Other documents (e.g. upstream comp-rob2b models, which carry
# terms such as "polarity" their contexts do not define) still load, with one warning per file.

def _contexts(value):
    """Every @context value anywhere in the document (top level, nested nodes, scoped)."""
    if isinstance(value, dict):
        for k, v in value.items():
            if k == "@context":
                yield v
            yield from _contexts(v)
    elif isinstance(value, list):
        for v in value:
            yield from _contexts(v)


def _remote_urls(ctx):
    if isinstance(ctx, str):
        yield ctx
    elif isinstance(ctx, list):
        for c in ctx:
            yield from _remote_urls(c)
    elif isinstance(ctx, dict):
        for k, v in ctx.items():   # a term definition may carry a scoped context
            if isinstance(v, dict) and "@context" in v:
                yield from _remote_urls(v["@context"])


def project_only(doc):
    """True when every remote context the document names is one of the project's own."""
    return all(u.startswith(KINLOG_CONTEXTS) for c in _contexts(doc) for u in _remote_urls(c))


def _inline_prefixes(doc):
    out = set()
    for c in _contexts(doc):
        for part in (c if isinstance(c, list) else [c]):
            if isinstance(part, dict):
                out.update(part)
    return out


def _prefixes(doc, loader):
    """Terms defined by the document's contexts (remote ones read through the offline loader)."""
    terms = set(_inline_prefixes(doc))
    for c in _contexts(doc):
        for url in _remote_urls(c):
            try:
                d = loader(url)["document"]
            except ModelError:
                continue
            terms.update(_inline_prefixes(d))
    return terms


def _first_node_with(doc, key):
    """(@id, key) of the first node object that has `key` (the node's @id as written, or None)."""
    stack = [(doc, None)]
    while stack:
        v, owner = stack.pop(0)
        if isinstance(v, dict):
            here = v.get("@id", owner) if isinstance(v.get("@id", owner), (str, type(None))) else owner
            if key in v:
                return here
            stack.extend((x, here) for k, x in v.items() if k != "@context")
        elif isinstance(v, list):
            stack.extend((x, owner) for x in v)
    return None


def _expand_id(doc, node_id, path, loader):
    """A node's @id as written (maybe a compact IRI) as a full IRI, using the document's top-level context."""
    from pyld import jsonld
    if not node_id or not isinstance(doc, dict) or "@context" not in doc:
        return node_id
    try:
        out = jsonld.expand({"@context": doc["@context"], "@id": node_id, "urn:kinlog:probe": 1},
                            {"base": path.as_uri(), "documentLoader": loader})
        return out[0]["@id"] if out and "@id" in out[0] else node_id
    except Exception:
        return node_id


def _undefined_keys(doc, dropped, known):
    """Keys the document uses that no context defines: PyLD's dropped terms, and keys with an undefined
    prefix ("foo:bar" with no "foo" term expands to the IRI foo:bar, which is not dropped but is a typo)."""
    out = [d for d in dropped if d is not None]   # None: a term explicitly mapped to null (deliberate)
    seen = set(out)
    stack = [doc]
    while stack:
        v = stack.pop()
        if isinstance(v, dict):
            for k, x in v.items():
                if k == "@context":
                    continue
                if not k.startswith("@") and ":" in k and k not in known and k not in seen:
                    prefix, rest = k.split(":", 1)
                    if prefix not in known and not rest.startswith("//") and prefix not in ("urn", "_"):
                        out.append(k)
                        seen.add(k)
                stack.append(x)
        elif isinstance(v, list):
            stack.extend(v)
    return out


def _check_terms(doc, path, dropped, loader):
    """Raise for an undefined term in a strict document; the warnings (a list of messages) otherwise."""
    strict = project_only(doc)
    known = _prefixes(doc, loader)
    bad = _undefined_keys(doc, dropped, known)
    if not bad:
        return []
    if strict:
        term = bad[0]
        node = _expand_id(doc, _first_node_with(doc, term), path, loader)
        more = f" (also {', '.join(repr(b) for b in bad[1:])})" if len(bad) > 1 else ""
        raise ModelError(path, node, f"term '{term}' is not defined by the document's contexts (kinlog's "
                                     f"contexts are strict: a misspelt or unknown property){more}")
    return [f"{path}: ignored term{'s' if len(bad) > 1 else ''} not defined by the document's contexts: "
            f"{', '.join(sorted(set(bad)))}"]


def _causes(e):
    """The chain of exceptions behind a PyLD error (PyLD chains both ways)."""
    seen = []
    while isinstance(e, BaseException) and e not in seen:
        seen.append(e)
        e = getattr(e, "cause", None) if isinstance(getattr(e, "cause", None), BaseException) else e.__cause__
    return seen


def _jsonld_message(e):
    parts = []
    for c in _causes(e):
        msg = str(c.args[0]) if c.args else str(c)
        code = getattr(c, "code", None)
        details = getattr(c, "details", None)
        extra = f" {details}" if details and isinstance(details, dict) and len(str(details)) < 300 else ""
        parts.append(msg + (f" [{code}]" if code else "") + extra)
    return "; ".join(parts[-2:])
