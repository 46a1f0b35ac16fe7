<?xml version="1.0"?>
<!-- The Franka Emika Panda arm. Lengths in metres, masses in kg, inertias in kg m^2.

     Visuals (drawings only): franka_description's collision meshes of panda_link0 to
     panda_link7, as example-robot-data 4.1.0 ships them (meshes/panda/, meshes/NOTICE).

     Kinematics: the joint origins, axes and limits of the manufacturer's published
     kinematic parameters (modified Denavit-Hartenberg: d1 = 0.333, d3 = 0.316,
     a4 = 0.0825, a5 = -0.0825, d5 = 0.384, a7 = 0.088, flange d = 0.107 m).

     Inertials (panda_link0 to panda_link7; panda_link8, the flange frame, is massless):
     copied number for number from franka_ros, franka_description/robots/common/
     inertial.yaml (https://github.com/frankaemika/franka_ros, commit c11f000c, 2023-12-20),
     Copyright 2023 Franka Robotics GmbH, licensed under the Apache License, Version 2.0
     (LICENSE-franka_ros and NOTICE-franka_ros next to this file). That file states that
     they are not the official inertial properties of the Panda but the identification
     results of C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano and A. De Luca,
     "Dynamic Identification of the Franka Emika Panda Robot With Retrieval of Feasible
     Parameters Using Penalty-Based Optimization", IEEE Robotics and Automation Letters
     4(4), pp. 4147-4154, 2019, doi:10.1109/LRA.2019.2931248. franka_ros uses them in its URDF the same way as here: each
     in its link's frame, the centre of mass at <origin>, the tensor about it. The
     same numbers are in example-robot-data's panda.urdf (tests/data/). The library
     ignores panda_link0's inertial (the base link does not move). The hand and the
     fingers are not part of this file: with a gripper, their mass is payload. -->
<robot name="panda_arm">
  <link name="panda_link0">
    <visual>
      <geometry>
        <mesh filename="meshes/panda/link0.stl"/>
      </geometry>
    </visual>
    <inertial>
      <origin xyz="-0.041018 -0.00014 0.049974" rpy="0 0 0"/>
      <mass value="0.629769"/>
      <inertia ixx="0.00315" ixy="8.2904E-07" ixz="0.00015"
               iyy="0.00388" iyz="8.2299E-06" izz="0.004285"/>
    </inertial>
  </link>
  <link name="panda_link1">
    <visual>
      <geometry>
        <mesh filename="meshes/panda/link1.stl"/>
      </geometry>
    </visual>
    <inertial>
      <origin xyz="0.003875 0.002081 -0.04762" rpy="0 0 0"/>
      <mass value="4.970684"/>
      <inertia ixx="0.70337" ixy="-0.00013900" ixz="0.0067720"
               iyy="0.70661" iyz="0.019169" izz="0.0091170"/>
    </inertial>
  </link>
  <link name="panda_link2">
    <visual>
      <geometry>
        <mesh filename="meshes/panda/link2.stl"/>
      </geometry>
    </visual>
    <inertial>
      <origin xyz="-0.003141 -0.02872 0.003495" rpy="0 0 0"/>
      <mass value="0.646926"/>
      <inertia ixx="0.0079620" ixy="-3.9250e-3" ixz="1.0254e-02"
               iyy="2.8110e-02" iyz="7.0400e-04" izz="2.5995e-02"/>
    </inertial>
  </link>
  <link name="panda_link3">
    <visual>
      <geometry>
        <mesh filename="meshes/panda/link3.stl"/>
      </geometry>
    </visual>
    <inertial>
      <origin xyz="2.7518e-02 3.9252e-02 -6.6502e-02" rpy="0 0 0"/>
      <mass value="3.228604"/>
      <inertia ixx="3.7242e-02" ixy="-4.7610e-03" ixz="-1.1396e-02"
               iyy="3.6155e-02" iyz="-1.2805e-02" izz="1.0830e-02"/>
    </inertial>
  </link>
  <link name="panda_link4">
    <visual>
      <geometry>
        <mesh filename="meshes/panda/link4.stl"/>
      </geometry>
    </visual>
    <inertial>
      <origin xyz="-5.317e-02 1.04419e-01 2.7454e-02" rpy="0 0 0"/>
      <mass value="3.587895"/>
      <inertia ixx="2.5853e-02" ixy="7.7960e-03" ixz="-1.3320e-03"
               iyy="1.9552e-02" iyz="8.6410e-03" izz="2.8323e-02"/>
    </inertial>
  </link>
  <link name="panda_link5">
    <visual>
      <geometry>
        <mesh filename="meshes/panda/link5.stl"/>
      </geometry>
    </visual>
    <inertial>
      <origin xyz="-1.1953e-02 4.1065e-02 -3.8437e-02" rpy="0 0 0"/>
      <mass value="1.225946"/>
      <inertia ixx="3.5549e-02" ixy="-2.1170e-03" ixz="-4.0370e-03"
               iyy="2.9474e-02" iyz="2.2900e-04" izz="8.6270e-03"/>
    </inertial>
  </link>
  <link name="panda_link6">
    <visual>
      <geometry>
        <mesh filename="meshes/panda/link6.stl"/>
      </geometry>
    </visual>
    <inertial>
      <origin xyz="6.0149e-02 -1.4117e-02 -1.0517e-02" rpy="0 0 0"/>
      <mass value="1.666555"/>
      <inertia ixx="1.9640e-03" ixy="1.0900e-04" ixz="-1.1580e-03"
               iyy="4.3540e-03" iyz="3.4100e-04" izz="5.4330e-03"/>
    </inertial>
  </link>
  <link name="panda_link7">
    <visual>
      <geometry>
        <mesh filename="meshes/panda/link7.stl"/>
      </geometry>
    </visual>
    <inertial>
      <origin xyz="1.0517e-02 -4.252e-03 6.1597e-02" rpy="0 0 0"/>
      <mass value="7.35522e-01"/>
      <inertia ixx="1.2516e-02" ixy="-4.2800e-04" ixz="-1.1960e-03"
               iyy="1.0027e-02" iyz="-7.4100e-04" izz="4.8150e-03"/>
    </inertial>
  </link>
  <link name="panda_link8"/>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
  </joint>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
  </joint>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.61"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
</robot>
