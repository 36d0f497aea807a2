"""kinlog command line: synth, import-urdf, explain, check-proofs, list.

Every error is one line naming the file and @id, and a non-zero exit; no traceback for user errors.
"""
import argparse
import sys
from pathlib import Path

from kinlog.errors import KinlogError

ROOT = Path(__file__).resolve().parent.parent


def _context_map(args):
    return list(args.context_map or [])


def cmd_synth(args):
    from kinlog import pipeline
    from translator.contexts import parse_map_entries
    query = args.query
    if not Path(query).suffix:
        if query not in pipeline.SOLVER_NAMES:
            pipeline.write_query(None, query)   # raises QueryError naming the known queries
        # a named query needs the model's root frame (SHACL requires kl:root); without it every
        # `--query fpk` on a JSON-LD model failed with "A query names exactly one root frame"
        root = _root_frame(args.models, parse_map_entries(_context_map(args)))
        tmp = Path(args.out).resolve().parent / f".{Path(args.out).name}.query.jsonld"
        tmp.parent.mkdir(parents=True, exist_ok=True)
        query_file = pipeline.write_query(tmp, query, root=root)
    else:
        query_file, tmp = Path(query), None
    try:
        _progress(args, "synthesizing")
        # a named query's temporary file is ".<out>.query.jsonld": its stem would name the function "x"
        syn = pipeline.synthesize(args.models, query_file, robot=args.robot,
                                  query=args.name or (query if tmp is not None else None),
                                  context_map=parse_map_entries(_context_map(args)),
                                  validate_models=not args.no_validate)
        _progress(args, "compiling" + (" and writing proofs" if args.proofs else ""))
        out = pipeline.write_outputs(syn, args.out, compile_lib=not args.no_compile, proofs=args.proofs)
    finally:
        if tmp is not None and tmp.exists():
            tmp.unlink()
    print(f"{out}: {syn.ir['function']} ({len(syn.ir['schedule'])} closures, "
          f"{len(syn.ir['joints'])} joints) in {syn.timings['emit']:.3f} s")
    return 0


def _root_frame(models, cmap):
    """The one frame no pose or joint leads to (as kinlog.api does for gravity), or a clear error."""
    from datalog import engine
    from kinlog.errors import QueryError
    from translator.facts import flatten
    from translator.load import load_models
    for m in models:
        if not Path(m).exists():
            raise KinlogError(f"{m}: no such file")
    roots = sorted(r for (r,) in engine.run(flatten(load_models(models, cmap)).text()).get("root"))
    if len(roots) != 1:
        raise QueryError(f"cannot pick a root frame for the query: the model has {len(roots)} "
                         f"({', '.join(roots)}); give a query file with kl:root")
    return roots[0]


def cmd_import_urdf(args):
    from translator.urdf import import_urdf
    files = import_urdf(args.urdf, args.out, base_iri=args.base_iri)
    for f in files:
        print(f)
    return 0


def cmd_explain(args):
    from kinlog.proofs import explain
    if len(args.models) < 2:
        raise KinlogError("explain needs model files and then the fact to explain")
    *models, fact = args.models
    print(explain(models, args.query, fact, context_map=_context_map(args)))
    return 0


def cmd_check_proofs(args):
    from datalog import checker
    return checker.main([str(args.bundle)] + (["--rules", str(args.rules)] if args.rules else []))


def cmd_list(args):
    from kinlog.targets import robots, QUERY_NAMES
    for robot in robots():
        print(f"{robot.name:12s} {robot.description}")
    print("queries: " + " ".join(QUERY_NAMES))
    return 0


def _progress(args, what):
    if not args.quiet:
        print(f"kinlog: {what} ...", file=sys.stderr, flush=True)


def parser():
    p = argparse.ArgumentParser(prog="kinlog", description="Synthesize robot kinematics and dynamics solvers in C.")
    p.add_argument("--quiet", action="store_true", help="no progress messages")
    sub = p.add_subparsers(dest="command", required=True)

    def ctx(sp):
        sp.add_argument("--context-map", action="append", metavar="PREFIX=DIR",
                        help="resolve JSON-LD contexts under URL PREFIX from local DIR (repeatable; "
                             "also KINLOG_CONTEXT_MAP='P=D;P=D')")

    s = sub.add_parser("synth", help="synthesize a solver: MODEL... --query FILE|NAME --out DIR")
    s.add_argument("models", nargs="+", metavar="MODEL", help="JSON-LD model files")
    s.add_argument("--query", required=True, help="query model (.jsonld) or a solver name: fpk fvk fak rnea aba")
    s.add_argument("--out", required=True, help="output directory (replaced atomically)")
    s.add_argument("--robot", help="robot name for generated identifiers (default: the model's folder)")
    s.add_argument("--name", help="query name for generated identifiers (default: the query file's stem)")
    s.add_argument("--proofs", action="store_true", help="also write a proof bundle for every IR element")
    s.add_argument("--no-compile", action="store_true", help="only write C sources and the IR")
    s.add_argument("--no-validate", action="store_true", help="skip SHACL validation")
    ctx(s)
    s.set_defaults(func=cmd_synth)

    u = sub.add_parser("import-urdf", help="convert a URDF to JSON-LD models: FILE --out DIR")
    u.add_argument("urdf")
    u.add_argument("--out", required=True)
    u.add_argument("--base-iri", help="IRI prefix for the robot's entities")
    u.set_defaults(func=cmd_import_urdf)

    e = sub.add_parser("explain", help="print the proof tree of a derived fact")
    e.add_argument("models", nargs="+", metavar="MODEL... FACT",
                   help='model files, then a derived atom, e.g. \'depth("https://.../link3-root",6)\'')
    e.add_argument("--query", required=True)
    ctx(e)
    e.set_defaults(func=cmd_explain)

    c = sub.add_parser("check-proofs", help="independently verify a proof bundle")
    c.add_argument("bundle")
    c.add_argument("--rules", help="also require the bundle's rules to equal this rules directory")
    c.set_defaults(func=cmd_check_proofs)

    lst = sub.add_parser("list", help="robots and queries available as make targets")
    lst.set_defaults(func=cmd_list)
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
        if args.command in ("synth", "explain") and not any(r.startswith("-") for r in rest):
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
