"""kinlog command line: synth, import-urdf, explain, check-proofs, list, show.

Every error is one line naming the file and @id, and a non-zero exit; no traceback for user errors.
"""
import argparse
import sys
from pathlib import Path


from kinlog.base.errors import KinlogError



def parse_package_paths(entries):
    """--package-path NAME=DIR entries as {name: dir}."""
    out = {}
    for e in entries or []:
        name, sep, d = e.partition("=")
        if not sep or not name or not d:
            raise KinlogError(f"--package-path {e!r}: expected NAME=DIR")
        out[name] = d
    return out


def _context_map(args):
    return list(args.context_map or [])


def _policies(args):
    """--policy NAME=VALUE options as {name: value} (pipeline.parse_policies checks them)."""
    from kinlog.base.errors import QueryError
    out = {}
    for p in getattr(args, "policy", None) or []:
        name, sep, value = p.partition("=")
        if not sep or name in out:
            raise QueryError(f"--policy {p}: expected NAME=VALUE, each name once (e.g. articulated_inertia=cached)")
        out[name.strip()] = value.strip()
    return out


def cmd_synth(args):
    """Import the model if it is a URDF, write a named query's file, synthesize, write the package.
    Generated inputs live in a private temporary folder beside --out, removed afterwards."""
    import shutil
    import tempfile
    from kinlog import pipeline
    from kinlog.translator.contexts import parse_map_entries
    out_parent = Path(args.out).resolve().parent
    out_parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=f".{Path(args.out).name}.inputs.", dir=out_parent))
    try:
        cmap = parse_map_entries(_context_map(args))
        recorded = []
        models, robot, origins = _system_models(args, cmap, work)
        if models is None:
            models, robot = pipeline.import_models(args.models, work / "model", args.robot,
                                                   package_path=parse_package_paths(args.package_path),
                                                   record=recorded, mimic=args.mimic, xacro_env=args.xacro_env)
            origins = pipeline.origins_of(args.models, models)
        query, named = args.query, not Path(args.query).suffix
        world = None
        if args.floating_base:          # a free flyer from a world frame to the base (the query's root)
            if not named:
                from kinlog.base.errors import QueryError
                raise QueryError("--floating-base applies to a named query (fpk, rnea, ...); a query file "
                                 "names its own root")
            models, world = pipeline.add_floating_base(models, work / "floating", cmap)
        if named:             # a named query needs the model's root frame (SHACL requires kl:root)
            query_file = pipeline.named_query(work / f"{query}.jsonld", query, models, cmap, default_gravity=True,
                                              root=world, gravity=(0.0, 0.0, -9.81)
                                              if world and query in pipeline.DYNAMICS else None,
                                              policies=_policies(args), frames=args.frame,
                                              reference=args.reference)
        else:
            if args.frame or args.reference:
                from kinlog.base.errors import QueryError
                raise QueryError("--frame and --reference apply to the named query jacobian; a query file "
                                 "names its frames (kl:jacobian-of) and reference (kl:reference) itself")
            query_file = Path(query)
        _progress(args, "synthesizing")
        syn = pipeline.synthesize(models, query_file, robot=robot, query=args.name or (query if named else None),
                                  context_map=cmap, validate_models=not args.no_validate,
                                  policies=None if named else _policies(args),
                                  strict_inertia=args.strict_inertia, recorded=recorded, origins=origins)
        _progress(args, "compiling" + (" and writing proofs" if args.proofs else ""))
        out = pipeline.write_outputs(syn, args.out, compile_lib=not args.no_compile, proofs=args.proofs)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"{out}: {syn.ir['function']} ({len(syn.ir['schedule'])} closures, "
          f"{len(syn.ir['joints'])} joints) in {syn.timings['emit']:.3f} s")
    return 0


