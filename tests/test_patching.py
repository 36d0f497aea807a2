"""translator/patching.py: scoped replacements come off again however the scopes overlap."""
import threading
import types

from pyld import jsonld

from kinlog.translator.patching import ScopedPatch


def _owner():
    class Owner:
        @staticmethod
        def f():
            return "original"
    return Owner


def test_nested_and_overlapping_scopes_restore_the_original():
    Owner = _owner()
    raw = vars(Owner)["f"]
    made = []
    patch = ScopedPatch(lambda: made.append(1) or {(Owner, "f"): staticmethod(lambda: "patched")})
    with patch:
        assert Owner.f() == "patched"
        with patch:                      # nested: not re-made, not restored early
            assert Owner.f() == "patched"
        assert Owner.f() == "patched"
    assert vars(Owner)["f"] is raw and Owner.f() == "original" and made == [1]


def test_threads_overlapping_out_of_order_restore_the_original():
    module = types.ModuleType("m")
    module.g = lambda: "original"
    patch = ScopedPatch(lambda: {(module, "g"): lambda: "patched"})
    a_in, b_in, a_out = threading.Event(), threading.Event(), threading.Event()
    seen = []

    def a():
        with patch:
            a_in.set()
            b_in.wait()
        a_out.set()

    def b():
        a_in.wait()
        with patch:
            b_in.set()
            a_out.wait()                 # A left first: B must still see the replacement
            seen.append(module.g())

    ts = [threading.Thread(target=a), threading.Thread(target=b)]
    for t in ts:
        t.start()
    for t in ts:
        t.join(10)
    assert seen == ["patched"] and module.g() == "original"


def test_loading_leaves_pyld_as_it_was(tmp_path):
    import json
    from kinlog.translator.load import load_models
    before = (vars(jsonld.JsonLdProcessor)["has_value"], jsonld._is_absolute_iri)
    doc = tmp_path / "d.jsonld"
    doc.write_text(json.dumps({"@context": {"ex": "urn:ex:"}, "@id": "ex:s", "ex:p": [{"@id": f"ex:o{i}"}
                                                                                   for i in range(40)]}))
    loaded = load_models([doc])
    assert len(loaded.triples) == 40          # above the set-lookup threshold: every value kept once
    assert (vars(jsonld.JsonLdProcessor)["has_value"], jsonld._is_absolute_iri) == before
