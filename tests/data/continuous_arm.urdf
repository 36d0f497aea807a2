<robot name="unaligned">
<link name="base"/>
<link name="l1"><inertial><origin xyz="0.02 0.01 0.1" rpy="0.2 -0.4 0.7"/><mass value="1.3"/><inertia ixx="0.03" iyy="0.04" izz="0.05" ixy="0.002" ixz="-0.001" iyz="0.003"/></inertial></link>
<link name="l2"><inertial><origin xyz="0.1 0 0.02" rpy="0.2 -0.4 0.7"/><mass value="0.9"/><inertia ixx="0.03" iyy="0.04" izz="0.05" ixy="0.002" ixz="-0.001" iyz="0.003"/></inertial></link>
<link name="l3"><inertial><origin xyz="0 0.05 0.05" rpy="0.2 -0.4 0.7"/><mass value="1.1"/><inertia ixx="0.03" iyy="0.04" izz="0.05" ixy="0.002" ixz="-0.001" iyz="0.003"/></inertial></link>
<link name="l4"><inertial><origin xyz="0.03 -0.02 0" rpy="0.2 -0.4 0.7"/><mass value="0.7"/><inertia ixx="0.03" iyy="0.04" izz="0.05" ixy="0.002" ixz="-0.001" iyz="0.003"/></inertial></link>
<link name="l5"><inertial><origin xyz="0 0 0.04" rpy="0.2 -0.4 0.7"/><mass value="0.5"/><inertia ixx="0.03" iyy="0.04" izz="0.05" ixy="0.002" ixz="-0.001" iyz="0.003"/></inertial></link>
<link name="l6"><inertial><origin xyz="0.01 0.01 0.01" rpy="0.2 -0.4 0.7"/><mass value="0.4"/><inertia ixx="0.03" iyy="0.04" izz="0.05" ixy="0.002" ixz="-0.001" iyz="0.003"/></inertial></link>
<link name="tool"><inertial><origin xyz="0 0 0.02" rpy="0.2 -0.4 0.7"/><mass value="0.2"/><inertia ixx="0.03" iyy="0.04" izz="0.05" ixy="0.002" ixz="-0.001" iyz="0.003"/></inertial></link>
<joint name="c1" type="continuous"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0.36 0.48 0.8"/></joint>
<joint name="r2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.05 0 0.2" rpy="0.3 0 0"/><axis xyz="0 0 1"/><limit lower="-1.5" upper="1.5" effort="10" velocity="3"/></joint>
<joint name="c3" type="continuous"><parent link="l2"/><child link="l3"/><origin xyz="0.2 0.03 0" rpy="0 0.5 0"/><axis xyz="0.6 -0.8 0"/></joint>
<joint name="p4" type="prismatic"><parent link="l3"/><child link="l4"/><origin xyz="0 0.1 0.1" rpy="0 0 0.4"/><axis xyz="1 0 0"/><limit lower="-1.5" upper="1.5" effort="10" velocity="3"/></joint>
<joint name="c5" type="continuous"><parent link="l4"/><child link="l5"/><origin xyz="0.1 0 0" rpy="-0.2 0 0.1"/><axis xyz="0 -1 0"/></joint>
<joint name="c6" type="continuous"><parent link="l2"/><child link="l6"/><origin xyz="0 -0.1 0.05" rpy="0 0 0"/><axis xyz="0 0.6 0.8"/></joint>
<joint name="tool_joint" type="fixed"><parent link="l5"/><child link="tool"/><origin xyz="0 0 0.08" rpy="0.1 0.2 0.3"/></joint>
</robot>
