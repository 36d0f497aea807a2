"""The case study at two rates (issue 19, `make case-study-multirate`): the Gen3 under the damping
controller (case_study/run.py), once with the plant's forward dynamics computed in full every period and
once with its articulated inertias refreshed at 100 Hz (articulated_inertia=cached: <fn>_update every
10th period of the 1 kHz loop, only the solve part in every period); case_study/multirate.c runs both
side by side.

Writes out/multirate.csv (per period: both commanded torques, their difference, each plant's time),
out/multirate-summary.json (the largest and RMS torque difference, ns per period of each plant, the time
saved per period) and out/multirate.png (the difference over time and the time per period).

    python -m case_study.multirate [--out build/case-study-multirate] [--duration S] [--no-plot]
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from case_study import run as cs  # noqa: E402
from kinlog import pipeline  # noqa: E402
from kinlog.codegen import build  # noqa: E402
from kinlog.extensions.model import scenario  # noqa: E402
from kinlog.translator.load import load_models  # noqa: E402

UPDATE_EVERY = 10          # 1 kHz loop, 100 Hz articulated inertia


def prepare(out):
    """The case study's three solvers plus the plant with articulated_inertia=cached; the program."""
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    ir, plant_ir, dist_ir = cs.synthesize(out)
    cached = pipeline.synthesize(cs.ext.gen3_files(), ROOT / "models" / "queries" / "aba.jsonld", robot="gen3",
                                 query="aba_cached", policies={"articulated_inertia": "cached"})
    pipeline.write_outputs(cached, out / "plant-cached", force=True)     # the runner's own sub-folder
    sc = scenario(load_models([cs.CS / "scenario.jsonld"]))
    joints = [j["name"] for j in ir["joints"]]
    cols = (["step", "t"] + [f"tau_full_{j}" for j in joints] + [f"tau_multirate_{j}" for j in joints]
            + [f"tau_diff_{j}" for j in joints] + ["plant_full_ns", "plant_multirate_ns", "updated"])
    fn = cached.ir["function"]
    extra = [f'#define CS_PLANT_CACHED_H "{fn}.h"', f"#define CS_PLANT_CACHED {fn}",
             f"#define CS_PLANT_CACHED_UPDATE {fn}_update", f"#define CS_PLANT_CACHED_OUT {fn}_out",
             f"#define CS_PLANT_CACHED_CACHE {fn}_cache", f"#define CS_UPDATE_EVERY {UPDATE_EVERY}",
             f'#define CS_MULTIRATE_HEADER "{",".join(cols)}"', ""]
    (out / "scenario.h").write_text(cs.scenario_header(ir, plant_ir, dist_ir, sc) + "\n".join(extra))
    sources = [ROOT / "case_study" / "multirate.c", out / "control" / f"{ir['function']}.c",
               out / "plant" / f"{plant_ir['function']}.c", out / "plant-cached" / f"{fn}.c",
               out / "disturbance" / f"{dist_ir['function']}.c"]
    exe = build.compile_program(sources, out / "case_study_multirate", extra_flags=[f"-I{out}"])
    return exe, joints


def simulate(exe, csv, duration=None):
    """Run both loops; the summary: the program's (means include preemption on a shared machine) and the
    medians from the log, which time the periods themselves: the full ABA, the solve part alone, and an
    update's extra cost spread over the UPDATE_EVERY periods it serves."""
    import numpy as np
    cmd = [str(exe), str(csv)] + ([repr(float(duration))] if duration is not None else [])
    r = subprocess.run(cmd, check=True, capture_output=True, text=True)
    summary = json.loads(r.stdout.strip().splitlines()[-1])
    with open(csv) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(csv, delimiter=",", skiprows=1, ndmin=2)
    col = {n: data[:, i] for i, n in enumerate(names)}
    upd = col["updated"] == 1.0
    full = float(np.median(col["plant_full_ns"]))
    solve = float(np.median(col["plant_multirate_ns"][~upd])) if (~upd).any() else float("nan")
    update = float(np.median(col["plant_multirate_ns"][upd])) - solve
    per_cycle = solve + update / UPDATE_EVERY
    summary.update({"median_full_ns": full, "median_solve_ns": solve, "median_update_ns": update,
                    "multirate_median_ns_per_cycle": per_cycle, "saved_ns_per_cycle": full - per_cycle,
                    "multirate_over_full": per_cycle / full})
    return summary


def plot(csv, png, joints, summary):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    with open(csv) as f:
        names = f.readline().strip().split(",")
    col = {n: data[:, i] for i, n in enumerate(names)}
    t = col["t"]
    fig, ax = plt.subplots(3, 1, sharex=True, figsize=(8, 8))
    for j in joints:
        ax[0].plot(t, col[f"tau_full_{j}"], lw=0.8, label=j)
        ax[1].plot(t, col[f"tau_diff_{j}"], lw=0.8, label=j)
    ax[0].set_ylabel("commanded tau, full rate (N m)")
    ax[1].set_ylabel("tau multi-rate - full (N m)")
    # per-period plant time, the median of each 100 periods (a preempted period would dominate a mean)
    w = 100
    n = len(t) // w * w
    tb = t[:n].reshape(-1, w)[:, 0]
    for name, label in (("plant_full_ns", "full ABA every period"),
                        ("plant_multirate_ns", f"solve every period + update every {UPDATE_EVERY}th")):
        ax[2].step(tb, np.median(col[name][:n].reshape(-1, w), axis=1), where="post", lw=0.9, label=label)
    ax[2].set_ylabel("plant ns per period\n(median of 100)")
    ax[2].set_ylim(bottom=0)
    ax[2].set_xlabel("t (s)")
    for a in ax:
        a.grid(True)
    ax[0].legend(loc="upper right", fontsize=7, ncol=4)
    ax[2].legend(loc="upper right", fontsize=8)
    fig.suptitle(f"Gen3 case study: articulated inertia at 100 Hz in a 1 kHz loop (articulated_inertia=cached)\n"
                 f"max |dtau| {summary['max_abs_tau_diff']:.2e} N m, saved "
                 f"{summary['saved_ns_per_cycle']:.0f} ns per period "
                 f"({summary['multirate_over_full']:.2f} x the full ABA)", fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return Path(png)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=str(ROOT / "build" / "case-study-multirate"))
    ap.add_argument("--duration", type=float, default=None, help="seconds (default: the scenario model's)")
    ap.add_argument("--no-plot", action="store_true")
    args = ap.parse_args(argv)
    out = Path(args.out).resolve()
    exe, joints = prepare(out)
    summary = simulate(exe, out / "multirate.csv", args.duration)
    (out / "multirate-summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    print(f"wrote {out / 'multirate.csv'}")
    print(f"commanded torque, multi-rate - full: max {summary['max_abs_tau_diff']:.3e} N m, "
          f"RMS {summary['rms_tau_diff']:.3e} N m over {summary['steps']} periods")
    print(f"plant per period (medians): full ABA {summary['median_full_ns']:.0f} ns; multi-rate: solve "
          f"{summary['median_solve_ns']:.0f} ns + update {summary['median_update_ns']:.0f} ns / {UPDATE_EVERY} = "
          f"{summary['multirate_median_ns_per_cycle']:.0f} ns: saved {summary['saved_ns_per_cycle']:.0f} ns per "
          f"period ({summary['multirate_over_full']:.2f} x)")
    if not args.no_plot:
        print(f"wrote {plot(out / 'multirate.csv', out / 'multirate.png', joints, summary)}")


if __name__ == "__main__":
    main()
