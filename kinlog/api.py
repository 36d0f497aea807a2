"""Python API: synthesize a solver for a robot and call it with numpy arrays.

    solver = kinlog.synthesize("panda.urdf", query="rnea")
    out = solver(q=q, qd=qd, qdd=qdd)      # {"tau": array(...)} -- named numpy arrays
    out = solver(q=Q, qd=QD, qdd=QDD, threads=2)   # (N, n) arrays: a batch, one C call per thread
    solver.joints                          # joint names, in the order of every joint array
    solver.interface["layout"]             # each joint's slices of q and qd (continuous: q holds cos, sin)
    solver.mimic_joints                    # mimic=True: {follower: {leader, multiplier, offset}}

Solvers are cached by a hash of the model files, the query, and kinlog's own code and data, in the
user's cache (KINLOG_CACHE overrides it), so a second synthesis of the same thing only loads the
library. Any number of processes may share the cache: entries appear whole, by rename, and an entry
another process finished first is used as it is.
"""
import ctypes
import hashlib
import json
import operator
import sys
from pathlib import Path

import numpy as np

from kinlog import native, pipeline
from kinlog.base import seal
from kinlog.base.errors import CallError, KinlogError, KinlogWarning, QueryError, ShapeError
from kinlog.base.paths import cache_dir, toolchain_files
from kinlog.translator.limits import read_input


class Solver:
    """A compiled solver: call it with the joint arrays it reads; get its outputs by name."""

    def __init__(self, directory, files=None):
        self.directory = Path(directory)
        # files: a sealed cache entry's (base/seal.py Entry), else the directory's files as they are
        self.interface, self.ir, self._lib = _load(files or seal.Entry(self.directory))
        fn = self.interface["function"]
        self.name = fn
        self._ffi = getattr(self._lib, f"{fn}_ffi")
        self._ffi.restype = None
        self._ffi.argtypes = [ctypes.c_size_t, ctypes.POINTER(ctypes.c_void_p), ctypes.c_void_p]
        self.joints = list(self.interface["joints"])
        self.joint_iris = list(self.interface["joint_iris"])
        # URDF mimic joints (mimic=True): {follower: {leader, multiplier, offset}}; not in self.joints
        self.mimic_joints = dict(self.interface.get("mimic_joints", {}))
        # C identifiers of the joints (the header's), beside the model's own names in self.joints
        self.c_names = dict(self.interface.get("c_names", {}))
        self.warnings = list(self.interface.get("warnings", []))
        self.inputs = [i["name"] for i in self.interface["inputs"]]
        self.outputs = {o["name"]: o for o in self.interface["outputs"]}
        self._sizes = [(i["name"], i["size"]) for i in self.interface["inputs"]]
        self._out = [(o["name"], o["offset"], o["size"]) for o in self.interface["outputs"]]
        self.parameters = self.interface.get("params")     # policy parameters=runtime
        self._cache = None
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

    def default_params(self):
        """A runtime-parameter solver's params array filled with the model's values (see its header)."""
        if not self.parameters:
            raise TypeError(f"{self.name} has no runtime parameters (policy parameters=runtime)")
        fn = getattr(self._lib, self.parameters["function"])
        fn.restype, fn.argtypes = None, [ctypes.c_void_p]
        out = np.empty(self.parameters["size"])
        fn(out.ctypes.data)
        return out

    def update(self, *arrays, **named):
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

    @property
    def cache(self):
        """A copy of a split solver's cache (the C struct's doubles, in its header's order)."""
        return None if self._cache is None else self._cache.copy()

    # solver(*inputs, **inputs) is self._call itself, fetched by a C-level getter, so that a call costs no
    # Python frame of its own: inputs by name (or in the order of solver.inputs), 1-D arrays for one
    # state or (N, size) arrays for a batch of N (threads=k splits it); returns {output name: array}.
    __call__ = property(operator.attrgetter("_call"))

    def _ctypes_call(self, *arrays, **named):
        """The same call through ctypes, where the compiled entry point could not be built (or a split
        solver): the arguments checked as kinlog/native/call.c checks them, with the same messages."""
        keep, rows, _threads = _arguments(self.name, self._sizes, arrays, named)   # one C call for any batch
        if self._cache is not None:          # a split solver reads its cache after the inputs
            if not self._updated:
                raise RuntimeError(f"{self.name}: call solver.update({', '.join(self.update_inputs)}=...) first")
            keep.append(self._cache)
        if rows == 0:                        # an empty batch: nothing to compute, and C is not called
            return {name: np.empty((0, size)) for name, _off, size in self._out}
        n = max(rows, 1)
        out = np.empty((n, self.interface["out_size"]))
        ptrs = (ctypes.c_void_p * max(len(keep), 1))(*[a.ctypes.data for a in keep])
        self._ffi(n, ptrs, out.ctypes.data)
        return {name: (out[0, off:off + size] if rows < 0 else out[:, off:off + size]).copy()
                for name, off, size in self._out}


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
    inputs += sorted((n, v["size"]) for n, v in of["input"] if "index" not in v)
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


