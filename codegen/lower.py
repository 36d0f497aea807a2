"""IR -> template context: the C text of the IR's terms (variables' lvalues, call arguments, statements,
signs, axis suffixes) through tables, and the interface's layout and documentation.

The IR (docs/ir.md) carries every choice the rules made; this module turns its terms into text, and the
templates print that text without logic of their own.
"""
import math
import re

from kinlog.base.errors import KinlogError
from kinlog.codegen import tree_solve
from kinlog.codegen.c_text import (code as c_code, code_tree, comment, comment_join, comment_lines, identifier,
                                   number as _fmt, string)
from kinlog.codegen.extensions import OPERATORS as EXTENSION_OPERATORS
from kinlog.codegen.header_doc import (UNITS, IFACE_UNITS, CONVENTIONS, CONVENTION_LINE,
                                        REFERENCE_OF, REFERENCED, REFERENCED_QUANTITIES, REFERENCE_DOC,
                                        FREE_UNITS, CONTINUOUS_UNITS, CONTINUOUS_DOC, SPHERICAL_UNITS,
                                        SPHERICAL_DOC, MIMIC_DOC, FREE_DOC, FREE_DERIVATIVE_DOC)
from kinlog.codegen.ir import MATRIX_QUANTITIES

JOINT_ARRAYS = ("q", "qd", "qdd", "tau")
JOINT_QUANTITY = {"joint_position": "q", "joint_velocity": "qd", "joint_acceleration": "qdd", "joint_force": "tau"}
def _wrapped(names, per_line=16):
    """An output's joint names for the header comment, per_line to a line: no line of the header may grow
    with the model (a compiler reads C99 lines and literals of up to 4095 characters)."""
    return comment_join([comment_join(names[i:i + per_line], ", ") for i in range(0, len(names), per_line)],
                        ",\n *        ")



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


# The temporaries of the statement blocks that print calls (operators.c.j2 *_calls), as a call's
# argument tmp(T) names them, and the blocks that declare them.
CALL_TEMPS = {"d": "&D", "ia": "Ia", "x": "X_", "f": "f_", "t": "t"}
BLOCK_TEMPS = {"aba_project_calls": {"d"}, "minv_project_calls": {"d"}, "aba_to_parent_calls": {"ia"},
               "pose_temp_calls": {"x"}, "screw_temp_calls": {"t"}, "force_temp_calls": {"f"}}
# C text of IR terms: a joint's sign (jsign), the axis in a joint kernel's name (its variant's axis)
NEG = {1: "", -1: "-"}
AXIS_SUFFIX = {"x": "_x", "y": "_y", "z": "_z", "general": ""}


def _call_step(step, c, lv, variables):
    """A step whose closure names its calls (IR "calls", rules/calls.lp): each call's C text through the
    table of argument terms (v, e, neg, addr, cq, sq, n, tmp, mul); "names": the variables it prints."""
    names, temps, angles = [], set(), set()

    def text(a):
        (kind, x), = a.items()
        if kind == "v":
            names.append(lv(x))
            return lv(x)
        if kind == "e":
            v = variables[x["var"]]
            if "at" in v and v["role"] == "input" and "offset" not in x:    # a joint's slice of an input array
                out = f"{JOINT_QUANTITY[v['quantity']]}[{v['at'] + x['index']}]"
            else:
                out = lv(x)
            names.append(out)
            return out
        if kind == "neg":
            return "-" + text(x)
        if kind == "addr":
            return "&" + text(x)
        if kind == "ptr":
            return _pointer(text(x))
        if kind in ("cq", "sq"):         # cos, sin of q[x], computed up front (trig)
            angles.add(x)
            return f"{kind}_[{x}]"
        if kind == "n":
            return str(x)
        if kind == "tmp":
            temps.add(x)
            return CALL_TEMPS[x]
        if kind == "mul":
            return f"{text(x[0])} * {text(x[1])}"
        raise KeyError(kind)

    calls = []
    for k in c["calls"]:
        expr = f"{k['kernel']}({', '.join(text(a) for a in k['args'])})"
        rets = k.get("ret", [])
        signs = {r["sign"] for r in rets}
        assert len(signs) <= 1, f"{step['name']}: a call's results stored with different signs"
        sign = "-" if signs == {-1} else ""
        outs = " = ".join(text(r["out"]) for r in rets)
        calls.append({"kernel": k["kernel"], "expr": expr, "outs": outs, "sign": sign,
                      "stmt": f"{outs} = {sign}{expr}" if rets else expr})
    # the statement block is the closure's proven template (rules/templates.lp); it declares the temporaries
    undeclared = temps - BLOCK_TEMPS.get(step["macro"], set())
    if undeclared:
        raise KinlogError(f"closure {step['name']} ({step['operator']}): its calls pass the temporaries "
                          f"{sorted(undeclared)}, which its template {step['macro']} does not declare")
    # the angles it reads: a split solver computes their cos and sin in the part that has the step
    step = dict(step, calls=calls, names=names, module="op", angles=sorted(angles))
    if "sign" in c:
        step["neg"] = NEG[c["sign"]]
    return step


