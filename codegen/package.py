"""The self-contained C package of a solver: beside its .c/.h and demo, the dyn2b headers and sources
it uses (only those), a CMakeLists.txt with shared and static libraries, install rules and an exported
package config (find_package(<fn>)), and a pkg-config file. Nothing in it points back into kinlog.

BLAS and LAPACK are linked only when the solver calls a dyn2b function that uses them (dyn2b/src)."""
import re
import shutil
from pathlib import Path

from kinlog.base.paths import DYN2B_INCLUDE
from kinlog.codegen.build import header_closure, sources_for
from kinlog.codegen.c_text import build, identifier
from kinlog.codegen.emit import render_package

VERSION = "0.2.0"
_DYN2B_INCLUDE = re.compile(r"^#include\s+<dyn2b/([\w.]+)>", re.M)
_QUOTED_DYN2B = re.compile(r'^#include\s+"dyn2b/([\w.]+)"', re.M)


def package_files(ir, files):
    """{relative path: text} of the build files, and [(relative path, source file)] to copy."""
    fn = ir["function"]
    source = files[f"{fn}.c"]
    sources = sources_for([source])
    included = _DYN2B_INCLUDE.findall(source) + [h for s in sources for h in _QUOTED_DYN2B.findall(s.read_text())]
    headers = header_closure(included)
    copies = [(f"dyn2b/include/dyn2b/{h}", DYN2B_INCLUDE / "dyn2b" / h) for h in headers]
    copies += [(f"dyn2b/src/{s.name}", s) for s in sources]
    blas = bool(sources)
    ctx = {
        "fn": fn, "robot": ir["robot"], "query": ir["query"], "solver": ir["solver"], "version": VERSION,
        "sources": " ".join([f"{fn}.c"] + [f"dyn2b/src/{s.name}" for s in sources]),
        "find_dependencies": ["find_package(LAPACK REQUIRED)", "find_library(M_LIBRARY m)"] if blas
        else ["find_library(M_LIBRARY m)"],
        "config_dependencies": ["find_dependency(LAPACK)"] if blas else [],
        "link_libraries": "${LAPACK_LIBRARIES} $<$<BOOL:${M_LIBRARY}>:${M_LIBRARY}>" if blas
        else "$<$<BOOL:${M_LIBRARY}>:${M_LIBRARY}>",
        "pc_private_libs": "-llapack -lblas -lm" if blas else "-lm",
    }
    # the names are C identifiers (as such safe in CMake and pkg-config files); the rest is kinlog's text
    names = {k: identifier(ctx[k]) for k in ("fn", "robot", "query", "solver")}
    return render_package({**{k: _build_text(v) for k, v in ctx.items()}, **names}), copies


def _build_text(v):
    return [build(x) for x in v] if isinstance(v, list) else build(v)


def write_package(ir, files, directory):
    """Write the package's build files and dyn2b subset into directory (beside the solver's files)."""
    directory = Path(directory)
    texts, copies = package_files(ir, files)
    for rel, text in texts.items():
        (directory / rel).parent.mkdir(parents=True, exist_ok=True)
        (directory / rel).write_text(text)
    for rel, src in copies:
        (directory / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(src, directory / rel)
    return directory

