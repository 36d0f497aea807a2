"""The translator's caches, wrapped around its pure stages (load, validate, flatten). Fact bases cached by content: the same model files (bytes and paths), contexts, shapes, translator
code and limits give the same facts, so a repeated synthesis skips JSON-LD expansion, SHACL validation
and flattening, and never imports PyLD, rdflib or pyshacl. A robot's own part of its facts is kept by
its model files alone (cache/model-facts), so a new query on it translates only the query file
(facts_for).

Only a validated (or explicitly unvalidated) result is stored, under a key that says which; the
translator's warnings are stored with it and re-issued on a hit. Entries are JSON, not pickles, and
sealed (base/seal.py): an entry that kinlog did not write, or that is damaged, is computed again.
"""
import hashlib
import json
import os
import re
import warnings
from pathlib import Path

from kinlog.base import paths as kpaths
from kinlog.base import seal
from kinlog.base.versions import installed_version
from kinlog.base.errors import CacheWarning, KinlogWarning
from kinlog.translator.limits import read_input
from kinlog.translator.contexts import context_map
from kinlog.translator.tables import Const, Fact, FactBase, Source

ROOT = kpaths.PACKAGE
# The libraries whose output the cached RDF and validation results are: a new version is a new entry.
LIBRARIES = ("PyLD", "rdflib", "pyshacl", "pyoxigraph")
LIMITS = ("KINLOG_MAX_JOINTS", "KINLOG_MAX_FILE_BYTES", "KINLOG_CONTEXT_MAP")


def _key(paths, cmap, validate_models, env=None):
    h = hashlib.sha256(b"kinlog-facts-1\0" + (b"validated" if validate_models else b"unvalidated"))
    for p in paths:
        h.update(str(Path(p).resolve()).encode() + b"\0" + Path(p).read_bytes() + b"\0")
    h.update((environment_digest(cmap) if env is None else env).encode())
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
        return hashlib.sha256(read_input(path, "context")).hexdigest()
    except Exception:           # unreadable now, or no longer a file within the limits: not the same
        return None


