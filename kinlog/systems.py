"""Systems of robots in the API and on the command line: instances of robot models, composed into one
model by translator/system.py, usable wherever a model is.

    dual = kinlog.system({"base": "base.urdf",
                          "left": ("gen3.urdf", [0, 0.3, 0.5, 0, 0, 0], "base/mount_left"),
                          "right": ("gen3.urdf", [0, -0.3, 0.5, 0, 0, 0], "base/mount_right"),
                          "box": kinlog.Instance("box.jsonld", pose=[0.6, 0, 0.9, 0, 0, 0], floating=True)},
                         grasps=[("weld", "left/end_effector", "box/left_handle"),
                                 ("weld", "right/end_effector", "box/right_handle")])
    kinlog.synthesize(dual, query="aba")

The instances are listed in the order of the system's joint space; each one's joints in its own
depth-first order, named PREFIX/joint.
"""
import hashlib
import json
from pathlib import Path

from kinlog.base.errors import KinlogError, QueryError
from kinlog.translator import system as tsys
from kinlog.translator.system import Grasp, Mounting, System  # noqa: F401 (re-exported)


class Instance:
    """A robot model under a prefix: model (a URDF, xacro, MJCF file, JSON-LD files or a folder of
    them), pose of its root frame w.r.t. its parent ([x, y, z, roll, pitch, yaw] in m and rad, or a
    4x4 matrix; identity by default), parent "PREFIX/FRAME" (None: the world), floating (a free
    flyer at that pose instead of a rigid mounting: an object to carry, a mobile base)."""

    def __init__(self, model, pose=None, parent=None, floating=False):
        self.model, self.pose, self.parent, self.floating = model, pose, parent, bool(floating)


def _models(model, what):
    items = [model] if isinstance(model, (str, Path)) else list(model)
    out = []
    for m in items:
        p = Path(m).expanduser()
        if p.is_dir():
            found = sorted(p.glob("*.jsonld"))
            if not found:
                raise KinlogError(f"{what}: folder {p} holds no .jsonld model files")
            out += [f.resolve() for f in found]
        elif not p.is_file():
            raise KinlogError(f"{what}: {p}: no such file")
        else:
            out.append(p.resolve())
    if not out:
        raise KinlogError(f"{what}: no model files")
    return tuple(out)


def system(instances, grasps=(), name="system", gravity=(0.0, 0.0, -9.81)):
    """A system of robot instances, usable wherever a model is (kinlog.synthesize(system, query=...)).

    instances: {prefix: model | (model, pose) | (model, pose, parent) | Instance}, in the order of the
        system's joint space (see Instance for model, pose and parent).
    grasps: [(kind, end_effector, object_frame) | (kind, end_effector, object_frame, name) | Grasp]:
        kind "weld" (six constraints: the frames stay together) or "point" (three: their origins do);
        frames "PREFIX/FRAME", each a frame of its instance by name. The grasps close kinematic loops:
        forward dynamics (query aba) gives qdd and each grasp's wrench on the object.
    gravity: in the world's axes (m/s^2)."""
    if not isinstance(instances, dict) or not instances:
        raise KinlogError("kinlog.system: instances is a dict {prefix: model or (model, pose[, parent])}")
    out = []
    for prefix, v in instances.items():
        what = f"instance {prefix!r}"
        if isinstance(v, Instance):
            model, pose, parent, floating = v.model, v.pose, v.parent, v.floating
        elif isinstance(v, tuple):
            if not 1 <= len(v) <= 3:
                raise KinlogError(f"kinlog.system: {what}: expected model, (model, pose) or (model, pose, parent)")
            model, pose, parent, floating = (list(v) + [None, None])[:3] + [False]
        else:
            model, pose, parent, floating = v, None, None, False
        R, p = tsys.pose(pose, f"kinlog.system: {what}: pose")
        if parent is not None and not isinstance(parent, str):
            raise KinlogError(f"kinlog.system: {what}: parent is a frame name 'PREFIX/FRAME', not {parent!r}")
        out.append(tsys.Instance(prefix, _models(model, f"kinlog.system: {what}"), Mounting(parent, R, p, floating),
                                 where=(None, f"kinlog.system: {what}")))
    gs = []
    for k, g in enumerate(grasps or ()):
        if isinstance(g, Grasp):
            gs.append(g)
            continue
        if not isinstance(g, (tuple, list)) or len(g) not in (3, 4):
            raise KinlogError(f"kinlog.system: grasp {k}: expected (kind, end_effector, object_frame[, name])")
        gs.append(Grasp(g[0], g[1], g[2], g[3] if len(g) == 4 else None, where=(None, f"kinlog.system: grasp {k}")))
    spec = System(tuple(out), tuple(gs), name=name, gravity=tuple(float(x) for x in gravity))
    tsys.check(spec)
    return spec


