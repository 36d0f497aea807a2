"""Bounded inputs (translator/limits.py): every model file and context is a regular file within
KINLOG_MAX_FILE_BYTES, refused before it is read otherwise; a mapped context stays inside its directory;
the joint limit is checked by the importers on the user's file, before anything is written to the cache."""
import json
import os
import subprocess
import textwrap
from pathlib import Path

import pytest

import kinlog
from kinlog.base.errors import ModelError
from kinlog.translator.contexts import OfflineLoader, context_map
from kinlog.translator.load import load_models

from conftest import PY


URDF = """<robot name="bounded">
  <link name="base"/>
  <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/>
    </inertial></link>
  <link name="b"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/>
    </inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
  <joint name="j2" type="continuous"><parent link="a"/><child link="b"/><origin xyz="0 0 1"/>
    <axis xyz="0 1 0"/></joint>
</robot>
"""
XACRO = """<?xml version="1.0"?>
<robot name="bounded" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="m" value="1"/>
  <link name="base"/>
  <link name="a"><inertial><mass value="${m}"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/>
    </inertial></link>
  <link name="b"><inertial><mass value="${m}"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/>
    </inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
  <joint name="j2" type="continuous"><parent link="a"/><child link="b"/><origin xyz="0 0 1"/>
    <axis xyz="0 1 0"/></joint>
</robot>
"""
MJCF = """<mujoco model="bounded"><worldbody>
  <body name="a"><joint name="j1" type="hinge" axis="0 0 1"/><geom type="sphere" size="0.1" mass="1"/>
    <body name="b" pos="0 0 1"><joint name="j2" type="hinge" axis="0 1 0"/>
      <geom type="sphere" size="0.1" mass="1"/></body>
  </body>
</worldbody></mujoco>
"""
FILES = {"urdf": ("robot.urdf", URDF), "xacro": ("robot.urdf.xacro", XACRO), "mjcf": ("robot.xml", MJCF)}


def imported_nothing(cache):
    """No import entry, and no temporary of one, was written to the cache."""
    inputs = Path(cache) / "inputs"
    return not inputs.exists() or not list(inputs.iterdir())


def _model(tmp_path, kind):
    if kind == "mjcf":
        pytest.importorskip("mujoco", reason="MJCF import needs the mujoco package (the mjcf extra)")
    if kind == "xacro":
        pytest.importorskip("xacro", reason="xacro import needs the xacro package (the xacro extra)")
    name, text = FILES[kind]
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.mark.parametrize("kind", sorted(FILES))
def test_an_oversize_model_is_refused_naming_it(tmp_path, private_cache, monkeypatch, kind):
    model = _model(tmp_path, kind)
    monkeypatch.setenv("KINLOG_MAX_FILE_BYTES", "200")
    with pytest.raises(ModelError) as e:
        kinlog.synthesize(model, query="fpk")
    size, what = model.stat().st_size, "xacro file" if kind == "xacro" else "model file"
    assert str(e.value) == (f"{model}: {what} is {size} bytes, over the size limit of 200 bytes "
                            "(KINLOG_MAX_FILE_BYTES)")
    assert imported_nothing(private_cache)


def test_an_oversize_xacro_include_is_refused(tmp_path, private_cache, monkeypatch):
    pytest.importorskip("xacro", reason="xacro import needs the xacro package (the xacro extra)")
    inc = tmp_path / "big.xacro"
    inc.write_text('<robot xmlns:xacro="http://www.ros.org/wiki/xacro"><link name="pad"/>' + " " * 3000 + "</robot>")
    main = tmp_path / "robot.urdf.xacro"
    main.write_text(XACRO.replace('<link name="base"/>', '<link name="base"/><xacro:include filename="big.xacro"/>'))
    monkeypatch.setenv("KINLOG_MAX_FILE_BYTES", str(main.stat().st_size))
    with pytest.raises(ModelError) as e:
        kinlog.synthesize(main, query="fpk")
    assert e.value.file == str(main)
    assert f"{inc} is {inc.stat().st_size} bytes, over the size limit of {main.stat().st_size} bytes" in str(e.value)
    assert imported_nothing(private_cache)


def test_a_50_mb_urdf_is_refused_before_it_is_read(tmp_path, private_cache):
    """At the default limit (16 MiB); a sparse file, so the test writes nothing and would see any read."""
    big = tmp_path / "big.urdf"
    with open(big, "wb") as f:
        f.write(b"<robot name='big'>")
        f.truncate(50 * 1024 * 1024)
    with pytest.raises(ModelError, match=rf"^{big}: model file is 52428800 bytes, over the size limit of 16777216 "
                                         r"bytes \(KINLOG_MAX_FILE_BYTES\)$"):
        kinlog.synthesize(big, query="fpk")


