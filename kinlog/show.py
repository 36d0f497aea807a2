"""`kinlog show`: draw a synthesis -- the kinematic chain and the schedule -- with Graphviz.

Everything drawn comes from the derived relations and the IR of one `kinlog.pipeline.synthesize(...)`:

  chain     every frame is a node labelled with its short name and depth (depth/2; the root frame has a
            double outline, a frame the traversal did not reach is red);
            frames are grouped into one cluster per rigid body (in_body/2); every edge (edge/3) is drawn
            once, labelled by its element (the pose or joint short name) and styled by edge_class/2:
            tree solid, back dashed red, cross dotted blue. Tree edges point along tree_edge/4 (root to
            leaves); other edges along the element's own direction (wrt frame -> of frame).
  schedule  the IR's closures in schedule order, one cluster per sweep (outward, inward, final); an arrow
            from the closure that writes a variable to every closure that reads it, labelled with the
            variable; the solver's inputs and outputs as separate nodes.

The .dot text is deterministic: nodes, edges and clusters are sorted, nothing depends on dict or set
iteration order or on the clock. PNG/SVG are rendered by running Graphviz `dot` (KINLOG_DOT overrides).
"""
import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

from kinlog.base.errors import KinlogError

FORMATS = {".png": "png", ".svg": "svg", ".pdf": "pdf", ".dot": None, ".gv": None}
PARTS = ("chain", "schedule")
EDGE_STYLE = {
    "tree": 'style=solid, color="black"',
    "back": 'style=dashed, color="red", fontcolor="red"',
    "cross": 'style=dotted, color="blue", fontcolor="blue"',
}
SWEEP_COLOR = {"outward": "#e8f0fe", "inward": "#fdeee8", "final": "#eaf6ea"}


def _q(s):
    """A Graphviz double-quoted ID or label."""
    return '"' + str(s).replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def short_names(iris):
    """Each IRI's last path/fragment segment, with as many segments as it takes to be unique."""
    iris = sorted(set(iris))
    split = {i: [p for p in re.split(r"[/#]", i.rstrip("/#")) if p] or [i] for i in iris}
    names, todo, k = {}, list(iris), 1
    while todo:
        by = {}
        for i in todo:
            by.setdefault("/".join(split[i][-k:]), []).append(i)
        todo = []
        for name, group in by.items():
            if len(group) == 1 or k >= max(len(split[i]) for i in group):
                for i in group:
                    names[i] = name if len(group) == 1 else i
            else:
                todo += group
        k += 1
    return names


def _rows(model, pred):
    return sorted(model.get(pred), key=repr)


