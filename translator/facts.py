"""Flatten the RDF graph to typed fact tables for the rules, and numeric tables for the code generator.

Rules see structure only (clingo has no floats): every fact argument is an IRI string, a constant or an
integer. Numbers stay here, keyed by the coordinate's @id, and are folded into the generated code.
Each fact row keeps its source (file, graph, subject @id, property): the leaves of every proof.
"""
import math
import re
from urllib.parse import unquote

from rdflib import RDF, Literal
from rdflib.collection import Collection

from kinlog.base.errors import ModelError
from kinlog.base.snap import snap
from kinlog.translator.tables import Const, Fact, FactBase, Source, name_fact  # noqa: F401 (re-exported)
from kinlog.translator.triples import Triples
from kinlog.translator.vocab import DYN_COORD, DYN_ENT, GEOM, GEOM_COORD, GEOM_REL, KC, KL


def own_name(iri):
    """The last path or fragment segment of an IRI, percent-decoded: the model's own name of what it names
    (a URDF joint 'a b' is rob:joint/a%20b). Control characters stay encoded: a rule's string holds no NUL
    or line break, and no URDF or MJCF name has them."""
    parts = [p for p in re.split(r"[/#]", str(iri).rstrip("/#")) if p]
    name = unquote(parts[-1], errors="replace") if parts else str(iri)
    return _CONTROL.sub(lambda m: f"%{ord(m.group()):02X}", name)


_CONTROL = re.compile(r"[\x00-\x1f\x7f]")


_POLICY_TERM = re.compile(r"[a-z][a-z0-9_]*")
SOLVERS = {"FPK": "fpk", "FVK": "fvk", "FAK": "fak", "RNEA": "rnea", "ABA": "aba", "HybridDynamics": "hd",
           "RNEADerivatives": "rnea_derivatives", "ABADerivatives": "aba_derivatives", "MInverse": "minv",
           "CRBA": "crba", "Jacobian": "jacobian", "CenterOfMass": "com", "NonLinearEffects": "nle",
           "GeneralizedGravity": "gravity",
           "JointTorqueRegressor": "regressor", "Centroidal": "centroidal", "CoriolisMatrix": "coriolis",
           "Energy": "energy", "ImpulseDynamics": "impulse", "JacobianTimeVariation": "jacobian_dot",
           "FrameVelocityDerivatives": "frame_velocity_derivatives",
           "FrameAccelerationDerivatives": "frame_acceleration_derivatives"}
REFERENCES = {"World": "world", "Local": "local", "LocalWorldAligned": "local_world_aligned"}
# frame_name(F, Name, Kind): the frame Pinocchio gives that name (percent-encoded: tables.name_fact), by its
# frame type (pin.FrameType)
FRAME_NAMES = {"body": "body-frame-name", "joint": "joint-frame-name", "fixed_joint": "fixed-joint-frame-name",
               "op_frame": "op-frame-name"}
CONTACT_TYPES = {"Contact3D": "contact_3d", "Contact6D": "contact_6d"}


class _Reading:
    """A view of the triples that notes every node whose own triples are asked for (a part's
    flattening must read only its own nodes, see flatten_part); the lookups are the Triples' own."""

    def __init__(self, triples):
        self.g = triples
        self.read = set()

    def objects(self, s, p):
        self.read.add(s)
        return self.g.objects(s, p)

    def subjects(self, p, o):         # of_type only: which nodes to read, not what they say
        return self.g.subjects(p, o)

    def value(self, s, p):
        self.read.add(s)
        return self.g.value(s, p)

    items = Triples.items             # walks the list through value(), so every list node is noted

    def __contains__(self, triple):
        self.read.add(triple[0])
        return triple in self.g


def _signed_permutation(R):
    """R's entries are 0 but for one +-1 per row and column, once snapped as the scalar form snaps them."""
    S = [[snap(x) for x in row] for row in R]
    return all(x in (0.0, 1.0, -1.0) for row in S for x in row) and \
        all(sum(abs(x) for x in row) == 1.0 for row in S) and all(sum(abs(row[j]) for row in S) == 1.0 for j in range(3))


