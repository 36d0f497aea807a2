"""The whole synthesis, one way: models -> facts -> derived relations -> IR -> C (-> shared library).

Outputs are written to a temporary directory next to the target and renamed on success, so a failure
leaves no partial output behind.
"""
import json
import math
import re
import shutil
import tempfile
import time
import warnings
from pathlib import Path

from kinlog.base import atomic
from kinlog.codegen import build, emit, package
from kinlog.codegen.ir import build_ir
from kinlog.codegen.names import c_identifier, function_name
from kinlog.datalog import engine
from kinlog.base.errors import KinlogError, KinlogWarning, OutputError, QueryError
from kinlog.messages import kinlog_warnings, said_of
from kinlog.translator import inertia
from kinlog.translator.cache import facts_for, translate
from kinlog.translator.iris import shown

SOLVER_NAMES = {"fpk": "FPK", "fvk": "FVK", "fak": "FAK", "rnea": "RNEA", "aba": "ABA", "hd": "HybridDynamics",
                "rnea_derivatives": "RNEADerivatives", "aba_derivatives": "ABADerivatives", "minv": "MInverse",
                "crba": "CRBA", "jacobian": "Jacobian", "com": "CenterOfMass", "nle": "NonLinearEffects",
                "gravity": "GeneralizedGravity", "regressor": "JointTorqueRegressor", "centroidal": "Centroidal",
                "coriolis": "CoriolisMatrix", "energy": "Energy", "impulse": "ImpulseDynamics",
                "jacobian_dot": "JacobianTimeVariation", "frame_velocity_derivatives": "FrameVelocityDerivatives",
                "frame_acceleration_derivatives": "FrameAccelerationDerivatives"}
REFERENCES = {"world": "World", "local": "Local", "local_world_aligned": "LocalWorldAligned"}


class Synthesis:
    """Everything one synthesis produced, in memory."""

    def __init__(self, facts, model, ir, files, timings, rule_files=None):
        self.facts, self.model, self.ir, self.files, self.timings = facts, model, ir, files, timings
        self.rule_files = rule_files        # None: rules/*.lp; extensions add theirs (proof bundles need them)


_POLICY = re.compile(r"([a-z][a-z0-9_]*)(?:\(([^()]*)\))?")


def parse_policies(policies):
    """{name: "value" | "value(number)"} (the API's policies=, the CLI's --policy NAME=VALUE) as
    {name: (value, number or None)}; which names and values exist is the rules' business
    (rules/policy_<name>.lp), the syntax is checked here."""
    out = {}
    for name, text in (policies or {}).items():
        m = _POLICY.fullmatch(str(text).strip())
        if not re.fullmatch(r"[a-z][a-z0-9_]*", str(name)) or not m:
            raise QueryError(f"policy {name}={text}: expected NAME=VALUE or NAME=VALUE(NUMBER) in lower case, "
                             "e.g. articulated_inertia=cached, constraint_solve=damped(1e-6)")
        param = None
        if m.group(2) is not None:
            try:
                param = float(m.group(2))
            except ValueError:
                raise QueryError(f"policy {name}={text}: '{m.group(2)}' is not a number") from None
            if not math.isfinite(param):
                raise QueryError(f"policy {name}={text}: the parameter must be finite")
        _known_policy(str(name), m.group(1))
        out[str(name)] = (m.group(1), param)
    return out


def _known_policy(name, value):
    """A policy and value the installed rules declare (rules/policy_<name>.lp), else a QueryError naming
    the closest ones (the rules would refuse them too, but in terms of the query's nodes)."""
    from kinlog import catalog
    known = catalog.policies()
    if name not in known:
        raise QueryError(catalog.unknown("policy", name, known))
    if value not in known[name].values:
        raise QueryError(catalog.unknown(f"value of policy {name}", value, known[name].values,
                                         hint=f"; default {known[name].default}"))


def policy_nodes(query_iri, policies):
    """The kl:Policy nodes of parse_policies' result, for query `query_iri` (JSON-LD, kl: prefix)."""
    nodes = []
    for name, (value, param) in sorted(parse_policies(policies).items()):
        node = {"@id": f"{query_iri}:policy:{name}", "@type": "kl:Policy",
                "kl:policy-name": {"@id": "kl:" + name}, "kl:policy-value": {"@id": "kl:" + value}}
        if param is not None:
            node["kl:policy-parameter"] = {"@value": param, "@type": "http://www.w3.org/2001/XMLSchema#double"}
        nodes.append(node)
    return nodes


# Outputs a derivative solver gives by name (API outputs=[...], the query's kl:output); "M" is the
# mass matrix dtau/dqdd (kl:mass_matrix, out["mass_matrix"]), which rnea_derivatives gives on request.
# centroidal's are Pinocchio's Ag, hg, dAg, dhg (kl:ag, ...; Ag and hg by default); energy's its
# kinetic_energy, potential_energy and mechanical_energy (all three by default).
NAMED_OUTPUTS = {"rnea_derivatives": ("tau", "dtau_dq", "dtau_dqd", "M"),
                 "aba_derivatives": ("qdd", "dqdd_dq", "dqdd_dqd", "minv"),
                 "centroidal": ("Ag", "hg", "dAg", "dhg"),
                 "energy": ("kinetic_energy", "potential_energy", "mechanical_energy"),
                 "jacobian_dot": ("J", "dJ")}        # the frames' Jacobians too, on request (dJ alone by default)
