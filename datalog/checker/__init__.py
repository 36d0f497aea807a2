"""Independent proof checker for kinlog proof bundles.

    python -m kinlog.datalog.checker BUNDLE [--rules DIR] [--quiet]

Exit status 0: every proof step and IR invariant verified; 1: rejected (each failing step is
printed with its fact and rule file:line); 2: the bundle cannot be read.

This module deliberately shares no code with the explainer (datalog/syntax.py,
datalog/provenance.py) or the engine (clingo): it has its own tokenizer, parser, term model,
term order and bottom-up evaluator.  The only thing it shares with the explainer is the on-disk
bundle format (see docs/proofs.md).  It uses only the Python standard library.

Ground terms here are tagged tuples:
    ("n", int)  ("s", str)  ("f", name, (args...))  ("inf",)  ("sup",)
Non-ground terms add ("v", name), ("_",), ("op", o, a, b), ("neg", a) and ("f", name, args)
with non-ground args.
"""

from .errors import AGGS, CMPS, INF, Reject, SUP, Undef  # noqa: F401
from .scan import scan  # noqa: F401
from .parse import Parser, parse_ground_atom, parse_rules  # noqa: F401
from .terms import arith_free, ev, ground_pattern, has_anon, holds, order_key, show, show_atom, show_pattern, unify, vars_of  # noqa: F401
from .relations import Evaluator, Store, global_vars, lit_vars  # noqa: F401
from .strata import Model, body_preds, sccs  # noqa: F401
from .checks import Checker, _joint_offset, check_bundle, parse_term  # noqa: F401
from .cli import main  # noqa: F401
