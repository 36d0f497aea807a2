"""Write the dyn2b kernel catalogue, rules/kernels.lp: every function dyn2b's headers define (the macro-made
ones too) with its header and number of parameters, the functions of dyn2b/src, and the joint kernels by
family, joint kind and axis. The rules name kernels through it (rules/calls.lp), the code generator takes
a solver's headers and sources from it; tests/test_kernel_catalogue.py checks it is this tool's output.

    python dyn2b/tools/kernels.py            # rewrite rules/kernels.lp
    python dyn2b/tools/kernels.py --check    # exit 1 when rules/kernels.lp differs

The headers are run through the C preprocessor, so a kernel a macro defines is found under its expanded
name, and each is attributed to the header whose line made it (the preprocessor's line markers).
"""
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
INCLUDE = ROOT / "dyn2b" / "include"
SRC = ROOT / "dyn2b" / "src"
OUT = ROOT / "rules" / "kernels.lp"

_MARKER = re.compile(r'^# (\d+) "([^"]*)"')
_FUNCTION = re.compile(r"\b(?:void|int|double|size_t)\s*\*?\s*(dyn2b_\w+)\s*\(([^()]*)\)\s*[{;]")
# a joint kernel's name: the family, then the joint kind and axis (general: no axis), or the kind first
# (dyn2b_revolute_cs_pose_z: the pose of a joint alone)
_KINDS = ("revolute_cs", "revolute", "prismatic", "free", "spherical")
_JOINT = re.compile(r"^dyn2b_(?:(?P<family>\w+?)_)?(?P<kind>" + "|".join(_KINDS) + r")(?:_(?P<axis>[xyz]))?"
                    r"(?:_(?P<tail>\w+))?$")


def _preprocessed(source, cc):
    """{file name: its lines of the preprocessed translation unit}, `source` a C file or, as a str, C text."""
    cmd = [cc, "-E", "-std=c99", f"-I{INCLUDE}"]
    if isinstance(source, Path):
        r = subprocess.run([*cmd, str(source)], capture_output=True, text=True, check=True)
    else:
        r = subprocess.run([*cmd, "-x", "c", "-"], input=source, capture_output=True, text=True, check=True)
    current, out = None, {}
    for line in r.stdout.splitlines():
        m = _MARKER.match(line)
        if m:
            current = Path(m.group(2)).name
        else:
            out.setdefault(current, []).append(line)
    return {f: "\n".join(lines) for f, lines in out.items()}


def _arity(params):
    params = params.strip()
    return 0 if params in ("", "void") else params.count(",") + 1


def _axis_param(params):
    """The index of the parameter named axis (a general joint kernel's unit axis), else None."""
    names = [re.sub(r"\[.*", "", p).split()[-1].lstrip("*") for p in params.split(",") if p.strip()]
    return names.index("axis") if "axis" in names else None


def catalogue(cc=None):
    """{kernel: (header, arity, index of its axis parameter or None)}, {source file: [kernels]}."""
    cc = cc or os.environ.get("CC", "gcc")
    headers = sorted(p.name for p in (INCLUDE / "dyn2b").glob("*.h"))
    kernels = {}
    for h in headers:
        for f, text in _preprocessed(f"#include <dyn2b/{h}>\n", cc).items():
            if f != h:
                continue
            for name, params in _FUNCTION.findall(text):
                kernels.setdefault(name, (h, _arity(params), _axis_param(params)))
    sources = {}
    for c in sorted(SRC.glob("*.c")):
        if c.name == "export.c":          # re-emits the inline kernels for libdyn2b.so only
            continue
        text = _preprocessed(c, cc).get(c.name, "")
        sources[c.name] = sorted({name for name, _p in _FUNCTION.findall(text) if name in kernels})
    return kernels, sources


def joint_kernels(kernels):
    """[(family, kind, axis, kernel)]: axis x, y, z or general (the kernel takes the axis), none for a
    joint of several DoF; the family names what the kernel does, whatever the joint."""
    out = []
    for name in sorted(kernels):
        m = _JOINT.match(name)
        if not m:
            continue
        kind, axis, tail = m.group("kind"), m.group("axis"), m.group("tail")
        if not m.group("family") and tail and re.fullmatch(r"\w+_[xyz]", tail):
            tail, axis = tail[:-2], tail[-1]        # the kind first, the axis last: dyn2b_revolute_cs_pose_z
        family = "_".join(p for p in (m.group("family"), tail) if p)
        if not family:
            continue
        out.append((family if m.group("family") else "joint_" + family, kind,
                    axis or ("none" if kind in ("free", "spherical") else "general"), name))
    return out


def text(cc=None):
    kernels, sources = catalogue(cc)
    lines = ["% kernels.lp -- the dyn2b kernel catalogue (written by dyn2b/tools/kernels.py; do not edit).",
             "%",
             "%   kernel(K, Header, Arity): dyn2b function K is declared in dyn2b/include/dyn2b/Header and",
             "%                             takes Arity parameters.",
             "%   kernel_source(K, File): K is defined in dyn2b/src/File (compiled and linked when called).",
             "%   joint_kernel(Family, Kind, Axis, K): K is kernel Family for a joint of kind Kind (revolute_cs:",
             "%                             a revolute joint given cos and sin of its angle) about or along",
             "%                             principal axis Axis (x, y, z), a general axis it takes as a",
             "%                             parameter (general), or none (a joint of several DoF).",
             "%   axis_param(K, I):          K's parameter I (0: the first) is the unit axis of a general joint.",
             ""]
    lines += [f'kernel({k}, "{h}", {a}).' for k, (h, a, _x) in sorted(kernels.items())]
    lines.append("")
    lines += [f'kernel_source({k}, "{f}").' for f, ks in sorted(sources.items()) for k in ks]
    lines.append("")
    lines += [f"joint_kernel({f}, {kind}, {axis}, {k})." for f, kind, axis, k in joint_kernels(kernels)]
    lines.append("")
    lines += [f"axis_param({k}, {x})." for k, (_h, _a, x) in sorted(kernels.items()) if x is not None]
    return "\n".join(lines) + "\n"


def main(argv):
    new = text()
    if "--check" in argv:
        if not OUT.exists() or OUT.read_text() != new:
            print(f"{OUT} is not dyn2b/tools/kernels.py's output: run it", file=sys.stderr)
            return 1
        return 0
    OUT.write_text(new)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
