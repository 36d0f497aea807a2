"""Render the lowered IR through the Jinja2 templates into <function>.h / <function>.c."""
import json
from pathlib import Path

import jinja2

from codegen.lower import interface, lower

TEMPLATES = Path(__file__).resolve().parent / "templates"
_ENV = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)), undefined=jinja2.StrictUndefined,
                          keep_trailing_newline=True, trim_blocks=False, lstrip_blocks=False, autoescape=False)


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