def digest(spec):
    """What a composed system depends on: its instances' files (paths and bytes), mountings, grasps."""
    h = hashlib.sha256(b"kinlog-system-1\0")
    for inst in spec.instances:
        h.update(json.dumps([inst.prefix, [str(m) for m in inst.models], inst.mounting.parent, inst.mounting.R,
                             inst.mounting.p, inst.mounting.floating]).encode())
        for m in inst.models:
            h.update(Path(m).read_bytes() + b"\0")
    h.update(json.dumps([[g.kind, g.end_effector, g.object_frame, tsys.grasp_name(g)] for g in spec.grasps]
                        + [spec.name, list(spec.gravity), spec.iri]).encode())
    return h.hexdigest()


def hooks(context_map=None, package_path=None, mimic=False, xacro_env=False):
    """translator/system.py's view of the pipeline: importers, the root frame, frames by name."""
    from kinlog import pipeline

    def model_files(models, out_dir):
        files, _robot = pipeline.import_models(models, out_dir, package_path=package_path, mimic=mimic,
                                               xacro_env=xacro_env)
        return files
    return tsys.Hooks(model_files=model_files,
                      root_frame=lambda files: pipeline.root_frame(files, context_map),
                      frame_iri=lambda files, name: pipeline.frame_iris(files, [name], context_map)[0],
                      context_map=context_map or {})


def compose(spec, out_dir, context_map=None, package_path=None, mimic=False, xacro_env=False):
    """The system's model files (and their origins, for messages), written into out_dir."""
    return tsys.compose(spec, out_dir, hooks(context_map, package_path, mimic, xacro_env))


def as_system(models, context_map=None, validate=True):
    """The System `models` mean, or None: a System, or one JSON-LD file describing one (kl:System)."""
    if isinstance(models, System):
        return models
    items = [models] if isinstance(models, (str, Path)) else list(models) if isinstance(models, (list, tuple)) else []
    if len(items) == 1 and isinstance(items[0], (str, Path)) and tsys.is_system_file(items[0]):
        return tsys.read_system_file(items[0], context_map, validate)
    return None


def parse_instance(text, floating=False):
    """--instance PREFIX=MODEL[@x,y,z,roll,pitch,yaw][:PARENT] as (prefix, Instance); MODEL a file or a
    folder of JSON-LD files (',' between several files)."""
    what = f"--instance {text}"
    prefix, sep, rest = text.partition("=")
    if not sep or not prefix or not rest:
        raise QueryError(f"{what}: expected PREFIX=MODEL[@x,y,z,roll,pitch,yaw][:PARENT_FRAME]")
    parent = None
    at = rest.rfind("@")
    tail = rest[at + 1:] if at >= 0 else rest
    colon = tail.find(":")
    if colon >= 0:
        parent = tail[colon + 1:]
        rest = rest[:len(rest) - len(tail) + colon]
    model, _sep, pose_text = rest.partition("@") if at >= 0 else (rest, "", "")
    pose = None
    if pose_text:
        try:
            pose = [float(x) for x in pose_text.split(",")]
        except ValueError:
            raise QueryError(f"{what}: the pose is six numbers x,y,z,roll,pitch,yaw (m, rad)") from None
    if not parent and colon >= 0:
        raise QueryError(f"{what}: ':' must be followed by the parent frame PREFIX/FRAME")
    return prefix, Instance(model.split(","), pose, parent, floating)


def parse_grasp(text):
    """--grasp KIND:END_EFFECTOR=OBJECT_FRAME[@NAME] as a grasp tuple."""
    kind, sep, rest = text.partition(":")
    ee, sep2, obj = rest.partition("=")
    if not sep or not sep2 or not ee or not obj:
        raise QueryError(f"--grasp {text}: expected KIND:PREFIX/FRAME=PREFIX/FRAME (KIND weld or point), e.g. "
                         "weld:left/end_effector=box/left_handle")
    obj, _at, name = obj.partition("@")
    return (kind, ee, obj) + ((name,) if name else ())