MIMIC_CONSTANTS = ("mimic_multiplier", "mimic_offset")
# The constraint-space arrays (drivers.lp): arrays of m entries, also for one constraint.
ARRAY_QUANTITIES = ("constraint_matrix", "acceleration_energy", "constraint_force")


def _pointer(lvalue):
    """The address of an lvalue the lowering prints (a call's ptr(A)): an element (`qd[3]`, `out->Ag[12]`,
    a size-1 local `m[0]`) by &; an array (`(qd + 3)`, `out->hg`, a local, a constant) as it is."""
    return f"&{lvalue}" if lvalue.endswith("]") else lvalue


KKT_OPERATORS = ("kkt_directions", "kkt_entry", "kkt_residual", "kkt_solve", "kkt_correct")
BLOCK_OPERATORS = ("block_project", "block_energy", "block_energy_root", "block_coupling", "block_to_parent",
                   "block_u", "grasp_cut_directions", "grasp_drift")

# an output about one entity (pose("<frame IRI>"), jac(...)): the entity, for the interface's "of"
_OF = re.compile(r'\w+\("((?:[^"\\]|\\.)*)"\)')

# The joints with several coordinates, as the header names them.
MULTI_KIND = {"free": "free flyer", "spherical": "spherical"}


def _limits_doc(j):
    """A joint's limits as the model states them, for the header's joint list ("" when it gives none)."""
    lim = j.get("limits", {})
    parts = []
    if "lower" in lim or "upper" in lim:
        parts.append(f"q in [{_fmt(lim.get('lower', -math.inf))}, {_fmt(lim.get('upper', math.inf))}]")
    parts += [f"|{v}| <= {_fmt(lim[k])}" for k, v in (("velocity", "qd"), ("effort", "tau")) if k in lim]
    return f"; limits {', '.join(parts)}" if parts else ""
def _joint_doc(joints, free):
    """The header's joint list: the index into every joint array; with a free flyer, each joint's
    slices of q and of qd/qdd/tau."""
    def named(j, kind):
        return (f"{comment(j['name'])} ({kind}; C identifier {identifier(j['c_name'])}) <{comment(j['iri'])}>"
                f"{_limits_doc(j)}")
    if not free and not any("mimics" in j for j in joints):
        return comment_lines(f"[{j['index']}] {named(j, j['kind'])}" for j in joints)
    out = []
    for j in joints:
        if "mimics" in j:       # rules/mimic.lp: no slice of its own
            out.append(f"(none; follows {comment(j['mimics'])}: q = {_fmt(j['multiplier'])} q_leader + "
                       f"{_fmt(j['offset'])}, its torque onto the leader's): {named(j, j['kind'])}")
        elif j.get("coords") == "cos_sin":
            out.append(f"q[{j['idx_q']}..{j['idx_q'] + 1}] (cos, sin), qd/qdd/tau[{j['idx_v']}]: "
                       f"{named(j, 'continuous')}")
        elif j.get("nv", 1) == 1:
            out.append(f"q[{j['idx_q']}], qd/qdd/tau[{j['idx_v']}]: {named(j, j['kind'])}")
        else:
            out.append(f"q[{j['idx_q']}..{j['idx_q'] + j['nq'] - 1}], qd/qdd/tau[{j['idx_v']}..{j['idx_v'] + j['nv'] - 1}]: "
                       f"{named(j, MULTI_KIND[j['kind']])}")
    return comment_lines(out)