def _system_models(args, cmap, work):
    """(model files, robot name, origins) of a system: --instance/--floating-instance/--grasp options, or
    one JSON-LD file describing a kl:System; (None, None, None) for a robot."""
    from kinlog import systems
    from kinlog.base.errors import QueryError
    named = [(t, False) for t in args.instance or []] + [(t, True) for t in args.floating_instance or []]
    if named:
        if args.models:
            raise QueryError("a system is its --instance options; give no model files besides them "
                             f"({', '.join(args.models)})")
        instances = {}
        for text, floating in named:
            prefix, inst = systems.parse_instance(text, floating)
            if prefix in instances:
                raise QueryError(f"--instance {text}: two instances have the prefix '{prefix}'; every instance "
                                 "needs its own")
            instances[prefix] = inst
        spec = systems.system(instances, grasps=[systems.parse_grasp(g) for g in args.grasp or []],
                              name=args.robot or "system")
    elif args.grasp:
        raise QueryError("--grasp joins instances of a system: give them with --instance")
    else:
        if not args.models:
            raise QueryError("no model: give model files, or a system's --instance options")
        spec = systems.as_system(args.models, cmap, not args.no_validate)
        if spec is None:
            return None, None, None
    if args.floating_base:
        raise QueryError("--floating-base does not apply to a system: mount an instance floating "
                         "(--floating-instance) instead")
    _progress(args, f"composing {len(spec.instances)} instances")
    files, origins = systems.compose(spec, work / "system", cmap, parse_package_paths(args.package_path), args.mimic,
                                     args.xacro_env)
    return files, args.robot or spec.name, origins


def cmd_import_urdf(args):
    from kinlog.translator.urdf import import_urdf
    _progress(args, f"importing {args.urdf}")
    files = import_urdf(args.urdf, args.out, base_iri=args.base_iri, mimic=args.mimic)
    for f in files:
        print(f)
    return 0


def cmd_explain(args):
    from kinlog import pipeline
    from kinlog.proofs import explain
    from kinlog.translator.contexts import parse_map_entries
    if len(args.models) < 2:
        raise KinlogError("explain needs model files and then the fact to explain")
    *models, fact = args.models
    _progress(args, "synthesizing and explaining")
    syn = pipeline.synthesize(models, args.query, context_map=parse_map_entries(_context_map(args)),
                              check_errors=False)
    print(explain(syn, fact))
    return 0


def cmd_check_proofs(args):
    from kinlog.datalog import checker
    _progress(args, f"checking {args.bundle}")
    rules = args.rules if isinstance(args.rules, list) else [args.rules] if args.rules else []
    return checker.main([str(args.bundle)] + [x for r in rules for x in ("--rules", str(r))])


def cmd_list(args):
    from kinlog.targets import robots, robot_queries
    for robot in robots():
        print(f"{robot.name:12s} {robot.description}")
        print(f"{'':12s} make targets: {' '.join(f'{robot.name}-{q}' for q in robot_queries(robot.name))}")
    return 0


def cmd_show(args):
    import tempfile
    from kinlog import pipeline, show
    from kinlog.translator.contexts import parse_map_entries
    cmap = parse_map_entries(_context_map(args))
    parts = show.PARTS if args.part == "all" else (args.part,)
    show.output_format(args.out)                 # a bad --out fails before any synthesis
    with tempfile.TemporaryDirectory(prefix="kinlog-show-") as tmp:
        query, name = args.query, args.name
        if not Path(query).suffix:               # a solver name, as for synth
            name = name or query
            query = pipeline.named_query(Path(tmp) / f"{query}.jsonld", query, args.models, cmap,
                                         default_gravity=True)
        out, syn, err = show.show(args.models, query, args.out, parts=parts, robot=args.robot, query=name,
                                  context_map=cmap, validate_models=not args.no_validate,
                                  progress=lambda what: _progress(args, what), dpi=args.dpi)
    if err is not None:
        print(f"kinlog: warning: {err} (drawn: the chain only)", file=sys.stderr)
    what = syn.ir["function"] if syn.ir else "model"
    n = len(syn.ir["schedule"]) if syn.ir else 0
    frames, reached = len(syn.model.get("frame")), len(syn.model.get("depth"))
    unreached = f", {frames - reached} not reached from the root" if frames != reached else ""
    print(f"{out}: {what} ({frames} frames{unreached}, {n} closures)")
    return 0


def _progress(args, what):
    if not args.quiet:
        print(f"kinlog: {what} ...", file=sys.stderr, flush=True)


