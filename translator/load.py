"""Load JSON-LD model files into one RDF graph (PyLD: JSON-LD 1.1 with type-scoped contexts), then
validate (SHACL) and flatten to facts. Every triple remembers the file and named graph it came from."""
import json
import math
from pathlib import Path

from pyld import jsonld
from rdflib import BNode, Graph, Literal, URIRef
from rdflib.namespace import XSD

from kinlog.errors import ModelError
from translator.contexts import OfflineLoader, context_map

MAX_FILE_BYTES = 16 * 1024 * 1024   # a hostile model must not exhaust memory
NUMERIC = {str(XSD.double), str(XSD.decimal), str(XSD.float), str(XSD.integer), str(XSD.int), str(XSD.long)}


class Loaded:
    """The union graph of the models and, per triple, where it was stated first."""

    def __init__(self):
        self.graph = Graph()
        self.origin = {}      # (s, p, o) -> (file, graph name)
        self.files = []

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
    try:
        size = path.stat().st_size
    except OSError as e:
        raise ModelError(path, None, f"cannot read model file: {e.strerror}")
    if size > MAX_FILE_BYTES:
        raise ModelError(path, None, f"model file is {size} bytes, over the limit of {MAX_FILE_BYTES}")
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError as e:
        raise ModelError(path, None, f"not UTF-8 text: {e}")
    except json.JSONDecodeError as e:
        raise ModelError(path, None, f"invalid JSON at line {e.lineno} column {e.colno}: {e.msg}")


def _term(node, file_index):
    kind, value = node["type"], node["value"]
    if kind == "IRI":
        return URIRef(value)
    if kind == "blank node":
        return BNode(f"f{file_index}{value[2:]}")   # blank nodes are local to their file
    return Literal(value, datatype=URIRef(node["datatype"]) if node.get("datatype") and not node.get("language") else None,
                   lang=node.get("language"))


def load_models(paths, extra_context_map=None):
    """Expand every file with PyLD through the offline loader and merge the RDF."""
    cmap = context_map(extra_context_map)
    out = Loaded()
    for i, path in enumerate(paths):
        path = Path(path).resolve()
        doc = read_json(path)
        loader = OfflineLoader(cmap, referrer=path)
        try:
            dataset = jsonld.to_rdf(doc, {"base": path.as_uri(), "documentLoader": loader})
        except ModelError:
            raise
        except jsonld.JsonLdError as e:
            for cause in _causes(e):
                if isinstance(cause, ModelError):
                    raise cause from None
            raise ModelError(path, None, f"JSON-LD processing failed: {_jsonld_message(e)}") from None
        out.files.append(path)
        for graph_name, triples in sorted(dataset.items()):
            for t in triples:
                s, p, o = (_term(t[k], i) for k in ("subject", "predicate", "object"))
                if isinstance(o, Literal) and o.datatype is not None and str(o.datatype) in NUMERIC:
                    _check_number(o, path, s, p)
                triple = (s, p, o)
                out.graph.add(triple)
                out.origin.setdefault(triple, (path, None if graph_name == "@default" else graph_name))
    return out


def _check_number(lit, path, s, p):
    try:
        x = float(str(lit))
    except ValueError:
        raise ModelError(path, str(s), f"property {p}: '{lit}' is not a number")
    if not math.isfinite(x):
        raise ModelError(path, str(s), f"property {p}: {lit} is not a finite number")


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
