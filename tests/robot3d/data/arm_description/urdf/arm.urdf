<?xml version="1.0"?>
<!-- six-axis industrial arm, a fixture shaped like published arm descriptions:
     fixed to the world, STL collision meshes, COLLADA visuals, package:// paths -->
<robot name="arm">
  <link name="world"/>
  <joint name="world_joint" type="fixed"><parent link="world"/><child link="base_link"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <link name="base_link">
    <inertial><origin xyz="0 0 0.05"/><mass value="4.0"/><inertia ixx="0.0225333" ixy="0" ixz="0" iyy="0.0225333" iyz="0" izz="0.0384"/></inertial>
    <visual><geometry><mesh filename="package://arm_description/meshes/base_link.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://arm_description/meshes/base_link.stl"/></geometry></collision>
  </link>
  <link name="shoulder_link">
    <inertial><origin xyz="0 0 0.08"/><mass value="3.7"/><inertia ixx="0.0139367" ixy="0" ixz="0" iyy="0.0139367" iyz="0" izz="0.0120867"/></inertial>
    <visual><geometry><mesh filename="package://arm_description/meshes/shoulder_link.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://arm_description/meshes/shoulder_link.stl"/></geometry></collision>
  </link>
  <link name="upper_arm_link">
    <inertial><origin xyz="0 0 0.225"/><mass value="8.4"/><inertia ixx="0.14875" ixy="0" ixz="0" iyy="0.14875" iyz="0" izz="0.014"/></inertial>
    <visual><geometry><mesh filename="package://arm_description/meshes/upper_arm_link.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://arm_description/meshes/upper_arm_link.stl"/></geometry></collision>
  </link>
  <link name="forearm_link">
    <inertial><origin xyz="0 0 0.195"/><mass value="2.3"/><inertia ixx="0.0303792" ixy="0" ixz="0" iyy="0.0303792" iyz="0" izz="0.00245333"/></inertial>
    <visual><geometry><mesh filename="package://arm_description/meshes/forearm_link.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://arm_description/meshes/forearm_link.stl"/></geometry></collision>
  </link>
  <link name="wrist_1_link">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.2"/><inertia ixx="0.00149" ixy="0" ixz="0" iyy="0.00149" iyz="0" izz="0.00098"/></inertial>
    <visual><geometry><mesh filename="package://arm_description/meshes/wrist_1_link.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://arm_description/meshes/wrist_1_link.stl"/></geometry></collision>
  </link>
  <link name="wrist_2_link">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.2"/><inertia ixx="0.00149" ixy="0" ixz="0" iyy="0.00149" iyz="0" izz="0.00098"/></inertial>
    <visual><geometry><mesh filename="package://arm_description/meshes/wrist_2_link.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://arm_description/meshes/wrist_2_link.stl"/></geometry></collision>
  </link>
  <link name="wrist_3_link">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.25"/><inertia ixx="0.000166667" ixy="0" ixz="0" iyy="0.000166667" iyz="0" izz="0.000266667"/></inertial>
    <visual><geometry><mesh filename="package://arm_description/meshes/wrist_3_link.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://arm_description/meshes/wrist_3_link.stl"/></geometry></collision>
  </link>
  <joint name="shoulder_pan_joint" type="revolute"><parent link="base_link"/><child link="shoulder_link"/><origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-6.2832" upper="6.2832" effort="150" velocity="3.15"/><dynamics damping="0.5" friction="0.1"/></joint>
  <joint name="shoulder_lift_joint" type="revolute"><parent link="shoulder_link"/><child link="upper_arm_link"/><origin xyz="0 0 0.16" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-6.2832" upper="6.2832" effort="150" velocity="3.15"/><dynamics damping="0.5" friction="0.1"/></joint>
  <joint name="elbow_joint" type="revolute"><parent link="upper_arm_link"/><child link="forearm_link"/><origin xyz="0 0 0.45" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-6.2832" upper="6.2832" effort="150" velocity="3.15"/><dynamics damping="0.5" friction="0.1"/></joint>
  <joint name="wrist_1_joint" type="revolute"><parent link="forearm_link"/><child link="wrist_1_link"/><origin xyz="0 0 0.39" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-6.2832" upper="6.2832" effort="28" velocity="3.2"/><dynamics damping="0.5" friction="0.1"/></joint>
  <joint name="wrist_2_joint" type="revolute"><parent link="wrist_1_link"/><child link="wrist_2_link"/><origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-6.2832" upper="6.2832" effort="28" velocity="3.2"/><dynamics damping="0.5" friction="0.1"/></joint>
  <joint name="wrist_3_joint" type="revolute"><parent link="wrist_2_link"/><child link="wrist_3_link"/><origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-6.2832" upper="6.2832" effort="28" velocity="3.2"/><dynamics damping="0.5" friction="0.1"/></joint>
</robot>
