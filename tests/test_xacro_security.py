"""A xacro file is data, never code: its expressions are evaluated by a fixed grammar
(translator/xacro_eval.py) instead of Python's eval, it reads files only under its own directory and the
package map (real paths: no `..`, no symlink out), and the environment only when asked (--xacro-env,
xacro_env=True). Each escape is refused with an XacroRefused naming the file, the line and the construct
as written; the payloads would create a marker file if they ran (and do, under the xacro package's own
evaluator). Real descriptions still expand to exactly the xacro package's output."""
import os
import shutil
import warnings
from pathlib import Path
from xml.sax.saxutils import escape

import pinocchio as pin
import pytest
import xacro
from xacro import substitution_args as sa

import kinlog
from kinlog.base.errors import ModelError
from kinlog.cli import main
from kinlog.targets import example_robot_data
from kinlog.translator.xacro import XacroRefused, expand, package_map
from kinlog.translator.xacro_eval import MAX_SIZE
from pin_oracle import max_rel_errors

ARM = Path(__file__).parent / "data" / "xacro" / "kl_arm_description"
ARM_MAIN = ARM / "urdf" / "kl_arm.urdf.xacro"
HEAD = '<?xml version="1.0"?>\n<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n  <link name="base"/>\n'
LINE = 4                                    # the line of the first element after HEAD


def robot(body):
    return HEAD + body + "\n</robot>\n"


def stock(path, package_path=None, args=None):
    """The xacro package's own expansion (unrestricted: the oracle), $(find) and package:// through the
    same package map."""
    packages = package_map(package_path)
    orig_find, orig_abs = sa._eval_find, xacro.abs_filename_spec

    def abs_spec(spec):
        if spec.startswith("package://"):
            pkg, _, rest = spec[len("package://"):].partition("/")
            return os.path.join(packages[pkg], rest)
        return orig_abs(spec)
    sa._eval_find, xacro.abs_filename_spec = packages.__getitem__, abs_spec
    try:
        return xacro.process_file(str(path), mappings=dict(args or {})).toprettyxml(indent="  ")
    finally:
        sa._eval_find, xacro.abs_filename_spec = orig_find, orig_abs
        xacro.all_includes = []


# Python that reaches subprocess.Popen through xacro's python namespace; it runs under the xacro package.
POPEN = ("[c for c in python.vars(python.type)['__subclasses__'](python.type.mro(python.int)[-1]) "
         "if 'subprocess.Popen' in python.str(c)][0](['touch', '{m}']).wait()")

# expression -> what the refusal says (each would touch {m} or read what it must not)
ESCAPES = {
    "python namespace": (POPEN, "'python'"),
    "python alone": ("python", "'python'"),
    "dunder attribute": ("().__class__.__base__.__subclasses__()", "'__class__'"),
    "dunder name": ("__import__('os').system('touch {m}')", "'__import__'"),
    "dunder in a comprehension": ("[c for c in ().__class__.__mro__]", "'__class__'"),
    "open": ("open('{m}', 'w')", "'open' (a Python built-in)"),
    "getattr": ("getattr(1, 'real')", "'getattr' (a Python built-in)"),
    "eval": ("eval('1')", "'eval' (a Python built-in)"),
    "lambda": ("(lambda: 0)()", "a lambda"),
    "lambda in map": ("list(map(lambda x: x, [1]))", "a lambda"),
    "generator frame": ("(x for x in [1]).gi_frame.f_globals", "'gi_frame'"),
    "function attribute": ("load_yaml.func_globals", "'func_globals' of a method"),
    "type attribute": ("float.fromhex('0x1p0')", "'fromhex' of a type"),
    "math internals": ("math.__dict__", "'__dict__'"),
    "xacro's own functions": ("xacro.abs_filename('x')", "xacro.abs_filename is not available"),
    "a dict's mutators": ("dotify(dict(a=1)).pop('a')", "the dict method 'pop'"),
    "assignment expression": ("(x := 1)", "assignment expression"),
    "star unpacking": ("max(*[1, 2])", "* unpacking"),
    "huge string": ("'a' * 10**7", "repetition"),
    "huge power": ("9**9**9", "power"),
    "huge range": ("list(range(10**8))", "range"),
    "nested repetition": ("[[0] * 1000] * 2000", "repetition"),
    "format width": ("'%99999999d' % 1", "width"),
}


