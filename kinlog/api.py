"""Python API: synthesize a solver for a robot and call it with numpy arrays.

    solver = kinlog.synthesize("panda.urdf", query="rnea")
    solver                                 # <Solver panda_rnea: RNEA of robot panda, nq=9 nv=9, ...>
    help(solver)                           # its inputs (shapes, units) and outputs (shapes, frames)
    out = solver(q=q, qd=qd, qdd=qdd)      # {"tau": array of shape (9,)}: named numpy arrays
    out = solver(q=Q, qd=QD, qdd=QDD, threads=2)   # (N, 9) arrays: a batch, outputs (N, ...)
    solver.joints, solver.idx_q, solver.idx_v, solver.limits   # the model's joints, by their names
    solver.interface["layout"]             # each joint's slices of q and qd (continuous: q holds cos, sin)
    solver.mimic_joints                    # mimic=True: {follower: {leader, multiplier, offset}}
    q, qd, qdd, tau = solver.from_mujoco(d.qpos, d.qvel, d.qacc)   # an MJCF model: MuJoCo's layout

Outputs come in their natural shape (interface.json "shape", from rules/shape.lp): M(q) (nv, nv), a
frame Jacobian (6, nv), the centre of mass's Jacobian (3, nv), the regressor (nv, 10 nv), a pose as its
4 x 4 homogeneous matrix, the mass as a float; a batch puts N in front. The C library keeps every output
flat and row-major (its header says so); the arrays here are those doubles, reshaped.

Solvers are cached by a hash of the model files, the query, and kinlog's own code and data, in the
user's cache (KINLOG_CACHE overrides it), so a second synthesis of the same thing only loads the
library. Any number of processes may share the cache: entries appear whole, by rename, and an entry
another process finished first is used as it is.
"""
import ctypes
import hashlib
import inspect
import json
import math
import operator
import os
import sys
import warnings
from pathlib import Path
from typing import Any, Iterable, Mapping, NamedTuple, Optional, Sequence, Union

from kinlog import catalog, messages, native, pipeline
from kinlog.base import seal
from kinlog.base.errors import CallError, KinlogError, KinlogWarning, QueryError, ShapeError
from kinlog.base.paths import cache_dir, toolchain_files
from kinlog.codegen.build import toolchain_id
from kinlog.translator.limits import read_input

import numpy as np
from numpy.typing import ArrayLike

PathLike = Union[str, os.PathLike]
Output = Union[np.ndarray, float]

# interface.json output layouts, as call.c numbers them
_LAYOUTS = {"row-major": 0, "transform": 1}


class JointLimits(NamedTuple):
    """A joint's limits as its model states them (URDF <limit>, MJCF range), None where it states none.
    In the joint's units: rad, rad/s and N m for a revolute joint, m, m/s and N for a prismatic one."""
    lower: Optional[float]
    upper: Optional[float]
    velocity: Optional[float]
    effort: Optional[float]


