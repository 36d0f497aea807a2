<?xml version="1.0"?>
<!-- A box to carry (models/dual-arm): 0.3 x 0.4 x 0.2 m, 3 kg, its frame at its centre; a handle on each
     side face (y = +-0.2 m) whose z axis points into the box, so that an end effector whose z axis is its
     approach direction holds it by coinciding with the handle's frame. -->
<robot name="box">
  <link name="box">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.0325" iyz="0" izz="0.0625"/>
    </inertial>
  </link>
  <link name="left_handle"/>
  <link name="right_handle"/>
  <joint name="left_handle_joint" type="fixed">
    <parent link="box"/>
    <child link="left_handle"/>
    <origin xyz="0 0.2 0" rpy="1.5707963267948966 0 0"/>
  </joint>
  <joint name="right_handle_joint" type="fixed">
    <parent link="box"/>
    <child link="right_handle"/>
    <origin xyz="0 -0.2 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
</robot>