@pytest.fixture
def marker(tmp_path):
    m = tmp_path / "marker"
    yield m
    assert not m.exists(), "a payload ran"


def refused(path, **kw):
    with pytest.raises(XacroRefused) as e:
        expand(path, **kw)
    return e.value


@pytest.mark.parametrize("what", sorted(ESCAPES))
def test_expression_escapes_refused_with_file_and_line(tmp_path, marker, what):
    expr, reason = ESCAPES[what]
    expr = expr.format(m=marker)
    f = tmp_path / "evil.urdf.xacro"
    f.write_text(robot(f'  <link name="l_${{{expr}}}"/>'))
    e = refused(f)
    assert (e.file, e.line, e.construct) == (str(f), LINE, f"${{{expr}}}")
    assert reason in e.reason, e.reason
    assert str(e).startswith(f"{f}: line {LINE}: ${{")


def test_the_payload_runs_under_the_xacro_package(tmp_path, marker):
    """The marker payload is real: the xacro package's eval runs it (then kinlog refuses it, above)."""
    import subprocess  # noqa: F401 - the payload finds Popen among object's subclasses
    f = tmp_path / "evil.urdf.xacro"
    f.write_text(robot(f'  <link name="${{{POPEN.format(m=marker)}}}"/>'))
    stock(f)
    assert marker.exists()
    marker.unlink()
    refused(f)


def test_yaml_unit_tags_are_expressions_too(tmp_path, marker):
    """load_yaml's !degrees / !radians values are evaluated: refused in the YAML file, at its line."""
    (tmp_path / "evil.yaml").write_text(f'mass: 1.0\nangle: !radians "{POPEN.format(m=marker)}"\n')
    f = tmp_path / "evil.urdf.xacro"
    f.write_text(robot("  <xacro:property name=\"p\" value=\"${xacro.load_yaml('evil.yaml')}\"/>\n"
                       '  <link name="l_${p.mass}"/>'))
    e = refused(f)
    assert (e.file, e.line) == (str(tmp_path / "evil.yaml"), 2) and "'python'" in e.reason


def test_format_fields_cannot_reach_attributes(tmp_path):
    f = tmp_path / "fmt.urdf.xacro"
    f.write_text(robot('  <xacro:property name="fmt" value="{0.__class__.__init__.__globals__}"/>\n'
                       '  <link name="${fmt.format(1)}"/>'))
    e = refused(f)
    assert e.line == LINE + 1 and "attribute" in e.reason
    f.write_text(robot('  <xacro:property name="fmt" value="{0:99999999}"/>\n  <link name="${fmt.format(1)}"/>'))
    assert "width" in refused(f).reason


def test_eval_substitution_refused(tmp_path):
    """$(eval EXPR) (xacro's lexer ends it at the first ')', so it holds no call)."""
    f = tmp_path / "eval.urdf.xacro"
    for expr, reason in (("__import__", "'__import__'"), ("[].__class__", "'__class__'"), ("open", "'open'")):
        f.write_text(robot(f'  <link name="l_$(eval {expr})"/>'))
        e = refused(f)
        assert (e.line, e.construct) == (LINE, f"$(eval {expr})") and reason in e.reason
    f.write_text(robot('  <xacro:arg name="n" default="3"/>\n  <link name="l_$(eval 2 * n + 1)_$(eval n > 2)"/>'))
    text = expand(f)
    assert 'name="l_7_True"' in text and text == stock(f)


def test_refusal_inside_an_included_macro_names_that_file(tmp_path, marker):
    pkg = tmp_path / "pkg"
    (pkg / "urdf").mkdir(parents=True)
    (pkg / "urdf" / "macros.xacro").write_text(
        '<?xml version="1.0"?>\n<robot xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
        '  <xacro:macro name="part" params="n">\n'
        f'    <link name="${{n}}_${{{POPEN.format(m=marker)}}}"/>\n'
        '  </xacro:macro>\n</robot>\n')
    f = tmp_path / "main.urdf.xacro"
    f.write_text(robot('  <xacro:include filename="$(find pkg)/urdf/macros.xacro"/>\n  <xacro:part n="a"/>'))
    e = refused(f, package_path={"pkg": str(pkg)})
    assert (e.file, e.line) == (str(pkg / "urdf" / "macros.xacro"), 4)


