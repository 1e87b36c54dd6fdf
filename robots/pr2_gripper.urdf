<?xml version="1.0"?>
<!-- The PR2 parallel gripper (left hand; the right hand is the same model), after pr2_description
     gripper_v0 (tag 1.13.1, BSD, Willow Garage). Collision geometry: the boxes of
     robots/pr2_gripper.json (the real collision meshes are the visual geometry here, from
     meshes/pr2/, same licence). Kinematics: the URDF's joints, origins, axes, limits and mimic
     couplings. Units: metres, radians. pr2_gripper.urdf.json annotates it for cagebench. -->
<robot name="pr2_gripper">
  <link name="palm">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/pr2/gripper_palm.stl"/></geometry>
    </visual>
    <collision name="core">
      <origin xyz="0.07725 0.0 0.0" rpy="0 0 0"/>
      <geometry><box size="0.0955 0.045 0.0484"/></geometry>
    </collision>
    <collision name="wide">
      <origin xyz="0.082 0.0 0.0" rpy="0 0 0"/>
      <geometry><box size="0.052 0.08 0.0484"/></geometry>
    </collision>
    <collision name="mid">
      <origin xyz="0.08225 0.0 0.0" rpy="0 0 0"/>
      <geometry><box size="0.0705 0.062 0.0484"/></geometry>
    </collision>
  </link>
  <link name="l_finger">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/pr2/l_finger.stl"/></geometry>
    </visual>
    <collision name="root">
      <origin xyz="0.01825 0.02 0.0" rpy="0 0 0"/>
      <geometry><box size="0.0535 0.048 0.055"/></geometry>
    </collision>
    <collision name="distal">
      <origin xyz="0.0675 0.0165 0.0" rpy="0 0 0"/>
      <geometry><box size="0.045 0.033 0.027"/></geometry>
    </collision>
  </link>
  <link name="r_finger">
    <visual>
      <origin xyz="0 0 0" rpy="3.141592653589793 0 0"/>
      <geometry><mesh filename="meshes/pr2/l_finger.stl"/></geometry>
    </visual>
    <collision name="root">
      <origin xyz="0.01825 -0.02 0.0" rpy="0 0 0"/>
      <geometry><box size="0.0535 0.048 0.055"/></geometry>
    </collision>
    <collision name="distal">
      <origin xyz="0.0675 -0.0165 0.0" rpy="0 0 0"/>
      <geometry><box size="0.045 0.033 0.027"/></geometry>
    </collision>
  </link>
  <link name="l_finger_tip">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/pr2/l_finger_tip.stl"/></geometry>
    </visual>
    <collision name="pad">
      <origin xyz="0.0135 -0.007475 0.0" rpy="0 0 0"/>
      <geometry><box size="0.033 0.01495 0.0224"/></geometry>
    </collision>
    <collision name="neck">
      <origin xyz="-0.0135 0.0185 0.0" rpy="0 0 0"/>
      <geometry><box size="0.021 0.017 0.0184"/></geometry>
    </collision>
    <collision name="transition">
      <origin xyz="0.001 0.006 0.0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.012 0.0184"/></geometry>
    </collision>
  </link>
  <link name="r_finger_tip">
    <visual>
      <origin xyz="0 0 0" rpy="3.141592653589793 0 0"/>
      <geometry><mesh filename="meshes/pr2/l_finger_tip.stl"/></geometry>
    </visual>
    <collision name="pad">
      <origin xyz="0.0135 0.007475 0.0" rpy="0 0 0"/>
      <geometry><box size="0.033 0.01495 0.0224"/></geometry>
    </collision>
    <collision name="neck">
      <origin xyz="-0.0135 -0.0185 0.0" rpy="0 0 0"/>
      <geometry><box size="0.021 0.017 0.0184"/></geometry>
    </collision>
    <collision name="transition">
      <origin xyz="0.001 -0.006 0.0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.012 0.0184"/></geometry>
    </collision>
  </link>
  <link name="tool_frame"/>
  <joint name="l_finger_joint" type="revolute">
    <parent link="palm"/>
    <child link="l_finger"/>
    <origin xyz="0.07691 0.01 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0" upper="0.548" effort="1000" velocity="0.5"/>
  </joint>
  <joint name="r_finger_joint" type="revolute">
    <parent link="palm"/>
    <child link="r_finger"/>
    <origin xyz="0.07691 -0.01 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 -1.0"/>
    <limit lower="0" upper="0.548" effort="1000" velocity="0.5"/>
    <mimic joint="l_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="l_finger_tip_joint" type="revolute">
    <parent link="l_finger"/>
    <child link="l_finger_tip"/>
    <origin xyz="0.09137 0.00495 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 -1.0"/>
    <limit lower="0" upper="0.548" effort="1000" velocity="0.5"/>
    <mimic joint="l_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="r_finger_tip_joint" type="revolute">
    <parent link="r_finger"/>
    <child link="r_finger_tip"/>
    <origin xyz="0.09137 -0.00495 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0" upper="0.548" effort="1000" velocity="0.5"/>
    <mimic joint="l_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="palm"/>
    <child link="tool_frame"/>
    <origin xyz="0.18 0 0" rpy="0 0 0"/>
  </joint>
</robot>
