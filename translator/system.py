"""Systems of robots: instances of robot models composed into one model before flattening.

    spec = System([Instance("left", files, Mounting(...)), ...], grasps=[Grasp(...)], name="dual")
    files, origins = compose(spec, out_dir, hooks)

An instance is a robot model (its JSON-LD files, imported first when it is a URDF, xacro or MJCF
description), a prefix and a mounting: a parent frame (of another instance, "PREFIX/FRAME", or the
world) and a pose, fixed or floating (a free flyer). Composing rewrites every IRI of an instance by
its prefix,

    <ns><rest>  ->  <ns><prefix>/<rest>

where ns is the longest namespace (up to a '/' or '#') all of the instance's nodes share. Its nodes
and every IRI under ns are rewritten; vocabulary (predicates, classes, units) is not. So the same files
give disjoint robots, and the rules see one ordinary model. Each model file becomes one expanded
JSON-LD file holding the same triples, renamed (deterministic: byte-identical for the same input); a
system file adds the world frame (the query's root), gravity, one mounting per instance and the
grasps, and records each instance (kl:RobotInstance: kl:prefix, kl:namespace, kl:rank) so that names
stay readable: the instance's own names with its prefix, `left/joint1` (C: `left_joint1`).

An instance's own mounting gravity (an AccelerationTwistCoordinate, e.g. a URDF import's or Gen3's
mounting-upright) is left out: in a system, gravity is the system's, in the world's axes. Query nodes
in an instance's files are left out too: an instance is a model.

A grasp holds a frame of an object instance to a frame of an end effector: kl:Weld (the frames stay
together, six constraints) or kl:PointContact (their origins do, three). It is no joint and never a
tree edge: the loop rules (rules/loops.lp) make it a cut, whose constraints close the chain.

Problems are ModelErrors naming the system file and the instance's @id (or the API's or CLI's words
for it): two instances with one prefix, a mounting on an unknown instance or frame, a cycle of
mountings, a grasp on an unknown frame.
"""
import json
import math
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import unquote, urlparse

from kinlog.base.errors import KinlogWarning, ModelError
from kinlog.translator.vocab import CR, KINLOG_CONTEXTS, NAMESPACES

PREFIX = re.compile(r"[A-Za-z][A-Za-z0-9_]*")
KL = NAMESPACES["KL"]
RDF_TYPE = "http://www.w3.org/1999/02/22-rdf-syntax-ns#type"
XSD_STRING = "http://www.w3.org/2001/XMLSchema#string"
GEOM = NAMESPACES["GEOM"]
GEOM_COORD = NAMESPACES["GEOM_COORD"]
GEOM_REL = NAMESPACES["GEOM_REL"]
# classes of the nodes an instance leaves out: its own gravity, and queries
LEFT_OUT = {GEOM_COORD + "AccelerationTwistCoordinate", GEOM_REL + "AccelerationTwist",
            KL + "Query", KL + "Policy"}
VOCABULARY = (CR, KL, "http://qudt.org/", "http://www.w3.org/", "https://w3id.org/kinlog/shapes#")
GRASP_KINDS = {"weld": "Weld", "point": "PointContact", "point_contact": "PointContact"}
DEFAULT_BASE = "https://w3id.org/kinlog/systems/"


@dataclass(frozen=True)
class Mounting:
    """Where an instance's root frame is: parent "PREFIX/FRAME" (None: the world), the pose of the
    root frame w.r.t. the parent (R rows, p; identity by default), fixed or floating (a free flyer
    whose configuration is that pose's change)."""
    parent: str = None
    R: tuple = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    p: tuple = (0.0, 0.0, 0.0)
    floating: bool = False


@dataclass(frozen=True)
class Instance:
    """A robot model (its files) under a prefix, mounted. `where`: how the user named it, for messages
    (file and @id of a system file, or the API's/CLI's own words)."""
    prefix: str
    models: tuple
    mounting: Mounting = Mounting()
    where: tuple = (None, None)


