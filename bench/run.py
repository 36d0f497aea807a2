"""`make bench`: kinlog-generated solvers against Pinocchio (time and instructions per call), and how fast
kinlog synthesizes. Prints a table with PASS/FAIL per target and writes it to build/bench/report.md.
It is a measurement, not a test: it exits 0 whenever it ran, also when a target is missed.

    .venv/bin/python bench/run.py [--quick] [--only solvers|synth] [--cases gen3-rnea,...]

Layout of build/bench/: eigen-pkg/ (Eigen headers, see eigen_include), <case>/ (generated C, case.h,
model.txt, inputs.bin, the two benchmark binaries), trees/ (synthetic N-joint models), report.md.
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
BENCH = ROOT / "bench"
OUT = Path(os.environ.get("BENCH_OUT", ROOT / "build" / "bench")).resolve()   # BENCH_OUT: for parallel runs
PIN_OBJ = ROOT / "build" / "bench" / "pin"     # compiled Pinocchio sides, shared (written atomically)
PY = sys.executable

OPT = os.environ.get("BENCH_OPT", "-O3")          # the same on both sides; never -march=native
CC, CXX = os.environ.get("CC", "gcc"), os.environ.get("CXX", "g++")
N_STATES = 1000

# Targets: (key, description, limit, unit).  Solver limits are kinlog/Pinocchio time ratios.
TARGETS = [
    ("gen3-rnea", "RNEA 7-DoF (Gen3) <= 0.5x Pinocchio", 0.5, "ratio"),
    ("gen3-fpk", "FPK 7-DoF (Gen3) <= 0.5x Pinocchio", 0.5, "ratio"),
    ("gen3-aba", "ABA 7-DoF (Gen3) <= 0.7x Pinocchio", 0.7, "ratio"),
    ("talos-rnea", "RNEA Talos (44 joints) <= 0.7x Pinocchio", 0.7, "ratio"),
    ("gen3-crba", "CRBA 7-DoF (Gen3) <= 0.5x Pinocchio", 0.5, "ratio"),
    ("talos-ff-rnea", "RNEA Talos, free-flyer base <= 0.5x Pinocchio", 0.5, "ratio"),
    ("talos-ff-aba", "ABA Talos, free-flyer base <= 0.6x Pinocchio", 0.6, "ratio"),
    ("gen3-jacobian", "Jacobian of one frame, world, 7-DoF (Gen3) <= 0.5x Pinocchio", 0.5, "ratio"),
    ("gen3-jacobian-dot", "dJ/dt of one frame, local, 7-DoF (Gen3) <= 0.5x computeJointJacobiansTimeVariation + "
     "getFrameJacobianTimeVariation", 0.5, "ratio"),
    ("gen3-aba-cached-solve", "cached-ABA solve part (Gen3) <= 0.5x the full ABA", 0.5, "ratio"),
    ("gen3-rnea-derivatives", "RNEA derivatives 7-DoF (Gen3) <= 0.7x computeRNEADerivatives", 0.7, "ratio"),
    ("gen3-aba-derivatives", "ABA derivatives 7-DoF (Gen3) <= 0.7x computeABADerivatives", 0.7, "ratio"),
    # whole-body dynamics
    ("talos-ff-centroidal", "centroidal Ag, hg, Talos free-flyer base <= 0.5x ccrba", 0.5, "ratio"),
    ("gen3-coriolis", "Coriolis matrix 7-DoF (Gen3) <= 0.5x computeCoriolisMatrix", 0.5, "ratio"),
    ("solo12-ff-impulse", "impulse dynamics Solo-12, free-flyer base, 4 feet <= 0.6x impulseDynamics",
     0.6, "ratio"),
    ("dual-gen3-fd", "closed-chain FD, two Gen3 welded to a box <= 0.5x constraintDynamics", 0.5, "ratio"),
    ("synth-warm", "synthesis Gen3 RNEA warm <= 0.25 s", 0.25, "s"),
    ("synth-cold", "synthesis Gen3 RNEA cold <= 0.6 s", 0.6, "s"),
    ("synth-1000", "synthesis 1000-joint tree <= 5 s (cold)", 5.0, "s"),
    ("synth-1000-other", "synthesis 1000-joint tree <= 5 s (another query, RDF cached)", 5.0, "s"),
    # the validated path users take (kinlog.synthesize defaults), ratios within this run
    ("validated-exponent", "validated cold synthesis growth exponent 100 -> 1000 joints <= 1.1", 1.1, "ratio"),
    ("validated-second-1000", "second query on the same 1000-joint model <= 0.3x the first", 0.3, "ratio"),
]


# Instruction goals against the generated-code peer and Pinocchio (callgrind, -O3 -std=c99, no fast-math).
INSTRUCTION_TARGETS = [
    (f"{c}-vs-peer", f"{c}: instructions <= {lim}x the CasADi-generated C", lim, "ratio")
    for c, lim in [(f"{r}-{q}", 0.8) for r in ("panda9", "ur5", "talos") for q in ("rnea", "crba", "aba")]
    + [("panda9-rnea-derivatives", 1.0), ("panda9-aba-derivatives", 1.0)]
] + [
    (f"{c}-vs-pin-instr", f"{c}: instructions <= {lim}x Pinocchio's", lim, "ratio")
    for c, lim in [(f"{r}-{q}", {"rnea": 0.3, "crba": 0.35, "aba": 0.4}[q]) for r in ("panda9", "ur5", "talos")
                   for q in ("rnea", "crba", "aba")] + [("panda9-rnea-derivatives", 0.6), ("panda9-aba-derivatives", 0.6)]
]


def log(*a):
    print(*a, file=sys.stderr, flush=True)


def run(cmd, **kw):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kw)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed ({r.returncode}):\n{r.stdout[-3000:]}{r.stderr[-3000:]}")
    return r


# --------------------------------------------------------------------------------------------------
# toolchain: Pinocchio from the pin wheel, Eigen headers
# --------------------------------------------------------------------------------------------------

def cmeel_prefix():
    from kinlog.targets import example_robot_data
    return example_robot_data().parent.parent.parent


def eigen_include():
    """Eigen's headers. The pin wheel ships Pinocchio's headers and libraries but not Eigen's (cmeel-eigen
    is only a build extra of eigenpy), so use a system Eigen if there is one, else install the cmeel-eigen
    wheel (3.4.1, the version eigenpy/pin 4.1 are built against) into build/bench/eigen-pkg with pip."""
    pkg = PIN_OBJ.parent / "eigen-pkg" / "cmeel.prefix" / "include" / "eigen3"
    for c in (cmeel_prefix() / "include" / "eigen3", pkg, Path("/usr/include/eigen3")):
        if (c / "Eigen" / "Core").exists():
            return c
    log("bench: installing Eigen headers (cmeel-eigen==3.4.1) into build/bench/eigen-pkg")
    run([PY, "-m", "pip", "install", "-q", "--disable-pip-version-check", "--no-deps", "--target",
         PIN_OBJ.parent / "eigen-pkg", "cmeel-eigen==3.4.1"])
    return pkg


def cxx_flags(pin_lib):
    p = cmeel_prefix()
    f = ["-std=c++17", OPT, "-DNDEBUG", f"-I{p / 'include'}", f"-isystem{eigen_include()}", f"-I{BENCH}",
         "-Wno-deprecated-declarations", "-Wno-ignored-attributes",
         # what pinocchio::pinocchio_headers' CMake target adds (pinocchioTargets.cmake in the wheel)
         "-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30", "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
         "-DBOOST_FUSION_INVOKE_MAX_ARITY=12"]
    if pin_lib:
        f.append("-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION")
    return f


def cxx_libs():
    lib = cmeel_prefix() / "lib"
    return [f"-L{lib}", f"-Wl,-rpath,{lib}", "-lpinocchio_default", ROOT / "build" / "dyn2b" / "libdyn2b.a",
            "-llapack", "-lblas", "-lm"]


# --------------------------------------------------------------------------------------------------
# cases
# --------------------------------------------------------------------------------------------------

def _urdf(name):
    from kinlog.targets import urdf_path
    return urdf_path(name)


def _locked_panda_urdf(dst):
    """panda.urdf with both finger joints turned into fixed joints at q = 0 (kinlog has no joint locking;
    a fixed joint with the same origin is exactly what pin.buildReducedModel(model, fingers, q0=0) builds)."""
    text = _urdf("panda").read_text()
    for j in ("panda_finger_joint1", "panda_finger_joint2"):
        m = re.search(rf'<joint name="{j}" type="prismatic">.*?</joint>', text, re.S)
        body = m.group(0).replace('type="prismatic"', 'type="fixed"')
        body = re.sub(r"\s*<(axis|limit|mimic|dynamics)\b[^>]*/>", "", body)
        text = text.replace(m.group(0), body)
    dst.write_text(text)
    return dst


# A system of robots: the dual-arm case study's (models/dual-arm): base, two Gen3 (JSON-LD;
# Pinocchio's model from tests/data/gen3.urdf, the same parameters), the box on a free flyer, welded.
DUAL_ARM = ROOT / "models" / "dual-arm"
DUAL_PARTS = [("base", DUAL_ARM / "base.urdf", None, False), ("left", ROOT / "tests" / "data" / "gen3.urdf",
              "base/mount_left", False), ("right", ROOT / "tests" / "data" / "gen3.urdf", "base/mount_right", False),
              ("box", DUAL_ARM / "box.urdf", None, True)]
DUAL_GRASPS = [("left/link7", "box/left_handle"), ("right/link7", "box/right_handle")]


def _pin_system():
    """Pinocchio's appendModel of the dual-arm system's parts (names PREFIX/name), in the system's order."""
    import pinocchio as pin
    m = pin.Model()
    for prefix, urdf, parent, floating in DUAL_PARTS:
        part = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer()) if floating else \
            pin.buildModelFromUrdf(str(urdf))
        for j in range(1, part.njoints):
            part.names[j] = f"{prefix}/{part.names[j]}"
        for f in part.frames:
            f.name = f"{prefix}/{f.name}"
        m = pin.appendModel(m, part, 0 if parent is None else m.getFrameId(parent), pin.SE3.Identity())
    return m


