"""Render the lowered IR through the Jinja2 templates into <function>.h / <function>.c."""
import functools
import io
import json
import re

import jinja2

from kinlog.base.errors import KinlogError
from kinlog.base.paths import TEMPLATES
from kinlog.codegen import c_text, scalar
from kinlog.codegen.build import headers_for
from kinlog.codegen.lower import interface, lower, split
from kinlog.codegen.table_form import tabulate

# the operator templates, by the module name a lowered step gives (step["module"])
_MODULES = {"op": "operators.c.j2", "ext": "extensions.c.j2"}
_MACRO = re.compile(r"\{%-?\s*macro\s+(\w+)\(.*?%\}(.*?)\{%-?\s*endmacro", re.S)
_DYN2B_NAME = re.compile(r"\bdyn2b_\w*")


class _TemplateBytecode(jinja2.BytecodeCache):
    """Compiled templates kept in the user's cache (cache/templates), as Python keeps .pyc files: compiling
    the templates costs 60 ms to a second of every synthesis. Jinja2 names each entry by the template
    and checks it against its source's checksum. An entry is code, so it is a sealed entry of the
    user's private cache (base/seal.py, base/paths.py cache_dir): one kinlog did not write is not
    loaded. Nothing is written beside the templates (an installed package may be read-only, or shared);
    a cache kinlog refuses just means compiling in memory."""

    def _entry(self, bucket):
        from kinlog.base.errors import KinlogError
        from kinlog.base.paths import cache_dir
        try:
            return cache_dir("templates") / f"{bucket.key}.jinja"
        except KinlogError:
            return None

    def load_bytecode(self, bucket):
        from kinlog.base import seal
        entry = self._entry(bucket)
        data = seal.read(entry) if entry is not None else None
        if data:
            try:
                bucket.load_bytecode(io.BytesIO(data))
            except (EOFError, ValueError, TypeError):
                bucket.reset()

    def dump_bytecode(self, bucket):
        from kinlog.base import seal
        entry = self._entry(bucket)
        if entry is not None:
            out = io.BytesIO()
            bucket.write_bytecode(out)
            seal.write(entry, out.getvalue())

    def get_cache_key(self, name, filename=None):
        # compiled code depends on the environment's options too (c_text.finalize is compiled in), which
        # the source checksum does not see: a change of options must not load code compiled without them
        return super().get_cache_key(f"{name}\0{_ENV_OPTIONS}", filename)


class _CTemplate(jinja2.Template):
    """A template whose rendered file is checked by codegen/c_text.py's seal (C, or a build file)."""

    def render(self, *args, **kwargs):
        language = "build" if (self.name or "").startswith("package/") else "c"
        return c_text.seal(super().render(*args, **kwargs), language)


_ENV_OPTIONS = "finalize=c_text.finalize"     # change with _environment's options


def _environment(**options):
    """The template environment: every {{ ... }} goes through c_text.finalize, which prints only what an
    escaper of c_text produced (a plain str raises), so no template can print a model's text raw."""
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)), undefined=jinja2.StrictUndefined,
                             keep_trailing_newline=True, trim_blocks=False, lstrip_blocks=False, autoescape=False,
                             finalize=c_text.finalize, **options)
    env.concat = c_text.joined           # what a template or macro renders is C, built from checked values
    env.template_class = _CTemplate
    env.filters["upper"] = c_text.upper
    return env


_ENV = _environment(bytecode_cache=_TemplateBytecode())


@functools.lru_cache(maxsize=1)
def macro_functions():
    """{(module, macro): dyn2b names its body calls} for the operator templates (a name that the
    template completes, dyn2b_pose_compose_{{ s.motion }}, stands as its prefix dyn2b_pose_compose_)."""
    out = {}
    for module, name in _MODULES.items():
        for macro, body in _MACRO.findall((TEMPLATES / name).read_text()):
            out[(module, macro)] = set(_DYN2B_NAME.findall(body))
    return out


def dyn2b_headers(ctx):
    """The dyn2b headers the solver's source includes: those defining what its steps call."""
    used = set()
    for step in ctx["steps"]:
        if "calls" in step:             # the kernels the rules named (rules/calls.lp)
            used |= {k["kernel"] for k in step["calls"]}
        else:
            used |= macro_functions()[_macro(step)]
    for call in ctx["trig_calls"]:
        used |= set(_DYN2B_NAME.findall(call))
    return [h for h in headers_for(used) if h != "common.h"] or ["common.h"]