@dataclass(frozen=True)
class Grasp:
    """kind "weld" | "point": the object frame "PREFIX/FRAME" held by the end-effector frame."""
    kind: str
    end_effector: str
    object_frame: str
    name: str = None
    where: tuple = (None, None)


@dataclass(frozen=True)
class System:
    instances: tuple
    grasps: tuple = ()
    name: str = "system"
    gravity: tuple = (0.0, 0.0, -9.81)
    iri: str = None                 # the system's own IRI (a system file's node); default from the name
    where: tuple = (None, None)

    @property
    def base(self):
        return (self.iri.rstrip("/#") + "/") if self.iri else f"{DEFAULT_BASE}{self.name}/"


@dataclass
class Hooks:
    """What composing needs from the layers above the translator (kinlog/pipeline.py):
      model_files(models, out_dir) -> JSON-LD files (an importer for URDF, xacro, MJCF);
      root_frame(files) -> the model's root frame IRI (the rules decide);
      frame_iri(files, name) -> the frame IRI a name means in that model (a QueryError if none)."""
    model_files: object
    root_frame: object
    frame_iri: object
    context_map: dict = field(default_factory=dict)


# -- poses ---------------------------------------------------------------------------------------------

def rpy_matrix(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll), URDF's <origin rpy>, as rows."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    return ((cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
            (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
            (-sp, cp * sr, cp * cr))


def pose(value, what):
    """(R rows, p) of a pose given as None (identity), [x, y, z, roll, pitch, yaw] (m, rad) or a 4x4
    homogeneous matrix (nested sequences or an array); `what` names it in errors."""
    if value is None:
        return Mounting().R, Mounting().p
    try:
        rows = [list(r) for r in value] if _nested(value) else list(value)
    except TypeError:
        raise ModelError(None, None, f"{what}: a pose is [x, y, z, roll, pitch, yaw] or a 4x4 matrix, "
                                     f"not {value!r}") from None
    if rows and isinstance(rows[0], list):
        if len(rows) != 4 or any(len(r) != 4 for r in rows):
            raise ModelError(None, None, f"{what}: a pose matrix is 4x4, not {len(rows)}x{len(rows[0])}")
        m = [[_number(x, what) for x in r] for r in rows]
        if m[3] != [0.0, 0.0, 0.0, 1.0]:
            raise ModelError(None, None, f"{what}: a pose matrix's last row is [0, 0, 0, 1], not {m[3]}")
        R = tuple(tuple(r[:3]) for r in m[:3])
        if not _is_rotation(R):
            raise ModelError(None, None, f"{what}: the pose matrix's 3x3 block is not a rotation "
                                         "(orthonormal, determinant 1)")
        return R, tuple(r[3] for r in m[:3])
    if len(rows) != 6:
        raise ModelError(None, None, f"{what}: a pose is 6 numbers x, y, z, roll, pitch, yaw (m, rad), "
                                     f"not {len(rows)}")
    x = [_number(v, what) for v in rows]
    return rpy_matrix(*x[3:]), tuple(x[:3])


def _nested(value):
    try:
        return len(value) > 0 and hasattr(value[0], "__len__") and not isinstance(value[0], str)
    except TypeError:
        return False


def _number(x, what):
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise ModelError(None, None, f"{what}: {x!r} is not a number") from None
    if not math.isfinite(v):
        raise ModelError(None, None, f"{what}: {x!r} is not a finite number")
    return v


def _is_rotation(R, tol=1e-9):
    for i in range(3):
        for j in range(3):
            d = sum(R[k][i] * R[k][j] for k in range(3))
            if abs(d - (1.0 if i == j else 0.0)) > tol:
                return False
    det = (R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) - R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0])
           + R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]))
    return det > 0


# -- checks --------------------------------------------------------------------------------------------

