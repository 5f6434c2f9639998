<?xml version="1.0"?>
<!-- The Air Hockey Challenge's 3-DoF planar arm (numbers from shared/reference/air-hockey.md):
     three revolute joints about z, links 0.55, 0.44, 0.44 m of 3, 2, 2 kg with centres at 0.25,
     0.2, 0.2 m, a 0.1 kg hand and a 0.1 kg mallet of radius 0.04815 m whose face is at table
     height. The base sits at (-1.51, 0, -0.1) in the table frame (set by the scene), so the
     mallet frame (its face) is 0.1 m above the joints, on the table. Link inertias are those of uniform rods (the
     reference gives none). Only the mallet has a collision shape: the challenge excludes the
     rest of the arm from contact. -->
<robot name="planar_3dof">
  <link name="planar_robot_base">
    <inertial><origin xyz="0 0 0"/><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>

  <link name="planar_robot_link_1">
    <inertial><origin xyz="0.25 0 0"/><mass value="3.0"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0756" iyz="0" izz="0.0756"/></inertial>
  </link>
  <joint name="planar_robot_joint_1" type="revolute">
    <parent link="planar_robot_base"/><child link="planar_robot_link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" effort="100" velocity="1.5707963"/>
    <dynamics damping="0"/>
  </joint>

  <link name="planar_robot_link_2">
    <inertial><origin xyz="0.2 0 0"/><mass value="2.0"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0323" iyz="0" izz="0.0323"/></inertial>
  </link>
  <joint name="planar_robot_joint_2" type="revolute">
    <parent link="planar_robot_link_1"/><child link="planar_robot_link_2"/>
    <origin xyz="0.55 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.8" upper="1.8" effort="50" velocity="1.5707963"/>
    <dynamics damping="0"/>
  </joint>

  <link name="planar_robot_link_3">
    <inertial><origin xyz="0.2 0 0"/><mass value="2.0"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0323" iyz="0" izz="0.0323"/></inertial>
  </link>
  <joint name="planar_robot_joint_3" type="revolute">
    <parent link="planar_robot_link_2"/><child link="planar_robot_link_3"/>
    <origin xyz="0.44 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.094" upper="2.094" effort="30" velocity="2.0943951"/>
    <dynamics damping="0"/>
  </joint>

  <link name="planar_robot_hand">
    <inertial><origin xyz="0 0 0"/><mass value="0.1"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="planar_robot_hand_mount" type="fixed">
    <parent link="planar_robot_link_3"/><child link="planar_robot_hand"/>
    <origin xyz="0.44 0 0" rpy="0 0 0"/>
  </joint>

  <link name="mallet">
    <inertial><origin xyz="0 0 0"/><mass value="0.1"/><inertia ixx="0.000061" ixy="0" ixz="0" iyy="0.000061" iyz="0" izz="0.000116"/></inertial>
    <!-- A sphere, not a cylinder: with the puck also a sphere at the same height, the contact is
         exactly that of two discs (parry's cylinder contacts are polygonal: a measured 11°
         error in the normal sent hits wide). -->
    <collision><origin xyz="0 0 0.01" rpy="0 0 0"/><geometry><sphere radius="0.04815"/></geometry></collision>
  </link>
  <joint name="mallet_mount" type="fixed">
    <parent link="planar_robot_hand"/><child link="mallet"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
</robot>
