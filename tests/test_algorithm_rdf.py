"""The synthesized algorithm as an RDF model: IR -> JSON-LD -> IR is lossless (the generated C is
byte-identical), and model-level edits of the JSON-LD change the generated code accordingly."""
import collections
import copy
import json

import pytest

from kinlog.codegen import emit
from kinlog.codegen.algorithm_rdf import ALGO, graph_to_ir, ir_to_jsonld, jsonld_to_graph, jsonld_to_ir, statistics
from conftest import QUERIES, gen3_files
from kinlog import pipeline


@pytest.fixture(scope="module", params=["rnea", "aba", "achd", "fpk"])
def ir(request):
    # the kernels' form (policy specialize=kernels), whose C has one step per closure in schedule order: the
    # edits below are checked step by step (the scalar form computes each value before its first use)
    return pipeline.synthesize(gen3_files(), QUERIES / f"{request.param}.jsonld", robot="gen3",
                               policies={"specialize": "kernels"}).ir


def test_roundtrip_of_the_default_scalar_solver_is_lossless():
    ir = pipeline.synthesize(gen3_files(), QUERIES / "rnea.jsonld", robot="gen3").ir
    assert "const double t" in emit.render(ir)[f"{ir['function']}.c"]
    assert emit.render(jsonld_to_ir(_roundtrip_doc(ir))) == emit.render(ir)


def _roundtrip_doc(ir):
    return json.loads(json.dumps(ir_to_jsonld(ir)))       # what a file holds


def test_roundtrip_is_lossless(ir):
    back = jsonld_to_ir(_roundtrip_doc(ir))
    assert back == ir
    assert emit.render(back) == emit.render(ir)
    assert emit.ir_json(back) == emit.ir_json(ir)


def test_schedule_is_an_algo_trigger_chain(ir):
    doc = _roundtrip_doc(ir)
    schedules = [n for n in doc["@graph"] if n.get("@type") == "Schedule"]
    assert len(schedules) == 1
    g = jsonld_to_graph(doc)
    rows = list(g.query(f"""PREFIX algo: <{ALGO}> PREFIX rdf: <http://www.w3.org/1999/02/22-rdf-syntax-ns#>
        SELECT (COUNT(?c) AS ?n) WHERE {{ ?s a algo:Schedule ; algo:trigger-chain/rdf:rest*/rdf:first ?c }}"""))
    assert int(rows[0][0]) == len(ir["schedule"])


def test_constant_edit_changes_generated_constant(ir):
    before = emit.render(ir)
    c = f"{ir['function']}.c"
    doc = _roundtrip_doc(ir)
    # a constant the C declares as a static array (one of size >= 3 whose first entry is not already 0.125)
    node = next(n for n in doc["@graph"] if n.get("kl:role") == "constant" and n["kl:size"] >= 3
                and n.get("kl:initial-value") and f"static const double K_{n['kl:name']}[" in before[c]
                and n["kl:initial-value"]["@list"][0] != {"@value": "0.125", "@type": "xsd:double"})
    name = node["kl:name"]
    node["kl:initial-value"]["@list"][0] = {"@value": "0.125", "@type": "xsd:double"}
    edited = jsonld_to_ir(doc)
    assert edited["variables"][name]["init"][0] == 0.125
    after = emit.render(edited)
    changed = [(a, b) for a, b in zip(before[c].splitlines(), after[c].splitlines()) if a != b]
    # the static array, and any literal arithmetic the constant is folded into (codegen/lower.py): every
    # line that changes carries the new number
    declared = [b for _a, b in changed if b.startswith(f"static const double K_{name}[")]
    assert len(declared) == 1 and "{ 0.125," in declared[0], changed
    assert all("0.125" in b for _a, b in changed), changed


def test_removing_a_closure_from_the_trigger_chain_removes_its_step(ir):
    doc = _roundtrip_doc(ir)
    sched = next(n for n in doc["@graph"] if n.get("@type") == "Schedule")
    victim = sched["trigger-chain"].pop(len(sched["trigger-chain"]) // 2)
    name = victim.rsplit("/", 1)[-1]
    edited = jsonld_to_ir(doc)
    assert name not in edited["schedule"] and len(edited["schedule"]) == len(ir["schedule"]) - 1
    c = f"{ir['function']}.c"
    before, after = emit.render(ir)[c], emit.render(edited)[c]
    assert f": {name} */" in before and f": {name} */" not in after
    steps = lambda text: [l for l in text.splitlines() if l.startswith("    /* ") and ": " in l]   # noqa: E731
    assert len(steps(after)) == len(steps(before)) - 1


def test_reordering_the_trigger_chain_reorders_the_code(ir):
    doc = _roundtrip_doc(ir)
    sched = next(n for n in doc["@graph"] if n.get("@type") == "Schedule")
    sched["trigger-chain"][0], sched["trigger-chain"][1] = sched["trigger-chain"][1], sched["trigger-chain"][0]
    edited = jsonld_to_ir(doc)
    assert edited["schedule"][:2] == ir["schedule"][1::-1]
    assert emit.render(edited) != emit.render(ir)


def test_statistics_by_sparql(ir):
    stats = statistics(jsonld_to_graph(_roundtrip_doc(ir)))
    per_op = collections.Counter(ir["closures"][c]["operator"] for c in ir["schedule"])
    assert stats["closures_per_operator"] == dict(per_op)
    assert stats["data_bytes"] == 8 * sum(v["size"] for v in ir["variables"].values())
    assert stats["variables"] == len(ir["variables"])
    assert sum(stats["bytes_per_role"].values()) == stats["data_bytes"]


def test_graph_roundtrip_through_rdflib_serialization(ir):
    """A graph written back as JSON-LD by rdflib (as after a SPARQL UPDATE) loads to the same IR."""
    g = jsonld_to_graph(_roundtrip_doc(ir))
    again = json.loads(g.serialize(format="json-ld"))
    assert jsonld_to_ir(again) == ir == graph_to_ir(g)


def test_trigger_chain_naming_an_unknown_closure_is_an_error(ir):
    doc = copy.deepcopy(_roundtrip_doc(ir))
    sched = next(n for n in doc["@graph"] if n.get("@type") == "Schedule")
    sched["trigger-chain"].append(sched["trigger-chain"][0] + "_nonexistent")
    with pytest.raises(ValueError, match="trigger chain"):
        jsonld_to_ir(doc)
