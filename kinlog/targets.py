"""Robots and queries known to `make <robot>-<query>` and `kinlog list`."""
from dataclasses import dataclass
from pathlib import Path

from kinlog.base.paths import PACKAGE

ROOT = PACKAGE   # the package root: models/, rules/, ... (a checkout or site-packages/kinlog)
QUERY_NAMES = ["fpk", "fvk", "fak", "rnea", "aba"]
WHOLE_BODY = ["crba", "jacobian", "com", "nle", "gravity"]     # named whole-body queries
WHOLE_BODY_ROBOTS = ("ur5", "panda")                           # URDF robots with make targets for them
# Whole-body dynamics (centroidal momentum, Coriolis matrix, energies, impulses): named queries for the
# URDF robots, query files for gen3 (models/queries/); impulse on the contacts each robot has.
DYNAMICS_QUERIES = ["centroidal", "coriolis", "energy"]
IMPULSE_CONTACTS = {
    "ur5": {"tool0": "6d"},
    "panda": {"panda_hand": "6d"},
    "kinova": {"j2s6s200_end_effector": "6d"},
    "solo12": {f: "3d" for f in ("FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT")},
    "talos": {"left_sole_link": "6d", "right_sole_link": "6d"},
}
# Whole-body kinematics of frames (dJ/dt, frame velocity and acceleration derivatives): target name ->
# named query, for the frames each robot's tasks use (tools, feet); gen3 has them in models/queries/.
FRAME_QUERIES = {"jacobian-dot": "jacobian_dot", "frame-velocity-derivatives": "frame_velocity_derivatives",
                 "frame-acceleration-derivatives": "frame_acceleration_derivatives"}
TASK_FRAMES = {
    "ur5": ["tool0"],
    "panda": ["panda_hand_tcp"],
    "kinova": ["j2s6s200_end_effector"],
    "solo12": ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"],
    "talos": ["left_sole_link", "right_sole_link", "gripper_left_base_link", "gripper_right_base_link"],
}
# Legged robots also come with a floating base: make <robot>-ff-<query> (a free flyer from the world to
# the root link, Pinocchio's JointModelFreeFlyer layout).
FLOATING_ROBOTS = ["solo12", "talos"]
FF = "ff-"
# Derivative queries: target name -> named query; URDF robots get their query files from
# pipeline.named_query (the importer writes the five above), gen3 has them in models/queries/.
DERIVATIVE_QUERIES = {"rnea-derivatives": "rnea_derivatives", "aba-derivatives": "aba_derivatives", "minv": "minv"}
# ... and with a floating base for FLOATING_ROBOTS (ff-<name>): the solvers their derivatives are of.
FF_DERIVATIVE_QUERIES = {"rnea-derivatives": "rnea_derivatives", "aba-derivatives": "aba_derivatives"}
FF_QUERIES = {**{q: q for q in QUERY_NAMES}, **FF_DERIVATIVE_QUERIES, **{q: q for q in DYNAMICS_QUERIES},
              "impulse": "impulse", **FRAME_QUERIES}

# URDF robots shipped by example-robot-data (path below its robots/ folder).
URDF_ROBOTS = {
    "ur5": ("ur_description/urdf/ur5_robot.urdf", "Universal Robots UR5, 6-DoF arm"),
    "panda": ("panda_description/urdf/panda.urdf", "Franka Emika Panda, 7-DoF arm with two fingers (tree)"),
    "kinova": ("kinova_description/robots/kinova.urdf", "Kinova Jaco j2s6s200, 6-DoF arm, continuous joints"),
    "solo12": ("solo_description/robots/solo12.urdf", "Solo-12 quadruped (fixed base), 12 joints"),
    "talos": ("talos_data/robots/talos_full_v2.urdf", "PAL Talos humanoid (fixed base), 44-joint tree"),
}


# MJCF robots shipped by dm_control (path below its package folder), read through MuJoCo's compiler.
MJCF_ROBOTS = {
    "acrobot": ("suite/acrobot.xml", "dm_control's acrobot (MJCF through MuJoCo's compiler), 2 hinges"),
}


@dataclass
class Robot:
    name: str
    description: str
    kind: str          # "jsonld", "urdf" or "mjcf"


def example_robot_data():
    import site
    import sys
    for base in site.getsitepackages() + [p for p in sys.path if p.endswith("site-packages")]:
        p = Path(base) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if p.exists():
            return p
    raise FileNotFoundError("example-robot-data's robots folder not found")


def urdf_path(name):
    return example_robot_data() / URDF_ROBOTS[name][0]


def description_path(name):
    """The robot description file (URDF or MJCF) of a robot of URDF_ROBOTS or MJCF_ROBOTS."""
    if name in URDF_ROBOTS:
        return urdf_path(name)
    import importlib.util
    spec = importlib.util.find_spec("dm_control")
    if spec is None or not spec.submodule_search_locations:
        raise FileNotFoundError("dm_control is not installed (pip install dm-control): its MJCF models are needed")
    return Path(list(spec.submodule_search_locations)[0]) / MJCF_ROBOTS[name][0]


# JSON-LD robots in models/<folder>/ with their queries in models/<folder>/queries/.
JSONLD_ROBOTS = {
    "fourbar": "planar four-bar linkage, a closed chain (models/fourbar)",
    "fivebar": "planar five-bar parallel manipulator, a closed chain (models/fivebar)",
}