NAMED_OUTPUT_TERMS = {"M": "mass_matrix", "Ag": "ag", "dAg": "dag", "J": "jacobian", "dJ": "jacobian_dot"}


# outputs=[(kind, entity)]: the query property each kind is
OUTPUT_KINDS = {"pose": "kl:pose-of", "twist": "kl:twist-of", "acceleration": "kl:acceleration-of",
                "torque": "kl:torque-of", "jacobian": "kl:jacobian-of",
                "classical_acceleration": "kl:classical-acceleration-of"}


def write_query(path, solver, root=None, outputs=None, gravity=None, base_acceleration=None, policies=None,
                reference=None, labels=None, drivers=None, contacts=None):
    """A query model (JSON-LD, kinlog vocabulary) for a solver named on the command line or in the API.
    outputs: (kind, IRI) pairs or a derivative solver's output names; labels: {frame IRI: the names the
    user gave it} (the outputs and inputs of that frame are named by the first, the others are aliases
    of them); drivers: [(kind, frame IRI, direction or None, classical)] with kind external_wrench or
    acceleration_constraint, a direction [linear; angular] (a row of the constraint: direction .
    acceleration = beta) and classical: on the classical acceleration of the frame's origin;
    contacts: [(frame IRI, "3d" | "6d")], an impulse query's rigid contacts."""
    if solver not in SOLVER_NAMES:
        raise QueryError(f"unknown query '{solver}'; known: {', '.join(sorted(SOLVER_NAMES))} or a query .jsonld file")
    node = {"@id": "urn:kinlog:query:" + solver, "@type": "kl:Query", "kl:solver": {"@id": "kl:" + SOLVER_NAMES[solver]}}
    graph = [node]
    if root:
        node["kl:root"] = {"@id": root}
    if gravity is not None:
        if not root:
            raise QueryError("a gravity vector needs a root frame to be seen by")
        acc = {"@id": "urn:kinlog:query:" + solver + ":base-acceleration",
               "@type": "https://comp-rob2b.github.io/metamodels/geometry/coordinates#AccelerationTwistCoordinate",
               "https://comp-rob2b.github.io/metamodels/geometry/coordinates#as-seen-by": {"@id": root},
               "https://comp-rob2b.github.io/metamodels/geometry/coordinates#angular-acceleration": {"@list": [0.0, 0.0, 0.0]},
               "https://comp-rob2b.github.io/metamodels/geometry/coordinates#linear-acceleration": {"@list": [-float(g) for g in gravity]}}
        graph.append(acc)
        node["kl:base-acceleration"] = {"@id": acc["@id"]}
    elif base_acceleration is not None:
        node["kl:base-acceleration"] = {"@id": base_acceleration}
    if reference is not None:
        if reference not in REFERENCES:
            raise QueryError(f"unknown reference '{reference}'; known: {', '.join(REFERENCES)}")
        node["kl:reference"] = {"@id": "kl:" + REFERENCES[reference]}
    kinds = OUTPUT_KINDS
    named = [o for o in outputs or [] if isinstance(o, str)]        # a derivative solver's outputs by name
    for name in named:
        if name not in NAMED_OUTPUTS.get(solver, ()):
            raise QueryError(f"unknown output '{name}' of {solver}; known: "
                             f"{', '.join(NAMED_OUTPUTS.get(solver, ())) or 'none (outputs are (kind, IRI) pairs)'}")
        node.setdefault("kl:output", []).append({"@id": "kl:" + NAMED_OUTPUT_TERMS.get(name, name)})
    for kind, iri in [o for o in outputs or [] if not isinstance(o, str)]:
        if kind not in kinds:
            raise QueryError(f"unknown output kind '{kind}'; known: {', '.join(kinds)}")
        node.setdefault(kinds[kind], []).append({"@id": iri})
    given = [(iri, name) for iri, names in (labels or {}).items() for name in ([names] if isinstance(names, str)
                                                                               else names)]
    for k, (iri, label) in enumerate(given):      # in the order given: a frame's first name is its C member's
        lab = {"@id": f"{node['@id']}:label:{k:0{len(str(len(given)))}d}", "kl:labels": {"@id": iri},
               "kl:label": label}
        node.setdefault("kl:output-label", []).append({"@id": lab["@id"]})
        graph.append(lab)
    width = len(str(max(len(drivers or []) - 1, 0)))
    for k, (kind, iri, direction, classical) in enumerate(drivers or []):
        # IRIs in the order given: beta, nu and the fext inputs follow their drivers' IRIs
        d = {"@id": f"{node['@id']}:driver:{k:0{width}d}", "kl:acts-on": {"@id": iri},
             "@type": "kl:ExternalWrench" if kind == "external_wrench" else "kl:AccelerationConstraint"}
        if direction is not None:
            d["kl:direction"] = {"@list": [float(x) for x in direction]}
        if classical:
            d["kl:classical-acceleration"] = True
        node.setdefault("kl:driver", []).append({"@id": d["@id"]})
        graph.append(d)
    width = len(str(max(len(contacts or []) - 1, 0)))
    for k, (iri, kind) in enumerate(contacts or []):     # numbered: the impulses stack in this order
        c = {"@id": f"{node['@id']}:contact:{k:0{width}d}", "@type": "kl:Contact", "kl:acts-on": {"@id": iri},
             "kl:contact-type": {"@id": "kl:" + IMPULSE_CONTACTS[kind]}}
        node.setdefault("kl:contact", []).append({"@id": c["@id"]})
        graph.append(c)
    pnodes = policy_nodes(node["@id"], policies)
    if pnodes:
        node["kl:policy"] = [{"@id": p["@id"]} for p in pnodes]
        graph += pnodes
    Path(path).write_text(json.dumps({"@context": {"kl": "https://w3id.org/kinlog/vocab#"}, "@graph": graph}, indent=1))
    return Path(path)


