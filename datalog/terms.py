"""The term language the rules speak: clingo constants, function terms and their text form.

Shared by the translator (which writes facts in it) and the engine (which reads atoms back); no clingo
import here, so a cached fact base loads without the solver."""
from dataclasses import dataclass


class Sym(str):
    """A clingo constant such as `revolute`."""

    def __repr__(self):
        return f"Sym({str(self)!r})"


@dataclass(frozen=True)
class Fn:
    """A clingo function term such as pose("...")."""
    name: str
    args: tuple

    def __str__(self):
        return f"{self.name}({','.join(term_text(a) for a in self.args)})"


def term_text(t):
    if isinstance(t, Sym):
        return str(t)
    if isinstance(t, str):
        return '"' + t.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(t, tuple):
        return "(" + ",".join(term_text(a) for a in t) + ("," if len(t) == 1 else "") + ")"
    return str(t)


def atom_text(pred, args):
    return f"{pred}({','.join(term_text(a) for a in args)})" if args else pred
