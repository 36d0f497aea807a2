"""translator/sparql_screen.py and validate.py's pyshacl shortcuts give pyshacl's own answers.

Differential: on the Gen3 model and on randomly damaged copies of it (triples dropped, objects swapped
between triples of one predicate, numbers changed), for every SPARQL constraint of metamodels/ and every
focus node it targets, the focus nodes Oxigraph finds solutions for (the screen) are those rdflib finds
with $this pre-bound (pyshacl's own evaluation); and whole validations with and without the shortcuts
give the same results."""
import random
from pathlib import Path

import pytest
from rdflib import RDF, Graph, Literal, URIRef
from rdflib import namespace   # not XSD itself: pytest probes module-level names, and rdflib's XSD warns

from kinlog.translator import sparql_screen as S
from kinlog.translator import validate as V
from kinlog.translator.load import load_models

ROOT = Path(__file__).resolve().parent.parent
GEN3 = sorted((ROOT / "models" / "kinova-gen3").glob("*.jsonld"))
SH = "http://www.w3.org/ns/shacl#"

pytestmark = pytest.mark.skipif(not S.available(), reason="pyoxigraph is not installed (the screen is off)")


def _shapes():
    sg = Graph()
    for f in V.shapes_files():
        sg.parse(f, format="turtle")
    return sg


def _constraints(sg):
    """(prefix block, select text, target classes) of every SPARQL constraint."""
    out = []
    for shape, c in sg.subject_objects(URIRef(SH + "sparql")):
        prefixes = ""
        for decl in sg.objects(sg.value(c, URIRef(SH + "prefixes")), URIRef(SH + "declare")):
            prefixes += f"PREFIX {sg.value(decl, URIRef(SH + 'prefix'))}: <{sg.value(decl, URIRef(SH + 'namespace'))}>\n"
        out.append((prefixes, str(sg.value(c, URIRef(SH + "select"))), list(sg.objects(shape, URIRef(SH + "targetClass")))))
    return out


class _Helper:
    """The two methods of pyshacl's SPARQLQueryHelper the screen calls."""

    def __init__(self, prefixes, select):
        self.prefixes, self.select = prefixes, select

    def pre_bind_variables(self, f):
        return {"this": f}, self.select

    def apply_prefixes(self, text):
        return self.prefixes + text


def _damaged(g, rng, n):
    g = Graph() + g
    triples = sorted(g, key=str)
    by_pred = {}
    for t in triples:
        by_pred.setdefault(t[1], []).append(t)
    for _ in range(n):
        kind = rng.randrange(3)
        t = rng.choice(triples)
        if kind == 0:
            g.remove(t)
        elif kind == 1:
            u = rng.choice(by_pred[t[1]])
            g.remove(t)
            g.add((t[0], t[1], u[2]))
        elif isinstance(t[2], Literal) and t[2].datatype in (namespace.XSD.double, namespace.XSD.integer, namespace.XSD.decimal):
            g.remove(t)
            g.add((t[0], t[1], Literal(float(t[2]) * rng.choice((-1.0, 0.5, 1.0 + 1e-6)), datatype=namespace.XSD.double)))
    return g


def _graphs():
    g = load_models(GEN3).graph
    rng = random.Random(18)
    return [g] + [_damaged(g, rng, rng.choice((3, 10, 30))) for _ in range(8)]


def test_screen_finds_the_focus_nodes_rdflib_finds():
    sg = _shapes()
    constraints = _constraints(sg)
    assert len(constraints) >= 20
    found = 0
    with V._SPARQL_PARSE_CACHE:
        for g in _graphs():
            store = S.store(g)
            for prefixes, select, classes in constraints:
                focus = sorted({f for c in classes for f in g.subjects(RDF.type, c)}, key=str)
                if not focus:
                    continue
                rdflib = {f for f in focus if len(g.query(prefixes + select, initBindings={"this": f}))}
                helper, f_v = _Helper(prefixes, select), {f: {f} for f in focus}
                screen = set(S._with_solutions(helper, store, f_v, S._mode(helper, f_v)))
                assert screen == rdflib, select
                found += len(rdflib)
    assert found > 5           # the damaged copies do break constraints


def test_mode_frees_this_only_when_a_pattern_binds_it_first():
    pre = "PREFIX ex: <http://e/>\n"
    assert S.mode(pre + "SELECT $this WHERE { $this ex:p ?o . FILTER NOT EXISTS { $this ex:q ?o } }") == "free"
    assert S.mode(pre + "SELECT $this ?l WHERE { $this ex:p ?l . OPTIONAL { ?l ex:q ?r } FILTER (!BOUND(?r)) }") == "free"
    assert S.mode(pre + "SELECT $this WHERE { FILTER NOT EXISTS { $this ex:p ?o } }") == "each"
    assert S.mode(pre + "SELECT $this WHERE { { $this ex:p ?o } UNION { FILTER NOT EXISTS { $this ex:q ?o } } }") == "each"
    assert S.mode(pre + "SELECT $this WHERE { ?s ex:p ?o . OPTIONAL { ?o ex:q ?r . FILTER (?r != $this) } "
                        "$this ex:r ?s }") == "each"
    assert S.mode(pre + "SELECT ?o WHERE { $this ex:p ?o }") == "each"          # $this not answered
    # an EXISTS pattern not naming $this: Oxigraph scans per solution, rdflib evaluates it
    assert S.mode(pre + "SELECT $this WHERE { $this ex:p ?o . FILTER NOT EXISTS { ?b ex:q ?o } }") == "rdflib"


def test_validation_results_are_pyshacls_own():
    """The same results with the shortcuts (screen, batched sh:property / sh:node / sh:or, pre-binding
    once) as with pyshacl alone, on the damaged graphs."""
    import pyshacl

    def results(g, patched):
        if patched:
            with V._SPARQL_PARSE_CACHE:
                ok, rep, _ = pyshacl.validate(g, shacl_graph=_shapes(), inference="none", advanced=True,
                                              allow_warnings=True, inplace=True)
        else:
            ok, rep, _ = pyshacl.validate(g, shacl_graph=_shapes(), inference="none", advanced=True,
                                          allow_warnings=True, inplace=True)
        out = sorted((str(rep.value(r, URIRef(SH + "focusNode"))), str(rep.value(r, URIRef(SH + "resultPath"))),
                      str(rep.value(r, URIRef(SH + "resultMessage"))), str(rep.value(r, URIRef(SH + "value"))),
                      str(rep.value(r, URIRef(SH + "sourceConstraintComponent"))))
                     for r in rep.subjects(RDF.type, URIRef(SH + "ValidationResult")))
        return ok, out
    for g in _graphs()[:4]:
        assert results(g, True) == results(g, False)
