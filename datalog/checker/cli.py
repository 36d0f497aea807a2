"""The command line: python -m kinlog.datalog.checker BUNDLE [--rules DIR] [--quiet]."""

import sys

from .errors import Reject
from .checks import Checker


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    rules_dir = None
    quiet = False
    pos = []
    while argv:
        a = argv.pop(0)
        if a == "--rules":
            if not argv:
                print("usage: python -m kinlog.datalog.checker BUNDLE [--rules DIR] [--quiet]", file=sys.stderr)
                return 2
            rules_dir = (rules_dir or []) + [argv.pop(0)]
        elif a in ("-q", "--quiet"):
            quiet = True
        else:
            pos.append(a)
    if len(pos) != 1:
        print("usage: python -m kinlog.datalog.checker BUNDLE [--rules DIR] [--quiet]", file=sys.stderr)
        return 2
    try:
        c = Checker(pos[0], rules_dir)
        ok = c.run()
    except Reject as e:
        print(f"REJECTED: {e}")
        return 1
    except (OSError, ValueError, KeyError) as e:
        print(f"cannot read bundle {pos[0]}: {e}", file=sys.stderr)
        return 2
    if not ok:
        for f in c.failures:
            print("FAIL " + f)
        print(f"REJECTED: {len(c.failures)} failing step(s)")
        return 1
    if not quiet:
        for n in c.notes[:20]:
            print("note: " + n)
        n = len(c.proofs.get("nodes", {}))
        print(f"VERIFIED: {n} proof nodes, {len(c.ir.get('closures') or {})} closures, "
              f"{len(c.ir.get('schedule') or [])} schedule positions, "
              f"{len(c.ir.get('variables') or {})} variables"
              + (f", {c.refolded} constants re-folded from the model's numbers ({c.unfolded} of rules not "
                 "re-folded)" if c.numbers is not None else ", no numbers to re-fold the constants from"))
    return 0
