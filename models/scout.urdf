<?xml version="1.0"?>
<!-- Scout module (after the Symbrion Scout robot, paper Fig. 1 top right).
     Figures chosen here, approximate: a 0.08 x 0.09 x 0.06 m body of 0.45 kg on
     two 0.035 m wheels (0.04 kg, continuous joints, 0.5 N m, 10 rad/s) with a
     rear caster ball; a small front hinge about y (+-45 degrees, 1 N m, 2 rad/s)
     carries the front docking face. Docking ports front (on the hinged head) and
     back, 5 mm above the body's centre (docked to a Backbone, the Scout's wheels and the
     Backbone's bottom face rest on the same ground); IR sensors front and back (0.2 m). Sources and reasoning: docs/models.md. -->
<robot name="scout" xmlns:robot3d="urn:robot3d:extensions:1">
  <link name="body">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.45"/>
      <inertia ixx="0.00043875" iyy="0.000375" izz="0.00054375" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.09 0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.09 0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.03 0 -0.0375"/>
      <geometry><sphere radius="0.0075"/></geometry>
    </collision>
  </link>
  <link name="wheel_left">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="1.273e-05" iyy="2.45e-05" izz="1.273e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.035" length="0.012"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.035" length="0.012"/></geometry>
    </collision>
  </link>
  <link name="wheel_right">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="1.273e-05" iyy="2.45e-05" izz="1.273e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.035" length="0.012"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.035" length="0.012"/></geometry>
    </collision>
  </link>
  <link name="head">
    <inertial>
      <origin xyz="0.01 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="7.8e-05" iyy="2.66667e-05" izz="5.66667e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.09 0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.09 0.06"/></geometry>
    </collision>
  </link>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="body"/>
    <child link="wheel_left"/>
    <origin xyz="0.01 0.052 -0.01"/>
    <axis xyz="0 1 0"/>
    <limit effort="0.5" velocity="10"/>
  </joint>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="body"/>
    <child link="wheel_right"/>
    <origin xyz="0.01 -0.052 -0.01"/>
    <axis xyz="0 1 0"/>
    <limit effort="0.5" velocity="10"/>
  </joint>
  <joint name="head_hinge" type="revolute">
    <parent link="body"/>
    <child link="head"/>
    <origin xyz="0.042 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.7854" upper="0.7854" effort="1" velocity="2"/>
  </joint>
  <robot3d:module name="scout" type="scout" links="body wheel_left wheel_right head" main_link="body">
    <robot3d:port name="front" link="head" xyz="0.02 0 0.005" rpy="0 0 0"/>
    <robot3d:port name="back" link="body" xyz="-0.04 0 0.005" rpy="0 0 3.14159265358979"/>
  </robot3d:module>
  <robot3d:servo joint="head_hinge" kp="20"/>
  <robot3d:servo joint="wheel_left_joint" kp="20"/>
  <robot3d:servo joint="wheel_right_joint" kp="20"/>
  <robot3d:ir name="ir_front" link="head" xyz="0.0205 0 0" range="0.2" noise="0.002"/>
  <robot3d:ir name="ir_back" link="body" xyz="-0.0405 0 0" rpy="0 0 3.14159265358979" range="0.2" noise="0.002"/>
</robot>
