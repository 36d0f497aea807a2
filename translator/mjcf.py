"""MJCF (MuJoCo XML) -> JSON-LD, through MuJoCo's own compiler.

    import_mjcf(path, out_dir, base_iri=None) -> [Path, ...]

The file is compiled by `mujoco.MjModel.from_xml_path`, so defaults, classes, includes, angle units,
`ref`, and inertias computed from geoms are exactly MuJoCo's; nothing of MJCF is interpreted here.
The compiled model is then written as translator/urdf.py writes a URDF robot (same IRIs, same
documents and queries), with:

  body B            link rob:link/B (unnamed bodies: body<i>); its frame is MuJoCo's body frame, its
                    inertia body_mass, body_ipos and the principal inertia body_inertia rotated by
                    body_iquat. The world body is the root link (its geoms are fixed: no inertia).
  joint J of B      hinge -> a revolute joint, slide -> a prismatic joint, named as in MuJoCo
                    (unnamed: joint<i>). Its frame (a massless link rob:link/J%3Aframe... named
                    "joint:J") sits at the joint's anchor with the body frame's axes, turned back by
                    `ref`, so that q = MuJoCo's qpos (the body is in its model pose at q = ref). Several
                    joints of one body follow one another as MuJoCo applies them; the body's link
                    hangs off the last joint frame by a fixed pose (a fixed joint "B:weld").
                    kl:reference-position (ref), kl:armature, kl:damping, kl:friction-loss,
                    kl:spring-stiffness, kl:spring-reference are kept as joint parameters (the
                    rigid-body solvers leave them out), kl:lower-limit/kl:upper-limit when limited.
  joint order       every joint (hinge, slide, ball, free) records its MuJoCo index i (m.joint(i)) as
                    kl:joint-index, so the joint arrays are in MuJoCo's joint order (rules/joint_order.lp)
                    and each joint's slices of q and of qd, qdd, tau are at MuJoCo's jnt_qposadr and
                    jnt_dofadr: hinge and slide entries of d.qpos, d.qvel, d.qacc and qfrc pass unchanged.
  a body without joints is welded to its parent (a fixed pose). Several top-level bodies hang off
                    the world.
  site S of B       a frame rob:link/B/site/S at site_pos, site_quat in B's frame.
  frame names       as Pinocchio's MJCF parser names its frames (kl:*-frame-name, urdf.py): a body's
                    frame is its BODY frame B, a joint's frame its JOINT frame J, a site's frame its
                    OP_FRAME S, and the frame of a body without joints also its FIXED_JOINT frame
                    B_fixed; a joint whose anchor is the body's origin has the body's
                    frame. (Pinocchio merges several joints of one body into one composite joint,
                    Composite_<first>; kinlog keeps MuJoCo's joints, each its frame by its name.)
  gravity           the base acceleration -opt.gravity in the world frame (zero when the model
                    disables gravity, <flag gravity="disable"/>).

  free joint J    (MuJoCo: top-level bodies only) a kl:FreeFlyerJoint from the world to the body frame,
                    the origin the world's: q = the body frame's pose in the world (body_pos/body_quat
                    are only MuJoCo's qpos0). Layouts differ (docs/imports.md; tests/test_mjcf_free.py
                    converts): MuJoCo qpos = [x y z, qw qx qy qz], qvel = [linear velocity of the body
                    origin in world axes, angular velocity in body axes], qfrc = [force in world axes,
                    torque in body axes]; kinlog (Pinocchio's free flyer) q = [x y z, qx qy qz qw],
                    qd = [linear, angular] both in body axes, tau = [force, torque] in body axes. With
                    R the body's orientation: v_kinlog = R^T v_mujoco, f_kinlog = R^T f_mujoco, and
                    qdd's linear part R^T a_mujoco - w x v_kinlog (angular parts equal). A solver
                    converts: solver.from_mujoco / solver.to_mujoco (kinlog/mujoco_layout.py).

  ball joint J      a kl:SphericalJoint at the joint's anchor with the body frame's axes (Pinocchio's
                    JointModelSpherical). MuJoCo qpos = [qw qx qy qz], kinlog q = [qx qy qz qw] (reorder);
                    qvel, qacc and qfrc are the same (angular velocity, acceleration and torque in the
                    body's axes). Its armature, damping and springs are not kept (the rigid-body solvers
                    leave them out).

Tendons, equality constraints and actuators are reported in one KinlogWarning
as not modelled. MuJoCo's own compiler errors are passed through with the file.
"""
import math
import warnings
from pathlib import Path

import numpy as np

from kinlog.base.errors import KinlogWarning, ModelError


