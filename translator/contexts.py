"""Offline JSON-LD document loader: remote context URLs resolve to local directories, never the network.

The map comes from (in order, later entries win on the same prefix): the project's own metamodels,
the environment variable KINLOG_CONTEXT_MAP ("PREFIX=DIR;PREFIX=DIR"), and explicit entries
(CLI option --context-map PREFIX=DIR). The longest matching prefix wins, and the rest of the URL is a
relative path inside its directory: one that leaves it (an absolute path, a `..` step) is refused.
Every document is read as translator/limits.py read_input reads models: regular files only, bounded
by KINLOG_MAX_FILE_BYTES.
"""
import json
import os
from pathlib import Path

from kinlog.base.errors import ModelError
from kinlog.base.paths import METAMODELS
from kinlog.translator.limits import read_input
from kinlog.translator.vocab import KINLOG_CONTEXTS

PROJECT_METAMODELS = METAMODELS


def parse_map_entries(entries):
    """'PREFIX=DIR' strings -> {prefix: Path}; a malformed entry is an error naming it."""
    out = {}
    for entry in entries:
        entry = entry.strip()
        if not entry:
            continue
        prefix, sep, directory = entry.rpartition("=")
        if not sep or not prefix or not directory:
            raise ModelError(None, None, f"context map entry '{entry}' is not of the form PREFIX=DIR")
        out[prefix] = Path(directory).expanduser().resolve()
    return out


def context_map(extra=None):
    """The effective prefix -> directory map."""
    cmap = {KINLOG_CONTEXTS: PROJECT_METAMODELS}
    cmap.update(parse_map_entries(os.environ.get("KINLOG_CONTEXT_MAP", "").split(";")))
    if extra:
        if isinstance(extra, dict):
            cmap.update({k: Path(v).expanduser().resolve() for k, v in extra.items()})
        else:
            cmap.update(parse_map_entries(extra))
    return cmap


class OfflineLoader:
    """A PyLD document loader over a prefix map; caches parsed documents for the process."""

    def __init__(self, cmap, referrer=None):
        self.cmap = dict(sorted(cmap.items(), key=lambda kv: -len(kv[0])))
        self.referrer = referrer  # the model file being loaded, for error messages
        self._cache = {}
        self.read = []            # the files the documents came from (dependencies of the expansion)

    def resolve(self, url):
        for prefix, directory in self.cmap.items():
            if url.startswith(prefix):
                rest = url[len(prefix):]
                if not prefix.endswith("/") and rest.startswith("/") and not rest.startswith("//"):
                    rest = rest[1:]             # the prefix PREFIX stands for PREFIX/
                if rest.startswith("/") or ".." in rest.split("/"):
                    raise ModelError(self.referrer, None,
                                     f"context {url}: the path after the mapped prefix {prefix} ({rest!r}) leaves "
                                     f"its directory {directory}; a mapped context is a file inside it")
                return directory / rest
        if url.startswith("file://"):
            # a relative context of a model file (PyLD resolves it against the file's URL): only inside the
            # model's own folder or a mapped one, so that a model cannot read other files of the machine
            from urllib.parse import unquote
            path = Path(unquote(url[len("file://"):])).resolve()
            allowed = [Path(d).resolve() for d in self.cmap.values()]
            if self.referrer is not None:
                allowed.append(Path(self.referrer).resolve().parent)
            if not any(path.is_relative_to(a) for a in allowed):
                raise ModelError(self.referrer, None,
                                 f"context {url} lies outside the model's folder and every mapped context folder; "
                                 "a model's contexts are files beside it (or mapped with --context-map)")
            return path
        raise ModelError(self.referrer, None,
                         f"remote context {url} is not mapped to a local directory (never fetched); "
                         f"add --context-map PREFIX=DIR or KINLOG_CONTEXT_MAP")

    def __call__(self, url, options=None):
        if url not in self._cache:
            path = self.resolve(url)
            data = read_input(path, f"context {url}", referrer=self.referrer)
            try:
                doc = json.loads(data.decode("utf-8"))
            except UnicodeDecodeError as e:
                raise ModelError(path, None, f"context {url} is not UTF-8 text: {e}")
            except json.JSONDecodeError as e:
                raise ModelError(path, None, f"context {url} is not valid JSON: {e}")
            self._cache[url] = doc
            self.read.append(path)
        return {"contextUrl": None, "documentUrl": url, "document": self._cache[url]}
