"""A robot's facts shared by its queries (translator/cache.py facts_for): the model's part of the
fact base is cached by the model files alone, so a new query loads, validates and flattens only the query
file. The fact base must be the one flattening the union gives (facts, sources, order, numbers, files),
cold or with the model cached, and every error the union's."""
import json
from pathlib import Path

import pytest

from kinlog.base.errors import ModelError
from kinlog.base.paths import cache_dir
from kinlog.translator import cache, load as L, validate as V
from kinlog.translator.facts import flatten
from kinlog.translator.load import load_models

ROOT = Path(__file__).resolve().parent.parent
GEN3 = sorted((ROOT / "models" / "kinova-gen3").glob("*.jsonld"))
QUERIES = ROOT / "models" / "queries"
WORLD = "https://w3id.org/kinlog/robots/kinova/gen3/7dof/world-frame"


@pytest.fixture(autouse=True)
def fresh_cache(monkeypatch, tmp_path):
    monkeypatch.setenv("KINLOG_CACHE", str(tmp_path / "cache"))


@pytest.fixture
def spy(monkeypatch):
    """The files of every load_models call, and how many whole translations ran."""
    seen = {"loads": [], "translations": 0}
    orig_load, orig_translate = L.load_models, cache._translate

    def load_spy(paths, *a, **k):
        seen["loads"].append([Path(p).name for p in paths])
        return orig_load(paths, *a, **k)

    def translate_spy(*a, **k):
        seen["translations"] += 1
        return orig_translate(*a, **k)
    monkeypatch.setattr(L, "load_models", load_spy)
    monkeypatch.setattr(cache, "_translate", translate_spy)
    return seen


def union(paths, validate=True):
    """The fact base as translating the union gives it: load everything, validate the whole graph,
    flatten the whole graph (no cache)."""
    loaded = load_models(paths)          # the function itself, not the spy
    if validate:
        V.validate(loaded)
    return flatten(loaded)


def union_error(paths, validate=True):
    with pytest.raises(ModelError) as e:
        union(paths, validate)
    return str(e.value)


def same(fb, expected):
    """Equal fact bases, fact by fact and in the same order (the rules and error messages read the
    first fact naming a node)."""
    assert list(fb.facts.items()) == list(expected.facts.items())
    assert fb.numbers == expected.numbers
    assert fb.files == expected.files


def model_entries():
    return sorted(p for p in cache_dir("model-facts").glob("*") if not p.name.startswith("about-"))


def gen3_query(tmp_path, name, **kwargs):
    from kinlog.pipeline import write_query
    return write_query(tmp_path / f"{name}.jsonld", name, **kwargs)


def queries(tmp_path):
    """Gen3's own query files, and one with a gravity of its own (its AccelerationTwistCoordinate sits
    in the query part beside the model's), a frame Jacobian and a query with policies."""
    own = [QUERIES / f"{q}.jsonld" for q in ("rnea", "aba", "fpk", "jacobian", "achd")]
    gravity = gen3_query(tmp_path, "aba", root=WORLD, gravity=(0.0, 0.0, -9.81))
    # its acceleration's IRI sorts before the model's: the union interleaves the parts' rows
    first = tmp_path / "aba-first.jsonld"
    first.write_text(gravity.read_text().replace("urn:kinlog:query:aba:base-acceleration", "https://a.example/acc"))
    return [q for q in own if q.exists()] + [
        gen3_query(tmp_path, "rnea", root=WORLD, gravity=(0.0, 0.0, -9.81)), first,
        gen3_query(tmp_path, "jacobian", root=WORLD, outputs=[("jacobian", WORLD)]),
        # kl:Policy nodes are the query's too (pipeline.policy_nodes)
        gen3_query(tmp_path, "aba", root=WORLD, gravity=(0.0, 0.0, -9.81),
                   policies={"articulated_inertia": "cached", "constraint_solve": "damped(1e-4)"})]


@pytest.mark.parametrize("validate", [True, False])
def test_gen3_queries_give_the_unions_facts(tmp_path, spy, validate):
    qs = queries(tmp_path)
    for i, q in enumerate(qs):
        spy["translations"] = 0
        fb = cache.facts_for(GEN3 + [q], validate_models=validate)
        same(fb, union(GEN3 + [q], validate))
        if i > 0 and q.name != "achd.jsonld":          # the model's facts came from its own entry
            assert spy["translations"] == 0, q
        again = cache.facts_for(GEN3 + [q], validate_models=validate)   # the query's own entry
        same(again, fb)
    assert model_entries()


