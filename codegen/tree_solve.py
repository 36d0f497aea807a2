"""The C text of the impulse solve's statements unrolled over the DoF tree (rules/impulse_tree.lp): each
derived statement through one table from its form to C, its entries e(Role, I) as entry I of the
closure's argument Role, its sum as its derived terms in order. Nothing here looks at the tree."""


def _at(lvalue):
    """(array, first index) of an lvalue the lowering prints: `x[3]` an element, `x` an array."""
    if lvalue.endswith("]"):
        base, _, idx = lvalue[:-1].rpartition("[")
        return base, int(idx)
    return lvalue, 0


def _place(lvalues, e):
    """(array, index) of an entry e(Role, I): entry I of the closure's argument Role."""
    (role, i), = e.values()
    base, off = _at(lvalues[role])
    return base, off + i


# form -> C text from (E: an entry's text, A: an address's, K: an integer, S: the sum of the terms)
FORMS = {
    "set": lambda E, A, S, a, b: f"{E(a)} = {E(b)};",
    "rsqrt": lambda E, A, S, k, a: f"const double d{k}_ = 1.0 / sqrt({E(a)});",
    "scale": lambda E, A, S, a, k: f"{E(a)} *= d{k}_;",
    "sub": lambda E, A, S, a, b, c: f"{E(a)} -= {E(b)} * {E(c)};",
    "set_d": lambda E, A, S, a, k: f"{E(a)} = d{k}_;",
    "solve": lambda E, A, S, a, b, g: f"{E(a)} = ({E(b)}{f' - ({S})' if S else ''}) * {E(g)};",
    "dot": lambda E, A, S, a: f"{E(a)} = {S or '0.0'};",
    "scaled_dot": lambda E, A, S, a: f"{E(a)} = s_ * ({S or '0.0'});",
    "add_dot": lambda E, A, S, a: f"{E(a)} += {S or '0.0'};",
    "add_nan": lambda E, A, S, a, b: f"{E(a)} += {E(b)} + nan_;",
    "restitution": lambda E, A, S, p: f"const double s_ = dyn2b_restitution_factor({A(p)});",
    "restitution_check": lambda E, A, S, p: f"const double nan_ = dyn2b_restitution_check({A(p)});",
}


def statements(stmts, lvalues):
    """The C statements of a closure's IR "stmts" (in their order) from its arguments' lvalues."""
    def E(e):
        return "%s[%d]" % _place(lvalues, e)

    def A(e):
        return "%s + %d" % _place(lvalues, e)

    out = []
    for st in stmts:
        (form, args), = st["stmt"].items()
        terms = []
        for _pos, t in st["terms"]:
            x, y = t["prod"]
            terms.append(f"{E(x)} * {E(y)}")
        out.append(FORMS[form](E, A, " + ".join(terms), *args))
    return out