def _quat_matrix(q):
    w, x, y, z = (float(a) for a in q)
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def _axis_angle(a, t):
    """Rotation by angle t about the unit axis a (Rodrigues), row-major."""
    a = np.asarray(a, float)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return (np.eye(3) + math.sin(t) * K + (1 - math.cos(t)) * K @ K).tolist()


I3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]


def compile_model(path):
    import mujoco
    _check_files(Path(path))
    try:
        return mujoco.MjModel.from_xml_path(str(path))
    except Exception as e:  # noqa: BLE001 - MuJoCo raises ValueError with its compiler's message
        raise ModelError(str(path), None, f"MuJoCo cannot compile it: {str(e).strip()}") from None


def _check_files(main):
    """MuJoCo reads the model, its includes and its assets itself, so each is checked first as
    translator/limits.py reads an input: regular files only, the model's XML (the file and what it
    includes) within KINLOG_MAX_FILE_BYTES; assets (meshes, textures) of any size."""
    import xml.etree.ElementTree as ET
    from kinlog.translator.limits import check_input, read_input
    todo, seen, texts = [main], set(), []
    while todo:
        f = todo.pop()
        if f in seen:
            continue
        seen.add(f)
        try:
            root = ET.fromstring(read_input(f, "MJCF file", referrer=None if f == main else main))
        except ET.ParseError:
            continue                    # MuJoCo's compiler says what is wrong with it
        texts.append((f, root))
        for el in root.iter():
            name = el.get("file")
            if name and el.tag in ("include", "model"):
                todo += [c for c in (f.parent / name, main.parent / name) if c.exists()][:1]
    dirs = {""} | {c.get(k) for _f, root in texts for c in root.iter("compiler")
                   for k in ("assetdir", "meshdir", "texturedir") if c.get(k)}
    for _f, root in texts:
        for el in root.iter():
            name = el.get("file")
            if name and el.tag not in ("include", "model"):
                for c in (main.parent / d / name for d in sorted(dirs)):
                    if c.exists():
                        check_input(c, f"MJCF asset <{el.tag} file='{name}'>", referrer=main, bounded=False)


