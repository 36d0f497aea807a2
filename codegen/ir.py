"""Derived relations -> IR (JSON-ready dict): variables, closures, schedule, joints (docs/ir.md lists
every key, the relation it comes from, and what the proof checker verifies of it).

The IR is the single source of everything the templates print. Numeric constants (static pose chains,
segment inertias, the base acceleration) are folded here from the fact base's numbers, following the
derivations the rules made (static_offset, segment_inertia, constant).
"""
import math

from kinlog.codegen import linalg3 as la

from kinlog.codegen.names import Namer, c_identifier, function_name, own_names, term_name
from kinlog.datalog.engine import Fn, Sym, atom_text, term_text
from kinlog.base.errors import KinlogError, ModelError, QueryError
from kinlog.translator.tables import name_text

IR_VERSION = 1


def _one(rows, what):
    rows = list(rows)
    if len(rows) != 1:
        raise QueryError(f"expected exactly one {what}, found {len(rows)}")
    return rows[0]


class ConstantFolder:
    """Numbers of the constants the rules name, from the translator's numeric tables."""

    def __init__(self, model, fb):
        self.m, self.fb = model, fb
        self.pose_coord = {}
        for c, x, seen in fb.table("pose_coord"):
            self.pose_coord.setdefault(x, []).append((c, seen))
        self.pose_rel = {x: (of, wrt) for x, of, wrt in fb.table("pose")}
        self.offset = {f: (p, x, d) for f, p, x, d in model.get("static_offset")}
        self.seg = {f: r for f, r in model.get("seg")}
        self._cache = {}
        self._inertia_rows = None
        self.followers = {(f,) for f, _l in model.get("mimic_leader")}

    def static_pose(self, x):
        """(R, p) of pose X: its 'of' frame w.r.t. its 'wrt' frame."""
        coords = self.pose_coord.get(x, [])
        of, wrt = self.pose_rel[x]
        if len(coords) != 1:
            raise ModelError(None, x, f"pose has {len(coords)} coordinates; exactly one is needed")
        c, seen = coords[0]
        if seen != wrt:
            raise ModelError(None, c, f"pose coordinate is seen by {seen}, expected its with-respect-to frame {wrt}")
        n = self.fb.numbers[c]
        R = la.mat(n["R"])
        if not la.is_rotation(R):
            raise ModelError(None, c, "direction cosines do not form a proper rotation matrix")
        return R, la.vec(n["p"])

    def frame_pose(self, f):
        """(R, p) of frame F w.r.t. its segment's reference frame (identity for the reference itself)."""
        if f not in self._cache:
            if f not in self.offset:
                self._cache[f] = (la.eye(), [0.0, 0.0, 0.0])
            else:
                p, x, d = self.offset[f]
                Rp, pp = self.frame_pose(p)
                R, t = self.static_pose(x)
                if d == "inv":
                    R = la.transpose(R)
                    t = la.scale(-1.0, la.matvec(R, t))
                self._cache[f] = (la.matmul(Rp, R), la.add(la.matvec(Rp, t), pp))
                self.finite(la.flat(self._cache[f][0]) + self._cache[f][1], x,
                            f"composed into the pose of frame {f} in its segment, this pose gives")
        return self._cache[f]

    def finite(self, values, ident, what):
        """A ModelError naming the element and its file when finite model numbers folded into a number
        that is not (a product or sum beyond the largest double): C has no literal for it."""
        if all(math.isfinite(v) for v in values):
            return values
        bad = next(v for v in values if not math.isfinite(v))
        raise ModelError(_file_of(self.fb, ident), ident,
                         f"{what} {bad!r}: the model's numbers are finite, but a product or sum of them "
                         "overflows a double (beyond 1.8e308), and C has no literal for the result")

    def pose12(self, f):
        R, p = self.frame_pose(f)
        return la.flat(R) + list(p)

    def segment_inertia(self, r):
        """[I(9) about R's origin in R's axes, h = m c (3), m] summed over the bodies of segment R."""
        I, h, m = la.zeros(), [0.0, 0.0, 0.0], 0.0
        if self._inertia_rows is None:
            self._inertia_rows = {}
            for row in sorted(self.m.get("segment_inertia"), key=repr):
                self._inertia_rows.setdefault(row[0], []).append(row)
        for _r, _b, ic, s, yc, w, ps in self._inertia_rows.get(r, ()):
            n = self.fb.numbers[ic]
            mass = n["mass"]
            Ic = la.mat([[n["ixx"], n["ixy"], n["ixz"]], [n["ixy"], n["iyy"], n["iyz"]], [n["ixz"], n["iyz"], n["izz"]]])
            Rs, _ = self.frame_pose(s)
            Rw, pw = self.frame_pose(w)
            Rps, _ = self.frame_pose(ps)
            point = la.add(pw, la.matvec(Rps, la.vec(self.fb.numbers[yc]["p"])))   # the "about" point in R
            hp = la.matvec(Rs, la.vec(n["h"]))                                      # first moment about it
            Ip = la.matmul(la.matmul(Rs, Ic), la.transpose(Rs))
            # COM relative to the point (a massless inertia: rotational only, about its point)
            cp = la.scale(1.0 / mass, hp) if mass != 0.0 else [0.0, 0.0, 0.0]
            Icom = la.madd(Ip, la.parallel_axis(cp, mass), -1.0)
            c = la.add(point, cp)
            I = la.madd(I, la.madd(Icom, la.parallel_axis(c, mass)))
            h = la.add(h, la.scale(mass, c))
            m += mass
            self.finite(la.flat(I) + h + [m], ic, f"added to the inertia of segment {r}, this inertia gives")
        return la.flat(I) + h + [m]

    def base_acceleration(self, a):
        seen = _one([s for c, s in self.fb.table("acceleration_coord") if c == a], f"frame seeing {a}")
        R, p = self.frame_pose(seen)
        n = self.fb.numbers[a]
        w, v = la.matvec(R, la.vec(n["w"])), la.matvec(R, la.vec(n["v"]))
        return w + la.add(v, la.cross(p, w))

    def number(self, s, name):
        """A scalar of the numeric tables under @id s (e.g. a mimic joint's kl:mimic-multiplier)."""
        return float(self.fb.numbers[str(s).strip('"')][name])

    def axis(self, d):
        return [float(x) for x in self.fb.numbers[d]["u"]]