def synthesize(model_files, query_file, robot=None, query=None, context_map=None, validate_models=True,
               check_errors=True, extension_files=(), fact_hooks=(), rule_files=None, ir_hooks=(), policies=None,
               strict_inertia=False, recorded=(), origins=None):
    """Run the pipeline in memory; returns a Synthesis with the IR and the rendered files.
    With check_errors=False a model the rules find errors in still returns (IR None), for `explain`.
    Application extensions (extensions/) add model files, facts (fact_hooks(loaded, facts)), rule files
    and IR steps (ir_hooks(ir, model, facts) -> ir) without a pipeline of their own.
    policies: {name: value} added to the query file's kl:Query (see parse_policies).
    The inertia policy (translator/inertia.py) runs on the facts: impossible inertias are errors,
    non-physical ones warnings (recorded in the IR, interface.json and proofs) or, strict, errors.
    recorded: warnings of an earlier stage (an importer's) to record with them; origins: {imported
    JSON-LD file: the robot description it came from}, for messages."""
    t = {"start": time.perf_counter()}
    paths = [Path(p) for p in model_files] + [Path(query_file)] + [Path(p) for p in extension_files]
    for p in paths:
        if not p.exists():
            raise KinlogError(f"{p}: no such file")
    if policies:
        with tempfile.TemporaryDirectory(prefix="kinlog-policies.") as tmp:
            return synthesize(model_files, query_file, robot, query, context_map, validate_models, check_errors,
                              tuple(extension_files) + (_policy_file(Path(tmp), paths, context_map, policies),),
                              fact_hooks, rule_files, ir_hooks, strict_inertia=strict_inertia, recorded=recorded,
                              origins=origins)
    # Every warning the model gives is recorded (the IR's, interface.json's "warnings"), and issued once
    # to the caller with the importer's.
    with kinlog_warnings() as said:
        if fact_hooks:              # extensions read the RDF graph itself: no cached facts
            loaded, facts = translate(paths, context_map, validate_models)
            for hook in fact_hooks:
                hook(loaded, facts)
        else:
            facts = facts_for(paths, context_map, validate_models)
        accepted = inertia.check(facts, strict=strict_inertia,
                                 origins={str(Path(k)): str(v) for k, v in (origins or {}).items()})
    described = set((origins or {}).values())          # in the description's words, not the IRIs of its import
    model_warnings = list(dict.fromkeys(said_of(m, described) for m in [*recorded, *said, *accepted]))
    for message in model_warnings:
        warnings.warn(KinlogWarning(message), stacklevel=2)
    t["facts"] = time.perf_counter()
    if not any(f.pred == "query" for f in facts.facts):
        raise QueryError(f"{query_file}: no kl:Query in the query file")
    robot = c_identifier(robot or default_robot_name(model_files))
    query = c_identifier(query or Path(query_file).name.split(".")[0])
    function_name(robot, query)         # a name the solver may not take is refused before the rules run
    model = engine.run(facts.text(), files=rule_files)
    t["rules"] = time.perf_counter()
    if not check_errors and model.get("error"):
        return Synthesis(facts, model, None, {}, {})
    ir = build_ir(model, facts, robot, query)
    for hook in ir_hooks:
        ir = hook(ir, model, facts)
    ir["warnings"] = model_warnings
    files = {"ir.json": emit.ir_json(ir), **emit.render(ir)}
    t["emit"] = time.perf_counter()
    timings = {k: round(t[k] - t["start"], 4) for k in t if k != "start"}
    return Synthesis(facts, model, ir, files, timings, rule_files=rule_files)


