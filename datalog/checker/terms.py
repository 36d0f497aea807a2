"""The term model: evaluation with arithmetic, unification, clingo's term order, printing."""

from .errors import Undef


def ev(t, s):
    k = t[0]
    if k in ("n", "s", "inf", "sup"):
        return t
    if k == "v":
        return s[t[1]]
    if k == "f":
        return ("f", t[1], tuple(ev(a, s) for a in t[2]))
    if k == "op":
        a, b = ev(t[2], s), ev(t[3], s)
        if a[0] != "n" or b[0] != "n":
            raise Undef()
        x, y, o = a[1], b[1], t[1]
        if o == "+":
            return ("n", x + y)
        if o == "-":
            return ("n", x - y)
        if o == "*":
            return ("n", x * y)
        if y == 0:
            raise Undef()
        q = abs(x) // abs(y)
        q = q if (x < 0) == (y < 0) else -q  # truncating division, as clingo
        return ("n", q) if o == "/" else ("n", x - q * y)
    if k == "neg":
        a = ev(t[1], s)
        if a[0] != "n":
            raise Undef()
        return ("n", -a[1])
    raise Undef()  # anonymous variable


def vars_of(t, out):
    k = t[0]
    if k == "v":
        out.add(t[1])
    elif k == "f":
        for a in t[2]:
            vars_of(a, out)
    elif k == "op":
        vars_of(t[2], out)
        vars_of(t[3], out)
    elif k == "neg":
        vars_of(t[1], out)
    return out


def has_anon(t):
    k = t[0]
    if k == "_":
        return True
    if k == "f":
        return any(has_anon(a) for a in t[2])
    if k == "op":
        return has_anon(t[2]) or has_anon(t[3])
    if k == "neg":
        return has_anon(t[1])
    return False


def arith_free(t):
    k = t[0]
    if k in ("op", "neg"):
        return False
    if k == "f":
        return all(arith_free(a) for a in t[2])
    return True


def unify(p, g, s):
    """Match pattern p against ground g, extending dict s; False if no match."""
    k = p[0]
    if k == "v":
        if p[1] in s:
            return s[p[1]] == g
        s[p[1]] = g
        return True
    if k == "_":
        return True
    if k == "f":
        if g[0] != "f" or g[1] != p[1] or len(g[2]) != len(p[2]):
            return False
        return all(unify(a, b, s) for a, b in zip(p[2], g[2]))
    if k in ("op", "neg"):
        try:
            return ev(p, s) == g
        except (Undef, KeyError):
            return False
    return p == g


def order_key(g):
    k = g[0]
    if k == "inf":
        return (0,)
    if k == "n":
        return (1, g[1])
    if k == "f" and not g[2]:
        return (2, g[1])
    if k == "s":
        return (3, g[1])
    if k == "f":
        return (4, len(g[2]), g[1], tuple(order_key(a) for a in g[2]))
    return (5,)


def holds(op, a, b):
    if op == "=":
        return a == b
    if op == "!=":
        return a != b
    x, y = order_key(a), order_key(b)
    return {"<": x < y, "<=": x <= y, ">": x > y, ">=": x >= y}[op]


def show(g):
    k = g[0]
    if k == "n":
        return str(g[1])
    if k == "s":
        return '"' + g[1].replace("\\", "\\\\").replace("\n", "\\n").replace('"', '\\"') + '"'
    if k == "inf":
        return "#inf"
    if k == "sup":
        return "#sup"
    if k == "f":
        name, args = g[1], g[2]
        if not args:
            return name if name else "()"
        body = ",".join(show(a) for a in args)
        if not name:
            return "(" + body + ("," if len(args) == 1 else "") + ")"
        return name + "(" + body + ")"
    if k == "v":
        return g[1]
    if k == "_":
        return "_"
    return "?"


def show_pattern(t, s):
    k = t[0]
    if k == "v" and t[1] in s:
        return show(s[t[1]])
    if k == "f":
        name, args = t[1], t[2]
        if not args:
            return name if name else "()"
        body = ",".join(show_pattern(a, s) for a in args)
        if not name:
            return "(" + body + ("," if len(args) == 1 else "") + ")"
        return name + "(" + body + ")"
    if k in ("op", "neg"):
        try:
            return show(ev(t, s))
        except (Undef, KeyError):
            return "?"
    return show(t)


def show_atom(name, args):
    return name if not args else name + "(" + ",".join(show(a) for a in args) + ")"


def ground_pattern(t, s):
    """Apply s; arithmetic evaluated; anonymous variables stay. Raises Undef/KeyError."""
    k = t[0]
    if k == "v":
        return s[t[1]]
    if k == "f":
        return ("f", t[1], tuple(ground_pattern(a, s) for a in t[2]))
    if k in ("op", "neg"):
        return ev(t, s)
    return t