def _quantity_index(model):
    return {v: (q, size) for v, q, size in model.get("var")}


def _joint_order(joint_seg, model):
    """The tree joints in the order the rules derived (rules/joint_order.lp): {joint: index}."""
    order = {j: i for j, i in model.get("joint_order") if j in joint_seg}
    if sorted(order.values()) != list(range(len(joint_seg))) or len(order) != len(joint_seg):
        missing = sorted(term_name(j) for j in joint_seg if j not in order)
        raise QueryError("the rules gave no joint order of one place per joint"
                         + (f" (none for {', '.join(missing)})" if missing else ""))
    return order


def instance_prefixes(model):
    """{joint IRI: its instance's prefix} of a system's joints (translator/system.py), else {}."""
    prefix = {i: p for i, p, _ns, _rank in model.get("robot_instance")}
    return {j: prefix[i] for j, i in model.get("instance_joint") if i in prefix}


def build_ir(model, fb, robot, query):
    """The IR of the needed closures; raises on model errors the rules derived."""
    # The most basic problem first: a bad joint explains a split body or a disconnected frame.
    errors = sorted(model.get("error"), key=lambda e: (ERROR_ORDER.index(str(e[0])) if str(e[0]) in ERROR_ORDER
                                                       else len(ERROR_ORDER), repr(e)))
    unsupported = sorted({(str(s).replace("_with_free_flyer", " with a free flyer (a floating base)"), term_name(f))
                          for c, f, s in errors if str(c) == "mimic_unsupported"})
    errors = [e for e in errors if str(e[0]) != "mimic_unsupported"]
    if errors:
        raise _model_error(errors[0], fb, len(errors))
    if unsupported:     # rules/mimic.lp: the coupling is no tree recursion for these queries
        runs = ", ".join(sorted(str(q) for (q,) in model.get("mimic_solver")))
        raise QueryError(f"{unsupported[0][0]}: not supported with mimic joints (followers "
                         f"{', '.join(f for _s, f in unsupported)}); with mimic=True kinlog runs {runs} "
                         "(Pinocchio runs no aba on mimic joints either)")
    fold = ConstantFolder(model, fb)
    needed = sorted({c for (c,) in model.get("needed_closure")}, key=term_text)
    ops = {c: op for c, op in model.get("closure")}
    args = {}
    for c, role, v in model.get("arg"):
        args.setdefault(c, {})[str(role)] = v
    variants, variant_atoms = {}, {}
    for c, k, x in model.get("variant"):
        variants.setdefault(c, {})[str(k)] = x
        variant_atoms.setdefault(c, []).append((k, x))
    reads, writes = {}, {}
    for c, v in model.get("reads"):
        reads.setdefault(c, set()).add(v)
    for c, v in model.get("writes"):
        writes.setdefault(c, set()).add(v)
    order = {}
    for c, s, lvl, rank in model.get("order"):
        order[c] = (s, lvl, rank)
    schedule = sorted(needed, key=lambda c: (order[c], term_text(c)))

    needed_vars = {v for (v,) in model.get("needed")}
    outputs = {v for (v,) in model.get("shown")}       # the output struct's members (rules/interface.lp)
    inputs = {v for (v,) in model.get("input")}
    constants = {v: k for v, k in model.get("constant")}
    qty = _quantity_index(model)
    shapes = {v: s for v, s in model.get("shape")}          # rules/shape.lp

    # Joints in the order the rules derived (rules/joint_order.lp): the model's own where it records one
    # (MJCF: MuJoCo's), else Pinocchio's, so that joint vectors pass between the tools unchanged.
    joint_seg = {j: (r, d) for r, j, _p, d in model.get("seg_joint")}
    joint_rank = _joint_order(joint_seg, model)
    joints = sorted(joint_seg, key=joint_rank.get)
    source_index = {j: i for j, i in model.get("joint_index") if j in joint_seg}
    kind = {j: str(k) for j, k in model.get("joint_kind")}
    continuous = {j for (j,) in model.get("continuous_joint")}     # q holds (cos, sin): joints.lp

    joint_index = {j: i for i, j in enumerate(joints)}
    # Each joint's slice of q (nq coordinates) and of qd, qdd, tau (nv): 1, 1 for a one-DoF joint, 7, 6
    # for a free flyer (Pinocchio's layout: joints in this order, slices back to back).
    dof = {j: (nq, nv) for j, nq, nv in model.get("joint_dof")}
    # a mimic follower (rules/mimic.lp) has no slice of its own: Pinocchio's JointModelMimic, nq = nv = 0
    leader = {f: lead for f, lead in model.get("mimic_leader")}
    for f in leader:
        dof[f] = (0, 0)
    # the slices' starts (rules/joint_order.lp idx_q, idx_v; a follower at its leader's) and the arrays'
    # sizes: the slices' ends after the last joint
    idx_q = {j: s for j, s in model.get("idx_q")}
    idx_v = {j: s for j, s in model.get("idx_v")}
    at_q, at_v = next(((q, v) for k, q, v in model.get("slice_start") if k == len(joints)), (0, 0))
    terms = set(needed) | needed_vars | set(joints)

    # Driver forces live in per-segment lists (drivers.lp): each is a slice of its list's array.
    in_list = {v: (lst, x) for v, lst, x in model.get("var_in_list") if v in needed_vars}
    for lst in {lst for lst, _x in in_list.values()}:
        needed_vars.add(lst)
    terms |= {lst for lst, _x in in_list.values()}
    namer = Namer(terms, [(ns, p) for _i, p, ns, _rank in model.get("robot_instance")])
    prefixes = instance_prefixes(model)
    own = own_names(joints, prefixes)     # the model's own joint names (solver.joints, interface.json)
    c_name = {j: namer[j] for j in joints}
    if prefixes:        # a system's joints: PREFIX_name, from their own names, where those are distinct
        named = {j: c_identifier(own[j]) for j in joints}
        if len(set(named.values())) == len(named):
            c_name = named
    frame_of = _interface_names(model, fb, namer, outputs, inputs & needed_vars)

    # A split schedule (stages.lp): the closures of <fn>_update and the cache's variables.
    stages = {c: str(k) for c, k in model.get("stage")}
    templates = {}                  # rules/templates.lp: the macro that prints each closure
    for c, m in model.get("template"):
        if templates.setdefault(c, str(m)) != str(m):
            raise KinlogError(f"the rules derive two templates for {term_text(c)}: {templates[c]} and {m}")
    template_axis = {c: v for c, v in model.get("template_axis")}
    stmts = {}                      # rules/impulse_tree.lp: a closure's statements and their sums' terms
    for c, key, st in model.get("tree_stmt"):
        if stmts.setdefault(c, {}).setdefault(key, (st, []))[0] != st:
            raise KinlogError(f"the rules derive two statements {term_text(key)} for {term_text(c)}")
    for c, key, pos, t in model.get("tree_term"):
        stmts[c][key][1].append((pos, t))
    for c, by_key in stmts.items():
        for key, (_st, terms) in by_key.items():
            if len({pos for pos, _t in terms}) != len(terms):
                raise KinlogError(f"the rules derive two terms at one position of {term_text(key)} "
                                  f"for {term_text(c)}")
            terms.sort(key=lambda pt: pt[0])
    cached = {v for (v,) in model.get("cached")}
    parameters = {v for (v,) in model.get("parameter")}        # policy_parameters.lp
    # the policies in force, when any differs from its default (a default IR stays as it was)
    policies = {str(n): str(v) for n, v in model.get("policy")}
    if {(n, v) for n, v in model.get("policy")} <= set(model.get("policy_default")):
        policies = None

    variables = {}
    for v in sorted(needed_vars, key=term_text):
        q, size = qty[v]
        role = ("output" if v in outputs else "input" if v in inputs else
                "constant" if v in constants else "local")
        entry = {"quantity": str(q), "size": size, "role": role, "term": term_text(v),
                 "derived_from": atom_text("var", (v, Sym(q), size))}
        if v in frame_of:                   # the frame an output (an input) is of, and how the user named it
            entry.update(frame_of[v])
        if isinstance(v, Fn) and v.name in ("q", "qd", "qdd", "tau"):
            entry["joint"] = own[v.args[0]]
            entry["index"] = joint_index[v.args[0]]
            entry["at"] = (idx_q if v.name == "q" else idx_v)[v.args[0]]     # first element in its array
        if isinstance(v, Fn) and v.name == "joint_array":    # a joint array as a whole: the input itself
            entry["array"] = str(v.args[0])
        if str(q) in MATRIX_QUANTITIES:
            entry["matrix"] = at_v   # nv: rows and columns over the velocity DoFs
        if v in shapes and role == "output":
            entry.update(_shape(shapes[v]))
        if v in in_list:
            entry["list"], entry["offset"] = namer[in_list[v][0]], 6 * in_list[v][1]
        if v in cached:
            entry["role"], entry["derived_from"] = "cache", atom_text("cached", (v,))
        if role == "constant":
            k = constants[v]
            folded = _dof_parents(model) if k == "dof_parents" else _fold(fold, v, k, size)
            entry["init"] = fold.finite(folded, _element_of(v, k), f"the constant {term_text(v)} folds to")
            entry["derived_from"] = atom_text("constant", (v, k))
            if v in parameters:             # a runtime parameter, its folded value the default
                entry["role"], entry["derived_from"] = "parameter", atom_text("parameter", (v,))
        variables[namer[v]] = entry

    calls, rets, jsign, axis_of = {}, {}, {}, {}
    for c, k, kernel, targs in model.get("call"):
        calls.setdefault(c, {})[k] = (kernel, targs)
    for c, k, i, v in model.get("call_axis"):
        axis_of[c, k] = (i, v)
    for c, k, o, sg in model.get("ret"):
        rets.setdefault(c, {}).setdefault(k, []).append((o, sg))
    for c, sg in model.get("jsign"):
        jsign[c] = sg
    closures = {}
    for c in needed:
        op = str(ops[c])
        a = {r: (_element(namer, v, idx_v, at_v, joint_index) if isinstance(v, Fn) and v.name == "elem" else namer[v])
             for r, v in sorted(args.get(c, {}).items())}
        var = {}
        for k, x in sorted(variants.get(c, {}).items()):
            if isinstance(x, Fn) and x.name == "principal":
                var[k] = {"axis": str(x.args[0]), "sign": x.args[1]}
            elif isinstance(x, Fn) and x.name == "dir":
                var[k] = {"axis": "general", "direction": fold.axis(x.args[0]), "sign": 1}
            else:
                var[k] = x if isinstance(x, int) else str(x)
        s, lvl, rank = order[c]
        closures[namer[c]] = {
            "operator": op, "args": a, "variant": var, "term": term_text(c),
            "reads": sorted(namer[v] for v in reads.get(c, ())),
            "writes": sorted(namer[v] for v in writes.get(c, ())),
            "order": [s, lvl, rank],
            "derived_from": [atom_text("closure", (c, Sym(op)))]
            + [atom_text("arg", (c, Sym(r), args[c][r])) for r in sorted(args.get(c, {}))]
            + [atom_text("order", (c, s, lvl, rank))],
        }
        if c in templates:
            closures[namer[c]]["template"] = templates[c]
            closures[namer[c]]["derived_from"].append(atom_text("template", (c, Sym(templates[c]))))
        if c in templates and c not in calls:   # what the macro prints from its variants is proven too
            closures[namer[c]]["derived_from"].extend(sorted(atom_text("variant", (c, k, x))
                                                             for k, x in variant_atoms.get(c, ())))
            if c in template_axis:              # a general axis: the constant it passes
                closures[namer[c]]["axis"] = namer[template_axis[c]]
                closures[namer[c]]["derived_from"].append(atom_text("template_axis", (c, template_axis[c])))
            if c in stmts:                      # statements unrolled over the DoF tree, in the order of their keys
                ordered = sorted(stmts[c].items())
                closures[namer[c]]["stmts"] = [
                    {"key": list(key), "stmt": json_term(st), "terms": [[pos, json_term(t)] for pos, t in terms]}
                    for key, (st, terms) in ordered]
                closures[namer[c]]["derived_from"].extend(
                    [atom_text("tree_stmt", (c, key, st)) for key, (st, _t) in ordered]
                    + [atom_text("tree_term", (c, key, pos, t)) for key, (_s, terms) in ordered for pos, t in terms])
        if c in stages:
            closures[namer[c]]["stage"] = stages[c]
            closures[namer[c]]["derived_from"].append(atom_text("stage", (c, Sym(stages[c]))))
        if c in calls:                      # rules/calls.lp: the kernels it calls, in order
            place = lambda t: _call_arg(t, namer, idx_q, idx_v, at_v, joint_index)   # noqa: E731
            steps = []
            for k in sorted(calls[c]):
                kernel, targs = calls[c][k]
                roles = {_call_arg_key(v): r for r, v in args.get(c, {}).items()}
                step = {"kernel": str(kernel), "args": [place(t) for t in targs]}
                if (c, k) in axis_of:       # the unit axis, as the kernel's parameter i
                    i, v = axis_of[c, k]
                    step["args"].insert(i, {"v": namer[v]})
                # the scalar it returns, into its outputs in the order of their roles
                ret = sorted(rets.get(c, {}).get(k, ()), key=lambda r: (roles.get(_call_arg_key(r[0]), ""),
                                                                        term_text(r[0]), r[1]))
                if ret:
                    step["ret"] = [{"out": place(o), "sign": sg} for o, sg in ret]
                steps.append(step)
                closures[namer[c]]["derived_from"].append(atom_text("call", (c, k, kernel, targs)))
                if (c, k) in axis_of:
                    closures[namer[c]]["derived_from"].append(atom_text("call_axis", (c, k, *axis_of[c, k])))
                for o, sg in ret:
                    closures[namer[c]]["derived_from"].append(atom_text("ret", (c, k, o, sg)))
            closures[namer[c]]["calls"] = steps
        if c in jsign:          # the joint's coordinate along its kernels' axis: the sign printed
            closures[namer[c]]["sign"] = jsign[c]
            closures[namer[c]]["derived_from"].append(atom_text("jsign", (c, jsign[c])))

    ir_drivers = _drivers(model, fb, variables, namer)
    trig = sorted((j for (j,) in model.get("trig") if j in joint_index), key=joint_index.get)
    return {
        "kinlog_ir": IR_VERSION,
        **({"drivers": ir_drivers} if ir_drivers else {}),
        "robot": robot, "query": query, "function": function_name(robot, query),
        "solver": str(_one({s for _q, s in model.get("solver")}, "solver")),
        "root": _one([r for (r,) in model.get("root")], "root frame"),
        **({"reference": str(next(iter(model.get("reference")))[0])} if len(model.get("reference")) == 1 else {}),
        "joints": [{"name": own[j], "c_name": c_name[j], "iri": j, "kind": kind.get(j), "index": i,
                    "nq": dof.get(j, (1, 1))[0], "nv": dof.get(j, (1, 1))[1], "idx_q": idx_q[j], "idx_v": idx_v[j],
                    "derived_from": atom_text("joint_order", (j, i)),
                    **({"source_index": source_index[j]} if j in source_index else {}),
                    **({"coords": "cos_sin"} if j in continuous else {}),
                    **({"mimics": own[leader[j]], "multiplier": fold.number(j, "mimic-multiplier"),
                        "offset": fold.number(j, "mimic-offset")} if j in leader else {}),
                    **_limits(fold, j)}
                   for i, j in enumerate(joints)],
        "variables": variables,
        "closures": closures,
        # the joints whose cos and sin are computed before the steps (rules/calls.lp trig/1)
        **({"trig": [{"q_index": idx_q[j], "derived_from": atom_text("trig", (j,))} for j in trig]} if trig else {}),
        "schedule": [namer[c] for c in schedule],
        **({"policies": policies} if policies else {}),
        "traversal": {
            "depth": {term_name(f): d for f, d in sorted(model.get("depth"))},
            "edge_class": {term_name(e): str(k) for e, k in sorted(model.get("edge_class"), key=repr)},
        },
    }


