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
import tempfile
from pathlib import Path

import numpy as np

from kinlog import pipeline
from kinlog.errors import KinlogError

ROOT = Path(__file__).resolve().parent.parent
DYNAMICS = ("rnea", "aba", "hd")   # queries a URDF's default gravity applies to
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
    gravity: for named dynamics queries, the gravity vector in the root frame (default (0,0,-9.81) for URDF).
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
    with tempfile.TemporaryDirectory(prefix="kinlog-") as tmp:
        tmp = Path(tmp)
        if len(models) == 1 and models[0].suffix.lower() == ".urdf":
            from translator.urdf import import_urdf
            model_files, robot = _import(models[0], tmp, robot)
            if gravity is None and str(query) in DYNAMICS:
                gravity = (0.0, 0.0, -9.81)
        else:
            model_files = models
        qfile = _query_file(query, tmp, root, outputs, gravity, model_files)
        syn = pipeline.synthesize(model_files, qfile, robot=robot or pipeline.default_robot_name(models),
                                  query=Path(str(query)).name.split(".")[0], context_map=context_map)
        pipeline.write_outputs(syn, target)
    return Solver(target)


def _import(urdf, tmp, robot):
    from translator.urdf import import_urdf
    files = import_urdf(urdf, tmp / "model")
    robot = robot or urdf.stem
    return [f for f in files if "queries" not in Path(f).parts], robot


def _query_file(query, tmp, root, outputs, gravity, model_files):
    q = Path(str(query))
    if q.suffix in (".jsonld", ".json"):
        if not q.exists():
            raise KinlogError(f"{q}: no such query file")
        return q
    if root is None:
        root = _root_frame(model_files)
    return pipeline.write_query(tmp / f"{query}.jsonld", str(query), root=root, outputs=outputs, gravity=gravity)


def _root_frame(model_files):
    """The root frame of a model (a query names it; SHACL requires one), found by the rules."""
    from datalog import engine
    from translator.facts import flatten
    from translator.load import load_models
    facts = flatten(load_models(model_files))
    roots = sorted(r for (r,) in engine.run(facts.text()).get("root"))
    if len(roots) != 1:
        raise KinlogError(f"cannot pick a root frame for gravity: the model has {len(roots)} ({', '.join(roots)})")
    return roots[0]