def check(spec):
    """The system's own problems, before any model is read: prefixes, mountings by instance, grasps."""
    seen = {}
    for inst in spec.instances:
        file, node = inst.where
        if not isinstance(inst.prefix, str) or not PREFIX.fullmatch(inst.prefix):
            raise ModelError(file, node, f"instance prefix {inst.prefix!r}: a prefix is a letter, then letters, "
                                         "digits or '_' (it starts the instance's names, PREFIX/joint)")
        if inst.prefix == "world":
            raise ModelError(file, node, "instance prefix 'world' names the system's world frame; choose another")
        if inst.prefix in seen:
            other = seen[inst.prefix].where
            raise ModelError(file, node, f"two instances have the prefix '{inst.prefix}'"
                             + (f" (also {other[1] or other[0]})" if other != inst.where and any(other) else "")
                             + "; every instance needs its own")
        seen[inst.prefix] = inst
        if not inst.models:
            raise ModelError(file, node, f"instance '{inst.prefix}' names no model files")
    parent = {}
    for inst in spec.instances:
        file, node = inst.where
        if inst.mounting.parent in (None, "world"):
            continue
        p, _sep, frame = inst.mounting.parent.partition("/")
        if p not in seen or not frame:
            known = ", ".join(["world"] + list(seen))
            raise ModelError(file, node, f"instance '{inst.prefix}' is mounted on '{inst.mounting.parent}', "
                                         f"which is no frame of an instance (PREFIX/FRAME; instances: {known})")
        if p == inst.prefix:
            raise ModelError(file, node, f"instance '{inst.prefix}' is mounted on its own frame '{frame}'")
        parent[inst.prefix] = p
    for start in parent:                 # a cycle of mountings leaves its instances hanging on nothing
        path, at = [start], start
        while at in parent:
            at = parent[at]
            if at in path:
                cycle = path[path.index(at):] + [at]
                file, node = seen[start].where
                raise ModelError(file, node, "the mountings form a cycle (" + " -> ".join(cycle)
                                 + "): each instance is mounted on the next, so none is mounted on the world")
            path.append(at)
    names = set()
    for g in spec.grasps:
        file, node = g.where
        if g.kind not in GRASP_KINDS:
            raise ModelError(file, node, f"grasp kind {g.kind!r}: known kinds are weld and point")
        for role, frame in (("end effector", g.end_effector), ("object frame", g.object_frame)):
            p, _sep, rest = str(frame).partition("/")
            if p not in seen or not rest:
                raise ModelError(file, node, f"grasp {role} '{frame}' is no frame of an instance (PREFIX/FRAME; "
                                             f"instances: {', '.join(seen)})")
        if g.end_effector.partition("/")[0] == g.object_frame.partition("/")[0]:
            raise ModelError(file, node, f"grasp holds '{g.object_frame}' by '{g.end_effector}', two frames of one "
                                         "instance; a grasp joins two instances")
        name = grasp_name(g)
        if not PREFIX.fullmatch(name):
            raise ModelError(file, node, f"grasp name {name!r}: a letter, then letters, digits or '_'")
        if name in names:
            raise ModelError(file, node, f"two grasps are named '{name}'; name them (the grasp's wrench output "
                                         "is named after it)")
        names.add(name)


def grasp_name(g):
    """A grasp's name: its own, or its end effector's instance prefix."""
    return g.name or g.end_effector.partition("/")[0]


# -- one instance's RDF, renamed ------------------------------------------------------------------------

def _rdf(path, cmap):
    """(terms, rows, warnings) of one model file as the loader expands it (translator/load.py), from the
    RDF cache when it has the file."""
    from kinlog.translator.cache import RdfCache
    from kinlog.translator.contexts import context_map
    from kinlog.translator.load import _expand
    cache = RdfCache(context_map(cmap))
    hit = cache.get(path)
    if hit is not None:
        return hit
    terms, rows, caught, deps = _expand(Path(path), context_map(cmap))
    cache.put(path, terms, rows, caught, deps)
    return terms, rows, caught


# The frame names an importer writes (translator/facts.py FRAME_NAMES): in a system, an instance's frame
# "name" is "PREFIX/name", as its joints are (Pinocchio's appendModel keeps both models' names; a system's
# two arms would otherwise share every frame name).
FRAME_NAME_PROPERTIES = tuple(KL + p for p in (
    "body-frame-name", "joint-frame-name", "fixed-joint-frame-name", "op-frame-name"))


