<?xml version="1.0"?>
<robot name="ratio">
  <link name="a"><inertial><mass value="1000"/><inertia ixx="100" iyy="100" izz="100" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.1 0.06 0.04"/></geometry></collision></link>
  <link name="b"><inertial><origin xyz="0.06 0 0"/><mass value="0.0001"/><inertia ixx="1e-12" iyy="1e-12" izz="1e-12" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.06 0 0"/><geometry><box size="0.1 0.06 0.04"/></geometry></collision></link>
  <joint name="ab" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.06 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="100000" velocity="100000"/></joint>
</robot>
