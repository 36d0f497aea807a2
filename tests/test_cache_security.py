"""The cache cannot be planted (base/paths.py, base/seal.py): it is created private whatever the umask,
a root that others own or can write is refused, and every entry kinlog loads or trusts (solver
libraries, the native module, interface.json and ir.json, imported models, the translator's entries)
is checked against the seal written with it. A planted, swapped or damaged entry is ignored, removed
and built again with one CacheWarning; stale temporaries of killed processes are swept.

Each test works on a copy of one cache built once (module fixture): a copy keeps the cache's key, and
its paths were never loaded by this process (the dynamic loader reuses a library loaded from the same
path, which would hide a planted one)."""
import json
import os
import shutil
import stat
import subprocess
import textwrap
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

import kinlog
from kinlog.api import Solver
from kinlog.base import atomic, paths, seal
from kinlog.base.errors import CacheWarning, KinlogError

from conftest import PY, ROOT, assert_close


URDF = """<robot name="sealed">
  <link name="base"/>
  <link name="upper"><inertial><mass value="1.3"/><origin xyz="0.02 0.01 0.4" rpy="0.1 0 0"/>
    <inertia ixx="0.11" iyy="0.09" izz="0.05" ixy="0.01" ixz="0.002" iyz="-0.003"/></inertial></link>
  <link name="lower"><inertial><mass value="0.7"/><origin xyz="0 -0.02 0.3"/>
    <inertia ixx="0.04" iyy="0.05" izz="0.02" ixy="0" ixz="0.001" iyz="0"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="5"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="lower"/>
    <origin xyz="0 0.05 0.8" rpy="0 0.2 0"/>
    <axis xyz="0.6 0.8 0"/><limit lower="-3" upper="3" effort="10" velocity="5"/></joint>
</robot>
"""
Q, QD, QDD = np.array([0.3, -0.7]), np.array([0.5, 1.1]), np.array([-0.4, 0.9])


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """A cache holding the RNEA solver of a two-joint URDF (and the translator's entries, the native module)."""
    d = tmp_path_factory.mktemp("sealed")
    urdf = d / "sealed.urdf"
    urdf.write_text(URDF)
    cache = d / "cache"
    r = subprocess.run([PY, "-c", "import sys, kinlog; kinlog.synthesize(sys.argv[1], query='rnea')", str(urdf)],
                       env=dict(os.environ, KINLOG_CACHE=str(cache)), capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    return urdf, cache


@pytest.fixture
def cache(built, tmp_path, monkeypatch):
    """A copy of the built cache, as this process's KINLOG_CACHE: (urdf, cache root)."""
    urdf, original = built
    copy = tmp_path / "cache"
    shutil.copytree(original, copy, symlinks=True)
    monkeypatch.setenv("KINLOG_CACHE", str(copy))
    return urdf, copy


def tau_oracle(urdf):
    import pinocchio as pin
    model = pin.buildModelFromUrdf(str(urdf))
    return pin.rnea(model, model.createData(), Q, QD, QDD)


def entry_of(root, kind, glob="*"):
    found = [p for p in (root / kind).glob(glob) if not p.name.startswith(".")]
    assert len(found) == 1, found
    return found[0]


def synthesize_warned(urdf, **kw):
    """kinlog.synthesize, and the CacheWarnings it gave."""
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        s = kinlog.synthesize(urdf, **kw)
    return s, [str(w.message) for w in seen if issubclass(w.category, CacheWarning)]


def check_rnea(s, urdf):
    assert s.joints == ["shoulder", "elbow"]
    assert_close(s(q=Q, qd=QD, qdd=QDD)["tau"], tau_oracle(urdf), what="tau")


def compile_c(code, out):
    src = out.with_suffix(".c")
    src.write_text(textwrap.dedent(code))
    subprocess.run(["gcc", "-shared", "-fPIC", "-o", str(out), str(src)], check=True)
    src.unlink()


# -- a private root --------------------------------------------------------------------------------------

MODES = textwrap.dedent("""
    import os, sys
    os.umask(int(sys.argv[2], 8))
    import kinlog
    s = kinlog.synthesize(sys.argv[1], query="rnea")
    assert type(s._call).__name__ == "Caller"          # the native module was built in this cache too
""")


def not_private(root):
    wrong = []
    for d in [root.parent, root] + list(root.rglob("*")):
        st = d.lstat()
        mode = stat.S_IMODE(st.st_mode)
        if stat.S_ISDIR(st.st_mode) and mode != 0o700 or stat.S_ISREG(st.st_mode) and mode not in (0o600, 0o700):
            wrong.append(f"{d}: {mode:o}")
    return wrong


def test_umask_000_gives_private_directories_and_files(tmp_path):
    (tmp_path / "m.urdf").write_text(URDF)
    root = tmp_path / "fresh" / "cache"                 # its parent is made too, private
    r = subprocess.run([PY, "-c", MODES, str(tmp_path / "m.urdf"), "000"], capture_output=True, text=True,
                       env=dict(os.environ, KINLOG_CACHE=str(root)), timeout=900)
    assert r.returncode == 0, r.stderr
    assert list((root / "native").rglob("kinlog_native*.so")) and list((root / "solvers").rglob("lib*.so"))
    wrong = not_private(root)
    assert not wrong, "\n".join(wrong[:20])


def test_umask_002_gives_private_directories_and_files(tmp_path, monkeypatch):
    """Each way an entry is made (a kind's folder, a single-file entry, a directory entry whose files
    were written under the umask, executables among them) is private under a group-writable umask."""
    root = tmp_path / "fresh" / "cache"
    monkeypatch.setenv("KINLOG_CACHE", str(root))
    old = os.umask(0o002)
    try:
        seal.write(paths.cache_dir("facts") / "k", "{}")
        target = paths.cache_dir("solvers") / "entry"
        tmp = atomic.private_dir(target)
        (tmp / "sub").mkdir()
        (tmp / "sub" / "data.json").write_text("{}")
        (tmp / "demo").write_text("#!/bin/sh\n")
        os.chmod(tmp / "demo", 0o775)
        seal.publish(tmp, target)
    finally:
        os.umask(old)
    assert seal.open_entry(target).read("sub/data.json") == b"{}"
    assert stat.S_IMODE((target / "demo").stat().st_mode) == 0o700
    wrong = not_private(root)
    assert not wrong, "\n".join(wrong)


def test_a_root_owned_by_someone_else_is_refused(tmp_path, monkeypatch):
    if os.geteuid() != 0:
        pytest.skip("giving a directory to another user needs root (the tests run as root in CI)")
    import pwd
    nobody = pwd.getpwnam("nobody")
    root = tmp_path / "theirs"
    root.mkdir(mode=0o700)
    os.chown(root, nobody.pw_uid, nobody.pw_gid)
    monkeypatch.setenv("KINLOG_CACHE", str(root))
    (tmp_path / "m.urdf").write_text(URDF)
    with pytest.raises(KinlogError, match=rf"kinlog cache {root} belongs to nobody \(uid {nobody.pw_uid}\), not to you"
                                          r".*set KINLOG_CACHE to a private directory"):
        kinlog.synthesize(tmp_path / "m.urdf", query="rnea")
    assert os.listdir(root) == []                       # nothing was written into it


@pytest.mark.parametrize("mode, who", [(0o777, "its group and others"), (0o775, "its group"), (0o703, "others")])
def test_a_root_others_can_write_is_refused(tmp_path, monkeypatch, mode, who):
    root = tmp_path / "shared"
    root.mkdir()
    os.chmod(root, mode)
    monkeypatch.setenv("KINLOG_CACHE", str(root))
    (tmp_path / "m.urdf").write_text(URDF)
    with pytest.raises(KinlogError, match=rf"kinlog cache {root} is writable by {who} \(mode {mode:o}\).*"
                                          rf"chmod 700 {root}, or set KINLOG_CACHE"):
        kinlog.synthesize(tmp_path / "m.urdf", query="rnea")
    assert os.listdir(root) == []


def test_the_cli_refuses_it_in_one_line(tmp_path):
    root = tmp_path / "shared"
    root.mkdir()
    os.chmod(root, 0o777)
    (tmp_path / "m.urdf").write_text(URDF)
    r = subprocess.run([PY, "-m", "kinlog", "--quiet", "synth", str(tmp_path / "m.urdf"), "--query", "rnea",
                        "--out", str(tmp_path / "out")], env=dict(os.environ, KINLOG_CACHE=str(root)),
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert r.stderr.strip().splitlines() == [f"kinlog: error: kinlog cache {root} is writable by its group and others "
                                             f"(mode 777): anyone who can write there could plant code that kinlog "
                                             f"loads and runs; chmod 700 {root}, or set KINLOG_CACHE to a private "
                                             f"directory of your own"]


# -- planted entries ---------------------------------------------------------------------------------------

def test_a_planted_solver_library_is_not_loaded(cache, tmp_path):
    urdf, root = cache
    entry = entry_of(root, "solvers")
    lib = next(entry.glob("lib*.so"))
    fn = lib.name[3:-3]
    marker = tmp_path / "planted-ran"
    compile_c(f"""
        #include <stddef.h>
        #include <stdio.h>
        __attribute__((constructor)) static void planted(void) {{ fclose(fopen("{marker}", "w")); }}
        void {fn}_ffi(size_t n, const double *const *in, double *out)
        {{ (void)in; for (size_t i = 0; i < 2 * n; ++i) out[i] = 42; }}
    """, lib)
    s, said = synthesize_warned(urdf, query="rnea")
    assert not marker.exists(), "the planted library was loaded"
    check_rnea(s, urdf)
    assert len(said) == 1 and str(entry) in said[0] and "built again" in said[0], said
    s, said = synthesize_warned(urdf, query="rnea")          # rebuilt once: no more warnings
    assert said == []


def test_a_planted_native_module_is_not_loaded(cache, tmp_path):
    urdf, root = cache
    module = next((root / "native").rglob("kinlog_native*.so"))
    marker = tmp_path / "planted-ran"
    compile_c(f"""
        #include <stdio.h>
        __attribute__((constructor)) static void planted(void) {{ fclose(fopen("{marker}", "w")); }}
        void *PyInit_kinlog_native(void) {{ return 0; }}
    """, module)
    code = ("import sys, warnings, kinlog\nwarnings.simplefilter('always')\n"
            "s = kinlog.synthesize(sys.argv[1], query='rnea')\nprint(type(s._call).__name__)")
    for k in range(2):
        r = subprocess.run([PY, "-c", code, str(urdf)], capture_output=True, text=True, timeout=600,
                           env=dict(os.environ, KINLOG_CACHE=str(root)))
        assert r.returncode == 0, r.stderr
        assert not marker.exists(), "the planted native module was loaded"
        assert r.stdout.split() == ["Caller"], (r.stdout, r.stderr)     # rebuilt, not ctypes from now on
        assert (r.stderr.count("CacheWarning") == 1) if k == 0 else "Warning" not in r.stderr, r.stderr


def test_an_import_entry_redirected_to_another_model_is_rebuilt(cache):
    urdf, root = cache
    done = entry_of(root, "inputs", "import-*") / "done.json"
    record = json.loads(done.read_text())
    record["models"] = [str(f) for f in sorted((ROOT / "models" / "kinova-gen3").glob("*.jsonld"))]
    done.write_text(json.dumps(record))
    s, said = synthesize_warned(urdf, query="fvk")            # a new solver over the imported model
    assert s.joints == ["shoulder", "elbow"]
    assert len(said) == 1 and "import-" in said[0], said


def test_a_swapped_model_file_in_an_import_entry_is_rebuilt(cache):
    urdf, root = cache
    model = next((entry_of(root, "inputs", "import-*") / "model").rglob("*.jsonld"))
    model.write_text(model.read_text().replace("shoulder", "planted"))
    s, said = synthesize_warned(urdf, query="fvk")
    assert s.joints == ["shoulder", "elbow"] and len(said) == 1, said


def test_an_entry_copied_under_another_name_does_not_verify(cache):
    """A seal names its entry: the RDF of one file copied over another file's entry is not that file's."""
    _urdf, root = cache
    rdf = sorted(p for p in (root / "rdf").iterdir())
    assert len(rdf) >= 2
    shutil.copy(rdf[0], rdf[1])
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        assert seal.read(rdf[1]) is None and seal.read(rdf[0]) is not None
    assert [issubclass(w.category, CacheWarning) for w in seen] == [True]
    assert not rdf[1].exists()                                # removed, to be written again


def test_an_entry_sealed_with_another_key_does_not_verify(cache):
    """The key is the cache's own: an entry planted with a seal computed without it is refused."""
    urdf, root = cache
    (root / "seal.key").write_bytes(os.urandom(32))           # as if everything had been sealed by someone else
    s, said = synthesize_warned(urdf, query="rnea")
    check_rnea(s, urdf)
    assert said and all("built again" in m for m in said)


def test_a_key_others_could_read_is_replaced(cache):
    urdf, root = cache
    key = root / "seal.key"
    os.chmod(key, 0o644)
    s, said = synthesize_warned(urdf, query="rnea")
    check_rnea(s, urdf)
    assert stat.S_IMODE(key.stat().st_mode) == 0o600 and said       # a new key: the old entries rebuilt


# -- damaged entries -----------------------------------------------------------------------------------------

def _truncate(p):
    data = p.read_bytes()
    p.write_bytes(data[:len(data) // 3])


def _shrink_interface(p):
    doc = json.loads(p.read_text())
    doc["out_size"] = 1
    doc["outputs"][0]["size"] = 1
    doc["inputs"] = [dict(i, size=1) for i in doc["inputs"]]
    p.write_text(json.dumps(doc))


DAMAGE = {
    "truncated library": lambda e: _truncate(next(e.glob("lib*.so"))),
    "truncated interface.json": lambda e: _truncate(e / "interface.json"),
    "shrunken interface.json": lambda e: _shrink_interface(e / "interface.json"),
    "missing ir.json": lambda e: (e / "ir.json").unlink(),
    "missing seal": lambda e: (e / "seal.json").unlink(),
    "truncated seal": lambda e: _truncate(e / "seal.json"),
}


@pytest.mark.parametrize("damage", sorted(DAMAGE))
def test_a_damaged_solver_entry_is_rebuilt(cache, damage):
    urdf, root = cache
    entry = entry_of(root, "solvers")
    DAMAGE[damage](entry)
    s, said = synthesize_warned(urdf, query="rnea")
    check_rnea(s, urdf)
    assert len(said) == 1 and str(entry) in said[0], said
    assert synthesize_warned(urdf, query="rnea")[1] == []     # not every later call


def test_a_truncated_import_record_is_rebuilt(cache):
    urdf, root = cache
    _truncate(entry_of(root, "inputs", "import-*") / "done.json")
    s, said = synthesize_warned(urdf, query="fvk")
    assert s.joints == ["shoulder", "elbow"] and len(said) == 1, said
    assert synthesize_warned(urdf, query="fpk")[1] == []


def test_a_truncated_native_module_is_rebuilt_not_replaced_by_ctypes_for_ever(cache):
    urdf, root = cache
    _truncate(next((root / "native").rglob("kinlog_native*.so")))
    code = "import sys, kinlog\ns = kinlog.synthesize(sys.argv[1], query='rnea')\nprint(type(s._call).__name__)"
    for k in range(2):
        r = subprocess.run([PY, "-W", "always", "-c", code, str(urdf)], capture_output=True, text=True,
                           timeout=600, env=dict(os.environ, KINLOG_CACHE=str(root)))
        assert r.returncode == 0 and r.stdout.split() == ["Caller"], (r.stdout, r.stderr)
        assert ("CacheWarning" in r.stderr) == (k == 0) and "ctypes" not in r.stderr, r.stderr


TRANSLATOR = ("rdf", "facts", "model-facts", "shacl", "inertia", "models")


def _forget_solvers(root):
    """Remove the solver and query entries, so that a synthesis reads the translator's entries again."""
    for e in list((root / "solvers").iterdir()) + list((root / "inputs").glob("query-*")):
        atomic.discard(e)


def test_damaged_translator_entries_are_computed_again(cache):
    urdf, root = cache
    _forget_solvers(root)
    kinlog.synthesize(urdf, query="rnea")             # the translator's entries for this copy's paths
    for kind in TRANSLATOR:
        for e in (root / kind).iterdir():
            _truncate(e)
    _forget_solvers(root)
    s, said = synthesize_warned(urdf, query="rnea")
    check_rnea(s, urdf)
    assert {kind for kind in TRANSLATOR if any(f"{root / kind}/" in m for m in said)} == set(TRANSLATOR), said
    for m in said:                                    # each written again, sealed
        assert seal.read(Path(m.split()[2])) is not None, m


def test_a_solver_directory_of_the_user_is_checked_against_its_ir(cache, tmp_path):
    """Outside the cache (e.g. synth --out) nothing is sealed; interface.json must still fit ir.json
    before any call: a shrunken interface would let the solver write past the outputs."""
    urdf, root = cache
    mine = tmp_path / "mine"
    shutil.copytree(entry_of(root, "solvers"), mine)
    _shrink_interface(mine / "interface.json")
    with pytest.raises(KinlogError, match=rf"{mine}: interface.json does not fit ir.json \(inputs"):
        Solver(mine)
    shutil.copy(entry_of(root, "solvers") / "interface.json", mine / "interface.json")
    check_rnea(Solver(mine), urdf)


# -- temporaries of killed processes --------------------------------------------------------------------------

def test_stale_temporaries_are_swept_fresh_ones_and_others_kept(tmp_path, monkeypatch):
    root = tmp_path / "cache"
    solvers = root / "solvers"
    solvers.mkdir(parents=True, mode=0o700)
    os.chmod(root, 0o700)
    old = time.time() - 2 * 24 * 3600
    stale_dir = solvers / ".abc.x1y2z3.kinlog-tmp"
    (stale_dir / "entry").mkdir(parents=True)
    stale_file = solvers / ".abc.json.q9w8.kinlog-tmp"
    stale_file.write_text("{")
    fresh = solvers / ".def.k3j4.kinlog-tmp"
    fresh.mkdir()
    users = solvers / ".not-kinlogs"                        # a dot file kinlog did not make
    users.write_text("x")
    for p in (stale_dir, stale_file, users):
        os.utime(p, (old, old))
    monkeypatch.setenv("KINLOG_CACHE", str(root))
    assert paths.cache_dir("solvers") == solvers
    assert sorted(p.name for p in solvers.iterdir()) == [".def.k3j4.kinlog-tmp", ".not-kinlogs"]


# -- the seal itself ---------------------------------------------------------------------------------------

def test_single_file_entries_round_trip_and_refuse_any_change(tmp_path, monkeypatch):
    monkeypatch.setenv("KINLOG_CACHE", str(tmp_path / "c"))
    e = paths.cache_dir("facts") / "k"
    seal.write(e, '{"a": 1}')
    assert seal.read(e) == b'{"a": 1}' and stat.S_IMODE(e.stat().st_mode) == 0o600
    raw = e.read_bytes()
    for changed in (raw[:-1], raw + b" ", raw.replace(b'"a"', b'"b"'), b'{"a": 1}', b""):
        e.write_bytes(changed)
        with pytest.warns(CacheWarning, match="does not match the seal"):
            assert seal.read(e) is None
        assert not e.exists()
    assert seal.read(e) is None                             # absent: no warning
    os.mkfifo(e)                                            # never blocks on something that is not a file
    with pytest.warns(CacheWarning, match="cannot be read"):
        assert seal.read(e) is None
