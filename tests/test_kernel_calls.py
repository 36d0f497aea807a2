"""Every dyn2b kernel a generated solver calls is named by a proven fact (rules/calls.lp call/4, trig/1)
that the independent checker verifies: the Gen3 RNEA (JSON-LD), the Panda CRBA and ABA (URDF) and the
solo12 floating-base RNEA, in the kernels form (policy specialize=kernels; the default scalar form's
statements are proven by proofs/scalar, tests/test_specialize.py). A bundle whose kernel choice or calls
were edited is rejected."""
import json
import re
import shutil
import subprocess
import sys

import pytest

from conftest import ROOT

KINLOG = [sys.executable, "-m", "kinlog", "--quiet"]
_MARKER = re.compile(r"^    /\* (\d+): (\w+) \*/$", re.M)
_CALL = re.compile(r"\b(dyn2b_\w+)\s*\(")

TARGETS = [("gen3", "rnea"), ("panda", "crba"), ("panda", "aba"), ("solo12", "ff-rnea")]


@pytest.fixture(scope="module", params=TARGETS, ids=["-".join(t) for t in TARGETS])
def target(request, tmp_path_factory):
    from kinlog.targets import build_target
    robot, query = request.param
    out = tmp_path_factory.mktemp("calls") / f"{robot}-{query}"
    # the kernels form (the scalar default prints the traced scalars instead, proven by proofs/scalar)
    build_target(robot, query, out, proofs=True, policies={"specialize": "kernels"})
    ir = json.loads((out / "ir.json").read_text())
    c = (out / f"{ir['function']}.c").read_text()
    return out, ir, c


def check(bundle):
    return subprocess.run([*KINLOG, "check-proofs", str(bundle), "--rules", str(ROOT / "rules")],
                          capture_output=True, text=True, cwd=ROOT)


def blocks(c_text):
    """{closure name: the C text of its statements} of a straight-line solver, and the text before them."""
    marks = list(_MARKER.finditer(c_text))
    assert marks, "no closure markers"
    body_end = c_text.index("\n}\n", marks[-1].end())
    out = {}
    for m, nxt in zip(marks, marks[1:] + [None]):
        out[m.group(2)] = c_text[m.end():nxt.start() if nxt else body_end]
    return out, c_text[:marks[0].start()]


def test_every_kernel_call_is_a_proven_fact(target):
    out, ir, c_text = target
    proven = set(json.loads((out / "proofs" / "proofs.json").read_text())["nodes"])
    per_closure, prologue = blocks(c_text)
    assert set(per_closure) == set(ir["schedule"])
    n = 0
    for name, text in per_closure.items():
        closure = ir["closures"][name]
        called = _CALL.findall(text)
        assert called, f"{name} calls no kernel"
        assert "calls" in closure, f"{name}: the C calls {called}, the IR names no calls"
        assert called == [k["kernel"] for k in closure["calls"]], name
        atoms = [a for a in closure["derived_from"] if a.startswith("call(")]
        assert len(atoms) == len(called) and all(a in proven for a in atoms), name
        for k, kernel in enumerate(called, 1):      # call(C, K, Kernel, Args) of this closure, step K
            assert f"call({closure['term']},{k},{kernel},(" in {a[:len(f"call({closure['term']},{k},{kernel},(")]
                                                               for a in atoms}, (name, k, kernel)
        n += len(called)
    # the up-front cos/sin: one angle per proven trig(J), two neighbours per dyn2b_sincos2
    angles = set()
    for m in re.finditer(r"dyn2b_sincos(2?)\(q(?: \+ |\[)(\d+)", prologue + "".join(per_closure.values())):
        first = int(m.group(2))
        angles |= {first, first + 1} if m.group(1) else {first}
    assert angles == {t["q_index"] for t in ir.get("trig", [])}
    assert all(t["derived_from"] in proven for t in ir.get("trig", []))
    assert n > 0
    r = check(out / "proofs")
    assert r.returncode == 0 and "VERIFIED" in r.stdout, r.stdout + r.stderr


def test_headers_are_those_of_the_called_kernels(target):
    from kinlog.codegen.build import dyn2b_index
    _out, ir, c_text = target
    headers, _ = dyn2b_index()
    included = set(re.findall(r"#include <dyn2b/([\w.]+)>", c_text))
    called = set(_CALL.findall(c_text.split(f"void {ir['function']}_batch")[0]))
    declared = {headers[k] for k in called}
    # every dyn2b header includes common.h, which is named only when nothing else is
    assert included == (declared - {"common.h"} or {"common.h"})


def _copy(out, tmp_path):
    dst = tmp_path / "bundle"
    shutil.copytree(out / "proofs", dst)
    return dst


def test_kernel_choice_edited_is_rejected(target, tmp_path):
    """A joint kernel swapped for another axis's in the IR and in every proof fact: the catalogue names no
    such joint kernel, so the call's proof does not check."""
    out, ir, _c = target
    b = _copy(out, tmp_path)
    kernel = next(k["kernel"] for n in ir["schedule"] for k in ir["closures"][n].get("calls", [])
                  if re.search(r"_(revolute|prismatic)_[xyz]$", k["kernel"]))
    other = kernel[:-1] + {"x": "y", "y": "z", "z": "x"}[kernel[-1]]
    for f in ("ir.json", "proofs.json"):
        (b / f).write_text((b / f).read_text().replace(kernel, other))
    r = check(b)
    assert r.returncode == 1 and "REJECTED" in r.stdout, r.stdout


def test_call_edited_in_the_ir_is_rejected(target, tmp_path):
    out, ir, _c = target
    b = _copy(out, tmp_path)
    name = next(n for n in ir["schedule"] if len(ir["closures"][n].get("calls", [])) >= 2)
    ir = json.loads((b / "ir.json").read_text())
    calls = ir["closures"][name]["calls"]
    calls[0], calls[1] = calls[1], calls[0]
    (b / "ir.json").write_text(json.dumps(ir))
    r = check(b)
    assert r.returncode == 1 and name in r.stdout, r.stdout


def test_call_dropped_from_the_ir_is_rejected(target, tmp_path):
    out, ir, _c = target
    b = _copy(out, tmp_path)
    name = ir["schedule"][-1]
    ir = json.loads((b / "ir.json").read_text())
    c = ir["closures"][name]
    c["calls"].pop()
    (b / "ir.json").write_text(json.dumps(ir))
    r = check(b)
    assert r.returncode == 1 and name in r.stdout, r.stdout


def test_joint_layout_edited_in_the_ir_is_rejected(target, tmp_path):
    """The slices q, qd, qdd and tau are indexed by (rules/joint_order.lp idx_q, idx_v): the checker derives
    them itself, so two joints' slices swapped in the IR are rejected."""
    out, _ir, _c = target
    b = _copy(out, tmp_path)
    ir = json.loads((b / "ir.json").read_text())
    a, z = ir["joints"][0], ir["joints"][-1]
    assert a["idx_v"] != z["idx_v"]
    for key in ("idx_q", "idx_v"):
        a[key], z[key] = z[key], a[key]
    (b / "ir.json").write_text(json.dumps(ir))
    r = check(b)
    assert r.returncode == 1 and "idx_v" in r.stdout and a["iri"] in r.stdout, r.stdout
