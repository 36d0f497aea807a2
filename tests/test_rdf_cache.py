"""The per-file RDF cache (translator/cache.py RdfCache, through cache.load): a file expanded before skips
PyLD, gives the same triples, and any change to what the expansion read makes it expand again."""
import json
import warnings

import pytest
from pyld import jsonld

from kinlog.base import seal
from kinlog.base.errors import CacheWarning, KinlogWarning
from kinlog.translator import cache
from kinlog.translator.facts import flatten
from kinlog.translator.load import load_models as load_uncached

from conftest import GEN3

GEN3_FILES = sorted(GEN3.glob("*.jsonld"))


@pytest.fixture
def rdf_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("KINLOG_CACHE", str(tmp_path))
    return tmp_path / "rdf"


def load_models(paths, extra_context_map=None):
    return cache.load(paths, extra_context_map)


def _snapshot(loaded):
    return sorted(loaded.triples, key=repr), sorted((repr(k), repr(v)) for k, v in loaded.origin.items())


def test_hit_skips_pyld_and_gives_the_same_triples_and_facts(rdf_cache, monkeypatch):
    first = load_models(GEN3_FILES)
    assert len(list(rdf_cache.iterdir())) == len(GEN3_FILES)
    uncached = load_uncached(GEN3_FILES)
    def refuse(self, *a, **k):
        raise AssertionError("PyLD expansion ran for a cached file")
    monkeypatch.setattr(jsonld.JsonLdProcessor, "to_rdf", refuse)
    again = load_models(GEN3_FILES)
    assert _snapshot(again) == _snapshot(first) == _snapshot(uncached)
    assert flatten(again).text() == flatten(first).text()
    assert flatten(again).numbers == flatten(first).numbers


def test_blank_nodes_stay_local_to_their_file_position(rdf_cache, tmp_path):
    """Blank-node labels depend on the file's position in the list, not on the cached entry."""
    docs = []
    for i in range(2):
        p = tmp_path / f"b{i}.jsonld"
        p.write_text(json.dumps({"@context": {"ex": "urn:ex:"}, "@id": f"urn:ex:n{i}",
                                 "ex:p": {"ex:q": i}}))
        docs.append(p)
    forward = load_models(docs)
    backward = load_models(docs[::-1])          # both files now cached, at swapped positions
    assert len(forward.triples) == len(backward.triples) == 4
    blanks = {str(s) for s, _p, _o in backward.triples if s.startswith("f")}
    assert len(blanks) == 2                     # two files, two different blank nodes


def test_an_edited_file_is_expanded_again_and_only_it(rdf_cache, tmp_path, monkeypatch):
    src = tmp_path / "robot.dyn.jsonld"
    src.write_text((GEN3 / "robot.dyn.jsonld").read_text())
    files = [f for f in GEN3_FILES if f.name != "robot.dyn.jsonld"] + [src]
    first = flatten(load_models(files))
    doc = json.loads(src.read_text())
    node = next(n for n in doc["@graph"] if "mass" in n)
    node["mass"] = node["mass"] * 2
    src.write_text(json.dumps(doc))
    calls = []
    orig = jsonld.JsonLdProcessor.to_rdf
    monkeypatch.setattr(jsonld.JsonLdProcessor, "to_rdf", lambda self, *a, **k: calls.append(1) or orig(self, *a, **k))
    second = flatten(load_models(files))
    assert calls == [1]                          # only the edited file
    changed = [k for k in first.numbers if first.numbers[k] != second.numbers.get(k)]
    assert changed and all(second.numbers[k]["mass"] == 2 * first.numbers[k]["mass"] for k in changed)


def test_a_changed_file_context_is_expanded_again(rdf_cache, tmp_path):
    """file:// contexts are outside the mapped directories: the entry checks their hashes."""
    ctx = tmp_path / "ctx.jsonld"
    ctx.write_text(json.dumps({"@context": {"p": "urn:ex:p1"}}))
    doc = tmp_path / "d.jsonld"
    doc.write_text(json.dumps({"@context": ctx.as_uri(), "@id": "urn:ex:s", "p": "v"}))
    first = {str(p) for _s, p, _o in load_models([doc]).triples}
    ctx.write_text(json.dumps({"@context": {"p": "urn:ex:p2"}}))
    second = {str(p) for _s, p, _o in load_models([doc]).triples}
    assert first == {"urn:ex:p1"} and second == {"urn:ex:p2"}


@pytest.mark.parametrize("damage", [
    lambda text: "{not json",
    lambda text: json.dumps(dict(json.loads(text), rows=[[0, 10 ** 9, 1, 2]])),       # index out of range
    lambda text: json.dumps(dict(json.loads(text), terms=[None, ["l"], 7])),          # malformed terms
    lambda text: json.dumps(dict(json.loads(text), rows=[[0, 1]])),                   # short row
])
@pytest.mark.parametrize("resealed", [False, True], ids=["seal-broken", "resealed"])
def test_a_damaged_entry_is_expanded_again(rdf_cache, damage, resealed):
    """Damage breaks an entry's seal (one CacheWarning each); content that is bad under a good seal is
    not trusted either."""
    first = _snapshot(load_models(GEN3_FILES))
    for entry in rdf_cache.iterdir():
        text = damage(seal.read(entry).decode())
        if resealed:
            seal.write(entry, text)
        else:
            entry.write_text(text)
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        assert _snapshot(load_models(GEN3_FILES)) == first
    assert sum(issubclass(w.category, CacheWarning) for w in seen) == (0 if resealed else len(GEN3_FILES))
    assert all(seal.read(entry) is not None for entry in rdf_cache.iterdir())     # written again


def test_warnings_are_issued_again_on_a_hit(rdf_cache, tmp_path):
    ctx = tmp_path / "ctx.jsonld"      # a context not the project's: an unknown term is a warning
    ctx.write_text(json.dumps({"@context": {"ex": "urn:ex:", "p": "ex:p"}}))
    doc = tmp_path / "w.jsonld"
    doc.write_text(json.dumps({"@context": ctx.as_uri(), "@id": "ex:s", "p": 1, "typo": 2}))
    for _ in range(2):
        with warnings.catch_warnings(record=True) as seen:
            warnings.simplefilter("always")
            load_models([doc])
        assert [str(w.message) for w in seen if issubclass(w.category, KinlogWarning)] == \
            [f"{doc}: ignored term not defined by the document's contexts: typo"]


def test_errors_are_not_cached(rdf_cache, tmp_path):
    from kinlog.base.errors import ModelError
    doc = tmp_path / "bad.jsonld"
    doc.write_text(json.dumps({"@context": {"ex": "urn:ex:"}, "@id": "ex:s", "ex:m": {"@value": "abc",
                               "@type": "http://www.w3.org/2001/XMLSchema#double"}}))
    for _ in range(2):
        with pytest.raises(ModelError, match="not a number"):
            load_models([doc])
    assert not rdf_cache.exists() or not list(rdf_cache.iterdir())