class Solver:
    """A compiled solver: call it with its inputs (numpy arrays, by name), get its outputs by name.

    kinlog.synthesize returns one; Solver(directory) loads the directory `kinlog synth --out` wrote.
    Every solver has a class of its own whose documentation is its call's: `help(solver)` lists its
    inputs with their shapes and units and its outputs with their shapes and frames.

    Attributes: name (the C function), robot, query, nq, nv; inputs (input names, in call order);
    outputs ({name: description}); joints (the model's joint names, in the order of every joint array),
    joint_iris; idx_q, idx_v ({joint: first index into q, into qd/qdd/tau}); limits ({joint:
    JointLimits}); mimic_joints; warnings (the model problems kinlog accepted); directory.
    """

    def __init__(self, directory: PathLike, files: Optional[seal.Entry] = None) -> None:
        self.directory: Path = Path(directory)
        # files: a sealed cache entry's (base/seal.py Entry), else the directory's files as they are
        interface, ir, self._lib = _load(files or seal.Entry(self.directory))
        self.interface: dict[str, Any] = interface
        self.ir: dict[str, Any] = ir
        fn = self.interface["function"]
        self.name: str = fn
        self.robot: str = self.ir.get("robot", "")
        self.query: str = self.ir.get("query", "")
        self.solver: str = pipeline.SOLVER_NAMES.get(self.ir.get("solver", ""), self.ir.get("solver", ""))
        self.nq: int = int(self.interface["nq"])
        self.nv: int = int(self.interface["nv"])
        self._ffi = getattr(self._lib, f"{fn}_ffi")
        self._ffi.restype = None
        self._ffi.argtypes = [ctypes.c_size_t, ctypes.POINTER(ctypes.c_void_p), ctypes.c_void_p]
        self.joints: list[str] = list(self.interface["joints"])
        self.joint_iris: list[str] = list(self.interface["joint_iris"])
        # URDF mimic joints (mimic=True): {follower: {leader, multiplier, offset}}; not in self.joints
        self.mimic_joints: dict[str, dict[str, Any]] = dict(self.interface.get("mimic_joints", {}))
        # C identifiers of the joints (the header's), beside the model's own names in self.joints
        self.c_names: dict[str, str] = dict(self.interface.get("c_names", {}))
        layout = self.interface.get("layout", [])       # each joint's slices of q and of qd, qdd, tau
        self.idx_q: dict[str, int] = {x["joint"]: x["idx_q"] for x in layout}
        self.idx_v: dict[str, int] = {x["joint"]: x["idx_v"] for x in layout}
        given = self.interface.get("limits", {})
        self.limits: dict[str, JointLimits] = {
            j: JointLimits(*(given.get(j, {}).get(k) for k in JointLimits._fields)) for j in self.joints}
        self.warnings: list[str] = list(self.interface.get("warnings", []))
        self.inputs: list[str] = [i["name"] for i in self.interface["inputs"]]
        self.outputs: dict[str, dict[str, Any]] = {o["name"]: o for o in self.interface["outputs"]}
        self._sizes = [(i["name"], i["size"]) for i in self.interface["inputs"]]
        self._out = [(o["name"], o["offset"], o["size"], tuple(o.get("shape", (o["size"],))),
                      _LAYOUTS[o.get("layout", "row-major")]) for o in self.interface["outputs"]]
        self.parameters: Optional[dict[str, Any]] = self.interface.get("params")     # policy parameters=runtime
        self.update_inputs: list[str] = []
        self._cache = None
        if type(self) is Solver:        # a class of its own, documenting this solver's call (help(solver))
            self.__class__ = _documented(self)
        self.__signature__ = _call_signature(self.inputs)
        if "update" in self.interface:      # a split solver (policies, rules/stages.lp): update, then solve
            up = self.interface["update"]
            self._update = getattr(self._lib, up["function"])
            self._update.restype = None
            self._update.argtypes = [ctypes.POINTER(ctypes.c_void_p), ctypes.c_void_p]
            self._update_sizes = [(i["name"], i["size"]) for i in up["inputs"]]
            self.update_inputs = [i["name"] for i in up["inputs"]]
            self._cache = np.full(max(up["cache_size"], 1), np.nan)
            self._updated = False
            self._call = self._ctypes_call
            return
        address = ctypes.cast(self._ffi, ctypes.c_void_p).value
        self._call = native.caller(address, fn, self._sizes, self._out, self.interface["out_size"]) \
            or self._ctypes_call

    def __repr__(self) -> str:
        ins = " ".join(f"{n}({s})" for n, s in self._sizes)
        outs = [f"{n}{_shape_text(shape, layout)}" for n, _o, _s, shape, layout in self._out]
        if len(outs) > 6:
            outs = outs[:5] + [f"... ({len(outs)} outputs)"]
        return (f"<Solver {self.name}: {self.solver} of robot {self.robot}, nq={self.nq} nv={self.nv}, "
                f"inputs {ins} -> outputs {' '.join(outs)}>")

    def default_params(self) -> np.ndarray:
        """A runtime-parameter solver's params array filled with the model's values (see its header)."""
        if not self.parameters:
            raise TypeError(f"{self.name} has no runtime parameters (policy parameters=runtime)")
        fn = getattr(self._lib, self.parameters["function"])
        fn.restype, fn.argtypes = None, [ctypes.c_void_p]
        out = np.empty(self.parameters["size"])
        fn(out.ctypes.data)
        return out

    def update(self, *arrays: "ArrayLike", **named: "ArrayLike") -> "Solver":
        """A split solver's configuration-dependent part (e.g. the articulated inertias) at q: kept in
        this solver's cache, which every later call reads until the next update."""
        if self._cache is None:
            raise TypeError(f"{self.name} has no update: it is not split (policies articulated_inertia=cached "
                            "or kinematics=cached split a solver)")
        if len(arrays) > len(self.update_inputs):
            raise TypeError(f"{self.name}.update takes {tuple(self.update_inputs)}")
        given = dict(zip(self.update_inputs, arrays), **named)
        keep = []
        for name, size in self._update_sizes:
            if name not in given:
                raise TypeError(f"{self.name}.update needs {name} ({size} values)")
            a = np.ascontiguousarray(given.pop(name), dtype=np.float64)
            if a.shape != (size,):
                raise ValueError(f"{self.name}.update: {name} has shape {a.shape}, expected ({size},)")
            keep.append(a)
        if given:
            raise TypeError(f"{self.name}.update takes {tuple(self.update_inputs)}, not {tuple(given)}")
        ptrs = (ctypes.c_void_p * max(len(keep), 1))(*[a.ctypes.data for a in keep])
        self._update(ptrs, self._cache.ctypes.data)
        self._updated = True
        return self

    def from_mujoco(self, qpos, qvel=None, qacc=None, qfrc=None):
        """An MJCF model's solver: kinlog's (q, qd, qdd, tau) of MuJoCo's qpos, qvel, qacc and qfrc (one
        state or (N, n) batches; None where not given). Hinge and slide entries are the same numbers; free
        and ball joints convert as kinlog/mujoco_layout.py says."""
        from kinlog.mujoco_layout import Layout
        return Layout(self.ir["joints"], self.name).from_mujoco(qpos, qvel, qacc, qfrc)

    def to_mujoco(self, q, qd=None, qdd=None, tau=None):
        """The reverse of from_mujoco: MuJoCo's (qpos, qvel, qacc, qfrc) of kinlog's q, qd, qdd, tau."""
        from kinlog.mujoco_layout import Layout
        return Layout(self.ir["joints"], self.name).to_mujoco(q, qd, qdd, tau)

    @property
    def cache(self) -> np.ndarray | None:
        """A copy of a split solver's cache (the C struct's doubles, in its header's order)."""
        return None if self._cache is None else self._cache.copy()

    # solver(*inputs, **inputs) is self._call itself, fetched by a C-level getter, so that a call costs no
    # Python frame of its own: inputs by name (or in the order of solver.inputs), 1-D arrays for one
    # state or (N, size) arrays for a batch of N (threads=k splits it); returns {output name: array}.
    # Each solver's class (_documented) gives the property its own documentation.
    __call__ = property(operator.attrgetter("_call"), doc="solver(**inputs, threads=None) -> {output: array}")

    def _ctypes_call(self, *arrays, **named):
        """The same call through ctypes, where the compiled entry point could not be built (or a split
        solver): the arguments checked as kinlog/native/call.c checks them, with the same messages."""
        keep, rows, _threads = _arguments(self.name, self._sizes, arrays, named)   # one C call for any batch
        if self._cache is not None:          # a split solver reads its cache after the inputs
            if not self._updated:
                raise RuntimeError(f"{self.name}: call solver.update({', '.join(self.update_inputs)}=...) first")
            keep.append(self._cache)
        if rows == 0:                        # an empty batch: nothing to compute, and C is not called
            return self._shaped(np.empty((0, self.interface["out_size"])), 0)
        n = max(rows, 1)
        out = np.empty((n, self.interface["out_size"]))
        ptrs = (ctypes.c_void_p * max(len(keep), 1))(*[a.ctypes.data for a in keep])
        self._ffi(n, ptrs, out.ctypes.data)
        return self._shaped(out, rows)


    def _shaped(self, out: np.ndarray, rows: int) -> dict[str, Output]:
        """The outputs of n rows of the output struct in their shapes, as the compiled caller gives them
        (call.c shaped_output): a leading N for a batch (rows >= 0), a float for one state's scalar."""
        n = out.shape[0]
        result: dict[str, Output] = {}
        for name, off, size, shape, layout in self._out:
            block = out[:, off:off + size]
            if layout == _LAYOUTS["transform"]:
                value = np.zeros((n, 4, 4))
                value[:, :3, :3] = block[:, :9].reshape(n, 3, 3)
                value[:, :3, 3] = block[:, 9:12]
                value[:, 3, 3] = 1.0
            else:
                value = block.reshape((n, *shape)).copy()
            result[name] = value if rows >= 0 else float(value[0]) if not shape else value[0]
        return result


def _shape_text(shape, layout=0):
    return "" if not shape else "(" + ",".join(map(str, shape)) + ")"


