"""IR -> template context: C lvalues for variables, dyn2b function names for operator variants.

Everything the templates print is decided here, so the templates stay free of logic.
"""
from kinlog.codegen.extensions import OPERATORS as EXTENSION_OPERATORS

JOINT_ARRAYS = ("q", "qd", "qdd", "tau")
JOINT_QUANTITY = {"joint_position": "q", "joint_velocity": "qd", "joint_acceleration": "qdd", "joint_force": "tau"}
UNITS = {
    "pose": "R (3x3 row-major, unitless) then p (m): pose of the frame w.r.t. the root",
    "twist": "[angular (rad/s); linear (m/s)] in the frame's axes, reference point its origin",
    "acceleration": "[angular (rad/s^2); linear (m/s^2)], spatial acceleration, frame axes and origin",
    "wrench": "[torque (N m); force (N)] in the frame's axes, reference point its origin",
    "joint_position": "rad (revolute) or m (prismatic)",
    "joint_velocity": "rad/s or m/s",
    "joint_acceleration": "rad/s^2 or m/s^2",
    "joint_force": "N m (revolute) or N (prismatic)",
    "loop_error": "[axis misalignment (sin of the angle, 3); gap (m, 3)] in root axes; zero when the loop closes",
    "acceleration_energy": "acceleration energy of each constraint, d . acc (unit force times m/s^2 or rad/s^2)",
    "constraint_force": "magnitude of each constraint force (N or N m per unit direction)",
}


def _fmt(x):
    return repr(float(x))


def _comment_text(text):
    import json
    return json.dumps(str(text))[1:-1].replace("*/", "*\\/")


def _is_identity(v):
    return v["role"] == "constant" and v["init"] == [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0, 0, 0, 0]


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


def compose_literal(a, K):
    """The 12 C expressions of out = a . K for a runtime pose `a` and a constant pose K written as
    literals: terms with a zero coefficient vanish and +-1 coefficients are plain signs, which the C
    compiler may not do itself (x * 0.0 is not 0 for x = NaN, so IEEE forbids folding it)."""
    def dot(terms, extra=None):
        parts = []
        for coeff, expr in terms:
            if coeff == 0.0:
                continue
            parts.append(("-" if coeff < 0 else "+", expr if abs(coeff) == 1.0 else f"{_fmt(abs(coeff))} * {expr}"))
        if extra is not None:
            parts.append(("+", extra))
        if not parts:
            return "0.0"
        text = " ".join(f"{sign} {e}" for sign, e in parts)
        return text[2:] if text.startswith("+ ") else "-" + text[2:]
    R = [[K[3 * k + j] for j in range(3)] for k in range(3)]
    out = []
    for i in range(3):
        for j in range(3):
            out.append(dot([(R[k][j], f"{a}[{3 * i + k}]") for k in range(3)]))
    for i in range(3):
        out.append(dot([(K[9 + k], f"{a}[{3 * i + k}]") for k in range(3)], extra=f"{a}[{9 + i}]"))
    return out


def _sincos_calls(angles):
    """The up-front cos/sin calls for the joint angles q[i], i in `angles` (only those a revolute joint
    step reads): two neighbouring angles per dyn2b_sincos2 (an SSE2 pair), the rest one by one.
    Explicit calls: gcc compiles a loop over the pairs much worse inside a large solver."""
    calls, i, last = [], 0, max(angles, default=-1)
    while i <= last:
        if i in angles and i + 1 in angles:
            calls.append(f"dyn2b_sincos2(q + {i}, sq_ + {i}, cq_ + {i})")
            i += 2
            continue
        if i in angles:
            calls.append(f"dyn2b_sincos(q[{i}], sq_ + {i}, cq_ + {i})")
        i += 1
    return calls


