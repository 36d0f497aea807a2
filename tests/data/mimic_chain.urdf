<?xml version="1.0"?>
<!-- A mimic test robot (tests/test_mimic.py): followers of a parent joint (c of b), of a joint in another
     branch (d of a, prismatic following revolute), and of a joint deeper in another branch (z_side of g, a
     general axis); multipliers negative and positive, offsets non-zero. -->
<robot name="mimic_chain">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.1 0 0.05" rpy="0.1 0.2 0.3"/><mass value="1.2"/>
    <inertia ixx="0.011" ixy="0.001" ixz="0.0002" iyy="0.021" iyz="0.0001" izz="0.015"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.2 0.01 0" rpy="0 0 0"/><mass value="0.8"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.015"/></inertial></link>
  <link name="l3"><inertial><origin xyz="0.1 0 0.02" rpy="0 0 0"/><mass value="0.5"/>
    <inertia ixx="0.01" ixy="0" ixz="0.002" iyy="0.02" iyz="0" izz="0.015"/></inertial></link>
  <link name="l4"><inertial><origin xyz="0.0 0.1 0" rpy="0 0 0"/><mass value="0.3"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.015"/></inertial></link>
  <link name="l5"><inertial><origin xyz="0.05 0.02 0.1" rpy="0 0 0"/><mass value="0.4"/>
    <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.005"/></inertial></link>
  <link name="l6"><inertial><origin xyz="0.0 0.0 0.2" rpy="0 0 0"/><mass value="0.7"/>
    <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial></link>
  <joint name="a" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="b" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.3 0 0" rpy="0.2 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="c" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
    <mimic joint="b" multiplier="-0.7" offset="0.3"/></joint>
  <joint name="d" type="prismatic"><parent link="l1"/><child link="l4"/><origin xyz="0 0.2 0"/>
    <axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
    <mimic joint="a" multiplier="2.0" offset="-0.1"/></joint>
  <joint name="g" type="revolute"><parent link="l4"/><child link="l5"/><origin xyz="0.1 0 0" rpy="0 0.4 0"/>
    <axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="z_side" type="revolute"><parent link="base"/><child link="l6"/><origin xyz="0 0.3 0"/>
    <axis xyz="0.6 0 0.8"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
    <mimic joint="g" multiplier="1.5" offset="0.25"/></joint>
</robot>
