"""kinlog: synthesize robot kinematics and dynamics solvers in C from Datalog rules.

    import kinlog
    solver = kinlog.synthesize("panda.urdf", query="rnea")
    solver(q=q, qd=qd, qdd=qdd)["tau"]

kinlog.synthesize and kinlog.Solver are kinlog.api's, kinlog.system, kinlog.Instance and kinlog.Grasp
kinlog.systems' (a system of robot instances, docs/systems.md); each is imported on first use, so that
`import kinlog` and the command line stay light. help(kinlog.synthesize) and help(solver) document them.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:       # what IDEs and type checkers see; at run time, __getattr__ below
    from kinlog.api import JointLimits, Solver, synthesize
    from kinlog.systems import Grasp, Instance, system

__all__ = ["synthesize", "Solver", "JointLimits", "system", "Instance", "Grasp", "__version__"]


def __getattr__(name: str) -> Any:
    if name in ("synthesize", "Solver", "JointLimits"):
        from kinlog import api
        value = getattr(api, name)
    elif name in ("system", "Instance", "Grasp"):   # kinlog.system(...), kinlog.Instance(model, pose=, ...)
        from kinlog import systems
        value = getattr(systems, name)
    elif name == "__version__":
        from kinlog.base.versions import installed_version
        value = installed_version("kinlog")
    else:
        raise AttributeError(f"module 'kinlog' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
