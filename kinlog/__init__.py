"""kinlog: synthesize robot kinematics and dynamics solvers in C from Datalog rules."""


def synthesize(*args, **kwargs):
    """See kinlog.api.synthesize."""
    from kinlog.api import synthesize as _synthesize
    return _synthesize(*args, **kwargs)


def system(*args, **kwargs):
    """See kinlog.systems.system: a system of robot instances, usable wherever a model is."""
    from kinlog.systems import system as _system
    return _system(*args, **kwargs)


def __getattr__(name):
    if name in ("Instance", "Grasp"):     # kinlog.Instance(model, pose=, parent=, floating=), kinlog.Grasp
        from kinlog import systems
        return getattr(systems, name)
    raise AttributeError(f"module 'kinlog' has no attribute {name!r}")