def robots():
    out = [Robot("gen3", "Kinova Gen3 7-DoF, the project's JSON-LD model (models/kinova-gen3)", "jsonld")]
    out += [Robot(n, d, "jsonld") for n, d in JSONLD_ROBOTS.items()]
    out += [Robot(n, d, "urdf") for n, (_p, d) in URDF_ROBOTS.items()]
    out += [Robot(n, d, "mjcf") for n, (_p, d) in MJCF_ROBOTS.items()]
    return out


def robot_queries(robot):
    """The queries `make <robot>-<query>` offers for a robot."""
    if robot == "gen3":
        return QUERY_NAMES + ["achd"] + list(DERIVATIVE_QUERIES) + WHOLE_BODY + DYNAMICS_QUERIES + ["impulse"] \
            + list(FRAME_QUERIES)
    if robot in JSONLD_ROBOTS:
        return sorted(q.stem for q in (ROOT / "models" / robot / "queries").glob("*.jsonld"))
    return (list(QUERY_NAMES) + list(DERIVATIVE_QUERIES) + (WHOLE_BODY if robot in WHOLE_BODY_ROBOTS else [])
            + (DYNAMICS_QUERIES if robot in URDF_ROBOTS else []) + (["impulse"] if robot in IMPULSE_CONTACTS else [])
            + (list(FRAME_QUERIES) if robot in TASK_FRAMES else [])
            + ([FF + q for q in FF_QUERIES] if robot in FLOATING_ROBOTS else []))


def model_files(robot, workdir):
    """(model files, {query: query file}) for a robot; URDF and MJCF robots are imported into workdir
    first (pipeline.import_models, as the CLI and the API do)."""
    if robot == "gen3":
        return sorted((ROOT / "models" / "kinova-gen3").glob("*.jsonld")), \
            {q.stem: q for q in sorted((ROOT / "models" / "queries").glob("*.jsonld"))}
    if robot in JSONLD_ROBOTS:
        folder = ROOT / "models" / robot
        return sorted(folder.glob("*.jsonld")), {q.stem: q for q in sorted((folder / "queries").glob("*.jsonld"))}
    from kinlog import pipeline
    out = Path(workdir) / "models" / robot
    models, _name = pipeline.import_models([description_path(robot)], out)
    queries = {f.stem.split("-", 1)[1]: f for f in sorted((out / "queries").glob("*.jsonld"))}
    for short, solver in DERIVATIVE_QUERIES.items():
        queries[short] = pipeline.named_query(out / "queries" / f"{robot}-{short}.jsonld", solver, models,
                                              default_gravity=True)
    if robot in WHOLE_BODY_ROBOTS:        # the importer writes the classic set; these are named queries
        for q in WHOLE_BODY:
            queries[q] = pipeline.named_query(out / "queries" / f"{robot}-{q}.jsonld", q, models, default_gravity=True)
    if robot in URDF_ROBOTS:
        for q in DYNAMICS_QUERIES:
            queries[q] = pipeline.named_query(out / "queries" / f"{robot}-{q}.jsonld", q, models, default_gravity=True)
    if robot in IMPULSE_CONTACTS:
        queries["impulse"] = pipeline.named_query(out / "queries" / f"{robot}-impulse.jsonld", "impulse", models,
                                                  contacts=IMPULSE_CONTACTS[robot])
    for short, solver in (FRAME_QUERIES.items() if robot in TASK_FRAMES else ()):
        queries[short] = pipeline.named_query(out / "queries" / f"{robot}-{short}.jsonld", solver, models,
                                              frames=TASK_FRAMES[robot], reference="local")
    return models, queries


def build_target(robot, query, out_dir, proofs=True, policies=None):
    """Everything `make <robot>-<query>` promises: sources, header, library, demo, IR (and proofs);
    policies: {name: value} besides the query file's (e.g. {"specialize": "kernels"})."""
    from kinlog import pipeline
    out_dir = Path(out_dir)
    models, queries = model_files(robot, out_dir.parent)
    if query.startswith(FF) and robot in FLOATING_ROBOTS and query[len(FF):] in FF_QUERIES:
        work = out_dir.parent / "models" / f"{robot}-floating"
        models, world = pipeline.add_floating_base(models, work)
        solver = FF_QUERIES[query[len(FF):]]
        frames = {"frames": TASK_FRAMES[robot], "reference": "local"} if solver in FRAME_QUERIES.values() else {}
        queries = {query: pipeline.named_query(work / "queries" / f"{query}.jsonld", solver, models,
                                               root=world, gravity=(0.0, 0.0, -9.81)
                                               if solver in pipeline.DYNAMICS else None,
                                               contacts=IMPULSE_CONTACTS.get(robot) if solver == "impulse" else None,
                                               **frames)}
    if query not in queries:
        from kinlog.base.errors import QueryError
        raise QueryError(f"robot {robot} has no query '{query}'; it has {', '.join(sorted(queries))}")
    syn = pipeline.synthesize(models, queries[query], robot=robot, query=query, policies=policies)
    # make's targets are build/<target>, kinlog's own folder: replaced even when written before the marker
    own = out_dir.resolve().is_relative_to((ROOT / "build").resolve())
    return pipeline.write_outputs(syn, out_dir, proofs=proofs, force=own), syn


def main(argv=None):
    import sys
    from kinlog.base.errors import KinlogError
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["list"]:
        for r in robots():
            print(" ".join(f"{r.name}-{q}" for q in robot_queries(r.name)))
        return 0
    robot, query, out = argv
    try:
        d, syn = build_target(robot, query, out)
    except (KinlogError, OSError, ValueError) as e:
        print(f"kinlog: error: {e}", file=sys.stderr)
        return 2
    print(f"{d}: {syn.ir['function']} ({len(syn.ir['schedule'])} closures) -- run {d}/{syn.ir['function']}_demo")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