def _policy_file(directory, paths, context_map, policies):
    """A JSON-LD file giving the query file's kl:Query the policies (the query model stays as it is)."""
    parse_policies(policies)
    queries = [q for (q,) in facts_for(paths, context_map, validate_models=False).table("query")]
    if len(queries) != 1:
        raise QueryError(f"policies need exactly one kl:Query in the query file, found {len(queries)}")
    nodes = policy_nodes(queries[0], policies)
    graph = [{"@id": queries[0], "kl:policy": [{"@id": p["@id"]} for p in nodes]}] + nodes
    out = directory / "policies.jsonld"
    out.write_text(json.dumps({"@context": {"kl": "https://w3id.org/kinlog/vocab#"}, "@graph": graph}, indent=1))
    return out


DYNAMICS = ("rnea", "aba", "hd", "rnea_derivatives", "aba_derivatives", "nle", "gravity", "regressor",
            "energy")   # named queries a default gravity applies to


# Pinocchio's rigid contacts by shorthand (impulse dynamics): 3d constrains the velocity of the frame's
# origin (CONTACT_3D), 6d the frame's spatial velocity (CONTACT_6D)
IMPULSE_CONTACTS = {"3d": "Contact3D", "6d": "Contact6D"}


# The queries that take frames (frames=): the outputs each gives of every frame.
FRAME_OUTPUTS = {"fpk": ("pose",), "fvk": ("pose", "twist"), "fak": ("pose", "twist", "acceleration"),
                 "jacobian": ("jacobian",), "jacobian_dot": ("jacobian",), "frame_velocity_derivatives": ("jacobian",),
                 "frame_acceleration_derivatives": ("jacobian",)}
# Pinocchio's contact models by shorthand: 6d constrains the frame's spatial acceleration (all six
# directions, CONTACT_6D), 3d the classical linear acceleration of its origin (CONTACT_3D)
CONTACTS = {"6d": ([[1.0 if i == j else 0.0 for j in range(6)] for i in range(6)], False),
            "3d": ([[1.0 if i == j else 0.0 for j in range(6)] for i in range(3)], True)}


# The queries of frames' Jacobian-shaped quantities (frames=, kl:jacobian-of; reference=, kl:reference).
FRAME_QUERIES = ("jacobian", "jacobian_dot", "frame_velocity_derivatives", "frame_acceleration_derivatives")


def named_query(path, solver, model_files, context_map=None, root=None, outputs=None, gravity=None,
                default_gravity=False, policies=None, frames=None, reference=None, constraints=None,
                wrenches=None, contacts=None):
    """Write the query file of a solver named on the command line or in the API: the root frame found
    by the rules unless given; with default_gravity, a dynamics query gets the model's own base
    acceleration when it has one, else gravity (0, 0, -9.81) in the root frame.
    frames: names or IRIs (frame_iris) of the frames whose poses (fpk), twists (fvk), accelerations
    (fak) or Jacobians (jacobian) are asked for, each output named after the frame as given;
    constraints: {frame: directions} for hd (contact_directions); wrenches: [frame, ...], an external
    wrench input each (hd, rnea); contacts: for impulse, {frame: "3d" | "6d"}, the impulses in this
    order."""
    if solver not in SOLVER_NAMES:
        write_query(None, solver)          # raises QueryError naming the known queries
    if root is None:
        root = root_frame(model_files, context_map)
    else:
        root = frame_iris(model_files, [root], context_map)[0]
    base = None
    if default_gravity and gravity is None and solver in DYNAMICS:
        base = base_acceleration(model_files, context_map)
        gravity = None if base else (0.0, 0.0, -9.81)
    frames = [frames] if isinstance(frames, str) else list(frames or [])
    wrenches = [wrenches] if isinstance(wrenches, str) else list(wrenches or [])
    constraints = dict(constraints or {})
    if frames and solver not in FRAME_OUTPUTS:
        raise QueryError(f"frames= is for the {', '.join(FRAME_OUTPUTS)} queries, not {solver}"
                         + ("; hybrid dynamics takes constraints= and wrenches=" if solver == "hd" else ""))
    if reference and solver not in FRAME_QUERIES + ("fak",):
        raise QueryError(f"reference= is for the {', '.join(FRAME_QUERIES)} queries (and fak's classical "
                         f"accelerations), not {solver}")
    if constraints and solver != "hd":
        raise QueryError(f"constraints= is for the hd query (hybrid dynamics), not {solver}")
    if wrenches and solver not in ("hd", "rnea"):
        raise QueryError(f"wrenches= is for the hd and rnea queries, not {solver}")
    if solver == "hd" and not constraints and not wrenches:
        raise QueryError("hd (hybrid dynamics) needs constraints= (API) / --constraint FRAME[:DIRS] (CLI), "
                         "acceleration constraints on frames, or wrenches= / --wrench FRAME, external wrench "
                         "inputs; without either it is aba (query='aba')")
    contacts = contact_list(solver, contacts)
    for what, names in (("frames", frames), ("wrenches", wrenches), ("constraints", list(constraints))):
        if len(set(names)) != len(names):
            raise QueryError(f"{what}= names '{shown(sorted({n for n in names if names.count(n) > 1})[0])}' twice")
    # outputs=[(kind, frame)] take frame names too (an IRI stands for itself)
    by_name = [f for k, f in (o for o in outputs or [] if not isinstance(o, str)) if k != "torque"]
    asked = list(dict.fromkeys(frames + list(constraints) + wrenches + by_name + [f for f, _k in contacts]))
    iris = dict(zip(asked, frame_iris(model_files, asked, context_map, root=root)))
    labels = {}                 # a frame asked for by several names (a link and its joint) has them all
    for name in asked:
        if name != iris[name]:
            labels.setdefault(iris[name], []).append(name)
    outputs = [o if isinstance(o, str) else (o[0], joint_iris(model_files, [o[1]], context_map)[0]) if o[0] == "torque"
               else (o[0], iris[o[1]]) for o in outputs or []]
    outputs += [(kind, iri) for iri in dict.fromkeys(iris[f] for f in frames) for kind in FRAME_OUTPUTS[solver]]
    drivers = [("acceleration_constraint", iris[f], row, classical)
               for f, dirs in constraints.items() for row, classical in contact_directions(f, dirs)]
    drivers += [("external_wrench", iris[f], None, False) for f in wrenches]
    contacts = [(iris[f], k) for f, k in contacts]
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    return write_query(path, solver, root=root, outputs=outputs, gravity=gravity, base_acceleration=base,
                       policies=policies, reference=reference, labels=labels, drivers=drivers,
                       contacts=contacts)


