"""A read-mostly set of RDF triples with the two indexes flattening needs (s -> p -> [o], p -> o -> [s]).

Why not an rdflib Graph: its in-memory store costs about 10 us per added triple (three indexes plus
contexts), 1.3 s of a 1000-joint model's 125,000 triples, and flattening only asks "objects of s, p" and
"subjects of p, o". The rdflib Graph is still built, from these triples, when SHACL validation or an
application extension needs one (translator/load.py `Loaded.graph`). The method names and argument order
are rdflib's, so rdflib's Collection reads lists from either."""
from rdflib import RDF


class Triples:
    def __init__(self):
        self._spo = {}
        self._pos = {}
        self._all = set()

    def add(self, triple):
        if triple in self._all:
            return False
        s, p, o = triple
        self._all.add(triple)
        self._spo.setdefault(s, {}).setdefault(p, []).append(o)
        self._pos.setdefault(p, {}).setdefault(o, []).append(s)
        return True

    def __contains__(self, triple):
        return triple in self._all

    def __iter__(self):
        return iter(self._all)

    def __len__(self):
        return len(self._all)

    def objects(self, s, p):
        return iter(self._spo.get(s, {}).get(p, ()))

    def subjects(self, p, o):
        return iter(self._pos.get(p, {}).get(o, ()))

    def value(self, s, p):
        """One object of (s, p), or None (rdflib's Graph.value without its any= check)."""
        objs = self._spo.get(s, {}).get(p)
        return objs[0] if objs else None

    def items(self, head):
        """The members of the RDF list at `head` (rdflib's Graph.items), refusing a cyclic list."""
        seen = set()
        while head is not None and head != RDF.nil:
            if head in seen:
                raise ValueError("cyclic RDF list")
            seen.add(head)
            item = self.value(head, RDF.first)
            if item is not None:
                yield item
            head = self.value(head, RDF.rest)
