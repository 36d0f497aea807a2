"""The impulse solve along the DoF tree (rules/impulse.lp) as straight-line C: the operators of
dyn2b/contact.h with every loop over the tree unrolled at synthesis time, each array entry a constant
index, and no entry off the tree's pattern touched.

Why: the tree is known when the solver is generated. dyn2b/contact.h walks it at run time through its
parent array, one dependent load per step, and at Solo-12's sizes that walk cost more than the dense
products it avoids (bench/run.py solo12-ff-impulse: 46,000 instructions and 0.82x impulseDynamics's time).
Above 128 DoF the rules call the kernels instead (rules/calls.lp unrolled_tree), for every step (their rows
of Y are zero off the chain, which these statements do not write): their code does not grow with the tree.
The lowering asks for these statements only for the steps without call facts."""


def chain(parent, tip):
    """The DoFs from tip to the root, tip first."""
    out = []
    while tip >= 0:
        out.append(tip)
        tip = parent[tip]
    return out


def _at(lvalue):
    """(array, first index) of an lvalue the lowering prints: `x[3]` an element, `x` an array."""
    if lvalue.endswith("]"):
        base, _, idx = lvalue[:-1].rpartition("[")
        return base, int(idx)
    return lvalue, 0


def _entry(lvalue, i):
    base, off = _at(lvalue)
    return f"{base}[{off + i}]"


def _sum(terms):
    return " + ".join(terms) if terms else "0.0"


def ltl_factor(n, parent, a):
    """M = L^T L (dyn2b_ltl_factor): L's diagonal holds 1 / L_ii."""
    M, L = a["in"], a["out"]
    up = [chain(parent, i) for i in range(n)]
    out = [f"{_entry(L, n * i + j)} = {_entry(M, n * i + j)};" for i in range(n) for j in up[i]]
    for k in range(n - 1, -1, -1):
        d = f"d{k}_"
        out.append(f"const double {d} = 1.0 / sqrt({_entry(L, n * k + k)});")
        out += [f"{_entry(L, n * k + i)} *= {d};" for i in up[k][1:]]
        out += [f"{_entry(L, n * i + j)} -= {_entry(L, n * k + i)} * {_entry(L, n * k + j)};"
                for i in up[k][1:] for j in up[i]]
        out.append(f"{_entry(L, n * k + k)} = {d};")
    return out


def contact_rows(n, parent, a, rows, tip):
    """Y (rows x n, each row written on the chain only) with L^T y_r = J_r^T (dyn2b_contact_rows)."""
    L, J, Y = a["factor"], a["jacobian"], a["out"]
    c = chain(parent, tip)
    out = []
    for r in range(rows):
        for k, i in enumerate(c):       # below i on the chain: the DoFs before it in c
            terms = [f"{_entry(L, n * d + i)} * {_entry(Y, n * r + d)}" for d in c[:k]]
            rest = f" - ({_sum(terms)})" if terms else ""
            out.append(f"{_entry(Y, n * r + i)} = ({_entry(J, n * r + i)}{rest}) * {_entry(L, n * i + i)};")
    return out


def contact_block(n, parent, a, rows, cols, tip, tip_cols, stride):
    """The rows x cols block Y1 Y2^T of K over the DoFs both contacts' chains share (dyn2b_contact_block)."""
    Y1, Y2, K, Ks = a["rows_of"], a["cols_of"], a["out"], a.get("out_sym")
    common = [i for i in chain(parent, tip) if i in set(chain(parent, tip_cols))]
    out = []
    for i in range(rows):
        for j in range(cols):
            e = _sum([f"{_entry(Y1, n * i + c)} * {_entry(Y2, n * j + c)}" for c in common])
            out.append(f"{_entry(K, i * stride + j)} = {e};")
            if Ks is not None:
                out.append(f"{_entry(Ks, j * stride + i)} = {_entry(K, i * stride + j)};")
    return out


def contact_velocity(n, parent, a, rows, tip):
    """b = -(1 + r) J_k v on the chain; NaN unless 0 <= r <= 1 (dyn2b_contact_velocity)."""
    J, v, r, b = a["jacobian"], a["qd"], a["r"], a["out"]
    c = chain(parent, tip)
    base, off = _at(r)
    out = [f"const double s_ = dyn2b_restitution_factor({base} + {off});"]
    out += [f"{_entry(b, i)} = s_ * ({_sum([f'{_entry(J, n * i + d)} * {_entry(v, d)}' for d in c])});"
            for i in range(rows)]
    return out


def contact_back(n, parent, a, rows, tip):
    """z += Y^T lambda on the chain (dyn2b_contact_back)."""
    Y, lam, z = a["rows_of"], a["impulse"], a["out"]
    return [f"{_entry(z, d)} += {_sum([f'{_entry(Y, n * i + d)} * {_entry(lam, i)}' for i in range(rows)])};"
            for d in chain(parent, tip)]


def contact_after(n, parent, a):
    """out = v + L^-1 z; NaN unless 0 <= r <= 1 (dyn2b_contact_after)."""
    L, z, v, r, x = a["factor"], a["impulse"], a["qd"], a["r"], a["out"]
    base, off = _at(r)
    out = [f"const double nan_ = dyn2b_restitution_check({base} + {off});"]
    for i in range(n):
        terms = [f"{_entry(L, n * i + j)} * {_entry(x, j)}" for j in chain(parent, i)[1:]]
        rest = f" - ({_sum(terms)})" if terms else ""
        out.append(f"{_entry(x, i)} = ({_entry(z, i)}{rest}) * {_entry(L, n * i + i)};")
    out += [f"{_entry(x, i)} += {_entry(v, i)} + nan_;" for i in range(n)]
    return out


def statements(op, step, parent, lvalues):
    """The C statements of a lowered impulse step from its arguments' lvalues."""
    n, a = step["n"], lvalues
    if op == "ltl_factor":
        out = ltl_factor(n, parent, a)
    elif op == "contact_rows":
        out = contact_rows(n, parent, a, step["rows"], step["tip"])
    elif op == "contact_block":
        out = contact_block(n, parent, a, step["rows"], step["cols"], step["tip"], step["tip_cols"], step["stride"])
    elif op == "contact_velocity":
        out = contact_velocity(n, parent, a, step["rows"], step["tip"])
    elif op == "contact_back":
        out = contact_back(n, parent, a, step["rows"], step["tip"])
    else:
        out = contact_after(n, parent, a)
    return out
