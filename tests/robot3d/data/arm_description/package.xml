<?xml version="1.0"?>
<package format="2">
  <name>arm_description</name>
  <version>1.0.0</version>
  <description>six-axis arm test fixture</description>
  <maintainer email="none@localhost">robot3d tests</maintainer>
  <license>BSD</license>
</package>
