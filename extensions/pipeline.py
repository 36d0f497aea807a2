"""Synthesis with application extensions: robot + query + extension models (controller, logger) ->
facts (the translator's plus extensions.model's) -> rules/*.lp and extensions/rules/*.lp on clingo ->
IR (kinlog's build_ir, then the extension parameters folded into constants) -> C.

kinlog.pipeline.synthesize does the work; this module supplies the extension's facts, rules and
constant folding through its hooks.
"""
from kinlog.base.paths import PACKAGE
from kinlog.datalog import engine
from kinlog.datalog.engine import term_text
from kinlog.extensions.model import add_extension_facts
from kinlog import pipeline
from kinlog.base.errors import QueryError

ROOT = PACKAGE   # the package root: models/, rules/, ... (a checkout or site-packages/kinlog)
EXTENSION_RULES = ROOT / "extensions" / "rules"
CASE_STUDY = ROOT / "models" / "case-study"


def rule_files():
    return engine.rule_files() + sorted(EXTENSION_RULES.glob("*.lp"))


def fold_extension_constants(ir, model, fb):
    """Variables the extension rules mark ext_constant(V, Entity, Key) become generated constants with the
    model's numbers (kinlog's ConstantFolder knows only the core's constants; the rules leave these
    variables unwritten, so build_ir has them as inputs)."""
    by_term = {term_text(v): (e, k) for v, e, k in model.get("ext_constant")}
    for name, v in ir["variables"].items():
        if v["term"] in by_term and v["role"] == "input":
            e, k = by_term[v["term"]]
            values = fb.numbers[e][str(k)]
            if len(values) != v["size"]:
                raise QueryError(f"{name}: the model gives {len(values)} numbers, the variable has {v['size']}")
            v["role"] = "constant"
            v["init"] = [float(x) for x in values]
            v["derived_from"] = f"ext_constant({v['term']},{term_text(e)},{term_text(k)})"
    return ir


def synthesize(model_files, query_file, extension_files=(), robot=None, query=None, context_map=None):
    """A pipeline.Synthesis for robot + query + extension models (write it with pipeline.write_outputs)."""
    return pipeline.synthesize(model_files, query_file, robot=robot, query=query, context_map=context_map,
                               extension_files=extension_files, fact_hooks=[add_extension_facts],
                               rule_files=rule_files(), ir_hooks=[fold_extension_constants])


def gen3_files():
    return sorted((ROOT / "models" / "kinova-gen3").glob("*.jsonld"))


def case_study(logger=True, controller=True, robot="gen3", query="case_study"):
    """The case study's control step: Gen3 RNEA + damping controller (+ logger)."""
    ext = ([CASE_STUDY / "controller.jsonld"] if controller else []) + ([CASE_STUDY / "logger.jsonld"] if logger else [])
    return synthesize(gen3_files(), CASE_STUDY / "query.jsonld", ext, robot=robot, query=query)