class _Flattener:
    def __init__(self, loaded, only=None):
        self.L = loaded
        self.only = only              # flatten_part: the subjects of the part (None: every subject)
        self.g = loaded.triples if only is None else _Reading(loaded.triples)
        self.fb = FactBase(files=[str(f) for f in loaded.files])
        self.marks = None             # where the AccelerationTwistCoordinate table starts and ends

    # -- helpers -----------------------------------------------------------------------------------
    def src(self, s, p):
        file, graph = self.L.origin.get((s, p, next(iter(self.g.objects(s, p)), None)), (None, None))
        if file is None:
            file, graph = self.L.where(s, p)
        return Source(str(file), str(graph), str(s), str(p))

    def fail(self, s, msg, p=None):
        file, _ = self.L.where(s, p)
        raise ModelError(file, str(s), msg)

    def of_type(self, cls):
        if self.only is not None:
            return sorted({s for s in self.g.subjects(RDF.type, cls) if s in self.only}, key=str)
        return sorted(set(self.g.subjects(RDF.type, cls)), key=str)

    def one(self, s, p, required=True):
        vals = sorted(set(self.g.objects(s, p)), key=str)
        if len(vals) > 1:
            self.fail(s, f"has {len(vals)} conflicting values for {p}: {', '.join(map(str, vals))}", p)
        if not vals:
            if required:
                self.fail(s, f"has no {p}")
            return None
        return vals[0]

    def number(self, s, p):
        v = self.one(s, p)
        return self._float(s, p, v)

    def _float(self, s, p, v):
        if not isinstance(v, Literal):
            self.fail(s, f"{p} must be a number, not {v}", p)
        try:
            x = float(str(v))
        except ValueError:
            self.fail(s, f"{p}: '{v}' is not a number", p)
        if not math.isfinite(x):
            self.fail(s, f"{p}: {v} is not a finite number", p)
        return x

    def _index(self, s, v):
        """kl:joint-index: a non-negative integer."""
        text = str(v).strip()
        if not isinstance(v, Literal) or not re.fullmatch(r"\+?[0-9]{1,9}", text):     # the rules' integers
            self.fail(s, f"{KL['joint-index']} must be a non-negative integer (below 10^9), not {v}",
                      KL["joint-index"])
        return int(text)

    def vector(self, s, p, n=3):
        head = self.one(s, p)
        try:
            items = list(Collection(self.g, head))
        except Exception:
            self.fail(s, f"{p} must be a list of {n} numbers", p)
        if len(items) != n:
            self.fail(s, f"{p} must be a list of {n} numbers, has {len(items)}", p)
        return [self._float(s, p, v) for v in items]

    # -- tables ------------------------------------------------------------------------------------
    def run(self):
        fb, g = self.fb, self.g
        for f in self.of_type(GEOM.Frame):
            fb.add(self.src(f, RDF.type), "frame", str(f))
            # the model's own name of the frame (rules/joint_order.lp sorts a frame's children by it)
            fb.add(self.src(f, RDF.type), "frame_own_name", str(f), own_name(f))
            o = self.one(f, GEOM.origin, required=False)
            if o is not None:
                fb.add(self.src(f, GEOM.origin), "frame_origin", str(f), str(o))
            for axis in ("x", "y", "z"):
                v = self.one(f, GEOM[f"vector-{axis}"], required=False)
                if v is not None:
                    fb.add(self.src(f, GEOM[f"vector-{axis}"]), "frame_axis", str(f), Const(axis), str(v))
            for kind, prop in FRAME_NAMES.items():
                for n in sorted(set(g.objects(f, KL[prop])), key=str):
                    if not isinstance(n, Literal) or not str(n):
                        self.fail(f, f"kl:{prop} must be a non-empty name (a string)", KL[prop])
                    fb.add(self.src(f, KL[prop]), "frame_name", str(f), name_fact(str(n)), Const(kind))
        for b in self.of_type(GEOM.RigidBody):
            fb.add(self.src(b, RDF.type), "body", str(b))
            for s in sorted(set(g.objects(b, GEOM.simplices)), key=str):
                fb.add(self.src(b, GEOM.simplices), "simplex", str(b), str(s))
        for x in self.of_type(GEOM_REL.Pose):
            self._relation(x, "pose")
        for y in self.of_type(GEOM_REL.Position):
            self._relation(y, "position", required=False)
        for c in self.of_type(GEOM_COORD.PoseCoordinate):
            x = self.one(c, GEOM_COORD["of-pose"])
            seen = self.one(c, GEOM_COORD["as-seen-by"])
            fb.add(self.src(c, GEOM_COORD["of-pose"]), "pose_coord", str(c), str(x), str(seen))
            cols = [self.vector(c, GEOM_COORD[f"direction-cosine-{a}"]) for a in "xyz"]
            R = [[cols[j][i] for j in range(3)] for i in range(3)]
            fb.numbers[str(c)] = {"R": R, "p": [self.number(c, GEOM_COORD[a]) for a in "xyz"]}
            for k, a in enumerate("xyz"):   # R e_k = e_k exactly: a joint about k keeps its own axis
                if all(R[k][m] == R[m][k] == float(m == k) for m in range(3)):
                    fb.add(self.src(c, GEOM_COORD[f"direction-cosine-{a}"]), "rotation_fixes", str(c), Const(a))
            if _signed_permutation(R):      # the scalar form drops its products by 0 and +-1 (calls.lp)
                fb.add(self.src(c, GEOM_COORD["of-pose"]), "rotation_signed_permutation", str(c))
        for c in self.of_type(GEOM_COORD.PositionCoordinate):
            y = self.one(c, GEOM_COORD["of-position"])
            seen = self.one(c, GEOM_COORD["as-seen-by"])
            fb.add(self.src(c, GEOM_COORD["of-position"]), "position_coord", str(c), str(y), str(seen))
            fb.numbers[str(c)] = {"p": [self.number(c, GEOM_COORD[a]) for a in "xyz"]}
        for d in self.of_type(GEOM_COORD.DirectionCoordinate):
            v = self.one(d, KL["of-vector"])
            seen = self.one(d, GEOM_COORD["as-seen-by"])
            fb.add(self.src(d, KL["of-vector"]), "direction_coord", str(d), str(v), str(seen))
            u = [self.number(d, GEOM_COORD[a]) for a in "xyz"]
            fb.numbers[str(d)] = {"u": u}
            for i, a in enumerate("xyz"):   # exact principal axes get fast paths in the rules
                if u[i] in (1.0, -1.0) and all(u[k] == 0.0 for k in range(3) if k != i):
                    fb.add(self.src(d, GEOM_COORD[a]), "principal_direction", str(d), Const(a), int(u[i]))
        joints = self.of_type(KC.Joint)       # their number was checked when loading (translator/limits.py)
        for j in joints:
            fb.add(self.src(j, RDF.type), "joint", str(j))
            for cls, pred in ((KC.RevoluteJoint, "revolute"), (KC.PrismaticJoint, "prismatic"),
                              (KL.FreeFlyerJoint, "free_flyer"), (KL.SphericalJoint, "spherical")):
                if (j, RDF.type, cls) in g:
                    fb.add(self.src(j, RDF.type), pred, str(j))
            cont = self.one(j, KL["continuous"], required=False)
            if cont is not None and str(cont).lower() == "true":   # unbounded: q holds (cos, sin)
                fb.add(self.src(j, KL["continuous"]), "continuous", str(j))
            for fr in sorted(set(g.objects(j, KC["between-attachments"])), key=str):
                fb.add(self.src(j, KC["between-attachments"]), "attachment", str(j), str(fr))
            for p, pred in ((KC["common-axis"], "common_axis"), (KC["origin-offset"], "origin_offset")):
                for o in sorted(set(g.objects(j, p)), key=str):
                    fb.add(self.src(j, p), pred, str(j), str(o))
            coupled = self.one(j, KL["mimic-coupled"], required=False)
            if coupled is not None and str(coupled).lower() == "true":
                # a follower (rules/mimic.lp): q = k q_leader + o; k, o in the numeric tables
                leader = self.one(j, KL.mimics, required=False)
                if leader is None:
                    self.fail(j, "is kl:mimic-coupled but names no leader (kl:mimics)", KL["mimic-coupled"])
                fb.add(self.src(j, KL["mimic-coupled"]), "mimic_joint", str(j), str(leader))
                fb.numbers.setdefault(str(j), {}).update({
                    "mimic-multiplier": self.number(j, KL["mimic-multiplier"]),
                    "mimic-offset": self._float(j, KL["mimic-offset"], self.one(j, KL["mimic-offset"]))
                    if self.one(j, KL["mimic-offset"], required=False) is not None else 0.0})
            index = self.one(j, KL["joint-index"], required=False)
            if index is not None:       # the model's own place of the joint in its joint order
                fb.add(self.src(j, KL["joint-index"]), "joint_index", str(j), self._index(j, index))
            for name in ("lower-limit", "upper-limit", "velocity-limit", "effort-limit"):
                v = self.one(j, KL[name], required=False)
                if v is not None:
                    fb.numbers.setdefault(str(j), {})[name] = self._float(j, KL[name], v)
        self._system()
        for ln in self.of_type(GEOM_REL.LineCollinearity):
            for v in sorted(set(g.objects(ln, GEOM_REL.lines)), key=str):
                fb.add(self.src(ln, GEOM_REL.lines), "line", str(ln), str(v))
        for i in self.of_type(DYN_ENT.RigidBodyInertia):
            about = self.one(i, DYN_ENT.about)
            fb.add(self.src(i, DYN_ENT.about), "inertia", str(i), str(about))
        for c in self.of_type(DYN_COORD.RigidBodyInertiaCoordinate):
            i = self.one(c, DYN_COORD["of-inertia"])
            seen = self.one(c, DYN_COORD["as-seen-by"])
            fb.add(self.src(c, DYN_COORD["of-inertia"]), "inertia_coord", str(c), str(i), str(seen))
            n = {k: self.number(c, DYN_COORD[k]) for k in ("mass", "ixx", "iyy", "izz", "ixy", "ixz", "iyz")}
            n["h"] = (self.vector(c, DYN_COORD["first-moment-of-mass"])
                      if self.one(c, DYN_COORD["first-moment-of-mass"], required=False) is not None else [0.0] * 3)
            fb.numbers[str(c)] = n
        start = len(fb.facts)
        for c in self.of_type(GEOM_COORD.AccelerationTwistCoordinate):
            seen = self.one(c, GEOM_COORD["as-seen-by"])
            fb.add(self.src(c, GEOM_COORD["as-seen-by"]), "acceleration_coord", str(c), str(seen))
            fb.numbers[str(c)] = {"w": self.vector(c, GEOM_COORD["angular-acceleration"]),
                                  "v": self.vector(c, GEOM_COORD["linear-acceleration"])}
        self.marks = (start, len(fb.facts))
        self._queries()
        return fb

    def _system(self):
        """A composed system (translator/system.py): each instance's prefix, namespace and rank, and
        the grasps between the frames of two instances."""
        fb, spaces, placed = self.fb, [], set()
        for i in self.of_type(KL.RobotInstance):
            ns = self.one(i, KL.namespace, required=False)
            if ns is None:            # an instance as described, not composed: nothing for the rules
                continue
            rank = self.one(i, KL.rank)
            try:
                rank = int(str(rank))
            except ValueError:
                self.fail(i, f"kl:rank must be an integer, not {rank}", KL.rank)
            fb.add(self.src(i, KL.namespace), "robot_instance", str(i), str(self.one(i, KL.prefix)), str(ns), rank)
            spaces.append((str(ns), str(i)))
        # instance_joint(J, I): joint J is one of instance I's (its IRI is under I's namespace)
        for ns, i in sorted(spaces, key=lambda x: -len(x[0])):
            for j in self.of_type(KC.Joint):
                if str(j).startswith(ns) and str(j) not in placed:
                    placed.add(str(j))
                    fb.add(self.src(j, RDF.type), "instance_joint", str(j), i)
        for g in self.of_type(KL.Grasp):
            obj = self.one(g, KL["object-attachment"], required=False)
            if obj is None:
                continue
            kind = str(self.one(g, KL["grasp-kind"]))
            kinds = {str(KL.Weld): "weld", str(KL.PointContact): "point_contact"}
            if kind not in kinds:
                self.fail(g, f"unknown grasp kind {kind}; known: kl:Weld, kl:PointContact", KL["grasp-kind"])
            fb.add(self.src(g, KL["object-attachment"]), "grasp", str(g), Const(kinds[kind]), str(obj),
                   str(self.one(g, KL["end-effector-attachment"])))

    def _relation(self, x, pred, required=True):
        of = self.one(x, GEOM_REL.of, required=required)
        wrt = self.one(x, GEOM_REL["with-respect-to"], required=required)
        if of is not None and wrt is not None:
            self.fb.add(self.src(x, GEOM_REL.of), pred, str(x), str(of), str(wrt))

    def _queries(self):
        fb, g = self.fb, self.g
        for q in self.of_type(KL.Query):
            fb.add(self.src(q, RDF.type), "query", str(q))
            solver = self.one(q, KL.solver)
            name = str(solver).rsplit("#", 1)[-1]
            if name not in SOLVERS:
                self.fail(q, f"unknown solver {solver}; known: {', '.join('kl:' + s for s in SOLVERS)}", KL.solver)
            fb.add(self.src(q, KL.solver), "solver", str(q), Const(SOLVERS[name]))
            root = self.one(q, KL.root, required=False)   # without one, the rules find the root frame
            if root is not None:
                fb.add(self.src(q, KL.root), "query_root", str(q), str(root))
            acc = self.one(q, KL["base-acceleration"], required=False)
            if acc is not None:
                fb.add(self.src(q, KL["base-acceleration"]), "base_acceleration", str(q), str(acc))
            ref = self.one(q, KL.reference, required=False)   # frame Jacobians: Pinocchio's ReferenceFrame
            if ref is not None:
                name = str(ref).rsplit("#", 1)[-1]
                if name not in REFERENCES:
                    self.fail(q, f"unknown reference {ref}; known: {', '.join('kl:' + r for r in REFERENCES)}",
                              KL.reference)
                fb.add(self.src(q, KL.reference), "jacobian_reference", str(q), Const(REFERENCES[name]))
            for d in sorted(set(g.objects(q, KL.driver)), key=str):
                self._driver(q, d)
            for p, kind in ((KL["pose-of"], "pose"), (KL["twist-of"], "twist"),
                            (KL["acceleration-of"], "acceleration"), (KL["torque-of"], "torque"),
                            (KL["jacobian-of"], "jacobian"),
                            (KL["classical-acceleration-of"], "classical_acceleration")):
                for e in sorted(set(g.objects(q, p)), key=str):
                    fb.add(self.src(q, p), "wants", str(q), Const(kind), str(e))
            for o in sorted(set(g.objects(q, KL.output)), key=str):    # a solver's named outputs (kl:dtau_dq)
                local = str(o)[len(str(KL)):] if str(o).startswith(str(KL)) else ""
                if not _POLICY_TERM.fullmatch(local):
                    self.fail(q, f"kl:output must be a kl: term in lower case (e.g. kl:mass_matrix), not {o}", KL.output)
                fb.add(self.src(q, KL.output), "wants_output", str(q), Const(local))
            for p in sorted(set(g.objects(q, KL.policy)), key=str):
                self._policy(q, p)
            for lab in sorted(set(g.objects(q, KL["output-label"])), key=str):   # the name a user gave a frame
                frame, text = self.one(lab, KL.labels), self.one(lab, KL.label)
                if not isinstance(text, Literal) or not str(text):
                    self.fail(lab, "kl:label must be a non-empty name (a string)", KL.label)
                fb.add(self.src(lab, KL.label), "output_label", str(q), str(frame), name_fact(str(text)), str(lab))
            for c in sorted(set(g.objects(q, KL.contact)), key=str):
                self._contact(q, c)


    def _policy(self, q, p):
        """A computational policy of the query: kl:policy-name and kl:policy-value are kl:
        terms (the rules know which exist, rules/policy.lp); an optional kl:policy-parameter is a number
        (a damping, a tolerance) kept in the numeric tables under the policy's @id."""
        fb = self.fb
        terms = []
        for prop in (KL["policy-name"], KL["policy-value"]):
            v = str(self.one(p, prop))
            local = v[len(str(KL)):] if v.startswith(str(KL)) else ""
            if not _POLICY_TERM.fullmatch(local):
                self.fail(p, f"{prop} must be a kl: term in lower case (e.g. kl:cached), not {v}", prop)
            terms.append(Const(local))
        fb.add(self.src(p, KL["policy-name"]), "query_policy", str(q), str(p), *terms)
        x = self.one(p, KL["policy-parameter"], required=False)
        if x is not None:
            fb.numbers[str(p)] = {"parameter": self._float(p, KL["policy-parameter"], x)}
            fb.add(self.src(p, KL["policy-parameter"]), "policy_parameter", str(p))

    def _contact(self, q, c):
        """A rigid contact of an impulse-dynamics query on a frame (Pinocchio's RigidConstraintModel,
        LOCAL): kl:contact-type kl:Contact3D (the velocity of the frame's origin) or kl:Contact6D (its
        spatial velocity). The contacts stack in the order of their IRIs."""
        fb = self.fb
        frame = self.one(c, KL["acts-on"])
        kind = str(self.one(c, KL["contact-type"])).rsplit("#", 1)[-1]
        if kind not in CONTACT_TYPES:
            self.fail(c, f"contact type must be kl:Contact3D or kl:Contact6D, not {kind}", KL["contact-type"])
        fb.add(self.src(c, KL["acts-on"]), "contact", str(q), str(c), str(frame), Const(CONTACT_TYPES[kind]))

    def _driver(self, q, d):
        """A motion driver of a hybrid-dynamics query: an external wrench (a runtime input) or a
        Cartesian acceleration constraint (a unit constraint force; its acceleration energy is an input)."""
        fb, g = self.fb, self.g
        frame = self.one(d, KL["acts-on"])
        if (d, RDF.type, KL.ExternalWrench) in g:
            fb.add(self.src(d, RDF.type), "driver", str(q), str(d), Const("external_wrench"), str(frame))
        elif (d, RDF.type, KL.AccelerationConstraint) in g:
            fb.add(self.src(d, RDF.type), "driver", str(q), str(d), Const("acceleration_constraint"), str(frame))
            u = self.vector(d, KL.direction, 6)      # [linear; angular]: the row of direction . acceleration
            if not any(u):
                self.fail(d, "constraint direction is zero", KL.direction)
            fb.numbers[str(d)] = {"direction": u}
            classical = self.one(d, KL["classical-acceleration"], required=False)
            if classical is not None and str(classical).lower() not in ("true", "false", "1", "0"):
                self.fail(d, f"kl:classical-acceleration must be true or false, not {classical}",
                          KL["classical-acceleration"])
            if classical is not None and str(classical).lower() in ("true", "1"):
                fb.add(self.src(d, KL["classical-acceleration"]), "classical_constraint", str(d))
        else:
            self.fail(d, "driver must be a kl:ExternalWrench or a kl:AccelerationConstraint")


