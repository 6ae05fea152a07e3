<?xml version="1.0"?>
<!-- Active Wheel module (after the Replicator Active Wheel, paper Fig. 1 bottom and
     Fig. 5). Figures chosen here, approximate: two 0.06 x 0.12 x 0.05 m halves of
     0.35 kg joined by a hinge about y (+-90 degrees, 3 N m, 2 rad/s); each half on
     two 0.03 m wheels (continuous, 0.03 N m, 12 rad/s) under it, 6 mm inside its faces
     (the body meets a wall first, as on the real robot); its omnidirectional wheels are
     modelled as mecanum wheels (robot3d:rollers: each contact grips along one direction
     at 45 degrees and slips across it); six IR sensors on the front face and six on the
     back face, fanned at -50..50 degrees (0.3 m range) for collision avoidance.
     Sources and reasoning: docs/models.md. -->
<robot name="activewheel" xmlns:robot3d="urn:robot3d:extensions:1">
  <link name="front">
    <inertial>
      <origin xyz="0.032 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000492917" iyy="0.000177917" izz="0.000525" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.032 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.12 0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.032 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.12 0.05"/></geometry>
    </collision>
  </link>
  <link name="rear">
    <inertial>
      <origin xyz="-0.032 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000492917" iyy="0.000177917" izz="0.000525" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="-0.032 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.12 0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.032 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.12 0.05"/></geometry>
    </collision>
  </link>
  <link name="wheel_front_left">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="7.3125e-06" iyy="1.35e-05" izz="7.3125e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.03" length="0.015"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.03" length="0.015"/></geometry>
    </collision>
  </link>
  <link name="wheel_front_right">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="7.3125e-06" iyy="1.35e-05" izz="7.3125e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.03" length="0.015"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.03" length="0.015"/></geometry>
    </collision>
  </link>
  <link name="wheel_rear_left">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="7.3125e-06" iyy="1.35e-05" izz="7.3125e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.03" length="0.015"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.03" length="0.015"/></geometry>
    </collision>
  </link>
  <link name="wheel_rear_right">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="7.3125e-06" iyy="1.35e-05" izz="7.3125e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.03" length="0.015"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.03" length="0.015"/></geometry>
    </collision>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="front"/>
    <child link="rear"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="3" velocity="2"/>
  </joint>
  <joint name="wheel_front_left_joint" type="continuous">
    <parent link="front"/>
    <child link="wheel_front_left"/>
    <origin xyz="0.026 0.068 -0.012"/>
    <axis xyz="0 1 0"/>
    <limit effort="0.03" velocity="12"/>
  </joint>
  <joint name="wheel_front_right_joint" type="continuous">
    <parent link="front"/>
    <child link="wheel_front_right"/>
    <origin xyz="0.026 -0.068 -0.012"/>
    <axis xyz="0 1 0"/>
    <limit effort="0.03" velocity="12"/>
  </joint>
  <joint name="wheel_rear_left_joint" type="continuous">
    <parent link="rear"/>
    <child link="wheel_rear_left"/>
    <origin xyz="-0.026 0.068 -0.012"/>
    <axis xyz="0 1 0"/>
    <limit effort="0.03" velocity="12"/>
  </joint>
  <joint name="wheel_rear_right_joint" type="continuous">
    <parent link="rear"/>
    <child link="wheel_rear_right"/>
    <origin xyz="-0.026 -0.068 -0.012"/>
    <axis xyz="0 1 0"/>
    <limit effort="0.03" velocity="12"/>
  </joint>
  <robot3d:module name="activewheel" type="activewheel" links="front rear wheel_front_left wheel_front_right wheel_rear_left wheel_rear_right" main_link="front">
    <robot3d:port name="front" link="front" xyz="0.062 0 0.008" rpy="0 0 0"/>
    <robot3d:port name="back" link="rear" xyz="-0.062 0 0.008" rpy="0 0 3.14159265358979"/>
  </robot3d:module>
  <robot3d:servo joint="hinge" kp="20"/>
  <!-- mecanum wheels in an X: the front-left and rear-right grip at +45 degrees from their
       rolling direction, the others at -45 degrees, so that the module drives forwards,
       sideways and diagonally without turning (docs/models.md) -->
  <robot3d:rollers joint="wheel_front_left_joint" angle="0.785398163397448"/>
  <robot3d:rollers joint="wheel_front_right_joint" angle="-0.785398163397448"/>
  <robot3d:rollers joint="wheel_rear_left_joint" angle="-0.785398163397448"/>
  <robot3d:rollers joint="wheel_rear_right_joint" angle="0.785398163397448"/>
  <robot3d:ir name="ir_front_0" link="front" xyz="0.0605 -0.0383022 0" rpy="0 0 -0.872665" range="0.3" noise="0.005"/>
  <robot3d:ir name="ir_front_1" link="front" xyz="0.0605 -0.025 0" rpy="0 0 -0.523599" range="0.3" noise="0.005"/>
  <robot3d:ir name="ir_front_2" link="front" xyz="0.0605 -0.00868241 0" rpy="0 0 -0.174533" range="0.3" noise="0.005"/>
  <robot3d:ir name="ir_front_3" link="front" xyz="0.0605 0.00868241 0" rpy="0 0 0.174533" range="0.3" noise="0.005"/>
  <robot3d:ir name="ir_front_4" link="front" xyz="0.0605 0.025 0" rpy="0 0 0.523599" range="0.3" noise="0.005"/>
  <robot3d:ir name="ir_front_5" link="front" xyz="0.0605 0.0383022 0" rpy="0 0 0.872665" range="0.3" noise="0.005"/>
  <robot3d:ir name="ir_back_0" link="rear" xyz="-0.0605 0.0383022 0" rpy="0 0 2.26893" range="0.3" noise="0.005"/>
  <robot3d:ir name="ir_back_1" link="rear" xyz="-0.0605 0.025 0" rpy="0 0 2.61799" range="0.3" noise="0.005"/>
  <robot3d:ir name="ir_back_2" link="rear" xyz="-0.0605 0.00868241 0" rpy="0 0 2.96706" range="0.3" noise="0.005"/>
  <robot3d:ir name="ir_back_3" link="rear" xyz="-0.0605 -0.00868241 0" rpy="0 0 3.31613" range="0.3" noise="0.005"/>
  <robot3d:ir name="ir_back_4" link="rear" xyz="-0.0605 -0.025 0" rpy="0 0 3.66519" range="0.3" noise="0.005"/>
  <robot3d:ir name="ir_back_5" link="rear" xyz="-0.0605 -0.0383022 0" rpy="0 0 4.01426" range="0.3" noise="0.005"/>
</robot>
