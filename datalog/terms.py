"""The term language the rules speak: clingo constants, function terms and their text form.

Shared by the translator (which writes facts in it) and the engine (which reads atoms back); no clingo
import here, so a cached fact base loads without the solver."""


class Sym(str):
    """A clingo constant such as `revolute`."""

    def __repr__(self):
        return f"Sym({str(self)!r})"


class Fn:
    """A clingo function term such as pose("..."): an immutable value whose hash and text are computed
    once (a 1000-joint synthesis hashes and prints the same terms hundreds of thousands of times)."""
    __slots__ = ("name", "args", "_hash", "_text")

    def __init__(self, name, args):
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "args", tuple(args))
        object.__setattr__(self, "_hash", hash((name, self.args)))
        object.__setattr__(self, "_text", None)

    def __setattr__(self, key, value):
        raise AttributeError("Fn is immutable")

    def __eq__(self, other):
        return self is other or (type(other) is Fn and self._hash == other._hash
                                 and self.name == other.name and self.args == other.args)

    def __hash__(self):
        return self._hash

    def __repr__(self):
        return f"Fn(name={self.name!r}, args={self.args!r})"

    def __reduce__(self):              # pickle and copy rebuild it through __init__ (no setattr)
        return (Fn, (self.name, self.args))

    def __str__(self):
        if self._text is None:
            object.__setattr__(self, "_text", f"{self.name}({','.join(term_text(a) for a in self.args)})")
        return self._text


def term_text(t):
    if type(t) is Fn:
        return str(t)
    if isinstance(t, Sym):
        return str(t)
    if isinstance(t, str):
        return '"' + t.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(t, tuple):
        return "(" + ",".join(term_text(a) for a in t) + ("," if len(t) == 1 else "") + ")"
    return str(t)


def atom_text(pred, args):
    return f"{pred}({','.join(term_text(a) for a in args)})" if args else pred