def _call_signature(inputs):
    """The call's signature, for inspect.signature(solver) and IDEs: the inputs, then threads."""
    p = [inspect.Parameter(n, inspect.Parameter.POSITIONAL_OR_KEYWORD, annotation="ArrayLike") for n in inputs]
    p.append(inspect.Parameter("threads", inspect.Parameter.KEYWORD_ONLY, default=None, annotation="int | None"))
    return inspect.Signature(p, return_annotation="dict[str, numpy.ndarray | float]")


_CLASSES: dict[str, type] = {}


def _documented(solver: Solver) -> type:
    """A subclass of Solver for this solver (one per directory), whose docstring is its call's
    documentation: what help(solver) prints. Its __call__ is Solver's property, so a call still goes
    straight to the compiled caller."""
    key = str(solver.directory.resolve())
    cls = _CLASSES.get(key)
    if cls is None:
        doc = call_doc(solver)
        cls = _CLASSES[key] = type(solver.name, (Solver,), {
            "__doc__": doc, "__module__": __name__, "__qualname__": f"Solver.{solver.name}",
            "__call__": property(operator.attrgetter("_call"), doc=f"solver({', '.join(solver.inputs)}, threads=None) "
                                 "-> {output name: array}: see the class's documentation")})
    return cls


def _wrap(text, indent, width=100):
    import textwrap
    return textwrap.fill(text, width=width, initial_indent=indent, subsequent_indent=indent + "    ",
                         break_on_hyphens=False)


# what a joint's slice of q holds, by its kind, when it is more than the joint's position
_Q_SLICE = {"continuous": " (cos, sin)", "free": " (x, y, z, qx, qy, qz, qw)", "spherical": " (qx, qy, qz, qw)"}


def _slice(x, which):
    """A joint's slice of q (which "q") or of qd, qdd, tau ("v"), as call_doc prints it: q[3], q[0..1]."""
    if x is None:
        return f"{'q' if which == 'q' else 'qd'}[?]"
    at, n = x[f"idx_{which}"], x[f"n{which}"]
    name = "q" if which == "q" else "qd"
    text = f"{name}[{at}]" if n == 1 else f"{name}[{at}..{at + n - 1}]"
    return text + (_Q_SLICE.get(x["kind"], "") if which == "q" and n > 1 else "")


def call_doc(solver: Solver) -> str:
    """The documentation of one solver's call: inputs with shapes and units, outputs with shapes,
    units and frames, the joints and where each sits in q and qd."""
    s, it = solver, solver.interface
    one = ", ".join(f"{n}={n}" for n in s.inputs)
    batch = ", ".join(f"{n}={n.upper()}" for n in s.inputs)
    lines = [f"{s.name}: {s.solver} of robot {s.robot} (query {s.query}); nq = {s.nq}, nv = {s.nv}.", "",
             f"    out = solver({one})", f"    out = solver({batch}, threads=2)     # a batch", "",
             "One state: each input a 1-D array of its size; a batch of N: each an (N, size) array, and every",
             "output gets a leading N (threads=k splits the batch over k threads). Inputs by name, or",
             "positionally in this order. Returns {output name: numpy array}; a scalar is a float.", "",
             "Inputs:"]
    width = max([len(n) for n in s.inputs + list(s.outputs)] + [4])
    for i in it["inputs"]:
        lines.append(_wrap(f"{i['name']:<{width}}  ({i['size']},)  {i.get('doc', '')}", "    "))
    lines += ["", "Outputs:"]
    for o in it["outputs"]:
        shape = tuple(o.get("shape", (o["size"],)))
        if o.get("layout") == "transform":
            what = ("homogeneous transform [R p; 0 0 0 1] of the frame w.r.t. the root frame (p in m; the C "
                    "struct holds R row-major, then p)")
        else:
            what = o.get("doc", o.get("quantity", ""))
        if o.get("frame") and o.get("layout") != "transform":     # the doc names the frame (lower.py frame_doc)
            where = ""
        elif o.get("frame"):
            where = f"; frame {o['frame_name'] + ' ' if o.get('frame_name') else ''}<{o['frame']}>"
        else:
            where = f"; frame <{o['of']}>" if o.get("of") else ""
        joints = f"; joints {', '.join(o['joints'])}" if o.get("joints") and len(o["joints"]) <= 12 else ""
        lines.append(_wrap(f"{o['name']:<{width}}  {shape if shape else 'float'}  {what}{where}{joints}", "    "))
    lines += ["", f"Joints (the order of every joint array; root frame <{s.ir.get('root', '?')}>):"]
    slices = {x["joint"]: x for x in it.get("layout", [])}
    for j in s.joints:
        lim = s.limits.get(j)
        given = ", ".join(f"{k} {v:g}" for k, v in zip(JointLimits._fields, lim) if v is not None) if lim else ""
        lines.append(_wrap(f"{j}: {_slice(slices.get(j), 'q')}, {_slice(slices.get(j), 'v')}"
                           + (f"; limits {given}" if given else ""), "    "))
    for j, m in s.mimic_joints.items():
        lines.append(f"    {j}: follows {m['leader']} (q = {m['multiplier']:g} q_leader + {m['offset']:g})")
    if s.warnings:
        lines += ["", "Accepted model problems (solver.warnings):"] + [_wrap(w, "    ") for w in s.warnings]
    if "update" in it:
        lines += ["", f"A split solver: call solver.update({', '.join(i['name'] + '=...' for i in it['update']['inputs'])})",
                  "first; every call reads what the last update computed."]
    lines += ["", f"The C library ({s.name}.h in solver.directory) keeps every output flat, row-major."]
    return "\n".join(lines)


# -- the arguments of a call: what kinlog/native/call.c checks, in its order and with its messages -------

def _arguments(fn, sizes, arrays, named):
    """(the inputs as C-contiguous float64 arrays in `sizes` order, their rows (-1: one state), threads)
    of a call of solver `fn` with positional `arrays` and keyword `named` (inputs and threads=)."""
    names = [name for name, _size in sizes]
    if len(arrays) > len(names):
        raise CallError(f"{fn} takes at most {len(names)} inputs in order, got {len(arrays)}")
    given = dict(zip(names, arrays))
    threads = None
    for k, v in named.items():
        if k in names:
            if k in given:
                raise CallError(f"{fn}: {k} given twice")
            given[k] = v
        elif k == "threads":
            threads = v
        else:
            raise CallError(f"{fn} takes the inputs {tuple(names)} (and threads=); not {k!r}")
    threads = _threads(fn, threads)
    rows, keep = -2, []
    for name, size in sizes:
        if name not in given:
            raise CallError(f"{fn} needs input {name} ({size} values, or (N, {size}) for a batch)")
        a, r = _as_input(fn, name, size, given[name])
        if rows != -2 and r != rows:
            raise ShapeError(f"{fn}: {name} has {r} rows but {names[0]} has {rows} (-1: one state); "
                             "all inputs are one state or all a batch of the same N")
        rows = r
        keep.append(a)
    return keep, (-1 if rows == -2 else rows), threads


