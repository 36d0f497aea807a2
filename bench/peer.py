"""The generated-code peer, from kinlog's side of the bench: its own virtual environment, its C, its glue.

casadi_kin_dyn (pip `cmeel-casadi-kin-dyn`) traces Pinocchio's algorithms on CasADi's SX scalars;
CasADi's code generator writes the graph as straight-line C. That is the route a user who wants
generated C takes without kinlog, so the bench compares kinlog's C with it, both compiled alike.

The wheel pins its own Pinocchio (2.6.20) and CasADi (3.6.3), with a libcasadi.so that clashes with
the casadi wheel's and a Pinocchio that clashes with kinlog's pin: it lives in build/bench/peer-venv,
and bench/peer_casadi.py runs there in a process of its own. Its CasADi module is the one the wheel
bundles (cmeel.prefix), found through LD_LIBRARY_PATH, so no second CasADi is installed at all.
"""
import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PEER_PACKAGES = ["cmeel-casadi-kin-dyn==1.6.14"]
SCRIPT = Path(__file__).resolve().parent / "peer_casadi.py"


def venv(base):
    """The peer's Python (made on first use: python3 -m venv, then pip install of PEER_PACKAGES)."""
    d = Path(base) / "peer-venv"
    py = d / "bin" / "python"
    stamp = d / ".stamp"
    if not (py.exists() and stamp.exists() and stamp.read_text() == " ".join(PEER_PACKAGES)):
        print(f"bench: installing the peer ({', '.join(PEER_PACKAGES)}) into {d}", file=sys.stderr, flush=True)
        subprocess.run(["python3", "-m", "venv", "--clear", str(d)], check=True)
        subprocess.run([str(py), "-m", "pip", "install", "-q", "--disable-pip-version-check", *PEER_PACKAGES],
                       check=True)
        stamp.write_text(" ".join(PEER_PACKAGES))
    return py


def _env(py):
    lib = next((py.parent.parent / "lib").glob("python3*/site-packages/cmeel.prefix/lib"))
    env = dict(os.environ)
    env["LD_LIBRARY_PATH"] = f"{lib}:{env['LD_LIBRARY_PATH']}" if env.get("LD_LIBRARY_PATH") else str(lib)
    env.pop("PYTHONPATH", None)
    return env


def generate(base, urdf, algorithm, out_dir, name="peer_fn"):
    """CasADi's C of `algorithm` for the URDF into out_dir (NAME.c, NAME.h), and its description (the
    JSON line of peer_casadi.py). Kept while the URDF, the algorithm and the generator are the same."""
    py = venv(base)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    key = hashlib.sha256(Path(urdf).read_bytes() + SCRIPT.read_bytes() + f"{algorithm}\0{name}\0".encode()
                         + " ".join(PEER_PACKAGES).encode()).hexdigest()
    meta = out_dir / f"{name}.json"
    if meta.exists() and (out_dir / f"{name}.c").exists():
        info = json.loads(meta.read_text())
        if info.get("key") == key:
            return info
    r = subprocess.run([str(py), str(SCRIPT), str(urdf), algorithm, str(out_dir), name], env=_env(py),
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"peer_casadi {algorithm} {urdf} failed:\n{r.stderr[-3000:]}")
    info = dict(json.loads(r.stdout.strip().splitlines()[-1]), key=key, algorithm=algorithm)
    meta.write_text(json.dumps(info))
    return info


def glue(info):
    """case.h lines that give bench/driver.cpp its peer callee: peer_call(q, v, a) into static outputs
    read by peer_out(k) (column-major matrices, Pinocchio's order)."""
    name = info["function"]
    outs = info["outputs"]
    lines = ["#define WITH_PEER 1", 'extern "C" {', f'#include "{name}.h"', "}"]
    for k, n in enumerate(outs):
        lines.append(f"static double peer_res{k}_[{max(n, 1)}];")
    res = ", ".join(f"peer_res{k}_" for k in range(len(outs))) + ", 0" * (info["sz_res"] - len(outs))
    lines += [f"static double peer_w_[{max(info['sz_w'], 1)}];",
              f"static double* peer_res_[{max(info['sz_res'], 1)}] = {{{res}}};",
              "static inline const double* peer_out(int k) { return peer_res_[k]; }",
              "static inline void peer_call(const double* q, const double* v, const double* a)",
              "{",
              "    (void)q; (void)v; (void)a;",
              f"    const double* arg[{max(info['sz_arg'], 3)}] = {{{', '.join(['q', 'v', 'a'][:len(info['inputs'])])}}};",
              f"    {name}(arg, peer_res_, 0, peer_w_, 0);",
              "}"]
    return lines