def _pin_constraints(model):
    """The welds as bench/pinmodel.hpp's constraint lines: joint 1 the box's handle, joint 2 the arm's link."""
    lines = []
    for ee, obj in DUAL_GRASPS:
        fo, fw = model.frames[model.getFrameId(obj)], model.frames[model.getFrameId(ee)]
        def se3(M):
            return " ".join(repr(float(x)) for x in list(M.rotation.reshape(-1)) + list(M.translation))
        lines.append(f"constraint 6 {fo.parentJoint} {se3(fo.placement)} {fw.parentJoint} {se3(fw.placement)}")
    return lines


def _pin_model(case):
    import pinocchio as pin
    if case.get("system"):
        return _pin_system()
    if case["robot"] == "gen3":
        return pin.buildModelFromUrdf(str(ROOT / "tests" / "data" / "gen3.urdf"))
    if case.get("floating"):
        return pin.buildModelFromUrdf(str(_urdf(case["urdf"])), pin.JointModelFreeFlyer())
    model = pin.buildModelFromUrdf(str(_urdf(case["urdf"])))
    if case.get("lock"):
        ids = [model.getJointId(j) for j in case["lock"]]
        model = pin.buildReducedModel(model, ids, pin.neutral(model))
    return model


def _kinlog_models(case, work):
    """(model files, query file) for kinlog."""
    from kinlog.translator.urdf import import_urdf
    if case.get("system"):
        from kinlog import pipeline, systems
        mdir = work / "model"
        if mdir.exists():
            shutil.rmtree(mdir)
        models, _origins = systems.compose(systems.as_system(DUAL_ARM / "dual-arm.system.jsonld"), mdir)
        return models, pipeline.named_query(work / f"{case['query']}.jsonld", case["query"], models,
                                            default_gravity=True)
    if case["robot"] == "gen3":
        return sorted((ROOT / "models" / "kinova-gen3").glob("*.jsonld")), \
            ROOT / "models" / "queries" / f"{case['query']}.jsonld"
    urdf = _urdf(case["urdf"])
    if case.get("lock"):
        urdf = _locked_panda_urdf(work / "panda_locked.urdf")
    mdir = work / "model"
    if mdir.exists():
        shutil.rmtree(mdir)
    files = import_urdf(urdf, mdir)
    models = [f for f in files if "queries" not in f.parts]
    if case.get("floating"):        # what `make <robot>-ff-<query>` does: a free flyer from the world
        from kinlog import pipeline
        models, world = pipeline.add_floating_base(models, work / "floating")
        return models, pipeline.named_query(work / "floating" / f"ff-{case['query']}.jsonld", case["query"], models,
                                            root=world, gravity=(0.0, 0.0, -9.81), contacts=case.get("contacts"))
    queries = {f.stem.split("-", 1)[1]: f for f in files if "queries" in f.parts}
    if case["query"] in queries:
        return models, queries[case["query"]]
    from kinlog import pipeline           # whole-body and derivative queries: named as the API names them
    return models, pipeline.named_query(work / f"{case['query']}.jsonld", case["query"].replace("-", "_"), models,
                                        default_gravity=True)


CASES = [
    {"name": "gen3-fpk", "robot": "gen3", "query": "fpk", "kind": "FPK",
     "what": "Gen3 FPK (every frame) vs forwardKinematics(q)"},
    {"name": "gen3-fpk-links", "robot": "gen3", "query": "fpk", "kind": "FPK", "links_only": True,
     "what": "Gen3 FPK, only the 7 link poses Pinocchio computes (query pose-of)"},
    {"name": "gen3-rnea", "robot": "gen3", "query": "rnea", "kind": "RNEA", "what": "Gen3 RNEA vs rnea"},
    {"name": "gen3-aba", "robot": "gen3", "query": "aba", "kind": "ABA", "what": "Gen3 ABA vs aba"},
    {"name": "gen3-rnea-derivatives", "robot": "gen3", "query": "rnea-derivatives", "kind": "RNEA_D",
     "what": "Gen3 tau, dtau/dq, dtau/dqd vs computeRNEADerivatives"},
    {"name": "gen3-aba-derivatives", "robot": "gen3", "query": "aba-derivatives", "kind": "ABA_D",
     "what": "Gen3 qdd, dqdd/dq, dqdd/dqd, Minv vs computeABADerivatives"},
    {"name": "panda7-fpk", "robot": "panda7", "urdf": "panda", "query": "fpk", "kind": "FPK",
     "lock": ["panda_finger_joint1", "panda_finger_joint2"], "what": "Panda, fingers locked, FPK"},
    {"name": "panda7-fpk-links", "robot": "panda7", "urdf": "panda", "query": "fpk", "kind": "FPK", "links_only": True,
     "lock": ["panda_finger_joint1", "panda_finger_joint2"], "what": "Panda, fingers locked, FPK of the 7 link poses"},
    {"name": "panda7-rnea", "robot": "panda7", "urdf": "panda", "query": "rnea", "kind": "RNEA",
     "lock": ["panda_finger_joint1", "panda_finger_joint2"], "what": "Panda, fingers locked, RNEA"},
    {"name": "panda9-rnea", "robot": "panda", "urdf": "panda", "query": "rnea", "kind": "RNEA",
     "what": "Panda full (9 joints incl. fingers) RNEA"},
    {"name": "talos-rnea", "robot": "talos", "urdf": "talos", "query": "rnea", "kind": "RNEA",
     "what": "Talos full v2 (44 joints) RNEA"},
    {"name": "talos-ff-rnea", "robot": "talos", "urdf": "talos", "query": "rnea", "kind": "RNEA", "floating": True,
     "what": "Talos full v2, free-flyer base (44 joints + 6) RNEA"},
    {"name": "talos-ff-aba", "robot": "talos", "urdf": "talos", "query": "aba", "kind": "ABA", "floating": True,
     "what": "Talos full v2, free-flyer base (44 joints + 6) ABA"},
    {"name": "kinova-fpk-links", "robot": "kinova", "urdf": "kinova", "query": "fpk", "kind": "FPK", "links_only": True,
     "what": "Kinova Jaco (3 continuous joints: q holds cos, sin) FPK of the 6 link poses"},
    {"name": "kinova-rnea", "robot": "kinova", "urdf": "kinova", "query": "rnea", "kind": "RNEA",
     "what": "Kinova Jaco (3 continuous joints) RNEA"},
    {"name": "gen3-crba", "robot": "gen3", "query": "crba", "kind": "CRBA", "what": "Gen3 CRBA vs crba (M full)"},
    {"name": "gen3-jacobian", "robot": "gen3", "query": "jacobian", "kind": "JAC",
     "what": "Gen3 Jacobian of link7, world, vs computeFrameJacobian(WORLD)"},
    {"name": "talos-ff-centroidal", "robot": "talos", "urdf": "talos", "query": "centroidal", "kind": "CENTROIDAL",
     "floating": True, "what": "Talos full v2, free-flyer base, Ag and hg vs ccrba"},
    {"name": "gen3-coriolis", "robot": "gen3", "query": "coriolis", "kind": "CORIOLIS",
     "what": "Gen3 Coriolis matrix vs computeCoriolisMatrix"},
    {"name": "solo12-ff-impulse", "robot": "solo12", "urdf": "solo12", "query": "impulse", "kind": "IMPULSE",
     "floating": True, "contacts": {f: "3d" for f in ("FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT")},
     "what": "Solo-12, free-flyer base, 4 feet in 3D contact, r = 0.5, vs impulseDynamics"},
    {"name": "gen3-jacobian-dot", "robot": "gen3", "query": "jacobian-dot", "kind": "JDOT",
     "what": "Gen3 dJ/dt of link7, local, vs computeJointJacobiansTimeVariation + getFrameJacobianTimeVariation(LOCAL)"},
    {"name": "dual-gen3-fd", "robot": "dual_gen3", "system": True, "query": "aba", "kind": "CDYN",
     "what": "two Gen3 welded to a box: 14 joints + the box's free flyer, 12 constraints, vs constraintDynamics"},
]
# The generated-code peer (bench/peer.py): fixed-base RNEA, CRBA and ABA on Panda, UR5 and Talos, and the
# derivatives on the Panda, each against CasADi's C of the same Pinocchio algorithm as well.
for _robot, _urdf_name, _what in (("panda", "panda", "Panda full (9 joints incl. fingers)"),
                                  ("ur5", "ur5", "UR5 (6 joints)"), ("talos", "talos", "Talos full v2 (44 joints)")):
    for _q, _kind in (("rnea", "RNEA"), ("crba", "CRBA"), ("aba", "ABA")):
        _name = f"{'panda9' if _robot == 'panda' else _robot}-{_q}"
        _case = next((c for c in CASES if c["name"] == _name), None)
        if _case is None:
            _case = {"name": _name, "robot": _robot, "urdf": _urdf_name, "query": _q, "kind": _kind,
                     "what": f"{_what} {_q.upper()}"}
            CASES.append(_case)
        _case["peer"] = _q
