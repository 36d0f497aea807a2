"""The dual-arm case study (`make case-study-dual-arm`): two Gen3 arms, instances of one model, on a
parked mobile base carry a box (the system models/dual-arm/dual-arm.system.jsonld: the base and the box
from URDF, the arms from the Gen3's JSON-LD files, the box welded to both end effectors).

  1. compose the system and synthesize, each with its proof bundle: the plant, the closed chain's
     forward dynamics (aba: qdd and the grasp wrenches); the controller's closed-chain inverse dynamics
     (rnea: the box's wrench shared by the grasps, plus a squeeze), FPK (the box, handles and end
     effectors), the end effectors' local Jacobians and their accelerations at qdd = 0 (fak);
  2. find the grasping configuration: the arms' joints that put each end effector on its handle
     (Levenberg-Marquardt on the grasps' pose error, through the synthesized FPK);
  3. generate dual_arm_scenario.h, compile case_study/dual_arm.c with the solvers and simulate (10 s at
     1 kHz): the box tracks a lift-and-turn trajectory while the squeeze follows its set points;
  4. write log.csv, plot.png (box pose error, internal force, both arms' joint torques) and summary.json
     (tracking and squeeze errors, the grasps' drift, the per-period cost of each solver).

    python -m case_study.dual_arm [--out build/case-study-dual-arm] [--duration S] [--no-plot]
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from kinlog import pipeline, systems  # noqa: E402
from kinlog.api import Solver  # noqa: E402
from kinlog.codegen import build  # noqa: E402

SYSTEM = ROOT / "models" / "dual-arm" / "dual-arm.system.jsonld"
ROBOT = "dual_arm"
# The scenario: a lift-and-turn of the box, p = p0 + A s, yaw = Y s, s = (1 - cos(2 pi t / T)) / 2
# (at rest at 0 and T); the squeeze's set point steps from SQUEEZE0 to SQUEEZE1 (N, along the handles'
# z axes, into the box) at SQUEEZE_STEP.
SCENARIO = {"period": 1e-3, "duration": 10.0, "box0": [0.45, 0.0, 0.9], "amplitude": [0.05, 0.08, 0.12],
            "yaw": 0.25, "trajectory_period": 10.0, "kp": 100.0, "kd": 20.0, "ki": 20.0, "null_damping": 2.0,
            "squeeze0": 10.0, "squeeze1": 30.0, "squeeze_step": 5.0, "settle": 0.5}
SEED = [0.0, 0.6, 0.0, 1.8, 0.0, 0.8, 0.0]              # IK's start for both arms (bent forward)
FRAMES = {"box": "box/box", "left_handle": "box/left_handle", "right_handle": "box/right_handle",
          "left_ee": "left/link7", "right_ee": "right/link7"}
# kinlog's interface conventions the controller reads: accelerations and wrenches as [angular; linear]
# (dyn2b screws), frame Jacobians' rows [linear; angular] (Pinocchio's).
ACC_ANGULAR, ACC_LINEAR, WRENCH_FORCE = 0, 3, 3


SOLVERS = ("plant", "id", "fpk", "jacobian", "fak")


def synthesize(out, proofs=SOLVERS):
    """The system's solvers under out/<name>/ (C, library; a proof bundle for those in `proofs`); returns
    ({name: IR}, {frame key: IRI})."""
    spec = systems.as_system(SYSTEM)
    files, origins = systems.compose(spec, out / "model")
    iris = dict(zip(FRAMES, pipeline.frame_iris(files, list(FRAMES.values()))))
    queries = {"plant": ("aba", {}), "id": ("rnea", {}),
               "fpk": ("fpk", {"outputs": [("pose", iris[k]) for k in FRAMES]}),
               "jacobian": ("jacobian", {"frames": [iris["left_ee"], iris["right_ee"]], "reference": "local"}),
               "fak": ("fak", {"outputs": [("acceleration", iris["left_ee"]), ("acceleration", iris["right_ee"])]})}
    irs = {}
    for name, (solver, extra) in queries.items():
        query = pipeline.named_query(out / "queries" / f"{name}.jsonld", solver, files, default_gravity=True, **extra)
        syn = pipeline.synthesize(files, query, robot=ROBOT, query=name, origins=origins)
        pipeline.write_outputs(syn, out / name, proofs=name in proofs)
        irs[name] = syn.ir
    return irs, iris


def _pose(p12):
    return np.array(p12[:9]).reshape(3, 3), np.array(p12[9:])


def grasp_configuration(out, irs, iris):
    """q (the system's layout) with the box at its initial pose and each end effector on its handle."""
    fpk = Solver(out / "fpk")
    field = {k: _field(irs["fpk"], "pose", iris[k]) for k in FRAMES}
    joints = irs["fpk"]["joints"]
    box = next(j for j in joints if j["name"] == "box/root_joint")
    arms = [j for j in joints if j["name"].startswith(("left/", "right/"))]
    assert all(j["nq"] == 1 for j in arms), "the arms' joints have one coordinate each"
    q = np.zeros(sum(j["nq"] for j in joints))
    q[box["idx_q"]:box["idx_q"] + 7] = SCENARIO["box0"] + [0.0, 0.0, 0.0, 1.0]
    for j in arms:
        q[j["idx_q"]] = SEED[int(j["name"][-1]) - 1]
    at = [j["idx_q"] for j in arms]

    def error(x):
        y = q.copy()
        y[at] = x
        o = fpk(q=y)
        e = []
        for side in ("left", "right"):
            Rh, ph = _pose(o[field[f"{side}_handle"]])
            Rw, pw = _pose(o[field[f"{side}_ee"]])
            A = Rw @ Rh.T
            e += [0.5 * (A[2, 1] - A[1, 2]), 0.5 * (A[0, 2] - A[2, 0]), 0.5 * (A[1, 0] - A[0, 1])] + list(ph - pw)
        return np.array(e)
    x, lam = q[at], 1e-2
    e = error(x)
    for _ in range(200):
        if np.max(np.abs(e)) < 1e-13:
            break
        J = np.empty((e.size, x.size))
        for k in range(x.size):
            d = np.zeros(x.size)
            d[k] = 1e-7
            J[:, k] = (error(x + d) - error(x - d)) / 2e-7
        step = -np.linalg.solve(J.T @ J + lam * np.eye(x.size), J.T @ e)
        e_new = error(x + step)
        if np.linalg.norm(e_new) < np.linalg.norm(e):
            x, e, lam = x + step, e_new, max(lam / 3, 1e-9)
        else:
            lam *= 5
    if np.max(np.abs(e)) >= 1e-10:
        raise SystemExit(f"no grasping configuration found (pose error {np.max(np.abs(e)):.2e})")
    q[at] = x
    return q


def _field(ir, quantity, iri):
    return next(n for n, v in ir["variables"].items()
                if v["role"] == "output" and v["quantity"] == quantity and f'"{iri}"' in v["term"])


def _joint(ir, name):
    return next(j for j in ir["joints"] if j["name"] == name)


HEADER_COLUMNS = (["t", "squeeze_ref", "squeeze", "grasp_gap", "box_x", "box_y", "box_z", "box_qx", "box_qy", "box_qz",
                   "box_qw", "ep_x", "ep_y", "ep_z", "eo_x", "eo_y", "eo_z", "ref_x", "ref_y", "ref_z"]
                  + [f"{s}_wrench_{c}" for s in ("left", "right") for c in ("tx", "ty", "tz", "fx", "fy", "fz")])


def scenario_header(irs, iris, q0):
    sc = SCENARIO
    plant, ident = irs["plant"], irs["id"]
    fn = {k: ir["function"] for k, ir in irs.items()}
    left = [j for j in plant["joints"] if j["name"].startswith("left/")]
    right = [j for j in plant["joints"] if j["name"].startswith("right/")]
    box = _joint(plant, "box/root_joint")
    nq, nv = sum(j["nq"] for j in plant["joints"]), sum(j["nv"] for j in plant["joints"])
    cols = HEADER_COLUMNS + [f"tau_{j['c_name']}" for j in left + right]
    grasp = {s: _field(plant, "wrench", next(i for i in _grasp_iris(plant) if i.endswith("/" + s)))
             for s in ("left", "right")}
    lines = ["/* dual_arm_scenario.h -- generated by case_study/dual_arm.py from the system's IRs and its scenario. */"]
    for k, macro in (("plant", "PLANT"), ("id", "ID"), ("fpk", "FPK"), ("jacobian", "JAC"), ("fak", "FAK")):
        lines += [f'#define DA_{macro}_H "{fn[k]}.h"', f"#define DA_{macro} {fn[k]}",
                  f"#define DA_{macro}_OUT {fn[k]}_out"]
    lines += [
        f"#define DA_NQ {nq}", f"#define DA_NV {nv}",
        f"#define DA_BOX_Q {box['idx_q']}", f"#define DA_BOX_V {box['idx_v']}",
        f"#define DA_LEFT_Q {left[0]['idx_q']}", f"#define DA_LEFT_V {left[0]['idx_v']}",
        f"#define DA_RIGHT_Q {right[0]['idx_q']}", f"#define DA_RIGHT_V {right[0]['idx_v']}",
        f"#define DA_POSE_BOX {_field(irs['fpk'], 'pose', iris['box'])}",
        f"#define DA_POSE_LEFT_HANDLE {_field(irs['fpk'], 'pose', iris['left_handle'])}",
        f"#define DA_POSE_RIGHT_HANDLE {_field(irs['fpk'], 'pose', iris['right_handle'])}",
        f"#define DA_POSE_LEFT_EE {_field(irs['fpk'], 'pose', iris['left_ee'])}",
        f"#define DA_POSE_RIGHT_EE {_field(irs['fpk'], 'pose', iris['right_ee'])}",
        f"#define DA_JAC_LEFT {_field(irs['jacobian'], 'jacobian', iris['left_ee'])}",
        f"#define DA_JAC_RIGHT {_field(irs['jacobian'], 'jacobian', iris['right_ee'])}",
        f"#define DA_ACC_LEFT {_field(irs['fak'], 'acceleration', iris['left_ee'])}",
        f"#define DA_ACC_RIGHT {_field(irs['fak'], 'acceleration', iris['right_ee'])}",
        f"#define DA_WRENCH_LEFT {grasp['left']}", f"#define DA_WRENCH_RIGHT {grasp['right']}",
        f"#define DA_ACC_ANGULAR {ACC_ANGULAR}", f"#define DA_ACC_LINEAR {ACC_LINEAR}",
        f"#define DA_WRENCH_FORCE {WRENCH_FORCE}",
        f"#define DA_DT {sc['period']!r}", f"#define DA_STEPS {round(sc['duration'] / sc['period'])}L",
        f"#define DA_PERIOD_T {sc['trajectory_period']!r}", f"#define DA_YAW {sc['yaw']!r}",
        f"#define DA_KP {sc['kp']!r}", f"#define DA_KD {sc['kd']!r}", f"#define DA_KI {sc['ki']!r}",
        f"#define DA_NULL_DAMPING {sc['null_damping']!r}",
        f"#define DA_SQUEEZE0 {sc['squeeze0']!r}", f"#define DA_SQUEEZE1 {sc['squeeze1']!r}",
        f"#define DA_SQUEEZE_STEP_T {sc['squeeze_step']!r}", f"#define DA_SETTLE_T {sc['settle']!r}",
        f'#define DA_HEADER "{",".join(cols)}"',
        f"static const double DA_BOX0[3] = {{ {', '.join(repr(float(x)) for x in sc['box0'])} }};",
        f"static const double DA_AMPLITUDE[3] = {{ {', '.join(repr(float(x)) for x in sc['amplitude'])} }};",
        f"static const double DA_Q0[{nq}] = {{ {', '.join(repr(float(x)) for x in q0)} }};",
        "",
    ]
    assert ident["joints"] == plant["joints"], "the controller and the plant share the joint space"
    return "\n".join(lines)


def _grasp_iris(ir):
    return sorted(v["term"][len('grasp_wrench("'):-2] for v in ir["variables"].values()
                  if v["term"].startswith("grasp_wrench("))


def prepare(out, proofs=SOLVERS):
    """Synthesize, find q0, generate the header, compile; returns (simulator, IRs)."""
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    irs, iris = synthesize(out, proofs)
    q0 = grasp_configuration(out, irs, iris)
    (out / "dual_arm_scenario.h").write_text(scenario_header(irs, iris, q0))
    sources = [ROOT / "case_study" / "dual_arm.c"] + [out / k / f"{ir['function']}.c" for k, ir in irs.items()]
    return build.compile_program(sources, out / "dual_arm_sim", extra_flags=[f"-I{out}"]), irs


def simulate(sim, out, duration=None):
    cmd = [str(sim), str(out / "log.csv"), str(out / "summary.json")]
    subprocess.run(cmd + ([repr(float(duration))] if duration is not None else []), check=True)
    return out / "log.csv", json.loads((out / "summary.json").read_text())


def plot(csv, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    with open(csv) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(csv, delimiter=",", skiprows=1, ndmin=2)
    col = {n: data[:, i] for i, n in enumerate(names)}
    t = col["t"]
    fig, ax = plt.subplots(4, 1, sharex=True, figsize=(9, 10))
    for key, label in (("ep", "position (mm)"), ("eo", "orientation (mrad)")):
        ax[0].plot(t, 1e3 * np.linalg.norm(np.stack([col[f"{key}_{a}"] for a in "xyz"]), axis=0), label=label)
    ax[0].set_ylabel("box pose error")
    ax[1].plot(t, col["squeeze_ref"], "--", label="set point")
    ax[1].plot(t, col["squeeze"], label="measured (grasp wrenches)")
    ax[1].set_ylabel("internal force (N)")
    ax[2].plot(t, 1e6 * col["grasp_gap"], label="largest handle-to-end-effector gap")
    ax[2].set_ylabel("grasp drift (um)")
    for n in names:
        if n.startswith("tau_"):
            ax[3].plot(t, col[n], "-" if n.startswith("tau_left") else "--", linewidth=0.8, label=n[4:])
    ax[3].set_ylabel("joint torque (N m)")
    ax[3].set_xlabel("t (s)")
    for a in ax[:3]:
        a.legend(loc="best")
    ax[3].legend(loc="upper right", ncol=7, fontsize=6)
    for a in ax:
        a.grid(True)
    fig.suptitle("Two Gen3 arms carry a box: object-level computed torque, squeeze regulated")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return Path(png)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=str(ROOT / "build" / "case-study-dual-arm"))
    ap.add_argument("--duration", type=float, default=None, help="seconds (default: the scenario's)")
    ap.add_argument("--no-plot", action="store_true")
    args = ap.parse_args(argv)
    out = Path(args.out).resolve()
    sim, _irs = prepare(out)
    csv, summary = simulate(sim, out, args.duration)
    print(f"wrote {csv} and {out / 'summary.json'}")
    print(json.dumps(summary, indent=1))
    if not args.no_plot:
        print(f"wrote {plot(csv, out / 'plot.png')}")


if __name__ == "__main__":
    main()
