"""`make bench`, Python side: a kinlog solver called from Python against Pinocchio's Python calls, on
the Panda RNEA (example-robot-data's panda.urdf, 9 joints), in one process:

- per call: solver(q=, qd=, qdd=) against pin.rnea(model, data, q, v, a) (goal: ratio <= 1.0);
- batched: solver(q=Q, qd=QD, qdd=QDD, threads=t) on N states against pin.rneaInParallel(t, pool, ...)
  at the same thread count, in ns per state (goal: ratio <= 0.35).

Both sides get the same random states and are checked to agree before they are timed. Each figure is
the best of several interleaved repetitions (the least disturbed by other load on the machine).
Writes build/bench/python.md (BENCH_OUT overrides the folder) and prints it.

    .venv/bin/python bench/python_calls.py [--quick]
"""
import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
OUT = Path(os.environ.get("BENCH_OUT", ROOT / "build" / "bench")).resolve()


def panda_urdf():
    from kinlog.targets import example_robot_data
    return example_robot_data() / "panda_description" / "urdf" / "panda.urdf"


def best_of(f, calls, repeats):
    best = float("inf")
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(calls):
            f()
        best = min(best, (time.perf_counter() - t) / calls)
    return best


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--states", type=int, default=10000)
    args, _others = ap.parse_known_args(argv)      # make bench passes run.py's BENCH_ARGS to both
    import kinlog
    import pinocchio as pin

    urdf = panda_urdf()
    solver = kinlog.synthesize(urdf, query="rnea")
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    assert solver.joints == [model.names[j] for j in range(1, model.njoints)]
    rng = np.random.default_rng(0)
    q, v, a = (rng.uniform(-1, 1, model.nv) for _ in range(3))
    np.testing.assert_allclose(solver(q=q, qd=v, qdd=a)["tau"], pin.rnea(model, data, q, v, a), rtol=1e-9, atol=1e-12)

    calls, repeats = (2000, 5) if args.quick else (20000, 15)
    k_call = p_call = float("inf")
    for _ in range(3):                           # interleaved, so both see the same machine
        k_call = min(k_call, best_of(lambda: solver(q=q, qd=v, qdd=a), calls, repeats // 3 or 1))
        p_call = min(p_call, best_of(lambda: pin.rnea(model, data, q, v, a), calls, repeats // 3 or 1))

    n = args.states // (10 if args.quick else 1)
    Q, V, A = (rng.uniform(-1, 1, (n, model.nv)) for _ in range(3))
    Qp, Vp, Ap = (np.asfortranarray(x.T) for x in (Q, V, A))     # Pinocchio: one state per column
    pool = pin.ModelPool(model, 2)                # one model/data pair per thread
    rows = []
    for threads in (1, 2):
        tau = solver(q=Q, qd=V, qdd=A, threads=threads)["tau"]
        np.testing.assert_allclose(tau.T, pin.rneaInParallel(threads, pool, Qp, Vp, Ap), rtol=1e-9, atol=1e-12)
        k = p = float("inf")
        for _ in range(3):
            k = min(k, best_of(lambda: solver(q=Q, qd=V, qdd=A, threads=threads), 1, max(repeats // 3, 2)) / n)
            p = min(p, best_of(lambda: pin.rneaInParallel(threads, pool, Qp, Vp, Ap), 1, max(repeats // 3, 2)) / n)
        rows.append((threads, k, p))

    lines = ["# Python calls: Panda RNEA (9 joints), kinlog vs Pinocchio, same process", "",
             "| case | kinlog | Pinocchio | ratio | goal | |", "|---|---|---|---|---|---|",
             f"| per call, solver(q=, qd=, qdd=) vs pin.rnea | {k_call * 1e9:.0f} ns | {p_call * 1e9:.0f} ns | "
             f"{k_call / p_call:.2f} | <= 1.0 | {'PASS' if k_call / p_call <= 1.0 else 'FAIL'} |"]
    for threads, k, p in rows:
        lines.append(f"| batch of {n}, {threads} thread{'s' if threads > 1 else ''}: ns per state vs rneaInParallel "
                     f"| {k * 1e9:.0f} ns | {p * 1e9:.0f} ns | {k / p:.2f} | <= 0.35 | {'PASS' if k / p <= 0.35 else 'FAIL'} |")
    lines += ["", f"{calls} calls x {repeats} repetitions per call figure, best taken; {os.cpu_count()} cores."]
    text = "\n".join(lines) + "\n"
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "python.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
