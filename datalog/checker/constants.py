"""The IR's constants re-folded from the model's numbers (the bundle's numbers.json), by this checker's
own arithmetic: the literal values the C prints are the model's, moved along the derivations the rules
made (static_offset/4, segment_inertia/7, constant/2), not numbers the emitter chose.

Folding rules re-computed (codegen/ir.py writes the IR's): identity, zero, static_chain (a frame's
constant pose in its segment), segment_inertia (a segment's rigid-body inertia), unit_axis and
joint_subspace (a joint's axis, its motion subspace), base_acceleration (gravity as the root's
acceleration, also in the interface's order), loop and constraint directions (a unit wrench moved to the
segment), a grasp's map (its own pseudo-inverse), mimic multipliers, offsets and weights, policy
parameters, the decimals the rules write (literal("1e-12")), the DoF tree. Constants of any other rule are
counted as not re-folded (docs/proofs.md).

Terms are the checker's: ("s", text), ("n", int), ("f", name, args)."""

from .terms import show

# the folding rules re-computed here (constant(V, K): K's name), every rule kinlog's rules use
REFOLDED = ("identity", "zero", "static_chain", "segment_inertia", "unit_axis", "joint_subspace", "base_acceleration",
            "base_acceleration_iface", "loop_direction", "loop_direction_local", "constraint_direction",
            "constraint_direction_local", "grasp_unit_directions", "grasp_directions", "grasp_map",
            "mimic_multiplier", "mimic_offset", "mimic_weight", "policy_parameter", "literal", "dof_parents")



def _mv(R, v):
    return [R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2] for i in range(3)]


def _mm(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def _tr(A):
    return [[A[j][i] for j in range(3)] for i in range(3)]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _unit_wrench(direction):
    """torque(x) .. force(z) as a unit wrench [torque; force]."""
    d = [0.0] * 6
    d[(0 if direction[1] == "torque" else 3) + "xyz".index(direction[2][0][1])] = 1.0
    return d


def _sym_pinv(S):
    """The pseudo-inverse of a symmetric positive semi-definite matrix S by cyclic Jacobi rotations
    (S = V L V^T); eigenvalues below 1e-12 of the largest count as zero (a grasp map's singular values are
    of the order of its lever arms or exactly zero)."""
    m = len(S)
    S = [list(row) for row in S]
    V = [[1.0 if i == j else 0.0 for j in range(m)] for i in range(m)]
    for _sweep in range(60):
        off = sum(S[i][j] ** 2 for i in range(m) for j in range(m) if i != j)
        if off <= 1e-60 * max(1.0, sum(S[i][i] ** 2 for i in range(m))):
            break
        for p in range(m):
            for q in range(p + 1, m):
                if S[p][q] == 0.0:
                    continue
                theta = (S[q][q] - S[p][p]) / (2.0 * S[p][q])
                t = (1.0 if theta >= 0 else -1.0) / (abs(theta) + (theta * theta + 1.0) ** 0.5)
                c = 1.0 / (t * t + 1.0) ** 0.5
                s = t * c
                for k in range(m):              # S <- J^T S J, V <- V J
                    skp, skq = S[k][p], S[k][q]
                    S[k][p], S[k][q] = c * skp - s * skq, s * skp + c * skq
                for k in range(m):
                    spk, sqk = S[p][k], S[q][k]
                    S[p][k], S[q][k] = c * spk - s * sqk, s * spk + c * sqk
                for k in range(m):
                    vkp, vkq = V[k][p], V[k][q]
                    V[k][p], V[k][q] = c * vkp - s * vkq, s * vkp + c * vkq
    lam = [S[i][i] for i in range(m)]
    top = max([abs(x) for x in lam] + [0.0])
    inv = [1.0 / x if x > 1e-12 * top else 0.0 for x in lam]
    return [[sum(V[i][k] * inv[k] * V[j][k] for k in range(m)) for j in range(m)] for i in range(m)]


def _pinv(A):
    """The Moore-Penrose pseudo-inverse of the m x n matrix A (lists of rows), through the smaller of its
    Gram matrices: (A^T A)^+ A^T, or A^T (A A^T)^+."""
    m, n = len(A), len(A[0])
    if n <= m:
        W = _sym_pinv([[sum(A[k][i] * A[k][j] for k in range(m)) for j in range(n)] for i in range(n)])
        return [[sum(W[i][k] * A[j][k] for k in range(n)) for j in range(m)] for i in range(n)]
    W = _sym_pinv([[sum(A[i][k] * A[j][k] for k in range(n)) for j in range(m)] for i in range(m)])
    return [[sum(A[k][i] * W[k][j] for k in range(m)) for j in range(m)] for i in range(n)]


def _point_mass(c, m):
    """The inertia about the origin of a point mass m at c: m (|c|^2 1 - c c^T)."""
    cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2]
    return [[m * ((cc if i == j else 0.0) - c[i] * c[j]) for j in range(3)] for i in range(3)]