def chain_lines(syn, indent="  "):
    """The chain as DOT statements (a list of lines) -- usable inside a digraph or a cluster."""
    m = syn.model
    depth = {f: d for f, d in _rows(m, "depth")}
    frames = set(depth) | {f for (f,) in _rows(m, "frame")}
    body_of = {}
    for f, b in _rows(m, "in_body"):
        body_of.setdefault(f, b)       # a frame in two bodies is a model error; draw it in the first
    klass = {e: str(c) for e, c in _rows(m, "edge_class")}
    joints = {j for (j,) in _rows(m, "joint")} | {j for j, _ in _rows(m, "joint_of")}
    # one direction per element: the spanning tree's, else the element's own (wrt -> of)
    direction = {}
    for e, a, b, _d in _rows(m, "tree_edge"):
        direction.setdefault(e, (a, b))
    for a, b, e, d in _rows(m, "step"):
        if str(d) == "fwd":
            direction.setdefault(e, (a, b))
    for e, a, b in _rows(m, "edge"):
        direction.setdefault(e, (a, b))
    names = short_names(frames | set(body_of.values()) | set(direction))
    roots = {r for (r,) in _rows(m, "root")}

    out = []

    def node(f, pad):
        d = depth.get(f)
        label = f"{names[f]}\ndepth {d}" if d is not None else f"{names[f]}\nunreached"
        attrs = [f"label={_q(label)}", f"tooltip={_q(f)}"]
        if f in roots:
            attrs.append("peripheries=2")
        if d is None:
            attrs.append('color="red", fontcolor="red"')
        out.append(f"{pad}{_q(f)} [{', '.join(attrs)}];")

    by_body = {}
    for f in sorted(frames):
        by_body.setdefault(body_of.get(f), []).append(f)
    for i, b in enumerate(sorted(x for x in by_body if x is not None)):
        out.append(f"{indent}subgraph {_q('cluster_body_' + names[b])} {{")
        out.append(f"{indent}  label={_q(names[b])}; tooltip={_q(b)}; style=rounded; color=\"gray50\";")
        for f in by_body[b]:
            node(f, indent + "  ")
        out.append(f"{indent}}}")
    for f in by_body.get(None, []):
        node(f, indent)
    for e in sorted(direction):
        a, b = direction[e]
        c = klass.get(e, "unreached")
        attrs = [f"label={_q(names[e])}", f"tooltip={_q(e)}", f"class={_q(c)}",
                 EDGE_STYLE.get(c, 'style=dotted, color="gray"')]
        if e in joints:
            attrs.append("penwidth=2")
        if c != "tree":
            attrs.append("constraint=false")
        out.append(f"{indent}{_q(a)} -> {_q(b)} [{', '.join(attrs)}];")
    # legend: what the three edge classes (and joints vs poses) look like
    out.append(f"{indent}subgraph cluster_legend {{")
    out.append(f"{indent}  label=\"edge classes\"; style=dashed; color=\"gray70\"; fontsize=10;")
    out.append(f"{indent}  node [shape=point, width=0.05];")
    for c in ("tree", "back", "cross"):
        out.append(f"{indent}  legend_{c}_a -> legend_{c}_b [label={_q(c)}, class={_q(c)}, {EDGE_STYLE[c]}];")
    out.append(f"{indent}  legend_joint_a -> legend_joint_b [label=\"joint (bold) / pose\", penwidth=2];")
    out.append(f"{indent}}}")
    return out


def schedule_lines(syn, indent="  "):
    """The schedule as DOT statements: closures per sweep, data dependencies, inputs and outputs."""
    ir = syn.ir
    if ir is None:
        return []
    sweep_name = {r: str(s) for s, r in _rows(syn.model, "sweep_rank")}
    closures, variables = ir["closures"], ir["variables"]
    pos = {c: i for i, c in enumerate(ir["schedule"])}
    writers = {}
    for c in ir["schedule"]:
        for v in closures[c]["writes"]:
            writers.setdefault(v, []).append(c)
    out = [f"{indent}node [shape=box, style=\"rounded,filled\", fillcolor=white];"]
    by_sweep = {}
    for c in ir["schedule"]:
        by_sweep.setdefault(closures[c]["order"][0], []).append(c)
    for s in sorted(by_sweep):
        name = sweep_name.get(s, f"sweep {s}")
        out.append(f"{indent}subgraph {_q('cluster_sweep_' + name)} {{")
        out.append(f"{indent}  label={_q(f'{name} sweep')}; style=filled; color={_q(SWEEP_COLOR.get(name, '#eeeeee'))};")
        for c in by_sweep[s]:
            cl = closures[c]
            label = f"{pos[c]}: {cl['operator']}\n{c}"
            out.append(f"{indent}  {_q('c:' + c)} [label={_q(label)}, tooltip={_q(cl['term'])}];")
        # keep the schedule order top to bottom within a sweep
        for a, b in zip(by_sweep[s], by_sweep[s][1:]):
            out.append(f"{indent}  {_q('c:' + a)} -> {_q('c:' + b)} [style=invis, weight=10];")
        out.append(f"{indent}}}")
    # inputs and outputs
    io = sorted(v for v, x in variables.items() if x["role"] in ("input", "output"))
    for v in io:
        shape = "invhouse" if variables[v]["role"] == "input" else "house"
        out.append(f"{indent}{_q('v:' + v)} [label={_q(v)}, shape={shape}, style=filled, fillcolor=\"#fff7d6\"];")
    # data dependencies: writer -> reader labelled by the variable; input -> reader; writer -> output
    edges = set()
    for c in ir["schedule"]:
        for v in closures[c]["reads"]:
            role = variables.get(v, {}).get("role")
            if role == "input":
                edges.add((f"v:{v}", f"c:{c}", ""))
            for w in writers.get(v, []):
                if w != c and pos[w] < pos[c]:
                    edges.add((f"c:{w}", f"c:{c}", v))
        for v in closures[c]["writes"]:
            if variables.get(v, {}).get("role") == "output":
                edges.add((f"c:{c}", f"v:{v}", ""))
    for a, b, v in sorted(edges):
        attrs = [f"label={_q(v)}", "fontsize=9"] if v else []
        attrs.append('color="gray30"')
        out.append(f"{indent}{_q(a)} -> {_q(b)} [{', '.join(attrs)}];")
    return out