def lower(ir):
    fn = ir["function"]
    nj = len(ir["joints"])
    variables = ir["variables"]
    # q holds nq coordinates, qd, qdd and tau nv (nq = nv = nj without a free flyer)
    nq = sum(j.get("nq", 1) for j in ir["joints"])
    nv = sum(j.get("nv", 1) for j in ir["joints"])
    free = any(j["kind"] == "free" for j in ir["joints"])
    spherical = any(j["kind"] == "spherical" for j in ir["joints"])
    mimic = any("mimics" in j for j in ir["joints"])
    continuous = any(j.get("coords") == "cos_sin" for j in ir["joints"])

    def units(quantity):
        return UNITS.get(quantity, quantity) + (FREE_UNITS.get(quantity, "") if free else "") \
            + (SPHERICAL_UNITS.get(quantity, "") if spherical else "") \
            + (CONTINUOUS_UNITS.get(quantity, "") if continuous else "")

    def iface_units(quantity):
        return IFACE_UNITS.get(quantity) or UNITS.get(quantity, quantity)

    def frame_doc(v, reference=None):
        """; frame NAME <IRI> (and what it is relative to) for an output or input of a frame."""
        if "frame" not in v:
            return ""
        name = f"{v['frame_name']} " if v.get("frame_name") is not None else ""
        rel = {"root": f", w.r.t. the root <{ir['root']}>", None: ""}.get(reference, "")
        return f"; frame {name}<{v['frame']}>{rel}"

    # The interface: input arrays in a fixed order, then one output struct.
    inputs = []
    for arr in JOINT_ARRAYS:
        if any(v["role"] == "input" and JOINT_QUANTITY.get(v["quantity"]) == arr for v in variables.values()):
            inputs.append({"name": identifier(arr), "size": nq if arr == "q" else nv,
                           "doc": comment(units(next(k for k, a in JOINT_QUANTITY.items() if a == arr))),
                           # the demo's qw of a free flyer is 1: a zero quaternion is no orientation;
                           # a continuous joint's (cos, sin) is (1, 0), the angle 0
                           "demo_set": [(j["idx_q"] + j["nq"] - 1, c_code("1.0")) for j in ir["joints"]
                                        if arr == "q" and j["kind"] in MULTI_KIND]
                           + [x for j in ir["joints"] if arr == "q" and j.get("coords") == "cos_sin"
                              for x in ((j["idx_q"], c_code("1.0")), (j["idx_q"] + 1, c_code("0.0")))]})
    for n, v in sorted(variables.items()):
        if v["role"] == "input" and "index" not in v and "array" not in v:
            inputs.append({"name": identifier(n), "size": v["size"],
                           "doc": comment(iface_units(v["quantity"]) + frame_doc(v)),
                           "demo_set": [], **({"frame": v["frame"], "frame_name": v["frame_name"]}
                                              if "frame" in v else {})})
    # Runtime parameters (policy parameters=runtime): one input array params[], members at fixed offsets.
    params, psize = [], 0
    for n, v in sorted(variables.items()):
        if v["role"] == "parameter":
            params.append({"name": identifier(n), "term": v["term"], "term_doc": comment(v["term"]),
                           "size": v["size"], "offset": psize, "quantity": c_code(v["quantity"]),
                           "init": c_code(", ".join(_fmt(x) for x in v["init"])),
                           "doc": comment(PARAMETER_DOC.get(v["quantity"], v["quantity"]))})
            psize += v["size"]
    param_offset = {p["name"]: p["offset"] for p in params}
    if params:
        inputs.append({"name": identifier("params"), "size": psize,
                       "doc": comment("model parameters (policy parameters=runtime; layout below, "
                                      f"defaults from {fn}_default_params)"), "demo_set": []})
    outputs, offset = [], 0
    out_joint = {}
    for arr in JOINT_ARRAYS:
        names = sorted((v["index"], n) for n, v in variables.items()
                       if v["role"] == "output" and JOINT_QUANTITY.get(v["quantity"]) == arr)
        if names:
            k = 0           # the joints' slices back to back (a free flyer's is 6 long)
            for _i, n in names:
                size = variables[n]["size"]
                out_joint[n] = f"out->{arr}[{k}]" if size == 1 else f"(out->{arr} + {k})"
                k += size
            outputs.append({"name": identifier(arr), "size": k, "offset": offset, "shape": [k],
                            "joints": [variables[n]["joint"] for _i, n in names],
                            "joints_text": _wrapped([variables[n]["joint"] for _i, n in names]),
                            "quantity": variables[names[0][1]]["quantity"],
                            "doc": comment(units(variables[names[0][1]]["quantity"]))})
            offset += k
    refs = {c["variant"]["reference"] for c in ir["closures"].values() if c["operator"] in REFERENCED}
    for n, v in sorted(variables.items()):
        if v["role"] == "output" and n not in out_joint:
            doc = iface_units(v["quantity"])
            ref = REFERENCE_OF.get(v["quantity"])
            if v["quantity"] in REFERENCED_QUANTITIES:
                ref = next(iter(refs)) if refs else ir.get("reference")
                doc += f"; {REFERENCE_DOC[ref] if refs else 'no joint supports this frame: zero'}"
            doc += frame_doc(v, ref)
            if v.get("aliases"):            # the same frame asked for by other names too (interface.json has them)
                doc += f"; also named {', '.join(v['aliases'])}"
            outputs.append({"name": identifier(n), "size": v["size"], "offset": offset, "quantity": v["quantity"],
                            "shape": v.get("shape", [v["size"]]), **({"layout": v["layout"]} if "layout" in v else {}),
                            **({"of": re.sub(r"\\(.)", r"\1", m.group(1))} if (m := _OF.fullmatch(v["term"])) else {}),
                            "joints": [], "doc": comment(doc), "aliases": v.get("aliases", []),
                            **({"frame": v["frame"], "frame_name": v["frame_name"], "reference": ref}
                               if "frame" in v else {})})
            offset += v["size"]

    # A robot without movable joints has nothing to compute: C99 has no empty struct, so the output
    # struct gets one placeholder double (always 0; not in interface.json) that a step writes.
    placeholder = not outputs
    if placeholder:
        outputs.append({"name": identifier("none"), "size": 1, "offset": 0, "quantity": "none", "joints": [],
                        "placeholder": True,
                        "doc": comment("placeholder, always 0: the robot has no movable joints, so no outputs")})
        offset = 1

    def lv(name):
        if isinstance(name, dict):          # element of an array variable
            if "offset" in name:            # a joint-space place of the whole-body rules (ir._element)
                return f"{lv(name['var'])}[{name['offset']}]"
            return f"{lv(name['var'])}[{name['index']}]"
        v = variables[name]
        if "array" in v:                    # a joint array as a whole (impulse.lp's qd)
            return v["array"]
        if name in out_joint:
            return out_joint[name]
        if "index" in v and v["role"] == "input":
            at = v.get("at", v["index"])
            arr = JOINT_QUANTITY[v["quantity"]]
            return f"{arr}[{at}]" if v["size"] == 1 else f"({arr} + {at})"
        if v["role"] == "output":
            return f"out->{name}"
        if v["role"] == "input":
            return name
        if v["role"] == "constant" and v["size"] == 1 and ("index" in v or v["quantity"] in MIMIC_CONSTANTS):
            # a joint's scalar (qdd = 0 of nle), a mimic joint's multiplier and offset (rules/mimic.lp)
            return f"({_fmt(v['init'][0])})"
        if v["role"] == "constant":
            return f"K_{name}"
        if v["role"] == "parameter":
            return f"(params + {param_offset[name]})"
        array = v["quantity"] in ARRAY_QUANTITIES      # indexed by the steps even when one long
        if v["role"] == "cache":             # a split solver's cache member (stages.lp)
            return f"cache->{name}[0]" if v["size"] == 1 and not array else f"cache->{name}"
        if "list" in v:                      # a driver force: a slice of its segment's list
            return f"({v['list']} + {v['offset']})"
        return f"{name}[0]" if v["size"] == 1 and not array else name

    constants = [{"name": identifier(f"K_{n}"), "size": v["size"],
                  "init": c_code(", ".join(_fmt(x) for x in v["init"])),
                  "quantity": c_code(v["quantity"])}     # kinlog's own word (the rules'), in a comment
                 for n, v in sorted(variables.items()) if v["role"] == "constant"]
    locals_ = [{"name": identifier(n), "size": v["size"]} for n, v in sorted(variables.items())
               if v["role"] == "local" and "list" not in v]

    # the angles whose cos and sin are computed before the steps (rules/calls.lp trig/1)
    steps, trig = [], {t["q_index"] for t in ir.get("trig", ())}
    for cname in ir["schedule"]:
        c = ir["closures"][cname]
        a = {role: lv(var) for role, var in c["args"].items()}
        var = c["variant"]
        # the macro that prints it: its proven template (rules/templates.lp; with calls, their statement block)
        step = {"name": cname, "operator": c["operator"], "a": a, "macro": c.get("template"),
                "module": "ext" if c["operator"] in EXTENSION_OPERATORS else "op"}
        if "kind" in var:                   # a joint's step: its kind, the axis in its macro's name, its sign
            step["kind"] = var["kind"]
            step["sfx"] = AXIS_SUFFIX[var["axis"]["axis"]] if "axis" in var else ""
            step["neg"] = NEG[c["sign"]]
            # a general axis's kernel takes it as a constant (rules/templates.lp template_axis); with calls,
            # a call passes it (call_axis)
            step["axis_arg"] = lv(c["axis"]) + ", " if "axis" in c else ""
        if "m" in var:
            step["m"], step["mm"] = var["m"], var["m"] * var["m"]
        if "n" in var:
            step["n"] = var["n"]
        if "stride" in var:                 # a Jacobian column: its elements are `stride` apart
            step["stride"] = var["stride"]
        if c["operator"] == "column_scale_add":      # a mimic follower's column (rules/mimic.lp)
            step["rows"] = var["rows"]
        if c["operator"] in BLOCK_OPERATORS:      # rules/grasp_blocks.lp: a grasp's rows together
            step.update({k: var[k] for k in ("x", "x1", "x2", "n1", "n2") if k in var})
        if c["operator"] in KKT_OPERATORS:        # rules/policy_closed_chain.lp
            step.update({k: var[k] for k in ("x", "sign", "columns") if k in var})
        if step["macro"] == "tree_statements":     # rules/impulse_tree.lp: impulse.lp's steps unrolled
            stmts = tree_solve.statements(c["stmts"], step["a"])
            # what they read: the tree is in their indices, not in an array
            step["macro"], step["stmts"] = "tree_statements", stmts
            step["uses"] = sorted({x for st in stmts for x in IDENTIFIER.findall(st)})
        if "calls" in c:                    # rules/calls.lp: the kernels, their arguments and results
            step = _call_step(step, c, lv, variables)
        steps.append(code_tree(step))       # every part of a step is C made from IR identifiers and numbers
    if placeholder:
        steps.append(code_tree({"name": "no_outputs", "operator": "no_outputs", "macro": "no_outputs", "module": "op",
                                "a": {"out": "out->none[0]"}}))

    used = {x.split("[")[0] for s in steps
            for x in (s["names"] if "calls" in s else s["uses"] if "uses" in s else s["a"].values())} \
        | {s.get("axis_arg", "")[:-2] for s in steps}
    constants = [k for k in constants if k["name"] in used]

    derivatives = any(v["role"] == "output" and v["quantity"] in MATRIX_QUANTITIES for v in variables.values())
    free_doc = (FREE_DOC + (FREE_DERIVATIVE_DOC if derivatives else [])) if free else []
    return {
        "params": {"size": psize, "members": params} if params else None,
        "driver_doc": _driver_doc(ir),
        "ir": ir, "fn": identifier(fn), "guard": identifier(fn.upper() + "_H"), "nj": nj, "inputs": inputs,
        "outputs": outputs, "convention": comment(CONVENTION_LINE),
        # what the files say they were made from: the names (identifiers), the solver (the rules' word)
        "about": {k: identifier(ir[k]) for k in ("robot", "query", "solver")},
        "nq": nq, "nv": nv, "joint_doc": _joint_doc(ir["joints"], free or spherical or continuous),
        "free_doc": comment_lines(free_doc + (SPHERICAL_DOC if spherical else [])
                                  + (CONTINUOUS_DOC if continuous else []) + (MIMIC_DOC if mimic else [])),
        "out_size": offset, "constants": constants, "locals": locals_, "steps": steps,
        # cos/sin of q[0 .. n-1] into cq_/sq_ before the steps, two angles per call (SSE2 pairs);
        # explicit calls: gcc compiles a loop over the pairs much worse inside a large solver
        "trig_n": max(trig) + 1 if trig else 0,
        "trig_calls": code_tree(_sincos_calls(trig)),
        "trig_q": sorted(trig),
        "joints": ir["joints"],
        # The demo prints the last few outputs (e.g. the end effector for FPK), by name in a printf format.
        "demo_outputs": [dict(o, label=string(o["name"], printf=True)) for o in outputs[-3:]],
        # the demo's loop counters: i also runs over each output's values
        "demo_vars": c_code("int k, i;"),
    }


