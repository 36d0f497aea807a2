"""xacro -> URDF -> JSON-LD: a .xacro robot description expanded by the `xacro` package, then read by
translator/urdf.py.

    import_xacro(path, out_dir, package_path=None, args=None) -> [Path, ...]

ROS packages are found through a package map only -- nothing is fetched and no ROS installation is
asked: `package_path` ({name: directory}, the CLI's --package-path NAME=DIR) first, then the
directories of ROS_PACKAGE_PATH (':'-separated; each one is a package itself, named by its
package.xml's <name> or its folder, or holds packages as sub-folders). `$(find NAME)` becomes the
package's directory; `<xacro:include filename="package://NAME/...">` a file inside it. package://
URIs left in the expanded URDF (meshes) are not read. Any xacro problem (malformed XML, an unknown
macro or property, an unknown package, a missing include) is a ModelError naming the file.
"""
import os
import re
import threading
from pathlib import Path

from kinlog.base.errors import ModelError
from kinlog.translator.limits import check_input

_LOCK = threading.Lock()          # xacro keeps its state (file stack, arguments) in module globals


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


def expand(path, package_path=None, args=None):
    """The URDF text of the xacro file `path` (ModelError naming the file on any xacro problem)."""
    import xacro
    from xacro import substitution_args as sa
    path = Path(path)
    check_input(path, "xacro file")
    packages = package_map(package_path)

    def find(pkg):
        if pkg not in packages:
            known = ", ".join(sorted(packages)) or "none"
            raise ModelError(str(path), None, f"xacro: package '{pkg}' is not in the package map (known: {known}); "
                             "give --package-path NAME=DIR (API: package_path={NAME: DIR}) or ROS_PACKAGE_PATH; "
                             "nothing is fetched")
        return packages[pkg]

    orig_abs, orig_find = xacro.abs_filename_spec, sa._eval_find

    def abs_spec(spec):
        if spec.startswith("package://"):
            pkg, _, rest = spec[len("package://"):].partition("/")
            return os.path.join(find(pkg), rest)
        return orig_abs(spec)

    import contextlib
    import io
    import warnings
    from kinlog.base.errors import KinlogWarning
    said = io.StringIO()              # xacro prints its warnings (and error context) on stderr
    with _LOCK:
        xacro.abs_filename_spec, sa._eval_find = abs_spec, find
        try:
            with contextlib.redirect_stderr(said):
                doc = xacro.process_file(str(path), mappings=dict(args or {}))
            if said.getvalue().strip():
                warnings.warn(KinlogWarning(f"{path}: xacro: {' / '.join(said.getvalue().split(chr(10))).strip(' /')}"),
                              stacklevel=3)
            return doc.toprettyxml(indent="  ")
        except ModelError:
            raise
        except Exception as e:  # noqa: BLE001 - xacro raises many kinds; all mean "cannot expand"
            where = ""
            stack = [f for f in (getattr(xacro, "filestack", None) or []) if f]
            if stack and stack[-1] != str(path):
                where = f" (in {stack[-1]})"
            raise ModelError(str(path), None, f"xacro cannot expand it{where}: {type(e).__name__}: {e}") from None
        finally:
            xacro.abs_filename_spec, sa._eval_find = orig_abs, orig_find
            xacro.all_includes = []


def import_xacro(path, out_dir, package_path=None, args=None, base_iri=None, mimic=False):
    """Expand the xacro file and import the URDF it gives (translator/urdf.py) into out_dir."""
    import tempfile
    from kinlog.translator.urdf import import_urdf
    path = Path(path)
    text = expand(path, package_path, args)
    name = path.name[:-len(".xacro")]
    name = name if name.endswith(".urdf") else name + ".urdf"
    with tempfile.TemporaryDirectory(prefix="kinlog-xacro-") as tmp:
        urdf = Path(tmp) / name
        urdf.write_text(text)
        try:
            return import_urdf(urdf, out_dir, base_iri=base_iri, mimic=mimic)
        except ModelError as e:         # name the user's file, not the temporary expansion
            raise ModelError(f"{path} (expanded by xacro)", e.node_id, e.message) from None