def lower(ir):
    fn = ir["function"]
    nj = len(ir["joints"])
    variables = ir["variables"]

    # The interface: input arrays in a fixed order, then one output struct.
    inputs = []
    for arr in JOINT_ARRAYS:
        if any(v["role"] == "input" and JOINT_QUANTITY.get(v["quantity"]) == arr for v in variables.values()):
            inputs.append({"name": arr, "size": nj,
                           "doc": UNITS[next(k for k, a in JOINT_QUANTITY.items() if a == arr)]})
    for n, v in sorted(variables.items()):
        if v["role"] == "input" and "index" not in v:
            inputs.append({"name": n, "size": v["size"], "doc": UNITS.get(v["quantity"], v["quantity"])})
    outputs, offset = [], 0
    out_joint = {}
    for arr in JOINT_ARRAYS:
        names = sorted((v["index"], n) for n, v in variables.items()
                       if v["role"] == "output" and JOINT_QUANTITY.get(v["quantity"]) == arr)
        if names:
            for k, (_i, n) in enumerate(names):
                out_joint[n] = f"out->{arr}[{k}]"
            outputs.append({"name": arr, "size": len(names), "offset": offset,
                            "joints": [variables[n]["joint"] for _i, n in names],
                            "joint_labels": [_comment_text(variables[n]["joint"]) for _i, n in names],
                            "quantity": variables[names[0][1]]["quantity"],
                            "doc": UNITS[variables[names[0][1]]["quantity"]]})
            offset += len(names)
    for n, v in sorted(variables.items()):
        if v["role"] == "output" and n not in out_joint:
            outputs.append({"name": n, "size": v["size"], "offset": offset, "quantity": v["quantity"],
                            "joints": [], "doc": UNITS.get(v["quantity"], v["quantity"])})
            offset += v["size"]

    # A robot without movable joints has nothing to compute: C99 has no empty struct, so the output
    # struct gets one placeholder double (always 0; not in interface.json) that a step writes.
    placeholder = not outputs
    if placeholder:
        outputs.append({"name": "none", "size": 1, "offset": 0, "quantity": "none", "joints": [],
                        "placeholder": True,
                        "doc": "placeholder, always 0: the robot has no movable joints, so no outputs"})
        offset = 1

    def lv(name):
        if isinstance(name, dict):          # element of an array variable
            return f"{lv(name['var'])}[{name['index']}]"
        v = variables[name]
        if name in out_joint:
            return out_joint[name]
        if "index" in v and v["role"] == "input":
            return f"{JOINT_QUANTITY[v['quantity']]}[{v['index']}]"
        if v["role"] == "output":
            return f"out->{name}"
        if v["role"] == "input":
            return name
        if v["role"] == "constant":
            return f"K_{name}"
        if "list" in v:                      # a driver force: a slice of its segment's list
            return f"({v['list']} + {v['offset']})"
        return f"{name}[0]" if v["size"] == 1 else name

    constants = [{"name": f"K_{n}", "size": v["size"], "init": ", ".join(_fmt(x) for x in v["init"]),
                  "quantity": v["quantity"]}
                 for n, v in sorted(variables.items()) if v["role"] == "constant"]
    locals_ = [{"name": n, "size": v["size"]} for n, v in sorted(variables.items())
               if v["role"] == "local" and "list" not in v]

    steps, trig = [], set()
    literal_pose = {}       # pose variable -> (a, C) of the step that wrote it as a . C-literals
    for cname in ir["schedule"]:
        c = ir["closures"][cname]
        a = {role: lv(var) for role, var in c["args"].items()}
        var = c["variant"]
        step = {"name": cname, "operator": c["operator"], "a": a, "macro": c["operator"], "module": "op"}
        if c["operator"] in EXTENSION_OPERATORS:
            step["module"], step["macro"] = "ext", EXTENSION_OPERATORS[c["operator"]]
        if "kind" in var:
            axis = var["axis"]
            sign = var.get("sign", 1) * axis["sign"]
            step["kind"] = var["kind"]
            step["sfx"] = "" if axis["axis"] == "general" else "_" + axis["axis"]
            step["neg"] = "-" if sign < 0 else ""
            if axis["axis"] == "general":
                cname_axis = f"K_axis_{cname}"
                constants.append({"name": cname_axis, "size": 3, "quantity": "unit axis",
                                  "init": ", ".join(_fmt(x) for x in axis["direction"])})
                step["axis_arg"] = cname_axis + ", "
            else:
                step["axis_arg"] = ""
        if "m" in var:
            step["m"], step["mm"] = var["m"], var["m"] * var["m"]
        if c["operator"] == "constraint_coupling" and var.get("once"):
            step["macro"] = "constraint_coupling_diagonal"
        if c["operator"] == "constraint_solve" and var.get("method") == "lstsq":
            step["macro"] = "constraint_solve_lstsq"
        if c["operator"] == "loop_error":      # the check takes the axis as a vector, principal or not
            axis = var["axis"]
            vec = axis["direction"] if axis["axis"] == "general" else \
                [float(axis["sign"]) if a == axis["axis"] else 0.0 for a in "xyz"]
            step["axis_const"] = f"K_axis_{cname}"
            if axis["axis"] != "general":       # a general axis has its constant from the joint variant
                constants.append({"name": step["axis_const"], "size": 3, "quantity": "unit axis",
                                  "init": ", ".join(_fmt(x) for x in vec)})
            step["a"]["axis"] = step["axis_const"]
        if c["operator"] in ("joint_pose", "pose_joint"):
            # how the joint motion is passed: a revolute joint whose angle is an input element takes
            # cos/sin from the up-front dyn2b_sincos_n (cq_, sq_; pairs of angles share SSE2 registers)
            qvar = c["args"]["q"]
            if var["kind"] == "revolute" and isinstance(qvar, str) and variables[qvar]["role"] == "input" \
                    and "index" in variables[qvar]:
                i = variables[qvar]["index"]
                trig.add(i)
                step["c"], step["s"] = f"cq_[{i}]", f"{step['neg']}sq_[{i}]"
                step["motion"], step["motion_arg"] = "revolute_cs", f"{step['c']}, {step['s']}"
            else:
                step["motion"], step["motion_arg"] = var["kind"], step["neg"] + a["q"]
        if c["operator"] == "joint_pose":
            step["macro"] = "joint_pose_origin" if var.get("offset") == "identity" else "joint_pose_offset"
        if c["operator"] == "pose_joint":
            # parent = a . C (an earlier a . C-literals step, e.g. a joint frame that is an output too):
            # recompute the parent from a and C's literals instead of reading it back, so the joint
            # motion works on values the compiler still holds (it CSEs them with the earlier step);
            # reading the just-stored pose back made the every-frame FPK ~20 % slower
            src = literal_pose.get(c["args"]["parent"]) if var.get("offset") == "identity" \
                and var["axis"]["axis"] != "general" else None
            if var.get("offset") == "identity" and src is None:
                step["macro"] = "pose_joint_origin"
            else:           # out = (parent . C) . J(q), C as literals, then J(q) in place
                step["macro"] = "pose_joint_literal"
                if src is None:
                    step["exprs"] = compose_literal(step["a"]["parent"], variables[c["args"]["offset"]]["init"])
                    del step["a"]["offset"]
                else:
                    step["exprs"] = compose_literal(lv(src[0]), variables[src[1]]["init"])
                if var["axis"]["axis"] != "general":    # fused: the temporaries, then the motion
                    step["macro"] = "pose_joint_fused" if "c" in step or var["kind"] != "revolute" \
                        else "pose_joint_fused_q"
                    step["temps"] = step.pop("exprs")
                    step["exprs"] = joint_motion_exprs(var["kind"], var["axis"]["axis"],
                                                       [f"t{i}" for i in range(12)])
        if c["operator"] == "pose_compose" and not _is_identity(variables[c["args"]["a"]]) \
                and variables[c["args"]["b"]]["role"] == "constant":
            literal_pose[c["args"]["out"]] = (c["args"]["a"], c["args"]["b"])
            step["macro"] = "pose_literal"            # a . C with C's literals
            step["exprs"] = compose_literal(step["a"]["a"], variables[c["args"]["b"]]["init"])
            del step["a"]["a"], step["a"]["b"]
        elif c["operator"] == "pose_compose" and _is_identity(variables[c["args"]["a"]]):
            b = variables[c["args"]["b"]]     # identity . b: a copy (of a constant: its literals)
            step["macro"] = "pose_literal" if b["role"] == "constant" else "pose_copy"
            if b["role"] == "constant":
                step["exprs"] = [_fmt(x) for x in b["init"]]
                del step["a"]["b"]
            del step["a"]["a"]
        if c["operator"] in ("twist_outward", "acc_outward"):
            parent = c["args"]["parent"]
            is_zero = variables[parent]["role"] == "constant" and not any(variables[parent]["init"])
            step["macro"] = c["operator"] + ("_from_rest" if is_zero else "")
            if is_zero:
                del step["a"]["parent"]     # a segment moving from rest reads no parent twist
        steps.append(step)
    if placeholder:
        steps.append({"name": "no_outputs", "operator": "no_outputs", "macro": "no_outputs", "module": "op",
                      "a": {"out": "out->none[0]"}})

    used = {x.split("[")[0] for s in steps for x in s["a"].values()} | {s.get("axis_arg", "")[:-2] for s in steps}
    constants = [k for k in constants if k["name"] in used]

    return {
        "ir": ir, "fn": fn, "guard": fn.upper() + "_H", "nj": nj, "inputs": inputs, "outputs": outputs,
        "out_size": offset, "constants": constants, "locals": locals_, "steps": steps,
        # cos/sin of q[0 .. n-1] into cq_/sq_ before the steps, two angles per call (SSE2 pairs);
        # explicit calls: gcc compiles a loop over the pairs much worse inside a large solver
        "trig_n": max(trig) + 1 if trig else 0,
        "trig_calls": _sincos_calls(trig),
        # the model's own names go into C comments: no comment end, printable ASCII (JSON escapes)
        "joints": [dict(j, label=_comment_text(j["name"])) for j in ir["joints"]],
        # The demo prints the last few outputs (e.g. the end effector for FPK).
        "demo_outputs": outputs[-3:],
        "demo_vars": "int k, i;" if inputs else "int k;",
    }


def interface(ctx):
    """What the Python wrapper needs to call the library: argument order and output layout."""
    return {"function": ctx["fn"], "joints": [j["name"] for j in ctx["joints"]],
            "joint_iris": [j["iri"] for j in ctx["joints"]],
            # the C identifier of each joint (the header's), by the model's own name
            "c_names": {j["name"]: j.get("c_name", j["name"]) for j in ctx["joints"]},
            "inputs": [{"name": i["name"], "size": i["size"]} for i in ctx["inputs"]],
            "outputs": [{k: o[k] for k in ("name", "size", "offset", "quantity", "joints") if k in o}
                        for o in ctx["outputs"] if not o.get("placeholder")],
            "out_size": ctx["out_size"],
            # accepted model problems (e.g. non-physical inertias), for a reviewer to see
            "warnings": list(ctx["ir"].get("warnings", []))}