def _threads(fn, threads):
    """threads= as a count: None is 1; an integer (not a bool) of at least 1."""
    if threads is None:
        return 1
    if isinstance(threads, bool) or not hasattr(type(threads), "__index__"):
        raise CallError(f"{fn}: threads must be an integer, not {type(threads).__name__} {threads!r}")
    count = max(min(operator.index(threads), sys.maxsize), -sys.maxsize - 1)     # as C clamps it
    if count < 1:
        raise ShapeError(f"{fn}: threads must be at least 1, got {count}")
    return count


def _as_input(fn, name, size, obj):
    """The input as a C-contiguous float64 array of shape (size,) or (N, size), and its rows (-1: one state).
    Real dtypes of at most 64 bits are read as float64; any other (complex, object, strings, float128,
    whose values float64 cannot hold) is refused."""
    if isinstance(obj, np.ndarray):
        a = obj
    else:
        try:
            a = np.asarray(obj)
        except Exception as e:              # noqa: BLE001 - numpy's conversion errors are many kinds
            raise CallError(f"{fn}: {name} must be an array of real numbers of shape ({size},) or (N, {size}): {e}") \
                from None
    if a.dtype.kind not in "fiub" or a.dtype.itemsize > 8:
        raise CallError(f"{fn}: {name} must hold real numbers (float64), not dtype {a.dtype}")
    a = np.require(a, np.float64, ["C", "A"])         # C-contiguous and aligned; a 0-d array stays 0-d
    if a.ndim == 1 and a.shape[0] == size:
        return a, -1
    if a.ndim == 2 and a.shape[1] == size:
        return a, a.shape[0]
    raise ShapeError(f"{fn}: {name} has shape {a.shape}, expected ({size},) or (N, {size})")


# -- loading a solver directory ---------------------------------------------------------------------------

def _load(files):
    """(interface, IR, library) of a solver directory (files: a base/seal.py Entry). The interface's
    sizes are checked against the IR before anything is called, since the library writes and reads as
    many doubles as the IR says; seal.Damaged when a file is missing, malformed or does not fit."""
    where = files.directory
    try:
        interface = json.loads(files.read("interface.json"))
        ir = json.loads(files.read("ir.json"))
        problem = _interface_problem(interface, ir)
    except (ValueError, KeyError, TypeError, AttributeError, IndexError):
        raise seal.Damaged(f"{where}: interface.json or ir.json is malformed") from None
    if problem:
        raise seal.Damaged(f"{where}: interface.json does not fit ir.json ({problem})")
    fn = interface["function"]
    with files.opened(f"lib{fn}.so") as path:
        try:
            lib = ctypes.CDLL(path)
            parts = (interface.get("update"), interface.get("params"))
            for symbol in [f"{fn}_ffi"] + [part["function"] for part in parts if part]:
                getattr(lib, symbol)
        except (OSError, AttributeError) as e:
            raise seal.Damaged(f"{path} cannot be loaded: {e}") from None
    return interface, ir, lib


def _interface_problem(interface, ir):
    """What in `interface` disagrees with the layout codegen/lower.py gives the IR's variables, or None:
    the inputs (joint arrays q (nq), qd, qdd, tau (nv); other inputs; params), the outputs' total size
    and places, and a split solver's update inputs and cache size."""
    from kinlog.codegen.lower import JOINT_ARRAYS, JOINT_QUANTITY
    variables, joints = ir["variables"], ir["joints"]
    nq, nv = sum(j.get("nq", 1) for j in joints), sum(j.get("nv", 1) for j in joints)
    of = {"input": [], "output": [], "parameter": [], "cache": []}
    for n, v in variables.items():
        if v["role"] in of:
            of[v["role"]].append((n, v))
    inputs = [(a, nq if a == "q" else nv) for a in JOINT_ARRAYS
              if any(JOINT_QUANTITY.get(v["quantity"]) == a for _n, v in of["input"])]
    # the other inputs (not a joint's slice, nor a joint array seen whole: rules/impulse.lp's qd)
    inputs += sorted((n, v["size"]) for n, v in of["input"] if "index" not in v and "array" not in v)
    if of["parameter"]:
        inputs.append(("params", sum(v["size"] for _n, v in of["parameter"])))
    given = [(i["name"], i["size"]) for i in interface["inputs"]]
    if given != inputs:
        return f"inputs {given}, the IR's {inputs}"
    out_size = sum(v["size"] for _n, v in of["output"]) or 1
    if interface["out_size"] != out_size:
        return f"out_size {interface['out_size']}, the IR's {out_size}"
    for o in interface["outputs"]:
        if not (type(o["offset"]) is int and type(o["size"]) is int and 0 <= o["offset"]
                and 0 <= o["size"] <= out_size - o["offset"]):
            return f"output {o['name']} at {o['offset']}+{o['size']} of {out_size}"
        shape = o.get("shape", [o["size"]])       # the array its doubles form (a pose's 12: 4 x 4)
        if not (isinstance(shape, list) and len(shape) <= 2 and all(type(d) is int and d >= 0 for d in shape)
                and math.prod(shape) == (16 if o.get("layout") == "transform" else o["size"])
                and o.get("layout", "row-major") in _LAYOUTS):
            return f"output {o['name']} of {o['size']} doubles has shape {shape}"
    if interface["function"] != ir["function"]:
        return f"function {interface['function']}, the IR's {ir['function']}"
    names, iris = interface["joints"], interface["joint_iris"]
    if not (isinstance(names, list) and isinstance(iris, list) and len(names) == len(iris)
            and all(isinstance(x, str) for x in names + iris)):
        return "the joints and their IRIs are not two lists of names of the same length"
    split = any(c.get("stage") for c in ir["closures"].values())
    if split != ("update" in interface):
        return "the IR's solver is split" if split else "the IR's solver is not split"
    if split:
        up = interface["update"]
        want = [i for i in inputs if i[0] in ("q", "params")]
        if [(i["name"], i["size"]) for i in up["inputs"]] != want:
            return f"update inputs {up['inputs']}, the IR's {want}"
        cache = sum(v["size"] for _n, v in of["cache"])
        if up["cache_size"] != cache:
            return f"cache_size {up['cache_size']}, the IR's {cache}"
    if ("params" in interface) != bool(of["parameter"]) or (
            of["parameter"] and interface["params"]["size"] != inputs[-1][1]):
        return "the runtime parameters differ from the IR's"
    return None


# -- synthesis ---------------------------------------------------------------------------------------