def contact_list(solver, contacts):
    """[(frame, "3d" | "6d")] of the API's contacts={frame: kind}, checked: impulse needs them, no other
    query takes them."""
    contacts = dict(contacts or {})
    if contacts and solver != "impulse":
        raise QueryError(f"contacts= is for the impulse query (impulse dynamics), not {solver}")
    if solver == "impulse" and not contacts:
        raise QueryError("impulse (impulse dynamics) needs contacts: contacts={frame: '3d' | '6d'} (API), "
                         "--contact FRAME[:3d|6d] (CLI)")
    out = []
    for frame, kind in contacts.items():
        k = str(kind).strip().lower()
        if k not in IMPULSE_CONTACTS:
            raise QueryError(f"contact on '{frame}': the kind is '3d' (the velocity of the frame's origin) or "
                             f"'6d' (its spatial velocity), not {kind!r}")
        out.append((frame, k))
    return out


def parse_contacts(specs):
    """{frame: kind} of the CLI's --contact FRAME[:3d|6d] (6d without a kind). A frame's name may hold
    ':' itself: only a tail that names a kind is taken for one."""
    out = {}
    for spec in specs or []:
        frame, kind = spec, "6d"
        head, sep, tail = spec.rpartition(":")
        if sep and head and tail.strip().lower() in IMPULSE_CONTACTS:
            frame, kind = head, tail
        if frame in out:
            raise QueryError(f"--contact names frame '{frame}' twice")
        out[frame] = kind
    return out


def parse_constraints(specs):
    """{frame: directions} of the CLI's --constraint FRAME[:DIRS] (DIRS as contact_directions; 6d when
    absent). A frame's name may itself hold ':' (an IRI, an MJCF name): only a tail that reads as
    directions is taken for them."""
    out = {}
    for spec in specs or []:
        frame, dirs = spec, "6d"
        head, sep, tail = spec.rpartition(":")
        if sep and head and (tail.strip().lower() in CONTACTS or re.fullmatch(r"[-+0-9.eE,; ]+", tail)):
            frame, dirs = head, tail
        if frame in out:
            raise QueryError(f"--constraint names frame '{shown(frame)}' twice")
        out[frame] = dirs
    return out


def contact_directions(frame, dirs):
    """[(row, classical)] of one constraint's directions: "6d" (Pinocchio's CONTACT_6D: the frame's
    spatial acceleration, all six directions), "3d" (CONTACT_3D: the classical linear acceleration of
    its origin, three directions), or rows of 6-vectors [linear; angular] on the spatial acceleration
    (row . a = beta), in the frame's axes; the text form "a,b,c,d,e,f;..." too (the CLI's)."""
    if isinstance(dirs, str) and dirs.strip().lower() in CONTACTS:
        rows, classical = CONTACTS[dirs.strip().lower()]
        return [(r, classical) for r in rows]
    if isinstance(dirs, str):
        try:
            dirs = [[float(x) for x in row.split(",")] for row in dirs.split(";") if row.strip()]
        except ValueError:
            raise QueryError(f"constraint on '{shown(frame)}': directions '{shown(dirs)}' are neither 6d, 3d nor rows "
                             "of six numbers 'a,b,c,d,e,f;...'") from None
    try:
        rows = [[float(x) for x in row] for row in dirs]
    except (TypeError, ValueError):
        raise QueryError(f"constraint on '{shown(frame)}': directions must be '6d', '3d' or rows of six numbers "
                         f"[linear; angular], not {shown(repr(dirs))}") from None
    if not rows:
        raise QueryError(f"constraint on '{shown(frame)}': no directions")
    for row in rows:
        if len(row) != 6 or not all(math.isfinite(x) for x in row) or not any(row):
            raise QueryError(f"constraint on '{shown(frame)}': direction {row} is not six finite numbers, not all zero "
                             "([linear; angular])")
    return [(r, False) for r in rows]