def test_order_is_the_same_cold_and_cached(tmp_path, monkeypatch):
    qs = queries(tmp_path)
    cache.facts_for(GEN3 + [qs[0]])
    cached = [cache.facts_for(GEN3 + [q]) for q in qs[1:]]
    for q, fb in zip(qs[1:], cached):
        monkeypatch.setenv("KINLOG_CACHE", str(tmp_path / f"cold-{q.name}"))
        cold = cache.facts_for(GEN3 + [q])
        same(fb, cold)
        _loaded, translated = cache.translate(GEN3 + [q])     # not cached at all
        same(translated, cold)


def test_second_query_loads_only_the_query(tmp_path, spy):
    qs = queries(tmp_path)
    cache.facts_for(GEN3 + [qs[0]])
    for q in qs[1:3]:
        del spy["loads"][:]
        spy["translations"] = 0
        cache.facts_for(GEN3 + [q])
        assert spy["loads"] == [[q.name]]                # no model file, so no union graph either
        assert spy["translations"] == 0


def test_imported_urdf(tmp_path, spy):
    from conftest import write_tree_urdf
    from kinlog.pipeline import root_frame, write_query
    from kinlog.translator.urdf import import_urdf
    write_tree_urdf(tmp_path / "tree.urdf", 12, seed=3)
    for urdf in (ROOT / "tests" / "data" / "gen3.urdf", tmp_path / "tree.urdf"):
        files = import_urdf(urdf, tmp_path / urdf.stem)
        spy["translations"] = 0
        root = root_frame(files)                 # the model alone, unvalidated: kept as a model part
        assert spy["translations"] == 1
        qs = [write_query(tmp_path / f"{urdf.stem}-{s}.jsonld", s, root=root,
                          gravity=(0.0, 0.0, -9.81) if s in ("rnea", "aba") else None)
              for s in ("rnea", "aba", "fpk", "crba")]
        for validate in (False, True):
            for i, q in enumerate(qs):
                spy["translations"] = 0
                same(cache.facts_for(files + [q], validate_models=validate), union(files + [q], validate))
                assert spy["translations"] == (1 if validate and i == 0 else 0)


@pytest.mark.parametrize("validate", [True, False])
def test_a_model_alone_is_its_queries_model_part(tmp_path, spy, validate):
    """The facts of the model files alone (a named query's root frame asks for them first) are kept
    as the model part: the query's translation then loads only the query, and gives the union's facts."""
    model = cache.facts_for(GEN3, validate_models=validate)
    same(model, union(GEN3, validate))
    assert spy["translations"] == 1 and len(model_entries()) == 1
    for q in queries(tmp_path)[:2]:
        del spy["loads"][:]
        spy["translations"] = 0
        same(cache.facts_for(GEN3 + [q], validate_models=validate), union(GEN3 + [q], validate))
        assert spy["loads"] == [[q.name]] and spy["translations"] == 0


def test_a_model_with_a_query_of_its_own_is_not_a_model_part(tmp_path, spy):
    """Files with a kl:Query that does not split off (its file states a model node too): their facts
    are the union's and are not kept as a model part (a model part has no query)."""
    q = json.loads((QUERIES / "fpk.jsonld").read_text())
    mixed = tmp_path / "with-query.jsonld"
    mixed.write_text(json.dumps({"@context": q["@context"], "@graph": q["@graph"] + [
        {"@id": "rob:world-frame", "http://www.w3.org/2000/01/rdf-schema#comment": "a model node"}]}))
    files = GEN3 + [mixed]
    same(cache.facts_for(files, validate_models=False), union(files, False))
    assert model_entries() == []


def test_query_before_the_model_is_not_split(tmp_path, spy):
    paths = [QUERIES / "rnea.jsonld"] + GEN3
    cache.facts_for(GEN3 + [QUERIES / "aba.jsonld"])
    spy["translations"] = 0
    same(cache.facts_for(paths), union(paths))
    assert spy["translations"] == 1


def _edited(tmp_path, query, key, value):
    """A copy of a project query with one property of its node changed."""
    q = json.loads((QUERIES / query).read_text())
    q["@graph"][0][key] = value
    out = tmp_path / f"edited-{key}.jsonld"
    out.write_text(json.dumps(q))
    return out


def bad_solver(tmp_path):
    return _edited(tmp_path, "rnea.jsonld", "solver", "kl:NoSuchSolver")


def missing_root(tmp_path):
    return _edited(tmp_path, "fpk.jsonld", "root", "rob:no-such-frame")


