<?xml version="1.0"?>
<!-- A vendor-style test robot for the model tests (written for splitmpc): a floating trunk, four
     2-joint legs, a massless IMU frame (mass 0, zero inertia) and a massless camera chain on fixed
     joints, a fixed chain of two massive payload links, a continuous joint (spinning lidar), an arm
     whose two gripper fingers (one revolute, one prismatic) the YAML locks, and package:// meshes
     that do not exist anywhere. -->
<robot name="vendor">
  <link name="trunk">
    <visual>
      <geometry><mesh filename="package://vendor_description/meshes/trunk.dae" scale="1 1 1"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://vendor_description/meshes/trunk_collision.stl"/></geometry>
    </collision>
    <collision>
      <geometry><box size="0.5 0.3 0.1"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.04" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.08"/>
    </inertial>
  </link>

  <!-- Sensor frames: massless, inertia-free, on fixed joints. -->
  <link name="imu_link">
    <inertial>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="imu_joint" type="fixed">
    <parent link="trunk"/>
    <child link="imu_link"/>
    <origin xyz="0.05 0 0.02" rpy="0 0 0.5"/>
  </joint>
  <link name="camera_mount"/>
  <joint name="camera_mount_joint" type="fixed">
    <parent link="trunk"/>
    <child link="camera_mount"/>
    <origin xyz="0.25 0 0.05" rpy="0 0.2 0"/>
  </joint>
  <link name="camera_optical">
    <inertial>
      <mass value="0.0"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="camera_optical_joint" type="fixed">
    <parent link="camera_mount"/>
    <child link="camera_optical"/>
    <origin xyz="0.01 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>

  <!-- Fixed chain of two massive links, composed onto the trunk. -->
  <link name="payload_a">
    <inertial>
      <origin xyz="0.02 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.003"/>
    </inertial>
  </link>
  <joint name="payload_mount" type="fixed">
    <parent link="trunk"/>
    <child link="payload_a"/>
    <origin xyz="-0.1 0 0.05" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="payload_b">
    <inertial>
      <origin xyz="0 0.01 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0006"/>
    </inertial>
  </link>
  <joint name="payload_stack" type="fixed">
    <parent link="payload_a"/>
    <child link="payload_b"/>
    <origin xyz="0 0 0.04" rpy="1.5707963267948966 0 0"/>
  </joint>

  <link name="LF_thigh">
    <visual>
      <geometry><mesh filename="package://vendor_description/meshes/thigh.dae"/></geometry>
    </visual>
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.8"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="LF_hip" type="revolute">
    <parent link="trunk"/>
    <child link="LF_thigh"/>
    <origin xyz="0.2 0.1 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="30" velocity="20"/>
  </joint>
  <link name="LF_shank">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.3"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="LF_knee" type="revolute">
    <parent link="LF_thigh"/>
    <child link="LF_shank"/>
    <origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="-0.1" effort="30" velocity="20"/>
  </joint>
  <link name="LF_foot"/>
  <joint name="LF_foot_joint" type="fixed">
    <parent link="LF_shank"/>
    <child link="LF_foot"/>
    <origin xyz="0 0 -0.2"/>
  </joint>

  <link name="RF_thigh">
    <visual>
      <geometry><mesh filename="package://vendor_description/meshes/thigh.dae"/></geometry>
    </visual>
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.8"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="RF_hip" type="revolute">
    <parent link="trunk"/>
    <child link="RF_thigh"/>
    <origin xyz="0.2 -0.1 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="30" velocity="20"/>
  </joint>
  <link name="RF_shank">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.3"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="RF_knee" type="revolute">
    <parent link="RF_thigh"/>
    <child link="RF_shank"/>
    <origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="-0.1" effort="30" velocity="20"/>
  </joint>
  <link name="RF_foot"/>
  <joint name="RF_foot_joint" type="fixed">
    <parent link="RF_shank"/>
    <child link="RF_foot"/>
    <origin xyz="0 0 -0.2"/>
  </joint>

  <link name="LH_thigh">
    <visual>
      <geometry><mesh filename="package://vendor_description/meshes/thigh.dae"/></geometry>
    </visual>
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.8"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="LH_hip" type="revolute">
    <parent link="trunk"/>
    <child link="LH_thigh"/>
    <origin xyz="-0.2 0.1 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="30" velocity="20"/>
  </joint>
  <link name="LH_shank">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.3"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="LH_knee" type="revolute">
    <parent link="LH_thigh"/>
    <child link="LH_shank"/>
    <origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="-0.1" effort="30" velocity="20"/>
  </joint>
  <link name="LH_foot"/>
  <joint name="LH_foot_joint" type="fixed">
    <parent link="LH_shank"/>
    <child link="LH_foot"/>
    <origin xyz="0 0 -0.2"/>
  </joint>

  <link name="RH_thigh">
    <visual>
      <geometry><mesh filename="package://vendor_description/meshes/thigh.dae"/></geometry>
    </visual>
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.8"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="RH_hip" type="revolute">
    <parent link="trunk"/>
    <child link="RH_thigh"/>
    <origin xyz="-0.2 -0.1 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="30" velocity="20"/>
  </joint>
  <link name="RH_shank">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.3"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="RH_knee" type="revolute">
    <parent link="RH_thigh"/>
    <child link="RH_shank"/>
    <origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="-0.1" effort="30" velocity="20"/>
  </joint>
  <link name="RH_foot"/>
  <joint name="RH_foot_joint" type="fixed">
    <parent link="RH_shank"/>
    <child link="RH_foot"/>
    <origin xyz="0 0 -0.2"/>
  </joint>

  <!-- Spinning lidar: a continuous joint (no position limits). -->
  <link name="lidar">
    <inertial>
      <origin xyz="0 0 0.02"/>
      <mass value="0.4"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="lidar_spin" type="continuous">
    <parent link="trunk"/>
    <child link="lidar"/>
    <origin xyz="0.15 0 0.08"/>
    <axis xyz="0 0 1"/>
    <limit effort="2" velocity="30"/>
  </joint>

  <!-- Arm with a two-finger gripper the YAML locks. -->
  <link name="arm_link">
    <visual>
      <geometry><mesh filename="package://vendor_description/meshes/arm.stl"/></geometry>
    </visual>
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0.1 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="arm_yaw" type="revolute">
    <parent link="trunk"/>
    <child link="arm_link"/>
    <origin xyz="0.1 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="20" velocity="10"/>
  </joint>
  <link name="finger_right">
    <inertial>
      <origin xyz="0.03 0.005 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.00001" ixy="0.000002" ixz="0" iyy="0.00003" iyz="0" izz="0.00003"/>
    </inertial>
  </link>
  <joint name="finger_right_joint" type="revolute">
    <parent link="arm_link"/>
    <child link="finger_right"/>
    <origin xyz="0.2 -0.01 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.8" effort="5" velocity="2"/>
  </joint>
  <link name="finger_left">
    <inertial>
      <origin xyz="0.03 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00002" iyz="0" izz="0.00002"/>
    </inertial>
  </link>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="arm_link"/>
    <child link="finger_left"/>
    <origin xyz="0.2 0.01 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
  </joint>
  <link name="arm_ee"/>
  <joint name="arm_ee_joint" type="fixed">
    <parent link="arm_link"/>
    <child link="arm_ee"/>
    <origin xyz="0.25 0 0"/>
  </joint>
</robot>
