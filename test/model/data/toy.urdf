<?xml version="1.0"?>
<!-- A small branched test robot: floating trunk, two 2-joint legs with point feet, one 1-joint arm
     with an end-effector frame, a massive link on a fixed joint (folded into the trunk), rotated
     joint origins and a non-axis-aligned joint axis. Used by the model tests only. -->
<robot name="toy">
  <link name="trunk">
    <inertial>
      <origin xyz="0.01 -0.02 0.005" rpy="0.1 0 0.2"/>
      <mass value="5.0"/>
      <inertia ixx="0.05" ixy="0.001" ixz="-0.002" iyy="0.08" iyz="0.0005" izz="0.1"/>
    </inertial>
  </link>
  <link name="battery">
    <inertial>
      <origin xyz="0 0 0.02"/>
      <mass value="1.2"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <joint name="battery_mount" type="fixed">
    <parent link="trunk"/>
    <child link="battery"/>
    <origin xyz="-0.05 0 0.04" rpy="0 0 0.3"/>
  </joint>

  <link name="L_thigh">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="1.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <joint name="L_hip" type="revolute">
    <parent link="trunk"/>
    <child link="L_thigh"/>
    <origin xyz="0.2 0.1 0" rpy="0.05 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="30" velocity="20"/>
  </joint>
  <link name="L_shank">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0.1 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <joint name="L_knee" type="revolute">
    <parent link="L_thigh"/>
    <child link="L_shank"/>
    <origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="-0.1" effort="30" velocity="20"/>
  </joint>
  <link name="L_foot"/>
  <joint name="L_foot_fixed" type="fixed">
    <parent link="L_shank"/>
    <child link="L_foot"/>
    <origin xyz="0 0 -0.2"/>
  </joint>

  <link name="R_thigh">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="1.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <joint name="R_hip" type="revolute">
    <parent link="trunk"/>
    <child link="R_thigh"/>
    <origin xyz="0.2 -0.1 0" rpy="-0.05 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="30" velocity="20"/>
  </joint>
  <link name="R_shank">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.4"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <joint name="R_knee" type="revolute">
    <parent link="R_thigh"/>
    <child link="R_shank"/>
    <origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="-0.1" effort="30" velocity="20"/>
  </joint>
  <link name="R_foot"/>
  <joint name="R_foot_fixed" type="fixed">
    <parent link="R_shank"/>
    <child link="R_foot"/>
    <origin xyz="0 0 -0.2"/>
  </joint>

  <link name="arm_link">
    <inertial>
      <origin xyz="0.1 0 0.02"/>
      <mass value="0.6"/>
      <inertia ixx="0.0003" ixy="0.0001" ixz="0" iyy="0.002" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="arm_yaw" type="revolute">
    <parent link="trunk"/>
    <child link="arm_link"/>
    <origin xyz="-0.1 0 0.08" rpy="0 -0.2 0.4"/>
    <axis xyz="0.2 0.3 0.9327379053"/>
    <limit lower="-3.0" upper="3.0" effort="10" velocity="10"/>
  </joint>
  <link name="arm_ee"/>
  <joint name="arm_ee_fixed" type="fixed">
    <parent link="arm_link"/>
    <child link="arm_ee"/>
    <origin xyz="0.25 0 0.01" rpy="0.3 0.2 0.1"/>
  </joint>
</robot>