@pytest.mark.parametrize("make", [bad_solver, missing_root])
@pytest.mark.parametrize("validate", [True, False])
def test_bad_query_gives_the_unions_error(tmp_path, make, validate):
    bad = make(tmp_path)
    expected = None
    try:
        union(GEN3 + [bad], validate)
    except ModelError as e:
        expected = str(e)
    cache.facts_for(GEN3 + [QUERIES / "rnea.jsonld"], validate_models=validate)   # the model is cached
    if expected is None:            # unvalidated, a missing root is for the rules to report
        same(cache.facts_for(GEN3 + [bad], validate_models=validate), union(GEN3 + [bad], validate))
        return
    with pytest.raises(ModelError) as split:
        cache.facts_for(GEN3 + [bad], validate_models=validate)
    assert str(split.value) == expected
    assert str(bad) in expected


def _drop_first(doc, key):
    if isinstance(doc, dict):
        if key in doc:
            del doc[key]
            return True
        return any(_drop_first(v, key) for v in doc.values())
    if isinstance(doc, list):
        return any(_drop_first(v, key) for v in doc)
    return False


def test_model_flatten_error_is_the_unions(tmp_path):
    """Unvalidated, a coordinate without as-seen-by fails the model part's flattening: the union is
    flattened instead and its error is the one reported."""
    d = tmp_path / "gen3"
    d.mkdir()
    dropped = False
    for f in GEN3:
        doc = json.loads(f.read_text())
        if not dropped and "as-seen-by" in f.read_text():
            dropped = _drop_first(doc, "as-seen-by")
        (d / f.name).write_text(json.dumps(doc))
    assert dropped
    paths = sorted(d.glob("*.jsonld")) + [QUERIES / "rnea.jsonld"]
    expected = union_error(paths, validate=False)
    with pytest.raises(ModelError) as split:
        cache.facts_for(paths, validate_models=False)
    assert str(split.value) == expected and "as-seen-by" in expected


def test_damaged_entries_are_recomputed(tmp_path, spy):
    qs = queries(tmp_path)
    cache.facts_for(GEN3 + [qs[0]])
    entries = model_entries()
    assert len(entries) == 1
    for damage in ("{not json", json.dumps({"format": 2, "strings": [], "facts": [[0, [5], 0, 0, 0, 0]]})):
        entries[0].write_text(damage)
        for p in cache_dir("model-facts").glob("about-*"):
            p.write_text("[[1, 2")
        spy["translations"] = 0
        same(cache.facts_for(GEN3 + [qs[1]]), union(GEN3 + [qs[1]]))
        assert spy["translations"] == 1                  # translated again, and the entry rewritten
        for p in cache_dir("facts").glob("*"):
            p.unlink()
        spy["translations"] = 0
        same(cache.facts_for(GEN3 + [qs[2]]), union(GEN3 + [qs[2]]))
        assert spy["translations"] == 0
    # a query's entry names the model's: without it, the query is recomputed, not trusted
    cache.facts_for(GEN3 + [qs[1]])
    entries[0].unlink()
    spy["translations"] = 0
    same(cache.facts_for(GEN3 + [qs[1]]), union(GEN3 + [qs[1]]))
    assert spy["translations"] == 1


def test_warnings_are_reissued_with_the_model_cached(tmp_path):
    """A model file whose contexts are not the project's loads with a warning for its ignored terms;
    a second query over the cached model gives it again."""
    d = tmp_path / "gen3"
    d.mkdir()
    for f in GEN3:
        (d / f.name).write_text(f.read_text())
    ctx = d / "contexts" / "ctx.jsonld"     # a context not the project's (beside the model, where a
    ctx.parent.mkdir()                      # model's contexts are read from): an unknown term is a warning
    ctx.write_text(json.dumps({"@context": {"ex": "urn:ex:", "p": "ex:p"}}))
    (d / "zz-extra.jsonld").write_text(json.dumps({"@context": ctx.as_uri(), "@id": "ex:s", "p": 1, "typo": 2}))
    model = sorted(d.glob("*.jsonld"))
    from kinlog.base.errors import KinlogWarning
    got = []
    for q in ("rnea", "aba"):
        with pytest.warns(KinlogWarning) as w:
            same(cache.facts_for(model + [QUERIES / f"{q}.jsonld"]), union(model + [QUERIES / f"{q}.jsonld"]))
        got.append([str(x.message) for x in w])
    assert got[0] == got[1] and any("zz-extra" in m for m in got[0])