# The outputs of a frame, by the term of their variable (iface(V): the interface's copy of V), are named
# <prefix>_<frame name>; what each is, relative to what (REFERENCE: root = w.r.t. the root frame).
FRAME_OUTPUTS = {"pose": "pose", "twist": "twist", "twist_frame": "twist", "acc": "acc", "acc_frame": "acc",
                 "jac": "jac", "jac_dot": "jac_dot", "classical_acc": "classical_acc", "dv_dq": "dv_dq",
                 "dv_dv": "dv_dv", "da_dq": "da_dq", "da_dv": "da_dv", "da_da": "da_da"}
NAME_KINDS = ("body", "joint", "fixed_joint", "op_frame")       # a frame's first name: Pinocchio's BODY first


def _interface_names(model, fb, namer, outputs, inputs):
    """Name the outputs of frames and the external-wrench inputs after their frames, stably: pose_<frame>,
    twist_<frame>, acc_<frame>, jac_<frame>, fext_<frame>, with <frame> the name the query gave the frame
    (kl:output-label: the API's and CLI's frames, constraints and wrenches as the user wrote them; a frame
    given several names has the first, the others are aliases), else the frame's own name in the model
    (Pinocchio's), else a label from its IRI alone (_iri_label); characters that are no C identifier's
    become '_'. A name two frames would share gets a hash of the frame's IRI. Adding a frame renames no
    other output. Returns {term: {"frame": IRI, "frame_name": name or None, "aliases": [...]}}."""
    import hashlib
    import re
    given = {}
    for _q, f, t, _node in sorted(model.get("output_label"), key=lambda r: r[3]):
        given.setdefault(f, []).append(name_text(str(t)))
    own = {}
    for f, name, kind in sorted(fb.table("frame_name"), key=lambda r: (NAME_KINDS.index(str(r[2])), r[1])):
        own.setdefault(f, name_text(name))
    all_names = {name_text(name) for _f, name, _kind in fb.table("frame_name")}
    driver_frame = {k: f for _q, k, _kind, f in model.get("driver")}
    wrench_frames = [driver_frame.get(v.args[0]) for v in inputs if isinstance(v, Fn) and v.name == "fext"]
    wanted, info = {}, {}
    for v in sorted(outputs | inputs, key=term_text):
        base = v.args[0] if isinstance(v, Fn) and v.name == "iface" else v
        if not isinstance(base, Fn):
            continue
        if base.name in FRAME_OUTPUTS and v in outputs:
            prefix, frame = FRAME_OUTPUTS[base.name], base.args[0]
        elif base.name == "fext" and v in inputs and base.args[0] in driver_frame:
            prefix, frame = "fext", driver_frame[base.args[0]]
        else:
            continue
        labels = given.get(frame) or ([own[frame]] if frame in own else [])
        info[v] = {"frame": frame, "frame_name": labels[0] if labels else None}
        if prefix == "fext" and wrench_frames.count(frame) > 1:     # two wrenches on one frame: by their IRIs
            continue
        texts = labels or [_iri_label(frame, all_names, namer.spaces)]
        wanted[v] = [f"{prefix}_{re.sub(r'[^A-Za-z0-9_]', '_', t)}" for t in texts]
    count = {}
    for names in wanted.values():
        for n in dict.fromkeys(names):
            count[n] = count.get(n, 0) + 1
    taken = set()
    for v, names in wanted.items():
        out = [n if count[n] == 1 else f"{n}_{hashlib.sha1(info[v]['frame'].encode()).hexdigest()[:6]}"
               for n in dict.fromkeys(names)]
        namer.names[v] = out[0]
        if len(out) > 1:
            info[v]["aliases"] = out[1:]
        taken |= set(out)
    for v in sorted(outputs, key=term_text):     # any other output shown in the interface's order (a grasp's
        if isinstance(v, Fn) and v.name == "iface" and v not in wanted:   # wrench) has the output's own name
            namer.names[v] = namer.names[v.args[0]]
            wanted[v] = [namer.names[v]]
            taken.add(namer.names[v])
    for t, n in list(namer.names.items()):            # an internal variable that had such a name yields it
        if n in taken and t not in wanted:
            namer.names[t] = f"{n}_{hashlib.sha1(term_text(t).encode()).hexdigest()[:6]}"
    return info