EPILOG = {
    "kinlog": """examples:
  kinlog list
  kinlog synth models/kinova-gen3/*.jsonld --query rnea --out build/gen3-rnea
  kinlog show models/kinova-gen3/*.jsonld --query rnea --out gen3-rnea.png
  kinlog SUBCOMMAND --help""",
    "synth": """examples:
  kinlog synth models/kinova-gen3/*.jsonld --query rnea --out build/gen3-rnea
  kinlog synth models/kinova-gen3/*.jsonld --query models/queries/fpk.jsonld --proofs --out build/gen3-fpk
  kinlog synth build/models/panda/*.jsonld --query aba --robot panda --out build/panda-aba
  kinlog synth panda.urdf --query rnea --out panda_rnea && cmake -S panda_rnea -B b && cmake --build b
  kinlog synth --instance left=gen3.urdf@0,0.3,0,0,0,0 --instance right=gen3.urdf@0,-0.3,0,0,0,0 \
      --query rnea --robot dual --out build/dual-rnea        # a system: joints left/joint1 ... right/joint7
  kinlog synth models/dual-arm/dual-arm.system.jsonld --query aba --out build/dual-aba   # docs/systems.md

writes OUT/<robot>_<query>.c/.h, lib<robot>_<query>.so, a demo program, ir.json and interface.json, and
makes OUT a C package that builds on its own: the dyn2b files it uses, CMakeLists.txt (shared and
static libraries, install rules, find_package(<robot>_<query>)) and a pkg-config file""",
    "import-urdf": """examples:
  kinlog import-urdf panda.urdf --out build/models/panda
  kinlog synth build/models/panda/*.jsonld --query rnea --out build/panda-rnea

writes the robot's JSON-LD models into OUT and one query per solver into OUT/queries/""",
    "explain": """examples:
  kinlog explain models/kinova-gen3/*.jsonld --query models/queries/fpk.jsonld \\
      'depth("https://w3id.org/kinlog/robots/kinova/gen3/7dof/link3-root",3)'
  kinlog explain models/kinova-gen3/*.jsonld --query models/queries/fpk.jsonld \\
      'edge_class("https://w3id.org/kinlog/robots/kinova/gen3/7dof/joint3",tree)'""",
    "check-proofs": """examples:
  kinlog synth models/kinova-gen3/*.jsonld --query rnea --proofs --out build/gen3-rnea
  kinlog check-proofs build/gen3-rnea/proofs --rules rules

exits 0 when the bundle verifies, 1 when it is rejected, 2 when it cannot be read""",
    "list": """examples:
  kinlog list
  make panda-rnea        # one of the <robot>-<query> targets""",
    "show": """examples:
  kinlog show models/kinova-gen3/*.jsonld --query rnea --out gen3-rnea.png
  kinlog show models/kinova-gen3/*.jsonld --query fpk --part chain --out gen3-chain.svg
  kinlog show build/models/panda/panda.jsonld --query build/models/panda/queries/panda-rnea.jsonld --out panda.dot

chain: frames (short name, depth) in one cluster per body; edges labelled by their pose or joint,
tree solid, back dashed red, cross dotted blue. schedule: closures in order, one cluster per sweep,
arrows from the closure writing a variable to those reading it. .png/.svg/.pdf need graphviz `dot`.""",
}