class _Renamed:
    """One instance's files, read and renamed: the rename of an IRI, its nodes, frames and origins."""

    def __init__(self, inst, files, cmap):
        self.inst, self.files = inst, [Path(f) for f in files]
        self.rdf = [_rdf(f, cmap) for f in self.files]
        left_out = set()
        for terms, rows, _w in self.rdf:
            for _g, s, p, o in rows:
                if terms[p] == RDF_TYPE and terms[o] in LEFT_OUT:
                    left_out.add(_key(terms[s]))
        self.left_out = left_out
        subjects = set()
        for terms, rows, _w in self.rdf:
            subjects |= {terms[s] for _g, s, _p, _o in rows if type(terms[s]) is str and terms[s] not in left_out}
        self.subjects = subjects
        base = _common_namespace(sorted(subjects))
        self.base = base
        self.namespace = (base + inst.prefix + "/") if base else f"urn:kinlog:instance:{inst.prefix}/"

    def rename(self, iri):
        if type(iri) is not str or iri.startswith(VOCABULARY):
            return iri
        if iri in self.subjects or (self.base and iri.startswith(self.base)):
            return self.namespace + (iri[len(self.base):] if self.base else iri)
        return iri

    def triples(self, k):
        """The renamed (graph, s, p, o) of file k, compact terms (translator/load.py _compact)."""
        terms, rows, _w = self.rdf[k]
        for g, s, p, o in rows:
            S = terms[s]
            if _key(S) in self.left_out:
                continue
            P, O = terms[p], terms[o]
            if P in FRAME_NAME_PROPERTIES and type(O) is not str and O[0] == "l":
                O = ["l", f"{self.inst.prefix}/{O[1]}", O[2], O[3]]     # Pinocchio's frame names: PREFIX/name
            yield (self.rename(terms[g]) if terms[g] is not None else None, self.rename(S), P,
                   O if P == RDF_TYPE else self.rename(O))

    def objects(self, s, p):
        """The original objects of (s, p), over the instance's files."""
        out = []
        for terms, rows, _w in self.rdf:
            out += [terms[o] for _g, si, pi, o in rows if terms[si] == s and terms[pi] == p]
        return out


def _key(t):
    return t if type(t) is str else tuple(t)


def _common_namespace(iris):
    """The longest prefix, up to and including a '/' or '#', that every IRI shares ('' when it would not
    reach past the scheme and authority)."""
    if not iris:
        return ""
    lo, hi = iris[0], iris[-1]          # sorted: the common prefix of all is that of the extremes
    n = 0
    while n < min(len(lo), len(hi)) and lo[n] == hi[n]:
        n += 1
    base = lo[:n]
    cut = max(base.rfind("/"), base.rfind("#"))
    base = base[:cut + 1] if cut >= 0 else ""
    u = urlparse(base)
    if not u.scheme or (u.netloc and len(base) <= len(f"{u.scheme}://{u.netloc}/")):
        return ""
    return base


def _value(t):
    """A compact term as an expanded JSON-LD value object."""
    if type(t) is str:
        return {"@id": t}
    if t[0] == "b":
        return {"@id": t[1]}
    _l, value, datatype, lang = t
    if lang:
        return {"@value": value, "@language": lang}
    if datatype and datatype != XSD_STRING:
        return {"@value": value, "@type": datatype}
    return {"@value": value}


def _node_id(t):
    return t if type(t) is str else t[1]


def expanded_document(quads):
    """An expanded JSON-LD document (no context) of compact (graph, s, p, o) quads: default-graph nodes
    at the top, each named graph as {"@id": name, "@graph": [...]}; sorted, so the same quads print the
    same bytes."""
    graphs = {}
    for g, s, p, o in quads:
        node = graphs.setdefault(g, {}).setdefault(_node_id(s), {})
        if p == RDF_TYPE and type(o) is str:
            node.setdefault("@type", set()).add(o)
        else:
            node.setdefault(p, {})[json.dumps(_value(o), sort_keys=True)] = _value(o)

    def nodes(g):
        out = []
        for sid in sorted(graphs[g]):
            props = graphs[g][sid]
            n = {"@id": sid}
            if "@type" in props:
                n["@type"] = sorted(props["@type"])
            for p in sorted(k for k in props if k != "@type"):
                n[p] = [props[p][k] for k in sorted(props[p])]
            out.append(n)
        return out
    doc = nodes(None) if None in graphs else []
    for g in sorted(k for k in graphs if k is not None):
        doc.append({"@id": _node_id(g), "@graph": nodes(g)})
    return doc