def test_an_oversize_urdf_is_refused_by_the_importer_too(tmp_path, monkeypatch):
    """The importer checks what it reads itself (a description imported without the API)."""
    from kinlog.translator.urdf import import_urdf
    model = _model(tmp_path, "urdf")
    monkeypatch.setenv("KINLOG_MAX_FILE_BYTES", "200")
    with pytest.raises(ModelError, match=rf"^{model}: URDF is \d+ bytes, over the size limit of 200 bytes"):
        import_urdf(model, tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_an_oversize_jsonld_model_and_context_are_refused(tmp_path, monkeypatch):
    ctx = tmp_path / "ctx.jsonld"
    ctx.write_text(json.dumps({"@context": {"ex": "urn:ex:", "p": "ex:p", "pad": "x" * 2000}}))
    doc = tmp_path / "m.jsonld"
    doc.write_text(json.dumps({"@context": ctx.as_uri(), "@id": "ex:s", "p": 1}))
    monkeypatch.setenv("KINLOG_MAX_FILE_BYTES", "1000")
    with pytest.raises(ModelError) as e:
        load_models([doc])
    assert str(e.value) == (f"{doc}: context {ctx.as_uri()} ({ctx}) is {ctx.stat().st_size} bytes, over the size "
                            "limit of 1000 bytes (KINLOG_MAX_FILE_BYTES)")
    monkeypatch.setenv("KINLOG_MAX_FILE_BYTES", "50")
    with pytest.raises(ModelError, match=rf"^{doc}: model file is \d+ bytes, over the size limit of 50 bytes"):
        load_models([doc])


# Devices and pipes as models or contexts: each case runs in one child process with a time and memory
# limit, so that an unbounded read (it grew a process to 2.7 GB) or a wait for a writer fails, not hangs.
DEVICES = textwrap.dedent("""
    import json, os, resource, sys, tempfile
    from pathlib import Path
    resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))
    import kinlog
    from kinlog.base.errors import KinlogError
    from kinlog.translator.load import load_models
    d = Path(sys.argv[1])

    def case(name, f):
        try:
            f()
            print(name, "| accepted")
        except KinlogError as e:
            print(name, "|", e)
        except MemoryError:
            print(name, "| MemoryError")
        sys.stdout.flush()

    def context(url):
        doc = d / "m.jsonld"
        doc.write_text(json.dumps({"@context": url, "@id": "urn:ex:s", "urn:ex:p": 1}))
        return lambda: load_models([doc])
    case("zero-context", context("file:///dev/zero"))          # outside the model's folder: never opened
    os.mkfifo(d / "ctx.jsonld")
    case("fifo-context", context((d / "ctx.jsonld").as_uri()))
    fifo = d / "robot.urdf"
    os.mkfifo(fifo)
    case("fifo-urdf", lambda: kinlog.synthesize(fifo, query="fpk"))
    case("zero-model", lambda: kinlog.synthesize("/dev/zero", query="fpk"))
    mj = d / "inc.xml"
    mj.write_text('<mujoco model="m"><include file="/dev/zero"/><worldbody/></mujoco>')
    case("zero-mjcf-include", lambda: kinlog.synthesize(mj, query="fpk"))
""")


@pytest.fixture(scope="module")
def devices(tmp_path_factory):
    pytest.importorskip("mujoco", reason="the MJCF case needs the mujoco package")
    d = tmp_path_factory.mktemp("devices")
    p = subprocess.Popen([PY, "-c", DEVICES, str(d)], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=dict(os.environ, KINLOG_CACHE=str(d / "cache")))
    try:
        out, err = p.communicate(timeout=300)     # stdin stays open and empty: a reader of it would wait
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        pytest.fail(f"a device or pipe was read without end (the child hung):\n{out}\n{err[-2000:]}")
    assert p.returncode == 0, err[-3000:]
    return d, dict(line.split(" | ", 1) for line in out.splitlines())


@pytest.mark.parametrize("case, file, problem", [
    ("fifo-context", "m.jsonld", "context file://{d}/ctx.jsonld ({d}/ctx.jsonld) is a FIFO (pipe), not a regular file"),
    ("fifo-urdf", "robot.urdf", "model file is a FIFO (pipe), not a regular file"),
    ("zero-model", "/dev/zero", "model file is a character device, not a regular file"),
    ("zero-mjcf-include", "inc.xml", "MJCF file (/dev/zero) is a character device, not a regular file"),
])
def test_devices_and_pipes_are_refused_naming_the_file(devices, case, file, problem):
    d, said = devices
    where = file if file.startswith("/") else str(d / file)
    assert said[case] == f"{where}: {problem.format(d=d)}: kinlog reads models and contexts from regular files only"


def test_a_context_outside_the_models_folder_is_never_read(devices, tmp_path):
    """A model's file:// context (a relative one resolves to it) is read only from the model's folder or a
    mapped context folder: /dev/zero is refused before it is opened, and so is valid JSON elsewhere."""
    d, said = devices
    assert said["zero-context"] == (f"{d / 'm.jsonld'}: context file:///dev/zero lies outside the model's folder "
                                    "and every mapped context folder; a model's contexts are files beside it (or "
                                    "mapped with --context-map)")
    secret = tmp_path / "secret.jsonld"
    secret.write_text(json.dumps({"@context": {"p": "urn:ex:secret"}}))
    (tmp_path / "models").mkdir()
    doc = tmp_path / "models" / "m.jsonld"
    for url in (secret.as_uri(), "../secret.jsonld"):
        doc.write_text(json.dumps({"@context": url, "@id": "urn:ex:s", "p": 1}))
        with pytest.raises(ModelError, match="lies outside the model's folder"):
            load_models([doc])
    beside = tmp_path / "models" / "ctx.jsonld"         # beside the model: read
    beside.write_text(json.dumps({"@context": {"p": "urn:ex:beside"}}))
    doc.write_text(json.dumps({"@context": "ctx.jsonld", "@id": "urn:ex:s", "p": 1}))
    assert {str(p) for _s, p, _o in load_models([doc]).triples} == {"urn:ex:beside"}


def test_a_mapped_context_stays_in_its_directory(tmp_path):
    mapped = tmp_path / "contexts"
    (mapped / "sub").mkdir(parents=True)
    (mapped / "sub" / "ok.jsonld").write_text(json.dumps({"@context": {"p": "urn:ex:ok"}}))
    secret = tmp_path / "secret.jsonld"                 # valid JSON outside the mapped directory
    secret.write_text(json.dumps({"@context": {"p": "urn:ex:secret"}}))
    cmap = {"https://example.org/ctx/": str(mapped)}
    doc = tmp_path / "m.jsonld"

    def load(url):
        doc.write_text(json.dumps({"@context": url, "@id": "urn:ex:s", "p": 1}))
        return {str(p) for _s, p, _o in load_models([doc], cmap).triples}
    assert load("https://example.org/ctx/sub/ok.jsonld") == {"urn:ex:ok"}
    url = "https://example.org/ctx/" + str(secret)      # ...ctx//tmp/.../secret.jsonld: an absolute path
    with pytest.raises(ModelError) as e:
        load(url)
    assert str(e.value) == (f"{doc}: context {url}: the path after the mapped prefix https://example.org/ctx/ "
                            f"({str(secret)!r}) leaves its directory {mapped}; a mapped context is a file inside it")
    # JSON-LD resolves `..` in a URL before the loader sees it; the loader refuses one all the same
    loader = OfflineLoader(context_map(cmap), referrer=doc)
    for url in ("https://example.org/ctx/../secret.jsonld", "https://example.org/ctx/sub/../../secret.jsonld"):
        with pytest.raises(ModelError, match=f"leaves its directory {mapped}"):
            loader(url)
        with pytest.raises(ModelError):
            load(url)


@pytest.mark.parametrize("kind, count", [("urdf", 2), ("xacro", 2), ("mjcf", 4)])   # MJCF: 2 hinges, 2 welds
def test_the_joint_limit_is_checked_by_the_importer_on_the_users_file(tmp_path, private_cache, monkeypatch,
                                                                       kind, count):
    model = _model(tmp_path, kind)
    monkeypatch.setenv("KINLOG_MAX_JOINTS", "1")
    with pytest.raises(ModelError) as e:
        kinlog.synthesize(model, query="fpk")
    where = f"{model} (expanded by xacro)" if kind == "xacro" else str(model)
    assert str(e.value) == f"{where}: model has {count} joints, over the limit of 1 joints (KINLOG_MAX_JOINTS)"
    assert imported_nothing(private_cache)