def synthesize(models: PathLike | Sequence[PathLike], query: PathLike = "fpk", *,
               outputs: Sequence[str | tuple[str, str]] | None = None, robot: str | None = None,
               context_map: Mapping[str, PathLike] | Sequence[str] | None = None,
               gravity: Sequence[float] | None = None, root: str | None = None, cache: bool = True,
               floating_base: bool = False, policies: Mapping[str, str] | None = None,
               strict_inertia: bool = False, package_path: Mapping[str, PathLike] | None = None,
               validate: bool = True, frames: Sequence[str] | None = None, reference: str | None = None,
               mimic: bool = False, xacro_env: bool = False, constraints: Mapping[str, Any] | None = None,
               wrenches: Sequence[str] | None = None, contacts: Mapping[str, str] | None = None) -> Solver:
    """Synthesize a solver for a robot (or load it from the cache) and return it, ready to call.

    Parameters
    ----------
    models : path, list of paths, or a system
        A robot description -- one .urdf, .xacro or MJCF .xml file -- or one or more JSON-LD model files;
        or a system of robot instances (kinlog.system(...), or a JSON-LD file describing a kl:System;
        docs/systems.md).
    query : str or path
        A named query or a query .jsonld file. Named: fpk, fvk, fak (poses, twists, accelerations of
        every frame), rnea, aba, hd (inverse, forward and hybrid dynamics), rnea_derivatives,
        aba_derivatives, minv (derivatives of the dynamics, M^-1), crba (M(q)), jacobian (frame
        Jacobians), com (centre of mass, its Jacobian, the mass), nle (h(q, qd)), gravity (g(q)),
        regressor (Y with tau = Y pi). `kinlog list` lists them.
    outputs : list, optional
        What a named query outputs, instead of its default: (kind, frame) pairs with kind pose, twist,
        acceleration (a frame's IRI, frame or link name) or torque (a joint's IRI or name); for
        rnea_derivatives and aba_derivatives the outputs' names, e.g. ["tau", "dtau_dq", "M"] (M =
        dtau/dqdd, out["mass_matrix"], only on request; docs/derivatives.md).
    robot : str, optional
        The robot's name in generated identifiers (default: the description's name or model folder).
    gravity : 3 numbers, optional
        For named dynamics queries, the gravity vector (m/s^2) in the root frame; by default the
        model's own base acceleration when it has exactly one (e.g. a URDF's), else (0, 0, -9.81).
    root : str, optional
        The query's root frame (an IRI; default: the one frame no pose or joint leads to).
    floating_base : bool
        Put a free-flyer joint (Pinocchio's JointModelFreeFlyer, named root_joint) between a world frame
        and the model's root frame, the world being the query's root. q then starts with the base pose
        [x, y, z, qx, qy, qz, qw] (7 entries, 6 DoF), qd/qdd with its [linear; angular] velocity (acceleration)
        in the base frame, tau with the base wrench [force; torque] in the base frame. Dynamics queries
        get gravity (0, 0, -9.81) in the world frame by default; a mounting is ignored.
    policies : dict, optional
        Computational policies {name: value}, e.g. {"articulated_inertia": "cached"} (a split solver:
        solver.update(q=...) then solver(q=, qd=, tau=)), {"constraint_solve": "damped(1e-6)"}; `kinlog
        list` lists the names, values and defaults (rules/policy_<name>.lp).
    frames : list of str, optional
        For query="fpk", "fvk", "fak" or "jacobian", the frames whose poses, twists, accelerations or
        Jacobians it computes: Pinocchio's frame names (links = BODY frames, joints = JOINT / FIXED_JOINT
        frames on the child side, MJCF sites), matched as written, or IRIs. Each output is named after
        the frame as given (pose_<frame>, twist_<frame>, acc_<frame>, jac_<frame>). By default every
        named frame (jacobian: the leaf frames).
    constraints : dict, optional
        For query="hd", {frame: directions}: acceleration constraints as Pinocchio's contacts
        (RigidConstraintModel, zero Baumgarte gains): "6d" the frame's spatial acceleration (CONTACT_6D),
        "3d" the classical linear acceleration of its origin (CONTACT_3D), or rows of 6-vectors [linear;
        angular] on the spatial acceleration, in the frame's axes. The input beta holds each row's
        desired value (beta = 0 with 6d: the frame does not accelerate, gravity included); out["nu"]
        the constraint forces (Pinocchio's lambda_c).
    wrenches : list of str, optional
        For query="hd" or "rnea", [frame, ...]: an external wrench input fext_<frame> each, [force;
        torque] exerted on the robot at the frame, in its axes about its origin.
    contacts : dict, optional
        For query="impulse", {frame: "3d" | "6d"}: rigid contacts as Pinocchio's RigidConstraintModel
        (LOCAL), 3d on the velocity of the frame's origin, 6d on its spatial velocity; frames as frames=
        takes them. solver(q=, qd=, r_coeff=[r]) gives dq_after, the velocity after the impact, and
        impulse_c, the contacts' impulses in this order (pin.impulseDynamics; docs/wholebody.md).
    reference : str, optional
        For query="jacobian": "world" (default), "local" or "local_world_aligned" (Pinocchio's
        ReferenceFrame).
    mimic : bool
        URDF/xacro <mimic> joints follow their leaders (q = k q_leader + offset, qd, qdd scaled by k, the
        follower's torque added to its leader's), with no entry of their own in q, qd, qdd, tau, as
        Pinocchio's buildModelFromUrdf(..., mimic=True); a <mimic> naming no movable joint is then an
        error. Default: independent joints (Pinocchio's mimic=False).
    strict_inertia : bool
        Refuse non-physical or degenerate inertias (translator/inertia.py) instead of accepting each
        with a KinlogWarning (the accepted ones are in solver.warnings).
    validate : bool
        SHACL validation of the models (False is the CLI's --no-validate: for imported descriptions in
        bulk, whose importer's output is known to conform; the inertia policy and the rules' own checks
        still run).
    package_path : dict, optional
        {ROS package name: directory} for xacro's $(find pkg) and package:// (besides
        ROS_PACKAGE_PATH); nothing is fetched.
    xacro_env : bool
        Let a xacro file read the environment ($(env NAME), $(optenv NAME), $(cwd)); refused by default
        (docs/imports.md, "What a xacro file may do").
    context_map : dict or list, optional
        {URL prefix: local directory} for JSON-LD contexts (or "PREFIX=DIR" strings).
    cache : bool
        Use a solver already in the cache (default); False synthesizes again.

    Returns
    -------
    Solver
        Call it with its inputs: solver(q=q, qd=qd, qdd=qdd) -> {"tau": array}. Outputs have their
        natural shape (M(q) (nv, nv), a Jacobian (6, nv), a pose (4, 4), the mass a float); a batch of
        N states ((N, size) inputs) puts N in front. help(solver) documents its inputs and outputs.

    Raises
    ------
    kinlog.errors.KinlogError
        A problem with the arguments or the model (ModelError: the file and the element as the user
        wrote it; QueryError: the query), with the message `kinlog synth` prints.

    Warnings
    --------
    KinlogWarning for each model problem kinlog accepts (e.g. a non-physical inertia), once per model
    in a process, at the caller's line; solver.warnings keeps them.
    """
    models, robot = _system_models(models, robot, context_map, package_path, mimic, xacro_env, validate, floating_base)
    args = _synthesis_arguments(models, query, outputs=outputs, gravity=gravity, root=root,
                                floating_base=floating_base, policies=policies, frames=frames, reference=reference,
                                robot=robot, constraints=constraints, wrenches=wrenches, contacts=contacts)
    models = args["models"]
    contents = [_model_bytes(m, package_path, xacro_env) for m in models]   # regular files within the size limit
    # the paths too: messages (errors, the warnings recorded in an entry) name the user's files
    key_parts = contents + [str(m) for m in models] + [
        str(query), json.dumps(outputs), str(robot), str(gravity), str(root),
        json.dumps(context_map, sort_keys=True, default=str), json.dumps(policies, sort_keys=True, default=str),
        f"floating_base={bool(floating_base)}", f"strict_inertia={bool(strict_inertia)}", f"validate={bool(validate)}",
        json.dumps(package_path, sort_keys=True, default=str),
        json.dumps(frames), str(reference), f"mimic={bool(mimic)}", f"xacro_env={bool(xacro_env)}",
        json.dumps(constraints, sort_keys=True, default=str), json.dumps(wrenches, default=str),
        json.dumps(list((contacts or {}).items()), default=str)]
    if not args["named"]:
        key_parts.append(read_input(query, "query file"))
    key_parts += [p.read_bytes() for p in toolchain_files()]
    key_parts.append(toolchain_id())     # the compiler, its version and flags (KINLOG_OPT)
    key = _digest(key_parts)
    target = cache_dir("solvers") / key

    def build(entry):
        work = _prepared(args, contents, query, robot=robot, context_map=context_map, gravity=gravity, root=root,
                         outputs=outputs, floating_base=floating_base, policies=policies,
                         package_path=package_path, mimic=mimic, xacro_env=xacro_env, frames=frames,
                         reference=reference, constraints=constraints, wrenches=wrenches, contacts=contacts)
        try:
            syn = pipeline.synthesize(work.models, work.query, robot=work.robot, query=work.name,
                                      context_map=context_map, policies=None if work.named else policies,
                                      strict_inertia=strict_inertia, recorded=work.warnings,
                                      validate_models=validate, origins=work.imported)
            pipeline.write_outputs(syn, entry)
        except KinlogError as e:
            raise messages.in_user_terms(e, work.origins) from None

    # a cached solver is loaded only if its files verify against their seal (base/seal.py); a damaged
    # one is built again. The model's warnings are the solver's (solver.warnings), issued below.
    with messages.kinlog_warnings():
        solver, _built = seal.cached(target, build, lambda files: Solver(target, files), reuse=cache)
    _warn_once(solver, _digest(contents + [str(m) for m in models]))
    return solver


