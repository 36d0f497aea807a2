"""Vocabulary IRIs (comp-rob2b metamodels, plus kinlog's own `kl:` terms for what upstream lacks)."""
from rdflib import Namespace, RDF  # noqa: F401

CR = "https://comp-rob2b.github.io/metamodels/"
GEOM = Namespace(CR + "geometry/structural-entities#")
GEOM_REL = Namespace(CR + "geometry/spatial-relations#")
GEOM_COORD = Namespace(CR + "geometry/coordinates#")
KC = Namespace(CR + "kinematic-chain/structural-entities#")
KC_STAT = Namespace(CR + "kinematic-chain/state#")
DYN_ENT = Namespace(CR + "newtonian-rigid-body-dynamics/structural-entities#")
DYN_COORD = Namespace(CR + "newtonian-rigid-body-dynamics/coordinates#")
KL = Namespace("https://w3id.org/kinlog/vocab#")

# Offline context locations: URL prefix -> directory. Ours ship with the project.
KINLOG_CONTEXTS = "https://w3id.org/kinlog/metamodels/"
COMP_ROB2B_CONTEXTS = CR
