"""Where kinlog's own files are and where its caches go.

Installed, the repository's top-level folders are the subpackages of `kinlog` (translator/ is
kinlog/translator/, rules/ is kinlog/rules/, ...), so in a checkout and in site-packages alike the
package's root is the folder above this one.
"""
import os
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent
RULES = PACKAGE / "rules"
METAMODELS = PACKAGE / "metamodels"
MODELS = PACKAGE / "models"
QUERIES = MODELS / "queries"
TEMPLATES = PACKAGE / "codegen" / "templates"
DYN2B = PACKAGE / "dyn2b"
DYN2B_INCLUDE = DYN2B / "include"

# The code and data a synthesized solver depends on: a change in any of them is a new solver.
TOOLCHAIN = ("base", "rules", "codegen", "dyn2b/include", "dyn2b/src", "translator", "datalog", "metamodels",
             "kinlog")


def cache_root():
    """KINLOG_CACHE when set, else the user's cache directory (XDG: $XDG_CACHE_HOME/kinlog, by default
    ~/.cache/kinlog). Read on every call, so a process can point its children elsewhere."""
    explicit = os.environ.get("KINLOG_CACHE")
    if explicit:
        return Path(explicit)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg and Path(xdg).is_absolute() else Path.home() / ".cache") / "kinlog"


def cache_dir(kind):
    """One kind of cache entry (solvers, facts, rdf, shacl, native): a folder of the cache root."""
    return cache_root() / kind


def toolchain_files():
    """Every file of the toolchain, in a stable order (compiled Python and build output left out)."""
    for sub in TOOLCHAIN:
        yield from sorted(p for p in (PACKAGE / sub).rglob("*")
                          if p.is_file() and "__pycache__" not in p.parts and p.suffix not in (".pyc", ".so"))