class RdfCache:
    """Each model file's RDF by content, for translator/load.py load_models (get/put)."""

    def __init__(self, cmap, env=None):
        self.env = environment_digest(cmap) if env is None else env
        self.dir = kpaths.cache_dir("rdf")

    def get(self, path):
        """(terms, rows, warnings) of a model file expanded before, or None (translator/load.py _expand)."""
        entry = self.dir / _file_key(path, self.env)
        try:
            data = seal.read(entry)
            if data is None:
                return None
            doc = json.loads(data)
            if any(_digest(d) != h for d, h in doc["deps"].items()):
                return None
            return doc["terms"], doc["rows"], list(doc["warnings"])
        except (OSError, ValueError, KeyError, TypeError):   # absent or damaged: expand again
            return None

    def put(self, path, terms, rows, caught, deps):
        seal.write(self.dir / _file_key(path, self.env),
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
    model shape's pattern can match them). Otherwise the union is validated whole. Either part that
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
    stamp = kpaths.cache_dir("shacl") / (STAMP + "models-" + key)
    if not _conformed(stamp):
        model = model if model is not None else subset(loaded, model_files)
        if not conforms(model, shapes):
            validate(loaded, shapes)            # raises the union's error
        seal.write(stamp, json.dumps({"conforms": True}))
    if not conforms(_query_graph(loaded, query_files), shapes, focus_nodes=focus):
        validate(loaded, shapes)
        # the union conforms although the query part alone did not (a shape reads more of the robot
        # than the triples about the nodes the query names): the union's verdict stands
    return None


def _validated_union(loaded, shapes):
    from kinlog.translator.validate import digest, validate
    stamp = kpaths.cache_dir("shacl") / (STAMP + digest(loaded, shapes))
    if _conformed(stamp):
        return
    validate(loaded, shapes)
    seal.write(stamp, json.dumps({"conforms": True}))


# Stamps are named by the graph and shapes alone: a new stamp format is a new name, so that an older
# kinlog's stamps are never mistaken for damaged ones.
STAMP = "sealed-"


def _conformed(stamp):
    """Whether a validation stamp says the graph it names conforms."""
    data = seal.read(stamp)
    try:
        return data is not None and json.loads(data) == {"conforms": True}
    except ValueError:
        return False


# Classes a query file may type its nodes as (what pipeline.write_query emits and models/queries use).
QUERY_CLASSES = ("https://w3id.org/kinlog/vocab#Query",
                 "https://comp-rob2b.github.io/metamodels/geometry/coordinates#AccelerationTwistCoordinate",
                 "https://w3id.org/kinlog/vocab#Policy",
                 # a hybrid-dynamics query's drivers and an impulse query's contacts (read from their
                 # query, as its policies are)
                 "https://w3id.org/kinlog/vocab#ExternalWrench",
                 "https://w3id.org/kinlog/vocab#AccelerationConstraint", "https://w3id.org/kinlog/vocab#Contact")


def _query_part(loaded):
    """(the query files, their typed nodes): the files with a kl:Query whose subjects no other file
    states anything about and whose typed nodes are of QUERY_CLASSES only; ((), ()) when there is no such
    split (then the union is validated). Worked out once per load (validation and flattening ask)."""
    memo = getattr(loaded, "_query_part_memo", None)
    if memo is not None and memo[0] == len(loaded.origin):
        return memo[1]
    subjects = _file_subjects(loaded)
    out = _split_of(loaded.files, subjects, lambda s: set(loaded.triples.objects(s, _rdf_type())))
    loaded._query_part_memo = (len(loaded.origin), out)
    return out


def _rdf_type():
    from rdflib import RDF
    return RDF.type


def _file_subjects(loaded):
    """file -> the subjects of the triples it states first."""
    subjects = {}
    for (s, _p, _o), (f, _g) in loaded.origin.items():
        subjects.setdefault(f, set()).add(s)
    return subjects


def _split_of(files, subjects, types_of, model_subjects=None):
    """_query_part's split of `files` (with `subjects`: file -> its subjects, and `types_of`: node ->
    its types). `model_subjects`, when given, are the subjects of model files not in `files` (a cached
    model's, translator/cache.py _with_model), which then are the only model files."""
    from rdflib import URIRef
    query_type = URIRef(QUERY_CLASSES[0])
    qfiles = [f for f in files if any(query_type in types_of(s) for s in subjects.get(f, ()))]
    if model_subjects is None:
        if not qfiles or len(qfiles) == len(files):
            return (), ()
        others = set().union(*(subjects.get(f, set()) for f in files if f not in qfiles))
    else:
        if len(qfiles) != len(files):
            return (), ()
        others = model_subjects
    mine = set().union(*(subjects.get(f, set()) for f in qfiles))
    if any(s in others for s in mine):
        return (), ()
    focus = []
    allowed = {URIRef(c) for c in QUERY_CLASSES}
    for s in sorted(mine, key=str):
        types = types_of(s)
        if types - allowed:
            return (), ()
        if types:
            if not isinstance(s, URIRef):          # pyshacl's focus_nodes takes IRIs
                return (), ()
            focus.append(s)
    return qfiles, focus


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
    """The fact base of the model files, from the cache or by loading, validating and flattening them.

    When the query splits off (_query_part, and its files come last), the model's part of the facts is
    kept by the model files alone (_model_keys), and the whole fact base's entry holds only the query's
    part and the model entry's name: a new query on a robot translated before loads, validates and
    flattens only the query files (_with_model) and gives the same fact base, in the same order, as
    translating everything (_split). Anything else, or anything unusual on the way, translates
    everything, so verdicts and error messages are the union's."""
    for p in paths:
        if not Path(p).is_file():
            return translate(paths, extra_context_map, validate_models)[1]   # the loader names the problem
    cmap = context_map(extra_context_map)
    env = environment_digest(cmap)
    entry = kpaths.cache_dir("facts") / _key(paths, cmap, validate_models, env)
    hit = _read_entry(entry)
    if hit is not None:
        facts, caught = hit
        for message in caught:
            warnings.warn(KinlogWarning(message), stacklevel=2)
        return facts
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        split = _with_model(paths, extra_context_map, validate_models, cmap, env)
    if split is None:
        with warnings.catch_warnings(record=True) as seen:
            warnings.simplefilter("always")
            _loaded, facts, model = _translate(paths, extra_context_map, validate_models)
        if model is not None:
            model_key = _model_keys(paths, env, validate_models)[len(model["files"]) - 1]
            seal.write(kpaths.cache_dir("model-facts") / model_key,
                       json.dumps(_encode(model["facts"], model["warnings"], {
                           "marks": list(model["marks"]), "subjects": sorted(model["subjects"]),
                           "dangling": sorted(model["dangling"])}), separators=(",", ":")))
            split = facts, model_key, model["query"], model["query_marks"]
            if validate_models and model["query"] is not None:
                _warm_about(paths, model, model_key, _loaded, cmap, env)
    else:
        facts = split[0]
    caught = [str(w.message) for w in seen
              if issubclass(w.category, KinlogWarning) and not issubclass(w.category, CacheWarning)]
    for w in seen:
        warnings.warn(w.message, w.category, stacklevel=2)
    if split is None or split[2] is None:      # no query part: the facts are whole (or the model's)
        doc = _encode(facts, caught)
    else:
        _facts, model_key, qfb, qmarks = split
        doc = {"format": FORMAT, "warnings": caught, "files": facts.files, "model": model_key,
               "query": _encode(qfb, [], {"marks": list(qmarks)})}
    seal.write(entry, json.dumps(doc, separators=(",", ":")))
    return facts


def _warm_about(paths, model, model_key, loaded, cmap, env):
    """Keep the model's triples about the nodes this query names (_about) for the next query."""
    n = len(model["files"])
    qfiles = set(loaded.files[n:])
    named = {t[2] for t, loc in loaded.origin.items() if loc[0] in qfiles}
    try:
        _about([Path(p).resolve() for p in paths], n, model_key, named, _Keys(model["subjects"]),
               RdfCache(cmap, env))
    except Exception:        # only a head start for the next query: it reads them itself if need be
        pass


def _model_keys(paths, env, validate_models):
    """The model-facts key of every prefix paths[:k+1] (a model is the files before its query)."""
    h = hashlib.sha256(b"kinlog-model-facts-1\0" + (b"validated" if validate_models else b"unvalidated")
                       + b"\0" + env.encode() + b"\0")
    out = []
    for p in paths:
        h.update(str(Path(p).resolve()).encode() + b"\0" + Path(p).read_bytes() + b"\0")
        out.append(h.copy().hexdigest())
    return out


def _node_key(n):
    """A node as kept in a model-facts entry: an IRI as itself, a blank node (named per load position,
    load.py _term) as _:label."""
    from rdflib import BNode
    return "_:" + str(n) if isinstance(n, BNode) else str(n)


class _Keys:
    """A set of _node_key strings, asked about rdflib nodes."""

    def __init__(self, keys):
        self.keys = keys

    def __contains__(self, n):
        return _node_key(n) in self.keys


def _with_model(paths, extra_context_map, validate_models, cmap, env):
    """(facts, the model entry's key, the query part's facts and marks) from the model's cached part
    and the query files loaded, validated and flattened alone; None when no model part is cached for a
    prefix of `paths`, the rest does not split off as _query_part splits the union, or anything fails
    (then the caller translates everything)."""
    paths = [Path(p).resolve() for p in paths]
    keys = _model_keys(paths, env, validate_models)
    for k in range(len(paths) - 1, 0, -1):
        entry = kpaths.cache_dir("model-facts") / keys[k - 1]
        model = _read_entry(entry, model=True)
        if model is not None:
            break
    else:
        return None
    try:
        out = _query_over(paths, k, keys[k - 1], model, extra_context_map, validate_models, cmap, env)
    except Exception:        # the whole translation gives the error (or its own verdict)
        return None
    return None if out is None else (out[0], keys[k - 1], out[1], out[2])


def _query_over(paths, k, model_key, model, extra_context_map, validate_models, cmap, env):
    """(facts, query facts, query marks) of paths[k:] over the model paths[:k] (its cached entry), or None.
    Each check is a condition of _query_part or of facts.py's argument for flattening apart."""
    from kinlog.translator.facts import flatten_part
    from kinlog.translator.load import load_models
    from kinlog.translator.validate import conforms, shapes_files
    mfacts, mwarnings, extra = model
    for message in mwarnings:                # the model files' own, as loading them gives them
        warnings.warn(KinlogWarning(message), stacklevel=4)
    rdf = RdfCache(cmap, env)
    q = load_models(paths[k:], extra_context_map, rdf_cache=rdf, start=k)
    model_subjects = _Keys(set(extra["subjects"]))
    qfiles, focus = _split_of(q.files, _file_subjects(q), lambda s: set(q.triples.objects(s, _rdf_type())),
                              model_subjects=model_subjects)
    if not qfiles:
        return None
    dangling = set(extra["dangling"])
    if any(_node_key(t[0]) in dangling for t in q.origin):
        return None                          # the model's flattening reads a node the query states
    if validate_models:                       # the model part conforms: its entry is kept only then
        about = _about(paths, k, model_key, {o for _s, _p, o in q.triples}, model_subjects, rdf)
        if about is None:
            return None
        graph = subset(q, q.files)           # _query_graph of the union, without the union
        for s, p_, o, f, g in about:
            if graph.triples.add((s, p_, o)):
                graph.origin[(s, p_, o)] = (f, g)
        if not conforms(graph, shapes_files(), focus_nodes=focus):
            return None                      # the union is validated: its error, or its verdict
    qfb, qmarks, read = flatten_part(q)
    if any(n in model_subjects for n in read):
        return None                          # the query's flattening reads a node of the model
    facts = merge(mfacts, tuple(extra["marks"]), qfb, qmarks, [str(p) for p in paths])
    return None if facts is None else (facts, qfb, qmarks)


def _about(paths, k, model_key, named, model_subjects, rdf):
    """The model files' (paths[:k]) triples about the named nodes that are model subjects, as
    (s, p, o, file, graph). Read from the files' RDF entries (load.py triples_about) and kept per node
    beside the model's facts: the queries on a robot mostly name the same few frames (its root)."""
    from rdflib import BNode, URIRef
    from kinlog.translator.load import blank_label, quads_of, triples_about
    nodes = {_node_key(n): n for n in named if isinstance(n, (URIRef, BNode)) and n in model_subjects}
    if not nodes:
        return []

    def entry(name):
        return kpaths.cache_dir("model-facts") / ("about-" + hashlib.sha256(
            (model_key + "\0" + name).encode()).hexdigest())
    rows, missing = [], []
    for name in sorted(nodes):
        try:
            got = json.loads(seal.read(entry(name)) or b"null")
            if not isinstance(got, list):
                raise ValueError
            rows.extend(got)
        except ValueError:
            missing.append(name)
    if missing:
        found = triples_about(paths[:k], [nodes[m] for m in missing], rdf)
        if found is None:
            return None
        per = {m: [] for m in missing}
        for row in found:
            s, i = row[0], row[3]
            per["_:" + blank_label(i, s[1]) if type(s) is list else s].append(row)
        for m in missing:
            seal.write(entry(m), json.dumps(per[m], separators=(",", ":")))
            rows.extend(per[m])
    return quads_of(rows)


def merge(model, model_marks, query, query_marks, files):
    """The union's fact base from its parts' (translator/facts.py flatten_part says why it is
    the union's and in which order), or None when the parts do not fit the
    argument (rows of the query part before its acceleration rows, model rows after them, a shared key)."""
    import heapq
    from itertools import islice
    qf = list(query.facts.items())
    (a0, a1), (b0, b1) = model_marks, query_marks
    if a1 != len(model.facts) or b0 != 0:
        return None
    if any(f in model.facts for f, _ in qf) or any(k in model.numbers for k in query.numbers):
        return None
    out = FactBase(files=list(files))
    out.facts = model.facts.copy()           # a copy keeps the keys' hashes: 31,000 facts at 1000 joints
    if b1 and a1 > a0:                       # both parts have acceleration rows: the model's are its last
        tail = list(islice(model.facts.items(), a0, a1))
        for f, _ in tail:
            del out.facts[f]
        out.facts.update(heapq.merge(tail, qf[:b1], key=lambda row: row[0].args[0]))
    else:
        out.facts.update(qf[:b1])
    out.facts.update(qf[b1:])
    out.numbers = {**model.numbers, **query.numbers}
    return out


def _split(loaded):
    """(the fact base, the model's part of it or None): the parts' facts merged when the query files
    split off as the last files (_query_part, facts.py flatten_part and merge); otherwise, or when a
    part's flattening fails or reads the other part's nodes, the union flattened (its facts or its error)."""
    from kinlog.translator.facts import flatten, flatten_part
    qfiles, _focus = _query_part(loaded)
    n = len(loaded.files) - len(qfiles)
    if not qfiles and not _queries(loaded):
        return _model_alone(loaded)
    if not qfiles or list(loaded.files[n:]) != list(qfiles):
        return flatten(loaded), None
    subjects = _file_subjects(loaded)
    model_files = loaded.files[:n]
    mine = set().union(*(subjects.get(f, set()) for f in model_files))
    theirs = set().union(*(subjects.get(f, set()) for f in qfiles))
    try:
        mfb, mmarks, mread = flatten_part(loaded, mine)
        qfb, qmarks, qread = flatten_part(loaded, theirs)
    except Exception:
        return flatten(loaded), None
    dangling = mread - mine
    if dangling & theirs or qread & mine:
        return flatten(loaded), None
    facts = merge(mfb, mmarks, qfb, qmarks, [str(f) for f in loaded.files])
    if facts is None:
        return flatten(loaded), None
    mfb.files = [str(f) for f in model_files]
    return facts, _model_part(loaded, model_files, mfb, mmarks, mine, dangling, qfb, qmarks)


def _model_part(loaded, files, fb, marks, mine, dangling, query=None, query_marks=None):
    """The model part _split gives facts_for to keep: the model files' facts, the marks of their
    acceleration rows, their subjects and the other nodes their flattening read, and the query's part."""
    return {"files": files, "facts": fb, "marks": marks, "subjects": {_node_key(s) for s in mine},
            "dangling": {_node_key(s) for s in dangling}, "query": query, "query_marks": query_marks,
            "warnings": [m for f in files for m in loaded.warnings.get(f, ())]}


def _queries(loaded):
    """Whether any node of `loaded` is a kl:Query."""
    from rdflib import URIRef
    return next(loaded.triples.subjects(_rdf_type(), URIRef(QUERY_CLASSES[0])), None) is not None


def _model_alone(loaded):
    """_split of files without a query: all of them are the model part, and their facts that part's.

    Why: a named query first asks for its robot's root frame (kinlog/pipeline.py root_frame), from the
    model files alone; kept as a model part, the query's own translation then loads and flattens only
    the query files over it (_with_model) instead of the robot a second time (half a second of a
    6-DoF arm's cold synthesis of 2.8 s). flatten_part of every node is flatten's fact base (the same
    loops over the same nodes); the model part's conditions (no kl:Query, its acceleration rows last)
    hold or merge refuses the union later, which is then translated whole."""
    from kinlog.translator.facts import flatten_part
    mine = {t[0] for t in loaded.origin}       # every subject (flatten_part's own default)
    fb, marks, read = flatten_part(loaded, mine)
    return fb, _model_part(loaded, list(loaded.files), fb, marks, mine, read - mine)


def _read_entry(entry, model=False):
    """(facts, warnings) of a facts entry, (facts, warnings, extra) of a model-facts one; None when absent
    or damaged (recomputed, not trusted)."""
    try:
        data = seal.read(entry)
        if data is None:
            return None
        doc = json.loads(data)
        if not model and "model" in doc:       # the query's part, over a model-facts entry
            if (doc["format"] != FORMAT or not re.fullmatch("[0-9a-f]{64}", doc["model"])
                    or not all(type(f) is str for f in doc["files"])):
                return None
            part = _read_entry(kpaths.cache_dir("model-facts") / doc["model"], model=True)
            if part is None:
                return None
            qfb, _ = _decode(doc["query"])
            marks = doc["query"]["marks"]
            if not (len(marks) == 2 and all(type(m) is int for m in marks)):
                return None
            facts = merge(part[0], tuple(part[2]["marks"]), qfb, tuple(marks), doc["files"])
            return None if facts is None else (facts, list(doc["warnings"]))
        facts, caught = _decode(doc)
        if not model:
            return facts, caught
        marks, strings = doc["marks"], doc["strings"]
        if not (len(marks) == 2 and all(type(m) is int for m in marks)):
            return None
        subjects, dangling = ([strings[i] for i in doc[k] if type(i) is int and i >= 0] for k in NODE_LISTS)
        if len(subjects) != len(doc["subjects"]) or len(dangling) != len(doc["dangling"]):
            return None
        return facts, caught, {"marks": marks, "subjects": subjects, "dangling": dangling}
    except (OSError, ValueError, KeyError, TypeError, IndexError, AttributeError):
        return None


# Entries name every string once (a 1000-joint robot's facts repeat their files, graphs and node IRIs
# tens of thousands of times): a fact is [predicate, arguments, file, graph, id, property] of positions
# in "strings"; an argument is a string's position, -1 - position for a constant, [n] for an integer.
FORMAT = 2
NODE_LISTS = ("subjects", "dangling")      # a model-facts entry's node keys, also positions in "strings"


def _encode(facts, caught, extra=None):
    strings, index = [], {}

    def ix(x):
        at = index.get(x)
        if at is None:
            at = index[x] = len(strings)
            strings.append(x)
        return at

    def arg(a):
        if isinstance(a, Const):
            return -1 - ix(str(a))
        if type(a) is int:
            return [a]
        return ix(a)
    rows = [[ix(f.pred), [arg(a) for a in f.args], ix(src.file), ix(src.graph), ix(src.id), ix(src.property)]
            for f, src in facts.facts.items()]
    nodes = {k: [ix(n) for n in v] for k, v in (extra or {}).items() if k in NODE_LISTS}
    return {"format": FORMAT, "warnings": caught, "files": facts.files, "numbers": facts.numbers,
            "facts": rows, **(extra or {}), **nodes, "strings": strings}


def _decode(doc):
    if doc["format"] != FORMAT:
        raise ValueError("another format")
    strings = doc["strings"]
    if not all(type(x) is str for x in strings):
        raise TypeError("strings")
    consts = {}

    def arg(a):
        if type(a) is int:
            if a >= 0:
                return strings[a]
            c = consts.get(a)
            if c is None:
                c = consts[a] = Const(strings[-1 - a])
            return c
        if type(a) is list and len(a) == 1 and type(a[0]) is int:
            return a[0]
        raise TypeError("argument")
    fb = FactBase(files=list(doc["files"]), numbers=doc["numbers"])
    facts = fb.facts
    new = object.__new__
    # Fact and Source are frozen dataclasses: filled in directly, as their own __init__ would (a third
    # of the decoding time of a 1000-joint robot's 31,000 facts went to their __init__)
    for pred, args, file, graph, node, prop in doc["facts"]:
        try:
            if min(args, default=0) < 0:
                raise TypeError
            values = tuple([strings[a] for a in args])
        except TypeError:
            values = tuple([arg(a) for a in args])
        f = new(Fact)
        f.__dict__.update(pred=strings[pred], args=values)
        src = new(Source)
        src.__dict__.update(file=strings[file], graph=strings[graph], id=strings[node], property=strings[prop])
        facts[f] = src
    if not isinstance(fb.numbers, dict) or not all(type(f) is str for f in fb.files):
        raise TypeError("numbers")
    return fb, list(doc["warnings"])


def translate(paths, extra_context_map=None, validate_models=True):
    """Load (PyLD, offline contexts), validate (SHACL) and flatten: (the loaded graph, the fact base)."""
    loaded, facts, _model = _translate(paths, extra_context_map, validate_models)
    return loaded, facts


def _translate(paths, extra_context_map=None, validate_models=True):
    """translate, and the model's part of the facts when the query splits off (_split)."""
    loaded = load(paths, extra_context_map)
    if validate_models:
        validated(loaded)
    facts, model = _split(loaded)
    return loaded, facts, model
