<robot name="cmimic">
<link name="base"/>
<link name="l1"><inertial><origin xyz="0.05 0 0.02" rpy="0.2 -0.4 0.7"/><mass value="1.2"/><inertia ixx="0.03" iyy="0.04" izz="0.05" ixy="0.002" ixz="-0.001" iyz="0.003"/></inertial></link><link name="l2"><inertial><origin xyz="0 0.1 0" rpy="0.2 -0.4 0.7"/><mass value="0.8"/><inertia ixx="0.03" iyy="0.04" izz="0.05" ixy="0.002" ixz="-0.001" iyz="0.003"/></inertial></link><link name="l3"><inertial><origin xyz="0.02 0.02 0.1" rpy="0.2 -0.4 0.7"/><mass value="0.6"/><inertia ixx="0.03" iyy="0.04" izz="0.05" ixy="0.002" ixz="-0.001" iyz="0.003"/></inertial></link>
<joint name="lead" type="continuous"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
<joint name="mid" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.2 0 0" rpy="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-1.5" upper="1.5" effort="10" velocity="3"/></joint>
<joint name="follow" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0 0.15 0.05"/><axis xyz="0.6 0 0.8"/><limit lower="-1.5" upper="1.5" effort="10" velocity="3"/><mimic joint="lead" multiplier="1.0" offset="0.3"/></joint>
</robot>