def _iri_label(iri, names, spaces=()):
    """An unnamed frame's label, from its IRI alone: its last segment (the last two when that is "root",
    a body's root frame: rob:link/L/root), one more while it is a frame name of the model; in a system,
    after its instance's prefix (spaces: Namer's)."""
    k = 1                   # (term_name takes two segments of a body's root frame by itself)
    while term_name(iri, k, spaces) in names and k < 8:
        k += 1
    return term_name(iri, k, spaces)


# a joint's limits as the model states them (kl:lower-limit, ...: URDF <limit>, MJCF range), by IR key
LIMITS = {"lower": "lower-limit", "upper": "upper-limit", "velocity": "velocity-limit", "effort": "effort-limit"}


def _limits(fold, j):
    """{"limits": {lower, upper, velocity, effort}} with the limits the model gives joint j, or {}."""
    numbers = fold.fb.numbers.get(str(j).strip('"'), {})
    given = {k: float(numbers[name]) for k, name in LIMITS.items() if name in numbers}
    return {"limits": given} if given else {}


def _shape(s):
    """An output's shape/2 term (rules/shape.lp) as the IR's "shape" (the array's dimensions) and, for a
    pose given as its homogeneous matrix, "layout": "transform"."""
    if isinstance(s, Fn) and s.name == "matrix":
        return {"shape": [int(s.args[0]), int(s.args[1])]}
    if str(s) == "transform":
        return {"shape": [4, 4], "layout": "transform"}
    if str(s) == "scalar":
        return {"shape": []}
    raise QueryError(f"unknown output shape {term_text(s)} (rules/shape.lp)")