for _q, _kind in (("rnea-derivatives", "RNEA_D"), ("aba-derivatives", "ABA_D")):
    CASES.append({"name": f"panda9-{_q}", "robot": "panda", "urdf": "panda", "query": _q, "kind": _kind,
                  "peer": _q.replace("-", "_"), "what": f"Panda full (9 joints) {_q} vs Pinocchio's and "
                                                        "CasADi's jacobian of its graph"})


def dump_pin_model(model, path):
    lines = [f"{model.njoints} " + " ".join(repr(float(x)) for x in model.gravity.linear)]
    for j in range(1, model.njoints):
        jm = model.joints[j]
        t = jm.shortname()
        ax = [0.0, 0.0, 0.0]
        if "Unaligned" in t:
            ax = list(jm.extract().axis)
        M, I = model.jointPlacements[j], model.inertias[j]
        nums = ax + list(M.rotation.reshape(-1)) + list(M.translation) + [I.mass] + list(I.lever) + \
            list(I.inertia.reshape(-1))
        lines.append(f"{model.names[j]} {t} {model.parents[j]} " + " ".join(repr(float(x)) for x in nums))
    path.write_text("\n".join(lines) + "\n")


# the driver's three arrays as the solver's inputs: the third is qdd for RNEA/FAK and tau for ABA; the impulse
# case's restitution coefficient is case.h's constant
KL_ARGS = {"tau": "qdd", "r_coeff": "KL_R_COEFF"}


def _dump_contacts(model, contacts, path):
    """The impulse case's contacts for Pinocchio's side: per line 3|6, the frame's joint, its placement."""
    lines = []
    for name, kind in contacts.items():
        f = model.frames[model.getFrameId(name)]
        M = f.placement
        lines.append(f"{kind[0]} {f.parentJoint} " + " ".join(repr(float(x)) for x in
                                                           list(M.rotation.reshape(-1)) + list(M.translation)))
    path.write_text("\n".join(lines) + "\n")


def _child_link(model, j):
    import pinocchio as pin
    for f in model.frames:
        if f.parentJoint == j and f.type == pin.FrameType.BODY:
            return f.name
    raise RuntimeError(f"no body frame for joint {model.names[j]}")


def prepare_case(case):
    """Synthesize the kinlog solver (C only), dump the Pinocchio model, write inputs and case.h.
    Returns the case directory, or raises SkipCase."""
    from kinlog import pipeline
    d = OUT / case["name"]
    d.mkdir(parents=True, exist_ok=True)
    models, qfile = _kinlog_models(case, d)
    # Validation does not change the generated code; it is timed separately (synthesis speed).
    t0 = time.perf_counter()
    syn = pipeline.synthesize(models, qfile, robot=case["robot"], query=case["query"], validate_models=False)
    case["synth_s"] = time.perf_counter() - t0
    model = _pin_model(case)
    if case.get("links_only"):
        # the same query with pose-of = the child link of every Pinocchio joint: the work of forwardKinematics
        iris = []
        for j in range(1, model.njoints):
            link = re.sub(r"[^A-Za-z0-9_]", "_", _child_link(model, j))      # as kinlog names outputs
            var = syn.ir["variables"][_pose_output(list(syn.ir["variables"]), link)]
            iris.append(re.match(r'pose\("(.*)"\)', var["term"]).group(1))
        doc = json.loads(Path(qfile).read_text())
        node = next(n for n in doc["@graph"] if n.get("@type") == "Query")
        node["pose-of"] = iris
        qfile = d / "query-links.jsonld"
        qfile.write_text(json.dumps(doc, indent=1))
        syn = pipeline.synthesize(models, qfile, robot=case["robot"], query="fpk_links", validate_models=False)
    gen = d / "gen"
    pipeline.write_outputs(syn, gen, compile_lib=False, force=True)     # the bench's own folders under build/bench
    itf = json.loads((gen / "interface.json").read_text())
    if itf["out_size"] == 0:
        raise SkipCase(f"kinlog's {case['query']} solver has no outputs yet (empty {itf['function']}_out: "
                       f"{len(syn.ir['schedule'])} closures) -- nothing to time")
    dump_pin_model(model, d / "model.txt")
    if case.get("system"):
        with open(d / "model.txt", "a") as f:
            f.write("\n".join(_pin_constraints(model)) + "\n")

    # joint correspondence
    pin_names = [model.names[j] for j in range(1, model.njoints)]
    if sorted(pin_names) != sorted(itf["joints"]):
        raise SkipCase(f"joints differ: kinlog {itf['joints']} vs Pinocchio {pin_names}")
    # velocity entry of Pinocchio's v -> kinlog's (each joint's nv entries; equal orders give the identity)
    nv_of = {model.names[j]: model.joints[j].nv for j in range(1, model.njoints)}
    kv = np.cumsum([0] + [nv_of[n] for n in itf["joints"]])
    perm = [int(kv[itf["joints"].index(model.names[j])]) + k for j in range(1, model.njoints)
            for k in range(model.joints[j].nv)]
    outs = {o["name"]: o for o in itf["outputs"]}
    glue = [f'#define CASE_NAME "{case["name"]}"', "#define KIND_FPK 1", "#define KIND_RNEA 2", "#define KIND_ABA 3",
            "#define KIND_RNEA_D 4", "#define KIND_ABA_D 5", "#define KIND_CRBA 6", "#define KIND_JAC 7",
            "#define KIND_CENTROIDAL 8", "#define KIND_CORIOLIS 9", "#define KIND_IMPULSE 10",
            "#define KIND_JDOT 11", "#define KIND_CDYN 12",
            # the impulse case's restitution coefficient: Pinocchio's side uses BENCH_R_COEFF (pin_side.h)
            "static const double KL_R_COEFF[1] = {0.5};",
            f"#define CASE_KIND KIND_{case['kind']}", f'extern "C" {{', f'#include "{itf["function"]}.h"', "}",
            f"typedef {itf['function']}_out kl_out;",
            "static inline void kl_call(const double* q, const double* qd, const double* qdd, kl_out* o)",
            "{", "    (void)q; (void)qd; (void)qdd;",
            f"    {itf['function']}({', '.join(KL_ARGS.get(i['name'], i['name']) for i in itf['inputs'])}, o);",
            "}",
            f"static const int PERM[] = {{{', '.join(map(str, perm))}}};"]
    if case["kind"] == "FPK":
        offs = []
        for j in range(1, model.njoints):
            link = re.sub(r"[^A-Za-z0-9_]", "_", _child_link(model, j))      # as kinlog names outputs
            offs.append(outs[_pose_output(list(outs), link)]["offset"])
        glue.append(f"static const int POSE_OFF[] = {{{', '.join(map(str, offs))}}};")
        glue.append("#define OUT_OFF 0")
    elif case["kind"] in ("CRBA", "JAC", "JDOT"):
        (key,) = [n for n, o in outs.items() if o["quantity"] in ("joint_space_inertia", "jacobian", "jacobian_dot")]
        glue.append(f"#define OUT_OFF {outs[key]['offset']}")
    elif case["kind"] == "CENTROIDAL":
        glue += [f"#define OUT_OFF {outs['Ag']['offset']}", f"#define HG_OFF {outs['hg']['offset']}"]
    elif case["kind"] == "CORIOLIS":
        glue.append(f"#define OUT_OFF {outs['C']['offset']}")
    elif case["kind"] == "IMPULSE":
        glue += [f"#define OUT_OFF {outs['dq_after']['offset']}", f"#define IMPULSE_OFF {outs['impulse_c']['offset']}",
                 f"#define IMPULSE_ROWS {outs['impulse_c']['size']}"]
        _dump_contacts(model, case["contacts"], d / "model.txt.contacts")
    else:
        key = "tau" if case["kind"] in ("RNEA", "RNEA_D") else "qdd"
        glue.append(f"#define OUT_OFF {outs[key]['offset']}")
        if case["kind"] in ("RNEA_D", "ABA_D"):
            dx, dv = ("dtau_dq", "dtau_dqd") if case["kind"] == "RNEA_D" else ("dqdd_dq", "dqdd_dqd")
            glue += [f"#define DX_OFF {outs[dx]['offset']}", f"#define DV_OFF {outs[dv]['offset']}"]
    if case.get("peer"):
        glue += _peer_glue(case, d, model)
    (d / "case.h").write_text("\n".join(glue) + "\n")

    # identical random states for both sides (kinlog joint order / Pinocchio's q, v order)
    rng = np.random.default_rng(8)
    nk, nkq = itf.get("nv", len(itf["joints"])), itf.get("nq", len(itf["joints"]))
    kqd, kqdd = rng.uniform(-2, 2, (N_STATES, nk)), rng.uniform(-5, 5, (N_STATES, nk))
    if case.get("system"):       # the system's order is Pinocchio's appendModel order: the same q layout
        if perm != list(range(nk)):
            raise SkipCase("the system's joint order must be Pinocchio's appendModel order")
        kq = rng.uniform(-np.pi, np.pi, (N_STATES, nkq))
        for j in range(1, model.njoints):
            jm = model.joints[j]
            if jm.nq == 7:      # a free flyer: position within a metre, a unit quaternion
                kq[:, jm.idx_q:jm.idx_q + 3] = rng.uniform(-1, 1, (N_STATES, 3))
                kq[:, jm.idx_q + 3:jm.idx_q + 7] /= np.linalg.norm(kq[:, jm.idx_q + 3:jm.idx_q + 7], axis=1,
                                                                   keepdims=True)
        pq = kq.copy()
    elif case.get("floating"):     # kinlog's q is Pinocchio's free-flyer q: [x y z, qx qy qz qw, joints]
        kq = rng.uniform(-np.pi, np.pi, (N_STATES, nkq))
        kq[:, 3:7] /= np.linalg.norm(kq[:, 3:7], axis=1, keepdims=True)
        if perm != list(range(nk)):
            raise SkipCase("floating-base case needs kinlog's joint order to be Pinocchio's")
        pq = kq.copy()
    else:   # Pinocchio's q (continuous joints: cos, sin of an angle), in kinlog's q joint by joint
        x = rng.uniform(-np.pi, np.pi, (N_STATES, nk))
        pq, kq = np.empty((N_STATES, model.nq)), np.empty((N_STATES, nkq))
        at = {j["joint"]: j for j in itf["layout"]}
        for j in range(1, model.njoints):
            jm, k = model.joints[j], at[model.names[j]]
            a = x[:, k["idx_v"]]
            pq[:, jm.idx_q:jm.idx_q + jm.nq] = np.stack([np.cos(a), np.sin(a)], 1) if jm.nq == 2 else a[:, None]
            kq[:, k["idx_q"]:k["idx_q"] + k["nq"]] = pq[:, jm.idx_q:jm.idx_q + jm.nq]
    pv, pa = kqd[:, perm], kqdd[:, perm]
    with open(d / "inputs.bin", "wb") as f:
        f.write(np.array([N_STATES, nkq, nk, model.nq, model.nv], dtype=np.int32).tobytes())
        for a in (kq, kqd, kqdd, pq, pv, pa):
            f.write(np.ascontiguousarray(a, dtype=np.float64).tobytes())
    case["fn"], case["nj"], case["closures"] = itf["function"], nk, len(syn.ir["schedule"])
    case["dir"] = d
    return d


