<?xml version="1.0"?>
<robot name="kl_arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="prefix" default=""/>
  <xacro:arg name="variant" default="standard"/>   <!-- standard, long, compact -->
  <xacro:arg name="wrist" default="true"/>
  <xacro:arg name="tool" default="slider"/>        <!-- slider, none -->

  <xacro:include filename="$(find kl_arm_description)/urdf/inc/macros.xacro"/>
  <xacro:include filename="inc/common.xacro" ns="common"/>

  <xacro:property name="prefix" value="$(arg prefix)"/>
  <xacro:property name="variant" value="$(arg variant)"/>
  <xacro:property name="has_wrist" value="$(arg wrist)"/>
  <xacro:if value="${variant not in ['standard', 'long', 'compact']}">
    <xacro:unknown_variant/>
  </xacro:if>

  <xacro:property name="config" value="$(find kl_arm_description)/config"/>
  <xacro:property name="kinematics" value="${xacro.load_yaml(config + '/kinematics.yaml')}" lazy_eval="false"/>
  <xacro:property name="inertials" value="${load_yaml('$(find kl_arm_description)/config/inertials.yaml')}"/>
  <xacro:property name="limits" value="${xacro.load_yaml('%s/%s' % (config, 'limits.yaml'))}"/>
  <xacro:property name="scale" value="${1.25 if variant == 'long' else 0.8 if variant == 'compact' else 1.0}"/>

  <!-- The mounting: a plate offset in x, y and tilted about y by atan(dz / dx). -->
  <xacro:property name="mount_xyz" value="0.1 -0.05 0.02"/>
  <xacro:property name="mount" value="${[float(v) * scale for v in mount_xyz.split()]}"/>
  <link name="${prefix}world_link"/>
  <joint name="${prefix}mount_joint" type="fixed">
    <parent link="${prefix}world_link"/>
    <child link="${prefix}base_link"/>
    <origin xyz="${mount[0]} ${mount[1]} ${mount[2]}" rpy="0 ${atan2(mount[2], mount[0]) / 4} ${radians(-15)}"/>
  </joint>

  <xacro:arm_link prefix="${prefix}" name="base" props="${inertials['links']['base']}"/>
  <xacro:arm_link prefix="${prefix}" name="shoulder" props="${inertials.links.shoulder}" color="accent"/>
  <xacro:arm_link prefix="${prefix}" name="upper_arm" props="${inertials.links.upper_arm}" scale="${scale}"/>
  <xacro:arm_link prefix="${prefix}" name="forearm" props="${inertials.links['forearm']}" scale="${scale}"/>

  <xacro:property name="joints" value="${[['shoulder', 'base', 'base_to_shoulder', '0 0 1'],
                                          ['upper_arm', 'shoulder', 'shoulder_to_upper_arm', '0 0 1'],
                                          ['forearm', 'upper_arm', 'upper_arm_to_forearm', '0 0 1']]}"/>
  <xacro:chain prefix="${prefix}" joints="${joints}" kinematics="${kinematics}" limits="${limits}" scale="${scale}"/>

  <xacro:if value="${has_wrist}">
    <xacro:arm_link prefix="${prefix}" name="wrist" props="${inertials.links.wrist}" color="accent"/>
    <xacro:arm_joint prefix="${prefix}" name="wrist" type="revolute" parent="forearm" child="wrist"
                     frame="${kinematics.forearm_to_wrist}" limit="${limits.wrist_joint}" scale="${scale}"
                     axis="${'%g %g %g' % (cos(common.deg * 10), sin(common.deg * 10), 0)}"/>
  </xacro:if>
  <xacro:property name="tip" value="${'wrist' if has_wrist else 'forearm'}"/>
  <xacro:property name="tip_length" value="${inertials.links[tip].length * (1.0 if tip == 'wrist' else scale)}"/>

  <xacro:unless value="${xacro.arg('tool') == 'none'}">
    <xacro:property name="tool" value="${inertials.tool}"/>
    <link name="${prefix}tool_link">
      <xacro:box_inertial mass="${tool.mass}" size="${tool['size']}" xyz="0 0 ${tool.size[2] / 2}"/>
    </link>
    <joint name="${prefix}tool_joint" type="prismatic">
      <parent link="${prefix}${tip}_link"/>
      <child link="${prefix}tool_link"/>
      <origin xyz="0 0 ${tip_length + common.flange_thickness}" rpy="0 0 ${pi / 4}"/>
      <axis xyz="0 0 1"/>
      <limit lower="${limits.tool_joint.lower}" upper="${limits.tool_joint.upper}"
             effort="${limits.tool_joint.effort}" velocity="${limits.tool_joint.velocity}"/>
    </joint>
    <link name="${prefix}tcp_link"/>
    <joint name="${prefix}tcp_joint" type="fixed">
      <parent link="${prefix}tool_link"/>
      <child link="${prefix}tcp_link"/>
      <origin xyz="0 0 ${sqrt(tool.size[2]**2 + (0.5 * tool.size[0])**2)}" rpy="0 0 0"/>
    </joint>
  </xacro:unless>
</robot>