def to_dot(syn, parts=PARTS):
    """The whole picture as DOT text: the chain and the schedule as two top-level clusters."""
    title = syn.ir["function"] if syn.ir else "model"
    lines = ["digraph kinlog {",
             f"  label={_q(title)}; labelloc=t; fontname=\"Helvetica\"; rankdir=TB; compound=true;",
             "  node [fontname=\"Helvetica\", fontsize=11, shape=ellipse];",
             "  edge [fontname=\"Helvetica\", fontsize=9];"]
    if "chain" in parts:
        lines += ["  subgraph cluster_chain {", "    label=\"kinematic chain (frames by depth)\"; color=\"gray40\";"]
        lines += chain_lines(syn, "    ")
        lines += ["  }"]
    if "schedule" in parts and syn.ir is not None:
        lines += ["  subgraph cluster_schedule {",
                  f"    label={_q('schedule: ' + str(len(syn.ir['schedule'])) + ' closures')}; color=\"gray40\";"]
        lines += schedule_lines(syn, "    ")
        lines += ["  }"]
    lines.append("}")
    return "\n".join(lines) + "\n"


def dot_program():
    exe = os.environ.get("KINLOG_DOT", "dot")
    path = shutil.which(exe)
    if path is None:
        raise KinlogError(f"graphviz '{exe}' not found on PATH: install graphviz (apt-get install graphviz), "
                          "or write --out FILE.dot and render it elsewhere")
    return path


def output_format(out):
    suffix = Path(out).suffix.lower()
    if suffix not in FORMATS:
        raise KinlogError(f"{out}: cannot tell the picture format; --out must end in "
                          f"{', '.join(sorted(FORMATS))}")
    return FORMATS[suffix]


def write(dot_text, out, dpi=None):
    """Write DOT text as out (.dot/.gv as is; .png/.svg/.pdf through `dot`), atomically."""
    out = Path(out)
    fmt = output_format(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", dir=out.parent)
    os.close(fd)
    try:
        if fmt is None:
            Path(tmp).write_text(dot_text)
        else:
            r = subprocess.run([dot_program(), f"-T{fmt}", *([f"-Gdpi={dpi}"] if dpi else []), "-o", tmp], input=dot_text, text=True,
                               capture_output=True)
            if r.returncode != 0:
                raise KinlogError(f"dot -T{fmt} failed: {r.stderr.strip() or r.returncode}")
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)       # mkstemp's 0600 would make the picture private
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return out


def model_error(syn):
    """The first model error the rules derived (as the synthesis would raise it), or None."""
    if syn.ir is not None:
        return None
    from kinlog.codegen.ir import build_ir
    try:
        build_ir(syn.model, syn.facts, "x", "x")
    except KinlogError as e:
        return e
    return None


def show(models, query_file, out, parts=PARTS, robot=None, query=None, context_map=None,
         validate_models=True, progress=None, dpi=None, policies=None, origins=None):
    """Synthesize in memory and draw it as `out`; returns (out path, Synthesis, model error or None).
    policies and origins as pipeline.synthesize takes them.

    A model the rules find errors in is still drawn (the chain; frames the traversal did not reach in
    red), and its error returned, so the picture can show what is wrong."""
    from kinlog import pipeline
    if output_format(out) is not None:
        dot_program()                      # fail before the synthesis when dot is missing
    progress = progress or (lambda what: None)
    progress("synthesizing")
    syn = pipeline.synthesize(models, query_file, robot=robot, query=query, context_map=context_map,
                              validate_models=validate_models, check_errors=False, policies=policies,
                              origins=origins)
    progress(f"drawing {out}")
    return write(to_dot(syn, parts), out, dpi=dpi), syn, model_error(syn)