def _macro(step):
    """(module, macro) of a step printed by a template; a template the templates do not define (an
    operator whose closures the rules give kernel calls, without them here) is refused, naming it."""
    key = (step["module"], step["macro"])
    if key not in macro_functions():
        raise KinlogError(f"closure {step['name']} ({step['operator']}): the rules name no kernel calls for it "
                          f"(rules/calls.lp) and its template {step['macro']} (rules/templates.lp) is no macro "
                          f"of codegen/templates/{_MODULES[step['module']]}")
    return key


def _step_code(step):
    """The C statements of one lowered step: its operator template's macro."""
    if "calls" not in step:
        _macro(step)
    return str(getattr(_ENV.get_template(_MODULES[step["module"]]).module, step["macro"])(step))


def _dense(ctx):
    """(context, header, source) of the dense straight-line C that the scalar form is traced from."""
    dense = dict(ctx, table=None, dyn2b_headers=c_text.code_tree(dyn2b_headers(ctx)))
    return dense, _ENV.get_template("solver.h.j2").render(**dense), _ENV.get_template("solver.c.j2").render(**dense)


def scalar_facts(ir):
    """The facts rules/scalar/specialize.lp derived a scalar solver's C from (its proof bundle's), or None."""
    ctx = split(lower(ir), _step_code)
    ctx["scalar"] = None
    if not scalar.applies(ctx):
        return None
    _ctx, header, dense_c = _dense(ctx)
    try:
        lines, n, text = scalar._specialized(ctx, dense_c, header)
    except scalar.Untraceable:
        return None
    return text if n <= scalar.SCALAR_STATEMENTS_UPTO else None


def render(ir):
    """{filename: text} for the solver's header, source and interface description."""
    ctx = split(lower(ir), _step_code)
    ctx["scalar"] = None
    fn = ctx["fn"]
    kind = "_split" if ctx.get("split") else ""        # a split schedule (rules/stages.lp): update + solve
    files = {}
    if scalar.applies(ctx):             # policy specialize=scalar: the dense C, straight-line, traced
        dense, header, dense_c = _dense(ctx)
        try:
            body = scalar.scalar_body(ctx, dense_c, header)[0]
        except scalar.Untraceable:
            body = None
        if body is not None:
            ctx = dense
            files[f"{fn}.h"] = header
            files[f"{fn}.c"] = _ENV.get_template("solver.c.j2").render(
                **dict(dense, scalar=body, constants=[], dyn2b_headers=c_text.code_tree(scalar.HEADERS)))
    if not files:
        ctx = tabulate(ctx, _step_code)
        ctx["dyn2b_headers"] = c_text.code_tree(dyn2b_headers(ctx))
        files = {
            f"{fn}.h": _ENV.get_template(f"solver{kind}.h.j2").render(**ctx),
            f"{fn}.c": _ENV.get_template(f"solver{kind}.c.j2").render(**ctx),
        }
    files[f"{fn}_demo.c"] = _ENV.get_template(f"demo{kind}.c.j2").render(**ctx)
    files["interface.json"] = stable_json(interface(ctx))
    return files


def render_package(ctx):
    """{relative path: text} of a solver package's build files (codegen/package.py gives the context)."""
    fn = ctx["fn"]
    return {
        "CMakeLists.txt": _ENV.get_template("package/CMakeLists.txt.j2").render(**ctx),
        f"cmake/{fn}Config.cmake.in": _ENV.get_template("package/Config.cmake.in.j2").render(**ctx),
        f"{fn}.pc.in": _ENV.get_template("package/pc.in.j2").render(**ctx),
    }


def ir_json(ir):
    return stable_json(ir)


def stable_json(obj, levels=2):
    """Sorted-key JSON with the outer `levels` of objects and arrays one member per line and the rest
    compact: as easy to diff and read as an indented dump, and written by json's C encoder (an indent
    makes json fall back to its pure-Python encoder: 1.1 s of a 1000-joint tree's synthesis)."""
    def enc(x, level, pad):
        if level >= levels or not isinstance(x, (dict, list)) or not x:
            return json.dumps(x, sort_keys=True)
        inner = pad + " "
        if isinstance(x, dict):
            items = [f"{inner}{json.dumps(k if isinstance(k, str) else str(k))}: {enc(x[k], level + 1, inner)}" for k in sorted(x)]
            return "{\n" + ",\n".join(items) + "\n" + pad + "}"
        return "[\n" + ",\n".join(inner + enc(v, level + 1, inner) for v in x) + "\n" + pad + "]"
    return enc(obj, 0, "") + "\n"