def _pose_output(names, link):
    """The pose output of a link: pose_<link> (the frame's name), or pose_<link>_root (a JSON-LD model's
    frame IRI)."""
    cands = [n for n in names if n in (f"pose_{link}", f"pose_{link}_root")] or \
        [n for n in names if n.endswith(f"_{link}_root") and n.startswith("pose_")]
    if not cands:
        raise SkipCase(f"no kinlog pose output for link {link}")
    return min(cands, key=len)


class SkipCase(Exception):
    pass


def _peer_glue(case, d, model):
    """CasADi's C of the case's algorithm (bench/peer.py) in <case>/peer, and the driver's glue for it."""
    sys.path.insert(0, str(BENCH))
    import peer
    if case["robot"] == "gen3":
        urdf = ROOT / "tests" / "data" / "gen3.urdf"
    elif case.get("lock"):
        urdf = d / "panda_locked.urdf"
    else:
        urdf = _urdf(case["urdf"])
    info = peer.generate(PIN_OBJ.parent, urdf, case["peer"], d / "peer")
    pin_names = [model.names[j] for j in range(1, model.njoints)]
    if info["joints"] != pin_names or (info["nq"], info["nv"]) != (model.nq, model.nv):
        raise SkipCase(f"the peer's joints {info['joints']} are not Pinocchio's {pin_names}")
    case["peer_info"] = info
    return peer.glue(info)


KIND_NUM = {"FPK": 1, "RNEA": 2, "ABA": 3, "RNEA_D": 4, "ABA_D": 5, "CRBA": 6, "JAC": 7, "CENTROIDAL": 8,
            "CORIOLIS": 9, "IMPULSE": 10, "JDOT": 11, "CDYN": 12}
PIN_SYMBOL = {"FPK": "forwardKinematics", "RNEA": "rnea", "ABA": "aba", "RNEA_D": "computeRNEADerivatives",
              "ABA_D": "computeABADerivatives", "CRBA": "crba", "JAC": "computeFrameJacobian", "CENTROIDAL": "ccrba",
              "CORIOLIS": "computeCoriolisMatrix", "IMPULSE": "impulseDynamics",
              "JDOT": "computeJointJacobiansTimeVariation", "CDYN": "constraintDynamics"}


def pin_side_object(kind, mode):
    """bench/pin_side.cpp compiled for one algorithm and mode (cached: Pinocchio's headers take ~1 min)."""
    obj = PIN_OBJ / f"pin_side_{kind.lower()}_{mode}.o"
    srcs = [BENCH / "pin_side.cpp", BENCH / "pin_side.h", BENCH / "pinmodel.hpp"]
    cmd = [CXX, *cxx_flags(mode == "lib"), f"-DPIN_KIND={KIND_NUM[kind]}", f'-DPIN_MODE_STR="{mode}"', "-c",
           BENCH / "pin_side.cpp", "-o"]
    stamp = obj.with_suffix(".cmd")
    if obj.exists() and obj.stat().st_mtime > max(p.stat().st_mtime for p in srcs) and stamp.exists() \
            and stamp.read_text() == " ".join(map(str, cmd)):
        return obj
    obj.parent.mkdir(parents=True, exist_ok=True)
    log(f"bench: compiling Pinocchio side {kind} ({mode})")
    tmp = obj.with_suffix(f".tmp{os.getpid()}.o")
    run([*cmd, tmp])
    os.replace(tmp, obj)
    tmp_stamp = stamp.with_suffix(f".tmp{os.getpid()}")
    tmp_stamp.write_text(" ".join(map(str, cmd)))
    os.replace(tmp_stamp, stamp)
    return obj


def build_case(case):
    d, fn = case["dir"], case["fn"]
    inc = ROOT / "dyn2b" / "include"
    run(["make", "-s", "-C", ROOT, "-f", "dyn2b/dyn2b.mk", "dyn2b"])
    obj = d / f"{fn}.o"
    t0 = time.perf_counter()
    run([CC, "-std=c99", OPT, "-Wall", "-Wextra", "-fPIC", f"-I{inc}", f"-I{d / 'gen'}", "-c", d / "gen" / f"{fn}.c",
         "-o", obj])
    case["compile_s"] = time.perf_counter() - t0
    objs = [obj]
    if case.get("peer"):        # the peer's C compiled exactly as kinlog's
        peer_obj = d / "peer" / "peer_fn.o"
        t0 = time.perf_counter()
        run([CC, "-std=c99", OPT, "-fPIC", "-c", d / "peer" / "peer_fn.c", "-o", peer_obj])
        case["peer_compile_s"] = time.perf_counter() - t0
        objs.append(peer_obj)
    drv = d / "driver.o"
    run([CXX, "-std=c++17", OPT, f"-I{BENCH}", f"-I{d / 'gen'}", f"-I{d / 'peer'}", "-include", d / "case.h", "-c",
         BENCH / "driver.cpp", "-o", drv])
    for mode in ("lib", "hdr"):
        exe = d / f"bench_{mode}"
        run([CXX, drv, *objs, pin_side_object(case["kind"], mode), "-o", exe, *cxx_libs()])
        case[f"exe_{mode}"] = exe
    # does the "lib" binary really call the wheel's instantiation?  (undefined symbol -> libpinocchio_default)
    und = run(["nm", "-C", "-u", case["exe_lib"]]).stdout
    case["lib_calls_wheel"] = f"pinocchio::impl::{PIN_SYMBOL[case['kind']]}<" in und \
        or f"pinocchio::{PIN_SYMBOL[case['kind']]}<" in und


