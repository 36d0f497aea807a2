<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">

  <!-- A solid cylinder along z: Ixx = Iyy = m (3 r^2 + l^2) / 12, Izz = m r^2 / 2, centred at *origin. -->
  <xacro:macro name="cylinder_inertial" params="mass radius length *origin">
    <inertial>
      <xacro:insert_block name="origin"/>
      <mass value="${mass}"/>
      <inertia ixx="${mass * (3 * radius**2 + length**2) / 12}" ixy="0.0" ixz="0.0"
               iyy="${mass * (3 * radius**2 + length**2) / 12}" iyz="0.0"
               izz="${0.5 * mass * radius * radius}"/>
    </inertial>
  </xacro:macro>

  <!-- A solid box of sides (x, y, z): Ixx = m (y^2 + z^2) / 12, ... -->
  <xacro:macro name="box_inertial" params="mass size xyz:='0 0 0'">
    <xacro:property name="sx" value="${size[0]}"/>
    <xacro:property name="sy" value="${size[1]}"/>
    <xacro:property name="sz" value="${size[2]}"/>
    <inertial>
      <origin xyz="${xyz}" rpy="0 0 0"/>
      <mass value="${mass}"/>
      <inertia ixx="${mass / 12.0 * (sy*sy + sz*sz)}" ixy="0" ixz="0"
               iyy="${mass / 12.0 * (sx*sx + sz*sz)}" iyz="0" izz="${mass / 12.0 * (sx*sx + sy*sy)}"/>
    </inertial>
  </xacro:macro>

  <!-- A link from its inertials.yaml entry (read as props.mass and props['radius']), lengths scaled. -->
  <xacro:macro name="arm_link" params="prefix name props scale:=1.0 color:=^|body">
    <xacro:property name="length" value="${props.length * scale}"/>
    <link name="${prefix}${name}_link">
      <xacro:cylinder_inertial mass="${props.mass * scale}" radius="${props['radius']}" length="${length}">
        <origin xyz="0 0 ${length / 2}" rpy="0 0 0"/>
      </xacro:cylinder_inertial>
      <visual>
        <origin xyz="0 0 ${length / 2}" rpy="0 0 0"/>
        <geometry><cylinder radius="${props.radius}" length="${length}"/></geometry>
        <material name="${color}"><color rgba="${common.colors[color]}"/></material>
      </visual>
    </link>
  </xacro:macro>

  <!-- A joint whose frame is a kinematics.yaml entry and whose limits are a limits.yaml entry. -->
  <xacro:macro name="arm_joint" params="prefix name type parent child frame limit scale:=1.0 axis:='0 0 1'">
    <joint name="${prefix}${name}${common.joint_suffix}" type="${type}">
      <parent link="${prefix}${parent}_link"/>
      <child link="${prefix}${child}_link"/>
      <origin xyz="${' '.join(str(v * scale) for v in frame.xyz)}" rpy="${' '.join(map(str, frame['rpy']))}"/>
      <axis xyz="${axis}"/>
      <xacro:unless value="${type in ['fixed', 'floating']}">
        <limit lower="${limit.lower}" upper="${limit.upper}" effort="${limit['effort']}" velocity="${limit.velocity}"/>
        <dynamics damping="${round(0.02 * limit.effort, 3)}" friction="0.0"/>
      </xacro:unless>
    </joint>
  </xacro:macro>

  <!-- The serial chain: one (name, parent, frame key, axis) entry after the other, by recursion on the tail. -->
  <xacro:macro name="chain" params="prefix joints kinematics limits scale">
    <xacro:if value="${len(joints) > 0}">
      <xacro:property name="j" value="${joints[0]}"/>
      <xacro:arm_joint prefix="${prefix}" name="${j[0]}" type="revolute" parent="${j[1]}" child="${j[0]}"
                       frame="${kinematics[j[2]]}" limit="${limits[j[0] + common.joint_suffix]}" scale="${scale}"
                       axis="${j[3]}"/>
      <xacro:chain prefix="${prefix}" joints="${joints[1:]}" kinematics="${kinematics}" limits="${limits}"
                   scale="${scale}"/>
    </xacro:if>
  </xacro:macro>
</robot>
