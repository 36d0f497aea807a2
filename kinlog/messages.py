"""Errors in the user's words: a problem found in a file kinlog generated (an imported URDF, xacro or
MJCF description, the free flyer of floating_base=True, a named query's file) is said about what the
user gave instead -- their file, the link or joint as they named it, the argument of the call -- never
about a cache path or an IRI the user never wrote.

The importers name a description's elements <base>link/L, <base>link/L/root, <base>link/P/joint/J,
<base>joint/J, <base>mounting/... (translator/urdf.py; translator/mjcf.py writes the same), with the
names percent-encoded; a named query's nodes are urn:kinlog:query:<name>[:...] (pipeline.write_query).
"""
from __future__ import annotations

import re
from pathlib import Path
from urllib.parse import unquote

from kinlog.base.errors import CacheWarning, KinlogError, KinlogWarning, ModelError

_IRI = re.compile(r"<?(?:https?|file|urn):[^\s<>\]\[(),;'\"]+>?")
_QUERY_NODE = re.compile(r"urn:kinlog:query:(\w+)(?::(policy):(\w+)|:(base-acceleration))?$")
# what a named query's nodes come from: the call's arguments
_QUERY_PART = {"policy": "policies={{'{0}': ...}} (--policy {0}=...)", "base-acceleration": "gravity= (the base acceleration)"}


def element(iri: str) -> str | None:
    """The element of an imported description an IRI stands for ("joint panda_joint1", "link
    panda_hand"), or None when the IRI is not of the importers' scheme."""
    iri = str(iri).strip("<>")
    term = re.fullmatch(r'(\w+)\("([^"]*)"\)', iri)      # a rules term about one element: tau("<joint>")
    if term:
        inner = element(term.group(2))
        return f"{term.group(1)} of {inner}" if inner else None
    m = re.search(r"/joint/([^/#]+)(?:/[^#]*)?$", iri)
    if m:
        name = unquote(m.group(1))
        return f"joint {name[:-len(':frame')] if name.endswith(':frame') else name}"
    m = re.search(r"/link/([^/#]+)(?:/([^#]*))?$", iri)
    if m:
        name, rest = unquote(m.group(1)), m.group(2) or ""
        if name.startswith("joint:"):            # an MJCF joint's own frame (translator/mjcf.py)
            return f"joint {name[len('joint:'):]}"
        inertial = rest.startswith(("com", "inertia"))
        return f"link {name}" + ("'s <inertial>" if inertial else "")
    if re.search(r"/mounting(?:/|$)", iri):
        return "the robot's mounting (its gravity)"
    return None


def query_part(iri: str) -> str | None:
    """What a node of a named query's file comes from ("query 'aba'", "policies=... of query 'aba'")."""
    m = _QUERY_NODE.match(str(iri).strip("<>"))
    if not m:
        return None
    name = m.group(1)
    part = m.group(2) or m.group(4)
    return f"query '{name}'" if not part else f"{_QUERY_PART[part].format(m.group(3))} of query '{name}'"