def frame_iris(model_files, names, context_map=None, root=None):
    """The frame IRIs of frame names, matched as written: a frame's IRI itself; a name Pinocchio's model
    gives a frame (frame_names: links = BODY, joints = JOINT and FIXED_JOINT frames, on the child side;
    MJCF sites); "universe", the root frame (root, or the model's); else the one frame whose IRI ends in
    /name/root, name-root, /name or :name. A name that fits no frame, or two, is a QueryError naming
    the candidates."""
    names = [names] if isinstance(names, str) else list(names)
    if not names:
        return []
    facts = facts_for([Path(m) for m in model_files], context_map, validate_models=False)
    from kinlog.translator.system import scoped_name
    frames = sorted(f for (f,) in facts.table("frame"))
    known = set(frames)
    table = frame_names(model_files, context_map)
    from kinlog.translator.tables import name_text
    kinds = {}                  # (name, frame) -> Pinocchio's frame types of that name
    for f, n, k in facts.table("frame_name"):
        kinds.setdefault((name_text(n), f), set()).add(str(k))
    out = []
    for name in names:
        if not isinstance(name, str) or not name:
            raise QueryError(f"frame {shown(repr(name))}: a frame is named by a non-empty string (its name or IRI)")
        if name in known:
            out.append(name)
            continue
        hits = sorted(table.get(name, ()))          # Pinocchio's name (in a system: PREFIX/name)
        pool, key = scoped_name(name, frames, facts.table("robot_instance"))   # PREFIX/<IRI tail> in a system
        if not hits and name == "universe":
            hits = [root or root_frame(model_files, context_map)]
        if not hits:
            for tails in ((f"{key}/root", f"{key}-root"), (key,)):       # a link's root frame first
                hits = [f for f in pool if any(f.endswith(t) and f[:-len(t)][-1:] in ("/", ":", "#") for t in tails)]
                if hits:
                    break
        if len(hits) > 1:       # an MJCF body and its site of one name: Pinocchio's getFrameId gives the body
            bodies = [h for h in hits if "body" in kinds.get((name, h), ())]
            if len(bodies) == 1 and all(kinds.get((name, h)) == {"op_frame"} for h in hits if h not in bodies):
                hits = bodies
        if len(hits) > 1:
            raise QueryError(f"frame '{shown(name)}': names two frames ({', '.join(f'<{h}>' for h in hits[:5])}); "
                             "give the frame's IRI")
        if not hits:
            from kinlog import catalog
            known_names = sorted(table)
            listed = ", ".join(shown(n, 60) for n in known_names[:30]) + \
                (f" and {len(known_names) - 30} more" if len(known_names) > 30 else "")
            raise QueryError(f"frame '{shown(name)}': no frame of the model has that name"
                             f"{catalog.suggest(name, known_names)} (the model's: {listed})")
        out.append(hits[0])
    return out


def frame_names(model_files, context_map=None):
    """{name: [frame IRIs]}: the names of frames as Pinocchio's model has them, which the importers write
    (kl:body-frame-name, kl:joint-frame-name, kl:fixed-joint-frame-name, kl:op-frame-name); besides, for
    frames no importer named (hand-written JSON-LD), a body's root frame (<body>/root, <body>-root) by the
    body's own name and the frame a joint moves (its child side) by the joint's."""
    rows = _model_summary(model_files, context_map, "frame-names", _frame_name_rows)
    out = {}
    for name, iri in rows:
        if iri not in out.setdefault(name, []):
            out[name].append(iri)
    return out


def _frame_name_rows(facts):
    from kinlog.codegen.names import own_names
    from kinlog.translator.tables import name_text
    rows = [[name_text(n), f] for f, n, _kind in facts.table("frame_name")]
    named = {n for n, _f in rows}
    frames = {f for (f,) in facts.table("frame")}
    generic = []
    bodies = sorted(b for (b,) in facts.table("body"))
    for b, n in own_names(bodies).items():
        generic += [[n, f] for f in (b + "/root", b + "-root") if f in frames]
    joints = own_names(sorted(j for (j,) in facts.table("joint")))
    if not set(joints.values()) <= named:        # which side of a joint is its child's: the rules' tree
        child = {j: r for r, j, _p, _d in engine.run(facts.text()).get("seg_joint")}
        generic += [[n, child[j]] for j, n in joints.items() if j in child]
    return rows + [r for r in generic if r[0] not in named]