def read(path, base_iri=None):
    """(name, base, links, joints, root link, base acceleration) for translator/urdf.py's _build."""
    import mujoco
    from kinlog.translator import urdf
    from kinlog.translator.limits import check_imported_joints
    from kinlog.translator.urdf import _enc
    path = Path(path)
    m = compile_model(path)
    check_imported_joints(str(path), m.njnt + m.nbody - 1)      # each body's joints, and its weld
    obj = mujoco.mjtObj

    def name(kind, i, prefix):
        n = mujoco.mj_id2name(m, kind, i)
        return n if n else f"{prefix}{i}"

    robot = Path(path).stem
    model_name = getattr(m, "names", b"")[:].split(b"\0", 1)[0].decode() if hasattr(m, "names") else ""
    robot = model_name or robot
    base = base_iri or f"https://w3id.org/kinlog/robots/{_enc(robot)}/"
    if not base.endswith(("/", "#")):
        base += "/"
    bodies = [name(obj.mjOBJ_BODY, b, "body") for b in range(m.nbody)]
    if len(set(bodies)) != len(bodies):
        raise ModelError(str(path), None, "two bodies have the same name")
    jnames = [name(obj.mjOBJ_JOINT, j, "joint") for j in range(m.njnt)]
    _check_finite(path, m, base, bodies, jnames)
    kinds = {int(mujoco.mjtJoint.mjJNT_HINGE): "revolute", int(mujoco.mjtJoint.mjJNT_SLIDE): "prismatic",
             int(mujoco.mjtJoint.mjJNT_FREE): "free", int(mujoco.mjtJoint.mjJNT_BALL): "ball"}
    for j in range(m.njnt):
        k, b = kinds[int(m.jnt_type[j])], int(m.jnt_bodyid[j])
        # MuJoCo allows free joints on top-level bodies only; kinlog's free flyer must be the body's first
        if k == "free" and (int(m.body_parentid[b]) != 0 or j != int(m.body_jntadr[b])):
            raise ModelError(str(path), base + f"joint/{_enc(jnames[j])}",
                             f"free joint '{jnames[j]}' of body '{bodies[b]}' follows another joint of the "
                             "body; a free joint is supported as the body's first joint under the world")
    links, joints = {}, []
    names = {"site": [name(obj.mjOBJ_SITE, i, "site") for i in range(m.nsite)]}
    links[bodies[0]] = {"name": bodies[0], "inertial": None, "frames": _sites(m, 0, names)}
    for b in range(1, m.nbody):
        B, P = bodies[b], bodies[int(m.body_parentid[b])]
        # MuJoCo: B(q) = T_PB J_1 ... J_n, each joint in the body's current coordinates (hinge: a
        # rotation by q - ref about its anchor; slide: a shift by q - ref). Kept as X = F G: F the
        # current frame (a link), G a constant pose; each joint consumes G into its origin.
        cur, RG, pG = P, np.asarray(_quat_matrix(m.body_quat[b])), np.asarray(m.body_pos[b], float)
        for j in range(int(m.body_jntadr[b]), int(m.body_jntadr[b]) + int(m.body_jntnum[b])):
            k, a = kinds[int(m.jnt_type[j])], np.asarray(_unit(m.jnt_axis[j]))
            ref = float(m.qpos0[m.jnt_qposadr[j]])
            if k == "free":            # q is the body frame's pose in the world: origin identity, no ref
                child = f"joint:{jnames[j]}"
                if child in links or child in bodies:
                    raise ModelError(str(path), None, f"joint '{jnames[j]}': its frame's name '{child}' is taken")
                links[child] = {"name": child, "inertial": None, "frame_names": []}
                joints.append({"name": jnames[j], "type": "floating", "parent": cur, "child": child,
                               "xyz": [0.0, 0.0, 0.0], "R": [list(r) for r in I3], "params": {"joint-index": j}})
                cur, RG, pG = child, np.eye(3), np.zeros(3)
                continue
            if k == "ball":            # origin G Trans(p), q the child's orientation; afterwards G = Trans(-p)
                p = np.asarray(m.jnt_pos[j], float)
                child = f"joint:{jnames[j]}"
                if child in links or child in bodies:
                    raise ModelError(str(path), None, f"joint '{jnames[j]}': its frame's name '{child}' is taken")
                links[child] = {"name": child, "inertial": None, "frame_names": []}
                joints.append({"name": jnames[j], "type": "ball", "parent": cur, "child": child,
                               "xyz": _list(pG + RG @ p), "R": [_list(r) for r in RG], "params": {"joint-index": j}})
                cur, RG, pG = child, np.eye(3), -p
                continue
            if k == "revolute":        # origin G Trans(p) Rot(a, -ref); afterwards G = Trans(-p)
                p = np.asarray(m.jnt_pos[j], float)
                xyz, R = pG + RG @ p, RG @ np.asarray(_axis_angle(a, -ref))
                RG, pG = np.eye(3), -p
            else:                      # origin G Trans(-a ref); afterwards G = identity
                xyz, R = pG - RG @ (a * ref), RG
                RG, pG = np.eye(3), np.zeros(3)
            child = f"joint:{jnames[j]}"
            if child in links or child in bodies:
                raise ModelError(str(path), None, f"joint '{jnames[j]}': its frame's name '{child}' is taken")
            links[child] = {"name": child, "inertial": None, "frame_names": []}
            dof = int(m.jnt_dofadr[j])
            params = {"joint-index": j, "reference-position": ref, "armature": float(m.dof_armature[dof]),
                      "damping": float(m.dof_damping[dof]), "friction-loss": float(m.dof_frictionloss[dof]),
                      "spring-stiffness": float(m.jnt_stiffness[j]),
                      "spring-reference": float(m.qpos_spring[m.jnt_qposadr[j]])}
            limits = {}
            if m.jnt_limited[j]:
                limits = {"lower-limit": float(m.jnt_range[j][0]), "upper-limit": float(m.jnt_range[j][1])}
            joints.append({"name": jnames[j], "type": k, "parent": cur, "child": child, "xyz": _list(xyz),
                           "R": [_list(r) for r in R], "axis": _list(a), "limits": limits, "params": params})
            cur = child
        links[B] = {"name": B, "inertial": _inertial(m, b), "frames": _sites(m, b, names)}
        # a body without joints is welded to its parent: Pinocchio's MJCF parser names the weld <B>_fixed
        welded = [("fixed_joint", f"{B}_fixed")] if int(m.body_jntnum[b]) == 0 else []
        if cur != P and not pG.any() and np.array_equal(RG, np.eye(3)) and "frame_names" not in joints[-1]:
            # the last joint's frame is the body's (its anchor at the body origin): one frame, both names
            joints[-1]["frame_names"] = []
            welded = [("joint", joints[-1]["name"])]
        joints.append({"name": f"{B}:weld", "type": "fixed", "parent": cur, "child": B, "xyz": _list(pG),
                       "R": [_list(r) for r in RG], "frame_names": welded})
    _report_unmodelled(path, m)
    urdf.check_names(path, robot, list(links), [j["name"] for j in joints])
    g = [float(x) for x in m.opt.gravity]
    if m.opt.disableflags & int(mujoco.mjtDisableBit.mjDSBL_GRAVITY):   # <flag gravity="disable"/>
        g = [0.0, 0.0, 0.0]
    return robot, base, links, joints, bodies[0], [-x for x in g]