def _digest(parts):
    h = hashlib.sha256()
    for p in parts:
        h.update(p if isinstance(p, bytes) else str(p).encode())
        h.update(b"\0")
    return h.hexdigest()[:24]


def synthesize(models, query="fpk", outputs=None, robot=None, context_map=None, gravity=None, root=None,
               cache=True, floating_base=False, policies=None, strict_inertia=False, package_path=None,
               validate=True, frames=None, reference=None, mimic=False, xacro_env=False):
    """Synthesize (or load from the cache) a solver.

    models: a URDF path, or one or more JSON-LD model files.
    query: a solver name (fpk, fvk, fak, rnea, aba, hd; rnea_derivatives, aba_derivatives, minv; crba,
        jacobian, com, nle, gravity; regressor: Y with tau = Y pi, nv x 10 nv) or a query .jsonld file.
        Derivative outputs are n x n row-major (rows outputs, columns inputs, solver.joints order):
        out["dtau_dq"].reshape(n, n).
    outputs: optional [(kind, IRI)] with kind in pose/twist/acceleration/torque; for rnea_derivatives and
        aba_derivatives, names of their outputs instead, e.g. ["tau", "dtau_dq", "dtau_dqd", "M"] (M =
        dtau/dqdd, out["mass_matrix"], only on request; docs/derivatives.md).
    gravity: for named dynamics queries, the gravity vector in the root frame; by default the model's own
        base acceleration when it has exactly one (e.g. a mounting), else (0, 0, -9.81).
    floating_base: put a free-flyer joint (Pinocchio's JointModelFreeFlyer, named root_joint) between a
        world frame and the model's root frame, and make the world the query's root. q then starts with
        the base pose [x, y, z, qx, qy, qz, qw] (7 entries, 6 DoF), qd/qdd with its [linear; angular] velocity
        (acceleration) in the base frame, tau with the base wrench [force; torque] in the base frame.
        Dynamics queries get gravity (0, 0, -9.81) in the world frame by default; a mounting is ignored.
    policies: computational policies {name: value}, e.g. {"articulated_inertia": "cached"} (a split
        solver: solver.update(q=...) then solver(q=, qd=, tau=)), {"constraint_solve": "damped(1e-6)"};
        the names, values and defaults are in rules/policy_<name>.lp.
    strict_inertia: refuse non-physical or degenerate inertias (translator/inertia.py) instead of
        accepting them with a KinlogWarning each (the accepted ones are in solver.warnings).
    validate: SHACL validation of the models (validate=False is the CLI's --no-validate: for imported
        descriptions in bulk, where the importer's output is known to conform; the inertia policy and
        the rules' own checks still run).
    mimic: URDF/xacro <mimic> joints follow their leaders (q = k q_leader + offset, qd, qdd scaled by k, the
        follower's torque k S^T f added to its leader's), with no entry of their own in q, qd, qdd, tau, as
        Pinocchio's buildModelFromUrdf(..., mimic=True); a <mimic> naming no movable joint is then an error.
        Default: independent joints (Pinocchio's mimic=False). Queries: fpk, fvk, fak, rnea, nle, gravity,
        crba.
    package_path: {package name: directory} for xacro's $(find pkg) and package:// (besides
        ROS_PACKAGE_PATH); nothing is fetched.
    xacro_env: let a xacro file read the environment ($(env NAME), $(optenv NAME), $(cwd)); refused by
        default (docs/imports.md, "What a xacro file may do").
    frames: for query="jacobian", the frames (IRIs, frame or link names) whose Jacobians it computes;
        by default the leaf frames.
    reference: for query="jacobian", "world" (default), "local" or "local_world_aligned" (Pinocchio's
        ReferenceFrame).
    """
    from kinlog import systems
    spec = systems.as_system(models, context_map, validate)
    if spec is not None:        # a system of robot instances: its composed model files (kinlog/systems.py)
        if floating_base:
            raise QueryError("floating_base= does not apply to a system: mount an instance floating instead "
                             "(kinlog.Instance(..., floating=True), kl:mounting kl:Floating)")
        return synthesize(_system_inputs(spec, context_map, package_path, mimic, xacro_env), query, outputs=outputs,
                          robot=robot or spec.name, context_map=context_map, gravity=gravity, root=root,
                          cache=cache, policies=policies, strict_inertia=strict_inertia, validate=validate,
                          frames=frames, reference=reference)
    models = [models] if isinstance(models, (str, Path)) else list(models)
    models = [Path(m).resolve() for m in models]
    for m in models:
        if not m.exists():
            raise KinlogError(f"{m}: no such file")
    # the paths too: messages (errors, the warnings recorded in an entry) name the user's files
    contents = [_model_bytes(m, package_path, xacro_env) for m in models]   # regular files within the size limit
    key_parts = contents + [str(m) for m in models] + [
        str(query), json.dumps(outputs), str(robot), str(gravity), str(root),
        json.dumps(context_map, sort_keys=True, default=str), json.dumps(policies, sort_keys=True, default=str),
        f"floating_base={bool(floating_base)}", f"strict_inertia={bool(strict_inertia)}", f"validate={bool(validate)}",
        json.dumps(package_path, sort_keys=True, default=str),
        json.dumps(frames), str(reference), f"mimic={bool(mimic)}", f"xacro_env={bool(xacro_env)}"]
    if Path(str(query)).suffix in (".jsonld", ".json") and Path(query).exists():
        key_parts.append(read_input(query, "query file"))
    key_parts += [p.read_bytes() for p in toolchain_files()]
    key = _digest(key_parts)
    target = cache_dir("solvers") / key

    def build(entry):
        q = Path(str(query))
        named = q.suffix not in (".jsonld", ".json")
        if not named:
            if not q.exists():
                raise KinlogError(f"{q}: no such file")
            if outputs or gravity is not None or root is not None or floating_base or frames or reference:
                raise QueryError("outputs=, gravity=, root=, floating_base=, frames= and reference= apply to a named "
                                 "query (fpk, rnea, ...); "
                                 f"a query file says them itself ({q}: kl:pose-of, kl:base-acceleration, kl:root)")
        # Generated inputs (an imported URDF, a named query) are kept as a cache entry of their own, so that
        # an error message names a file that still exists; they are written whole before anyone reads them.
        pipeline.parse_policies(policies)               # a syntax error before any work
        model_key = _digest(contents + [str(m) for m in models] + [
            str(robot), json.dumps(context_map, sort_keys=True, default=str), json.dumps(package_path, sort_keys=True,
                                                                                         default=str),
            f"mimic={bool(mimic)}",      # the URDF importer's reading of <mimic>
            f"xacro_env={bool(xacro_env)}"]
            + [p.read_bytes() for p in toolchain_files()])
        work = _inputs(key, model_key, models, robot, named and str(query), context_map, root,
                       outputs, gravity, floating_base, policies,
                       {"package_path": package_path, "mimic": bool(mimic), "xacro_env": bool(xacro_env)},
                       frames, reference)
        model_files = work["models"]
        syn = pipeline.synthesize(model_files, work["query"] if named else q,
                                  robot=work["robot"] or pipeline.default_robot_name(models),
                                  query=Path(str(query)).name.split(".")[0], context_map=context_map,
                                  policies=None if named else policies,
                                  strict_inertia=strict_inertia, recorded=work["warnings"], validate_models=validate,
                                  origins=pipeline.origins_of(models, model_files))
        pipeline.write_outputs(syn, entry)

    # a cached solver is loaded only if its files verify against their seal (base/seal.py); a damaged
    # one is built again
    solver, built = seal.cached(target, build, lambda files: Solver(target, files), reuse=cache)
    return solver if built else _warned(solver)


def _model_bytes(path, package_path, xacro_env):
    """What a model file contributes to a cache key: its bytes; for a xacro file its expansion, which
    holds what it includes, the YAML it loads and (xacro_env) the environment it reads."""
    if path.suffix.lower() != ".xacro":
        return read_input(path)
    import warnings
    from kinlog.translator.xacro import expand
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")      # the import issues them, and its entry records them
        return expand(path, package_path, env=xacro_env).encode()


def _warned(solver):
    """A cached solver re-issues the warnings its synthesis gave (e.g. accepted inertias)."""
    import warnings
    for message in solver.warnings:
        warnings.warn(KinlogWarning(message), stacklevel=3)
    return solver


def _inputs(key, model_key, models, robot, solver, context_map, root, outputs, gravity, floating_base=False,
            policies=None, options=None, frames=None, reference=None):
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
                                         policies=policies, frames=frames, reference=reference)
            return {"query": str(query)}
        work["query"] = Path(_entry(inputs / f"query-{key}", build_query)["query"])
    return work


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
