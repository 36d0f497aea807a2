"""URDF import fidelity against Pinocchio's buildModelFromUrdf, random states, 1e-9 relative:
massless links keep their rotational inertia, the inertia policy (impossible: error; non-physical:
one warning each, or refused under strict mode), dangling <mimic>, 0-DoF robots, joint names with
dots and double underscores. Bad inputs exit 2 on the CLI and leave no output directory."""
import json
import warnings
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import kinlog
from kinlog.base.errors import KinlogWarning, ModelError
from kinlog.cli import main
from kinlog.targets import example_robot_data
from pin_oracle import max_rel_errors

TOL = 1e-9
RULES = Path(__file__).resolve().parent.parent / "rules"

LINK = """  <link name="{name}">
    <inertial><origin xyz="{c}" rpy="{rpy}"/><mass value="{m}"/>
      <inertia ixx="{ixx}" ixy="{ixy}" ixz="0.001" iyy="{iyy}" iyz="-0.002" izz="{izz}"/></inertial>
  </link>
"""


def robot(tmp_path, name="odd", links=(), extra="", mimic=""):
    """A small arm: base -> (revolute 'joint_0.0') l1 -> (prismatic 'a__b') l2 -> (continuous 'c.d__e') l3,
    plus a fixed child 'tool' of l3 and whatever `links`/`extra` add."""
    def link(n, m=1.5, ixx=0.05, iyy=0.06, izz=0.07, ixy=0.003, c="0.01 0.02 0.1", rpy="0.1 -0.2 0.3"):
        return LINK.format(name=n, m=m, ixx=ixx, iyy=iyy, izz=izz, ixy=ixy, c=c, rpy=rpy)
    body = link("base") + link("l1") + link("l2", m=0.7) + link("l3", m=0.4) + "".join(
        link(*a) if isinstance(a, tuple) else link(**a) for a in links)
    text = f"""<?xml version="1.0"?>
<robot name="{name}">
{body}
  <link name="tool"/>
  <joint name="joint_0.0" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0.4"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
  <joint name="a__b" type="prismatic"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.1 0 0.3" rpy="0.3 0 0"/><axis xyz="0.6 0.8 0"/><limit lower="-0.5" upper="0.5" effort="10" velocity="2"/></joint>
  <joint name="c.d__e" type="continuous"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0.2 0.1" rpy="0 0.5 0"/><axis xyz="1 0 0"/>{mimic}</joint>
  <joint name="tool_fix" type="fixed"><parent link="l3"/><child link="tool"/><origin xyz="0 0 0.15"/></joint>
{extra}
</robot>
"""
    p = tmp_path / f"{name}.urdf"
    p.write_text(text)
    return p


def _synth_warnings(path, **kw):
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        err = max_rel_errors(path, states=5, **kw)
    return err, [str(w.message) for w in seen if issubclass(w.category, KinlogWarning)]


def test_names_with_dots_and_double_underscores(tmp_path):
    p = robot(tmp_path)
    err, seen = _synth_warnings(p)
    assert err["rnea"] < TOL and err["aba"] < TOL, err
    assert seen == []
    s = kinlog.synthesize(p, query="rnea")
    assert sorted(s.joints) == sorted(["joint_0.0", "a__b", "c.d__e"])
    assert s.c_names["joint_0.0"] == "joint_0_0" and s.c_names["c.d__e"] == "c_d_e"
    header = (s.directory / f"{s.name}.h").read_text()
    assert "joint_0.0 (revolute; C identifier joint_0_0)" in header
    assert json.loads((s.directory / "interface.json").read_text())["c_names"]["a__b"] == "a_b"


