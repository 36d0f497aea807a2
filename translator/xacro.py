"""xacro -> URDF -> JSON-LD: a .xacro robot description expanded by the `xacro` package, then read by
translator/urdf.py.

    import_xacro(path, out_dir, package_path=None, args=None, env=False) -> [Path, ...]

ROS packages are found through a package map only -- nothing is fetched and no ROS installation is
asked: `package_path` ({name: directory}, the CLI's --package-path NAME=DIR) first, then the
directories of ROS_PACKAGE_PATH (':'-separated; each one is a package itself, named by its
package.xml's <name> or its folder, or holds packages as sub-folders). `$(find NAME)` becomes the
package's directory; `<xacro:include filename="package://NAME/...">` a file inside it. package://
URIs left in the expanded URDF (meshes) are not read. Any xacro problem (malformed XML, an unknown
macro or property, an unknown package, a missing include) is a ModelError naming the file.

A xacro file is data, not code (docs/imports.md, "What a xacro file may do"):
- its ${...} and $(eval ...) expressions are evaluated by translator/xacro_eval.py, a fixed grammar
  over Python's ast, in place of xacro's eval();
- it reads files (includes, load_yaml) only under its own directory and the package map's directories,
  checked on the real path (no `..` or symlink out of them), and only regular files;
- it reads the environment ($(env), $(optenv), $(cwd)) only with env=True (the CLI's --xacro-env).
Anything else is refused with an XacroRefused (a ModelError) naming the file, the line and the
construct as written. The xacro package keeps its state in module globals: an expansion holds _LOCK
while its hooks are installed.
"""
import bisect
import contextlib
import html
import io
import os
import re
import stat
import threading
from pathlib import Path

from kinlog.base.errors import ModelError
from kinlog.translator.limits import check_input, env_limit, max_file_bytes
from kinlog.translator.xacro_eval import BUILTINS, MATH, Evaluator, Namespace, Refused, Scope

_LOCK = threading.Lock()          # xacro keeps its state (file stack, arguments, hooks) in module globals
# A macro that calls itself twice grows without bound, and the xacro package's expansion is quadratic in
# the children of one element; real descriptions make 100-150 macro calls (pr2, tiago, franka multi-arm).
MAX_MACRO_CALLS = 2000

_ENV_HINT = ("a xacro file reads the environment only when asked: pass --xacro-env "
             "(API: xacro_env=True) if this file is yours to trust")


class XacroRefused(ModelError):
    """A construct a xacro file may not use: .file and .line (None when it cannot be found) of the
    construct, .construct as written (e.g. '${python.type}', '$(env HOME)'), .reason."""

    def __init__(self, file, line, construct, reason):
        self.line, self.construct, self.reason = line, construct, reason
        where = f"line {line}: " if line else ""
        super().__init__(file, None, f"{where}{construct}: {reason}" if construct else where + reason)


def package_map(package_path=None, env=None):
    """{name: directory} of the explicit map and then ROS_PACKAGE_PATH (first one wins)."""
    out = {k: str(Path(v)) for k, v in (package_path or {}).items()}
    env = os.environ if env is None else env
    for d in (env.get("ROS_PACKAGE_PATH") or "").split(os.pathsep):
        if not d:
            continue
        d = Path(d)
        for cand in [d] + (sorted(p for p in d.iterdir() if p.is_dir()) if d.is_dir() else []):
            name = _package_name(cand)
            if name:
                out.setdefault(name, str(cand))
    return out


def _package_name(d):
    xml = d / "package.xml"
    if not xml.is_file():
        return None
    m = re.search(r"<name>\s*([^<\s]+)\s*</name>", xml.read_text(errors="replace"))
    return m.group(1) if m else d.name


def _read(path):
    """The text of the regular file `path`, decoded as xacro decodes it (a FIFO or device is refused
    without blocking on it)."""
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise Refused(f"{path} is not a regular file")
        if st.st_size > max_file_bytes():
            raise Refused(f"{path} is {st.st_size} bytes, over the size limit of {max_file_bytes()} bytes "
                          "(KINLOG_MAX_FILE_BYTES)")
        with io.open(fd, closefd=False) as f:
            return f.read()
    finally:
        os.close(fd)