# (the model files' content and paths, message) of the warnings this process has given
_WARNED: set[tuple[str, str]] = set()


def _warn_once(solver: Solver, model: str) -> None:
    """Issue the solver's model warnings, each once per model in this process, at the line that called
    kinlog.synthesize (this function's caller's caller)."""
    for message in solver.warnings:
        if (model, message) not in _WARNED:
            _WARNED.add((model, message))
            warnings.warn(KinlogWarning(message), stacklevel=3)


class Prepared(NamedTuple):
    """The files one synthesis reads (generated ones in the cache) and how to speak of them."""
    models: list[Path]          # JSON-LD model files
    query: Path                 # the query file
    robot: str                  # the robot's name for identifiers
    name: str                   # the query's name for identifiers
    named: bool                 # a named query (its file generated)
    warnings: list[str]         # the importer's warnings
    imported: dict[str, str]    # {imported JSON-LD file: the user's description}
    origins: messages.Origins   # for messages: the generated files in the user's terms


def _synthesis_arguments(models, query, outputs=None, gravity=None, root=None, floating_base=False,
                         policies=None, frames=None, reference=None, robot=None, constraints=None, wrenches=None,
                         contacts=None):
    """The call's arguments checked before anything is read or written: each problem a QueryError (or
    KinlogError for a missing file) in the words of the argument, with the closest valid name."""
    if isinstance(models, (str, os.PathLike)):
        models = [models]
    if not isinstance(models, Iterable):
        raise KinlogError(f"models={models!r}: expected a path or a list of paths")
    models = [Path(m).resolve() for m in models]
    if not models:
        raise KinlogError("models=[]: no model file given (a URDF, xacro or MJCF file, or JSON-LD models)")
    for m in models:
        if not m.exists():
            raise KinlogError(f"{m}: no such file")
    q = Path(str(query))
    named = q.suffix not in (".jsonld", ".json")
    if named and str(query) not in catalog.QUERIES:
        raise QueryError(catalog.unknown("query", query, catalog.QUERIES, hint=", or a query .jsonld file"))
    if not named:
        if not q.exists():
            raise KinlogError(f"{q}: no such file")
        if outputs or gravity is not None or root is not None or floating_base or frames or reference \
                or constraints or wrenches or contacts:
            raise QueryError("outputs=, gravity=, root=, floating_base=, frames=, reference=, constraints=, "
                             "wrenches= and contacts= apply to a named query (fpk, rnea, ...); a query file says "
                             f"them itself ({q}: kl:pose-of, kl:base-acceleration, kl:root, kl:driver, kl:contact)")
    if gravity is not None:
        try:
            g = [float(x) for x in gravity]
        except (TypeError, ValueError):
            g = []
        if len(g) != 3 or not all(math.isfinite(x) for x in g):
            raise QueryError(f"gravity={_shown(gravity)}: expected the gravity vector as 3 finite numbers "
                             "[gx, gy, gz] in m/s^2 in the root frame, e.g. (0, 0, -9.81)")
    if reference is not None and reference not in pipeline.REFERENCES:
        raise QueryError(catalog.unknown("reference", reference, pipeline.REFERENCES))
    if isinstance(frames, str):
        frames = [frames]                   # one frame
    if frames is not None and not all(isinstance(f, str) for f in frames):
        raise QueryError(f"frames={frames!r}: expected a list of frame names or IRIs, e.g. frames=['panda_hand']")
    if named and frames and query not in pipeline.FRAME_OUTPUTS:
        raise QueryError(f"frames= is for the {', '.join(pipeline.FRAME_OUTPUTS)} queries, not {query}"
                         + ("; hybrid dynamics takes constraints= and wrenches=" if query == "hd" else ""))
    if named and reference and query not in pipeline.FRAME_QUERIES + ("fak",):
        raise QueryError(f"reference= is for the {', '.join(pipeline.FRAME_QUERIES)} queries (and fak's classical "
                         f"accelerations), not {query}")
    if constraints is not None and not isinstance(constraints, Mapping):
        raise QueryError(f"constraints={constraints!r}: expected {{frame: '6d' | '3d' | rows}}, "
                         "e.g. constraints={'panda_hand': '6d'}")
    if wrenches is not None and not isinstance(wrenches, str) and \
            not (isinstance(wrenches, Iterable) and all(isinstance(w, str) for w in wrenches)):
        raise QueryError(f"wrenches={wrenches!r}: expected a list of frame names, e.g. wrenches=['panda_hand']")
    if contacts is not None and not isinstance(contacts, Mapping):
        raise QueryError(f"contacts={contacts!r}: expected {{frame: '3d' | '6d'}}, e.g. contacts={{'FL_FOOT': '3d'}}")
    if named:
        pipeline.contact_list(str(query), contacts)         # impulse needs them, no other query takes them
    for o in outputs or []:
        if not isinstance(o, str) and not (isinstance(o, (tuple, list)) and len(o) == 2
                                           and all(isinstance(x, str) for x in o)):
            raise QueryError(f"outputs: {o!r}: expected (kind, frame) pairs, e.g. ('pose', 'panda_hand'), or "
                             "output names of a derivative query, e.g. 'dtau_dq'")
        if not isinstance(o, str) and o[0] not in pipeline.OUTPUT_KINDS:
            raise QueryError(catalog.unknown("output kind", o[0], pipeline.OUTPUT_KINDS))
        if isinstance(o, str) and o not in pipeline.NAMED_OUTPUTS.get(str(query), ()):
            known = pipeline.NAMED_OUTPUTS.get(str(query), ())
            raise QueryError(f"unknown output '{o}' of {query}{catalog.suggest(o, known)} (known: {', '.join(known)})"
                             if known else
                             f"outputs: '{o}': {query}'s outputs are (kind, frame) pairs, e.g. ('pose', 'panda_hand')")
    if root is not None and floating_base:
        raise QueryError("root= and floating_base= do not go together: with a floating base the "
                         "query's root is the world frame")
    pipeline.parse_policies(policies)          # names, values and syntax
    if robot is not None and not isinstance(robot, str):
        raise QueryError(f"robot={robot!r}: expected a name")
    return {"models": models, "named": named}


