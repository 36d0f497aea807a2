"""Proofs for a synthesis: `kinlog explain` and the bundle `kinlog synth --proofs` writes.

The explainer (datalog.provenance) re-derives the model itself and must agree with clingo's atoms;
the bundle is verified by datalog.checker, which shares no code with either.
"""
from pathlib import Path

from kinlog.datalog import engine
from kinlog.datalog.bundle import explain_text, write_bundle
from kinlog.datalog.provenance import Explainer


def _clingo_atoms(model):
    return {engine.atom_text(p, a) for p, a in model.atoms()}


def write_proofs(syn, directory: "str | Path") -> dict:
    """A proof bundle for every IR element of the synthesis, in directory."""
    rules = getattr(syn, "rule_files", None) or engine.rule_files()      # with an extension's rules
    summary = write_bundle(str(directory), [str(f) for f in rules], syn.facts.text(),
                           syn.facts.sources(), syn.ir, model=_clingo_atoms(syn.model), numbers=syn.facts.numbers)
    from kinlog.codegen import emit, scalar
    facts = emit.scalar_facts(syn.ir)
    if facts is not None:       # a scalar solver: the classes of its statements (rules/scalar/specialize.lp)
        summary["scalar"] = scalar.write_proofs(facts, Path(directory) / "scalar")
    return summary


def explain(syn, fact: str) -> str:
    """The minimal-height proof tree of a fact derived in a synthesis (pipeline.synthesize with
    check_errors=False, so that error facts can be explained too), as text."""
    from kinlog.base.errors import KinlogError
    ex = Explainer([str(f) for f in engine.rule_files()], syn.facts.text(), syn.facts.sources(),
                   model=_clingo_atoms(syn.model))
    fact = fact.strip().rstrip(".")
    if not ex.has(fact):
        raise KinlogError(f"{fact} is not derived for this model and query")
    return explain_text(ex.explain(fact))


def bundle_dir(path: "str | Path") -> Path:
    """The proof bundle `kinlog synth --proofs --out OUT` wrote, given OUT or OUT/proofs."""
    path = Path(path)
    if not (path / "manifest.json").exists() and (path / "proofs" / "manifest.json").exists():
        return path / "proofs"
    return path


def installed_rules(bundle: "str | Path") -> "list[Path]":
    """The rule directories a bundle's rules are checked against by default: the installed rules, and the
    installed extensions' rules when the bundle lists one of their files (an extension's synthesis)."""
    import json
    from kinlog.base.paths import PACKAGE, RULES
    extensions = PACKAGE / "extensions" / "rules"
    try:
        listed = {e["file"] for e in json.loads((Path(bundle) / "manifest.json").read_text())["rules"]}
    except (OSError, ValueError, KeyError, TypeError):
        listed = set()           # the checker reports the unreadable bundle
    return [RULES] + ([extensions] if any((extensions / f).is_file() for f in listed) else [])