def time_case(case, quick):
    B, R = (31, 3) if quick else (101, 5)
    res = {}
    for mode in ("lib", "hdr"):
        out = run([case[f"exe_{mode}"], case["dir"] / "model.txt", case["dir"] / "inputs.bin", "time", B, R]).stdout
        res[mode] = json.loads(out.strip().splitlines()[-1])
    return res


def check_case(case):
    r = subprocess.run([str(case["exe_hdr"]), case["dir"] / "model.txt", case["dir"] / "inputs.bin", "check"],
                       capture_output=True, text=True)
    line = json.loads(r.stdout.strip().splitlines()[-1])
    r2 = subprocess.run([str(case["exe_lib"]), case["dir"] / "model.txt", case["dir"] / "inputs.bin", "check"],
                        capture_output=True, text=True)
    line2 = json.loads(r2.stdout.strip().splitlines()[-1])
    line["max_rel_err"] = max(line["max_rel_err"], line2["max_rel_err"])
    line["peer_max_rel_err"] = max(line["peer_max_rel_err"], line2["peer_max_rel_err"])
    line["check"] = "ok" if line["check"] == line2["check"] == "ok" else "MISMATCH"
    return line


def callgrind(case, n=2000):
    """Instructions per call: callgrind on N calls of one function, minus N calls of an empty function
    with the same arguments (loop, call, model load and input reading cancel), divided by N."""
    if shutil.which("valgrind") is None:
        return None
    out = {}
    whos = [("empty", case["exe_hdr"]), ("kinlog", case["exe_hdr"]), ("pin_hdr", case["exe_hdr"]),
            ("pin_lib", case["exe_lib"]), ("empty_lib", case["exe_lib"])]
    if case.get("peer"):
        whos.append(("peer", case["exe_hdr"]))
    for who, exe in whos:
        callee = {"pin_hdr": "pin", "pin_lib": "pin", "empty_lib": "empty"}.get(who, who)
        with tempfile.TemporaryDirectory() as tmp:
            cg = Path(tmp) / "cg.out"
            r = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={cg}",
                                str(exe), case["dir"] / "model.txt", case["dir"] / "inputs.bin", "count", callee,
                                str(n)], capture_output=True, text=True)
            m = re.search(r"Collected : (\d+)", r.stderr)
            if not m:
                return None
            out[who] = int(m.group(1))
    res = {"kinlog": (out["kinlog"] - out["empty"]) / n, "pin_hdr": (out["pin_hdr"] - out["empty"]) / n,
           "pin_lib": (out["pin_lib"] - out["empty_lib"]) / n}
    if "peer" in out:
        res["peer"] = (out["peer"] - out["empty"]) / n
    return res


def bench_solvers(args):
    rows, notes = [], []
    cases = [c for c in CASES if not args.cases or c["name"] in args.cases.split(",")]
    for case in cases:
        log(f"bench: {case['name']}: synthesize, build")
        try:
            prepare_case(case)
            build_case(case)
        except SkipCase as e:
            notes.append(f"{case['name']}: skipped -- {e}")
            rows.append({"case": case["name"], "what": case["what"], "skipped": str(e)})
            continue
        chk = check_case(case)
        row = {"case": case["name"], "what": case["what"], "nj": case["nj"], "closures": case["closures"],
               "check": chk["check"], "max_rel_err": chk["max_rel_err"], "lib_calls_wheel": case["lib_calls_wheel"]}
        row["synth_s"], row["compile_s"] = case.get("synth_s"), case.get("compile_s")
        if case.get("peer"):
            row["peer_max_rel_err"] = chk["peer_max_rel_err"]
            row["peer_compile_s"] = case["peer_compile_s"]
            row["peer_trace_s"] = case["peer_info"]["trace_s"]
            row["peer_generate_s"] = case["peer_info"]["generate_s"]
        if chk["check"] != "ok":
            notes.append(f"{case['name']}: kinlog and Pinocchio DISAGREE (max rel. error {chk['max_rel_err']:.2e});"
                         " not timed")
            rows.append(row)
            continue
        log(f"bench: {case['name']}: timing")
        t = time_case(case, args.quick)
        row["kinlog_ns"] = min(t["hdr"]["kinlog_ns"], t["lib"]["kinlog_ns"])
        row["pin_hdr_ns"] = t["hdr"]["pin_ns"]
        row["pin_lib_ns"] = t["lib"]["pin_ns"]
        best = min(("hdr", "lib"), key=lambda m: t[m]["pin_ns"])
        row["ratio"] = t[best]["ratio"]            # median of per-batch kinlog/Pinocchio (interleaved)
        row["ratio_min"] = min(t["hdr"]["kinlog_min_ns"], t["lib"]["kinlog_min_ns"]) / \
            min(t["hdr"]["pin_min_ns"], t["lib"]["pin_min_ns"])
        row["empty_ns"] = t["hdr"]["empty_ns"]
        if case.get("peer"):        # the peer in the same interleaved batches as kinlog (both builds)
            row["peer_ns"] = min(t["hdr"]["peer_ns"], t["lib"]["peer_ns"])
            row["peer_ratio"] = t["hdr"]["peer_ratio"]
            row["peer_ratio_min"] = min(t["hdr"]["kinlog_min_ns"], t["lib"]["kinlog_min_ns"]) / \
                min(t["hdr"]["peer_min_ns"], t["lib"]["peer_min_ns"])
        row["spread"] = t
        if not args.no_callgrind:
            log(f"bench: {case['name']}: callgrind")
            row["ir"] = callgrind(case, 500 if args.quick else 2000)
        rows.append(row)
    return rows, notes


def bench_policies(quick):
    """Gen3 ABA with articulated_inertia=cached, its solve part alone (one update, then new qd
    and tau) against the full default ABA, both generated C at OPT, in one process (bench/policy_driver.c)."""
    from kinlog import pipeline
    from kinlog.base.paths import DYN2B_INCLUDE as DYN2B_INC
    d = OUT / "policies"
    d.mkdir(parents=True, exist_ok=True)
    models = sorted((ROOT / "models" / "kinova-gen3").glob("*.jsonld"))
    query = ROOT / "models" / "queries" / "aba.jsonld"
    srcs = []
    for name, policies in (("aba", None), ("aba_cached", {"articulated_inertia": "cached"})):
        syn = pipeline.synthesize(models, query, robot="gen3", query=name, validate_models=False, policies=policies)
        pipeline.write_outputs(syn, d / name, compile_lib=False, force=True)
        srcs.append(d / name / f"gen3_{name}.c")
    exe = d / "policy_bench"
    run([CC, "-std=c99", OPT, "-Wall", "-Wextra", f"-I{DYN2B_INC}", *[f"-I{s.parent}" for s in srcs],
         BENCH / "policy_driver.c", *srcs, "-o", exe, "-lm"])
    out = json.loads(run([exe, 21 if quick else 101]).stdout.strip().splitlines()[-1])
    return [{"case": "gen3-aba-cached-solve", **out}]


FRAME_QUERIES = {"fvk": ("qd", 0), "fak": ("qdd", 0), "rnea": ("qdd", 1), "aba": ("tau", 1)}


def bench_frames(quick):
    """Gen3 FVK, FAK, RNEA and ABA under the policies frame: body (the default) and frame: root,
    generated C at OPT, both in one process per query (bench/frame_driver.c)."""
    from kinlog import pipeline
    from kinlog.base.paths import DYN2B_INCLUDE as DYN2B_INC
    rows = []
    models = sorted((ROOT / "models" / "kinova-gen3").glob("*.jsonld"))
    for query, (third, same) in FRAME_QUERIES.items():
        d = OUT / "frames" / query
        d.mkdir(parents=True, exist_ok=True)
        srcs, call = [], {}
        for frame in ("body", "root"):
            name = f"{query}_{frame}"
            syn = pipeline.synthesize(models, ROOT / "models" / "queries" / f"{query}.jsonld", robot="gen3",
                                      query=name, validate_models=False, policies={"frame": frame})
            pipeline.write_outputs(syn, d / name, compile_lib=False, force=True)
            srcs.append(d / name / f"gen3_{name}.c")
            args = "q[k], qd[k]" + (", x[k]" if query != "fvk" else "")
            call[frame] = (f"gen3_{name}", args)
        lines = [f'#include "gen3_{query}_{f}.h"' for f in ("body", "root")] + ["#define NJ 7"]
        for f in ("body", "root"):
            fn, args = call[f]
            lines += [f"#define CALL_{f.upper()}(k, o) {fn}({args}, &(o))", f"#define OUT_{f.upper()} {fn}_out"]
        lines.append(f"#define SAME_RESULT {same}")
        (d / "frame_bench.h").write_text("\n".join(lines) + "\n")
        exe = d / "frame_bench"
        run([CC, "-std=c99", OPT, "-Wall", "-Wextra", f"-I{DYN2B_INC}", f"-I{d}", *[f"-I{s.parent}" for s in srcs],
             BENCH / "frame_driver.c", *srcs, "-o", exe, "-lm"])
        out = json.loads(run([exe, 21 if quick else 101]).stdout.strip().splitlines()[-1])
        rows.append({"case": f"gen3-{query}-frame", "query": query, **out})
    return rows


