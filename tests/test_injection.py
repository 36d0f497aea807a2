"""A model file is data: no text of it reaches generated C unescaped (docs/security.md).

Every field of every input format that reaches C -- JSON-LD IRIs of joints, links, frames and queries (as
written and percent-encoded), URDF robot, link and joint names, MJCF model, body and joint names, frame
names, policy names and values, output names, the robot name -- carries each payload: a comment end,
newlines, #, quotes, backslashes, a trigraph, NUL and a constructor that would create a marker file when
the library is loaded or the demo runs. Each input is either refused with a clear error (a KinlogError
naming the file and the element, never the C compiler's) or synthesized: compiled with -Wall -Wextra
-Werror -pedantic, the library loaded and called, the demo run, the model's own names kept, and the marker
never created.

One 2-joint robot. A synthesizing case runs twice: parameters=runtime (the default header and source, the
parameter layout comments) and articulated_inertia=cached + parameters=runtime (the split header, its
joint list and cache comments); the combined payload also runs the plain default, FPK and a Jacobian.
"""
import json
import os
import re
import subprocess
import sys
import warnings
from pathlib import Path
from urllib.parse import quote
from xml.sax.saxutils import quoteattr

import numpy as np
import pytest

import kinlog
from conftest import ROOT
from kinlog.base.errors import BuildError, KinlogError, ModelError, QueryError
from kinlog.codegen import c_text
from kinlog.codegen.names import MAX_FUNCTION_NAME, c_identifier, own_names
from kinlog.translator.iris import iri_problem, shown

pytestmark = pytest.mark.usefixtures("private_cache")

MARK = "@MARKER@"           # replaced by the marker file's path (no spaces: it sits in a pytest tmp dir)
PAYLOADS = {
    "comment_end": "*/X/*",
    "newline": "a\nb\r\nc",
    "hash": "a#b",
    "double_quote": 'a"b',
    "single_quote": "a'b",
    "backslash": "a\\b\\",
    "trigraph": "a??/",
    "nul": "a\x00b",
    "constructor": '*/ static void __attribute__((constructor)) f(void){system("touch ' + MARK + '");} /*',
    # the same without spaces, which PyLD would drop from an IRI: it compiles where the names are raw
    "constructor_tight": '*/int/**/system(const/**/char*);__attribute__((constructor))static/**/void/**/'
                         'f(void){system("touch${IFS}' + MARK + '");}/*',
}
PAYLOADS["all"] = "".join(PAYLOADS.values())
VARIANTS = {"params": {"parameters": "runtime"},
            "split": {"articulated_inertia": "cached", "parameters": "runtime"}}

URDF = """<robot name={robot}>
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.01 0 0.1"/><mass value="1.5"/>
    <inertia ixx="0.01" iyy="0.02" izz="0.015" ixy="0.001" ixz="0" iyz="0"/></inertial></link>
  <link name={l2}><inertial><origin xyz="0 0.02 0.1"/><mass value="0.8"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.005" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name={j1} type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link={l2}/><origin xyz="0 0 0.2" rpy="0.1 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
"""

MJCF = """<mujoco model={model}>
  <worldbody>
    <body name={b1} pos="0 0 0.1">
      <joint name={j1} type="hinge" axis="0 0 1"/>
      <geom type="sphere" size="0.05" mass="1"/>
      <body name="b2" pos="0 0 0.3">
        <joint name="j2" type="hinge" axis="1 0 0"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.2" size="0.03" mass="0.5"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


@pytest.fixture
def marker(tmp_path):
    m = tmp_path / "MARKER"
    assert " " not in str(m)
    yield m
    assert not m.exists(), "a payload ran code"


def payload(name, marker):
    return PAYLOADS[name].replace(MARK, str(marker))


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """The robot's JSON-LD, imported once from its URDF (tiny.jsonld and queries/tiny-<query>.jsonld)."""
    from kinlog.translator.urdf import import_urdf
    d = tmp_path_factory.mktemp("tiny")
    (d / "tiny.urdf").write_text(URDF.format(robot='"tiny"', l2='"l2"', j1='"j1"'))
    import_urdf(d / "tiny.urdf", d / "jsonld")
    return d / "jsonld"


