"""C expressions of kernel maths on model constants written as literals: a pose composed with a constant
pose, a wrench or an inertia moved through a constant pose and a principal-axis joint rotation, a joint's
motion after a pose held in temporaries. Products by 0 are dropped and by +-1 are signs (literal_dot);
codegen/lower.py prints these for the steps that take them (pose_literal, wrench_move_literal, ...).
"""
import math

from kinlog.codegen.c_text import number

def fmt(x):
    """A double as C (c_text.number's text; the steps are checked as code where they are collected)."""
    x = float(x)
    if not math.isfinite(x):
        return number(x)                # raises: no C literal
    return repr(x)


def joint_motion_exprs(kind, axis, t):
    """The 12 C expressions of T . J(q) for T held in temporaries t[0..11] (pose layout), J a joint
    about (revolute) or along (prismatic) a principal axis, with c = cos(q), s = sin(q) for revolute and
    x = q for prismatic in scope. A rotation about an axis mixes only the other two columns of T."""
    col = {a: [t[3 * i + "xyz".index(a)] for i in range(3)] for a in "xyz"}
    out = [[None] * 3 for _ in range(3)]          # out[row][col]
    p = [t[9 + i] for i in range(3)]
    if kind == "revolute":
        u, v = {"x": ("y", "z"), "y": ("z", "x"), "z": ("x", "y")}[axis]   # cyclic: (u, v, axis)
        for i in range(3):
            out[i]["xyz".index(axis)] = col[axis][i]
            out[i]["xyz".index(u)] = f"c * {col[u][i]} + s * {col[v][i]}"
            out[i]["xyz".index(v)] = f"c * {col[v][i]} - s * {col[u][i]}"
    else:
        for i in range(3):
            for j in range(3):
                out[i][j] = t[3 * i + j]
        p = [f"{p[i]} + x * {col[axis][i]}" for i in range(3)]
    return [out[i][j] for i in range(3) for j in range(3)] + p


def literal_dot(terms, extra=None):
    """sum coeff * expr over (coeff, expr) with literal coefficients: zero terms vanish and +-1 are
    plain signs, which the C compiler may not do itself (x * 0.0 is not 0 for x = NaN, so IEEE forbids
    folding it); `extra` is added as it is."""
    parts = []
    for coeff, expr in terms:
        if coeff == 0.0:
            continue
        parts.append(("-" if coeff < 0 else "+", expr if abs(coeff) == 1.0 else f"{fmt(abs(coeff))} * {expr}"))
    if extra is not None:
        parts.append(("+", extra))
    if not parts:
        return "0.0"
    text = " ".join(f"{sign} {e}" for sign, e in parts)
    return text[2:] if text.startswith("+ ") else "-" + text[2:]


def compose_literal(a, K):
    """The 12 C expressions of out = a . K for a runtime pose `a` and a constant pose K written as
    literals (literal_dot)."""
    R = [[K[3 * k + j] for j in range(3)] for k in range(3)]
    out = []
    for i in range(3):
        for j in range(3):
            out.append(literal_dot([(R[k][j], f"{a}[{3 * i + k}]") for k in range(3)]))
    for i in range(3):
        out.append(literal_dot([(K[9 + k], f"{a}[{3 * i + k}]") for k in range(3)], extra=f"{a}[{9 + i}]"))
    return out


def wrench_move_literal(K, axis, c, s, f):
    """(temporaries, the 6 outputs) of f_p = X^* f for X = K . R_axis(q): K a constant pose written as
    literals, R_axis a principal-axis joint rotation with cos c and sin s, f = [n; f] a wrench (angular
    first). Through the joint rotation first, then K: about 40 % fewer products than through the
    composed pose, whose entries are all runtime values (CRBA's column forces, rules/composite.lp)."""
    s = f"({s})" if s.startswith("-") else s
    u, v = {"x": ("y", "z"), "y": ("z", "x"), "z": ("x", "y")}[axis]
    iu, iv, ia = "xyz".index(u), "xyz".index(v), "xyz".index(axis)

    def rot(base):          # R_axis . w for w = f[base .. base + 2]
        w = [f"{f}[{base + i}]" for i in range(3)]
        out = [None] * 3
        out[ia] = w[ia]
        out[iu] = f"{c} * {w[iu]} - {s} * {w[iv]}"
        out[iv] = f"{s} * {w[iu]} + {c} * {w[iv]}"
        return out
    temps = rot(0) + rot(3)                       # t0..t2 = R n, t3..t5 = R f (joint rotation)
    R, p = [[K[3 * i + j] for j in range(3)] for i in range(3)], K[9:12]
    temps += [literal_dot([(R[i][k], f"t{3 + k}") for k in range(3)]) for i in range(3)]   # t6..t8: force
    torque = [literal_dot([(R[i][k], f"t{k}") for k in range(3)]
                           + [(p[(i + 1) % 3], f"t{6 + (i + 2) % 3}"), (-p[(i + 2) % 3], f"t{6 + (i + 1) % 3}")])
              for i in range(3)]                  # K_R n' + p x f_p
    return temps, torque + [f"t{6 + i}" for i in range(3)]