def _dof_parents(model):
    """The DoF tree (rules/impulse_tree.lp dof_parent/2): for each velocity DoF the DoF before it on its
    way to the root, -1 below the root."""
    rows = list(model.get("dof_parent"))
    out = dict(rows)
    if len(out) != len(rows) or sorted(out) != list(range(len(out))):
        raise KinlogError(f"the rules give no DoF tree of one parent per DoF (dof_parent/2: {sorted(out)})")
    return [float(out[i]) for i in range(len(out))]


def json_term(t):
    """A derived term as JSON for the IR: an integer as it is, a constant by its name, f(a, ...) as
    {"f": [a, ...]}, a tuple as a list, a string as {"str": text}."""
    if type(t) is Fn:
        return {t.name: [json_term(a) for a in t.args]}
    if isinstance(t, Sym):
        return str(t)
    if isinstance(t, str):
        return {"str": t}
    if isinstance(t, tuple):
        return [json_term(a) for a in t]
    return t


def _element_of(v, k):
    """The model element a constant's value comes from (an IRI of its term or its folding rule)."""
    for t in (k, v):
        for a in getattr(t, "args", ()):
            if isinstance(a, str) and not isinstance(a, Sym):
                return a
    return term_text(v)


def _element(namer, v, idx_v, nv, joint_index):
    """An argument elem(V, I): element I of array variable V. I is a number, or the joint-space place
    the rules name: at(J1, J2) is the block at J1's rows and J2's columns of an nv x nv matrix (row-major);
    col(J) is J's first column (in the first row) of a matrix with nv columns. Rows and columns count
    velocity DoFs (a joint's block starts at its idx_v), but for row_block's column blocks, one per joint
    (joint_index). "offset" is the block's first element."""
    idx = v.args[1]
    if isinstance(idx, int):
        return {"var": namer[v.args[0]], "index": idx}
    if isinstance(idx, Fn) and idx.name == "at":
        off = idx_v[idx.args[0]] * nv + idx_v[idx.args[1]]
    elif isinstance(idx, Fn) and idx.name == "col":
        off = idx_v[idx.args[0]]
    elif isinstance(idx, Fn) and idx.name == "row_block":       # row_block(J, K, W): J's row, the W columns
        w = idx.args[2]                                           # of K's joint, nv x W nb (regressor.lp)
        off = idx_v[idx.args[0]] * w * len(joint_index) + w * joint_index[idx.args[1]]
    else:
        raise QueryError(f"no array position for element {term_text(idx)}")
    return {"var": namer[v.args[0]], "index": term_text(idx), "offset": off}