def test_massless_link_keeps_rotational_inertia(tmp_path):
    """A mass-0 link with rotational inertia, on a fixed joint (merged into its parent) and on a moving
    joint: Pinocchio keeps the rotational inertia; kinlog must too (and warns about it)."""
    extra = """  <joint name="pad_fix" type="fixed"><parent link="l3"/><child link="pad"/><origin xyz="0.05 0 0" rpy="0 0 1"/></joint>
  <joint name="wheel" type="continuous"><parent link="l2"/><child link="rim"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/></joint>"""
    p = robot(tmp_path, "massless", links=[dict(n="pad", m=0, ixx=0.3, iyy=0.2, izz=0.25, ixy=0.0),
                                           dict(n="rim", m=0, ixx=0.1, iyy=0.2, izz=0.15, ixy=0.01)], extra=extra)
    model = pin.buildModelFromUrdf(str(p))
    err, seen = _synth_warnings(p, model=model)
    assert err["rnea"] < TOL and err["aba"] < TOL, err
    assert len(set(seen)) == 2 and all("without mass" in w and "principal moments" in w for w in seen), seen
    # the inertia matters: dropping it (what the importer did before) changes the torques
    no_pad = robot(tmp_path, "massless_dropped", links=[dict(n="rim", m=0, ixx=0.1, iyy=0.2, izz=0.15, ixy=0.01)],
                   extra=extra.replace('<child link="pad"/>', '<child link="pad"/>') + '\n  <link name="pad"/>')
    m2 = pin.buildModelFromUrdf(str(no_pad))
    q = np.array([0.3, 0.1, 0.7, -0.4])
    assert not np.allclose(pin.rnea(model, model.createData(), pin.neutral(model) * 0 + _cfg(model, q), q, q),
                           pin.rnea(m2, m2.createData(), _cfg(m2, q), q, q))


def _cfg(model, q):
    from pin_oracle import q_config
    return q_config(model, q)


def test_bolt_massless_links():
    bolt = example_robot_data() / "bolt_description" / "robots" / "bolt.urdf"
    if not bolt.exists():
        pytest.skip(f"{bolt} absent")
    err, seen = _synth_warnings(bolt)
    assert err["rnea"] < TOL and err["aba"] < TOL, err
    assert any("FL_FOOT" in w and "without mass" in w for w in seen)


NONPHYSICAL = [  # (ixx, iyy, izz, ixy) and the words of its warning
    ((0.1, 0.1, 0.5, 0.0), "triangle inequality"),
    ((0.1, -0.02, 0.1, 0.0), "not positive semi-definite"),
    ((0.0, 0.0, 0.0, 0.0), "point mass"),
    ((1e-6, 0.0, 1e-6, 0.0), "semi-definite (a zero principal moment)"),
]


@pytest.mark.parametrize("moments,words", NONPHYSICAL, ids=[w for _m, w in NONPHYSICAL])
def test_nonphysical_inertia_accepted_with_one_warning(tmp_path, moments, words):
    ixx, iyy, izz, ixy = moments
    lk = dict(n="bad", m=0.9, ixx=ixx, iyy=iyy, izz=izz, ixy=ixy, rpy="0 0 0")
    extra = """  <joint name="bad_j" type="revolute"><parent link="l3"/><child link="bad"/><origin xyz="0 0.1 0"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"""
    src = LINK.format(name="bad", m=0.9, ixx=ixx, iyy=iyy, izz=izz, ixy=ixy, c="0 0 0.05", rpy="0 0 0")
    if moments == (0.0, 0.0, 0.0, 0.0) or moments[1] == 0.0:   # all products zero too
        src = src.replace('ixz="0.001"', 'ixz="0"').replace('iyz="-0.002"', 'iyz="0"')
    p = robot(tmp_path, "np" + str([w for _m, w in NONPHYSICAL].index(words)), extra=extra)
    p.write_text(p.read_text().replace("</robot>", src + "</robot>"))
    del lk
    err, seen = _synth_warnings(p)
    assert err["rnea"] < TOL and err["aba"] < TOL, err
    ours = [w for w in seen if "link bad's <inertial>" in w]
    assert len(ours) == 1, seen          # one per inertia, once per model in a process (rnea, then aba)
    assert words in ours[0] and "principal moments" in ours[0] and ours[0].startswith(f"{p}: link bad's <inertial>: ")
    s = kinlog.synthesize(p, query="rnea")
    assert s.warnings and words in s.warnings[0]
    assert words in json.loads((s.directory / "interface.json").read_text())["warnings"][0]
    with pytest.raises(ModelError, match="strict inertia") as e:
        kinlog.synthesize(p, query="rnea", strict_inertia=True)
    assert "link bad's <inertial>" in str(e.value) and words in str(e.value)
    assert e.value.file == str(p) and e.value.node_id.endswith("link/bad/inertia-coord")
    out = tmp_path / "strict-out"
    assert main(["--quiet", "synth", str(p), "--query", "rnea", "--strict-inertia", "--out", str(out)]) == 2
    assert not out.exists() and not list(tmp_path.glob(".strict-out*"))
    ok = tmp_path / "ok-out"
    # the kernels form: what is asked is the main bundle's (its manifest's warnings); proofs/scalar is
    # test_specialize.py's
    assert main(["--quiet", "synth", str(p), "--query", "rnea", "--proofs", "--no-compile", "--out", str(ok),
                 "--policy", "specialize=kernels"]) == 0
    manifest = json.loads((ok / "proofs" / "manifest.json").read_text())
    assert any(words in w for w in manifest["warnings"])
    assert main(["--quiet", "check-proofs", str(ok / "proofs"), "--rules", str(RULES)]) == 0   # still verifies