def flatten(loaded):
    return _Flattener(loaded).run()


# -- a model and its query, flattened apart ----------------------------------------------------------------

def flatten_part(loaded, only=None):
    """(fact base, marks, read): the fact base of the nodes `only` (None: every node of `loaded`), the
    (start, end) of its AccelerationTwistCoordinate rows, and every node whose triples it read.

    Why: a robot's facts are most of a translation (at 1000 joints, loading the union and flattening it
    are 4.5 s of a second query's 6), and the same for every query; translator/cache.py keeps them by
    the model files alone and flattens only the query's part. The parts' fact bases, merged
    (translator/cache.py merge), are flatten(union) exactly, in the same order, when:
    - each part's subjects are its own (translator/cache.py _query_part: no node has triples from both
      parts). A node's types then come from its own part, so every table loop of _Flattener.run visits
      in the union its part's nodes of that class (sorted by str, as in the part) and nothing else.
      The query part's nodes are typed only kl:Query, kl:Policy, kl:ExternalWrench,
      kl:AccelerationConstraint and kl:Contact (no tables of their own: _queries reads them from their
      query) and AccelerationTwistCoordinate, so the model part has every other table and no
      kl:Query, and only the AccelerationTwistCoordinate table has nodes of both parts (one row each);
    - neither part's flattening reads the triples of a node of the other part. Each loop reads one
      node's own triples and those of the nodes they lead to (its lists; a query's drivers and
      policies); `read` is every such node (_Reading), and the caller checks it against the other
      part's subjects. Then every read gives what it gives in the union, every row of the union is a
      row of one part with the same source, and the union raises no error a part did not raise;
    - the parts' facts and numbers share no key (a fact's first argument is a node of its part, so
      only odd IRIs trip this), so "first statement wins" never chooses between the parts.
    The union's order is then: the model's rows up to its acceleration rows, both parts' acceleration
    rows sorted by node, the query part's kl:Query rows. A part that fails or breaks a condition is
    not merged: the union is flattened, and gives its own facts or error."""
    f = _Flattener(loaded, only={t[0] for t in loaded.origin} if only is None else only)
    fb = f.run()
    return fb, f.marks, f.g.read
