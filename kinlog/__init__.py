"""kinlog: synthesize robot kinematics and dynamics solvers in C from Datalog rules.

    import kinlog
    solver = kinlog.synthesize("panda.urdf", query="rnea")
    solver(q=q, qd=qd, qdd=qdd)["tau"]

kinlog.synthesize and kinlog.Solver are kinlog.api's (imported on first use, so that `import kinlog`
and the command line stay light); help(kinlog.synthesize) and help(solver) document them.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:       # what IDEs and type checkers see; at run time, __getattr__ below
    from kinlog.api import JointLimits, Solver, synthesize

__all__ = ["synthesize", "Solver", "JointLimits", "__version__"]


def __getattr__(name: str) -> Any:
    if name in ("synthesize", "Solver", "JointLimits"):
        from kinlog import api
        value = getattr(api, name)
    elif name == "__version__":
        from kinlog.base.versions import installed_version
        value = installed_version("kinlog")
    else:
        raise AttributeError(f"module 'kinlog' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
