"""URDF -> JSON-LD in the kinlog vocabulary (comp-rob2b + kl).

    import_urdf(path, out_dir, base_iri=None) -> [Path, ...]

writes `<out_dir>/<name>.jsonld` (the whole robot: geometry, kinematic chain, dynamics and the
mounting, as one named graph `<base>model`) and `<out_dir>/queries/<name>-<solver>.jsonld` for
FPK, FVK, FAK, RNEA and ABA (root = the root link's frame; RNEA and ABA use the base
acceleration [0, 0, 9.81] (gravity along -z) as seen by it).  Only the standard library is used.
The output is deterministic (byte-identical for the same input and base IRI); files are written
to a temporary directory and moved into place only when everything succeeded.

Mapping (IRIs relative to the base, `rob:` below; URDF names are percent-encoded):

  link L        body rob:link/L (geom:RigidBody; simplices = every point, frame, vector of it)
                frame rob:link/L/root (the URDF link frame), origin rob:link/L/root/origin;
                kl:body-frame-name "L" (Pinocchio's BODY frame L is this frame)
                if L has an <inertial> with mass > 0: COM point rob:link/L/com, its position
                rob:link/L/com/position w.r.t. the root origin with coordinate .../position-coord
                (seen by the root frame), the inertia rob:link/L/inertia (about the COM, of-body L)
                and its coordinate rob:link/L/inertia-coord, seen by the ROOT frame: a rotated
                inertial frame (<inertial><origin rpy>) is applied to the inertia tensor,
                I_link = R I R^T, so no inertial frame appears in the output.  Links without an
                inertial, or with mass 0 and no rotational inertia, get no COM/inertia; a link with
                mass 0 but a rotational inertia keeps it (as Pinocchio does, which merges it into
                the parent through fixed joints); translator/inertia.py reports it.
  joint J (P -> C)
                frame rob:link/P/joint/J on body P, its pose rob:link/P/joint/J/pose w.r.t.
                rob:link/P/root with coordinate .../pose-coord = the URDF <origin> (xyz, rpy)
                (the joint's placement: reachable by this IRI, no name of Pinocchio's);
                rob:link/C/root gets kl:joint-frame-name "J" (kl:fixed-joint-frame-name for a
                fixed joint): Pinocchio's JOINT (FIXED_JOINT) frame J is on the child side;
                revolute/continuous -> rob:joint/J a kc:Joint, kc:RevoluteJoint (continuous also
                kl:continuous true: q holds its cos and sin, rules/joints.lp); prismatic -> kc:PrismaticJoint; between-attachments
                {rob:link/P/joint/J, rob:link/C/root}; origin-offset rob:joint/J/offset (Position of
                rob:link/C/root/origin w.r.t. rob:link/P/joint/J/origin: q moves C w.r.t. P);
                common-axis rob:joint/J/common-axis (LineCollinearity) of
                  +x/+y/+z:  the frame axes rob:link/P/joint/J/vector-z and rob:link/C/root/vector-z
                  otherwise: free vectors rob:link/P/joint/J/axis and rob:link/C/root/axis with
                             direction coordinates .../axis-coord (kl:of-vector, seen by the frame
                             the vector belongs to; the unit axis, normalised from the URDF);
                limits kl:lower-limit, kl:upper-limit (not for continuous), kl:velocity-limit,
                kl:effort-limit; <mimic> -> kl:mimics rob:joint/M, kl:mimic-multiplier,
                kl:mimic-offset. By default information only: the joint stays independent, as
                Pinocchio's buildModelFromUrdf(..., mimic=False), and a <mimic> naming no movable
                joint of the robot is dropped with a KinlogWarning naming it. With mimic=True (as
                Pinocchio's mimic=True) also kl:mimic-coupled true: the joint follows its leader
                (q = k q_leader + o, rules/mimic.lp) and has no coordinates of its own; a leader that
                is missing, fixed, floating or a mimic joint itself is an error.
                fixed -> no joint: rob:joint/J/pose, the identity pose of rob:link/C/root w.r.t.
                rob:link/P/joint/J (frames of two bodies: a rigid connection).
                floating -> kl:FreeFlyerJoint between the same attachments, with the same origin
                offset and no axis or limits (six DoF; Pinocchio's JointModelFreeFlyer layout).
                planar -> error. A floating base for the root link is not written here: ask for
                one (API floating_base=True, translator/floating_base.py), as Pinocchio adds its
                free flyer only when asked to.
  mounting      rob:mounting/base-acceleration-coord, an AccelerationTwistCoordinate seen by the
                root link's frame: angular [0, 0, 0], linear [0, 0, 9.81].

Errors are kinlog.errors.ModelError(file, IRI, message) when kinlog.errors exists, else
UrdfError (a ValueError with the same fields); the message names the link or joint.
"""
from __future__ import annotations

