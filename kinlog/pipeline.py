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
from pathlib import Path

from kinlog.base import atomic
from kinlog.codegen import build, emit, package
from kinlog.codegen.ir import build_ir
from kinlog.codegen.names import c_identifier, function_name
from kinlog.datalog import engine
from kinlog.base.errors import KinlogError, QueryError
from kinlog.translator import inertia
from kinlog.translator.cache import facts_for, translate

SOLVER_NAMES = {"fpk": "FPK", "fvk": "FVK", "fak": "FAK", "rnea": "RNEA", "aba": "ABA", "hd": "HybridDynamics",
                "rnea_derivatives": "RNEADerivatives", "aba_derivatives": "ABADerivatives", "minv": "MInverse",
                "crba": "CRBA", "jacobian": "Jacobian", "com": "CenterOfMass", "nle": "NonLinearEffects",
                "gravity": "GeneralizedGravity", "regressor": "JointTorqueRegressor"}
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
        out[str(name)] = (m.group(1), param)
    return out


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
NAMED_OUTPUTS = {"rnea_derivatives": ("tau", "dtau_dq", "dtau_dqd", "M"),
                 "aba_derivatives": ("qdd", "dqdd_dq", "dqdd_dqd", "minv")}
NAMED_OUTPUT_TERMS = {"M": "mass_matrix"}


def write_query(path, solver, root=None, outputs=None, gravity=None, base_acceleration=None, policies=None,
                reference=None):
    """A query model (JSON-LD, kinlog vocabulary) for a solver named on the command line or in the API."""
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
    kinds = {"pose": "kl:pose-of", "twist": "kl:twist-of", "acceleration": "kl:acceleration-of", "torque": "kl:torque-of",
             "jacobian": "kl:jacobian-of"}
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
    policies: {name: value} added to the query file's kl:Query (issue 19; see parse_policies).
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
                              fact_hooks, rule_files, ir_hooks)
    if fact_hooks:              # extensions read the RDF graph itself: no cached facts
        loaded, facts = translate(paths, context_map, validate_models)
        for hook in fact_hooks:
            hook(loaded, facts)
    else:
        facts = facts_for(paths, context_map, validate_models)
    accepted = inertia.check(facts, strict=strict_inertia,
                             origins={str(Path(k)): str(v) for k, v in (origins or {}).items()})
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
    ir["warnings"] = list(recorded) + list(accepted)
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


DYNAMICS = ("rnea", "aba", "hd", "rnea_derivatives", "aba_derivatives", "nle", "gravity", "regressor")   # named queries a default gravity applies to


def named_query(path, solver, model_files, context_map=None, root=None, outputs=None, gravity=None,
                default_gravity=False, policies=None, frames=None, reference=None):
    """Write the query file of a solver named on the command line or in the API: the root frame found
    by the rules unless given; with default_gravity, a dynamics query gets the model's own base
    acceleration when it has one, else gravity (0, 0, -9.81) in the root frame."""
    if solver not in SOLVER_NAMES:
        write_query(None, solver)          # raises QueryError naming the known queries
    if root is None:
        root = root_frame(model_files, context_map)
    base = None
    if default_gravity and gravity is None and solver in DYNAMICS:
        base = base_acceleration(model_files, context_map)
        gravity = None if base else (0.0, 0.0, -9.81)
    if (frames or reference) and solver != "jacobian":
        raise QueryError(f"frames= and reference= are for the jacobian query, not {solver}")
    outputs = list(outputs or []) + [("jacobian", f) for f in frame_iris(model_files, frames or [], context_map)]
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    return write_query(path, solver, root=root, outputs=outputs, gravity=gravity, base_acceleration=base,
                       policies=policies, reference=reference)


def frame_iris(model_files, names, context_map=None):
    """The frame IRIs for frame or link names: a frame's IRI itself, or the one frame whose IRI ends in
    /name/root, name-root, /name or :name (a link by its name is its root frame, as Pinocchio's BODY
    frame). A name that fits no frame, or several, is a QueryError naming the candidates."""
    if not names:
        return []
    facts = facts_for([Path(m) for m in model_files], context_map, validate_models=False)
    from kinlog.translator.system import scoped_name
    frames = sorted(f for (f,) in facts.table("frame"))
    out = []
    for name in names:
        if name in frames:
            out.append(name)
            continue
        pool, key = scoped_name(name, frames, facts.table("robot_instance"))   # PREFIX/name in a system
        for tails in ((f"{key}/root", f"{key}-root"), (key,)):       # a link's root frame first
            hits = [f for f in pool if any(f.endswith(t) and f[:-len(t)][-1:] in ("/", ":", "#") for t in tails)]
            if hits:
                break
        if len(hits) != 1:
            raise QueryError(f"frame '{name}': {'no frame of the model' if not hits else 'several frames'} "
                             f"({', '.join(hits[:5]) or 'known: ' + ', '.join(frames[:8]) + ' ...'})")
        out.append(hits[0])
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


def root_frame(model_files, context_map=None):
    """The model's root frame (a query names one; SHACL requires it), found by the rules: the one frame
    no pose or joint leads to. A clear error when there are none or several."""
    for m in model_files:
        if not Path(m).exists():
            raise KinlogError(f"{m}: no such file")
    roots = _model_summary(model_files, context_map, "roots",
                           lambda facts: sorted(r for (r,) in engine.run(facts.text()).get("root")))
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
    try:
        out = json.loads(seal.read(entry) or b"null")
        if isinstance(out, list) and all(isinstance(r, str) for r in out):
            return out
    except ValueError:
        pass
    out = compute(facts_for(paths, context_map, validate_models=False))
    if all(isinstance(r, str) for r in out):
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


def import_models(models, out_dir, robot=None, package_path=None, record=None, mimic=False, xacro_env=False):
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
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        if kind == "urdf":
            from kinlog.translator.urdf import import_urdf
            files = import_urdf(src, Path(out_dir), mimic=mimic)
        elif kind == "xacro":
            from kinlog.translator.xacro import import_xacro
            files = import_xacro(src, Path(out_dir), package_path=package_path, mimic=mimic, env=xacro_env)
        else:
            from kinlog.translator.mjcf import import_mjcf
            files = import_mjcf(src, Path(out_dir))
    for w in seen:
        warnings.warn(w.message, w.category, stacklevel=2)
        if record is not None and issubclass(w.category, KinlogWarning):
            record.append(str(w.message))
    name = src.name[:-len(".urdf.xacro")] if src.name.lower().endswith(".urdf.xacro") else src.stem
    return [Path(f) for f in files if "queries" not in Path(f).parts], robot or name


def origins_of(original, files):
    """{imported JSON-LD file: the description it came from} (empty when nothing was imported)."""
    original = [Path(m) for m in original]
    if len(original) != 1 or not imported(original):
        return {}
    return {str(f): str(original[0]) for f in files}


def write_outputs(syn, out_dir, compile_lib=True, proofs=False):
    """Write the files (the compiled library and demo, the proof bundle, the self-contained C package's
    build files and dyn2b subset) atomically into out_dir."""
    out_dir = Path(out_dir).resolve()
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
        atomic.publish_dir(tmp, out_dir)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out_dir
