"""Scoped replacements of a library's functions, safe under nesting and threads.

The translator speeds up two libraries (PyLD's expansion, rdflib's SPARQL parsing) by replacing a
function while a `with` block runs. A plain save-and-restore breaks when two blocks overlap (two
threads, or a nested call): the second saves the first one's replacement as "the original" and puts it
back for good. Here the replacements are installed when the first user enters and the true originals
restored when the last one leaves."""
import threading


class ScopedPatch:
    """`with patch:` runs with the attributes `make()` returns ({(owner, name): replacement}) in place.
    `make` is called once per activation, so per-activation state lives in its closure."""

    def __init__(self, make):
        self._make = make
        self._lock = threading.Lock()
        self._users = 0
        self._saved = []

    def __enter__(self):
        with self._lock:
            if self._users == 0:
                replacements = self._make()
                # the raw attribute (a staticmethod object, say), so that restoring is exact
                self._saved = [(owner, name, vars(owner)[name]) for owner, name in replacements]
                for (owner, name), new in replacements.items():
                    setattr(owner, name, new)
            self._users += 1
        return self

    def __exit__(self, *exc):
        with self._lock:
            self._users -= 1
            if self._users == 0:
                for owner, name, old in self._saved:
                    setattr(owner, name, old)
                self._saved = []
        return False