# -- composing ------------------------------------------------------------------------------------------

def compose(spec, out_dir, hooks):
    """Write the system's model files into out_dir: one renamed file per model file of each instance,
    then the system file. Returns (files, origins {written file: the file it came from})."""
    check(spec)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    renamed, files, origins, imported, warned = {}, [], {}, {}, set()
    for inst in spec.instances:
        key = tuple(str(Path(m).resolve()) for m in inst.models)
        if key not in imported:       # a model instanced again is imported (and its root found) once
            imported[key] = hooks.model_files([Path(m) for m in inst.models],
                                              out_dir / "_imports" / f"{len(imported):02d}")
        src = imported[key]
        r = renamed[inst.prefix] = _Renamed(inst, src, hooks.context_map)
        for w in sorted({m for _t, _r, caught in r.rdf for m in caught} - warned):    # once per model file
            warnings.warn(KinlogWarning(w), stacklevel=2)
            warned.add(w)
        for k, f in enumerate(r.files):
            out = out_dir / inst.prefix / f"{k:02d}-{f.stem}.jsonld"
            out.parent.mkdir(parents=True, exist_ok=True)
            out.write_text(json.dumps(expanded_document(r.triples(k)), indent=1, sort_keys=True) + "\n")
            files.append(out)
            origins[str(out)] = str(inst.models[0]) if len(inst.models) == 1 else str(f)
    _disjoint(renamed)
    system_file = out_dir / "system.jsonld"
    system_file.write_text(json.dumps(system_document(spec, renamed, hooks), indent=1, sort_keys=True) + "\n")
    files.append(system_file)
    if spec.where[0]:
        origins[str(system_file)] = str(spec.where[0])
    return files, origins


def _disjoint(renamed):
    owner = {}
    for prefix, r in renamed.items():
        for s in r.subjects:
            n = r.rename(s)
            if n in owner and owner[n] != prefix:
                file, node = r.inst.where
                raise ModelError(file, node, f"instances '{owner[n]}' and '{prefix}' both have the node <{n}> "
                                             "after renaming; give them prefixes that are not path segments of "
                                             "each other's IRIs")
            owner[n] = prefix


def _frame(renamed, spec_where, name, hooks, what):
    """The renamed IRI of frame "PREFIX/FRAME" (an instance's frame by the name its model gives it)."""
    from kinlog.base.errors import QueryError
    prefix, _sep, rest = name.partition("/")
    r = renamed[prefix]
    try:
        iri = hooks.frame_iri(r.files, rest)
    except QueryError as e:
        file, node = spec_where
        raise ModelError(file, node, f"{what} '{name}': instance '{prefix}' has no frame '{rest}' ({e})") from None
    return r.rename(iri)


def _origin(r, frame):
    """The renamed origin point of an instance's frame (original IRI `frame`)."""
    origins = [o for o in r.objects(frame, GEOM + "origin") if type(o) is str]
    if len(origins) != 1:
        file, node = r.inst.where
        raise ModelError(file, node, f"instance '{r.inst.prefix}': its root frame <{frame}> has "
                                     f"{len(origins)} origin points; a floating mounting needs exactly one")
    return r.rename(origins[0])


def _pose_nodes(iri, of, wrt, R, p):
    cols = [[R[i][j] for i in range(3)] for j in range(3)]
    return [{"@id": iri, "@type": "Pose", "of": of, "with-respect-to": wrt},
            {"@id": iri + "-coord", "@type": ["PoseReference", "PoseCoordinate", "DirectionCosineXYZ", "VectorXYZ"],
             "of-pose": iri, "as-seen-by": wrt,
             "direction-cosine-x": cols[0], "direction-cosine-y": cols[1], "direction-cosine-z": cols[2],
             "x": p[0], "y": p[1], "z": p[2]}]


