"""The dyn2b kernel catalogue (rules/kernels.lp) is dyn2b/tools/kernels.py's output for the headers as they
are, and names every kernel the headers define, the macro-made ones too."""
import subprocess
import sys

import pytest

from kinlog.base.errors import KinlogError
from kinlog.codegen import build

from conftest import ROOT


def test_catalogue_is_the_tools_output():
    r = subprocess.run([sys.executable, str(ROOT / "dyn2b" / "tools" / "kernels.py"), "--check"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_catalogue_has_macro_made_kernels_and_their_headers():
    headers, sources = build.dyn2b_index()
    # defined by DYN2B_POSE_COMPOSE_REVOLUTE_AXIS(dyn2b_pose_compose_revolute_cs_z, ...) in joint.h
    assert headers["dyn2b_pose_compose_revolute_cs_z"] == "joint.h"
    assert headers["dyn2b_aba_project_revolute_y"] == "aba.h"
    assert headers["dyn2b_root_acc"] == "rootframe.h"
    assert headers["dyn2b_svd_solve"] == "solve_policy.h"
    # dyn2b/src's functions (BLAS and LAPACK wrappers) are declared in the headers too
    assert sources["linalg.c"] and all(k in headers for k in sources["linalg.c"])
    assert build.headers_for(["dyn2b_pose_compose_revolute_cs_z", "dyn2b_rnea_body_wrench"]) == ["inertia.h", "joint.h"]


def test_catalogue_line_that_is_no_fact_is_refused(tmp_path, monkeypatch):
    bad = tmp_path / "kernels.lp"
    bad.write_text('kernel(dyn2b_x, "x.h", 1).\nkernel(dyn2b_y "y.h").\n')
    monkeypatch.setattr(build, "CATALOGUE", bad)
    build.dyn2b_index.cache_clear()
    try:
        with pytest.raises(KinlogError, match="kernels.lp:2: not a kernel catalogue fact"):
            build.dyn2b_index()
    finally:
        build.dyn2b_index.cache_clear()