def _sites(m, b, names):
    """The sites of body b as further frames of its link: MuJoCo's site_pos, site_quat in the body frame,
    named as Pinocchio's MJCF parser names them (OP_FRAME frames)."""
    from kinlog.translator.urdf import _enc
    return [{"iri": f"site/{_enc(names['site'][i])}", "xyz": _list(m.site_pos[i]),
             "R": [_list(r) for r in _quat_matrix(m.site_quat[i])], "frame_names": [("op_frame", names["site"][i])]}
            for i in range(m.nsite) if int(m.site_bodyid[i]) == b]


# The compiled model's numbers the import reads, by element: MuJoCo accepts NaN and Inf in attributes.
_BODY_ARRAYS = ("body_pos", "body_quat", "body_mass", "body_inertia", "body_ipos", "body_iquat")
_JOINT_ARRAYS = ("jnt_pos", "jnt_axis", "jnt_range", "jnt_stiffness")


def _check_finite(path, m, base, bodies, jnames):
    """A ModelError naming the file and the body or joint whose compiled numbers are not finite."""
    from kinlog.translator.urdf import _enc
    for b in range(m.nbody):
        for a in _BODY_ARRAYS:
            if not np.all(np.isfinite(getattr(m, a)[b])):
                raise ModelError(str(path), base + f"link/{_enc(bodies[b])}",
                                 f"body '{bodies[b]}': {a} {_list_text(getattr(m, a)[b])} is not finite (NaN or Inf)")
    for j in range(m.njnt):
        q, d = int(m.jnt_qposadr[j]), int(m.jnt_dofadr[j])
        values = {a: getattr(m, a)[j] for a in _JOINT_ARRAYS}
        values.update(qpos0=m.qpos0[q:q + 1], qpos_spring=m.qpos_spring[q:q + 1], dof_armature=m.dof_armature[d:d + 1],
                      dof_damping=m.dof_damping[d:d + 1], dof_frictionloss=m.dof_frictionloss[d:d + 1])
        for a, v in values.items():
            if not np.all(np.isfinite(v)):
                raise ModelError(str(path), base + f"joint/{_enc(jnames[j])}",
                                 f"joint '{jnames[j]}': {a} {_list_text(v)} is not finite (NaN or Inf)")
    for i in range(m.nsite):           # sites are frames (_sites)
        for a in ("site_pos", "site_quat"):
            if not np.all(np.isfinite(getattr(m, a)[i])):
                import mujoco
                name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_SITE, i) or f"site{i}"
                raise ModelError(str(path), None, f"site '{name}': {a} {_list_text(getattr(m, a)[i])} is not finite "
                                 "(NaN or Inf)")
    if not np.all(np.isfinite(m.opt.gravity)):
        raise ModelError(str(path), None, f"<option gravity> {_list_text(m.opt.gravity)} is not finite (NaN or Inf)")


def _list_text(v):
    return "[" + " ".join(repr(float(x)) for x in np.atleast_1d(v)) + "]"


def _unit(a):
    a = [float(x) for x in a]
    n = math.sqrt(sum(x * x for x in a))
    return [x / n for x in a]


def _list(v):
    return [0.0 if float(x) == 0.0 else float(x) for x in v]


def _inertial(m, b):
    mass = float(m.body_mass[b])
    d = [float(x) for x in m.body_inertia[b]]
    if mass == 0.0 and not any(d):
        return None
    R = np.asarray(_quat_matrix(m.body_iquat[b]))
    I = R @ np.diag(d) @ R.T
    I = (I + I.T) / 2
    vals = {"ixx": I[0, 0], "iyy": I[1, 1], "izz": I[2, 2], "ixy": I[0, 1], "ixz": I[0, 2], "iyz": I[1, 2]}
    return ([float(x) for x in m.body_ipos[b]], [0.0, 0.0, 0.0], mass, {k: float(v) for k, v in vals.items()})


def _report_unmodelled(path, m):
    parts = [f"{n} {what}" for n, what in ((m.ntendon, "tendon(s)"), (m.neq, "equality constraint(s)"),
                                           (m.nu, "actuator(s)")) if n]
    if parts:
        warnings.warn(KinlogWarning(f"{path}: {', '.join(parts)} not modelled (kinlog reads the rigid-body "
                                    "tree; joint torques are the solvers' inputs and outputs)"), stacklevel=3)


def import_mjcf(path, out_dir, base_iri=None):
    """Compile the MJCF file with MuJoCo and write its JSON-LD (and queries) under out_dir."""
    from kinlog.translator import urdf
    name, base, links, joints, root, acc = read(path, base_iri)
    docs = urdf._build(name, base, links, joints, root, base_acceleration=acc)
    return urdf.write_docs(docs, out_dir)