def system_document(spec, renamed, hooks):
    """The system's own nodes (kinlog vocabulary, compact JSON-LD): the world frame, gravity, each
    instance's record and mounting, the grasps."""
    base = spec.base
    world = base + "world"
    graph = [
        {"@id": world + "/origin", "@type": "Point"},
        {"@id": world, "@type": "Frame", "origin": world + "/origin"},
        {"@id": world + "/body", "@type": ["SimplicialComplex", "RigidBody"], "simplices": [world, world + "/origin"]},
        {"@id": world + "/gravity", "@type": ["AccelerationReference", "AccelerationTwistCoordinate"],
         "as-seen-by": world, "angular-acceleration": [0.0, 0.0, 0.0],
         "linear-acceleration": [-float(g) + 0.0 for g in spec.gravity]},
    ]
    system = {"@id": base + "system", "@type": "System", "instances": []}
    for rank, inst in enumerate(spec.instances):
        r = renamed[inst.prefix]
        ns = r.namespace
        node = {"@id": ns + "kinlog-instance", "@type": "RobotInstance", "prefix": inst.prefix,
                "namespace": ns, "rank": rank}
        graph.append(node)
        system["instances"].append(node["@id"])
        m = inst.mounting
        parent = world if m.parent in (None, "world") else \
            _frame(renamed, inst.where, m.parent, hooks, f"instance '{inst.prefix}' is mounted on")
        root_original = hooks.root_frame(r.files)
        root = r.rename(root_original)
        if not m.floating:
            graph += _pose_nodes(ns + "kinlog-mounting/pose", root, parent, m.R, m.p)
            continue
        mount = ns + "kinlog-mounting/frame"
        graph += [{"@id": mount + "/origin", "@type": "Point"},
                  {"@id": mount, "@type": "Frame", "origin": mount + "/origin"},
                  {"@id": ns + "kinlog-mounting/body", "@type": ["SimplicialComplex", "RigidBody"],
                   "simplices": [mount, mount + "/origin"]}]
        graph += _pose_nodes(ns + "kinlog-mounting/pose", mount, parent, m.R, m.p)
        joint = ns + "root_joint"       # named as Pinocchio names a free flyer
        graph += [{"@id": joint, "@type": ["Joint", "FreeFlyerJoint"], "between-attachments": [mount, root],
                   "origin-offset": joint + "/offset"},
                  {"@id": joint + "/offset", "@type": "Position", "of": _origin(r, root_original),
                   "with-respect-to": mount + "/origin"}]
        if joint in {r.rename(s) for s in r.subjects}:
            file, node_id = inst.where
            raise ModelError(file, node_id, f"instance '{inst.prefix}' has a node <{joint}> of its own; a floating "
                                            "mounting names its free flyer so")
    grasps = []
    for g in spec.grasps:
        iri = base + "grasp/" + grasp_name(g)
        grasps.append({"@id": iri, "@type": "Grasp", "grasp-kind": GRASP_KINDS[g.kind],
                       "end-effector": g.end_effector, "object-frame": g.object_frame,
                       "end-effector-attachment": _frame(renamed, g.where, g.end_effector, hooks, "grasp end effector"),
                       "object-attachment": _frame(renamed, g.where, g.object_frame, hooks, "grasp object frame")})
    if grasps:
        system["grasps"] = [g["@id"] for g in grasps]
    ctx = [KINLOG_CONTEXTS + f for f in ("geometry.jsonld", "kinematic-chain.jsonld", "system.jsonld")]
    return {"@context": ctx, "@id": base + "model", "@graph": [system] + graph + grasps}


def scoped_name(name, iris, instances):
    """(the IRIs a name can mean, the name to look for among them): in a composed system (instances:
    the fact table robot_instance(I, prefix, namespace, rank)), "PREFIX/NAME" is NAME among the IRIs of
    instance PREFIX; any other name is looked for among all of them."""
    prefix, sep, rest = str(name).partition("/")
    for _i, p, ns, _rank in instances:
        if sep and rest and p == prefix:
            return [i for i in iris if i.startswith(ns)], rest
    return iris, name


