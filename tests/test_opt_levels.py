"""A solver's numbers do not depend on the optimization level it is compiled at (KINLOG_OPT,
codegen/build.py): every named query on the Gen3 (hybrid and impulse dynamics on the UR5's tool), and floating-base, kernels-form and loop solvers,
compiled at -O2 (what users get unless they say otherwise) and at -O0 (what `make test` compiles the
rest of the suite at), give the same bits on random states. It is also the suite's check that the
generated C compiles at -O2 with -Wall -Wextra -Werror, whose flow-based warnings (-Wmaybe-uninitialized)
only -O1 and above give."""
import numpy as np
import pytest

import kinlog
from kinlog import catalog
from conftest import QUERIES, gen3_files, rng
from kinlog.base.errors import KinlogError
from kinlog.codegen import build
from kinlog.targets import urdf_path

CONSTRAINED = {"hd": {"constraints": {"tool0": "6d"}}, "impulse": {"contacts": {"tool0": "3d"}}}
NAMED = sorted(set(catalog.QUERIES) - set(CONSTRAINED))


def _at(level, monkeypatch, *args, **kw):
    monkeypatch.setenv("KINLOG_OPT", level)
    return kinlog.synthesize(*args, **kw)


def _same_bits(models, query, monkeypatch, seed=0, **kw):
    fast = _at("-O0", monkeypatch, models, query, **kw)
    opt = _at("-O2", monkeypatch, models, query, **kw)
    assert fast.directory != opt.directory, "the cache must key a solver by its optimization level"
    g = rng(seed)
    for _ in range(5):
        args = {i["name"]: g.uniform(-1.0, 1.0, i["size"]) for i in opt.interface["inputs"]}
        a, b = fast(**args), opt(**args)
        assert a.keys() == b.keys()
        for name in a:
            x, y = np.asarray(a[name], float), np.asarray(b[name], float)
            assert x.shape == y.shape
            assert np.array_equal(x.view(np.uint64), y.view(np.uint64)), \
                f"{query}: {name} differs between -O0 and -O2 (max |diff| {np.nanmax(np.abs(x - y))})"


@pytest.mark.parametrize("query", NAMED)
def test_every_named_query_on_the_gen3(query, monkeypatch):
    _same_bits(gen3_files(), query, monkeypatch)


@pytest.mark.parametrize("query", sorted(CONSTRAINED))
def test_constrained_queries_on_the_ur5(query, monkeypatch):
    _same_bits(urdf_path("ur5"), query, monkeypatch, **CONSTRAINED[query])


@pytest.mark.parametrize("query", ["aba", "crba", "rnea_derivatives", "centroidal"])
def test_a_floating_base(query, monkeypatch):
    _same_bits(urdf_path("solo12"), query, monkeypatch, robot="solo12_ff", floating_base=True)


@pytest.mark.parametrize("query", ["aba", "jacobian"])
def test_the_kernels_form(query, monkeypatch):
    _same_bits(gen3_files(), query, monkeypatch, policies={"specialize": "kernels"})


def test_a_bad_level_is_refused_in_the_users_words(monkeypatch):
    monkeypatch.setenv("KINLOG_OPT", "-O9")
    with pytest.raises(KinlogError, match=r"KINLOG_OPT='-O9' is not an optimization level"):
        kinlog.synthesize(gen3_files(), "fpk")
    monkeypatch.setenv("KINLOG_OPT", "-O2")
    assert "-O2" in build.toolchain_id().split("\0")
    monkeypatch.setenv("KINLOG_OPT", "-O0")
    assert "-O0" in build.toolchain_id().split("\0") and "-O2" not in build.toolchain_id().split("\0")


@pytest.mark.parametrize("query", ["fpk", "fd"])
def test_a_closed_loop(query, monkeypatch):
    folder = QUERIES.parent / "fourbar"
    _same_bits(sorted(folder.glob("*.jsonld")), folder / "queries" / f"{query}.jsonld", monkeypatch, robot="fourbar")