PARAMETER_DOC = {
    "rigid_body_inertia": "segment inertia about the segment frame's origin, in its axes: I (3x3 row-major, "
                          "kg m^2), then the first moment of mass m c (kg m), then the mass m (kg)",
    "acceleration": "base acceleration (the negated gravity) [linear (m/s^2); angular (rad/s^2)] in root axes",
}


def _driver_doc(ir):
    """Header lines naming the driver of every beta[k], nu[k] and fext_* entry (IRI, frame, direction)."""
    d = ir.get("drivers") or {}
    lines = []
    what = {"beta": "desired acceleration of constraint", "nu": "force magnitude of constraint"}

    def frame(row):
        name = f"{row['frame_name']} " if row.get("frame_name") is not None else ""
        return f"frame {name}<{row['acts_on']}>"
    for arr in ("beta", "nu"):
        for row in d.get(arr, []):
            extra = ""
            if row.get("acts_on"):
                extra += f" on {frame(row)}"
            if row.get("direction"):
                extra += (" row [" + ", ".join(f"{x:g}" for x in row["direction"]) + "] ([linear; angular], that "
                          f"frame's axes) of its {row['acceleration']} acceleration")
            lines.append(f"{arr}[{row['index']}]: {what[arr]} <{row['driver']}>{extra}")
    for row in d.get("fext", []):
        lines.append(f"{row['input']}: external wrench <{row['driver']}> on {frame(row)} "
                     "([force; torque] on the robot, in that frame's axes, about its origin)")
    if ir["solver"] == "hd" and not d.get("nu"):
        lines.append("No constraints: the articulated-body algorithm with these external wrenches.")
    if d.get("beta"):
        lines += ["A constraint is one row d of Pinocchio's contact (RigidConstraintModel with zero Baumgarte",
                  "gains and desired acceleration beta): d . a = beta for the frame's true acceleration a in its",
                  "axes, gravity included (spatial: Pinocchio's CONTACT_6D; classical, the acceleration of the",
                  "frame's origin: CONTACT_3D); nu holds the constraint forces on the robot, d^T nu stacked",
                  "([force; torque] in the frame's axes: Pinocchio's lambda_c)."]
    return comment_lines(lines)


