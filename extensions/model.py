"""Extension models (JSON-LD, kl: vocabulary) -> facts for the extension rules, numbers for constants.

    kl:DampingController  kl:measures (frame), kl:drives (an ExternalWrench driver of the query),
                          kl:max-force (N), kl:max-velocity (m/s), kl:up (3 numbers, in the root's axes)
        -> ext_controller(C, damping, F, K), ext_param(C, f_max|v_max|up, Size); numbers[C]
    kl:Logger             kl:log-after (an entity whose operation it follows), kl:logs (a list of entries,
                          each kl:twist-of a frame, kl:wrench-of a controller or kl:position-of a joint)
        -> log_after(L, E), log_entry(L, I, twist|wrench|position, X)
    kl:Simulation / kl:Push  (the robot interface's scenario; read by case_study/, not the rules)

Every fact row keeps its source (file, graph, subject, property) like the translator's own facts.
"""
from rdflib import RDF, Literal
from rdflib.collection import Collection

from kinlog.base.errors import ModelError
from kinlog.translator.facts import Const, Source
from kinlog.translator.vocab import KL

ENTRY_KINDS = (("twist-of", "twist"), ("wrench-of", "wrench"), ("position-of", "position"))


class _Reader:
    def __init__(self, loaded):
        self.L, self.g = loaded, loaded.graph

    def src(self, s, p):
        file, graph = self.L.where(s, p)
        return Source(str(file), str(graph), str(s), str(p))

    def fail(self, s, msg, p=None):
        raise ModelError(self.L.where(s, p)[0], str(s), msg)

    def one(self, s, p, required=True):
        vals = sorted(set(self.g.objects(s, p)), key=str)
        if len(vals) > 1:
            self.fail(s, f"has {len(vals)} values for {p}", p)
        if not vals:
            if required:
                self.fail(s, f"has no {p}", p)
            return None
        return vals[0]

    def number(self, s, p):
        v = self.one(s, p)
        if not isinstance(v, Literal):
            self.fail(s, f"{p} must be a number", p)
        try:
            return float(str(v))
        except ValueError:
            self.fail(s, f"{p}: '{v}' is not a number", p)

    def vector(self, s, p, n):
        items = list(Collection(self.g, self.one(s, p)))
        if len(items) != n:
            self.fail(s, f"{p} must be a list of {n} numbers, has {len(items)}", p)
        return [float(str(x)) for x in items]

    def of_type(self, cls):
        return sorted(set(self.g.subjects(RDF.type, cls)), key=str)


def add_extension_facts(loaded, fb):
    """Add the extension facts of the loaded models to the FactBase fb (and their numbers)."""
    r = _Reader(loaded)
    for c in r.of_type(KL.DampingController):
        frame, driver = r.one(c, KL.measures), r.one(c, KL.drives)
        fb.add(r.src(c, KL.drives), "ext_controller", str(c), Const("damping"), str(frame), str(driver))
        f_max, v_max = r.number(c, KL["max-force"]), r.number(c, KL["max-velocity"])
        if v_max <= 0:
            r.fail(c, "kl:max-velocity must be positive", KL["max-velocity"])
        up = r.vector(c, KL.up, 3)
        if abs(sum(u * u for u in up) - 1.0) > 1e-9:
            r.fail(c, "kl:up must be a unit vector", KL.up)
        fb.numbers[str(c)] = {"f_max": [f_max], "v_max": [v_max], "up": up}
        for p, key, size in ((KL["max-force"], "f_max", 1), (KL["max-velocity"], "v_max", 1), (KL.up, "up", 3)):
            fb.add(r.src(c, p), "ext_param", str(c), Const(key), size)
    for lg in r.of_type(KL.Logger):
        fb.add(r.src(lg, KL["log-after"]), "log_after", str(lg), str(r.one(lg, KL["log-after"])))
        for i, e in enumerate(Collection(r.g, r.one(lg, KL.logs))):
            found = [(kind, r.one(e, KL[p])) for p, kind in ENTRY_KINDS if r.one(e, KL[p], False) is not None]
            if len(found) != 1:
                r.fail(lg, f"log entry {i} must name exactly one of kl:twist-of, kl:wrench-of, kl:position-of")
            kind, x = found[0]
            fb.add(r.src(lg, KL.logs), "log_entry", str(lg), i, Const(kind), str(x))
    return fb


def logger_spec(loaded):
    """[(logger IRI, after IRI, [(kind, IRI)])] of the kl:Logger models (for the SPARQL manipulation)."""
    r = _Reader(loaded)
    out = []
    for lg in r.of_type(KL.Logger):
        entries = []
        for e in Collection(r.g, r.one(lg, KL.logs)):
            entries += [(kind, str(r.one(e, KL[p]))) for p, kind in ENTRY_KINDS if r.one(e, KL[p], False) is not None]
        out.append((str(lg), str(r.one(lg, KL["log-after"])), entries))
    return out


def scenario(loaded):
    """The kl:Simulation of the robot interface: period, duration, q0, joint damping, ring capacity, push."""
    r = _Reader(loaded)
    sims = r.of_type(KL.Simulation)
    if len(sims) != 1:
        raise ModelError(None, None, f"expected exactly one kl:Simulation, found {len(sims)}")
    s = sims[0]
    q0 = [float(str(x)) for x in Collection(r.g, r.one(s, KL["initial-position"]))]
    push = r.one(s, KL.disturbance)
    return {"period": r.number(s, KL.period), "duration": r.number(s, KL.duration), "q0": q0,
            "joint_damping": r.number(s, KL["joint-damping"]), "ring_capacity": int(r.number(s, KL["ring-capacity"])),
            "push_force": r.vector(push, KL.force, 3), "push_start": r.number(push, KL.start),
            "push_end": r.number(push, KL.end)}
