"""Python API: synthesize a solver for a robot and call it with numpy arrays.

    solver = kinlog.synthesize("panda.urdf", query="rnea")
    out = solver(q=q, qd=qd, qdd=qdd)      # {"tau": array(...)} -- named numpy arrays
    solver.joints                          # joint names, in the order of every joint array

Solvers are cached by a hash of the model files, the query, the rules, templates and dyn2b, so a second
synthesis of the same thing only loads the library.
"""
import ctypes
import hashlib
import json
import os
from pathlib import Path

import numpy as np

from kinlog import pipeline
from kinlog.errors import KinlogError, QueryError

ROOT = Path(__file__).resolve().parent.parent
CACHE = Path(os.environ.get("KINLOG_CACHE", ROOT / ".kinlog-cache")) / "solvers"


class Solver:
    """A compiled solver: call it with the joint arrays it reads; get its outputs by name."""

    def __init__(self, directory):
        self.directory = Path(directory)
        self.interface = json.loads((self.directory / "interface.json").read_text())
        self.ir = json.loads((self.directory / "ir.json").read_text())
        fn = self.interface["function"]
        self._lib = ctypes.CDLL(str(self.directory / f"lib{fn}.so"))
        self._fn = getattr(self._lib, fn)
        self._fn.restype = None
        self.joints = list(self.interface["joints"])
        self.joint_iris = list(self.interface["joint_iris"])
        self.inputs = [i["name"] for i in self.interface["inputs"]]
        self.outputs = {o["name"]: o for o in self.interface["outputs"]}
        self.name = fn

    def __call__(self, **arrays):
        unknown = set(arrays) - set(self.inputs)
        if unknown:
            raise KinlogError(f"{self.name} takes {', '.join(self.inputs)}; not {', '.join(sorted(unknown))}")
        args, keep = [], []
        for spec in self.interface["inputs"]:
            if spec["name"] not in arrays:
                raise KinlogError(f"{self.name} needs input {spec['name']} ({spec['size']} values)")
            a = np.ascontiguousarray(arrays[spec["name"]], dtype=np.float64).reshape(-1)
            if a.size != spec["size"]:
                raise KinlogError(f"{self.name}: {spec['name']} has {a.size} values, expected {spec['size']}")
            keep.append(a)
            args.append(a.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
        out = np.zeros(max(self.interface["out_size"], 1))
        self._fn(*args, out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
        return {name: out[o["offset"]:o["offset"] + o["size"]].copy() for name, o in self.outputs.items()}


def _digest(parts):
    h = hashlib.sha256()
    for p in parts:
        h.update(p if isinstance(p, bytes) else str(p).encode())
        h.update(b"\0")
    return h.hexdigest()[:24]


def _toolchain_files():
    for sub in ("rules", "codegen", "dyn2b/include", "translator", "metamodels", "kinlog"):
        yield from sorted(p for p in (ROOT / sub).rglob("*") if p.is_file() and "__pycache__" not in p.parts)


def synthesize(models, query="fpk", outputs=None, robot=None, context_map=None, gravity=None, root=None,
               cache=True):
    """Synthesize (or load from the cache) a solver.

    models: a URDF path, or one or more JSON-LD model files.
    query: a solver name (fpk, fvk, fak, rnea, aba) or a query .jsonld file.
    outputs: optional [(kind, IRI)] with kind in pose/twist/acceleration/torque.
    gravity: for named dynamics queries, the gravity vector in the root frame; by default the model's own
        base acceleration when it has exactly one (e.g. a mounting), else (0, 0, -9.81).
    """
    models = [models] if isinstance(models, (str, Path)) else list(models)
    models = [Path(m).resolve() for m in models]
    for m in models:
        if not m.exists():
            raise KinlogError(f"{m}: no such file")
    key_parts = [m.read_bytes() for m in models] + [str(query), json.dumps(outputs), str(robot), str(gravity),
                                                    str(root), json.dumps(context_map, sort_keys=True, default=str)]
    if Path(str(query)).suffix in (".jsonld", ".json") and Path(query).exists():
        key_parts.append(Path(query).read_bytes())
    key_parts += [p.read_bytes() for p in _toolchain_files()]
    key = _digest(key_parts)
    target = CACHE / key
    if cache and (target / "interface.json").exists():
        return Solver(target)
    q = Path(str(query))
    named = q.suffix not in (".jsonld", ".json")
    if not named:
        if not q.exists():
            raise KinlogError(f"{q}: no such file")
        if outputs or gravity is not None or root is not None:
            raise QueryError("outputs=, gravity= and root= apply to a named query (fpk, rnea, ...); "
                             f"a query file says them itself ({q}: kl:pose-of, kl:base-acceleration, kl:root)")
    # Generated inputs (an imported URDF, a named query) stay next to the cache entry, so that an error
    # message names a file that still exists.
    work = CACHE / "inputs" / key
    work.mkdir(parents=True, exist_ok=True)
    if len(models) == 1 and models[0].suffix.lower() == ".urdf":
        model_files, robot = _import(models[0], work, robot)
    else:
        model_files = models
    if named:
        q = pipeline.named_query(work / f"{query}.jsonld", str(query), model_files, context_map, root=root,
                                 outputs=outputs, gravity=gravity, default_gravity=True)
    syn = pipeline.synthesize(model_files, q, robot=robot or pipeline.default_robot_name(models),
                              query=Path(str(query)).name.split(".")[0], context_map=context_map)
    try:
        pipeline.write_outputs(syn, target)
    except OSError:
        if not (target / "interface.json").exists():   # another process finished the same entry first
            raise
    return Solver(target)


def _import(urdf, work, robot):
    from translator.urdf import import_urdf
    files = import_urdf(urdf, work / "model")
    robot = robot or urdf.stem
    return [f for f in files if "queries" not in Path(f).parts], robot
