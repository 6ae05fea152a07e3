<?xml version="1.0"?>
<!-- A cubical wheeled robot imitating the Scout (models/scout.urdf: 0.08 x 0.09 x 0.06 m,
     0.45 kg) for the coordinated pair of docs/applications.md (the paper's VI.B): a
     0.08 x 0.08 x 0.06 m box of 0.45 kg on two 0.03 m drive wheels (0.04 kg, continuous
     joints at the body's centre, 0.5 N m, 10 rad/s: 0.3 m/s) with a caster ball front and
     back; two IR sensors on the front face and two on the back face, 10 degrees out from
     the axis (0.2 m); the casters stand 2 mm above the ground, so the wheels carry it. -->
<robot name="scout_cube" xmlns:robot3d="urn:robot3d:extensions:1">
  <link name="body">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.45"/>
      <inertia ixx="0.000375" iyy="0.000375" izz="0.00048" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.03 0 -0.033"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.03 0 -0.033"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
  </link>
  <link name="wheel_left">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="9.48e-06" iyy="1.8e-05" izz="9.48e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.03" length="0.012"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.03" length="0.012"/></geometry>
    </collision>
  </link>
  <link name="wheel_right">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="9.48e-06" iyy="1.8e-05" izz="9.48e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.03" length="0.012"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.03" length="0.012"/></geometry>
    </collision>
  </link>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="body"/>
    <child link="wheel_left"/>
    <origin xyz="0 0.047 -0.01"/>
    <axis xyz="0 1 0"/>
    <limit effort="0.5" velocity="10"/>
  </joint>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="body"/>
    <child link="wheel_right"/>
    <origin xyz="0 -0.047 -0.01"/>
    <axis xyz="0 1 0"/>
    <limit effort="0.5" velocity="10"/>
  </joint>
  <robot3d:module name="scout_cube" type="scout_cube" links="body wheel_left wheel_right" main_link="body"/>
  <robot3d:servo joint="wheel_left_joint" kp="20"/>
  <robot3d:servo joint="wheel_right_joint" kp="20"/>
  <robot3d:ir name="ir_front_left" link="body" xyz="0.0405 0.02 0" rpy="0 0 0.174533" range="0.2" noise="0.002"/>
  <robot3d:ir name="ir_front_right" link="body" xyz="0.0405 -0.02 0" rpy="0 0 -0.174533" range="0.2" noise="0.002"/>
  <robot3d:ir name="ir_back_left" link="body" xyz="-0.0405 0.02 0" rpy="0 0 2.967060" range="0.2" noise="0.002"/>
  <robot3d:ir name="ir_back_right" link="body" xyz="-0.0405 -0.02 0" rpy="0 0 -2.967060" range="0.2" noise="0.002"/>
</robot>