def _call_arg_key(t):
    """An IR argument and a call's argument term about it, compared: v(V) and e(V, I) are V, elem(V, I)."""
    if isinstance(t, Fn) and t.name == "v":
        return term_text(t.args[0])
    if isinstance(t, Fn) and t.name == "e":
        return term_text(Fn("elem", t.args))
    return term_text(t)


def _call_arg(t, namer, idx_q, idx_v, nv, joint_index):
    """A call's argument term (rules/calls.lp) as the IR writes it: {"v": variable}, {"e": element (as
    an argument elem/2)}, {"neg": argument}, {"addr": argument (its address)}, {"ptr": argument (an array as it is,
    an element by its address)}, {"cq": q index}, {"sq": q index}, {"n": integer},
    {"tmp": temporary}, {"mul": [argument, argument]}."""
    def arg(t):
        if isinstance(t, Fn) and t.name == "v":
            return {"v": namer[t.args[0]]}
        if isinstance(t, Fn) and t.name == "e":
            return {"e": _element(namer, Fn("elem", t.args), idx_v, nv, joint_index)}
        if isinstance(t, Fn) and t.name in ("neg", "addr", "ptr"):
            return {t.name: arg(t.args[0])}
        if isinstance(t, Fn) and t.name in ("cq", "sq"):
            return {t.name: idx_q[t.args[0]]}
        if isinstance(t, Fn) and t.name == "n":
            return {"n": t.args[0]}
        if isinstance(t, Fn) and t.name == "tmp":
            return {"tmp": str(t.args[0])}
        if isinstance(t, Fn) and t.name == "mul":
            return {"mul": [arg(t.args[0]), arg(t.args[1])]}
        raise QueryError(f"no C argument for the call argument {term_text(t)}")
    return arg(t)


def _drivers(model, fb, variables, namer):
    """Which driver each entry of beta, nu and each fext_* input belongs to (the header names
    them), from drivers.lp's bindex/cindex and the query's drivers: IRI, frame, direction."""
    frames = {k: r for _q, k, _kind, r in model.get("driver")}
    label = {f: name_text(n) for f, n, _kind in sorted(fb.table("frame_name"),
                                                       key=lambda r: (NAME_KINDS.index(str(r[2])), r[1]), reverse=True)}
    label.update({f: name_text(str(t)) for _q, f, t, _n in sorted(model.get("output_label"), key=lambda r: r[3],
                                                                   reverse=True)})
    classical = {k for (k,) in model.get("classical")}
    out = {}
    for rel, arr in (("bindex", "beta"), ("cindex", "nu")):
        if arr not in variables:
            continue
        rows = []
        for k, x in sorted(model.get(rel), key=lambda r: r[1]):
            row = {"index": x, "driver": term_text(k).strip('"') if not isinstance(k, str) else k}
            if isinstance(k, str):
                row["acts_on"] = frames.get(k)
                row["frame_name"] = label.get(frames.get(k))
                row["direction"] = fb.numbers.get(k, {}).get("direction")
                row["acceleration"] = "classical" if k in classical else "spatial"
            rows.append(row)
        out[arr] = rows
    fext = []
    for (v,) in sorted(model.get("input"), key=term_text):
        if isinstance(v, Fn) and v.name == "fext" and v in namer.names:
            k = v.args[0]
            fext.append({"input": namer[v], "driver": k, "acts_on": frames.get(k),
                         "frame_name": label.get(frames.get(k))})
    if fext:
        out["fext"] = fext
    return out


def _fold(fold, v, k, size):
    if k == "identity":
        return [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0, 0, 0, 0]
    if k == "zero":
        return [0.0] * size
    if k == "static_chain":
        return fold.pose12(v.args[0])
    if k == "segment_inertia":
        return fold.segment_inertia(v.args[0])
    if isinstance(k, Fn) and k.name == "joint_subspace":
        return _subspace(fold, *k.args)
    if isinstance(k, Fn) and k.name == "unit_axis":          # a joint's axis as a vector (rules/calls.lp)
        a = k.args[0]
        if a.name == "dir":
            return fold.axis(a.args[0])
        return [float(a.args[1]) if x == str(a.args[0]) else 0.0 for x in "xyz"]
    if isinstance(k, Fn) and k.name == "base_acceleration":
        return fold.base_acceleration(k.args[0])
    if isinstance(k, Fn) and k.name == "base_acceleration_iface":      # [linear; angular] (a runtime parameter)
        a = fold.base_acceleration(k.args[0])
        return a[3:] + a[:3]
    if isinstance(k, Fn) and k.name in ("loop_direction", "loop_direction_local"):
        d = _unit_wrench(k.args[0])
        if k.name == "loop_direction_local":
            return d
        R, p = fold.frame_pose(k.args[1])            # the cut's frame in its segment: X* d
        f, n = la.matvec(R, d[3:]), la.matvec(R, d[:3])
        return la.add(n, la.cross(p, f)) + f
    if isinstance(k, Fn) and k.name == "policy_parameter":      # policy_constraint_solve.lp
        return [float(fold.fb.numbers[k.args[0]]["parameter"])]
    if isinstance(k, Fn) and k.name in ("mimic_multiplier", "mimic_offset"):     # rules/mimic.lp
        return [fold.number(k.args[0], k.name.replace("_", "-"))]
    if isinstance(k, Fn) and k.name == "mimic_weight":      # k_1 k_2 of a pair (1: a joint without a leader)
        w = 1.0
        for j in k.args:
            w *= fold.number(j, "mimic-multiplier") if (j,) in fold.followers else 1.0
        return [w]
    if isinstance(k, Fn) and k.name == "literal":           # a decimal the rules write (policy_constraint_solve.lp)
        return [float(k.args[0])]
    if isinstance(k, Fn) and k.name in ("grasp_unit_directions", "grasp_directions"):    # rules/grasp_blocks.lp
        # the grasp's rows in the order of its constraint rows: lc(G, Dir) by Dir (force(x) .. torque(z))
        rows = sorted({d for _k, g, d in list(fold.m.get("grasp_row")) + list(fold.m.get("kkt_row"))
                       if g == k.args[0]}, key=term_text)
        out = []
        for direction in rows:
            d = _unit_wrench(direction)
            if k.name == "grasp_directions":          # X* d: moved from the grasp frame to its segment
                R, p = fold.frame_pose(k.args[1])
                f, n = la.matvec(R, d[3:]), la.matvec(R, d[:3])
                d = la.add(n, la.cross(p, f)) + f
            out += d
        return out
    if isinstance(k, Fn) and k.name == "grasp_map":             # rules/grasp_inverse.lp
        return _grasp_map(fold, k.args[0])
    if isinstance(k, Fn) and k.name in ("constraint_direction", "constraint_direction_local"):
        # kl:direction is [linear; angular] (the interface's); the sweeps' unit force [torque; force]
        d = [float(x) for x in fold.fb.numbers[k.args[0]]["direction"]]
        if k.name == "constraint_direction_local":
            return d[3:] + d[:3]
        R, p = fold.frame_pose(k.args[1])            # at the constraint's frame F: X_{R<-F}^* d
        f, n = la.matvec(R, d[:3]), la.matvec(R, d[3:])
        return la.add(n, la.cross(p, f)) + f
    raise QueryError(f"no folding rule for constant {term_text(k)}")


