"""`make <robot>-<query>` targets: a representative subset is built with make, in a subprocess.

Each target must leave build/<target>/ with <fn>.c, <fn>.h, lib<fn>.so, the demo program (which runs and
exits 0), ir.json and a proof bundle that `kinlog check-proofs --rules rules` verifies. All targets are
built by `make check-targets` (too slow for the test suite); here only its recipe is checked, dry-run.
"""
import json
import os
import re
import subprocess
import sys

import pytest

from conftest import ROOT
from kinlog.targets import QUERY_NAMES, robots

PY = str(ROOT / ".venv" / "bin" / "python") if (ROOT / ".venv" / "bin" / "python").exists() else sys.executable
# one JSON-LD robot and two URDF robots; kinematics, inverse and forward dynamics
SUBSET = ["gen3-rnea", "panda-fpk", "ur5-aba"]


def make(*args, timeout=900):
    return subprocess.run(["make", "-s", "-C", str(ROOT), *args], capture_output=True, text=True, timeout=timeout)


def all_targets():
    """The Makefile's own list of targets (`make list`)."""
    r = make("list", timeout=120)
    assert r.returncode == 0, r.stderr
    return r.stdout.split()


@pytest.mark.parametrize("target", SUBSET)
def test_make_target(target):
    if target.split("-")[0] != "gen3":
        from kinlog.targets import example_robot_data
        try:
            example_robot_data()
        except FileNotFoundError as e:
            pytest.skip(str(e))
    r = make(target)
    assert r.returncode == 0, r.stdout + r.stderr
    d = ROOT / "build" / target
    fn = target.replace("-", "_")
    for name in (f"{fn}.c", f"{fn}.h", f"lib{fn}.so", f"{fn}_demo", "ir.json"):
        assert (d / name).is_file() and (d / name).stat().st_size > 0, d / name
    assert os.access(d / f"{fn}_demo", os.X_OK)
    ir = json.loads((d / "ir.json").read_text())
    assert ir["function"] == fn and ir["schedule"]
    assert f"void {fn}(" in (d / f"{fn}.h").read_text()
    demo = subprocess.run([str(d / f"{fn}_demo")], capture_output=True, text=True, timeout=60)
    assert demo.returncode == 0, demo.stderr
    assert "configuration 0" in demo.stdout
    assert (d / "proofs").is_dir() and (d / "proofs" / "manifest.json").is_file()
    chk = subprocess.run([PY, "-m", "kinlog", "check-proofs", str(d / "proofs"), "--rules", "rules"], cwd=ROOT,
                         capture_output=True, text=True, timeout=900)
    assert chk.returncode == 0, chk.stdout + chk.stderr
    assert "VERIFIED" in chk.stdout


def test_make_list_matches_kinlog_targets():
    """Every target is <robot>-<query> for a robot `kinlog list` knows; every robot has a target, and the
    open-chain robots (gen3 and the URDF robots) one for every query `kinlog list` names."""
    targets = all_targets()
    assert len(targets) == len(set(targets))
    known = {r.name: r for r in robots()}
    by_robot = {}
    for t in targets:
        robot, query = t.split("-", 1)
        assert robot in known, t
        by_robot.setdefault(robot, set()).add(query)
    assert set(by_robot) == set(known)
    for name, r in known.items():
        if name == "gen3" or r.kind == "urdf":
            assert set(QUERY_NAMES) <= by_robot[name], name


def test_check_targets_builds_and_verifies_every_target():
    """Dry run: every target is built, its proofs are checked against rules/, and its demo runs."""
    r = make("-n", "check-targets", timeout=120)
    assert r.returncode == 0, r.stderr
    for t in all_targets():
        robot, query = t.split("-", 1)
        assert re.search(rf"-m kinlog\.targets {robot} {query} build/{t}$", r.stdout, re.M), t
        assert re.search(rf"-m kinlog check-proofs build/{t}/proofs --rules rules$", r.stdout, re.M), t
    assert "_demo" in r.stdout
