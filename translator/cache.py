"""The translator's caches, wrapped around its pure stages (load, validate, flatten). Fact bases cached by content: the same model files (bytes and paths), contexts, shapes, translator
code and limits give the same facts, so a repeated synthesis skips JSON-LD expansion, SHACL validation
and flattening, and never imports PyLD, rdflib or pyshacl.

Only a validated (or explicitly unvalidated) result is stored, under a key that says which; the
translator's warnings are stored with it and re-issued on a hit. Entries are JSON, not pickles: a
cache directory someone else can write to must not be a way to run code.
"""
import hashlib
import json
import os
import warnings
from pathlib import Path

from kinlog.base import paths as kpaths
from kinlog.base.atomic import write_entry
from kinlog.base.versions import installed_version
from kinlog.base.errors import KinlogWarning
from kinlog.translator.contexts import context_map
from kinlog.translator.tables import Const, Fact, FactBase, Source

ROOT = kpaths.PACKAGE
# The libraries whose output the cached RDF and validation results are: a new version is a new entry.
LIBRARIES = ("PyLD", "rdflib", "pyshacl", "pyoxigraph")
LIMITS = ("KINLOG_MAX_JOINTS", "KINLOG_MAX_FILE_BYTES", "KINLOG_CONTEXT_MAP")


def _key(paths, cmap, validate_models):
    h = hashlib.sha256(b"kinlog-facts-1\0" + (b"validated" if validate_models else b"unvalidated"))
    for p in paths:
        h.update(str(Path(p).resolve()).encode() + b"\0" + Path(p).read_bytes() + b"\0")
    h.update(environment_digest(cmap).encode())
    return h.hexdigest()


def environment_digest(cmap):
    """What a translation depends on besides the model files: the translator's code, the shapes and
    contexts (every file of every mapped directory), the context map and the limits."""
    h = hashlib.sha256(b"kinlog-environment-1\0")
    trees = [ROOT / "translator", ROOT / "metamodels", ROOT / "datalog" / "terms.py"] + [Path(d) for _prefix, d in sorted(cmap.items())]
    for prefix, d in sorted(cmap.items()):
        h.update(f"{prefix}={d}\0".encode())
    for tree in trees:
        if tree.is_file():
            h.update(str(tree).encode() + b"\0" + tree.read_bytes() + b"\0")
        elif tree.is_dir():
            for f in sorted(tree.rglob("*")):
                if f.is_file() and f.suffix in (".py", ".json", ".jsonld", ".ttl"):
                    h.update(str(f).encode() + b"\0" + f.read_bytes() + b"\0")
    for name in LIMITS:
        h.update(f"{name}={os.environ.get(name, '')}\0".encode())
    for lib in LIBRARIES:
        h.update(f"{lib}={installed_version(lib)}\0".encode())
    return h.hexdigest()


# -- one model file's RDF ------------------------------------------------------------------------------
# JSON-LD expansion is most of a cold translation (PyLD: about 3.5 s of a 1000-joint model). Each file's
# RDF is kept by content, so a new query, or an edit of one file of a robot, expands only what changed.
# An entry also lists the documents its contexts came from (file:// contexts live outside the mapped
# directories the environment digest covers), each checked against its hash on use.


def _file_key(path, env):
    return hashlib.sha256(b"kinlog-rdf-1\0" + env.encode() + b"\0" + str(path).encode() + b"\0"
                          + Path(path).read_bytes()).hexdigest()


def _digest(path):
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None


class RdfCache:
    """Each model file's RDF by content, for translator/load.py load_models (get/put)."""

    def __init__(self, cmap):
        self.env = environment_digest(cmap)
        self.dir = kpaths.cache_dir("rdf")

    def get(self, path):
        """(terms, rows, warnings) of a model file expanded before, or None (translator/load.py _expand)."""
        entry = self.dir / _file_key(path, self.env)
        try:
            doc = json.loads(entry.read_text())
            if any(_digest(d) != h for d, h in doc["deps"].items()):
                return None
            return doc["terms"], doc["rows"], list(doc["warnings"])
        except (OSError, ValueError, KeyError, TypeError):   # absent or damaged: expand again
            return None

    def put(self, path, terms, rows, caught, deps):
        write_entry(self.dir / _file_key(path, self.env),
                    json.dumps({"terms": terms, "rows": rows, "warnings": caught,
                                "deps": {str(d): _digest(d) for d in deps}}, separators=(",", ":")))


def load(paths, extra_context_map=None):
    """translator/load.py load_models with each file's RDF cached by content."""
    from kinlog.translator.load import load_models
    return load_models(paths, extra_context_map, rdf_cache=RdfCache(context_map(extra_context_map)))


def validated(loaded):
    """translator/validate.py validate, split in two so a robot is validated once whatever is asked of it.

    - The model files (every file but the query's) are validated alone, remembered by the digest of
      the shapes and of their graph (what their content means): a new query on a robot validated
      before does not validate the robot again.
    - The query file's nodes are then validated alone (validate.py focus_nodes), on the query's triples
      and what its shapes read from the robot: the triples about each node the query names (sh:class
      reads their types).
    Together they say what validating the union says when the query file is a query only: its subjects
    are its own (no model node gets a triple from it) and typed only as query-vocabulary classes (so no
    model shape's pattern can match them). Otherwise the union is validated as before. Either part that
    does not conform validates the union, so the error (first violation and count) is the one the union
    gives. Only conforming results are stored."""
    from kinlog.translator.validate import conforms, digest, files_digest, shapes_files, validate
    shapes = shapes_files()
    query_files, focus = _query_part(loaded)
    if not query_files:
        return _validated_union(loaded, shapes)
    model_files = [f for f in loaded.files if f not in query_files]
    if all(f in loaded.fingerprints for f in model_files):
        # the model part is whole files (its subjects are not the query's): named without building it
        model, key = None, files_digest(model_files, loaded.fingerprints, shapes)
    else:
        model = subset(loaded, model_files)
        key = digest(model, shapes)
    stamp = kpaths.cache_dir("shacl") / ("models-" + key)
    if not stamp.exists():
        model = model if model is not None else subset(loaded, model_files)
        if not conforms(model, shapes):
            validate(loaded, shapes)            # raises the union's error
        write_entry(stamp, json.dumps({"conforms": True}))
    if not conforms(_query_graph(loaded, query_files), shapes, focus_nodes=focus):
        validate(loaded, shapes)
        # the union conforms although the query part alone did not (a shape reads more of the robot
        # than the triples about the nodes the query names): the union's verdict stands
    return None


