<?xml version="1.0"?>
<!-- A long-fingered parallel-jaw gripper: a palm 15 cm wide and two fingers that slide along y
     (prismatic joints, 0 .. 5 cm each), 17 cm long, with pads at their tips. The window between
     the palm's front face (x = 0.08), the fingers' inner faces (1 cm behind the pad faces) and the
     pads is 14 cm deep and 2 cm wide when closed. Units: metres. Palm frame: x towards the
     fingertips, the fingers close along y, z is the thickness. parallel_jaw.urdf.json annotates
     it for cagebench. -->
<robot name="parallel_jaw">
  <material name="steel"><color rgba="0.6 0.62 0.66 1"/></material>
  <link name="palm">
    <visual>
      <origin xyz="0.04 0 0"/>
      <geometry><box size="0.08 0.15 0.04"/></geometry>
      <material name="steel"/>
    </visual>
    <collision name="body">
      <origin xyz="0.04 0 0"/>
      <geometry><box size="0.08 0.15 0.04"/></geometry>
    </collision>
  </link>
  <link name="l_finger">
    <visual>
      <origin xyz="0.075 0.015 0"/>
      <geometry><box size="0.17 0.01 0.03"/></geometry>
      <material name="steel"/>
    </visual>
    <collision name="body">
      <origin xyz="0.075 0.015 0"/>
      <geometry><box size="0.17 0.01 0.03"/></geometry>
    </collision>
    <collision name="pad">
      <origin xyz="0.15 0.005 0"/>
      <geometry><box size="0.02 0.01 0.024"/></geometry>
    </collision>
  </link>
  <link name="r_finger">
    <visual>
      <origin xyz="0.075 -0.015 0"/>
      <geometry><box size="0.17 0.01 0.03"/></geometry>
      <material name="steel"/>
    </visual>
    <collision name="body">
      <origin xyz="0.075 -0.015 0"/>
      <geometry><box size="0.17 0.01 0.03"/></geometry>
    </collision>
    <collision name="pad">
      <origin xyz="0.15 -0.005 0"/>
      <geometry><box size="0.02 0.01 0.024"/></geometry>
    </collision>
  </link>
  <link name="tool_frame"/>
  <joint name="l_finger_joint" type="prismatic">
    <parent link="palm"/>
    <child link="l_finger"/>
    <origin xyz="0.08 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.05" effort="200" velocity="0.1"/>
  </joint>
  <joint name="r_finger_joint" type="prismatic">
    <parent link="palm"/>
    <child link="r_finger"/>
    <origin xyz="0.08 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.05" effort="200" velocity="0.1"/>
    <mimic joint="l_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="palm"/>
    <child link="tool_frame"/>
    <origin xyz="0.23 0 0" rpy="0 0 0"/>
  </joint>
</robot>