# -- a system file --------------------------------------------------------------------------------------

def is_system_file(path):
    """Whether a JSON-LD file describes a system (a kl:System node): a cheap look at the text first."""
    p = Path(path)
    try:
        if p.suffix.lower() not in (".jsonld", ".json") or "System" not in p.read_text(encoding="utf-8",
                                                                                         errors="replace"):
            return False
    except OSError:
        return False
    from kinlog.translator.cache import load
    loaded = load([p])
    from rdflib import RDF, URIRef
    return any(True for _ in loaded.triples.subjects(RDF.type, URIRef(KL + "System")))


def read_system_file(path, context_map=None, validate_models=True):
    """The System a JSON-LD file describes (kl:System, metamodels/system.jsonld), validated by
    metamodels/system.shacl.ttl; model files relative to the system file."""
    from rdflib import RDF, Literal, URIRef
    from rdflib.collection import Collection
    from kinlog.translator.cache import load, validated
    path = Path(path).resolve()
    loaded = load([path], context_map)
    if validate_models:
        validated(loaded)
    g = loaded.triples
    kl = lambda t: URIRef(KL + t)        # noqa: E731
    systems = sorted(set(g.subjects(RDF.type, kl("System"))), key=str)
    if len(systems) != 1:
        raise ModelError(path, None, f"a system file describes exactly one kl:System, this one {len(systems)}")
    s = systems[0]

    def one(node, p):
        vals = sorted(set(g.objects(node, p)), key=str)
        return vals[0] if vals else None

    def numbers(node, p, n, what):
        head = one(node, p)
        if head is None:
            return None
        items = list(Collection(g, head)) if not isinstance(head, Literal) else [head]
        if len(items) != n:
            raise ModelError(path, str(node), f"{what} is {n} numbers, not {len(items)}")
        return [_number(str(x), f"{path}: <{node}>: {what}") for x in items]
    head = one(s, kl("instances"))
    nodes = list(Collection(g, head)) if head is not None else []
    instances = []
    for node in nodes:
        where = (str(path), str(node))
        models = []
        for m in sorted(set(g.objects(node, kl("model"))), key=str):
            u = urlparse(str(m))
            if u.scheme != "file":
                raise ModelError(path, str(node), f"model <{m}> is not a file (kl:model names files, relative to "
                                                  "the system file)")
            f = Path(unquote(u.path))
            if not f.is_file():
                raise ModelError(path, str(node), f"model file {f} does not exist")
            models.append(f)
        xyzrpy = numbers(node, kl("mounting-pose"), 6, "kl:mounting-pose [x, y, z, roll, pitch, yaw]")
        R, p = pose(xyzrpy, f"{path}: <{node}>: kl:mounting-pose")
        parent = one(node, kl("mounted-on"))
        floating = one(node, kl("mounting")) == kl("Floating")
        prefix = one(node, kl("prefix"))
        instances.append(Instance(str(prefix) if prefix is not None else None, tuple(models),
                                  Mounting(str(parent) if parent is not None else None, R, p, floating), where))
    grasps = []
    for node in sorted(set(g.objects(s, kl("grasps"))), key=str):
        kind = {kl("Weld"): "weld", kl("PointContact"): "point"}.get(one(node, kl("grasp-kind")))
        name = str(node).rstrip("/#").rsplit("/", 1)[-1].rsplit("#", 1)[-1]
        grasps.append(Grasp(kind, str(one(node, kl("end-effector"))), str(one(node, kl("object-frame"))),
                            name=re.sub(r"[^A-Za-z0-9_]", "_", name), where=(str(path), str(node))))
    gravity = numbers(s, kl("gravity"), 3, "kl:gravity [gx, gy, gz]")
    return System(tuple(instances), tuple(grasps), name=path.stem.split(".")[0],
                  gravity=tuple(gravity) if gravity else System.gravity, iri=str(s), where=(str(path), str(s)))