def _validated_union(loaded, shapes):
    from kinlog.translator.validate import digest, validate
    stamp = kpaths.cache_dir("shacl") / digest(loaded, shapes)
    if stamp.exists():
        return
    validate(loaded, shapes)
    write_entry(stamp, json.dumps({"conforms": True}))


# Classes a query file may type its nodes as (what pipeline.write_query emits and models/queries use).
QUERY_CLASSES = ("https://w3id.org/kinlog/vocab#Query",
                 "https://comp-rob2b.github.io/metamodels/geometry/coordinates#AccelerationTwistCoordinate")


def _query_part(loaded):
    """(the query files, their typed nodes): the files with a kl:Query whose subjects no other file
    states anything about and whose typed nodes are of QUERY_CLASSES only; ((), ()) when there is no such
    split (then the union is validated)."""
    from rdflib import RDF, URIRef
    subjects = {}                                   # file -> its subjects
    for (s, _p, _o), (f, _g) in loaded.origin.items():
        subjects.setdefault(f, set()).add(s)
    query_type = URIRef(QUERY_CLASSES[0])
    files = [f for f in loaded.files
             if any(query_type in loaded.triples.objects(s, RDF.type) for s in subjects.get(f, ()))]
    if not files or len(files) == len(loaded.files):
        return (), ()
    mine = set().union(*(subjects.get(f, set()) for f in files))
    others = set().union(*(subjects.get(f, set()) for f in loaded.files if f not in files))
    if mine & others:
        return (), ()
    focus = []
    allowed = {URIRef(c) for c in QUERY_CLASSES}
    for s in sorted(mine, key=str):
        types = set(loaded.triples.objects(s, RDF.type))
        if types - allowed:
            return (), ()
        if types:
            if not isinstance(s, URIRef):          # pyshacl's focus_nodes takes IRIs
                return (), ()
            focus.append(s)
    return files, focus


def subset(loaded, files):
    """A Loaded of the triples the given files state (the first file to state a triple keeps it)."""
    from kinlog.translator.load import Loaded
    keep = {Path(f) for f in files}
    out = Loaded()
    out.files = [f for f in loaded.files if f in keep]
    out.fingerprints = {f: loaded.fingerprints[f] for f in out.files if f in loaded.fingerprints}
    for t, loc in loaded.origin.items():
        if loc[0] in keep:
            out.triples.add(t)
            out.origin[t] = loc
    return out


def _query_graph(loaded, query_files):
    """The query files' triples and, for every node they name, the triples about it."""
    out = subset(loaded, query_files)
    named = {o for s, p, o in list(out.triples)}
    for t, loc in loaded.origin.items():
        if t[0] in named and loc[0] not in query_files:
            out.triples.add(t)
            out.origin[t] = loc
    return out


def facts_for(paths, extra_context_map=None, validate_models=True):
    """The fact base of the model files, from the cache or by loading, validating and flattening them."""
    for p in paths:
        if not Path(p).is_file():
            return translate(paths, extra_context_map, validate_models)[1]   # the loader names the problem
    key = _key(paths, context_map(extra_context_map), validate_models)
    entry = kpaths.cache_dir("facts") / key
    if entry.exists():
        try:
            facts, caught = _decode(json.loads(entry.read_text()))
        except (ValueError, KeyError, TypeError):      # a damaged entry is recomputed, not trusted
            facts = None
        if facts is not None:
            for message in caught:
                warnings.warn(KinlogWarning(message), stacklevel=2)
            return facts
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        facts = translate(paths, extra_context_map, validate_models)[1]
    caught = [str(w.message) for w in seen if issubclass(w.category, KinlogWarning)]
    for w in seen:
        warnings.warn(w.message, w.category, stacklevel=2)
    write_entry(entry, json.dumps(_encode(facts, caught)))
    return facts


def _encode(facts, caught):
    def arg(a):
        return {"c": str(a)} if isinstance(a, Const) else a
    return {"warnings": caught, "files": facts.files, "numbers": facts.numbers,
            "facts": [[f.pred, [arg(a) for a in f.args], src.as_dict()] for f, src in facts.facts.items()]}


def _decode(doc):
    def arg(a):
        return Const(a["c"]) if isinstance(a, dict) else a
    fb = FactBase(files=list(doc["files"]), numbers=doc["numbers"])
    for pred, args, src in doc["facts"]:
        fb.facts[Fact(pred, tuple(arg(a) for a in args))] = Source(**src)
    return fb, list(doc["warnings"])


def translate(paths, extra_context_map=None, validate_models=True):
    """Load (PyLD, offline contexts), validate (SHACL) and flatten: (the loaded graph, the fact base)."""
    from kinlog.translator.facts import flatten
    loaded = load(paths, extra_context_map)
    if validate_models:
        validated(loaded)
    return loaded, flatten(loaded)