def test_refusal_in_a_lazy_property_names_its_definition(tmp_path, marker):
    f = tmp_path / "lazy.urdf.xacro"
    f.write_text(robot(f'  <xacro:property name="p" value="${{{POPEN.format(m=marker)}}}"/>\n\n'
                       '  <link name="l_${p}"/>'))
    assert refused(f).line == LINE


def test_cli_refuses_exit_2_no_output(tmp_path, marker, capsys):
    f = tmp_path / "evil.urdf.xacro"
    f.write_text(robot(f'  <link name="${{{POPEN.format(m=marker)}}}"/>'))
    out = tmp_path / "out"
    assert main(["--quiet", "synth", str(f), "--query", "fpk", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"kinlog: error: {f}: line {LINE}: ${{[c for c") and "Traceback" not in err
    assert not out.exists()
    with pytest.raises(ModelError):
        kinlog.synthesize(f, query="fpk")


# -- files: the xacro file's own directory and the package map, on real paths

@pytest.fixture
def tree(tmp_path):
    """tmp/robot/main.urdf.xacro (the file), tmp/pkg (a package in the map), tmp/outside.xacro and
    tmp/secret.yaml (readable by the user, outside both)."""
    (tmp_path / "robot" / "inc").mkdir(parents=True)
    (tmp_path / "pkg" / "urdf").mkdir(parents=True)
    part = '<?xml version="1.0"?>\n<robot xmlns:xacro="http://www.ros.org/wiki/xacro"><link name="{}"/></robot>\n'
    (tmp_path / "outside.xacro").write_text(part.format("leaked"))
    (tmp_path / "secret.yaml").write_text("token: s3cr3t\n")
    (tmp_path / "robot" / "inc" / "ok.xacro").write_text(part.format("inside"))
    (tmp_path / "robot" / "inc" / "ok.yaml").write_text("mass: 2.5\n")
    (tmp_path / "pkg" / "urdf" / "part.xacro").write_text(part.format("from_pkg"))
    (tmp_path / "robot" / "inc" / "link.xacro").symlink_to(tmp_path / "outside.xacro")
    (tmp_path / "robot" / "inc" / "link.yaml").symlink_to(tmp_path / "secret.yaml")
    (tmp_path / "robot" / "up").symlink_to(tmp_path)
    return tmp_path


INCLUDES_REFUSED = ["/etc/passwd", "{t}/outside.xacro", "../outside.xacro", "inc/../../outside.xacro",
                    "inc/link.xacro", "up/outside.xacro", "package://pkg/../outside.xacro",
                    "$(find pkg)/../outside.xacro", "../*.xacro"]


@pytest.mark.parametrize("spec", INCLUDES_REFUSED)
def test_includes_outside_the_roots_refused(tree, spec):
    spec = spec.format(t=tree)
    f = tree / "robot" / "main.urdf.xacro"
    f.write_text(robot(f'  <xacro:include filename="{spec}"/>'))
    e = refused(f, package_path={"pkg": str(tree / "pkg")})
    assert (e.file, e.line, e.construct) == (str(f), LINE, f'<xacro:include filename="{spec}">')
    assert "outside the directories a xacro file may read" in e.reason and "--package-path" in e.reason


def test_includes_inside_the_roots_read(tree):
    f = tree / "robot" / "main.urdf.xacro"
    f.write_text(robot('  <xacro:include filename="inc/ok.xacro"/>\n'
                       '  <xacro:include filename="package://pkg/urdf/part.xacro"/>\n'
                       '  <xacro:include filename="$(find pkg)/urdf/../urdf/part.xacro"/>'))
    text = expand(f, {"pkg": str(tree / "pkg")})
    assert 'name="inside"' in text and 'name="from_pkg"' in text
    assert text == stock(f, {"pkg": str(tree / "pkg")})


LOADS_REFUSED = ["/etc/hostname", "{t}/secret.yaml", "../secret.yaml", "inc/link.yaml", "up/secret.yaml",
                 "package://pkg/../secret.yaml", "$(find pkg)/../secret.yaml"]


@pytest.mark.parametrize("spec", LOADS_REFUSED)
def test_load_yaml_outside_the_roots_refused(tree, spec):
    spec = spec.format(t=tree)
    f = tree / "robot" / "main.urdf.xacro"
    f.write_text(robot(f"  <link name=\"l_${{xacro.load_yaml('{spec}')}}\"/>"))
    e = refused(f, package_path={"pkg": str(tree / "pkg")})
    assert (e.file, e.line) == (str(f), LINE) and "outside the directories" in e.reason


def test_load_yaml_reads_yaml_only(tree):
    f = tree / "robot" / "main.urdf.xacro"
    f.write_text(robot("  <link name=\"l_${load_yaml('inc/ok.xacro')}\"/>"))
    assert ".yaml and .yml files only" in refused(f).reason
    f.write_text(robot("  <link name=\"l_${xacro.load_yaml('inc/ok.yaml').mass}\"/>"))
    assert 'name="l_2.5"' in expand(f)


def test_special_files_refused(tree):
    os.mkfifo(tree / "robot" / "inc" / "fifo.yaml")         # would block a reader forever
    f = tree / "robot" / "main.urdf.xacro"
    f.write_text(robot("  <link name=\"l_${xacro.load_yaml('inc/fifo.yaml')}\"/>"))
    assert "not a regular file" in refused(f).reason


# -- the environment: only when asked

ENV_USES = {
    "env": ("$(env KL_XACRO_SECRET)", "s3cr3t-value"),
    "optenv": ("$(optenv KL_XACRO_SECRET fallback)", "s3cr3t-value"),
    "optenv unset": ("$(optenv KL_XACRO_UNSET fall back)", "fall back"),
    "env in an expression": ("${'$(env KL_XACRO_SECRET)'.upper()}", "S3CR3T-VALUE"),
    "cwd": ("$(cwd)", None),
}


@pytest.mark.parametrize("what", sorted(ENV_USES))
def test_environment_only_when_asked(tmp_path, monkeypatch, what):
    use, value = ENV_USES[what]
    monkeypatch.setenv("KL_XACRO_SECRET", "s3cr3t-value")
    monkeypatch.delenv("KL_XACRO_UNSET", raising=False)
    f = tmp_path / "env.urdf.xacro"
    f.write_text(robot(f'  <link name="l_{use}"/>'))
    e = refused(f)
    assert (e.file, e.line) == (str(f), LINE) and "--xacro-env" in e.reason and "xacro_env=True" in e.reason
    assert e.construct in use
    text = expand(f, env=True)
    assert f'name="l_{value or os.getcwd()}"' in text
    assert text == stock(f)


def test_environment_flag_through_the_api_and_the_cli(tmp_path, monkeypatch, capsys):
    """--xacro-env / xacro_env=True; the cache keys the expansion, so a changed variable is a new model."""
    f = tmp_path / "arm_env.urdf.xacro"
    f.write_text(robot('  <link name="tip"/>\n  <joint name="j_$(env KL_XACRO_JOINT)" type="revolute">'
                       '<parent link="base"/><child link="tip"/><axis xyz="0 0 1"/>'
                       '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'))
    monkeypatch.setenv("KL_XACRO_JOINT", "alpha")
    with pytest.raises(XacroRefused):
        kinlog.synthesize(f, query="fpk")
    assert kinlog.synthesize(f, query="fpk", xacro_env=True).joints == ["j_alpha"]
    monkeypatch.setenv("KL_XACRO_JOINT", "beta")
    assert kinlog.synthesize(f, query="fpk", xacro_env=True).joints == ["j_beta"]
    out = tmp_path / "out"
    assert main(["--quiet", "synth", str(f), "--query", "fpk", "--no-compile", "--out", str(out)]) == 2
    assert "--xacro-env" in capsys.readouterr().err and not out.exists()
    assert main(["--quiet", "synth", str(f), "--query", "fpk", "--no-compile", "--xacro-env", "--out", str(out)]) == 0
    assert "j_beta" in (out / "arm_env_fpk.h").read_text()      # the header names the solver's joints


def test_included_files_are_part_of_the_cache_key(tmp_path):
    inc = tmp_path / "inc.xacro"
    main_file = tmp_path / "two.urdf.xacro"
    main_file.write_text(robot('  <xacro:include filename="inc.xacro"/>\n  <link name="tip"/>\n'
                               '  <joint name="j_${suffix}" type="revolute"><parent link="base"/><child link="tip"/>'
                               '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'))
    for suffix in ("one", "two"):
        inc.write_text('<robot xmlns:xacro="http://www.ros.org/wiki/xacro">'
                       f'<xacro:property name="suffix" value="{suffix}"/></robot>')
        assert kinlog.synthesize(main_file, query="fpk").joints == [f"j_{suffix}"]


# -- real descriptions expand exactly as the xacro package expands them

ARM_ARGS = [{}, {"variant": "long"}, {"variant": "compact", "wrist": "false"}, {"tool": "none", "prefix": "left_"}]


@pytest.mark.parametrize("args", ARM_ARGS, ids=lambda a: ",".join(f"{k}={v}" for k, v in a.items()) or "default")
def test_realistic_description_expands_as_xacro_does(args):
    pkgs = {"kl_arm_description": str(ARM)}
    text = expand(ARM_MAIN, pkgs, args)
    assert text == stock(ARM_MAIN, pkgs, args)
    model = pin.buildModelFromXML(text)
    joints = 3 + (args.get("wrist") != "false") + (args.get("tool") != "none")
    assert model.nv == joints


def test_realistic_description_matches_pinocchio(tmp_path):
    pkgs = {"kl_arm_description": str(ARM)}
    urdf = tmp_path / "kl_arm.urdf"
    urdf.write_text(expand(ARM_MAIN, pkgs))
    model = pin.buildModelFromUrdf(str(urdf))
    assert [model.names[i] for i in range(1, model.njoints)] == [
        "shoulder_joint", "upper_arm_joint", "forearm_joint", "wrist_joint", "tool_joint"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        err = max_rel_errors(ARM_MAIN, states=5, model=model, package_path=pkgs)
    assert err["rnea"] < 1e-9 and err["aba"] < 1e-9, err


def test_example_robot_data_xacro(tmp_path):
    """example-robot-data's hector quadrotor: its include names urdf/ where the file ships in robots/, so
    a package of that layout is made for it; the expansion is the xacro package's and the shipped URDF's."""
    robots = example_robot_data() / "hector_description" / "robots"
    pkg = tmp_path / "example-robot-data"
    (pkg / "robots" / "hector_description" / "urdf").mkdir(parents=True)
    shutil.copy(robots / "quadrotor_base.urdf.xacro", pkg / "robots" / "hector_description" / "urdf")
    pkgs = {"example-robot-data": str(pkg)}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")          # xacro's own: the file redefines pi
        for f in (robots / "quadrotor_base.xacro", robots / "quadrotor_base.urdf.xacro"):
            assert expand(f, pkgs) == stock(f, pkgs)
        ours = pin.buildModelFromXML(expand(robots / "quadrotor_base.xacro", pkgs))
    shipped = pin.buildModelFromUrdf(str(robots / "quadrotor_base.urdf"))
    assert ours.nbodies == shipped.nbodies and ours.nv == shipped.nv == 0
    for a, b in zip(ours.inertias, shipped.inertias):
        assert abs(a.mass - b.mass) < 1e-12 and (abs(a.inertia - b.inertia) < 1e-12).all()


def test_grammar_matches_python(tmp_path):
    """Each construct of the grammar gives the xacro package's value."""
    exprs = ["1 + 2 * 3 - 4 / 5 // 1 % 3 ** 2", "-pi / 2 + max(1, 2) + min([4, 5])", "7 // 2, 7 % -3",
             "sin(radians(30)) + cos(pi) + math.sqrt(2) + atan2(1, 2) + math.hypot(3, 4)",
             "1 < 2 <= 2 != 3", "'a' in 'abc' and 3 not in [1, 2]", "None is None", "not 0 or 5",
             "'x' if 1 > 2 else 'y'", "'ab' + 'cd' * 2", "'%s_%03d' % ('j', 7)", "[1, 2, 3][1:]", "'abc'[::-1]",
             "dict(a=1, b=[2, 3])['b'][-1]", "len('abc') + int('4') + float('1.5') + round(2.567, 2)",
             "sorted([3, 1, 2]) + list(range(3))", "[float(v) for v in '0.1 0.2'.split() if v]",
             "' '.join(map(str, [1, 2.5]))", "str(True) + str(1e-07)", "'A_B'.lower().replace('_', '-')",
             "1 & 3 | 4 ^ 1", "~5 << 2 >> 1", "xacro.tokenize('a b,c')", "math.floor(2.5) + math.ceil(2.5)",
             "[k for k, v in dict(a=1, b=2).items() if v > 1]", "dict(a=1).get('b', 4)", "bool('') or 0.5"]
    f = tmp_path / "grammar.urdf.xacro"
    f.write_text(robot("\n".join(f'  <x{i} v="${{{escape(e)}}}"/>' for i, e in enumerate(exprs))))
    assert expand(f) == stock(f)


def test_builtins_beyond_xacros_match_python(tmp_path):
    """Functions the xacro package has only under its python namespace are called directly here."""
    import math
    exprs = ["abs(-3.5)", "sum(x * x for x in range(4))", "tuple(zip([1, 2], 'ab'))", "list(enumerate('ab'))",
             "all([1, 1]) and any([0, 1])", "divmod(7, 2)", "set([1, 1, 2]) == set([2, 1])", "list(reversed('ab'))"]
    f = tmp_path / "extra.urdf.xacro"
    f.write_text(robot("\n".join(f'  <x{i} v="${{{e}}}"/>' for i, e in enumerate(exprs))))
    text = expand(f)
    for i, e in enumerate(exprs):
        assert f'<x{i} v="{eval(e, dict(vars(math)))}"/>' in text, e


def test_bounded_values_are_still_allowed(tmp_path):
    f = tmp_path / "big.urdf.xacro"
    f.write_text(robot(f"  <x v=\"${{len('a' * {MAX_SIZE - 1})}}\" w=\"${{2 ** 64}}\"\n"
                       "     u=\"${len(list(range(1000)))}\"/>"))
    assert expand(f) == stock(f)


def test_macro_calls_bounded(tmp_path, monkeypatch):
    """A macro that calls itself twice: 2^40 calls, refused at the limit (KINLOG_XACRO_MAX_MACRO_CALLS)."""
    f = tmp_path / "bomb.urdf.xacro"
    f.write_text(robot('  <xacro:macro name="b" params="n">\n    <xacro:if value="${n > 0}">\n'
                       '      <xacro:b n="${n - 1}"/><xacro:b n="${n - 1}"/>\n    </xacro:if>\n  </xacro:macro>\n'
                       '  <xacro:b n="40"/>'))
    monkeypatch.setenv("KINLOG_XACRO_MAX_MACRO_CALLS", "50")
    e = refused(f)
    assert (e.file, e.line, e.construct) == (str(f), LINE + 2, "<xacro:b>") and "more than 50 macro calls" in e.reason
    monkeypatch.setenv("KINLOG_XACRO_MAX_MACRO_CALLS", "many")
    with pytest.raises(ModelError, match="KINLOG_XACRO_MAX_MACRO_CALLS='many' is not an integer"):
        expand(f)


def test_xml_entities_read_nothing(tmp_path):
    """The XML parser (expat, as the xacro package uses it) loads no external entity and stops an
    entity expansion bomb."""
    secret = tmp_path / "secret.txt"
    secret.write_text("s3cr3t\n")
    f = tmp_path / "robot" / "ent.urdf.xacro"
    f.parent.mkdir()
    f.write_text(f'<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY x SYSTEM "file://{secret}">]>\n'
                 '<robot name="r"><link name="a"><visual>&x;</visual></link></robot>\n')
    assert "s3cr3t" not in expand(f)
    laughs = ['<!ENTITY a0 "xxxxxxxxxx">'] + [f'<!ENTITY a{i} "{f"&a{i - 1};" * 10}">' for i in range(1, 10)]
    f.write_text(f'<?xml version="1.0"?>\n<!DOCTYPE robot [{"".join(laughs)}]>\n'
                 '<robot name="r"><link name="&a9;"/></robot>\n')
    with pytest.raises(ModelError, match="amplification"):
        expand(f)