def parser():
    raw = argparse.RawDescriptionHelpFormatter
    p = argparse.ArgumentParser(prog="kinlog", description="Synthesize robot kinematics and dynamics solvers in C.",
                                epilog=EPILOG["kinlog"], formatter_class=raw)
    p.add_argument("--quiet", action="store_true", help="no progress messages on stderr")
    sub = p.add_subparsers(dest="command", required=True, metavar="SUBCOMMAND",
                           title="subcommands (kinlog SUBCOMMAND --help for each)")

    def add(name, help_text):
        sp = sub.add_parser(name, help=help_text, description=help_text[0].upper() + help_text[1:] + ".",
                            epilog=EPILOG[name], formatter_class=raw)
        # `kinlog synth --quiet ...` as well as `kinlog --quiet synth ...`
        sp.add_argument("--quiet", action="store_true", default=argparse.SUPPRESS,
                        help="no progress messages on stderr")
        return sp

    def ctx(sp):
        sp.add_argument("--context-map", action="append", metavar="PREFIX=DIR",
                        help="resolve JSON-LD contexts under URL PREFIX from local DIR (repeatable; "
                             "also KINLOG_CONTEXT_MAP='P=D;P=D')")

    s = add("synth", "synthesize a solver in C from a robot model (URDF, xacro, MJCF or JSON-LD) and a query")
    s.add_argument("models", nargs="*", metavar="MODEL",
                   help="JSON-LD model files, or one .urdf, .xacro or MJCF .xml robot description, or one JSON-LD "
                        "system file (kl:System); none with --instance")
    s.add_argument("--instance", action="append", metavar="PREFIX=MODEL[@x,y,z,r,p,y][:PARENT]",
                   help="a robot instance of a system: its model (a file, a folder of JSON-LD files, or files "
                        "joined by ','), its pose w.r.t. its parent (m, rad; default identity) and parent frame "
                        "PREFIX/FRAME (default the world); its names are PREFIX/name. Repeatable, in the order "
                        "of the system's joint space")
    s.add_argument("--floating-instance", action="append", metavar="PREFIX=MODEL[@x,y,z,r,p,y][:PARENT]",
                   help="an instance mounted by a free flyer at that pose (an object to carry); repeatable")
    s.add_argument("--grasp", action="append", metavar="KIND:PREFIX/FRAME=PREFIX/FRAME[@NAME]",
                   help="a grasp of a system: weld or point, an end-effector frame holding an object frame; it "
                        "closes a loop (aba gives qdd and each grasp's wrench on the object); repeatable")
    s.add_argument("--query", required=True, help="query model (.jsonld) or a solver name: fpk fvk fak rnea aba hd "
                   "rnea_derivatives aba_derivatives minv crba jacobian com nle gravity regressor "
                   "(a named dynamics query uses the model's own base acceleration if it has one, else gravity "
                   "0 0 -9.81 in the root frame, as the Python API does)")
    s.add_argument("--out", required=True, help="output directory (replaced atomically)")
    s.add_argument("--robot", help="robot name for generated identifiers (default: the model's folder)")
    s.add_argument("--name", help="query name for generated identifiers (default: the query file's stem)")
    s.add_argument("--proofs", action="store_true", help="also write a proof bundle for every IR element")
    s.add_argument("--frame", action="append", metavar="FRAME",
                   help="--query jacobian: a frame (IRI, frame or link name) whose Jacobian to compute; repeatable "
                        "(default: the leaf frames)")
    s.add_argument("--reference", choices=("world", "local", "local_world_aligned"),
                   help="--query jacobian: the Jacobians' reference frame, as Pinocchio's (default: world)")
    s.add_argument("--floating-base", action="store_true",
                   help="a free-flyer joint (Pinocchio's JointModelFreeFlyer, root_joint) from a world frame to "
                        "the model's root frame; q starts with the base pose [x y z qx qy qz qw], qd/qdd/tau "
                        "with the base's [linear; angular] (tau: [force; torque]) in the base frame; gravity "
                        "(0, 0, -9.81) in the world frame")
    s.add_argument("--no-compile", action="store_true", help="only write C sources and the IR")
    s.add_argument("--no-validate", action="store_true", help="skip SHACL validation")
    s.add_argument("--policy", action="append", metavar="NAME=VALUE",
                   help="a computational policy, e.g. articulated_inertia=cached, constraint_solve=damped(1e-6) "
                        "(rules/policy_<name>.lp lists each one's values and default); repeatable")
    s.add_argument("--strict-inertia", action="store_true",
                   help="refuse non-physical or degenerate inertias (negative or zero principal moments, "
                        "triangle inequality violated) instead of accepting each with a warning")
    s.add_argument("--mimic", action="store_true",
                   help="URDF/xacro <mimic> joints follow their leaders (q = k q_leader + offset, no entry of "
                        "their own in q/qd/tau; Pinocchio's mimic=True); a dangling <mimic> is then an error. "
                        "Default: independent joints (Pinocchio's mimic=False)")
    s.add_argument("--package-path", action="append", metavar="NAME=DIR",
                   help="xacro: the directory of ROS package NAME, for $(find NAME) and package://NAME "
                        "(repeatable; also ROS_PACKAGE_PATH, directories holding packages)")
    s.add_argument("--xacro-env", action="store_true",
                   help="xacro: let the file read the environment ($(env NAME), $(optenv NAME), $(cwd)); "
                        "refused by default (docs/imports.md, 'What a xacro file may do')")
    ctx(s)
    s.set_defaults(func=cmd_synth)

    u = add("import-urdf", "convert a URDF robot description into JSON-LD models and queries")
    u.add_argument("urdf", metavar="URDF", help="the .urdf file")
    u.add_argument("--out", required=True, help="output directory for the JSON-LD files")
    u.add_argument("--base-iri", help="IRI prefix for the robot's entities (default: https://w3id.org/kinlog/robots/NAME/)")
    u.add_argument("--mimic", action="store_true",
                   help="<mimic> joints follow their leaders (kl:mimic-coupled; Pinocchio's mimic=True)")
    u.set_defaults(func=cmd_import_urdf)

    e = add("explain", "print the proof tree of a derived fact")
    e.add_argument("models", nargs="+", metavar="MODEL... FACT",
                   help='model files, then a derived atom, e.g. \'depth("https://.../link3-root",3)\'')
    e.add_argument("--query", required=True, help="query model (.jsonld)")
    ctx(e)
    e.set_defaults(func=cmd_explain)

    c = add("check-proofs", "independently verify a proof bundle written by synth --proofs")
    c.add_argument("bundle", metavar="BUNDLE", help="the bundle directory (OUT/proofs of synth --proofs)")
    c.add_argument("--rules", action="append",
                   help="also require the bundle's rules to equal the .lp files of this directory; repeatable "
                        "(an extension's bundle: --rules rules --rules extensions/rules)")
    c.set_defaults(func=cmd_check_proofs)

    lst = add("list", "list the robots and queries available as make <robot>-<query> targets")
    lst.set_defaults(func=cmd_list)

    w = add("show", "draw the kinematic chain and the schedule of a synthesis with graphviz")
    w.add_argument("models", nargs="+", metavar="MODEL", help="JSON-LD model files")
    w.add_argument("--query", required=True, help="query model (.jsonld) or a solver name: fpk fvk fak rnea aba hd "
                   "rnea_derivatives aba_derivatives minv")
    w.add_argument("--out", required=True, metavar="FILE", help="the picture: FILE.png, FILE.svg, FILE.pdf or FILE.dot")
    w.add_argument("--part", choices=("all", "chain", "schedule"), default="all",
                   help="what to draw (default: all -- the chain and the schedule as two clusters)")
    w.add_argument("--dpi", type=int, help="resolution of a .png (graphviz default: 96)")
    w.add_argument("--robot", help="robot name for identifiers (default: the model's folder)")
    w.add_argument("--name", help="query name for identifiers (default: the query's name)")
    w.add_argument("--no-validate", action="store_true", help="skip SHACL validation")
    ctx(w)
    w.set_defaults(func=cmd_show)
    return p


def _show_warning(message, category, filename, lineno, file=None, line=None):
    # one line per warning, like errors (the default format adds the source line of the warn() call)
    print(f"kinlog: warning: {message}", file=sys.stderr if file is None else file)


def main(argv=None):
    import warnings
    p = parser()
    args, rest = p.parse_known_args(argv)
    # Positionals after an option (`explain MODEL... --query Q FACT`) land in `rest`: they are models.
    if rest:
        if args.command in ("synth", "explain", "show") and not any(r.startswith("-") for r in rest):
            args.models += rest
        else:
            p.error(f"unrecognized arguments: {' '.join(rest)}")
    warnings.showwarning = _show_warning
    try:
        return args.func(args)
    except KinlogError as e:
        print(f"kinlog: error: {e}", file=sys.stderr)
        return 2
    except (OSError, ValueError) as e:   # e.g. URDF importer errors, unreadable files
        print(f"kinlog: error: {e}", file=sys.stderr)
        return 2
