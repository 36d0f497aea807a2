"""Commands that write never destroy what kinlog did not write.

An output directory (synth --out, import-urdf --out, pipeline.write_outputs) is written whole and holds
kinlog's marker (.kinlog-output). A directory kinlog wrote is replaced atomically; an empty one is used;
a directory without the marker that holds anything, or a file, is refused (exit 2, a message naming it
and --force) unless --force; the current directory (or one that holds it) is never replaced. show --out
writes a picture file: an existing file only with --force, a directory never."""
import os
import subprocess
import sys

import pytest

from kinlog import pipeline
from kinlog.base.atomic import OUTPUT_MARKER
from kinlog.base.errors import OutputError
from kinlog.cli import main

pytestmark = pytest.mark.usefixtures("private_cache")

LINK = ('<link name="{}"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" '
        'iyz="0"/></inertial></link>')
JOINT = ('<joint name="{0}" type="revolute"><parent link="{1}"/><child link="{2}"/><origin xyz="0 0 0.3"/>'
         '<axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="5" velocity="3"/></joint>')
URDF = ('<robot name="two">' + "".join(LINK.format(n) for n in ("base", "l1", "l2"))
        + JOINT.format("j1", "base", "l1") + JOINT.format("j2", "l1", "l2") + "</robot>")


@pytest.fixture
def robot(tmp_path):
    f = tmp_path / "two.urdf"
    f.write_text(URDF)
    return f


def synth(robot, out, *extra):
    return main(["--quiet", "synth", str(robot), "--query", "gravity", "--out", str(out), "--no-compile", *extra])


def no_leftovers(parent):
    """No private working directories of kinlog's left beside the outputs."""
    assert not [p.name for p in parent.iterdir() if p.name.startswith(".")], list(parent.iterdir())


def test_users_directory_survives_a_refused_synth(robot, tmp_path, capsys):
    d = tmp_path / "d"
    d.mkdir()
    (d / "IMPORTANT.txt").write_text("notes")
    assert synth(robot, d) == 2
    err = capsys.readouterr().err
    assert str(d) in err and "--force" in err and OUTPUT_MARKER in err and "Traceback" not in err, err
    assert sorted(p.name for p in d.iterdir()) == ["IMPORTANT.txt"] and (d / "IMPORTANT.txt").read_text() == "notes"
    no_leftovers(tmp_path)
    # --force replaces it
    assert synth(robot, d, "--force") == 0
    assert not (d / "IMPORTANT.txt").exists() and (d / OUTPUT_MARKER).is_file() and (d / "two_gravity.c").is_file()
    assert "two_gravity" in (d / OUTPUT_MARKER).read_text()
    no_leftovers(tmp_path)


def test_kinlogs_own_directory_is_replaced_whole(robot, tmp_path):
    d = tmp_path / "out"
    assert synth(robot, d) == 0
    (d / "stale.txt").write_text("from an earlier run")      # kinlog's directory: replaced whole
    assert synth(robot, d) == 0
    assert not (d / "stale.txt").exists() and (d / "two_gravity.h").is_file()
    e = tmp_path / "empty"
    e.mkdir()
    assert synth(robot, e) == 0 and (e / OUTPUT_MARKER).is_file()
    no_leftovers(tmp_path)


def test_a_file_is_never_replaced_by_a_directory(robot, tmp_path, capsys):
    f = tmp_path / "afile"
    f.write_text("mine")
    assert synth(robot, f) == 2
    err = capsys.readouterr().err
    assert str(f) in err and "a file" in err and "--force" in err, err
    assert f.is_file() and f.read_text() == "mine"
    link = tmp_path / "link"
    link.symlink_to(f)
    assert synth(robot, link) == 2 and link.is_symlink() and f.read_text() == "mine"
    no_leftovers(tmp_path)


def test_out_dot_refused_in_a_non_empty_directory(robot, tmp_path):
    """--out . (and --out .. from below) would replace the directory the user is in: refused, --force too."""
    cwd = tmp_path / "work"
    cwd.mkdir()
    (cwd / "mine.txt").write_text("x")
    for out, extra in ((".", []), (".", ["--force"]), ("..", ["--force"])):
        r = subprocess.run([sys.executable, "-m", "kinlog", "--quiet", "synth", str(robot), "--query", "gravity",
                            "--out", out, "--no-compile", *extra], cwd=cwd, capture_output=True, text=True)
        assert r.returncode == 2, r.stdout + r.stderr
        assert "current directory" in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert sorted(p.name for p in cwd.iterdir()) == ["mine.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["two.urdf", "work"]


def test_import_urdf_out(robot, tmp_path, capsys):
    d = tmp_path / "models"
    d.mkdir()
    (d / "notes.md").write_text("mine")
    assert main(["--quiet", "import-urdf", str(robot), "--out", str(d)]) == 2
    assert str(d) in capsys.readouterr().err and (d / "notes.md").read_text() == "mine"
    assert sorted(p.name for p in d.iterdir()) == ["notes.md"]
    assert main(["--quiet", "import-urdf", str(robot), "--out", str(d), "--force"]) == 0
    printed = capsys.readouterr().out.split()
    assert printed and all(p.startswith(str(d)) and os.path.isfile(p) for p in printed), printed
    assert (d / OUTPUT_MARKER).is_file() and not (d / "notes.md").exists()
    assert main(["--quiet", "import-urdf", str(robot), "--out", str(d)]) == 0    # kinlog's own: replaced
    no_leftovers(tmp_path)


def test_show_out_file(tmp_path, capsys):
    from conftest import gen3_files
    pic = tmp_path / "chain.dot"
    pic.write_text("my drawing")
    args = ["--quiet", "show", *map(str, gen3_files()), "--query", "fpk", "--part", "chain", "--out", str(pic)]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert str(pic) in err and "--force" in err and pic.read_text() == "my drawing", err
    assert main(args + ["--force"]) == 0 and pic.read_text().startswith("digraph")
    d = tmp_path / "dir.dot"
    d.mkdir()
    assert main(args[:-1] + [str(d), "--force"]) == 2 and d.is_dir()
    assert "is a directory" in capsys.readouterr().err


def test_write_outputs_force(robot, tmp_path):
    models, name = pipeline.import_models([robot], tmp_path / "m")
    q = pipeline.named_query(tmp_path / "gravity.jsonld", "gravity", models, default_gravity=True)
    syn = pipeline.synthesize(models, q, robot=name, query="gravity")
    d = tmp_path / "users"
    d.mkdir()
    (d / "keep").write_text("x")
    with pytest.raises(OutputError, match="--force"):
        pipeline.write_outputs(syn, d, compile_lib=False)
    assert sorted(p.name for p in d.iterdir()) == ["keep"]
    pipeline.write_outputs(syn, d, compile_lib=False, force=True)
    assert (d / OUTPUT_MARKER).is_file() and not (d / "keep").exists()
