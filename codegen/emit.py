"""Render the lowered IR through the Jinja2 templates into <function>.h / <function>.c."""
import json
from pathlib import Path

import jinja2

from codegen.lower import interface, lower

TEMPLATES = Path(__file__).resolve().parent / "templates"


class _TemplateBytecode(jinja2.FileSystemBytecodeCache):
    """Compiled templates kept beside their sources, as Python keeps its .pyc files: compiling the five
    templates costs about 60 ms of every synthesis. Jinja2 checks each entry against its source's
    checksum. It lives in the source tree, never in KINLOG_CACHE (which may be writable by others: an
    entry is code). A read-only checkout just compiles every time."""

    def __init__(self):
        directory = TEMPLATES / "__pycache__"
        try:
            directory.mkdir(exist_ok=True)
        except OSError:
            pass
        super().__init__(str(directory), "%s.jinja")

    def dump_bytecode(self, bucket):
        try:
            super().dump_bytecode(bucket)
        except OSError:
            pass

    def load_bytecode(self, bucket):
        try:
            super().load_bytecode(bucket)
        except OSError:
            pass


_ENV = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)), undefined=jinja2.StrictUndefined,
                          keep_trailing_newline=True, trim_blocks=False, lstrip_blocks=False, autoescape=False,
                          bytecode_cache=_TemplateBytecode())


def render(ir):
    """{filename: text} for the solver's header, source and interface description."""
    ctx = lower(ir)
    fn = ctx["fn"]
    return {
        f"{fn}.h": _ENV.get_template("solver.h.j2").render(**ctx),
        f"{fn}.c": _ENV.get_template("solver.c.j2").render(**ctx),
        f"{fn}_demo.c": _ENV.get_template("demo.c.j2").render(**ctx),
        "interface.json": json.dumps(interface(ctx), indent=1, sort_keys=True) + "\n",
    }


def ir_json(ir):
    return json.dumps(ir, indent=1, sort_keys=True) + "\n"