def _grasp_map(fold, ro):
    """[P, Q, G] of the grasps of object segment ro (dyn2b/grasps.h): G's block k moves grasp k's wrench
    ([torque; force] in its frame's axes, about its origin) to ro; a point contact's torque columns are
    zero. P = G^+ over the components the grasps carry (minimum norm), Q = I - P G on them, zero off them."""
    import numpy as np
    kinds = {g: (str(kind), o) for g, kind, o, _w in fold.fb.table("grasp")}
    slots = sorted((x, g) for g, r, x in fold.m.get("grasp_slot") if r == ro)
    n = len(slots)
    G = np.zeros((6, 6 * n))
    carried = []
    for x, g in slots:
        kind, o = kinds[g]
        R, p = fold.frame_pose(o)
        R, p = np.array(R), np.array(p)
        px = np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])
        G[:3, 6 * x:6 * x + 3], G[:3, 6 * x + 3:6 * x + 6], G[3:, 6 * x + 3:6 * x + 6] = R, px @ R, R
        carried += list(range(6 * x + (3 if kind == "point_contact" else 0), 6 * x + 6))
        if kind == "point_contact":
            G[:, 6 * x:6 * x + 3] = 0.0
    Gs = G[:, carried]
    Ps = np.linalg.pinv(Gs)
    P, Q = np.zeros((6 * n, 6)), np.zeros((6 * n, 6 * n))
    P[carried, :] = Ps
    Q[np.ix_(carried, carried)] = np.eye(len(carried)) - Ps @ Gs
    return [float(x) + 0.0 for x in np.concatenate([P.ravel(), Q.ravel(), G.ravel()])]


# n x n matrices over the degrees of freedom (derivatives.lp, minverse.lp), row-major.
MATRIX_QUANTITIES = ("torque_position_derivative", "torque_velocity_derivative", "inverse_inertia",
                     "acceleration_position_derivative", "acceleration_velocity_derivative")


def _subspace(fold, kind, axis, sign):
    """S = sign [axis; 0] (revolute) or sign [0; axis] (prismatic), the joint's motion subspace."""
    if axis.name == "principal":
        u = [float(axis.args[1]) if a == str(axis.args[0]) else 0.0 for a in "xyz"]
    else:
        u = fold.axis(axis.args[0])
    u = [float(sign) * x + 0.0 for x in u]
    return u + [0.0] * 3 if str(kind) == "revolute" else [0.0] * 3 + u


def _unit_wrench(direction):
    """torque(x) -> [1,0,0, 0,0,0]; force(z) -> [0,0,0, 0,0,1]."""
    out = [0.0] * 6
    out[(0 if direction.name == "torque" else 3) + "xyz".index(str(direction.args[0]))] = 1.0
    return out


ERROR_ORDER = ["unknown_frame", "attachment_count", "unknown_kind", "missing_origin_offset", "missing_axis",
               "conflicting_axis", "joint_within_body", "frame_in_two_bodies", "unknown_root", "two_roots",
               "no_root", "disconnected", "body_split"]