import json
import math
import os
import re
import shutil
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path
from urllib.parse import quote

try:  # the project's error type, when present
    from kinlog.base.errors import ModelError as _Base
except Exception:  # pragma: no cover - fallback for a standalone importer
    _Base = None

if _Base is not None:
    class UrdfError(_Base):
        """A URDF problem: file, IRI of the element, message naming the link/joint."""

        def __init__(self, file, node_id, message):
            super().__init__(file, node_id, message)
else:  # pragma: no cover
    class UrdfError(ValueError):
        def __init__(self, file, node_id, message):
            self.file, self.node_id, self.message = str(file), node_id, message
            super().__init__(f"{file}: <{node_id}>: {message}" if node_id else f"{file}: {message}")

CTX = "https://w3id.org/kinlog/metamodels/"
GRAVITY = [0.0, 0.0, 9.81]
SOLVERS = [("fpk", "FPK"), ("fvk", "FVK"), ("fak", "FAK"), ("rnea", "RNEA"), ("aba", "ABA")]
PRINCIPAL = {(1.0, 0.0, 0.0): "x", (0.0, 1.0, 0.0): "y", (0.0, 0.0, 1.0): "z"}
# the frame-name property of each of Pinocchio's frame types (pin.FrameType: BODY, JOINT, FIXED_JOINT, OP_FRAME)
FRAME_NAME = {"body": "body-frame-name", "joint": "joint-frame-name", "fixed_joint": "fixed-joint-frame-name",
              "op_frame": "op-frame-name"}


def _warn(message):
    import warnings
    try:
        from kinlog.base.errors import KinlogWarning as category
    except Exception:  # pragma: no cover
        category = UserWarning
    warnings.warn(category(message), stacklevel=4)


def _enc(name: str) -> str:
    return quote(name, safe="-._~")


class _Reader:
    def __init__(self, path: Path, base: str):
        self.path, self.base = path, base

    def err(self, what: str, name: str | None, message: str, iri: str | None = None):
        from kinlog.translator.iris import shown
        label = f"{what} '{shown(name)}'" if name is not None else what
        node = iri if iri is not None else (
            self.base + f"{what}/{_enc(name)}" if name is not None else None)
        return UrdfError(str(self.path), node, f"{label}: {message}")

    def floats(self, el, attr, n, what, name, default=None):
        raw = el.get(attr) if el is not None else None
        if raw is None:
            if default is None:
                raise self.err(what, name, f"<{el.tag if el is not None else '?'}> has no '{attr}' attribute")
            return list(default)
        parts = raw.split()
        if len(parts) != n:
            raise self.err(what, name, f"'{attr}'=\"{raw}\" must hold {n} number(s)")
        out = []
        for p in parts:
            try:
                v = float(p)
            except ValueError:
                raise self.err(what, name, f"'{attr}'=\"{raw}\" is not numeric") from None
            if not math.isfinite(v):
                raise self.err(what, name, f"'{attr}'=\"{raw}\" is not a finite number (NaN/INF)")
            out.append(v)
        return out

    def scalar(self, el, attr, what, name, default=None):
        return self.floats(el, attr, 1, what, name, None if default is None else [default])[0]


def _rpy_matrix(r, p, y):
    """URDF rpy: R = Rz(y) Ry(p) Rx(r), as a row-major 3x3 list."""
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def _clean(v: float) -> float:
    return 0.0 if v == 0.0 else v  # no -0.0 in the output


