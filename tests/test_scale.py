"""Synthesis at scale: validation once per model and shared across queries, the query validated
alone, the same errors as validating the union, and generated C with no line or string that grows past
C99's 4095 characters."""
import json
import shutil

import pytest

from kinlog.base.errors import ModelError
from kinlog.translator import cache, validate as V
from kinlog.translator.load import load_models

from conftest import ROOT
GEN3 = sorted((ROOT / "models" / "kinova-gen3").glob("*.jsonld"))
QUERIES = ROOT / "models" / "queries"


@pytest.fixture
def runs(monkeypatch, tmp_path):
    """Every pyshacl run: the focus nodes it was limited to (None: the whole graph) and the graph's size."""
    monkeypatch.setenv("KINLOG_CACHE", str(tmp_path / "cache"))
    seen = []
    orig = V._run

    def spy(loaded, shapes, focus_nodes=None):
        seen.append((None if focus_nodes is None else sorted(map(str, focus_nodes)), len(loaded.triples)))
        return orig(loaded, shapes, focus_nodes)
    monkeypatch.setattr(V, "_run", spy)
    return seen


def test_second_query_does_not_validate_the_robot_again(runs):
    cache.translate(GEN3 + [QUERIES / "rnea.jsonld"])
    assert len(runs) == 2 and runs[0][0] is None            # the robot, then the query
    robot_size = runs[0][1]
    assert runs[1][0] == ["https://w3id.org/kinlog/queries/kinova-gen3/rnea"]
    del runs[:]
    cache.translate(GEN3 + [QUERIES / "aba.jsonld"])
    assert len(runs) == 1, runs                            # only the new query
    focus, size = runs[0]
    assert focus is not None and size < robot_size / 5      # its own triples and the nodes it names


def test_query_validated_alone_gives_the_unions_error(runs, tmp_path):
    q = json.loads((QUERIES / "rnea.jsonld").read_text())
    bad = tmp_path / "bad-query.jsonld"
    joint = next(s for s in _subjects(GEN3) if "/joint" in s)
    q["@graph"][0]["root"] = joint          # the root must be a frame: name a joint instead
    bad.write_text(json.dumps(q))
    with pytest.raises(ModelError) as split:
        cache.translate(GEN3 + [bad])
    with pytest.raises(ModelError) as union:
        V.validate(load_models(GEN3 + [bad]))
    assert str(split.value) == str(union.value)
    msg = str(split.value)
    assert ("root frame" in msg or "kl:root" in msg) and joint in msg, msg
    # the robot itself was validated and remembered: a good query after the bad one validates only itself
    del runs[:]
    cache.translate(GEN3 + [QUERIES / "fpk.jsonld"])
    assert len(runs) == 1 and runs[0][0] is not None


def test_model_error_is_the_unions(runs, tmp_path):
    d = tmp_path / "gen3"
    d.mkdir()
    for f in GEN3:
        shutil.copy(f, d / f.name)
    kin = d / "robot.kin-chain.jsonld"
    doc = json.loads(kin.read_text())
    _drop_first(doc, "common-axis")
    kin.write_text(json.dumps(doc))
    files = sorted(d.glob("*.jsonld")) + [QUERIES / "rnea.jsonld"]
    with pytest.raises(ModelError) as split:
        cache.translate(files)
    with pytest.raises(ModelError) as union:
        V.validate(load_models(files))
    assert str(split.value) == str(union.value)
    assert "axis" in str(split.value)
    assert not list(cache.kpaths.cache_dir("shacl").glob("*"))    # only conforming results are kept


def test_query_stating_about_a_robot_node_validates_the_union(tmp_path):
    """A query file that says something about a robot node (here: types the root frame as a query) is not
    a query only, so the split does not apply and the union is validated."""
    q = json.loads((QUERIES / "rnea.jsonld").read_text())
    q["@graph"].append({"@id": q["@graph"][0]["root"], "@type": "Query", "solver": "FPK"})
    f = tmp_path / "q.jsonld"
    f.write_text(json.dumps(q))
    assert cache._query_part(load_models(GEN3 + [f])) == ((), ())
    files, focus = cache._query_part(load_models(GEN3 + [QUERIES / "rnea.jsonld"]))
    assert [p.name for p in files] == ["rnea.jsonld"] and [str(x) for x in focus] == [
        "https://w3id.org/kinlog/queries/kinova-gen3/rnea"]


def _subjects(files):
    return [str(s) for s in load_models(files).triples._spo]


def _drop_first(doc, key):
    """Remove the first property whose name ends with `key` anywhere in a JSON-LD document."""
    stack = [doc]
    while stack:
        v = stack.pop(0)
        if isinstance(v, dict):
            for k in list(v):
                if k.split(":")[-1].split("#")[-1] == key:
                    del v[k]
                    return
            stack.extend(v.values())
        elif isinstance(v, list):
            stack.extend(v)
    raise AssertionError(f"no {key} in the document")


def test_large_tree_c_has_no_line_growing_with_the_model(tmp_path, monkeypatch):
    """C99 guarantees lines and string literals of 4095 characters; the demo's printf format held one
    conversion per output value and the header's comment one name per joint (about 500 and 700 joints
    broke the build). A 200-joint tree's C (solver, header, demo) has no line over 1000 characters (a
    constant of 12 doubles is the longest fixed line, ~400); the old lines, ~6 characters per joint, were
    ~1200 here, so this fails on the old templates."""
    monkeypatch.setenv("KINLOG_CACHE", str(tmp_path / "cache"))
    from conftest import write_tree_urdf
    from kinlog import pipeline
    from kinlog.translator.urdf import import_urdf
    n = 200
    files = import_urdf(write_tree_urdf(tmp_path / "t.urdf", n, seed=3), tmp_path / "model")
    models = [f for f in files if "queries" not in f.parts]
    query = next(f for f in files if f.name.endswith("-rnea.jsonld"))
    syn = pipeline.synthesize(models, query, robot="tree", query="rnea", validate_models=False)
    c_files = {k: t for k, t in syn.files.items() if k.endswith((".c", ".h"))}
    assert len(c_files) >= 3
    for name, text in c_files.items():
        longest = max(text.splitlines(), key=len)
        assert len(longest) < 1000, f"{name}: a line of {len(longest)} characters"
    demo = next(t for k, t in c_files.items() if k.endswith("_demo.c"))
    assert f"i < {n}" in demo            # the torques are printed by a loop over all n joints
    header = next(t for k, t in c_files.items() if k.endswith(".h"))
    assert all(j["name"] in header for j in syn.ir["joints"])   # every joint still named in the header