# --------------------------------------------------------------------------------------------------
# synthesis speed
# --------------------------------------------------------------------------------------------------

def _user_env(**extra):
    """The environment of a timed synthesis: this one, but with Python writing its bytecode caches as
    it does for users (a sandbox's PYTHONDONTWRITEBYTECODE=1 recompiles kinlog's sources in every
    process, ~0.12 s of each Gen3 synthesis)."""
    env = dict(os.environ, **extra)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def _synth_cli(cache, out, models, query, extra=()):
    env = _user_env(KINLOG_CACHE=str(cache))
    t0 = time.perf_counter()
    r = subprocess.run([PY, "-m", "kinlog", "--quiet", "synth", *models, "--query", query, "--out", out,
                        "--no-compile", *extra], cwd=ROOT, env=env, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if r.returncode != 0:
        raise RuntimeError(r.stderr)
    m = re.search(r"in ([0-9.]+) s", r.stdout)
    return dt, float(m.group(1)) if m else None


def bench_synth_gen3(quick):
    models = [str(p) for p in sorted((ROOT / "models" / "kinova-gen3").glob("*.jsonld"))]
    query = str(ROOT / "models" / "queries" / "rnea.jsonld")
    res = {"cold": [], "warm": [], "novalidate": []}
    for _ in range(1 if quick else 3):
        with tempfile.TemporaryDirectory(prefix="kinlog-bench-cache-") as cache:
            out = Path(cache) / "x"
            res["cold"].append(_synth_cli(cache, out, models, query))
            for _ in range(1 if quick else 3):
                res["warm"].append(_synth_cli(cache, out, models, query))
            res["novalidate"].append(_synth_cli(cache, out, models, query, ["--no-validate"]))
    med = {k: (statistics.median(x[0] for x in v), statistics.median(x[1] for x in v)) for k, v in res.items()}
    # where the warm wall-clock goes: interpreter + imports vs the pipeline itself
    r = subprocess.run([PY, "-X", "importtime", "-c", "import kinlog.cli, kinlog.pipeline"], cwd=ROOT,
                       capture_output=True, text=True)
    imports = _importtime(r.stderr)
    t0 = time.perf_counter()
    subprocess.run([PY, "-c", "pass"], check=True)
    med["python_startup"] = time.perf_counter() - t0
    med["imports"] = imports
    return med


def _importtime(text):
    """Top-level packages by cumulative import time (s) from python -X importtime."""
    tops = {}
    for line in text.splitlines():
        m = re.match(r"import time:\s+(\d+) \|\s+(\d+) \|( *)(\S+)", line)
        if m and len(m.group(3)) == 1:
            tops[m.group(4)] = int(m.group(2)) / 1e6
    return dict(sorted(tops.items(), key=lambda kv: -kv[1])[:8])


def _fresh_tree(folder, n):
    """An empty OUT/<folder>/n<N>/ holding a random N-joint tree URDF (bench/gentree.py, seed N)."""
    sys.path.insert(0, str(BENCH))
    from gentree import write_tree_urdf
    d = OUT / folder / f"n{n}"
    if d.exists():
        shutil.rmtree(d)
    d.mkdir(parents=True)
    return d, write_tree_urdf(d / f"tree{n}.urdf", n, seed=n)


def bench_synth_trees(sizes, validate_upto):
    """Each size in fresh processes sharing one fresh KINLOG_CACHE: RNEA cold (nothing cached), then ABA
    (another query: the robot file's RDF cached, translator/cache.py), then RNEA again (facts cached)."""
    from kinlog.translator.urdf import import_urdf
    rows = []
    for n in sizes:
        d, urdf = _fresh_tree("trees", n)
        t0 = time.perf_counter()
        files = import_urdf(urdf, d / "model")
        t_import = time.perf_counter() - t0
        models = [str(f) for f in files if "queries" not in f.parts]
        query = {q: str(next(f for f in files if f.name.endswith(f"-{q}.jsonld"))) for q in ("rnea", "aba")}
        row = {"n": n, "import": t_import}
        with tempfile.TemporaryDirectory() as cache:
            env = _user_env(KINLOG_CACHE=cache)
            for label, q in (("cold", "rnea"), ("other_query", "aba"), ("again", "rnea")):
                r = subprocess.run([PY, "-c", _TREE_SNIPPET, str(n), q, query[q], *models], cwd=ROOT, env=env,
                                   capture_output=True, text=True)
                if r.returncode != 0:
                    raise RuntimeError(f"tree n={n} {label}: {r.stderr.strip()[-400:]}")
                row[label] = json.loads(r.stdout.strip().splitlines()[-1])
        if n <= validate_upto:
            with tempfile.TemporaryDirectory() as cache:
                r = subprocess.run([PY, "-c", _VALIDATE_SNIPPET, *map(str, models + [query["rnea"]])], cwd=ROOT,
                                   env=dict(os.environ, KINLOG_CACHE=cache), capture_output=True, text=True)
                row["validate_cold"] = float(r.stdout.strip().splitlines()[-1]) if r.returncode == 0 else None
                if r.returncode != 0:
                    row["validate_error"] = r.stderr.strip().splitlines()[-1][:200]
        rows.append(row)
        log(f"bench: tree n={n}: cold {row['cold']}, other query {row['other_query']['total']:.2f} s, "
            f"again {row['again']['total']:.2f} s")
    return rows


_TREE_SNIPPET = """
import json, sys, time
t0 = time.perf_counter()
from kinlog import pipeline
n, q, query, models = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
syn = pipeline.synthesize(models, query, robot=f"tree{n}", query=q, validate_models=False)
print(json.dumps({"total": time.perf_counter() - t0, "timings": syn.timings, "closures": len(syn.ir["schedule"])}))
"""


_VALIDATE_SNIPPET = """
import sys, time
from kinlog.translator.load import load_models
from kinlog.translator.validate import validate
loaded = load_models(sys.argv[1:], None)
t = time.perf_counter(); validate(loaded); print(time.perf_counter() - t)
"""


def bench_validated_trees(sizes):
    """What a user runs: kinlog.synthesize(tree.urdf, query="rnea") with its defaults (SHACL validation
    on, the solver compiled), in a fresh process with a fresh KINLOG_CACHE; then query="aba" on the same
    file in another fresh process sharing that cache (the robot's RDF and validation cached). Each child
    reports its wall-clock and CPU time, the time inside SHACL validation and inside the C compiler, and
    its peak memory (ru_maxrss)."""
    rows = []
    for n in sizes:
        d, urdf = _fresh_tree("vtrees", n)
        row = {"n": n}
        with tempfile.TemporaryDirectory() as cache:
            env = _user_env(KINLOG_CACHE=cache)
            for label, q in (("cold", "rnea"), ("second", "aba")):
                r = subprocess.run([PY, "-c", _VALIDATED_SNIPPET, str(urdf), q], cwd=ROOT, env=env,
                                   capture_output=True, text=True)
                if r.returncode != 0:
                    row[label] = {"error": r.stderr.strip()[-300:]}
                    log(f"bench: validated tree n={n} {label}: {row[label]['error']}")
                    break
                row[label] = json.loads(r.stdout.strip().splitlines()[-1])
        rows.append(row)
        log(f"bench: validated tree n={n}: {row}")
    return rows


def bench_system_synthesis(n_arms=10):
    """A system of n_arms Gen3 instances (7 n_arms joints, tests/data/gen3.urdf, a row of
    mountings) through the path users take: kinlog.synthesize(kinlog.system(...), query="rnea") with its
    defaults (validated, compiled) in a fresh process with a fresh KINLOG_CACHE, then query="aba" on the
    same system in another fresh process sharing that cache. Same report as bench_validated_trees."""
    row = {"arms": n_arms, "joints": 7 * n_arms}
    with tempfile.TemporaryDirectory() as cache:
        env = _user_env(KINLOG_CACHE=cache)
        for label, q in (("cold", "rnea"), ("second", "aba")):
            r = subprocess.run([PY, "-c", _VALIDATED_SNIPPET.replace("kinlog.synthesize(sys.argv[1], ", _SYSTEM_MODEL),
                                str(n_arms), q], cwd=ROOT, env=env, capture_output=True, text=True)
            if r.returncode != 0:
                row[label] = {"error": r.stderr.strip()[-300:]}
                log(f"bench: system of {n_arms} arms {label}: {row[label]['error']}")
                break
            row[label] = json.loads(r.stdout.strip().splitlines()[-1])
    log(f"bench: system of {n_arms} arms: {row}")
    return row


# the system the snippet synthesizes instead of a model file: n Gen3 instances in two rows on the world
_SYSTEM_MODEL = ("kinlog.synthesize(kinlog.system({f'arm{i}': ('tests/data/gen3.urdf', [0.8 * (i % 5), 1.0 * (i // 5), "
                 "0, 0, 0, 0]) for i in range(int(sys.argv[1]))}), ")


_VALIDATED_SNIPPET = """
import json, resource, sys, time
t0, c0 = time.perf_counter(), time.process_time()
import kinlog
from kinlog.codegen import build
from kinlog.translator import validate as V
spent = {"validate": 0.0, "compile": 0.0, "validations": 0}
def timed(mod, name, key):
    orig = getattr(mod, name)
    def f(*a, **k):
        t = time.perf_counter()
        try:
            return orig(*a, **k)
        finally:
            spent[key] += time.perf_counter() - t
            if key == "validate":
                spent["validations"] += 1
    setattr(mod, name, f)
timed(V, "_run", "validate")
timed(build, "compile_solver", "compile")
timed(build, "compile_program", "compile")
s = kinlog.synthesize(sys.argv[1], query=sys.argv[2])
kids = resource.getrusage(resource.RUSAGE_CHILDREN)
print(json.dumps({"total": time.perf_counter() - t0, "cpu": time.process_time() - c0,
                  "compiler_cpu": kids.ru_utime + kids.ru_stime, **spent,
                  "maxrss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0}))
"""


# --------------------------------------------------------------------------------------------------
# report
# --------------------------------------------------------------------------------------------------

def _f(x, fmt="{:.1f}"):
    return "-" if x is None else fmt.format(x)


def report(rows, notes, synth, trees, vtrees=(), policy_rows=(), frame_rows=(), system=None):
    L = [f"# kinlog vs Pinocchio ({time.strftime('%Y-%m-%d %H:%M')}, {OPT} both sides, no -march=native, "
         f"{N_STATES} random states, median of batches)", ""]
    results = {}
    if rows:
        L += ["| case | joints | closures | check (max rel err) | kinlog ns | Pinocchio ns (hdr / lib) | ratio | "
              "best-batch ratio | kinlog instr | Pinocchio instr (hdr / lib) | instr ratio |",
              "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in rows:
            if "skipped" in r:
                L.append(f"| {r['case']} | | | skipped | | | | | | | |")
                continue
            if "kinlog_ns" not in r:
                L.append(f"| {r['case']} | {r['nj']} | {r['closures']} | {r['check']} ({r['max_rel_err']:.1e}) | "
                         f"| | | | | | |")
                continue
            ratio = r["ratio"]
            ir = r.get("ir") or {}
            ipin = min(ir["pin_hdr"], ir["pin_lib"]) if ir else None
            L.append(f"| {r['case']} | {r['nj']} | {r['closures']} | {r['check']} ({r['max_rel_err']:.1e}) | "
                     f"{r['kinlog_ns']:.0f} | {r['pin_hdr_ns']:.0f} / {r['pin_lib_ns']:.0f} | {ratio:.2f} | "
                     f"{r['ratio_min']:.2f} | "
                     f"{_f(ir.get('kinlog'), '{:.0f}')} | {_f(ir.get('pin_hdr'), '{:.0f}')} / "
                     f"{_f(ir.get('pin_lib'), '{:.0f}')} | {_f(ir.get('kinlog') / ipin if ir else None, '{:.2f}')} |")
            results[r["case"]] = ratio
        L += ["", "ns: median over interleaved batches (each batch: every state, several sweeps, kinlog then "
              "Pinocchio then an empty call), per call, including the call itself. ratio = median of the per-batch "
              "kinlog/Pinocchio ratio against the faster of the two Pinocchio builds (hdr: Pinocchio's templates "
              "compiled here with the same flags; lib: the wheel's precompiled libpinocchio_default.so); best-batch "
              "ratio = fastest kinlog batch / fastest Pinocchio batch. instr = callgrind instructions per call minus "
              "an empty call with the same arguments (deterministic; the time on this shared 2-vCPU machine is not).",
              ""]
    peer_rows = [r for r in rows if "peer_max_rel_err" in r]
    if peer_rows:
        L += ["## Against the generated-code peer (CasADi's C of Pinocchio's algorithm, casadi_kin_dyn)", "",
              "Both C files compiled alike (`gcc -std=c99 " + OPT + "`, no fast-math), the same 1000 states, both "
              "checked against Pinocchio first. instr = callgrind instructions per call (deterministic); the time "
              "ratios (median of interleaved batches, and best batch) are beside them.", "",
              "| case | check kinlog / peer | kinlog instr | peer instr | Pinocchio instr | kinlog / peer instr | "
              "kinlog / Pinocchio instr | kinlog / peer time (best) | kinlog synth s + compile s | "
              "peer trace + generate s + compile s |", "|---|---|---|---|---|---|---|---|---|---|"]
        for r in peer_rows:
            ir = r.get("ir") or {}
            ipin = min(ir["pin_hdr"], ir["pin_lib"]) if ir else None
            kp = ir["kinlog"] / ir["peer"] if ir.get("peer") else None
            kpin = ir["kinlog"] / ipin if ir else None
            L.append(f"| {r['case']} | {r['max_rel_err']:.1e} / {r['peer_max_rel_err']:.1e} | "
                     f"{_f(ir.get('kinlog'), '{:.0f}')} | {_f(ir.get('peer'), '{:.0f}')} | {_f(ipin, '{:.0f}')} | "
                     f"{_f(kp, '{:.2f}')} | {_f(kpin, '{:.2f}')} | {_f(r.get('peer_ratio'), '{:.2f}')} "
                     f"({_f(r.get('peer_ratio_min'), '{:.2f}')}) | {_f(r.get('synth_s'), '{:.2f}')} + "
                     f"{_f(r.get('compile_s'), '{:.2f}')} | {r['peer_trace_s'] + r['peer_generate_s']:.2f} + "
                     f"{r['peer_compile_s']:.2f} |")
            if kp is not None:
                results[f"{r['case']}-vs-peer"] = kp
                results[f"{r['case']}-vs-pin-instr"] = kpin
        L.append("")
    if synth:
        L += ["## Synthesis (wall-clock of the whole `python -m kinlog synth ... --no-compile` process)", "",
              "| Gen3 RNEA | process s | pipeline s (CLI's own timer) |", "|---|---|---|"]
        for k in ("cold", "warm", "novalidate"):
            L.append(f"| {k} | {synth[k][0]:.3f} | {_f(synth[k][1], '{:.3f}')} |")
        L += ["", f"python startup alone: {synth['python_startup']:.3f} s; top-level imports (cumulative s): " +
              ", ".join(f"{k} {v:.3f}" for k, v in synth["imports"].items()), ""]
        results["synth-warm"], results["synth-cold"] = synth["warm"][0], synth["cold"][0]
    if vtrees:
        L += ["## Synthesis as users run it: `kinlog.synthesize(tree.urdf, query=...)`, SHACL on, solver compiled", "",
              "Each size: **cold** = RNEA in a fresh process with a fresh cache; **second** = ABA on the same URDF in "
              "another fresh process sharing that cache (the robot's RDF and validation cached, the query validated "
              "alone). Wall-clock s (this machine is shared: CPU s beside it); validate = inside pyshacl; compile = "
              "the C compiler (wall s); maxrss = peak memory of the Python process.", "",
              "| N | cold wall | cold CPU | validate | compile | maxrss MB | second wall | second CPU | second validate "
              "| second compile | second / cold |", "|---|---|---|---|---|---|---|---|---|---|---|"]
        for t in vtrees:
            c, o = t.get("cold", {}), t.get("second", {})
            if "error" in c:
                L.append(f"| {t['n']} | failed: {c['error'][-120:]} | | | | | | | | | |")
                continue
            ratio = o["total"] / c["total"] if "total" in o else None
            L.append(f"| {t['n']} | {c['total']:.2f} | {c['cpu']:.2f} | {c['validate']:.2f} | {c['compile']:.2f} | "
                     f"{c['maxrss_mb']:.0f} | {_f(o.get('total'), '{:.2f}')} | {_f(o.get('cpu'), '{:.2f}')} | "
                     f"{_f(o.get('validate'), '{:.2f}')} | {_f(o.get('compile'), '{:.2f}')} | {_f(ratio, '{:.2f}')} |")
        ok = {t["n"]: t for t in vtrees if "total" in t.get("cold", {})}
        if 100 in ok and 1000 in ok:
            for key in ("total", "cpu"):
                e = np.log(ok[1000]["cold"][key] / ok[100]["cold"][key]) / np.log(10.0)
                L.append(f"\ngrowth exponent of the cold {key} 100 -> 1000 joints: {e:.2f}")
            results["validated-exponent"] = np.log(ok[1000]["cold"]["total"] / ok[100]["cold"]["total"]) / np.log(10.0)
        if 1000 in ok and "total" in ok[1000].get("second", {}):
            results["validated-second-1000"] = ok[1000]["second"]["total"] / ok[1000]["cold"]["total"]
        L.append("")
    if system:
        c, o = system.get("cold", {}), system.get("second", {})
        L += [f"## A system of robots: {system['arms']} Gen3 instances ({system['joints']} joints), "
              "`kinlog.synthesize(kinlog.system(...), query=...)`, SHACL on, solver compiled", "",
              "**cold** = RNEA in a fresh process with a fresh cache (the instances composed, imported once, "
              "renamed, validated); **second** = ABA on the same system in another fresh process sharing that "
              "cache (the composed model, its RDF, validation and facts cached). Wall-clock s, CPU s beside it.", "",
              "| run | wall | CPU (Python) | validate | compile (wall) | compiler CPU | maxrss MB |",
              "|---|---|---|---|---|---|---|"]
        for label, t in (("cold", c), ("second", o)):
            if "total" in t:
                L.append(f"| {label} | {t['total']:.2f} | {t['cpu']:.2f} | {t['validate']:.2f} | {t['compile']:.2f} | "
                         f"{t['compiler_cpu']:.2f} | {t['maxrss_mb']:.0f} |")
            else:
                L.append(f"| {label} | failed: {t.get('error', 'not run')[-120:]} | | | | | |")
        L.append("")
    if trees:
        L += ["## Synthetic N-joint trees (`pipeline.synthesize`, JSON-LD in -> C out, no SHACL; s)", "",
              "Each size in fresh processes sharing one fresh cache: **cold** = nothing cached (stages: facts = "
              "JSON-LD expansion + flattening, rules = clingo, emit = IR + C); **another query** = ABA next, the "
              "robot file's RDF cached; **again** = the same RNEA query, facts cached. Totals include imports.", "",
              "| N | closures | URDF import | cold: facts | rules | emit | cold total | another query | again "
              "| SHACL cold (separate) |",
              "|---|---|---|---|---|---|---|---|---|---|"]
        for t in trees:
            tm = t["cold"]["timings"]
            L.append(f"| {t['n']} | {t['cold']['closures']} | {t['import']:.3f} | {tm['facts']:.3f} | "
                     f"{tm['rules'] - tm['facts']:.3f} | {tm['emit'] - tm['rules']:.3f} | {t['cold']['total']:.3f} | "
                     f"{t['other_query']['total']:.3f} | {t['again']['total']:.3f} | "
                     f"{_f(t.get('validate_cold'), '{:.2f}')} |")
        big = [t for t in trees if t["n"] == 1000]
        if big:
            results["synth-1000"] = big[0]["cold"]["total"]
            results["synth-1000-other"] = big[0]["other_query"]["total"]
        if len(trees) >= 2:
            a, b = trees[0], trees[-1]
            exp = np.log(b["cold"]["total"] / a["cold"]["total"]) / np.log(b["n"] / a["n"])
            L += ["", f"growth exponent of the cold total (log t / log N, {a['n']} -> {b['n']}): {exp:.2f} "
                  "(1 = linear; imports make small N look cheap)"]
        L.append("")
    if policy_rows:
        L += ["## Policies (generated C only, one process, median ns per call)", "",
              "| case | full ABA ns | solve part ns | update ns | solve / full | best-batch: full / solve / update ns "
              "| best-batch ratio | max abs diff (update at q) |",
              "|---|---|---|---|---|---|---|---|"]
        for r in policy_rows:
            L.append(f"| {r['case']} | {r['full_ns']:.0f} | {r['solve_ns']:.0f} | {r['update_ns']:.0f} | "
                     f"{r['ratio']:.2f} | {r['full_min_ns']:.0f} / {r['solve_min_ns']:.0f} / {r['update_min_ns']:.0f} "
                     f"| {r['ratio_min']:.2f} | {r['max_abs_diff']:.1e} |")
            results[r["case"]] = r["ratio_min"]
        L += ["", "solve part = gen3_aba_cached(&cache, ...) at new (qd, tau) with one cache "
              "(articulated_inertia=cached: poses, articulated inertias and their factorizations at the update); "
              "full = the default gen3_aba. The target uses the best-batch ratio (the fastest batch of 1000 calls "
              "of each), which preemption on a shared machine inflates least.", ""]
    if frame_rows:
        L += ["## Policy frame: body | root (Gen3, generated C only, ns per call)", "",
              "| query | frame: body ns | frame: root ns | best-batch body / root ns | root / body (best) "
              "| max relative diff |", "|---|---|---|---|---|---|"]
        for r in frame_rows:
            diff = f"{r['max_rel_diff']:.1e}" if r["same_result"] else "n/a (different frames)"
            L.append(f"| {r['query']} | {r['body_ns']:.0f} | {r['root_ns']:.0f} | {r['body_min_ns']:.0f} / "
                     f"{r['root_min_ns']:.0f} | {r['ratio_min']:.2f} | {diff} |")
        L += ["", "frame: body accumulates every screw in its segment's frame (the default); frame: root in the "
              "root frame (Pinocchio's WORLD), with the joint columns Ad(pose) S instead of the frame changes. "
              "RNEA and ABA give the same numbers (largest difference over 1000 states, relative to the value or 1); FVK and FAK output their "
              "twists and accelerations in the chosen frame.", ""]
    L += ["## Targets", "", "| target | measured | result |", "|---|---|---|"]
    for key, desc, limit, unit in TARGETS + INSTRUCTION_TARGETS:
        if key in results:
            v = results[key]
            L.append(f"| {desc} | {v:.2f}{'x' if unit == 'ratio' else ' s'} | {'PASS' if v <= limit else 'FAIL'} |")
        else:
            L.append(f"| {desc} | not measured | SKIP |")
    if notes:
        L += ["", "Notes:", ""] + [f"- {n}" for n in notes]
    return "\n".join(L) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer batches/repetitions, fewer tree sizes")
    ap.add_argument("--only", choices=["solvers", "synth", "policies", "validated", "systems"],
                    help="validated: only the headline table (kinlog.synthesize with its defaults on random trees)")
    ap.add_argument("--cases", help="comma-separated case names")
    ap.add_argument("--no-callgrind", action="store_true")
    ap.add_argument("--trees", default="100,200,500,1000")
    ap.add_argument("--validated-trees", default="100,1000,2000",
                    help="tree sizes for the headline: kinlog.synthesize with its defaults (validated, compiled)")
    ap.add_argument("--validate-trees-upto", type=int, default=100,
                    help="also time cold SHACL validation for trees up to this size (it is slow)")
    args = ap.parse_args(argv)
    OUT.mkdir(parents=True, exist_ok=True)
    rows, notes, synth, trees, vtrees, system = [], [], None, [], [], None
    if args.only in (None, "solvers"):
        rows, notes = bench_solvers(args)
    policy_rows, frame_rows = [], []
    if args.only in (None, "policies"):
        log("bench: policies (Gen3 cached ABA)")
        policy_rows = bench_policies(args.quick)
        log("bench: policy frame body | root (Gen3 fvk, fak, rnea, aba)")
        frame_rows = bench_frames(args.quick)
    if args.only in (None, "synth"):
        log("bench: synthesis speed (Gen3 RNEA, cold/warm)")
        synth = bench_synth_gen3(args.quick)
        sizes = [int(x) for x in args.trees.split(",")]
        vtrees = bench_validated_trees([int(x) for x in args.validated_trees.split(",") if x])
        trees = bench_synth_trees(sizes, args.validate_trees_upto)
    if args.only == "validated":
        vtrees = bench_validated_trees([int(x) for x in args.validated_trees.split(",") if x])
    if args.only in (None, "synth", "systems"):
        log("bench: synthesis of a system of 10 Gen3 instances (cold, second query)")
        system = bench_system_synthesis(10)
    text = report(rows, notes, synth, trees, vtrees, policy_rows, frame_rows, system)
    (OUT / "report.md").write_text(text)
    (OUT / "results.json").write_text(json.dumps({"rows": rows, "synth": synth, "trees": trees, "vtrees": vtrees,
                                                  "notes": notes, "policies": policy_rows,
                                                  "frames": frame_rows, "system": system},
                                                 indent=1, default=str))
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