def inertia_move_literal(K, axis, c, s, m):
    """(temporaries, [(index, expression)] to add) of M_p += X* M X^-1 for X = K . R_axis(q): M = (I, h, m)
    a child's inertia (13 numbers), K a constant pose written as literals, R_axis a principal-axis joint
    rotation with cos c and sin s. Through the joint rotation first (it mixes two axes: I' = R I R^T,
    h' = R h), then K's rotation (literal products: an identity or axis-permuting K costs nothing) and
    its parallel-axis shift I'' + m (|p|^2 1 - p p^T) + 2 (h''.p) 1 - p h''^T - h'' p^T, h'' + m p
    (dyn2b_inertia_to_parent). About a quarter of the products of the composed pose (rules/centroidal.lp)."""
    s = f"({s})" if s.startswith("-") else s
    ia = "xyz".index(axis)
    iu, iv = ["xyz".index(a) for a in {"x": ("y", "z"), "y": ("z", "x"), "z": ("x", "y")}[axis]]
    temps = []

    def temp(expr):
        temps.append(expr)
        return f"t{len(temps) - 1}"

    def I(i, j):
        return f"{m}[{3 * i + j}]"
    cc, ss, cs = temp(f"{c} * {c}"), temp(f"{s} * {s}"), temp(f"{c} * {s}")
    rot = {(ia, ia): I(ia, ia),
           (ia, iu): temp(f"{c} * {I(ia, iu)} - {s} * {I(ia, iv)}"),
           (ia, iv): temp(f"{s} * {I(ia, iu)} + {c} * {I(ia, iv)}"),
           (iu, iu): temp(f"{cc} * {I(iu, iu)} - 2.0 * {cs} * {I(iu, iv)} + {ss} * {I(iv, iv)}"),
           (iv, iv): temp(f"{ss} * {I(iu, iu)} + 2.0 * {cs} * {I(iu, iv)} + {cc} * {I(iv, iv)}"),
           (iu, iv): temp(f"{cs} * ({I(iu, iu)} - {I(iv, iv)}) + ({cc} - {ss}) * {I(iu, iv)}")}

    def sym(i, j):
        return rot[(i, j)] if (i, j) in rot else rot[(j, i)]
    h1 = [None] * 3
    h1[ia] = f"{m}[{9 + ia}]"
    h1[iu] = temp(f"{c} * {m}[{9 + iu}] - {s} * {m}[{9 + iv}]")
    h1[iv] = temp(f"{s} * {m}[{9 + iu}] + {c} * {m}[{9 + iv}]")
    R, p, mass = [[K[3 * i + j] for j in range(3)] for i in range(3)], K[9:12], f"{m}[12]"
    h2 = []
    for i in range(3):
        terms = [(R[i][k], h1[k]) for k in range(3) if R[i][k] != 0.0]
        h2.append(terms[0][1] if len(terms) == 1 and terms[0][0] == 1.0 else temp(literal_dot(terms)))
    out = []
    for i in range(3):
        for j in range(i, 3):
            terms = [(R[i][k] * R[j][k], sym(k, k)) for k in range(3)]
            terms += [(R[i][k] * R[j][l] + R[i][l] * R[j][k], sym(k, l)) for k in range(3) for l in range(k + 1, 3)]
            terms.append(((sum(x * x for x in p) if i == j else 0.0) - p[i] * p[j], mass))
            terms += [((2.0 * p[k] if i == j else 0.0) - (p[i] if j == k else 0.0) - (p[j] if i == k else 0.0), h2[k])
                      for k in range(3)]
            if i == j:
                out.append((3 * i + j, literal_dot(terms)))
            else:
                e = temp(literal_dot(terms))
                out += [(3 * i + j, e), (3 * j + i, e)]
    out += [(9 + i, literal_dot([(1.0, h2[i]), (p[i], mass)])) for i in range(3)]
    out.append((12, mass))
    return temps, out
