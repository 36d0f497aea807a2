"""Where BLAS/LAPACK wins in dyn2b and where it does not: builds and runs bench/linalg.c (same
compiler flags as the solver benchmark) and prints a table; writes build/bench/linalg.md.
A measurement, not a test: it exits non-zero only when the build fails or the two sides disagree."""
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "build" / "bench"


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    exe = OUT / "linalg"
    subprocess.run(["make", "-s", "-C", str(ROOT), "build/dyn2b/libdyn2b.a"], check=True)
    subprocess.run(["gcc", "-std=c99", "-O3", "-Wall", "-Wextra", "-Werror", "-pedantic",
                    f"-I{ROOT / 'dyn2b' / 'include'}", str(ROOT / "bench" / "linalg.c"),
                    str(ROOT / "build" / "dyn2b" / "libdyn2b.a"), "-llapack", "-lblas", "-lm", "-o", str(exe)],
                   check=True)
    r = subprocess.run([str(exe)], capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write(r.stderr)
        return 1
    rows = [line.split("\t") for line in r.stdout.strip().splitlines()[1:]]
    lines = ["## BLAS/LAPACK vs inline (bench/linalg.c; ns per call, min over 15 batches)", "",
             "| operation | size | BLAS/LAPACK ns | inline ns | BLAS / inline | max abs diff |",
             "|---|---|---|---|---|---|"]
    for kind, size, blas, inline, diff in rows:
        lines.append(f"| {kind} vs {'n inline wrench_to_parent' if kind.startswith('screws') else 'inline Cholesky'}"
                     f" | {size} | {float(blas):.0f} | {float(inline):.0f} | {float(blas) / float(inline):.1f} | {diff} |")
    text = "\n".join(lines) + "\n"
    (OUT / "linalg.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
