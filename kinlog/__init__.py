"""kinlog: synthesize robot kinematics and dynamics solvers in C from Datalog rules."""


def synthesize(*args, **kwargs):
    """See kinlog.api.synthesize."""
    from kinlog.api import synthesize as _synthesize
    return _synthesize(*args, **kwargs)