def _jsonld(tiny, out, fields, robot_query="aba"):
    """A copy of the tiny robot whose IRIs end in the given texts: fields {field: text}, field one of joint
    (rob:joint/j1...), link (rob:link/l2...), frame (rob:link/l1/root...), query (rob:query/aba...); the
    text goes into the JSON as it is (json-escaped), so it is the @id as written."""
    pattern = {"joint": r'(?<="rob:joint/j1)(?=["/])', "link": r'(?<="rob:link/l2)(?=["/])',
               "frame": r'(?<="rob:link/l1/root)(?=["/])', "query": r'(?<="rob:query/' + robot_query + r')(?=["/])'}
    out.mkdir(parents=True, exist_ok=True)
    texts = {"model": (tiny / "tiny.jsonld").read_text(),
             "query": (tiny / "queries" / f"tiny-{robot_query}.jsonld").read_text()}
    for field, text in fields.items():
        escaped = json.dumps(text)[1:-1]
        for k in texts:
            texts[k] = re.sub(pattern[field], lambda _m: escaped, texts[k])
    (out / "tiny.jsonld").write_text(texts["model"])
    (out / "query.jsonld").write_text(texts["query"])
    return out / "tiny.jsonld", out / "query.jsonld"


def _synthesize(models, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return kinlog.synthesize(models, **kw)


def _named(models, query, text, **kw):
    """Synthesize with robot=text: the solver's name is derived from it (an identifier), or, past
    MAX_FUNCTION_NAME characters, refused before the rules run (then synthesized with its first 16)."""
    fn = f"{c_identifier(text)}_{Path(str(query)).name.split('.')[0]}"
    if len(fn) > MAX_FUNCTION_NAME:
        with pytest.raises(KinlogError, match="characters long") as e:
            _synthesize(models, query=query, robot=text, **kw)
        assert "--robot" in str(e.value) and not isinstance(e.value, BuildError)
        text = text[:16]
    solver = _synthesize(models, query=query, robot=text, **kw)
    assert solver.name == f"{c_identifier(text)}_{Path(str(query)).name.split('.')[0]}"
    assert re.fullmatch(r"[a-z0-9_]+", solver.name) and c_text.identifier(solver.name)
    return solver


def _exercise(solver, marker):
    """The library is loaded (synthesize loads it): call it on a state, run its demo; the marker is absent."""
    r = np.random.default_rng(7)
    sizes = {i["name"]: i["size"] for i in solver.interface["inputs"]}
    args = {n: (solver.default_params() if n == "params" else r.uniform(-1, 1, s)) for n, s in sizes.items()}
    if solver.cache is not None:
        solver.update(**{n: args[n] for n in solver.update_inputs})
    out = solver(**args)
    assert all(np.all(np.isfinite(v)) for v in out.values())
    demo = solver.directory / f"{solver.name}_demo"
    run = subprocess.run([str(demo)], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert "configuration 2" in run.stdout
    assert not marker.exists(), "a payload ran code"
    return out


def _c_files(solver):
    return {f.name: f.read_text() for f in solver.directory.iterdir() if f.suffix in (".c", ".h")}


def _shows_escaped(solver, name):
    """The model's own name is in the header's comments, escaped (c_text.comment) and never raw where
    escaping changes it."""
    header = _c_files(solver)[f"{solver.name}.h"]
    assert str(c_text.comment(name)) in header, f"{name!r} not documented in {solver.name}.h"


def _refused(excinfo, file):
    """A clear refusal: a KinlogError (not the compiler's BuildError) on one line, naming the file."""
    e = excinfo.value
    assert not isinstance(e, BuildError), f"the C compiler was reached: {e}"
    assert str(file) in str(e) and "\n" not in str(e), str(e)
    return str(e)


# -- JSON-LD IRIs, as written ----------------------------------------------------------------------------
@pytest.mark.parametrize("field", ["joint", "link", "frame", "query"])
@pytest.mark.parametrize("name", [p for p in PAYLOADS if p != "all"])
def test_jsonld_iri_as_written(tiny, tmp_path, marker, name, field):
    """A payload written into an @id: an IRI that RFC 3987 refuses (space, control character, quote,
    backslash, braces) is a ModelError naming the file and the @id as written, before any C; one it
    accepts (*/, #, ', ??/) is escaped in C."""
    text = payload(name, marker)
    model, query = _jsonld(tiny, tmp_path / "m", {field: text})
    iri = "https://w3id.org/kinlog/robots/tiny/" + {"joint": "joint/j1", "link": "link/l2", "frame": "link/l1/root",
                                                     "query": "query/aba"}[field] + text
    if iri_problem(iri) is not None:
        with pytest.raises(ModelError) as e:
            _synthesize([model], query=query)
        msg = _refused(e, query if field == "query" else model)
        assert "not a valid IRI" in msg and shown({"joint": "rob:joint/j1", "link": "rob:link/l2",
                                                    "frame": "rob:link/l1/root", "query": "rob:query/aba"}[field]
                                                   + text)[:60] in msg, msg
        return
    # the joint's IRI is in both headers' joint lists: both variants; the other IRIs in the split's terms
    for variant in ("params", "split") if field == "joint" else ("split",):
        solver = _synthesize([model], query=query, policies=VARIANTS[variant])
        _exercise(solver, marker)
        if field == "joint":            # the model's own name: the IRI's last segment
            assert own_names([iri])[iri] in solver.joints
            assert str(c_text.comment(iri)) in _c_files(solver)[f"{solver.name}.h"]


def test_nul_never_reaches_clingo(tiny, tmp_path, monkeypatch):
    """A NUL in an IRI is refused while loading: the rules (clingo's parser) never see it."""
    from kinlog.datalog import engine
    model, query = _jsonld(tiny, tmp_path / "m", {"joint": "a\x00b"})
    called = []
    monkeypatch.setattr(engine, "run", lambda *a, **k: called.append(a) or pytest.fail("clingo was reached"))
    with pytest.raises(ModelError) as e:
        _synthesize([model], query=query, cache=False)
    assert "U+0000 (NUL)" in str(e.value) and "rob:joint/j1a\\x00b" in str(e.value) and not called


# -- JSON-LD IRIs, percent-encoded: the names the model means, with every character -------------------------
@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("name", PAYLOADS)
def test_percent_encoded_names(tiny, tmp_path, marker, name, variant):
    """Joint, link, frame and query IRIs percent-encoding the payload (valid IRIs, whose names decode to
    it), and the robot name: synthesized, the names kept as the model's own, escaped in C."""
    text = payload(name, marker)
    enc = quote(text, safe="")
    model, query = _jsonld(tiny, tmp_path / "m", {f: enc for f in ("joint", "link", "frame", "query")})
    solver = _named([model], query, text, policies=VARIANTS[variant])
    assert solver.joints == ["j1" + text, "j2"]
    _shows_escaped(solver, "j1" + text)
    _exercise(solver, marker)


@pytest.mark.parametrize("query", ["aba", "fpk", "jacobian"])
def test_percent_encoded_default(tiny, tmp_path, marker, query):
    """The combined payload through the plain default solvers (no policy), FPK, and a Jacobian of the
    frame whose IRI carries it (frames= by IRI; its output is named from the IRI, an identifier)."""
    text = payload("all", marker)
    enc = quote(text, safe="")
    model, _ = _jsonld(tiny, tmp_path / "m", {f: enc for f in ("joint", "link", "frame")})
    frames = [f"https://w3id.org/kinlog/robots/tiny/link/l2{enc}/root"] if query == "jacobian" else None
    solver = _named([model], query, text, frames=frames)
    assert solver.joints == ["j1" + text, "j2"]
    _exercise(solver, marker)


# -- URDF and MJCF names ------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", PAYLOADS)
def test_urdf_names(tmp_path, marker, name):
    """Robot, link and joint names of a URDF: the importer percent-encodes them into IRIs, the split
    header (which lists the model's own joint names) escapes them. A name XML cannot hold (NUL) is the
    XML reader's error, with the file."""
    text = payload(name, marker)
    urdf = tmp_path / "robot.urdf"
    urdf.write_text(URDF.format(robot=quoteattr("r" + text), l2=quoteattr("l2" + text), j1=quoteattr("j1" + text)))
    if "\x00" in text:
        with pytest.raises(ModelError) as e:
            _synthesize(urdf, query="aba")
        assert "cannot read URDF" in _refused(e, urdf)
        return
    solver = _synthesize(urdf, query="aba", policies=VARIANTS["split"])
    assert solver.joints == ["j1" + text, "j2"]
    _shows_escaped(solver, "j1" + text)
    _exercise(solver, marker)


def test_urdf_control_characters_refused(tmp_path):
    """A control character XML lets through (DEL, C1) in a name is refused with the file and element."""
    urdf = tmp_path / "robot.urdf"
    urdf.write_text(URDF.format(robot='"r"', l2='"l2"', j1='"j1&#127;x"'))
    with pytest.raises(ModelError) as e:
        _synthesize(urdf, query="fpk")
    msg = _refused(e, urdf)
    assert '<joint name="j1\\x7fx">' in msg and "U+007F" in msg


@pytest.mark.parametrize("name", PAYLOADS)
def test_mjcf_names(tmp_path, marker, name):
    """MJCF model, body and joint names: MuJoCo's names, percent-encoded into IRIs, escaped in C."""
    pytest.importorskip("mujoco")
    text = payload(name, marker).replace("\x00", "")     # MuJoCo's names are C strings
    xml = tmp_path / "robot.xml"
    xml.write_text(MJCF.format(model=quoteattr("m" + text), b1=quoteattr("b1" + text), j1=quoteattr("j1" + text)))
    solver = _synthesize(xml, query="aba", policies=VARIANTS["split"])
    assert solver.joints == ["j1" + text, "j2"]
    _shows_escaped(solver, "j1" + text)
    _exercise(solver, marker)


def test_mjcf_non_finite_attribute(tmp_path):
    """NaN or Inf in an MJCF attribute: a ModelError naming the file and the body, not a Python error."""
    pytest.importorskip("mujoco")
    xml = tmp_path / "robot.xml"
    xml.write_text(MJCF.format(model='"m"', b1='"b1"', j1='"j1"').replace('pos="0 0 0.3"', 'pos="0 inf 0.3"'))
    with pytest.raises(ModelError) as e:
        _synthesize(xml, query="rnea")
    msg = _refused(e, xml)
    assert "body 'b2'" in msg and "not finite" in msg


# -- what the caller names: policies, outputs, frames, the robot ------------------------------------------------
@pytest.mark.parametrize("name", PAYLOADS)
def test_caller_names(tiny, marker, name):
    """Policy names and values, output names and frame names carrying a payload are refused before any
    synthesis (QueryError), never printed."""
    text = payload(name, marker)
    model = tiny / "tiny.jsonld"
    for kw in ({"policies": {"articulated_inertia": text}}, {"policies": {text: "cached"}}):
        with pytest.raises(QueryError, match="policy"):
            _synthesize(model, query="aba", **kw)
    with pytest.raises(QueryError, match="unknown output"):
        _synthesize(model, query="rnea_derivatives", outputs=[text])
    with pytest.raises(QueryError, match="frame"):
        _synthesize(model, query="jacobian", frames=[text])


@pytest.mark.parametrize("name", ["constructor_tight", "all"])
def test_output_iris(tiny, marker, name):
    """An output named by an IRI carrying the payload: not an IRI, or not an entity of the robot."""
    text = payload(name, marker)
    with pytest.raises(KinlogError) as e:
        _synthesize(tiny / "tiny.jsonld", query="fpk",
                    outputs=[("pose", "https://w3id.org/kinlog/robots/tiny/" + text)])
    assert not isinstance(e.value, BuildError) and "\n" not in str(e.value)


def test_cli_robot_name(tiny, tmp_path, marker):
    """kinlog synth --robot PAYLOAD: the solver's name is derived (an identifier), the demo runs."""
    text = payload("constructor_tight", marker)[:96]       # (a longer name is refused: test_percent_encoded_names)
    py = str(ROOT / ".venv" / "bin" / "python") if (ROOT / ".venv" / "bin" / "python").exists() else sys.executable
    out = tmp_path / "out"
    r = subprocess.run([py, "-m", "kinlog", "--quiet", "synth", str(tiny / "tiny.jsonld"), "--query", "rnea",
                        "--robot", text, "--policy", "articulated_inertia=cached", "--out", str(out)],
                       capture_output=True, text=True, timeout=600, env=dict(os.environ))
    assert r.returncode == 0, r.stderr
    (demo,) = out.glob("*_demo")
    assert re.fullmatch(r"[a-z0-9_]+_rnea_demo", demo.name)
    assert subprocess.run([str(demo)], capture_output=True, timeout=120).returncode == 0
    assert not marker.exists()


# -- names the solver may not take ------------------------------------------------------------------------
@pytest.mark.parametrize("robot, query, why", [("pthread", "create", "POSIX threads"), ("strerror", "r", "C library"),
                                               ("dyn2b", "fpk", "dyn2b"), ("tiny", "t", "_t"),
                                               ("malloc", "trim", "C library")])
def test_reserved_function_names(tiny, tmp_path, robot, query, why):
    """A solver name that would define a C library, POSIX, dyn2b or reserved symbol is refused with the
    way out (--robot / --name / robot=), before any C is written."""
    q = tmp_path / f"{query}.jsonld"
    q.write_text((tiny / "queries" / "tiny-fpk.jsonld").read_text())
    with pytest.raises(KinlogError) as e:
        _synthesize(tiny / "tiny.jsonld", query=q, robot=robot)
    msg = str(e.value)
    assert not isinstance(e.value, BuildError) and f"{robot}_{query}" in msg and why in msg and "--robot" in msg


# -- constants that overflow ---------------------------------------------------------------------------------
@pytest.mark.parametrize("edit, element", [
    # two fixed offsets of 1e308 fold into one static pose of 2e308
    (lambda u: u.replace('<link name="base"/>', '<link name="base"/><link name="m"/>')
     .replace('<parent link="base"/><child link="l1"/><origin xyz="0 0 0.1"/>',
              '<parent link="m"/><child link="l1"/><origin xyz="1e308 0 0.1"/>')
     .replace("</robot>", '<joint name="f" type="fixed"><parent link="base"/><child link="m"/>'
                          '<origin xyz="1e308 0 0"/></joint></robot>'), "joint/j1/pose"),
    # a mass far from the frame: m c^2 beyond a double in the segment's inertia
    (lambda u: u.replace('<origin xyz="0.01 0 0.1"/><mass value="1.5"/>',
                         '<origin xyz="1e200 0 0.1"/><mass value="1e10"/>'),
     "link/l1/inertia-coord"),
    # principal moments beyond a double
    (lambda u: u.replace('ixx="0.01" iyy="0.02" izz="0.015" ixy="0.001"',
                         'ixx="1.7e308" iyy="1.7e308" izz="0.01" ixy="1.7e308"'),
     "link/l1/inertia-coord"),
])
def test_overflowing_constants(tmp_path, edit, element):
    """Finite model numbers whose folded constants overflow are a ModelError naming the element, before
    any C (gcc has no literal for inf)."""
    urdf = tmp_path / "robot.urdf"
    urdf.write_text(edit(URDF.format(robot='"r"', l2='"l2"', j1='"j1"')))
    with pytest.raises(ModelError) as e:
        _synthesize(urdf, query="rnea")
    msg = str(e.value)
    from kinlog.messages import element as said       # the element as the URDF names it; its IRI on node_id
    assert not isinstance(e.value, BuildError) and element in e.value.node_id and ("overflow" in msg), msg
    assert msg.startswith(f"{urdf}: {said(e.value.node_id)}: ") and "https://" not in msg, msg


# -- the escapers and the environment themselves -------------------------------------------------------------
TEXTS = list(PAYLOADS.values()) + ["", "plain_name", "é ü 中 😀", "\ud800", "*", "/", "*/*/", "/**/", "???", "\\",
                                   "x\\", "%d %s %n", "\x7f\x80\x9f", "\t\v\f", "?" * 7 + "/"]


def _compile_and_run(tmp_path, source):
    c = tmp_path / "t.c"
    c.write_text(source)
    exe = tmp_path / "t"
    cc = os.environ.get("CC", "gcc")
    subprocess.run([cc, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-Wtrigraphs", str(c), "-o", str(exe)],
                   check=True, capture_output=True, text=True)
    return subprocess.run([str(exe)], capture_output=True, check=True).stdout


def test_escapers_against_the_compiler(tmp_path):
    """The C compiler is the oracle: each text as a comment is only a comment (the code around it runs,
    -Werror -Wtrigraphs say nothing), as a string literal it is the text's UTF-8 bytes exactly, as a printf
    format it prints itself; comment() is idempotent and keeps printable ASCII without */, /*, ?? as is."""
    texts = [t.replace(MARK, "/tmp/never") for t in TEXTS]
    lines = ["#include <stdio.h>", "int main(void)", "{"]
    for i, t in enumerate(texts):
        lines += [f"    /* {c_text.comment(t)} */ fputs(\"[{i}]\", stdout); /* {c_text.comment(t)}",
                  f" * {c_text.comment(t)} */",
                  f"    fwrite(\"{c_text.string(t)}\", 1, sizeof \"{c_text.string(t)}\" - 1, stdout); putchar('|');",
                  # a format ends at a NUL (printf=True refuses one), and an empty one is -Wformat-zero-length
                  f"    printf(\"{c_text.string(t, printf=True)}\");" if t and "\x00" not in t else "",
                  "    putchar('\\n');"]
    lines += ["    return 0;", "}", ""]
    out = _compile_and_run(tmp_path, "\n".join(lines)).split(b"\n")
    with pytest.raises(ValueError):
        c_text.string("a\x00", printf=True)
    for i, t in enumerate(texts):
        raw = t.encode("utf-8", "surrogatepass")
        # the output holds "[i]", the bytes, "|", the bytes again (printf)
        expected = f"[{i}]".encode() + raw + b"|" + (raw if t and "\x00" not in t else b"")
        assert expected in b"\n".join(out), (t, expected)
        e = c_text.comment(t)
        assert c_text.comment(e) == e and "*/" not in e and "/*" not in e and "??" not in e
        assert re.fullmatch(r"[\x20-\x7e]*", e) and not e.endswith("\\")
        if re.fullmatch(r"[\x20-\x7e]*", t) and not re.search(r"\*/|/\*|\?\?|\\$", t):
            assert e == t


def test_identifiers_refused():
    for bad in ["", "1a", "a-b", "int", "a b", "a\x00", "é"]:
        with pytest.raises(ValueError):
            c_text.identifier(bad)
    assert c_text.identifier("gen3_fpk") == "gen3_fpk"
    for bad in ['x"', "a /* b", "a */", "a // b", "#define", "a\\", "a??=", "'c'"]:
        with pytest.raises(ValueError):
            c_text.code(bad)


def test_templates_print_only_escaped_text():
    """The template environment: a plain str is refused whatever the template; comment text printed as
    code, or string text in a comment, is refused when the file is sealed; CText passes."""
    from kinlog.codegen.emit import _ENV
    t = _ENV.from_string("/* {{ a }} */ int {{ b }};\n")
    assert t.render(a=c_text.comment("x */ y"), b=c_text.identifier("n")) == "/* x *\\/ y */ int n;\n"
    for a, b in [("plain", c_text.identifier("n")), (c_text.comment("c"), "n"), (c_text.comment("c"), 1.5),
                 (c_text.comment("c"), c_text.comment("as code")), (c_text.string("s"), c_text.identifier("n"))]:
        with pytest.raises(c_text.UnescapedText):
            t.render(a=a, b=b)
    # Jinja2's own string building gives plain str: refused
    for source in ["{{ a ~ 'x' }}", "{{ [a] | join(',') }}", "{{ a | replace('x', 'y') }}", "{{ '%s' % a }}",
                   "{{ a[1:] }}", "{{ a.upper() }}"]:
        with pytest.raises(c_text.UnescapedText):
            _ENV.from_string("/* " + source + " */").render(a=c_text.comment("text"))
    assert _ENV.from_string("{{ a | upper }}_H").render(a=c_text.identifier("gen3_fpk")) == "GEN3_FPK_H"