MESSAGES = {
    "missing_axis": "joint has no common axis that names a vector of one of its attachment frames",
    "conflicting_axis": "joint's attachments name different axes",
    "unknown_frame": "joint names an attachment {d} that is not a frame in the model",
    "attachment_count": "joint must be between exactly 2 frames, has {d}",
    "missing_origin_offset": "joint's origin-offset does not relate the origins of its two attachment frames",
    "unknown_kind": "joint is neither revolute nor prismatic nor a free flyer nor spherical",
    "continuous_kind": "joint is kl:continuous (unbounded, q holds cos and sin) but not a kc:RevoluteJoint",
    "spherical_axis": "spherical joint has a common axis; a spherical joint has three rotational DoF and no axis",
    "spherical_kind": "joint is typed both as a free flyer and as a spherical joint",
    "spherical_reversed": "spherical joint is walked from its child to its parent; its parent side must face the root",
    "free_flyer_axis": "free-flyer joint has a common axis; a free flyer has six DoF and no axis",
    "free_flyer_reversed": "free-flyer joint is walked from its child to its parent; its parent side must face the root",
    "joint_within_body": "joint connects two frames of the same body {d}",
    "frame_in_two_bodies": "frame belongs to two bodies (also {d})",
    "two_roots": "is one of {d} root frames (frames no pose or joint leads to); exactly one is needed",
    "no_root": "the model has no root frame (every frame is reached by some pose or joint)",
    "unknown_root": "query root is not a frame of the model",
    "disconnected": "frame is not connected to the root (the model is disconnected)",
    "body_split": "body's frames are in two moving segments (also {d})",
    "joint_index_repeated": "joint has the same kl:joint-index as {d}; the indices number the joints from 0, each once",
    "joint_index_range": "joint's kl:joint-index is not below {d}, the number of joints with one; the indices number "
                         "the joints from 0, each once",
    "unknown_output": "query asks for the {d} of an entity the robot does not have",
    "unknown_named_output": "query asks for the output {d}, which its solver does not give (kl:output)",
    "unsupported_output": "query asks for the {d} of a frame that is not a segment reference frame",
    "unknown_base_acceleration": "base acceleration is not an acceleration twist coordinate of the model",
    "base_acceleration_frame": "base acceleration is seen by {d}, which does not move with the root",
    "inertia_without_com": "inertia is about point {d}, which has no position",
    "inertia_frames_outside_body": "inertia coordinate {d} is seen by a frame outside its body's segment",
    "no_producer": "no closure produces the requested output",
    "cut_within_segment": "loop-closing joint connects two frames of one rigid segment {d}",
    "cut_axis_not_principal": "loop-closing joint has a general axis {d}; dynamics on loops needs a principal axis",
    "driver_unsupported": "driver is not for the {d} solver: acceleration constraints need HybridDynamics, "
                          "external wrenches HybridDynamics or RNEA",
    "driver_frame": "driver acts on {d}, which is not a frame of the robot",
    "driver_fixed": "acceleration constraint acts on {d}, which no joint moves (it holds whatever the robot does)",
    "hd_without_drivers": "hybrid-dynamics query has no driver: add acceleration constraints or external wrenches "
                          "(kl:driver; API constraints= or wrenches=, CLI --constraint or --wrench), or ask for aba",
    "unscheduled": "closure has no place in the schedule",
    "policy_parameter_missing": "policy {d} needs a parameter (kl:policy-parameter; API/CLI: {d}(NUMBER))",
    "unknown_policy": "names the policy {d}, which kinlog does not know (see rules/policy_<name>.lp)",
    "unknown_policy_value": "policy has no value {d} (its values are in rules/policy_<name>.lp)",
    "conflicting_policy": "policy {d} is given two different values",
    "spherical_solver": "is a spherical (ball) joint, and {d} is not derived for spherical (ball) joints "
                        "(rules/spherical.lp lists the queries that are)",
    "spherical_step": "is a spherical (ball) joint, and the step {d} is not derived for spherical (ball) joints: "
                      "a policy chose it (spherical joints take the default frame and articulated_inertia "
                      "policies)",
    "free_flyer_not_base": "is a free flyer moved by another joint: kinlog derives {d} with a free flyer only "
                           "at the floating base (its parent fixed)",
    "mimic_leader": "mimic joint follows {d}, which is not a one-DoF joint of the tree with coordinates of its own "
                    "(a follower of a follower, or no joint of the robot)",
    "mimic_output": "query asks for the torque of a mimic joint, which has none of its own (it is part of {d}'s)",
    "split_write": "is written both at the update and at the solve of a split solver",
    "frame_root_unsupported": "policy frame: root is not derived for {d} (fvk, fak, rnea, nle and aba of a "
                              "fixed-base robot without drivers)",
    "articulated_inertia_unsupported": "is a free flyer in a query with drivers: the policy "
                                       "articulated_inertia=cached does not split a free flyer's driver terms; "
                                       "use articulated_inertia=recomputed",
    "no_joints": "the query's matrices are over the robot's velocity DoFs, and no joint of it moves",
    "no_contacts": "impulse dynamics needs contacts (kl:contact; API contacts={frame: '3d' | '6d'}, CLI --contact "
                   "FRAME[:3d|6d])",
    "contact_unsupported": "contacts are for the impulse-dynamics query (ImpulseDynamics), not {d}",
    "unknown_contact_frame": "contact acts on {d}, which is not a frame of the robot",
    "contact_on_root": "contact acts on {d}, which no joint moves: its impulse is undetermined",
    "contact_twice": "contact acts on {d}, as another contact does: their impulses are undetermined",
    "frame_derivative_reference": "asks for frame velocity or acceleration derivatives in reference {d}; they are "
                                  "derived in world and local (kl:World, kl:Local)",
    "classical_solver": "query asks for the classical acceleration of a frame from the {d} solver; fak computes "
                        "frames' accelerations (kl:classical-acceleration-of)",
    "classical_reference": "asks for classical accelerations in reference {d}; they are in the frame's axes (local) "
                           "or in root axes about the frame's origin (local_world_aligned)",
    "kkt_joint_loop": "closes a loop with a joint: the policy closed_chain=kkt solves grasps (welds, point contacts) "
                      "only; use closed_chain=hybrid",
    "grasp_object_fixed": "grasp holds {d}, which no free flyer moves: inverse dynamics shares the wrench of a "
                          "free-flying object among its grasps (mount the object floating)",
    "grasp_object_not_leaf": "grasp holds {d}, which carries other segments: inverse dynamics shares the wrench of "
                             "a single free body among its grasps",
    "grasp_object_deeper": "grasp's end-effector segment {d} is nearer the root than the object it holds: the "
                           "object must hang on the world (or nearer the root) for inverse dynamics",
    "split_output": "is an output computed at the update of a split solver (it depends on q alone); "
                    "the cached policies are for outputs that depend on qd or tau",
}


def _model_error(err, fb, count):
    code, ident, detail = err
    msg = MESSAGES.get(str(code), str(code)).format(d=term_text(detail) if not isinstance(detail, str) else detail)
    if count > 1:
        msg += f" (and {count - 1} more problem{'s' if count > 2 else ''})"
    file = _file_of(fb, ident)
    return ModelError(file, term_text(ident).strip('"') if not isinstance(ident, str) else ident, msg)


def _file_of(fb, ident):
    for f, s in fb.facts.items():
        if s.id == ident:
            return s.file
    for f, s in fb.facts.items():
        if ident in f.args:
            return s.file
    return None
