"""The layers import downward only: base/ (errors, paths, atomic writes) imports nothing of kinlog's;
the translator, the engine and codegen never import the API package; caching wraps the translator's
pure stages instead of being imported by them; the pipeline does not import back from the proofs."""
import ast
from pathlib import Path

from conftest import ROOT

# folder -> the kinlog subpackages its modules may import
ALLOWED = {
    "base": set(),
    "datalog": {"base", "datalog"},
    "translator": {"base", "datalog", "translator"},
    "codegen": {"base", "datalog", "codegen", "translator"},
}
API = {"kinlog.api", "kinlog.pipeline", "kinlog.cli", "kinlog.proofs", "kinlog.show", "kinlog.targets", "kinlog.native"}


def _imports(path):
    """Every kinlog module a file imports (top level and inside functions), as dotted names."""
    tree = ast.parse(path.read_text())
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.add(node.module)
            out |= {f"{node.module}.{a.name}" for a in node.names}
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
    return {m for m in out if m == "kinlog" or m.startswith("kinlog.")}


def test_lower_layers_import_downward_only():
    wrong = []
    for folder, allowed in ALLOWED.items():
        for f in sorted((ROOT / folder).rglob("*.py")):
            for m in _imports(f):
                parts = m.split(".")
                if len(parts) == 1 or parts[1] not in allowed:     # `kinlog` itself is the API package
                    wrong.append(f"{f.relative_to(ROOT)} imports {m}")
    assert not wrong, "\n".join(wrong)


def test_translator_stages_do_not_import_their_cache():
    for stage in ("load.py", "validate.py", "facts.py"):
        imported = _imports(ROOT / "translator" / stage)
        assert "kinlog.translator.cache" not in imported, stage


def test_pipeline_and_proofs_form_no_circle():
    assert "kinlog.pipeline" not in _imports(ROOT / "kinlog" / "proofs.py")
    for f in (ROOT / "kinlog").glob("*.py"):
        if f.name not in ("api.py", "cli.py", "__init__.py", "__main__.py", "targets.py", "show.py"):
            assert not (_imports(f) & {"kinlog.api", "kinlog.cli"}), f


def test_api_package_is_not_imported_below_it():
    for folder in ALLOWED:
        for f in sorted((ROOT / folder).rglob("*.py")):
            assert not (_imports(f) & API), f
