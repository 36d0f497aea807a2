"""xacro robot descriptions: expanded by the `xacro` package, $(find pkg) and package://
through a package map (--package-path / package_path=, ROS_PACKAGE_PATH), nothing fetched; the
result matches Pinocchio on the same expansion; bad xacro is a clear error, exit 2, no output."""
import warnings

import pinocchio as pin
import pytest

import kinlog
from kinlog.base.errors import ModelError
from kinlog.cli import main
from kinlog.translator.xacro import expand
from pin_oracle import max_rel_errors

MACROS = """<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="segment" params="name parent length mass axis:='0 0 1'">
    <link name="${name}">
      <inertial><origin xyz="0 0 ${length/2}"/><mass value="${mass}"/>
        <inertia ixx="${mass*length*length/12}" ixy="0" ixz="0" iyy="${mass*length*length/12}" iyz="0" izz="${mass*0.001}"/>
      </inertial>
    </link>
    <joint name="${name}_joint" type="revolute">
      <parent link="${parent}"/><child link="${name}"/><origin xyz="0 0 ${length}" rpy="0 ${pi/7} 0"/>
      <axis xyz="${axis}"/><limit lower="-2" upper="2" effort="5" velocity="3"/>
    </joint>
  </xacro:macro>
</robot>
"""

MAIN = """<?xml version="1.0"?>
<robot name="xarm3" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="{include}"/>
  <xacro:property name="L" value="0.3"/>
  <link name="base"><inertial><mass value="3"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <xacro:segment name="upper" parent="base" length="${{L}}" mass="1.2"/>
  <xacro:segment name="fore" parent="upper" length="${{L*0.8}}" mass="0.8" axis="0 1 0"/>
  <xacro:segment name="hand" parent="fore" length="0.1" mass="0.3" axis="1 0 0"/>
</robot>
"""


def package(tmp_path, name="arm_macros"):
    d = tmp_path / "src" / name
    (d / "urdf").mkdir(parents=True)
    (d / "package.xml").write_text(f"<package format='2'><name>{name}</name><version>0.0.1</version></package>")
    (d / "urdf" / "segment.xacro").write_text(MACROS)
    return d


@pytest.mark.parametrize("include", ["$(find arm_macros)/urdf/segment.xacro", "package://arm_macros/urdf/segment.xacro"])
def test_xacro_with_package_map_matches_pinocchio(tmp_path, include):
    pkg = package(tmp_path)
    main_file = tmp_path / "xarm3.urdf.xacro"
    main_file.write_text(MAIN.format(include=include))
    urdf = tmp_path / "expanded.urdf"
    urdf.write_text(expand(main_file, {"arm_macros": str(pkg)}))
    model = pin.buildModelFromUrdf(str(urdf))
    assert model.nv == 3
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        err = max_rel_errors(main_file, states=5, model=model, package_path={"arm_macros": str(pkg)})
    assert err["rnea"] < 1e-9 and err["aba"] < 1e-9, err
    s = kinlog.synthesize(main_file, query="rnea", package_path={"arm_macros": str(pkg)})
    assert sorted(s.joints) == ["fore_joint", "hand_joint", "upper_joint"] and s.name == "xarm3_rnea"


def test_ros_package_path_and_cli(tmp_path, monkeypatch):
    pkg = package(tmp_path)
    main_file = tmp_path / "xarm3.xacro"
    main_file.write_text(MAIN.format(include="$(find arm_macros)/urdf/segment.xacro"))
    out = tmp_path / "out"
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    assert main(["--quiet", "synth", str(main_file), "--query", "fpk", "--out", str(out)]) == 2
    assert not out.exists()
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(pkg.parent))         # a folder holding packages
    assert main(["--quiet", "synth", str(main_file), "--query", "fpk", "--no-compile", "--out", str(out)]) == 0
    assert (out / "xarm3_fpk.c").exists()
    monkeypatch.delenv("ROS_PACKAGE_PATH")
    out2 = tmp_path / "out2"
    assert main(["--quiet", "synth", str(main_file), "--query", "fpk", "--no-compile",
                 "--package-path", f"arm_macros={pkg}", "--out", str(out2)]) == 0


BAD = {
    "unclosed tag": '<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro"><link name="a">',
    "undefined property": '<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro"><link name="${nope}"/></robot>',
    "unknown macro": '<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:nothing/></robot>',
    "missing include": '<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:include filename="gone.xacro"/></robot>',
    "unknown package": '<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:include filename="$(find nopkg)/a.xacro"/></robot>',
}


@pytest.mark.parametrize("what", sorted(BAD))
def test_bad_xacro_exit_2_no_output(tmp_path, capsys, what, monkeypatch):
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    f = tmp_path / "bad.urdf.xacro"
    f.write_text(BAD[what])
    with pytest.raises(ModelError) as e:
        expand(f)
    assert e.value.file == str(f)
    out = tmp_path / "out"
    assert main(["--quiet", "synth", str(f), "--query", "fpk", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"kinlog: error: {f}") and "Traceback" not in err
    assert not out.exists() and [p.name for p in tmp_path.iterdir()] == ["bad.urdf.xacro"]