class Refolder:
    def __init__(self, store, numbers):
        self.numbers = numbers
        self.coord = {}
        for c, x, seen in store.get(("pose_coord", 3)):
            self.coord.setdefault(x, []).append((c, seen))
        self.wrt = {x: wrt for x, _of, wrt in store.get(("pose", 3))}
        self.offset = {f: (p, x, d) for f, p, x, d in store.get(("static_offset", 4))}
        self.acc_seen = {}
        for a, seen in store.get(("acceleration_coord", 2)):
            self.acc_seen.setdefault(a, []).append(seen)
        self.bodies = {}
        for row in store.get(("segment_inertia", 7)):
            self.bodies.setdefault(row[0], []).append(row)
        self.followers = {f for f, _l in store.get(("mimic_leader", 2))}
        self.dof_parent = {d[1]: p[1] for d, p in store.get(("dof_parent", 2))}
        self.grasp_rows = list(store.get(("grasp_row", 3))) + list(store.get(("kkt_row", 3)))
        self.grasps = {g: (kind, o) for g, kind, o, _w in store.get(("grasp", 4))}
        self.slots = list(store.get(("grasp_slot", 3)))
        self._pose = {}

    def num(self, ident):
        """The numeric record of model element ident (a string term)."""
        if ident[0] != "s" or ident[1] not in self.numbers:
            raise KeyError(f"no numbers for {ident}")
        return self.numbers[ident[1]]

    def static_pose(self, x):
        (c, seen), = self.coord[x]              # one coordinate, seen by the pose's with-respect-to frame
        if seen != self.wrt[x]:
            raise KeyError(f"pose coordinate of {x} seen by another frame")
        n = self.num(c)
        return [list(map(float, row)) for row in n["R"]], [float(v) for v in n["p"]]

    def frame_pose(self, f):
        """(R, p) of frame f in its segment: the static offsets from the segment's reference composed."""
        if f not in self._pose:
            chain = []
            g = f
            while g in self.offset and g not in self._pose:
                if g in chain:
                    raise ValueError(f"the static offsets of {show(f)} form a cycle")
                chain.append(g)
                g = self.offset[g][0]
            R, p = self._pose.get(g, ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [0.0, 0.0, 0.0]))
            self._pose[g] = (R, p)
            for h in reversed(chain):
                _parent, x, d = self.offset[h]
                Rx, t = self.static_pose(x)
                if d == ("f", "inv", ()):
                    Rx = _tr(Rx)
                    t = [-v for v in _mv(Rx, t)]
                R, p = _mm(R, Rx), [a + b for a, b in zip(_mv(R, t), p)]
                self._pose[h] = (R, p)
        return self._pose[f]

    def segment_inertia(self, r):
        I = [[0.0] * 3 for _ in range(3)]
        h, m = [0.0, 0.0, 0.0], 0.0
        for _r, _b, ic, s, yc, w, ps in sorted(self.bodies.get(r, ()), key=repr):
            n = self.num(ic)
            mass = float(n["mass"])
            Ic = [[n["ixx"], n["ixy"], n["ixz"]], [n["ixy"], n["iyy"], n["iyz"]], [n["ixz"], n["iyz"], n["izz"]]]
            Rs = self.frame_pose(s)[0]
            Rw, pw = self.frame_pose(w)
            Rps = self.frame_pose(ps)[0]
            point = [a + b for a, b in zip(pw, _mv(Rps, [float(v) for v in self.num(yc)["p"]]))]
            hp = _mv(Rs, [float(v) for v in n["h"]])
            Ip = _mm(_mm(Rs, Ic), _tr(Rs))
            cp = [v / mass for v in hp] if mass != 0.0 else [0.0, 0.0, 0.0]
            c = [a + b for a, b in zip(point, cp)]
            Pa, Pc = _point_mass(cp, mass), _point_mass(c, mass)
            I = [[I[i][j] + (Ip[i][j] - Pa[i][j]) + Pc[i][j] for j in range(3)] for i in range(3)]
            h = [a + mass * b for a, b in zip(h, c)]
            m += mass
        return [x for row in I for x in row] + h + [m]

    def to_segment(self, d, f):
        """A unit wrench d = [torque; force] at frame f as the same wrench at f's segment's origin, in its axes."""
        R, p = self.frame_pose(f)
        force, torque = _mv(R, d[3:]), _mv(R, d[:3])
        return [a + b for a, b in zip(torque, _cross(p, force))] + force

    def grasp_map(self, ro):
        """[P, Q, G] of the grasps held by object segment ro (dyn2b/grasps.h): G's 6 x 6 block k moves grasp
        k's wrench [torque; force] (its frame's axes, about its origin) to ro; a point contact carries no
        torque (its columns zero); P = the pseudo-inverse of G over the carried columns (zero off them),
        Q = I - P G on the carried columns."""
        slots = sorted((x[1], g) for g, r, x in self.slots if r == ro)
        n = len(slots)
        G = [[0.0] * (6 * n) for _ in range(6)]
        carried = []
        for x, g in slots:
            kind, o = self.grasps[g]
            R, p = self.frame_pose(o)
            px = [[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]]
            pxR = _mm(px, R)
            point = kind == ("f", "point_contact", ())
            for i in range(3):
                for j in range(3):
                    G[i][6 * x + j] = 0.0 if point else R[i][j]
                    G[i][6 * x + 3 + j] = pxR[i][j]
                    G[3 + i][6 * x + 3 + j] = R[i][j]
            carried += list(range(6 * x + (3 if point else 0), 6 * x + 6))
        Gs = [[G[i][j] for j in carried] for i in range(6)]
        Ps = _pinv(Gs)                              # len(carried) x 6
        P = [[0.0] * 6 for _ in range(6 * n)]
        Q = [[0.0] * (6 * n) for _ in range(6 * n)]
        for a, i in enumerate(carried):
            P[i] = list(Ps[a])
            for b, j in enumerate(carried):
                Q[i][j] = (1.0 if a == b else 0.0) - sum(Ps[a][k] * Gs[k][b] for k in range(6))
        return [x + 0.0 for M in (P, Q, G) for row in M for x in row]

    def axis_vector(self, a):
        if a[1] == "dir":
            return [float(x) for x in self.num(a[2][0])["u"]]
        if a[1] == "principal" and a[2][1][0] == "n":
            return [float(a[2][1][1]) if x == a[2][0][1] else 0.0 for x in "xyz"]
        raise ValueError(f"no axis {a}")

    def multiplier(self, j):
        return float(self.num(j)["mimic-multiplier"]) if j in self.followers else 1.0

    def fold(self, v, k, size):
        """The values of constant v folded by rule k, or None for a rule this checker does not re-fold."""
        name, args = (k[1], k[2]) if k[0] == "f" else (None, ())
        if name == "identity" and not args:
            return [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
        if name == "zero" and not args:
            return [0.0] * size
        if name == "static_chain" and not args and v[0] == "f" and v[2]:
            R, p = self.frame_pose(v[2][0])
            return [x for row in R for x in row] + list(p)
        if name == "segment_inertia" and not args and v[0] == "f" and v[2]:
            return self.segment_inertia(v[2][0])
        if name == "unit_axis" and len(args) == 1 and args[0][0] == "f":
            return self.axis_vector(args[0])
        if name == "joint_subspace" and len(args) == 3 and args[2][0] == "n":
            u = [float(args[2][1]) * x + 0.0 for x in self.axis_vector(args[1])]
            return u + [0.0] * 3 if args[0] == ("f", "revolute", ()) else [0.0] * 3 + u
        if name in ("base_acceleration", "base_acceleration_iface") and len(args) == 1:
            a = args[0]
            (seen,) = self.acc_seen[a]
            R, p = self.frame_pose(seen)
            n = self.num(a)
            w = _mv(R, [float(x) for x in n["w"]])
            lin = _mv(R, [float(x) for x in n["v"]])
            out = w + [x + y for x, y in zip(lin, _cross(p, w))]
            return out if name == "base_acceleration" else out[3:] + out[:3]
        local = name is not None and name.endswith("_local")
        if name in ("loop_direction", "loop_direction_local") and len(args) >= (1 if local else 2):
            d = _unit_wrench(args[0])
            return d if local else self.to_segment(d, args[1])
        if name in ("constraint_direction", "constraint_direction_local") and len(args) >= (1 if local else 2):
            d = [float(x) for x in self.num(args[0])["direction"]]      # [linear; angular]
            d = d[3:] + d[:3]
            return d if local else self.to_segment(d, args[1])
        unit = name == "grasp_unit_directions"
        if name in ("grasp_unit_directions", "grasp_directions") and len(args) >= (1 if unit else 2):
            out = []                        # the grasp's rows, by their direction's text (force(x) .. torque(z))
            for d in sorted({d for _k, g, d in self.grasp_rows if g == args[0]}, key=show):
                d = _unit_wrench(d)
                out += d if unit else self.to_segment(d, args[1])
            return out
        if name == "grasp_map" and len(args) == 1:
            return self.grasp_map(args[0])
        if name in ("mimic_multiplier", "mimic_offset") and len(args) == 1:
            return [float(self.num(args[0])[name.replace("_", "-")])]
        if name == "mimic_weight" and args:
            w = 1.0
            for j in args:
                w *= self.multiplier(j)
            return [w]
        if name == "policy_parameter" and len(args) == 1:
            return [float(self.num(args[0])["parameter"])]
        if name == "literal" and len(args) == 1 and args[0][0] == "s":
            return [float(args[0][1])]
        if name == "dof_parents" and not args:
            return [float(self.dof_parent[d]) for d in range(len(self.dof_parent))]
        return None
