"""Vocabulary IRIs (comp-rob2b metamodels, plus kinlog's own `kl:` terms for what upstream lacks).

The IRIs are plain strings; the rdflib namespaces over them are made on first use (module __getattr__),
so that a synthesis served from the fact cache never imports rdflib (about 0.1 s of a 0.25 s budget)."""

CR = "https://comp-rob2b.github.io/metamodels/"
NAMESPACES = {
    "GEOM": CR + "geometry/structural-entities#",
    "GEOM_REL": CR + "geometry/spatial-relations#",
    "GEOM_COORD": CR + "geometry/coordinates#",
    "KC": CR + "kinematic-chain/structural-entities#",
    "KC_STAT": CR + "kinematic-chain/state#",
    "DYN_ENT": CR + "newtonian-rigid-body-dynamics/structural-entities#",
    "DYN_COORD": CR + "newtonian-rigid-body-dynamics/coordinates#",
    "KL": "https://w3id.org/kinlog/vocab#",
}

# Offline context locations: URL prefix -> directory. Ours ship with the project.
KINLOG_CONTEXTS = "https://w3id.org/kinlog/metamodels/"


def _namespace(iri):
    """An rdflib Namespace that makes each of its terms once (flattening a 1000-joint model asks for
    geom:origin and friends 90,000 times; rdflib builds and checks a new URIRef each time)."""
    from rdflib import Namespace

    class CachedNamespace(Namespace):
        _terms = {}

        def term(self, name):
            t = self._terms.get(name)
            if t is None:
                t = self._terms[name] = Namespace.term(self, name)
            return t

        def __getattr__(self, name):
            if name.startswith("__"):
                raise AttributeError(name)
            return self.term(name)

    return CachedNamespace(iri)


def __getattr__(name):
    if name in NAMESPACES:
        ns = globals()[name] = _namespace(NAMESPACES[name])
        return ns
    if name == "RDF":
        from rdflib import RDF
        globals()["RDF"] = RDF
        return RDF
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
