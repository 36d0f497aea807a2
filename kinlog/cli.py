"""kinlog command line: synth, show, explain, import, check-proofs, list.

Every subcommand that reads a robot takes the same inputs as kinlog.synthesize: a URDF, xacro or MJCF
description or JSON-LD models, and a named query or a query file (one parser, one resolver:
kinlog.api.prepare). Every error is one line in the user's terms and exit status 2; no traceback.
"""
import argparse
import sys
from pathlib import Path

from kinlog import catalog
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
    return list(getattr(args, "context_map", None) or [])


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


def _prepare(args, models=None):
    """The synthesis inputs the options name (kinlog.api.prepare, as kinlog.synthesize reads them)."""
    from kinlog import pipeline
    from kinlog.api import prepare
    from kinlog.translator.contexts import parse_map_entries
    named = not Path(args.query).suffix
    constraint, wrench = getattr(args, "constraint", None), getattr(args, "wrench", None)
    contact = getattr(args, "contact", None)
    if not named and (args.frame or args.reference or args.floating_base or constraint or wrench or contact):
        from kinlog.base.errors import QueryError
        raise QueryError("--frame, --reference, --constraint, --wrench and --floating-base apply to a named query "
                         "(fpk, rnea, jacobian, ...); a query file names its root (kl:root), frames (kl:jacobian-of, "
                         "kl:pose-of, ...), reference (kl:reference), drivers (kl:driver) and contacts (kl:contact) "
                         "itself")
    spec = None if models else _system_spec(args)
    _progress(args, "reading the model")
    return prepare(models or spec or args.models, args.query, robot=args.robot,
                   context_map=parse_map_entries(_context_map(args)), floating_base=args.floating_base,
                   policies=_policies(args) if named else None, package_path=parse_package_paths(args.package_path),
                   mimic=args.mimic, xacro_env=args.xacro_env, frames=args.frame, reference=args.reference,
                   constraints=pipeline.parse_constraints(constraint) if constraint else None, wrenches=wrench,
                   contacts=pipeline.parse_contacts(contact) if contact else None)


def _synthesized(args, work, **kw):
    """pipeline.synthesize on prepared inputs, with errors in the user's terms."""
    from kinlog import messages, pipeline
    from kinlog.translator.contexts import parse_map_entries
    try:
        return pipeline.synthesize(work.models, work.query, robot=work.robot, query=args.name or work.name,
                                   context_map=parse_map_entries(_context_map(args)),
                                   validate_models=not args.no_validate,
                                   policies=None if work.named else _policies(args), recorded=work.warnings,
                                   origins=work.imported, **kw)
    except KinlogError as e:
        raise messages.in_user_terms(e, work.origins) from None


def _writable(out, what="--out"):
    """Fail before any work when the output cannot be written where it is asked for."""
    import os
    import tempfile
    parent = Path(out).resolve().parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        os.rmdir(tempfile.mkdtemp(prefix=f".{Path(out).name}.probe.", dir=parent))
    except OSError as e:
        raise KinlogError(f"{what} {out}: cannot write there ({e.strerror or e})") from None


def cmd_synth(args):
    """Read the model and the query as kinlog.synthesize does, synthesize, write the C package."""
    from kinlog import pipeline
    pipeline.check_output(args.out, args.force)        # a user's directory or file: refused before any work
    _writable(args.out)
    work = _prepare(args)
    _progress(args, "synthesizing")
    syn = _synthesized(args, work, strict_inertia=args.strict_inertia)
    _progress(args, "compiling" + (" and writing proofs" if args.proofs else ""))
    try:
        out = pipeline.write_outputs(syn, args.out, compile_lib=not args.no_compile, proofs=args.proofs,
                                     force=args.force)
    except PermissionError as e:
        raise KinlogError(f"--out {args.out}: cannot write there ({e.strerror})") from None
    print(f"{out}: {syn.ir['function']} ({len(syn.ir['schedule'])} closures, "
          f"{len(syn.ir['joints'])} joints) in {syn.timings['emit']:.3f} s")
    return 0


def _system_spec(args):
    """The system the options name: --instance/--floating-instance/--grasp (kinlog.systems), else None
    (model files, a JSON-LD system file among them, are read as kinlog.synthesize reads them)."""
    from kinlog import systems
    from kinlog.base.errors import QueryError
    named = [(t, False) for t in getattr(args, "instance", None) or []] + \
        [(t, True) for t in getattr(args, "floating_instance", None) or []]
    if not named:
        if getattr(args, "grasp", None):
            raise QueryError("--grasp joins instances of a system: give them with --instance")
        if not args.models:
            raise QueryError("no model: give model files, or a system's --instance options")
        return None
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
    _progress(args, f"composing {len(instances)} instances")
    return systems.system(instances, grasps=[systems.parse_grasp(g) for g in args.grasp or []],
                          name=args.robot or "system")


