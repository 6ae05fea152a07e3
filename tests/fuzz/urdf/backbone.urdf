<?xml version="1.0"?>
<!-- Backbone module (after the Symbrion/Replicator Backbone robot, paper Fig. 1 top left).
     Figures chosen here, approximate: a 0.1 m cube of 0.6 kg split into two halves
     (0.048 m each, 4 mm gap) joined by the main hinge about y, +-90 degrees,
     4 N m servo torque, 3 rad/s servo speed; four docking ports (front, back,
     left, right); one IR distance sensor (0.15 m range) on each docking face.
     Sources and reasoning: docs/models.md. -->
<robot name="backbone" xmlns:robot3d="urn:robot3d:extensions:1">
  <link name="front">
    <inertial>
      <origin xyz="0.026 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0005" iyy="0.0003076" izz="0.0003076" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <geometry><box size="0.048 0.1 0.1"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <geometry><box size="0.048 0.1 0.1"/></geometry>
    </collision>
  </link>
  <link name="rear">
    <inertial>
      <origin xyz="-0.026 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0005" iyy="0.0003076" izz="0.0003076" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="-0.026 0 0" rpy="0 0 0"/>
      <geometry><box size="0.048 0.1 0.1"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.026 0 0" rpy="0 0 0"/>
      <geometry><box size="0.048 0.1 0.1"/></geometry>
    </collision>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="front"/>
    <child link="rear"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="4" velocity="3"/>
    <dynamics damping="0.01" friction="0.01"/>
  </joint>
  <robot3d:module name="backbone" type="backbone" links="front rear" main_link="front">
    <robot3d:port name="front" link="front" xyz="0.05 0 0" rpy="0 0 0"/>
    <robot3d:port name="back" link="rear" xyz="-0.05 0 0" rpy="0 0 3.14159265358979"/>
    <robot3d:port name="left" link="front" xyz="0.026 0.05 0" rpy="0 0 1.5707963267949"/>
    <robot3d:port name="right" link="front" xyz="0.026 -0.05 0" rpy="0 0 -1.5707963267949"/>
  </robot3d:module>
  <robot3d:servo joint="hinge" kp="20"/>
  <robot3d:ir name="ir_front" link="front" xyz="0.0505 0 0" rpy="0 0 0" range="0.15" noise="0.002"/>
  <robot3d:ir name="ir_back" link="rear" xyz="-0.0505 0 0" rpy="0 0 3.14159265358979" range="0.15" noise="0.002"/>
  <robot3d:ir name="ir_left" link="front" xyz="0.026 0.0505 0" rpy="0 0 1.5707963267949" range="0.15" noise="0.002"/>
  <robot3d:ir name="ir_right" link="front" xyz="0.026 -0.0505 0" rpy="0 0 -1.5707963267949" range="0.15" noise="0.002"/>
</robot>