def _origin(rd, el, what, name):
    o = el.find("origin")
    xyz = rd.floats(o, "xyz", 3, what, name, [0.0, 0.0, 0.0]) if o is not None else [0.0, 0.0, 0.0]
    rpy = rd.floats(o, "rpy", 3, what, name, [0.0, 0.0, 0.0]) if o is not None else [0.0, 0.0, 0.0]
    return xyz, rpy


def _parse(path: Path, base_iri: str | None, mimic: bool = False):
    from kinlog.base.errors import ModelError
    from kinlog.translator.limits import check_imported_joints, read_input
    try:
        # parsed from memory in one piece: expat fed in chunks rescans a long token at each chunk
        root = ET.fromstring(read_input(path, "URDF"))
    except ET.ParseError as e:
        raise UrdfError(str(path), None, f"cannot read URDF: {e}") from None
    except ModelError as e:
        raise UrdfError(e.file, None, e.message) from None
    if root.tag != "robot":
        raise UrdfError(str(path), None, f"root element is <{root.tag}>, not <robot>")
    name = root.get("name")
    if not name:
        raise UrdfError(str(path), None, "<robot> has no name")
    base = base_iri or f"https://w3id.org/kinlog/robots/{_enc(name)}/"
    if not base.endswith(("/", "#")):
        base += "/"
    rd = _Reader(path, base)

    links, joints = {}, []
    for el in root.findall("link"):
        ln = el.get("name")
        if not ln:
            raise UrdfError(str(path), None, "a <link> has no name")
        if ln in links:
            raise rd.err("link", ln, "is defined twice")
        link = {"name": ln, "inertial": None}
        inert = el.find("inertial")
        if inert is not None:
            xyz, rpy = _origin(rd, inert, "link", ln)
            m = inert.find("mass")
            if m is None:
                raise rd.err("link", ln, "<inertial> has no <mass>")
            mass = rd.scalar(m, "value", "link", ln)
            if mass < 0:
                raise rd.err("link", ln, f"mass {mass} is negative")
            ie = inert.find("inertia")
            vals = {}
            for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
                vals[k] = rd.scalar(ie, k, "link", ln, 0.0) if ie is not None else 0.0
            link["inertial"] = (xyz, rpy, mass, vals)
        links[ln] = link

    check_imported_joints(str(path), len(root.findall("joint")))
    seen = set()
    for el in root.findall("joint"):
        jn = el.get("name")
        if not jn:
            raise UrdfError(str(path), None, "a <joint> has no name")
        if jn in seen:
            raise rd.err("joint", jn, "is defined twice")
        seen.add(jn)
        jt = el.get("type")
        if jt == "planar":
            raise rd.err("joint", jn, f"type '{jt}' is not supported (kinlog models chains of revolute, "
                         "continuous, prismatic, floating and fixed joints)")
        if jt not in ("revolute", "continuous", "prismatic", "fixed", "floating"):
            raise rd.err("joint", jn, f"unknown joint type '{jt}'")
        pe, ce = el.find("parent"), el.find("child")
        parent = pe.get("link") if pe is not None else None
        child = ce.get("link") if ce is not None else None
        if parent is None or child is None:
            raise rd.err("joint", jn, "needs <parent link=...> and <child link=...>")
        if parent not in links:
            raise rd.err("joint", jn, f"parent link '{parent}' is not defined")
        if child not in links:
            raise rd.err("joint", jn, f"child link '{child}' is not defined")
        if parent == child:
            raise rd.err("joint", jn, f"connects link '{parent}' to itself")
        xyz, rpy = _origin(rd, el, "joint", jn)
        j = {"name": jn, "type": jt, "parent": parent, "child": child, "xyz": xyz, "rpy": rpy}
        if jt not in ("fixed", "floating"):
            ax = rd.floats(el.find("axis"), "xyz", 3, "joint", jn, [1.0, 0.0, 0.0]) \
                if el.find("axis") is not None else [1.0, 0.0, 0.0]
            n = math.sqrt(sum(a * a for a in ax))
            if n < 1e-12:
                raise rd.err("joint", jn, "axis is the zero vector")
            j["axis"] = [_clean(a / n) for a in ax] if abs(n - 1.0) > 0.0 else [_clean(a) for a in ax]
            lim = el.find("limit")
            if lim is None and jt in ("revolute", "prismatic"):
                raise rd.err("joint", jn, f"a {jt} joint needs a <limit>")
            limits = {}
            if lim is not None:
                if jt != "continuous":
                    limits["lower-limit"] = rd.scalar(lim, "lower", "joint", jn, 0.0)
                    limits["upper-limit"] = rd.scalar(lim, "upper", "joint", jn, 0.0)
                if lim.get("velocity") is not None:
                    limits["velocity-limit"] = rd.scalar(lim, "velocity", "joint", jn)
                if lim.get("effort") is not None:
                    limits["effort-limit"] = rd.scalar(lim, "effort", "joint", jn)
            j["limits"] = limits
            mim = el.find("mimic")
            if mim is not None:
                j["mimic"] = (mim.get("joint"), rd.scalar(mim, "multiplier", "joint", jn, 1.0),
                              rd.scalar(mim, "offset", "joint", jn, 0.0))
        joints.append(j)

    names = {j["name"]: j for j in joints}
    for j in joints:
        if "mimic" not in j:
            continue
        leader = names.get(j["mimic"][0])
        if mimic:       # Pinocchio's mimic=True: the joint follows its leader, which must be there
            if leader is None or leader["type"] not in ("revolute", "continuous", "prismatic"):
                raise rd.err("joint", j["name"], f"<mimic> names joint '{j['mimic'][0]}', which is not a "
                             "revolute, continuous or prismatic joint of the robot (mimic=True couples the "
                             "joint to it)")
            if "mimic" in leader:
                raise rd.err("joint", j["name"], f"<mimic> names joint '{j['mimic'][0]}', which is a mimic "
                             "joint itself; a leader must have coordinates of its own")
            j["coupled"] = True
            continue
        if leader is None or leader["type"] == "fixed":
            # the joints are independent anyway: a dangling reference loses nothing, but say so
            _warn(str(rd.err("joint", j["name"], f"<mimic> names joint '{j['mimic'][0]}', which is not a "
                             "movable joint of the robot; the reference is dropped (the joint is independent)")))
            del j["mimic"]
    parent_of = {}
    for j in joints:
        if j["child"] in parent_of:
            raise rd.err("link", j["child"], f"is the child of two joints ('{parent_of[j['child']]['name']}' "
                         f"and '{j['name']}'); URDF describes trees only")
        parent_of[j["child"]] = j
    roots = [ln for ln in links if ln not in parent_of]
    if len(roots) != 1:
        if not roots:
            raise UrdfError(str(path), None, "the joints form a cycle: no link is without a parent joint")
        raise rd.err("link", roots[1], f"is a second root link (besides '{roots[0]}'); the robot must be "
                     "one tree")
    # no cycles: every link reaches the root
    for ln in links:
        cur, steps = ln, 0
        while cur in parent_of:
            cur = parent_of[cur]["parent"]
            steps += 1
            if steps > len(links):
                raise rd.err("link", ln, "lies on a cycle of joints")
    check_names(path, name, links, [j["name"] for j in joints])
    return name, base, links, joints, roots[0]