def unused_inputs(names, used, trig):
    """The parameters a function's statements never name, cast to void (-Wunused-parameter); q is read
    by the up-front cos/sin when the function has angles (trig)."""
    return [n for n in names if n not in used and not (n == "q" and trig)]


def split(ctx, code):
    """A split schedule (rules/stages.lp): the closures the rules put in stage `update` become
    <fn>_update(q, cache), the rest <fn>(cache, inputs, out); the cache is the struct of the variables
    the first writes and the second reads. Without a split ctx["split"] is None. code(step): the C text
    of the step's statements, from which each function's locals and unused inputs are read (as tabulate
    does)."""
    ir = ctx["ir"]
    stage = {n: c.get("stage") for n, c in ir["closures"].items()}
    if not any(stage.values()):
        ctx["split"] = None
        # an input the outputs do not read (q of a frame no joint moves): the signature keeps it
        used = set(IDENTIFIER.findall("".join(map(code, ctx["steps"]))))
        ctx["unused"] = [identifier(u) for u in unused_inputs([i["name"] for i in ctx["inputs"]], used, ctx["trig_n"])]
        return ctx
    variables = ir["variables"]
    update = [s for s in ctx["steps"] if stage[s["name"]] == "update"]
    solve = [s for s in ctx["steps"] if stage[s["name"]] != "update"]

    def part(steps, inputs):
        used = set(IDENTIFIER.findall("".join(map(code, steps))))
        trig = {i for s in steps for i in s.get("angles", ())}
        return {"steps": steps, "locals": [v for v in ctx["locals"] if v["name"] in used],
                "trig_n": max(trig) + 1 if trig else 0, "trig_calls": code_tree(_sincos_calls(trig)),
                "unused": [identifier(u) for u in unused_inputs([i["name"] for i in inputs], used, trig)]}

    q_in = [i for i in ctx["inputs"] if i["name"] in ("q", "params")]   # params: policy parameters=runtime
    cache = [{"name": identifier(n), "size": v["size"], "doc": comment(UNITS.get(v["quantity"], v["quantity"])),
              "term": comment(v["term"])}
             for n, v in sorted(variables.items()) if v["role"] == "cache"]
    off = 0
    for c in cache:
        c["offset"], off = off, off + c["size"]
    policies = ir.get("policies", {})
    ctx["split"] = {"update_fn": part(update, q_in), "update_inputs": q_in, "solve_fn": part(solve, ctx["inputs"]),
                    "cache": cache, "cache_size": off, "policies": policies,
                    "policies_doc": comment("".join(f" {k}={v}" for k, v in sorted(policies.items())))}
    return ctx


