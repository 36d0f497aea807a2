<?xml version="1.0"?>
<!-- Constants shared by the arm's files; included with ns="common". -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="deg" value="${pi / 180}"/>
  <xacro:property name="flange_thickness" value="0.012"/>
  <xacro:property name="colors" value="${dict(body='0.82 0.82 0.84 1', accent='0.93 0.42 0.12 1')}"/>
  <xacro:property name="joint_suffix" value="_joint"/>
</robot>