def cmd_import(args):
    """A robot description (URDF, xacro, MJCF) as JSON-LD models, and one query file per classic solver."""
    import shutil
    from kinlog import messages, pipeline
    from kinlog.base import atomic
    model = Path(args.model).resolve()
    if not pipeline.imported([model]):
        raise KinlogError(f"{args.model}: kinlog imports .urdf, .xacro and MJCF .xml descriptions "
                          "(JSON-LD models are read as they are)")
    if not model.exists():
        raise KinlogError(f"{model}: no such file")
    pipeline.check_output(args.out, args.force)
    _writable(args.out)
    _progress(args, f"importing {args.model}")
    # imported into a private directory beside --out, then published whole as kinlog's (as synth does)
    out = Path(args.out)
    tmp = atomic.private_dir(out.resolve())
    try:
        try:
            files, _name = pipeline.import_models([model], tmp / "models", package_path=parse_package_paths(
                args.package_path), mimic=args.mimic, xacro_env=args.xacro_env, base_iri=args.base_iri)
        except KinlogError as e:
            raise messages.in_user_terms(e, messages.Origins(descriptions=[model])) from None
        files = [Path(f).relative_to(tmp / "models") for f in files]
        queries = sorted(p.relative_to(tmp / "models") for p in (tmp / "models" / "queries").glob("*.jsonld"))
        atomic.publish_dir(tmp / "models", out.resolve(), args.force, what=f"kinlog import: {args.model}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    for f in dict.fromkeys([*files, *queries]):
        print(out / f)
    return 0


def cmd_explain(args):
    from kinlog.proofs import explain
    if len(args.models) < 2:
        raise KinlogError("explain needs model files and then the fact to explain")
    *models, fact = args.models
    work = _prepare(args, models)
    _progress(args, "synthesizing and explaining")
    print(explain(_synthesized(args, work, check_errors=False), fact))
    return 0


def cmd_check_proofs(args):
    from kinlog.datalog import checker
    from kinlog.proofs import bundle_dir, installed_rules
    bundle = bundle_dir(args.bundle)
    _progress(args, f"checking {bundle}")
    rules = args.rules or installed_rules(bundle)
    return checker.main([str(bundle)] + [x for r in rules for x in ("--rules", str(r))])


def cmd_list(args):
    print("Named queries (kinlog synth MODEL --query NAME; kinlog.synthesize(model, query=NAME)):")
    for name, what in catalog.QUERIES.items():
        print(f"  {name:18s} {what}")
    print("\nPolicies (--policy NAME=VALUE; kinlog.synthesize(..., policies={NAME: VALUE})):")
    for p in catalog.policies().values():
        values = " | ".join(f"{v} (default)" if v == p.default else v for v in p.values)
        print(f"  {p.name:20s} {values}")
    from kinlog.targets import ROOT, robot_queries, robots
    if (ROOT / "Makefile").exists():        # a checkout: the make <robot>-<query> targets
        print(f"\nRobots of this checkout ({ROOT}), as make <robot>-<query> targets:")
        for robot in robots():
            print(f"{robot.name:12s} {robot.description}")
            print(f"{'':12s} make targets: {' '.join(f'{robot.name}-{q}' for q in robot_queries(robot.name))}")
    return 0


def cmd_show(args):
    from kinlog import messages, show
    parts = show.PARTS if args.part == "all" else (args.part,)
    show.output_format(args.out)                 # a bad --out fails before any synthesis
    if show.output_format(args.out) is not None:
        show.dot_program()                       # so does a missing graphviz
    from kinlog import pipeline
    pipeline.check_output(args.out, args.force, file=True)
    _writable(args.out)
    work = _prepare(args)
    try:
        out, syn, err = show.show(work.models, work.query, args.out, parts=parts, robot=work.robot,
                                  query=args.name or work.name, context_map=_context_map_of(args),
                                  validate_models=not args.no_validate,
                                  progress=lambda what: _progress(args, what), dpi=args.dpi,
                                  policies=None if work.named else _policies(args), origins=work.imported)
    except KinlogError as e:
        raise messages.in_user_terms(e, work.origins) from None
    if err is not None:
        print(f"kinlog: warning: {messages.in_user_terms(err, work.origins)} (drawn: the chain only)", file=sys.stderr)
    what = syn.ir["function"] if syn.ir else "model"
    n = len(syn.ir["schedule"]) if syn.ir else 0
    frames, reached = len(syn.model.get("frame")), len(syn.model.get("depth"))
    unreached = f", {frames - reached} not reached from the root" if frames != reached else ""
    print(f"{out}: {what} ({frames} frames{unreached}, {n} closures)")
    return 0


def _context_map_of(args):
    from kinlog.translator.contexts import parse_map_entries
    return parse_map_entries(_context_map(args))


def _progress(args, what):
    if not args.quiet:
        print(f"kinlog: {what} ...", file=sys.stderr, flush=True)


EPILOG = {
    "kinlog": f"""named queries (kinlog list describes them, and the policies):
  {catalog.query_list()}

examples:
  kinlog list
  kinlog synth panda.urdf --query rnea --out panda_rnea
  kinlog show panda.urdf --query rnea --out panda-rnea.png
  kinlog SUBCOMMAND --help""",
    "synth": """examples:
  kinlog synth panda.urdf --query rnea --out panda_rnea && cmake -S panda_rnea -B b && cmake --build b
  kinlog synth robot.urdf.xacro --query jacobian --frame tool0 --out robot_jacobian
  kinlog synth solo12.urdf --query aba --floating-base --out solo12_aba
  kinlog synth scene.xml --query crba --out arm_crba
  kinlog synth models/kinova-gen3/*.jsonld --query models/queries/fpk.jsonld --proofs --out gen3-fpk
  kinlog synth --instance left=gen3.urdf@0,0.3,0,0,0,0 --instance right=gen3.urdf@0,-0.3,0,0,0,0 \
      --query rnea --robot dual --out build/dual-rnea        # a system: joints left/joint1 ... right/joint7
  kinlog synth models/dual-arm/dual-arm.system.jsonld --query aba --out build/dual-aba   # docs/systems.md

writes OUT/<robot>_<query>.c/.h, lib<robot>_<query>.so, a demo program, ir.json and interface.json, and
makes OUT a C package that builds on its own: the dyn2b files it uses, CMakeLists.txt (shared and
static libraries, install rules, find_package(<robot>_<query>)) and a pkg-config file""",
    "import": """examples:
  kinlog import panda.urdf --out models/panda
  kinlog synth models/panda/panda.jsonld --query rnea --out panda-rnea

writes the robot's JSON-LD models into OUT and one query per classic solver into OUT/queries/""",
    "explain": """examples:
  kinlog explain panda.urdf --query rnea 'edge_class("https://w3id.org/kinlog/robots/panda/joint/panda_joint3",tree)'
  kinlog explain models/kinova-gen3/*.jsonld --query models/queries/fpk.jsonld \\
      'depth("https://w3id.org/kinlog/robots/kinova/gen3/7dof/link3-root",3)'
  kinlog explain models/kinova-gen3/*.jsonld --query models/queries/fpk.jsonld \\
      'edge_class("https://w3id.org/kinlog/robots/kinova/gen3/7dof/joint3",tree)'""",
    "check-proofs": """examples:
  kinlog synth panda.urdf --query rnea --proofs --out panda-rnea
  kinlog check-proofs panda-rnea

checks the bundle's rules against the installed ones unless --rules says which; exits 0 when the
bundle verifies, 1 when it is rejected, 2 when it cannot be read""",
    "list": """examples:
  kinlog list""",
    "show": """examples:
  kinlog show panda.urdf --query rnea --out panda-rnea.png
  kinlog show panda.urdf --query fpk --part chain --out panda-chain.svg
  kinlog show models/kinova-gen3/*.jsonld --query models/queries/fpk.jsonld --out gen3.dot

chain: frames (short name, depth) in one cluster per body; edges labelled by their pose or joint,
tree solid, back dashed red, cross dotted blue. schedule: closures in order, one cluster per sweep,
arrows from the closure writing a variable to those reading it. .png/.svg/.pdf need graphviz `dot`.""",
}

MODELS_HELP = "a robot description (one .urdf, .xacro or MJCF .xml file) or JSON-LD model files"
QUERY_HELP = (f"a named query -- {catalog.query_list()} -- or a query .jsonld file (kinlog list describes "
              "them; a named dynamics query uses the model's own base acceleration if it has one, else gravity "
              "0 0 -9.81 in the root frame, as the Python API does)")


def _model_options(sp, validate=True):
    """The options every subcommand that reads a model takes (kinlog.synthesize's arguments)."""
    sp.add_argument("--robot", help="robot name for generated identifiers (default: the description's name or the "
                                    "model's folder)")
    sp.add_argument("--mimic", action="store_true",
                    help="URDF/xacro <mimic> joints follow their leaders (q = k q_leader + offset, no entry of "
                         "their own in q/qd/tau; Pinocchio's mimic=True); a dangling <mimic> is then an error. "
                         "Default: independent joints (Pinocchio's mimic=False)")
    sp.add_argument("--package-path", action="append", metavar="NAME=DIR",
                    help="xacro: the directory of ROS package NAME, for $(find NAME) and package://NAME "
                         "(repeatable; also ROS_PACKAGE_PATH, directories holding packages)")
    sp.add_argument("--xacro-env", action="store_true",
                    help="xacro: let the file read the environment ($(env NAME), $(optenv NAME), $(cwd)); "
                         "refused by default (docs/imports.md, 'What a xacro file may do')")
    sp.add_argument("--context-map", action="append", metavar="PREFIX=DIR",
                    help="resolve JSON-LD contexts under URL PREFIX from local DIR (repeatable; "
                         "also KINLOG_CONTEXT_MAP='P=D;P=D')")
    if validate:
        sp.add_argument("--no-validate", action="store_true", help="skip SHACL validation")


def _query_options(sp):
    sp.add_argument("--query", required=True, help=QUERY_HELP)
    sp.add_argument("--name", help="query name for generated identifiers (default: the query's name)")
    sp.add_argument("--frame", action="append", metavar="FRAME",
                    help="--query fpk, fvk, fak or jacobian: a frame (Pinocchio's frame name: a link, joint or "
                         "MJCF site; or an IRI) whose pose, twist, acceleration or Jacobian to compute, named "
                         "pose_FRAME, ...; repeatable (default: every named frame; jacobian: the leaf frames)")
    sp.add_argument("--constraint", action="append", metavar="FRAME[:DIRS]",
                    help="--query hd: an acceleration constraint on FRAME, as Pinocchio's contacts: DIRS 6d (the "
                         "default: the frame's spatial acceleration, CONTACT_6D), 3d (the classical linear "
                         "acceleration of its origin, CONTACT_3D) or rows of [linear; angular] 'a,b,c,d,e,f;...' "
                         "in the frame's axes; the input beta holds the desired value of every row; repeatable")
    sp.add_argument("--wrench", action="append", metavar="FRAME",
                    help="--query hd or rnea: an external wrench input fext_FRAME, [force; torque] on the robot in "
                         "FRAME's axes about its origin; repeatable")
    sp.add_argument("--contact", action="append", metavar="FRAME[:3d|6d]",
                    help="--query impulse: a rigid contact on FRAME (a frame name or an IRI), as Pinocchio's "
                         "RigidConstraintModel: 6d (the default) its spatial velocity, 3d the velocity of its "
                         "origin; repeatable, the impulses in this order")
    sp.add_argument("--reference", choices=("world", "local", "local_world_aligned"),
                    help="--query jacobian: the Jacobians' reference frame, as Pinocchio's (default: world)")
    sp.add_argument("--floating-base", action="store_true",
                    help="a free-flyer joint (Pinocchio's JointModelFreeFlyer, root_joint) from a world frame to "
                         "the model's root frame; q starts with the base pose [x y z qx qy qz qw], qd/qdd/tau "
                         "with the base's [linear; angular] (tau: [force; torque]) in the base frame; gravity "
                         "(0, 0, -9.81) in the world frame")
    names = ", ".join(f"{p.name}={'|'.join(p.values)}" for p in catalog.policies().values())
    sp.add_argument("--policy", action="append", metavar="NAME=VALUE",
                    help=f"a computational policy ({names}; e.g. constraint_solve=damped(1e-6); kinlog list gives "
                         "the defaults); repeatable")


def parser():
    from kinlog import __version__
    raw = argparse.RawDescriptionHelpFormatter
    p = argparse.ArgumentParser(prog="kinlog", description="Synthesize robot kinematics and dynamics solvers in C.",
                                epilog=EPILOG["kinlog"], formatter_class=raw)
    p.add_argument("--version", action="version", version=f"kinlog {__version__}")
    p.add_argument("--quiet", action="store_true", help="no progress messages on stderr")
    sub = p.add_subparsers(dest="command", required=True, metavar="SUBCOMMAND",
                           title="subcommands (kinlog SUBCOMMAND --help for each)")

    def add(name, help_text, aliases=()):
        sp = sub.add_parser(name, help=help_text, description=help_text[0].upper() + help_text[1:] + ".",
                            epilog=EPILOG[name], formatter_class=raw, aliases=list(aliases))
        # `kinlog synth --quiet ...` as well as `kinlog --quiet synth ...`
        sp.add_argument("--quiet", action="store_true", default=argparse.SUPPRESS,
                        help="no progress messages on stderr")
        return sp

    s = add("synth", "synthesize a solver in C from a robot model (URDF, xacro, MJCF or JSON-LD) and a query")
    s.add_argument("models", nargs="*", metavar="MODEL",
                   help=MODELS_HELP + ", or one JSON-LD system file (kl:System); none with --instance")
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
    _query_options(s)
    s.add_argument("--out", required=True, help="output directory, written whole and marked as kinlog's "
                   "(.kinlog-output); one kinlog wrote is replaced atomically, anything else there is refused")
    s.add_argument("--force", action="store_true",
                   help="replace --out even if it is a directory kinlog did not write, or a file")
    s.add_argument("--proofs", action="store_true", help="also write a proof bundle for every IR element")
    s.add_argument("--no-compile", action="store_true", help="only write C sources and the IR")
    s.add_argument("--strict-inertia", action="store_true",
                   help="refuse non-physical or degenerate inertias (negative or zero principal moments, "
                        "triangle inequality violated) instead of accepting each with a warning")
    _model_options(s)
    s.set_defaults(func=cmd_synth)

    w = add("show", "draw the kinematic chain and the schedule of a synthesis with graphviz")
    w.add_argument("models", nargs="+", metavar="MODEL", help=MODELS_HELP)
    _query_options(w)
    w.add_argument("--out", required=True, metavar="FILE", help="the picture: FILE.png, FILE.svg, FILE.pdf or FILE.dot "
                   "(an existing file is replaced only with --force)")
    w.add_argument("--force", action="store_true", help="replace an existing --out file")
    w.add_argument("--part", choices=("all", "chain", "schedule"), default="all",
                   help="what to draw (default: all -- the chain and the schedule as two clusters)")
    w.add_argument("--dpi", type=int, help="resolution of a .png (graphviz default: 96)")
    _model_options(w)
    w.set_defaults(func=cmd_show)

    e = add("explain", "print the proof tree of a derived fact")
    e.add_argument("models", nargs="+", metavar="MODEL... FACT",
                   help=MODELS_HELP + ', then a derived atom, e.g. \'depth("https://.../link3-root",3)\'')
    _query_options(e)
    _model_options(e)
    e.set_defaults(func=cmd_explain)

    u = add("import", "convert a robot description (URDF, xacro or MJCF) into JSON-LD models and queries",
            aliases=("import-urdf",))
    u.add_argument("model", metavar="MODEL", help="the .urdf, .xacro or MJCF .xml file")
    u.add_argument("--out", required=True, help="output directory for the JSON-LD files, written whole and marked "
                   "as kinlog's (.kinlog-output); one kinlog wrote is replaced atomically, anything else refused")
    u.add_argument("--force", action="store_true",
                   help="replace --out even if it is a directory kinlog did not write, or a file")
    u.add_argument("--base-iri", help="IRI prefix for the robot's entities (default: https://w3id.org/kinlog/robots/NAME/)")
    _model_options(u, validate=False)
    u.set_defaults(func=cmd_import)

    c = add("check-proofs", "independently verify a proof bundle written by synth --proofs")
    c.add_argument("bundle", metavar="BUNDLE", help="the output directory of synth --proofs (or its proofs/ folder)")
    c.add_argument("--rules", action="append",
                   help="require the bundle's rules to equal the .lp files of this directory; repeatable (default: "
                        "the installed rules, and the installed extensions' for a bundle that uses them)")
    c.set_defaults(func=cmd_check_proofs)

    lst = add("list", "list the named queries, the policies and their values (and a checkout's make targets)")
    lst.set_defaults(func=cmd_list)
    return p


_SHOWN = set()


def _show_warning(message, category, filename, lineno, file=None, line=None):
    # one line per warning, like errors (the default format adds the source line of the warn() call), once
    if str(message) not in _SHOWN:
        _SHOWN.add(str(message))
        print(f"kinlog: warning: {message}", file=sys.stderr if file is None else file)


def main(argv: "list[str] | None" = None) -> int:
    """The `kinlog` command: returns its exit status (0, or 2 after a one-line error)."""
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
    except BrokenPipeError:             # `kinlog list | head`: the reader has gone; stop as a Unix tool does
        import os
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except KinlogError as e:
        print(f"kinlog: error: {e}", file=sys.stderr)
        return 2
    except (OSError, ValueError) as e:   # e.g. URDF importer errors, unreadable files
        print(f"kinlog: error: {e}", file=sys.stderr)
        return 2