IDENTIFIER = re.compile(r"[A-Za-z_]\w*")


def interface(ctx):
    """What the Python wrapper needs to call the library: argument order and output layout (and, for a
    split solver, the update function's inputs and the cache's size in doubles)."""
    out = _interface(ctx)
    if ctx.get("params"):
        out["params"] = {"function": ctx["fn"] + "_default_params", "size": ctx["params"]["size"],
                         "members": [{k: p[k] for k in ("name", "term", "offset", "size", "quantity")}
                                     for p in ctx["params"]["members"]]}
    if ctx.get("split"):
        out["update"] = {"function": ctx["fn"] + "_update_ffi",
                         "inputs": [{"name": i["name"], "size": i["size"]} for i in ctx["split"]["update_inputs"]],
                         "cache_size": ctx["split"]["cache_size"]}
    return out


def _interface(ctx):
    # the joints of the joint arrays; mimic followers (no slice of their own) separately
    own = [j for j in ctx["joints"] if "mimics" not in j]
    mimic = {j["name"]: {"leader": j["mimics"], "multiplier": j["multiplier"], "offset": j["offset"]}
             for j in ctx["joints"] if "mimics" in j}
    return {"function": ctx["fn"], "joints": [j["name"] for j in own], "nq": ctx["nq"], "nv": ctx["nv"],
            "joint_iris": [j["iri"] for j in own],
            # each joint's slices of q and of qd, qdd, tau (a continuous joint: q holds cos, sin)
            "layout": [{"joint": j["name"], "kind": "continuous" if j.get("coords") == "cos_sin" else j["kind"],
                        "idx_q": j["idx_q"], "nq": j["nq"], "idx_v": j["idx_v"], "nv": j["nv"]} for j in own],
            **({"mimic_joints": mimic} if mimic else {}),
            # the C identifier of each joint (the header's), by the model's own name
            "c_names": {j["name"]: j.get("c_name", j["name"]) for j in ctx["joints"]},
            "inputs": [{k: i[k] for k in ("name", "size", "doc", "frame", "frame_name") if k in i} for i in ctx["inputs"]],
            # shape: the array the doubles form (rules/shape.lp; [] a scalar); layout "transform": a pose's
            # R (row-major) and p given as the 4 x 4 homogeneous matrix; a frame's output under each of its
            # names (alias_of: the C member's)
            "outputs": [dict({k: o[k] for k in ("size", "offset", "quantity", "joints", "shape", "layout", "of", "doc",
                                                "frame", "frame_name", "reference") if k in o},
                             name=name, **({"alias_of": o["name"]} if name != o["name"] else {}))
                        for o in ctx["outputs"] if not o.get("placeholder")
                        for name in [o["name"]] + o.get("aliases", [])],
            "conventions": CONVENTIONS,
            # each joint's limits as the model gives them
            "limits": {j["name"]: j["limits"] for j in ctx["joints"] if "limits" in j},
            "out_size": ctx["out_size"],
            # accepted model problems (e.g. non-physical inertias), for a reviewer to see
            "warnings": list(ctx["ir"].get("warnings", []))}
