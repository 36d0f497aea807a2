<?xml version="1.0"?>
<!-- Kinova Gen3 7-DoF, the same parameters as models/kinova-gen3 (and comp-rob2b robot-models
     kinova/gen3/7dof): link frames = linkN-root, joint origins = pose of linkN-jointN+1 w.r.t.
     linkN-root, joint axes = z, inertials = COM positions and inertias about the COM in the link frame.
     The joint limits are placeholders (the JSON-LD model has none): +-2 pi, 100 N m, 10 rad/s.
     Test oracle for Pinocchio; tests/test_models.py checks every number against the JSON-LD. -->
<robot name="gen3">
  <link name="link0">
    <inertial>
      <origin xyz="-0.000648 -0.000166 0.084487" rpy="0 0 0"/>
      <mass value="1.697"/>
      <inertia ixx="0.004622" ixy="9e-06" ixz="6e-05" iyy="0.004495" iyz="9e-06" izz="0.002079"/>
    </inertial>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="-2.3e-05 -0.010364 -0.07336" rpy="0 0 0"/>
      <mass value="1.377"/>
      <inertia ixx="0.00457" ixy="1e-06" ixz="2e-06" iyy="0.004831" iyz="0.000448" izz="0.001409"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="-4.4e-05 -0.09958 -0.013278" rpy="0 0 0"/>
      <mass value="1.1636"/>
      <inertia ixx="0.011088" ixy="5e-06" ixz="0" iyy="0.001072" iyz="-0.000691" izz="0.011255"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="-4.4e-05 -0.006641 -0.117892" rpy="0 0 0"/>
      <mass value="1.1636"/>
      <inertia ixx="0.010932" ixy="0" ixz="-7e-06" iyy="0.011127" iyz="0.000606" izz="0.001043"/>
    </inertial>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="-1.8e-05 -0.075478 -0.015006" rpy="0 0 0"/>
      <mass value="0.93"/>
      <inertia ixx="0.008147" ixy="-1e-06" ixz="0" iyy="0.000631" iyz="-0.0005" izz="0.008316"/>
    </inertial>
  </link>
  <link name="link5">
    <inertial>
      <origin xyz="1e-06 -0.009432 -0.063883" rpy="0 0 0"/>
      <mass value="0.678"/>
      <inertia ixx="0.001596" ixy="0" ixz="0" iyy="0.001607" iyz="0.000256" izz="0.000399"/>
    </inertial>
  </link>
  <link name="link6">
    <inertial>
      <origin xyz="1e-06 -0.045483 -0.00965" rpy="0 0 0"/>
      <mass value="0.678"/>
      <inertia ixx="0.001641" ixy="0" ixz="0" iyy="0.00041" iyz="-0.000278" izz="0.001641"/>
    </inertial>
  </link>
  <link name="link7">
    <inertial>
      <origin xyz="-0.000281 -0.011402 -0.029798" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000587" ixy="3e-06" ixz="3e-06" iyy="0.000369" iyz="0.000118" izz="0.000609"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="link0"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1564" rpy="3.141592653589793 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="10"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0.0054 -0.1284" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="10"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 -0.2104 -0.0064" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="10"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0.0064 -0.2104" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="10"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 -0.2084 -0.0064" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="10"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 -0.1059" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="10"/>
  </joint>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0 -0.1059 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="10"/>
  </joint>
</robot>