class Origins:
    """Where one synthesis generated files, each place with what it stands for in the user's terms:
    imported (a folder of JSON-LD imported from the user's description -> that file), extra (a folder of
    other generated files -> a phrase, e.g. the free flyer) and queries (a named query's folder -> its
    name). A place is a folder prefix: a cache entry, or the private folder it is built in beside it
    (base/atomic.py private_dir: <parent>/.<name>.*). descriptions: the user's URDF, xacro or MJCF
    files (their importer's errors name elements by the description's names)."""

    def __init__(self, imported=None, extra=None, queries=None, descriptions=()):
        self.imported = {str(k): str(v) for k, v in (imported or {}).items()}
        self.descriptions = {str(d) for d in descriptions} | set(self.imported.values())
        self.extra = {str(k): str(v) for k, v in (extra or {}).items()}
        self.queries = {str(k): str(v) for k, v in (queries or {}).items()}

    @staticmethod
    def places(entry):
        """The prefixes of a cache entry's paths: the entry and its private build folders."""
        entry = Path(entry)
        return [str(entry), str(entry.parent / f".{entry.name}.")]

    def _said(self):
        out = [(p, v, "imported") for p, v in self.imported.items()]
        out += [(p, v, "extra") for p, v in self.extra.items()]
        out += [(p, f"query '{v}'", "query") for p, v in self.queries.items()]
        return sorted(out, key=lambda x: -len(x[0]))

    def of(self, file):
        """(what the generated file stands for, its kind) or (None, None) for a file of the user's."""
        for place, what, kind in self._said():
            if file is not None and str(file).startswith(place):
                return what, kind
        return None, None

    def text(self, message: str, described: bool) -> str:
        """A message with every generated path replaced by what it stands for and, when it is about an
        imported description, every element IRI by the element's name."""
        for place, what, _kind in self._said():
            for form in (Path(place.rstrip(".")).as_uri() + ("." if place.endswith(".") else ""), place):
                message = re.sub(re.escape(form) + r"[^\s:'\"<>\]\[),;]*", lambda _m: what, message)

        def name(m):
            iri = m.group(0)
            return (described and element(iri)) or query_part(iri) or iri
        return _IRI.sub(name, message)


def in_user_terms(error: KinlogError, origins: Origins) -> KinlogError:
    """`error` said about the user's inputs; the same object when it names nothing kinlog generated."""
    if isinstance(error, ModelError):
        file, node = error.file, error.node_id
        what, kind = origins.of(file)
        described = kind == "imported"
        user_file = what if described else file if kind is None else None   # None: the call's arguments
        said = ((described and element(node)) or query_part(node)) if node else None
        if said is None and kind in ("extra", "query"):
            said = what
        message = origins.text(error.message, described)
        if kind is None and file in origins.descriptions and node and element(node):
            # the importer's own error: the element by the description's name, not by the IRI given it
            said = None if message.startswith(element(node).split()[0] + " ") else element(node)
            node = None
        new = ModelError(user_file, None, f"{said}: {message}") if said else ModelError(user_file, node, message)
        new.node_id = error.node_id
        return error if str(new) == str(error) else _same(error, new)
    text = origins.text(str(error), described=bool(origins.imported))
    if text == str(error):
        return error
    try:
        return _same(error, type(error)(text))
    except TypeError:
        return _same(error, KinlogError(text))


def said_of(message: str, descriptions) -> str:
    """A warning or error text "<file>: <IRI>: ..." about an imported description, with the element as
    the description names it instead of the IRI kinlog gave it."""
    for d in sorted({str(x) for x in descriptions}, key=len, reverse=True):
        if message.startswith(f"{d}: <"):
            iri, sep, rest = message[len(d) + 3:].partition(">: ")
            name = element(iri) if sep else None
            if name:
                return f"{d}: {rest}" if rest.startswith(name.split()[0] + " ") else f"{d}: {name}: {rest}"
    return message


def _same(old, new):
    new.__cause__, new.__traceback__ = old.__cause__, None
    return new


class kinlog_warnings:
    """Record the model's KinlogWarnings issued inside the block, every one (the list it gives is filled
    on leaving); other warnings, a CacheWarning (about this process's cache, not the model) among them,
    take their course (the filters in force decide, and they are shown as they were, on leaving)."""

    def __enter__(self):
        import warnings
        self._show = warnings.showwarning
        self._catch = warnings.catch_warnings(record=True)
        self._seen = self._catch.__enter__()
        warnings.filterwarnings("always", category=KinlogWarning)
        self.said = []
        return self.said

    def __exit__(self, *exc):
        self._catch.__exit__(*exc)
        for w in self._seen:
            if issubclass(w.category, KinlogWarning) and not issubclass(w.category, CacheWarning):
                self.said.append(str(w.message))
            else:
                self._show(w.message, w.category, w.filename, w.lineno, w.file, w.line)
        return False
