<?xml version="1.0"?>
<!-- A three-finger hand: two outer fingers of two phalanges each that close towards each other in
     the palm plane, and a short middle finger fixed to the palm between them. The proximal joints
     turn by phi (0 closed .. 0.5 open); each distal phalanx is bent 60 degrees inwards and follows
     at half the proximal angle (mimic 0.5), so the fingers straighten as they open. Closed, the
     fingertips meet on the centre line 7.4 cm in front of the palm. Units: metres, radians. Palm
     frame: x towards the fingertips, the fingers close along y, z is the thickness.
     three_finger.urdf.json annotates it for cagebench. -->
<robot name="three_finger">
  <material name="rubber"><color rgba="0.25 0.25 0.28 1"/></material>
  <link name="palm">
    <visual>
      <origin xyz="0.03 0 0"/>
      <geometry><box size="0.06 0.1 0.04"/></geometry>
      <material name="rubber"/>
    </visual>
    <collision name="body">
      <origin xyz="0.03 0 0"/>
      <geometry><box size="0.06 0.1 0.04"/></geometry>
    </collision>
  </link>
  <link name="middle_finger">
    <visual>
      <origin xyz="0.0125 0 0"/>
      <geometry><box size="0.035 0.016 0.03"/></geometry>
      <material name="rubber"/>
    </visual>
    <collision name="body">
      <origin xyz="0.0125 0 0"/>
      <geometry><box size="0.035 0.016 0.03"/></geometry>
    </collision>
  </link>
  <link name="l_proximal">
    <visual>
      <origin xyz="0.03 0 0"/>
      <geometry><box size="0.076 0.016 0.03"/></geometry>
      <material name="rubber"/>
    </visual>
    <collision name="body">
      <origin xyz="0.03 0 0"/>
      <geometry><box size="0.076 0.016 0.03"/></geometry>
    </collision>
  </link>
  <link name="l_distal">
    <visual>
      <origin xyz="0.01675 0 0"/>
      <geometry><box size="0.0495 0.016 0.03"/></geometry>
      <material name="rubber"/>
    </visual>
    <collision name="pad">
      <origin xyz="0.01675 0 0"/>
      <geometry><box size="0.0495 0.016 0.03"/></geometry>
    </collision>
  </link>
  <link name="r_proximal">
    <visual>
      <origin xyz="0.03 0 0"/>
      <geometry><box size="0.076 0.016 0.03"/></geometry>
      <material name="rubber"/>
    </visual>
    <collision name="body">
      <origin xyz="0.03 0 0"/>
      <geometry><box size="0.076 0.016 0.03"/></geometry>
    </collision>
  </link>
  <link name="r_distal">
    <visual>
      <origin xyz="0.01675 0 0"/>
      <geometry><box size="0.0495 0.016 0.03"/></geometry>
      <material name="rubber"/>
    </visual>
    <collision name="pad">
      <origin xyz="0.01675 0 0"/>
      <geometry><box size="0.0495 0.016 0.03"/></geometry>
    </collision>
  </link>
  <link name="tool_frame"/>
  <joint name="middle_joint" type="fixed">
    <parent link="palm"/>
    <child link="middle_finger"/>
    <origin xyz="0.06 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="l_proximal_joint" type="revolute">
    <parent link="palm"/>
    <child link="l_proximal"/>
    <origin xyz="0.06 0.04 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.5" effort="20" velocity="1"/>
  </joint>
  <joint name="l_distal_joint" type="revolute">
    <parent link="l_proximal"/>
    <child link="l_distal"/>
    <origin xyz="0.06 0 0" rpy="0 0 -1.0471975511965976"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" effort="20" velocity="1"/>
    <mimic joint="l_proximal_joint" multiplier="0.5" offset="0"/>
  </joint>
  <joint name="r_proximal_joint" type="revolute">
    <parent link="palm"/>
    <child link="r_proximal"/>
    <origin xyz="0.06 -0.04 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.5" effort="20" velocity="1"/>
    <mimic joint="l_proximal_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="r_distal_joint" type="revolute">
    <parent link="r_proximal"/>
    <child link="r_distal"/>
    <origin xyz="0.06 0 0" rpy="0 0 1.0471975511965976"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.5" upper="0.5" effort="20" velocity="1"/>
    <mimic joint="l_proximal_joint" multiplier="0.5" offset="0"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="palm"/>
    <child link="tool_frame"/>
    <origin xyz="0.13 0 0" rpy="0 0 0"/>
  </joint>
</robot>