def joint_iris(model_files, names, context_map=None):
    """The joint IRIs for joint names (the model's own, as solver.joints gives them) or IRIs; a name no
    joint has is a QueryError naming the closest."""
    if not names:
        return []
    from kinlog.codegen.names import own_names
    joints = sorted(j for (j,) in facts_for([Path(m) for m in model_files], context_map,
                                            validate_models=False).table("joint"))
    own = own_names(joints)
    by_name = {}
    for j in joints:
        by_name.setdefault(own[j], []).append(j)
    out = []
    for name in names:
        if name in joints:
            out.append(name)
        elif len(by_name.get(name, ())) == 1:
            out.append(by_name[name][0])
        else:
            from kinlog import catalog
            raise QueryError(f"joint {catalog.quoted(name)}: " + ("several joints have that name; give its IRI"
                                                                    if name in by_name
                             else f"no joint of the model has that name{catalog.suggest(name, by_name)} "
                                  f"(the model's: {', '.join(sorted(by_name))})"))
    return out


def add_floating_base(model_files, out_dir, context_map=None):
    """The model files plus one that puts a free-flyer joint between a new world frame and the model's
    root frame (translator/floating_base.py); returns (files, world frame IRI), the world being the
    root of the floating-base robot's queries."""
    from kinlog.translator.floating_base import floating_base, world_frame
    root = root_frame(model_files, context_map)
    origins = {f: o for f, o in facts_for([Path(m) for m in model_files], context_map,
                                          validate_models=False).table("frame_origin")}
    if root not in origins:
        raise QueryError(f"cannot add a floating base: the root frame {root} has no origin point")
    path = floating_base(root, origins[root], Path(out_dir) / "floating-base.jsonld")
    return list(model_files) + [path], world_frame(root)


# The rule files of root/1 and of every relation it depends on (tests/test_proofs.py derives the
# closure from the rules): a root frame is found from them alone, not the 76 files of a synthesis
# (clingo loads and grounds those in a quarter of a second on a 6-DoF arm, the rules of root in 0.02 s).
ROOT_RULES = ("joints.lp", "traversal.lp")


def root_frame(model_files, context_map=None):
    """The model's root frame (a query names one; SHACL requires it), found by the rules: the one frame
    no pose or joint leads to. A clear error when there are none or several."""
    for m in model_files:
        if not Path(m).exists():
            raise KinlogError(f"{m}: no such file")
    rules = [engine.RULES_DIR / f for f in ROOT_RULES]
    roots = _model_summary(model_files, context_map, "roots",
                           lambda facts: sorted(r for (r,) in engine.run(facts.text(), files=rules).get("root")))
    if len(roots) != 1:
        raise QueryError(f"cannot pick a root frame for the query: the model has {len(roots)} "
                         f"({', '.join(roots) or 'none'}); give a query file with kl:root (API: root=)")
    return roots[0]


def _model_summary(model_files, context_map, what, compute):
    """compute(the model's unvalidated facts), a JSON list, remembered by what the facts depend on (the
    facts cache's key: the files, their paths, the translator and the limits) and the toolchain (rules,
    engine).

    Why: every named query on a robot first asks for its root frame (all the rules run on the whole
    robot, a second or more at 1000 joints) and, for dynamics, its base acceleration; both are
    functions of the model alone. A hit reads neither the facts (decoding them is another second at
    1000 joints) nor runs the rules; an absent or damaged entry is recomputed."""
    import hashlib
    from kinlog.base import seal
    from kinlog.base.paths import cache_dir, toolchain_files
    from kinlog.translator.cache import _key
    from kinlog.translator.contexts import context_map as full_map
    paths = [Path(m) for m in model_files]
    h = hashlib.sha256(f"kinlog-model-{what}-1\0".encode() + _key(paths, full_map(context_map), False).encode())
    for p in toolchain_files():
        h.update(str(p).encode() + b"\0" + p.read_bytes() + b"\0")
    entry = cache_dir("models") / h.hexdigest()
    def valid(rows):      # strings, or rows of strings
        return isinstance(rows, list) and all(isinstance(r, str) or (isinstance(r, list) and all(
            isinstance(x, str) for x in r)) for r in rows)
    try:
        out = json.loads(seal.read(entry) or b"null")
        if valid(out):
            return out
    except ValueError:
        pass
    out = compute(facts_for(paths, context_map, validate_models=False))
    if valid(out):
        seal.write(entry, json.dumps(out))
    return out


def base_acceleration(model_files, context_map=None):
    """The model's own base acceleration (e.g. a mounting's gravity compensation), if it has exactly one."""
    accs = _model_summary(model_files, context_map, "base-accelerations",
                          lambda facts: [a[0] for a in facts.table("acceleration_coord")])
    return accs[0] if len(accs) == 1 else None


def default_robot_name(model_files):
    p = Path(model_files[0]).resolve()
    return p.parent.name if p.parent.name not in ("", "models") else p.stem


# model formats kinlog imports into JSON-LD (translator/): suffix -> importer module
IMPORTERS = {".urdf": "urdf", ".xacro": "xacro", ".xml": "mjcf"}


def imported(models):
    """Whether `models` are in a format kinlog imports (rather than JSON-LD read as it is)."""
    return any(Path(m).suffix.lower() in IMPORTERS for m in models)


