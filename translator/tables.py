"""The fact tables: what the translator hands to the rules (structure) and to the generator (numbers).

Kept free of rdflib and PyLD so that a cached fact base loads without importing them."""
from dataclasses import dataclass, field

from kinlog.datalog.terms import Sym as Const, atom_text  # noqa: F401 (Const: a clingo constant in a fact)


# A name of the model's (a frame's, as Pinocchio names it) or the user's in a fact: any text, percent-encoded
# as an IRI's segment is (clingo's strings take no control characters); name_text gives it back.
_NAME_SAFE = "".join(chr(c) for c in range(0x20, 0x7f) if chr(c) != "%")


def name_fact(text):
    from urllib.parse import quote
    return quote(text, safe=_NAME_SAFE)


def name_text(fact):
    from urllib.parse import unquote
    return unquote(fact)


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
