<?xml version="1.0"?>
<!-- A parked mobile base with two arm mounts (models/dual-arm): base_link on the floor, the mounts on its
     top plate 0.6 m up, 0.25 m to either side, z up. -->
<robot name="base">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.3"/>
      <mass value="40.0"/>
      <inertia ixx="2.0" ixy="0" ixz="0" iyy="2.5" iyz="0" izz="3.0"/>
    </inertial>
  </link>
  <link name="mount_left"/>
  <link name="mount_right"/>
  <joint name="mount_left_joint" type="fixed">
    <parent link="base_link"/>
    <child link="mount_left"/>
    <origin xyz="0 0.25 0.6" rpy="0 0 0"/>
  </joint>
  <joint name="mount_right_joint" type="fixed">
    <parent link="base_link"/>
    <child link="mount_right"/>
    <origin xyz="0 -0.25 0.6" rpy="0 0 0"/>
  </joint>
</robot>