# XML's whitespace: a name may hold them (percent-encoded in IRIs, escaped in C); other controls never
_NAME_CONTROLS = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x9f]")


def check_names(path, robot, links, joints):
    """Refuse a robot, link or joint name with a control character other than tab, newline and carriage
    return (UrdfError naming the file and the element). Every other character is a legal name: IRIs
    percent-encode it, generated C escapes it."""
    from kinlog.translator.iris import describe, shown
    for what, names in (("robot", [robot]), ("link", links), ("joint", joints)):
        for n in names:
            bad = _NAME_CONTROLS.search(n)
            if bad:
                raise UrdfError(str(path), None, f"<{what} name=\"{shown(n)}\">: the name holds "
                                                 f"{describe(bad.group())}; a name may not hold control characters")


def _build(name, base, links, joints, root_link, base_acceleration=None):
    """The JSON-LD documents: {relative file name: document}. (translator/mjcf.py builds through this
    too: a joint may give its origin's rotation as "R" instead of "rpy", and "params", extra joint
    properties; base_acceleration replaces the default [0, 0, 9.81].)"""
    graph = []
    simplices = {ln: [] for ln in links}
    L = {ln: f"rob:link/{_enc(ln)}" for ln in links}

    def node(body, iri, types, **props):
        n = {"@id": iri, "@type": types}
        n.update(props)
        graph.append(n)
        if body is not None:
            simplices[body].append(iri)
        return n

    def frame(body, iri):
        node(body, iri + "/origin", "Point")
        return node(body, iri, "Frame", origin=iri + "/origin")

    def pose(of, wrt, iri, R, xyz):
        node(None, iri, "Pose", **{"of": of, "with-respect-to": wrt})
        node(None, iri + "-coord", ["PoseCoordinate", "DirectionCosineXYZ", "VectorXYZ"], **{
            "of-pose": iri, "as-seen-by": wrt,
            "direction-cosine-x": [_clean(R[0][0]), _clean(R[1][0]), _clean(R[2][0])],
            "direction-cosine-y": [_clean(R[0][1]), _clean(R[1][1]), _clean(R[2][1])],
            "direction-cosine-z": [_clean(R[0][2]), _clean(R[1][2]), _clean(R[2][2])],
            "x": _clean(xyz[0]), "y": _clean(xyz[1]), "z": _clean(xyz[2])})

    root_frames = {}
    for ln in links:
        root_frames[ln] = frame(ln, L[ln] + "/root")

    def name_frame(fr, kind, name):
        fr.setdefault(FRAME_NAME[kind], []).append(name)

    # Pinocchio's frames by name, as its URDF parser makes them: a link's BODY frame is the link frame;
    # a joint's JOINT frame (movable joints) or FIXED_JOINT frame (fixed joints) is on its child side,
    # the joint's origin moved by q: the child link's frame. (mjcf.py gives its own "frame_names".)
    for ln, link in links.items():
        for kind, n in link.get("frame_names", [("body", ln)]):
            name_frame(root_frames[ln], kind, n)
    for j in joints:
        for kind, n in j.get("frame_names", [("fixed_joint" if j["type"] == "fixed" else "joint", j["name"])]):
            name_frame(root_frames[j["child"]], kind, n)
    # further frames of a link (MJCF sites): a pose w.r.t. the link frame
    for ln, link in links.items():
        for extra in link.get("frames", []):
            fr = frame(ln, f"{L[ln]}/{extra['iri']}")
            pose(fr["@id"], L[ln] + "/root", fr["@id"] + "/pose", extra["R"], extra["xyz"])
            for kind, n in extra["frame_names"]:
                name_frame(fr, kind, n)
    for ln, link in links.items():
        inert = link["inertial"]
        if inert is None or (inert[2] == 0.0 and not any(inert[3].values())):
            continue
        xyz, rpy, mass, v = inert
        I = [[v["ixx"], v["ixy"], v["ixz"]], [v["ixy"], v["iyy"], v["iyz"]], [v["ixz"], v["iyz"], v["izz"]]]
        if any(a != 0.0 for a in rpy):
            R = _rpy_matrix(*rpy)
            RI = [[sum(R[i][k] * I[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
            I = [[sum(RI[i][k] * R[j][k] for k in range(3)) for j in range(3)] for i in range(3)]
            I = [[(I[i][j] + I[j][i]) / 2 for j in range(3)] for i in range(3)]
        com, rootf = L[ln] + "/com", L[ln] + "/root"
        node(ln, com, "Point")
        node(None, com + "/position", "Position", **{"of": com, "with-respect-to": rootf + "/origin"})
        node(None, com + "/position-coord", ["PositionCoordinate", "VectorXYZ"], **{
            "of-position": com + "/position", "as-seen-by": rootf,
            "x": _clean(xyz[0]), "y": _clean(xyz[1]), "z": _clean(xyz[2])})
        node(None, L[ln] + "/inertia", "RigidBodyInertia", **{"about": com, "of-body": L[ln]})
        node(None, L[ln] + "/inertia-coord",
             ["RigidBodyInertiaCoordinate", "MassScalar", "FirstMomentOfMassVectorXYZ",
              "MomentOfInertiaXYZ", "ProductOfInertiaXYZ"], **{
                 "of-inertia": L[ln] + "/inertia", "as-seen-by": rootf, "mass": mass,
                 "first-moment-of-mass": [0.0, 0.0, 0.0],
                 "ixx": _clean(I[0][0]), "iyy": _clean(I[1][1]), "izz": _clean(I[2][2]),
                 "ixy": _clean(I[0][1]), "ixz": _clean(I[0][2]), "iyz": _clean(I[1][2])})

    joint_iris = []
    for j in joints:
        P, C, J = j["parent"], j["child"], f"rob:joint/{_enc(j['name'])}"
        jf = f"{L[P]}/joint/{_enc(j['name'])}"
        pf = frame(P, jf)
        pose(jf, L[P] + "/root", jf + "/pose", j["R"] if "R" in j else _rpy_matrix(*j["rpy"]), j["xyz"])
        cf = L[C] + "/root"
        if j["type"] == "fixed":
            pose(cf, jf, J + "/pose", [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [0.0, 0.0, 0.0])
            continue
        if j["type"] in ("floating", "ball"):     # ball: from MJCF only (translator/mjcf.py); URDF has none
            kind = "FreeFlyerJoint" if j["type"] == "floating" else "SphericalJoint"
            node(None, J, ["Joint", kind], **{"between-attachments": [jf, cf], "origin-offset": J + "/offset"},
                 **j.get("params", {}))
            node(None, J + "/offset", "Position", **{"of": cf + "/origin", "with-respect-to": jf + "/origin"})
            joint_iris.append(J)
            continue
        axis = j["axis"]
        principal = PRINCIPAL.get(tuple(axis))
        if principal:
            lines = [f"{jf}/vector-{principal}", f"{cf}/vector-{principal}"]
            for fr, vec in ((pf, lines[0]), (root_frames[C], lines[1])):
                node(P if fr is pf else C, vec, ["Vector", "BoundVector", "UnitLength"], start=fr["origin"])
                fr[f"vector-{principal}"] = vec
        else:
            lines = [f"{jf}/axis", f"{cf}/axis"]
            for body, fr, vec in ((P, jf, lines[0]), (C, cf, lines[1])):
                node(body, vec, ["Vector", "BoundVector", "UnitLength"], start=fr + "/origin")
                node(None, vec + "-coord", ["DirectionCoordinate", "VectorXYZ"], **{
                    "of-vector": vec, "as-seen-by": fr, "x": axis[0], "y": axis[1], "z": axis[2]})
        kind = "PrismaticJoint" if j["type"] == "prismatic" else "RevoluteJoint"
        props = {"between-attachments": [jf, cf], "common-axis": J + "/common-axis",
                 "origin-offset": J + "/offset"}
        props.update(j["limits"])
        props.update(j.get("params", {}))
        if j["type"] == "continuous":
            props["continuous"] = True
        if "mimic" in j:
            props["mimics"] = f"rob:joint/{_enc(j['mimic'][0])}"
            props["mimic-multiplier"], props["mimic-offset"] = j["mimic"][1], j["mimic"][2]
            if j.get("coupled"):
                props["mimic-coupled"] = True
        node(None, J, ["Joint", kind], **props)
        node(None, J + "/common-axis", "LineCollinearity", lines=lines)
        node(None, J + "/offset", "Position", **{"of": cf + "/origin", "with-respect-to": jf + "/origin"})
        joint_iris.append(J)

    for ln in links:
        node(None, L[ln], ["SimplicialComplex", "RigidBody"], simplices=simplices[ln])
    root_frame = L[root_link] + "/root"
    acc = "rob:mounting/base-acceleration-coord"
    node(None, acc, ["AccelerationTwistCoordinate", "AngularAccelerationVectorXYZ",
                     "LinearAccelerationVectorXYZ"], **{
        "as-seen-by": root_frame, "angular-acceleration": [0.0, 0.0, 0.0],
        "linear-acceleration": [_clean(float(a)) for a in (base_acceleration or GRAVITY)]})
    if joint_iris:
        node(None, "rob:chain", "KinematicChain", joints=joint_iris)

    ctx_robot = [CTX + "geometry.jsonld", CTX + "kinematic-chain.jsonld", CTX + "dynamics.jsonld",
                 {"rob": base}]
    fname = re.sub(r"[^A-Za-z0-9._-]", "_", name)
    if len(fname) > 64:             # a name may be any length; a file name may not
        import hashlib
        fname = fname[:48] + "-" + hashlib.sha256(name.encode("utf-8", "surrogatepass")).hexdigest()[:12]
    docs = {f"{fname}.jsonld": {"@context": ctx_robot, "@id": "rob:model", "@graph": graph}}
    for short, solver in SOLVERS:
        q = {"@id": f"rob:query/{short}", "@type": "Query", "solver": solver, "root": root_frame}
        if solver in ("RNEA", "ABA"):
            q["base-acceleration"] = acc
        docs[f"queries/{fname}-{short}.jsonld"] = {
            "@context": [CTX + "query.jsonld", {"rob": base}], "@graph": [q]}
    return docs


def dumps(doc) -> str:
    """Stable JSON: sorted keys, 2-space indentation, short scalar lists on one line."""
    def enc(v, ind):
        pad, pad1 = " " * ind, " " * (ind + 2)
        if isinstance(v, dict):
            if not v:
                return "{}"
            items = [f"{pad1}{json.dumps(k)}: {enc(v[k], ind + 2)}" for k in sorted(v)]
            return "{\n" + ",\n".join(items) + "\n" + pad + "}"
        if isinstance(v, list):
            if not v:
                return "[]"
            if all(not isinstance(x, (dict, list)) for x in v) and len(json.dumps(v)) <= 100:
                return "[" + ", ".join(json.dumps(x) for x in v) + "]"
            return "[\n" + ",\n".join(pad1 + enc(x, ind + 2) for x in v) + "\n" + pad + "]"
        return json.dumps(v, allow_nan=False)
    return enc(doc, 0) + "\n"


def import_urdf(path, out_dir, base_iri=None, mimic=False) -> list[Path]:
    """Translate the URDF at `path`; write the JSON-LD files under `out_dir`; return their paths.
    mimic: read <mimic> as Pinocchio's mimic=True (the joint follows its leader, kl:mimic-coupled)."""
    return write_docs(_build(*_parse(path, base_iri, mimic)), out_dir)


def write_docs(docs, out_dir) -> list[Path]:
    """Write the documents of _build under out_dir (whole, or not at all); return their paths."""
    out_dir = Path(out_dir)
    texts = {rel: dumps(doc) for rel, doc in docs.items()}
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    if not out_dir.exists():
        tmp = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.", dir=out_dir.parent))
        try:
            for rel, text in texts.items():
                (tmp / rel).parent.mkdir(parents=True, exist_ok=True)
                (tmp / rel).write_text(text)
            os.rename(tmp, out_dir)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
    else:
        tmp = Path(tempfile.mkdtemp(prefix=".urdf-import.", dir=out_dir))
        try:
            for rel, text in texts.items():
                (tmp / rel).parent.mkdir(parents=True, exist_ok=True)
                (tmp / rel).write_text(text)
            for rel in texts:
                (out_dir / rel).parent.mkdir(parents=True, exist_ok=True)
                os.replace(tmp / rel, out_dir / rel)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    return [out_dir / rel for rel in texts]


def main(argv=None):  # pragma: no cover - convenience CLI: python -m kinlog.translator.urdf URDF OUT [BASE]
    import sys
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) not in (2, 3):
        print("usage: python -m kinlog.translator.urdf ROBOT.urdf OUT_DIR [BASE_IRI]", file=sys.stderr)
        return 2
    for p in import_urdf(argv[0], argv[1], argv[2] if len(argv) == 3 else None):
        print(p)
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