def test_impossible_inertia_is_an_error(tmp_path, capsys):
    """A negative mass in JSON-LD (the URDF importer refuses it itself): error naming file, @id, problem."""
    p = robot(tmp_path, "neg")
    jd = tmp_path / "neg-model"
    assert main(["--quiet", "import-urdf", str(p), "--out", str(jd)]) == 0
    f = jd / "neg.jsonld"
    doc = json.loads(f.read_text())
    node = next(n for n in doc["@graph"] if n["@id"] == "rob:link/l2/inertia-coord")
    node["mass"] = -0.7
    f.write_text(json.dumps(doc))
    with pytest.raises(ModelError, match="impossible inertia: mass -0.7 kg is negative") as e:
        kinlog.synthesize(f, query="rnea")
    assert e.value.file == str(f) and e.value.node_id.endswith("link/l2/inertia-coord")
    out = tmp_path / "neg-out"
    capsys.readouterr()
    assert main(["--quiet", "synth", str(f), "--query", "rnea", "--out", str(out)]) == 2
    msg = capsys.readouterr().err
    assert str(f) in msg and "link/l2/inertia-coord" in msg and "negative" in msg
    assert not out.exists()
    # and in the URDF itself
    p.write_text(p.read_text().replace('<mass value="0.7"/>', '<mass value="-0.7"/>'))
    assert main(["--quiet", "synth", str(p), "--query", "rnea", "--out", str(out)]) == 2
    assert "negative" in capsys.readouterr().err and not out.exists()


def test_dangling_mimic_is_a_warning(tmp_path):
    p = robot(tmp_path, "mimicky", mimic='<mimic joint="no_such_joint" multiplier="2" offset="0.1"/>')
    err, seen = _synth_warnings(p)
    assert err["rnea"] < TOL and err["aba"] < TOL, err
    assert any("no_such_joint" in w and "c.d__e" in w for w in seen), seen
    with warnings.catch_warnings():
        warnings.simplefilter("error", KinlogWarning)           # once per model in a process: not again
        s = kinlog.synthesize(p, query="aba")
    assert any("no_such_joint" in w for w in s.warnings)        # but the solver keeps it


def test_mimic_is_independent_by_default(tmp_path):
    """A real mimic: Pinocchio's default reading (mimic=False) keeps both joints independent; so does kinlog."""
    p = robot(tmp_path, "mimic2", mimic='<mimic joint="joint_0.0" multiplier="-0.5" offset="0.2"/>')
    err, seen = _synth_warnings(p, model=pin.buildModelFromUrdf(str(p)))
    assert err["rnea"] < TOL and err["aba"] < TOL and seen == [], (err, seen)


def test_zero_dof_robot(tmp_path):
    """Only fixed joints: a valid, warning-free solver (the generated C compiles with -Werror) that
    takes no inputs and returns no outputs; Pinocchio's model has nv = 0 too."""
    p = tmp_path / "brick.urdf"
    p.write_text("""<robot name="brick">
  <link name="a"><inertial><mass value="2"/><inertia ixx="0.1" iyy="0.2" izz="0.25" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="b"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.2" izz="0.25" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="glue" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0 0 1"/></joint>
</robot>""")
    model = pin.buildModelFromUrdf(str(p))
    assert model.nv == 0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for q in ("rnea", "aba", "fpk"):
            s = kinlog.synthesize(p, query=q)
            assert s.joints == [] and s.inputs == []
    out = tmp_path / "brick-out"
    assert main(["--quiet", "synth", str(p), "--query", "rnea", "--out", str(out)]) == 0
    assert (out / "brick_rnea_demo").exists()