def _line_of(text, construct):
    """The line of `construct` in the file text `text` (XML entities and attribute-value whitespace
    undone), or None."""
    i = text.find(construct)
    if i >= 0:
        return text.count("\n", 0, i) + 1
    for n, line in enumerate(text.split("\n")):
        if construct in html.unescape(line):
            return n + 1
    squeezed, lines = [], []            # a construct over several lines: compare without whitespace
    for n, line in enumerate(text.split("\n")):
        part = re.sub(r"\s+", "", html.unescape(line))
        squeezed.append(part)
        lines.append(sum(map(len, squeezed)))
    i = "".join(squeezed).find(re.sub(r"\s+", "", construct))
    return bisect.bisect_right(lines, i) + 1 if i >= 0 else None


class _Expansion:
    """One expansion: the package map, the directories it may read, whether it may read the
    environment, the texts it read (to locate a refused construct), and xacro's hooks."""

    def __init__(self, path, packages, env):
        import xacro
        from xacro import substitution_args as sa
        self.x, self.sa = xacro, sa
        self.given, self.main = str(path), os.path.abspath(path)
        version = _xacro_version()
        if not version.startswith("2."):     # the hooks replace xacro 2's functions by name
            raise ModelError(self.given, None, f"xacro {version} is installed; kinlog expands xacro files "
                             "with the xacro package 2.x only (pip install 'xacro>=2,<3')")
        self.packages, self.env = packages, env
        self.roots = [os.path.realpath(os.path.dirname(self.main))] + \
            [os.path.realpath(d) for d in packages.values()]
        self.sources = {}               # abspath -> (name as xacro knows it, text)
        self.texts = []                 # the texts xacro's eval_text is evaluating, innermost last
        self.includes = []              # the <xacro:include filename> attributes being processed
        self.macro_calls, self.max_macro_calls = 0, env_limit("KINLOG_XACRO_MAX_MACRO_CALLS", MAX_MACRO_CALLS,
                                                              "macro calls")
        self.refusal = None
        xacro_ns = {k: dict.__getitem__(xacro._global_symbols["xacro"], k)
                    for k in ("message", "warning", "error", "print_location")}
        xacro_ns.update(arg=lambda name: xacro.substitution_args_context["arg"][name], load_yaml=self.load_yaml,
                        dotify=xacro.YamlDictWrapper, tokenize=xacro.tokenize, fatal=self.fatal)
        functions = dict(BUILTINS, **MATH, math=Namespace("math", MATH), xacro=Namespace("xacro", xacro_ns),
                         load_yaml=self.load_yaml, dotify=xacro.YamlDictWrapper)
        self.expressions = Evaluator(functions, dotted=(xacro.YamlDictWrapper,))
        self.evals = Evaluator(dict(BUILTINS, **MATH, true=True, false=False, arg=self.eval_arg,
                                    find=self.find, env=self.eval_env, optenv=self.eval_optenv,
                                    dirname=self.eval_dirname))

    # -- the package map and the directories a file may read

    def find(self, pkg):
        if pkg not in self.packages:
            known = ", ".join(sorted(self.packages)) or "none"
            raise ModelError(self.given, None, f"xacro: package '{pkg}' is not in the package map (known: {known}); "
                             "give --package-path NAME=DIR (API: package_path={NAME: DIR}) or ROS_PACKAGE_PATH; "
                             "nothing is fetched")
        return self.packages[pkg]

    def confine(self, path, spec):
        real = os.path.realpath(path)
        if not any(real == r or real.startswith(r.rstrip(os.sep) + os.sep) for r in self.roots):
            names = ", ".join(f"{k}={v}" for k, v in sorted(self.packages.items())) or "none"
            what = "it is" if real == spec else f"it is {real},"
            raise Refused(f"{what} outside the directories a xacro file may read: its own directory "
                          f"{self.roots[0]} and the package map ({names}); give --package-path NAME=DIR "
                          "(API: package_path={NAME: DIR}) for a package it needs")

    def abs_spec(self, spec):
        """xacro's abs_filename_spec: package:// and relative names resolved, then confined."""
        if spec.startswith("package://"):
            pkg, _, rest = spec[len("package://"):].partition("/")
            path = os.path.join(self.find(pkg), rest)
        elif os.path.isabs(spec):
            path = spec
        else:
            parent = self.x.filestack[-1] if self.x.filestack else None
            path = os.path.join(os.path.dirname(parent) if parent else ".", spec)
        path = os.path.abspath(path)
        self.confine(path, spec)
        return path

    def read(self, path, name=None):
        text = _read(path)
        self.sources.setdefault(os.path.abspath(path), (name or path, text))
        return text

    def parse(self, inp, filename=None):
        """xacro's parse, reading a file (the main one or an include, after globbing) only when confined."""
        if inp is None:
            path = os.path.join(self.x.root_dir, filename)
            if os.path.abspath(path) != self.main:
                self.confine(path, filename)
            try:
                inp = self.read(path, filename)
            except OSError as e:
                self.x.filestack.pop()
                raise self.x.XacroException(f"{e.strerror}: {e.filename}", exc=e) from None
        return self.orig["parse"](inp, filename)

    def process_include(self, elt, macros, symbols, func):
        self.includes.append(elt.getAttribute("filename"))
        try:
            return self.orig["process_include"](elt, macros, symbols, func)
        except Refused as r:
            raise self.refuse(r.reason, self.includes[-1], f'<xacro:include filename="{self.includes[-1]}">') from None
        finally:
            self.includes.pop()

    def handle_macro_call(self, node, macros, symbols):
        if node.tagName.startswith("xacro:"):
            self.macro_calls += 1
            if self.macro_calls > self.max_macro_calls:
                tag = f"<{node.tagName}"
                raise self.refuse(f"more than {self.max_macro_calls} macro calls in one expansion "
                                  "(KINLOG_XACRO_MAX_MACRO_CALLS)", tag, tag + ">")
        return self.orig["handle_macro_call"](node, macros, symbols)

    def load_yaml(self, filename):
        """xacro.load_yaml on a confined .yaml/.yml file, its unit tags (!degrees 90) evaluated here."""
        import yaml
        if not isinstance(filename, str):
            raise TypeError(f"load_yaml: expected a file name, got {type(filename).__name__}")
        path = self.abs_spec(filename)
        if not path.lower().endswith((".yaml", ".yml")):
            raise Refused(f"load_yaml reads .yaml and .yml files only, not {filename}")
        text = self.read(path)

        class Loader(yaml.SafeLoader):  # the tags on a loader of its own: yaml.SafeLoader stays as it was
            pass

        for unit in self.x.ConstructUnits:
            Loader.add_constructor(unit.value.tag, self._unit(path, unit.value.conversion_constant))
        return self.x.YamlListWrapper.wrap(yaml.load(text, Loader=Loader))

    def _unit(self, path, factor):
        def construct(loader, node):
            value = loader.construct_scalar(node)
            try:
                return float(self.expressions.evaluate(value)) * factor
            except SyntaxError:
                raise self.x.XacroException(f"invalid expression: {value}") from None
            except Refused as r:
                line = _line_of(self.sources[os.path.abspath(path)][1], value)
                raise self._keep(XacroRefused(path, line, value, r.reason)) from None
        return construct

    def fatal(self, *args):
        raise self.x.XacroException(" ".join(map(str, args)))

    # -- expressions

    def names(self, table):
        """A property lookup from `table` up to (not into) xacro's own globals, which hold its python
        and xacro namespaces; an included file's namespace becomes a Scope."""
        def lookup(name):
            t = table
            while isinstance(t, self.x.Table):
                if dict.__contains__(t, name):
                    v = t[name]
                    return Scope(self.names(v)) if isinstance(v, self.x.NameSpace) else v
                t = t.parent
            raise KeyError(name)
        return lookup

    def eval_text(self, text, symbols):
        self.texts.append(text)
        try:
            return self.orig["eval_text"](text, symbols)
        finally:
            self.texts.pop()

    def safe_eval(self, expr, globals, locals=None):
        if not isinstance(globals, self.x.Table):       # only a Table reaches here once load_yaml is ours
            raise Refused("an expression outside a xacro document")
        try:
            return self.expressions.evaluate(expr, self.names(globals))
        except Refused as r:
            raise self.refuse(r.reason, self.written(r"\$\{[^}]*\}", expr, "${%s}" % expr.strip())) from None

    def eval_extension(self, s):
        """xacro's $(...): a refusal in it (the environment, $(eval ...)) located as written."""
        try:
            if s == "$(cwd)" and not self.env:
                raise Refused("$(cwd) reads the working directory; " + _ENV_HINT)
            return self.orig["eval_extension"](s)
        except (Refused, self.x.XacroException) as e:
            r = e if isinstance(e, Refused) else e.exc
            if not isinstance(r, Refused):
                raise
            raise self.refuse(r.reason, self.written(r"\$\([^)]*\)", s, s, whole=True)) from None

    def eval_env(self, name, default=None):
        if not self.env:
            raise Refused(f"it reads the environment variable {name}; " + _ENV_HINT)
        return self.orig["sa._eval_env"](name) if default is None else self.orig["sa._eval_optenv"](name, default)

    def eval_optenv(self, name, default=""):
        return self.eval_env(name, default)

    def eval_dirname(self):
        return self.orig["sa._eval_dirname"](None)      # xacro gives no file to $(dirname): its own error

    def eval_arg(self, name):
        return self.sa.convert_value(self.orig["sa._eval_arg"](name, args=self.x.substitution_args_context["arg"]),
                                     "auto")

    def sa_eval(self, s, context):
        """$(eval EXPR): xacro's names there are its functions first, then the substitution args."""
        args = context.setdefault("arg", {})

        def lookup(name):
            if name in self.evals.functions:
                raise KeyError(name)
            return self.sa.convert_value(args[name], "auto")
        return str(self.evals.evaluate(s, lookup))

    # -- locating a refused construct

    def written(self, pattern, expr, fallback, whole=False):
        """The construct as written in the text being evaluated: the span matching `pattern` that is
        `expr` (whole) or holds it (or the only such span), else `fallback`."""
        spans = re.findall(pattern, self.texts[-1]) if self.texts and isinstance(self.texts[-1], str) else []
        for s in spans:
            if (s if whole else s[2:-1]).strip() == expr.strip():
                return s
        return spans[0] if len(spans) == 1 else fallback

    def refuse(self, reason, construct, shown=None):
        """The XacroRefused for `construct` (as written; `shown` instead in the message)."""
        file, line = self.locate(construct)
        return self._keep(XacroRefused(file, line, shown or construct, reason))

    def _keep(self, err):
        if self.refusal is None:        # the first one is the cause; xacro may wrap or re-raise it
            self.refusal = err
        return err

    def locate(self, construct):
        """(file, line) of the construct: the file of the macro being expanded, then the file stack,
        then every file read."""
        order = []
        if self.x.macrostack and self.x.macrostack[-1].history[-1][-1]:
            order.append(self.x.macrostack[-1].history[-1][-1])
        order += [f for f in reversed(self.x.filestack or []) if f] + [name for name, _ in self.sources.values()]
        for f in order:
            entry = self.sources.get(os.path.abspath(f))
            line = entry and _line_of(entry[1], construct)
            if line:
                return entry[0], line
        first = next((f for f in order if os.path.abspath(f) in self.sources), None)
        return self.sources[os.path.abspath(first)][0] if first else self.main, None

    # -- installing the hooks

    @contextlib.contextmanager
    def installed(self):
        """xacro's module functions replaced by this expansion's for the time of the block ("sa." names
        are in xacro.substitution_args)."""
        hooks = {"abs_filename_spec": self.abs_spec, "parse": self.parse, "process_include": self.process_include,
                 "handle_macro_call": self.handle_macro_call,
                 "eval_text": self.eval_text, "safe_eval": self.safe_eval, "eval_extension": self.eval_extension,
                 "sa._eval_find": self.find, "sa._eval_env": self.eval_env, "sa._eval_optenv": self.eval_optenv,
                 "sa._eval": self.sa_eval}

        def where(k):
            return (self.sa, k[3:]) if k.startswith("sa.") else (self.x, k)
        self.orig = {k: getattr(*where(k)) for k in list(hooks) + ["sa._eval_dirname", "sa._eval_arg"]}
        for k, f in hooks.items():
            setattr(*where(k), f)
        try:
            yield
        finally:
            for k in hooks:
                setattr(*where(k), self.orig[k])


