"""The fact tables: what the translator hands to the rules (structure) and to the generator (numbers).

Kept free of rdflib and PyLD so that a cached fact base loads without importing them."""
from dataclasses import dataclass, field

from kinlog.datalog.terms import Sym as Const, atom_text  # noqa: F401 (Const: a clingo constant in a fact)


@dataclass(frozen=True)
class Source:
    file: str
    graph: str
    id: str
    property: str

    def as_dict(self):
        return {"file": self.file, "graph": self.graph, "id": self.id, "property": self.property}


@dataclass(frozen=True)
class Fact:
    pred: str
    args: tuple

    def text(self):
        return atom_text(self.pred, self.args)


@dataclass
class FactBase:
    facts: dict = field(default_factory=dict)      # Fact -> Source (first statement wins)
    numbers: dict = field(default_factory=dict)    # coordinate @id -> {name: float | [floats]}
    files: list = field(default_factory=list)

    def add(self, source, pred, *args):
        f = Fact(pred, tuple(args))
        self.facts.setdefault(f, source)

    def table(self, pred):
        return sorted((f.args for f in self.facts if f.pred == pred), key=repr)

    def text(self):
        """The facts as a clingo program, in a stable order."""
        return "".join(t + ".\n" for t in sorted(f.text() for f in self.facts))

    def sources(self):
        return {f.text(): s.as_dict() for f, s in self.facts.items()}