def import_models(models, out_dir, robot=None, package_path=None, record=None, mimic=False, xacro_env=False,
                  base_iri=None):
    """The JSON-LD model files for `models`: JSON-LD files as they are; one URDF, xacro or MJCF file
    imported into out_dir (package_path: xacro's package map {name: dir}; xacro_env: a xacro file may
    read the environment, $(env), $(optenv), $(cwd); mimic: URDF <mimic> joints
    follow their leaders, Pinocchio's mimic=True, instead of being independent). The importers'
    KinlogWarnings are issued and, with record (a list), appended to it, so that the synthesis can
    record them. Returns (files, robot name or None)."""
    import warnings
    from kinlog.base.errors import KinlogWarning
    models = [Path(m) for m in models]
    kinds = {m.suffix.lower() for m in models}
    if not imported(models):
        return models, robot
    if len(models) != 1:
        raise KinlogError(f"{', '.join(map(str, models))}: a {'/'.join(sorted(kinds & set(IMPORTERS)))} robot is "
                          "one file, not to be mixed with other model files")
    src, kind = models[0], IMPORTERS[models[0].suffix.lower()]
    if not src.exists():
        raise KinlogError(f"{src}: no such file")
    with warnings.catch_warnings(record=True) as seen, extra_for(src, kind):
        warnings.simplefilter("always")
        if kind == "urdf":
            from kinlog.translator.urdf import import_urdf
            files = import_urdf(src, Path(out_dir), mimic=mimic, base_iri=base_iri)
        elif kind == "xacro":
            from kinlog.translator.xacro import import_xacro
            files = import_xacro(src, Path(out_dir), package_path=package_path, mimic=mimic, env=xacro_env,
                                 base_iri=base_iri)
        else:
            from kinlog.translator.mjcf import import_mjcf
            files = import_mjcf(src, Path(out_dir), base_iri=base_iri)
    for w in seen:
        if issubclass(w.category, KinlogWarning):       # the element by the description's name
            w.message = KinlogWarning(said_of(str(w.message), {str(src)}))
        warnings.warn(w.message, w.category, stacklevel=2)
        if record is not None and issubclass(w.category, KinlogWarning):
            record.append(str(w.message))
    name = src.name[:-len(".urdf.xacro")] if src.name.lower().endswith(".urdf.xacro") else src.stem
    return [Path(f) for f in files if "queries" not in Path(f).parts], robot or name


# the optional packages an importer needs: module -> (kinlog's extra that installs it, what it reads)
EXTRAS = {"xacro": ("xacro", "xacro"), "mujoco": ("mjcf", "MJCF")}


class extra_for:
    """An importer whose optional package is not installed: one line naming the extra to install."""

    def __init__(self, src, kind):
        self.src, self.kind = src, kind

    def __enter__(self):
        return self

    def __exit__(self, kind, error, tb):
        module = (getattr(error, "name", None) or "").split(".")[0]
        if isinstance(error, ModuleNotFoundError) and module in EXTRAS:
            extra, what = EXTRAS[module]
            raise KinlogError(f"{self.src}: reading a {what} file needs the Python package {module}, which is "
                              f"not installed: pip install 'kinlog[{extra}]'") from None
        return False


def origins_of(original, files):
    """{imported JSON-LD file: the description it came from} (empty when nothing was imported)."""
    original = [Path(m) for m in original]
    if len(original) != 1 or not imported(original):
        return {}
    return {str(f): str(original[0]) for f in files}


def check_output(out, force=False, file=False):
    """Raise OutputError when kinlog may not write its output directory (file=True: a file) at `out`: what
    is there is not kinlog's (base/atomic.py output_refusal, file_refusal say why)."""
    why = (atomic.file_refusal if file else atomic.output_refusal)(out, force)
    if why:
        raise OutputError(why)


def write_outputs(syn, out_dir, compile_lib=True, proofs=False, force=False):
    """Write the files (the compiled library and demo, the proof bundle, the self-contained C package's
    build files and dyn2b subset) atomically into out_dir, marked as kinlog's (base/atomic.py
    OUTPUT_MARKER). An existing out_dir is replaced when kinlog wrote it or it is empty; anything else
    there (a user's directory or file) raises OutputError, unless force."""
    out_dir = Path(out_dir).resolve()
    check_output(out_dir, force)                    # before any work; publish_dir checks again
    tmp = atomic.private_dir(out_dir)
    try:
        for name, text in syn.files.items():
            (tmp / name).write_text(text)
        package.write_package(syn.ir, syn.files, tmp)
        if proofs:
            from kinlog.proofs import write_proofs
            write_proofs(syn, tmp / "proofs")
        fn = syn.ir["function"]
        if compile_lib:
            build.compile_solver(tmp / f"{fn}.c", tmp / f"lib{fn}.so", tmp / f"{fn}_demo.c", tmp / f"{fn}_demo")
        try:
            atomic.publish_dir(tmp, out_dir, force, what=f"kinlog synth: {fn}")
        except FileExistsError as e:         # something appeared there meanwhile
            raise OutputError(str(e)) from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out_dir