RDF_NS = "http://www.w3.org/1999/02/22-rdf-syntax-ns#"
LINEAR = "https://comp-rob2b.github.io/metamodels/geometry/coordinates#linear-acceleration"


def test_a_query_reading_a_model_node_takes_the_union(tmp_path):
    """The query's gravity is a list whose last node is stated by a model file: alone, the query reads
    three numbers; in the union, four (an error). The query's flattening read a node of the model, so
    the union is flattened, and its error is the one reported."""
    extra = tmp_path / "zz-list.jsonld"
    extra.write_text(json.dumps({"@id": "https://a.example/m", RDF_NS + "first": {"@value": 4.0},
                                 RDF_NS + "rest": {"@id": RDF_NS + "nil"}}))
    model = GEN3 + [extra]
    q = json.loads(gen3_query(tmp_path, "aba", root=WORLD, gravity=(0.0, 0.0, -9.81)).read_text())
    acc = q["@graph"][1]
    acc[LINEAR] = {"@id": "https://a.example/l1"}
    q["@graph"] += [{"@id": f"https://a.example/l{i}", RDF_NS + "first": {"@value": float(i)},
                     RDF_NS + "rest": {"@id": f"https://a.example/l{i + 1}" if i < 3 else "https://a.example/m"}}
                    for i in (1, 2, 3)]
    bad = tmp_path / "list-query.jsonld"
    bad.write_text(json.dumps(q))
    expected = union_error(model + [bad], validate=False)
    assert "has 4" in expected
    cache.facts_for(model + [QUERIES / "rnea.jsonld"], validate_models=False)    # the model is cached
    with pytest.raises(ModelError) as split:
        cache.facts_for(model + [bad], validate_models=False)
    assert str(split.value) == expected


def test_a_model_reading_a_query_node_takes_the_union(tmp_path):
    """A model list ends in a node no model file states (three numbers, alone); a query that states
    that node makes it four in the union (an error). The model's flattening read it, so the union is
    flattened, and its error is the one reported."""
    coords = "https://comp-rob2b.github.io/metamodels/geometry/coordinates#"
    extra = tmp_path / "zz-acc.jsonld"
    extra.write_text(json.dumps({"@graph": [
        {"@id": "https://a.example/acc", "@type": coords + "AccelerationTwistCoordinate",
         coords + "as-seen-by": {"@id": WORLD}, coords + "angular-acceleration": {"@list": [0.0, 0.0, 0.0]},
         LINEAR: {"@id": "https://a.example/a1"}}] + [
        {"@id": f"https://a.example/a{i}", RDF_NS + "first": {"@value": float(i)},
         RDF_NS + "rest": {"@id": f"https://a.example/a{i + 1}" if i < 3 else "https://a.example/x"}}
        for i in (1, 2, 3)]}))
    model = GEN3 + [extra]
    q = json.loads(gen3_query(tmp_path, "aba", root=WORLD, gravity=(0.0, 0.0, -9.81)).read_text())
    q["@graph"].append({"@id": "https://a.example/x", RDF_NS + "first": {"@value": 4.0},
                        RDF_NS + "rest": {"@id": RDF_NS + "nil"}})
    bad = tmp_path / "x-query.jsonld"
    bad.write_text(json.dumps(q))
    expected = union_error(model + [bad], validate=False)
    assert "has 4" in expected
    good = cache.facts_for(model + [QUERIES / "rnea.jsonld"], validate_models=False)   # the model is cached
    same(good, union(model + [QUERIES / "rnea.jsonld"], validate=False))
    with pytest.raises(ModelError) as split:
        cache.facts_for(model + [bad], validate_models=False)
    assert str(split.value) == expected


def test_generated_files_are_the_unions(monkeypatch):
    """Gen3's RNEA and ABA, each synthesized over the other's cached model, generate byte for byte what
    they generate from the union's facts."""
    from kinlog import pipeline
    expected = {}
    with monkeypatch.context() as m:
        m.setattr(pipeline, "facts_for", lambda paths, cmap=None, validate_models=True: union(paths, validate_models))
        for q in ("rnea", "aba"):
            expected[q] = pipeline.synthesize(GEN3, QUERIES / f"{q}.jsonld").files
    for first, second in (("aba", "rnea"), ("rnea", "aba")):
        cache.facts_for(GEN3 + [QUERIES / f"{first}.jsonld"])
        got = pipeline.synthesize(GEN3, QUERIES / f"{second}.jsonld").files
        assert set(got) == set(expected[second]) and "ir.json" in got
        for name, text in got.items():
            assert text == expected[second][name], name