def _shown(x):
    try:
        return "[" + ", ".join(f"{v:g}" if isinstance(v, (int, float)) else repr(v) for v in x) + "]"
    except TypeError:
        return repr(x)


def prepare(models: PathLike | Sequence[PathLike], query: PathLike, *, robot: str | None = None,
            context_map: Mapping[str, PathLike] | Sequence[str] | None = None,
            gravity: Sequence[float] | None = None, root: str | None = None,
            outputs: Sequence[str | tuple[str, str]] | None = None, floating_base: bool = False,
            policies: Mapping[str, str] | None = None, package_path: Mapping[str, PathLike] | None = None,
            mimic: bool = False, xacro_env: bool = False, frames: Sequence[str] | None = None,
            reference: str | None = None, constraints: Mapping[str, Any] | None = None,
            wrenches: Sequence[str] | None = None, contacts: Mapping[str, str] | None = None) -> Prepared:
    """The inputs of a synthesis, as `kinlog.synthesize` and every `kinlog` subcommand read them: the
    models (a description imported into JSON-LD, the free flyer added) and the query file (a named
    query's written), each generated file a cache entry of its own. Checks the arguments first."""
    models, robot = _system_models(models, robot, context_map, package_path, mimic, xacro_env, True, floating_base)
    args = _synthesis_arguments(models, query, outputs=outputs, gravity=gravity, root=root,
                                floating_base=floating_base, policies=policies, frames=frames, reference=reference,
                                robot=robot, constraints=constraints, wrenches=wrenches, contacts=contacts)
    contents = [_model_bytes(m, package_path, xacro_env) for m in args["models"]]
    return _prepared(args, contents, query, robot=robot, context_map=context_map, gravity=gravity, root=root,
                     outputs=outputs, floating_base=floating_base, policies=policies, package_path=package_path,
                     mimic=mimic, xacro_env=xacro_env, frames=frames, reference=reference,
                     constraints=constraints, wrenches=wrenches, contacts=contacts)


def _prepared(args, contents, query, robot, context_map, gravity, root, outputs, floating_base, policies,
              package_path, mimic, xacro_env, frames, reference, constraints=None, wrenches=None, contacts=None):
    """prepare() on checked arguments and the model files' contents (_model_bytes)."""
    models, named = args["models"], args["named"]
    model_key = _digest(contents + [str(m) for m in models] + [
        str(robot), json.dumps(context_map, sort_keys=True, default=str), json.dumps(package_path, sort_keys=True,
                                                                                     default=str),
        f"mimic={bool(mimic)}",      # the URDF importer's reading of <mimic>
        f"xacro_env={bool(xacro_env)}"]
        + [p.read_bytes() for p in toolchain_files()])
    key = _digest([model_key, str(query), json.dumps(outputs), str(gravity), str(root), f"floating_base={floating_base}",
                   json.dumps(policies, sort_keys=True, default=str), json.dumps(frames), str(reference),
                   json.dumps(constraints, sort_keys=True, default=str), json.dumps(wrenches, default=str),
                   json.dumps(list((contacts or {}).items()), default=str)])
    inputs = cache_dir("inputs")
    described = pipeline.imported(models)
    origins = messages.Origins(
        imported={p: models[0] for p in messages.Origins.places(inputs / f"import-{model_key}")} if described else {},
        extra={p: "the floating base kinlog adds (floating_base=True)"
               for p in messages.Origins.places(inputs / f"ff-{model_key}")},
        queries={p: str(query) for p in messages.Origins.places(inputs / f"query-{key}")} if named else {})
    try:
        work = _inputs(key, model_key, models, robot, named and str(query), context_map, root, outputs, gravity,
                       floating_base, policies,
                       {"package_path": package_path, "mimic": bool(mimic), "xacro_env": bool(xacro_env)},
                       frames, reference, constraints, wrenches, contacts)
    except KinlogError as e:
        raise messages.in_user_terms(e, origins) from None
    model_files = [Path(f) for f in work["models"]]
    return Prepared(model_files, Path(work["query"]) if named else Path(query).resolve(),
                    work["robot"] or pipeline.default_robot_name(models), Path(str(query)).name.split(".")[0],
                    named, list(work["warnings"]), pipeline.origins_of(models, model_files), origins)