def _xacro_version():
    from importlib.metadata import PackageNotFoundError, version
    try:
        return version("xacro")
    except PackageNotFoundError:          # imported from a source tree without metadata
        return "unknown"


def _model_error_in(e):
    """The ModelError that caused the xacro exception `e` (xacro wraps what its hooks raise), or None."""
    seen = set()
    stack = [e]
    while stack:
        c = stack.pop()
        if c is None or id(c) in seen:
            continue
        seen.add(id(c))
        if isinstance(c, ModelError):
            return c
        stack += [getattr(c, "exc", None), c.__cause__, c.__context__]
    return None


def expand(path, package_path=None, args=None, env=False):
    """The URDF text of the xacro file `path` (ModelError naming the file on any xacro problem;
    XacroRefused naming the file and line for a construct a xacro file may not use). env: allow
    $(env), $(optenv) and $(cwd)."""
    import warnings
    import xacro
    from kinlog.base.errors import KinlogWarning
    path = Path(path)
    check_input(path, "xacro file")   # a regular file within KINLOG_MAX_FILE_BYTES, as every model file
    said = io.StringIO()              # xacro prints its warnings (and error context) on stderr
    with _LOCK:
        run = _Expansion(path, package_map(package_path), env)
        try:
            with run.installed(), contextlib.redirect_stderr(said):
                doc = xacro.process_file(str(path), mappings=dict(args or {}))
            if run.refusal is not None:         # refused even where xacro went on
                raise run.refusal
            if said.getvalue().strip():
                warnings.warn(KinlogWarning(f"{path}: xacro: {' / '.join(said.getvalue().split(chr(10))).strip(' /')}"),
                              stacklevel=3)
            return doc.toprettyxml(indent="  ")
        except Exception as e:  # noqa: BLE001 - xacro raises many kinds; all mean "cannot expand"
            cause = run.refusal or _model_error_in(e)
            if cause is not None:
                raise cause from None
            if isinstance(e, Refused):          # a hook outside any located construct (the main file itself)
                raise ModelError(str(path), None, f"xacro: {e.reason}") from None
            where = ""
            stack = [f for f in (getattr(xacro, "filestack", None) or []) if f]
            if stack and stack[-1] != str(path):
                where = f" (in {stack[-1]})"
            raise ModelError(str(path), None, f"xacro cannot expand it{where}: {type(e).__name__}: {e}") from None
        finally:
            xacro.all_includes = []


def import_xacro(path, out_dir, package_path=None, args=None, base_iri=None, mimic=False, env=False):
    """Expand the xacro file and import the URDF it gives (translator/urdf.py) into out_dir."""
    import tempfile
    from kinlog.translator.urdf import import_urdf
    path = Path(path)
    text = expand(path, package_path, args, env=env)
    name = path.name[:-len(".xacro")]
    name = name if name.endswith(".urdf") else name + ".urdf"
    with tempfile.TemporaryDirectory(prefix="kinlog-xacro-") as tmp:
        urdf = Path(tmp) / name
        urdf.write_text(text)
        try:
            return import_urdf(urdf, out_dir, base_iri=base_iri, mimic=mimic)
        except ModelError as e:         # name the user's file, not the temporary expansion
            raise ModelError(f"{path} (expanded by xacro)", e.node_id, e.message) from None