def _digest(parts):
    h = hashlib.sha256()
    for p in parts:
        h.update(p if isinstance(p, bytes) else str(p).encode())
        h.update(b"\0")
    return h.hexdigest()[:24]


def _model_bytes(path, package_path, xacro_env):
    """What a model file contributes to a cache key: its bytes; for a xacro file its expansion, which
    holds what it includes, the YAML it loads and (xacro_env) the environment it reads."""
    if path.suffix.lower() != ".xacro":
        return read_input(path)
    with warnings.catch_warnings(), pipeline.extra_for(path, "xacro"):
        from kinlog.translator.xacro import expand
        warnings.simplefilter("ignore")      # the import issues them, and its entry records them
        return expand(path, package_path, env=xacro_env).encode()


def _inputs(key, model_key, models, robot, solver, context_map, root, outputs, gravity, floating_base=False,
            policies=None, options=None, frames=None, reference=None, constraints=None, wrenches=None, contacts=None):
    """The generated input files of one synthesis, each a cache entry of its own (cache/inputs), made in
    a private directory and published whole (or the one another process made is used):
      import-<model_key>  the imported model (URDF, xacro, MJCF);
      ff-<model_key>      the free flyer added to it (floating_base);
      query-<key>         the named query's file.
    The model entries are keyed by the model alone, so every query on a robot reads the same files: their
    RDF, validation and facts are cached by content and path (translator/cache.py), and a query built
    after the model is published loads the model from where the synthesis will load it again."""
    if not solver and not pipeline.imported(models):
        return {"models": models, "robot": robot, "query": None, "warnings": []}   # nothing to generate
    inputs = cache_dir("inputs")
    model = {"models": [str(m) for m in models], "robot": robot, "root": None, "warnings": []}
    if pipeline.imported(models):
        def build_import(tmp):
            recorded = []
            files, name = pipeline.import_models(models, tmp / "model", robot, record=recorded, **(options or {}))
            return {"models": [str(f) for f in files], "robot": name, "root": None, "warnings": recorded}
        model = _entry(inputs / f"import-{model_key}", build_import)
    if floating_base:       # the world is the root; the base's own frame is where root= pointed
        if root is not None:
            raise QueryError("root= and floating_base= do not go together: with a floating base the "
                             "query's root is the world frame")

        def build_floating(tmp):
            files, world = pipeline.add_floating_base(model["models"], tmp, context_map)
            return dict(model, models=[str(f) for f in files], root=world)
        model = _entry(inputs / f"ff-{model_key}", build_floating)
        root = model["root"]
        if gravity is None and solver in pipeline.DYNAMICS:   # kinematics has no gravity
            gravity = (0.0, 0.0, -9.81)
    files = [Path(f) for f in model["models"]]
    work = {"models": files, "robot": model["robot"], "query": None, "warnings": model["warnings"]}
    if solver:
        def build_query(tmp):
            query = pipeline.named_query(tmp / f"{solver}.jsonld", solver, files, context_map, root=root,
                                         outputs=outputs, gravity=gravity, default_gravity=True,
                                         policies=policies, frames=frames, reference=reference,
                                         constraints=constraints, wrenches=wrenches, contacts=contacts)
            return {"query": str(query)}
        work["query"] = Path(_entry(inputs / f"query-{key}", build_query)["query"])
    return work


def _system_models(models, robot, context_map, package_path, mimic, xacro_env, validate, floating_base):
    """(model files, robot name): a system of robot instances (a kinlog.system, or one JSON-LD file
    describing a kl:System) as its composed model files and its name; anything else as it is."""
    from kinlog import systems
    spec = systems.as_system(models, context_map, validate)
    if spec is None:
        return models, robot
    if floating_base:
        raise QueryError("floating_base= does not apply to a system: mount an instance floating instead "
                         "(kinlog.Instance(..., floating=True), kl:mounting kl:Floating)")
    return _system_inputs(spec, context_map, package_path, mimic, xacro_env), robot or spec.name


def _system_inputs(spec, context_map, package_path, mimic, xacro_env=False):
    """A system's composed model files, a cache entry of their own (cache/inputs/system-<digest>)."""
    from kinlog import systems
    key = _digest([systems.digest(spec), json.dumps(context_map, sort_keys=True, default=str),
                   json.dumps(package_path, sort_keys=True, default=str), f"mimic={bool(mimic)}",
                   f"xacro_env={bool(xacro_env)}"]
                  + [_model_bytes(Path(m), package_path, xacro_env) for i in spec.instances for m in i.models]
                  + [p.read_bytes() for p in toolchain_files()])

    def build(tmp):
        files, _origins = systems.compose(spec, tmp / "system", context_map, package_path, mimic, xacro_env)
        return {"models": [str(f) for f in files]}
    return [Path(f) for f in _entry(cache_dir("inputs") / f"system-{key}", build)["models"]]


def _entry(entry, build):
    """The record of the cache entry `entry`, building it first with build(private dir) -> record when no
    one has. Paths in the record that lie in the private directory are stored relative to it and read
    back under `entry`, where the directory is published. The entry's files are read later by path
    (the translator loads the models), so every one is checked against the seal here first."""
    def make(tmp):
        record = build(tmp)
        rel = {k: ([_relative(f, tmp) for f in v] if k == "models" else _relative(v, tmp) if k == "query"
                   else v) for k, v in record.items()}
        (tmp / "done.json").write_text(json.dumps(rel))

    def use(files):
        files.check_all()
        try:
            rel = json.loads(files.read("done.json"))
            paths = list(rel.get("models", [])) + ([rel["query"]] if "query" in rel else [])
            if not all(isinstance(f, str) and (Path(f).is_absolute() or f in files.files) for f in paths):
                raise ValueError
        except (ValueError, TypeError, AttributeError):
            raise seal.Damaged(f"{entry / 'done.json'} is malformed") from None
        resolve = (lambda f: str(Path(f) if Path(f).is_absolute() else entry / f))
        return {k: ([resolve(f) for f in v] if k == "models" else resolve(v) if k == "query" else v)
                for k, v in rel.items()}
    return seal.cached(entry, make, use)[0]


def _relative(f, base):
    f = Path(f)
    return str(f.relative_to(base)) if f.is_relative_to(base) else str(f)
