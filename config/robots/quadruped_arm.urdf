<?xml version="1.0"?>
<!-- splitmpc robot "quadruped_arm": Aliengo-class quadruped with a 6-DoF arm on the trunk. Primitive geometry only.
     Units: m, kg, kg m^2, rad, Nm, rad/s. Frames: x forward, y left, z up.
     Every inertial is about the centre of mass, in the frame given by its origin.
     The quadruped part is identical in quadruped.urdf and quadruped_arm.urdf. -->
<robot name="quadruped_arm">
  <!-- trunk: 9.0 kg (shell 8.0 kg + battery 1.0 kg) -->
  <link name="trunk">
    <inertial>
      <origin xyz="0.00777777778 0.00388888889 -0.00111111111" rpy="0 0 0"/>
      <mass value="9"/>
      <inertia ixx="0.0249111111" ixy="-0.00217777778" ixz="0.000622222222" iyy="0.255977778" iyz="0.000311111111" izz="0.264311111"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.647 0.15 0.112"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.647 0.15 0.112"/></geometry>
    </collision>
  </link>

  <!-- ======== leg LF ======== -->
  <joint name="LF_HAA" type="revolute">
    <parent link="trunk"/>
    <child link="LF_hip"/>
    <origin xyz="0.2399 0.051 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2217" upper="1.2217" effort="44" velocity="20"/>
  </joint>
  <link name="LF_hip">
    <inertial>
      <origin xyz="-0.0138693467 0.0328643216 0" rpy="0 0 0"/>
      <mass value="1.99"/>
      <inertia ixx="0.00197099837" ixy="-0.000631055276" ixz="0" iyy="0.00293035603" iyz="0" izz="0.0027899544"/>
    </inertial>
    <visual>
      <origin xyz="0 0.045 0" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.046" length="0.045"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.045 0" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.046" length="0.045"/></geometry>
    </collision>
  </link>
  <joint name="LF_HFE" type="revolute">
    <parent link="LF_hip"/>
    <child link="LF_thigh"/>
    <origin xyz="0 0.083 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="3.927" effort="44" velocity="20"/>
  </joint>
  <link name="LF_thigh">
    <inertial>
      <origin xyz="-0.003046875 -0.005859375 -0.07921875" rpy="0 0 0"/>
      <mass value="0.64"/>
      <inertia ixx="0.00432094922" ixy="1.14257812e-05" ixz="-9.90234375e-05" iyy="0.00438066797" iyz="0.000297070313" izz="0.000206398438"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><box size="0.03 0.025 0.25"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><box size="0.03 0.025 0.25"/></geometry>
    </collision>
  </link>
  <joint name="LF_KFE" type="revolute">
    <parent link="LF_thigh"/>
    <child link="LF_calf"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.775" upper="-0.611" effort="55" velocity="15.89"/>
  </joint>
  <link name="LF_calf">
    <inertial>
      <origin xyz="0.00353333333 0 -0.101666667" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000911994167" ixy="0" ixz="-7.33333333e-06" iyy="0.0009161115" iyz="0" izz="1.3439e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.25"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.25"/></geometry>
    </collision>
  </link>
  <joint name="LF_foot_fixed" type="fixed">
    <parent link="LF_calf"/>
    <child link="LF_foot"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
  <!-- LF foot: origin = centre of the contact sphere -->
  <link name="LF_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.6854e-05" ixy="0" ixz="0" iyy="1.6854e-05" iyz="0" izz="1.6854e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>
    </collision>
  </link>

  <!-- ======== leg RF ======== -->
  <joint name="RF_HAA" type="revolute">
    <parent link="trunk"/>
    <child link="RF_hip"/>
    <origin xyz="0.2399 -0.051 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2217" upper="1.2217" effort="44" velocity="20"/>
  </joint>
  <link name="RF_hip">
    <inertial>
      <origin xyz="-0.0138693467 -0.0328643216 0" rpy="0 0 0"/>
      <mass value="1.99"/>
      <inertia ixx="0.00197099837" ixy="0.000631055276" ixz="0" iyy="0.00293035603" iyz="0" izz="0.0027899544"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.045 0" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.046" length="0.045"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 -0.045 0" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.046" length="0.045"/></geometry>
    </collision>
  </link>
  <joint name="RF_HFE" type="revolute">
    <parent link="RF_hip"/>
    <child link="RF_thigh"/>
    <origin xyz="0 -0.083 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="3.927" effort="44" velocity="20"/>
  </joint>
  <link name="RF_thigh">
    <inertial>
      <origin xyz="-0.003046875 0.005859375 -0.07921875" rpy="0 0 0"/>
      <mass value="0.64"/>
      <inertia ixx="0.00432094922" ixy="-1.14257812e-05" ixz="-9.90234375e-05" iyy="0.00438066797" iyz="-0.000297070313" izz="0.000206398438"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><box size="0.03 0.025 0.25"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><box size="0.03 0.025 0.25"/></geometry>
    </collision>
  </link>
  <joint name="RF_KFE" type="revolute">
    <parent link="RF_thigh"/>
    <child link="RF_calf"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.775" upper="-0.611" effort="55" velocity="15.89"/>
  </joint>
  <link name="RF_calf">
    <inertial>
      <origin xyz="0.00353333333 0 -0.101666667" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000911994167" ixy="0" ixz="-7.33333333e-06" iyy="0.0009161115" iyz="0" izz="1.3439e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.25"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.25"/></geometry>
    </collision>
  </link>
  <joint name="RF_foot_fixed" type="fixed">
    <parent link="RF_calf"/>
    <child link="RF_foot"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
  <!-- RF foot: origin = centre of the contact sphere -->
  <link name="RF_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.6854e-05" ixy="0" ixz="0" iyy="1.6854e-05" iyz="0" izz="1.6854e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>
    </collision>
  </link>

  <!-- ======== leg LH ======== -->
  <joint name="LH_HAA" type="revolute">
    <parent link="trunk"/>
    <child link="LH_hip"/>
    <origin xyz="-0.2399 0.051 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2217" upper="1.2217" effort="44" velocity="20"/>
  </joint>
  <link name="LH_hip">
    <inertial>
      <origin xyz="0.0138693467 0.0328643216 0" rpy="0 0 0"/>
      <mass value="1.99"/>
      <inertia ixx="0.00197099837" ixy="0.000631055276" ixz="0" iyy="0.00293035603" iyz="0" izz="0.0027899544"/>
    </inertial>
    <visual>
      <origin xyz="0 0.045 0" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.046" length="0.045"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.045 0" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.046" length="0.045"/></geometry>
    </collision>
  </link>
  <joint name="LH_HFE" type="revolute">
    <parent link="LH_hip"/>
    <child link="LH_thigh"/>
    <origin xyz="0 0.083 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="3.927" effort="44" velocity="20"/>
  </joint>
  <link name="LH_thigh">
    <inertial>
      <origin xyz="-0.003046875 -0.005859375 -0.07921875" rpy="0 0 0"/>
      <mass value="0.64"/>
      <inertia ixx="0.00432094922" ixy="1.14257812e-05" ixz="-9.90234375e-05" iyy="0.00438066797" iyz="0.000297070313" izz="0.000206398438"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><box size="0.03 0.025 0.25"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><box size="0.03 0.025 0.25"/></geometry>
    </collision>
  </link>
  <joint name="LH_KFE" type="revolute">
    <parent link="LH_thigh"/>
    <child link="LH_calf"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.775" upper="-0.611" effort="55" velocity="15.89"/>
  </joint>
  <link name="LH_calf">
    <inertial>
      <origin xyz="0.00353333333 0 -0.101666667" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000911994167" ixy="0" ixz="-7.33333333e-06" iyy="0.0009161115" iyz="0" izz="1.3439e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.25"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.25"/></geometry>
    </collision>
  </link>
  <joint name="LH_foot_fixed" type="fixed">
    <parent link="LH_calf"/>
    <child link="LH_foot"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
  <!-- LH foot: origin = centre of the contact sphere -->
  <link name="LH_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.6854e-05" ixy="0" ixz="0" iyy="1.6854e-05" iyz="0" izz="1.6854e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>
    </collision>
  </link>

  <!-- ======== leg RH ======== -->
  <joint name="RH_HAA" type="revolute">
    <parent link="trunk"/>
    <child link="RH_hip"/>
    <origin xyz="-0.2399 -0.051 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2217" upper="1.2217" effort="44" velocity="20"/>
  </joint>
  <link name="RH_hip">
    <inertial>
      <origin xyz="0.0138693467 -0.0328643216 0" rpy="0 0 0"/>
      <mass value="1.99"/>
      <inertia ixx="0.00197099837" ixy="-0.000631055276" ixz="0" iyy="0.00293035603" iyz="0" izz="0.0027899544"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.045 0" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.046" length="0.045"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 -0.045 0" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.046" length="0.045"/></geometry>
    </collision>
  </link>
  <joint name="RH_HFE" type="revolute">
    <parent link="RH_hip"/>
    <child link="RH_thigh"/>
    <origin xyz="0 -0.083 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="3.927" effort="44" velocity="20"/>
  </joint>
  <link name="RH_thigh">
    <inertial>
      <origin xyz="-0.003046875 0.005859375 -0.07921875" rpy="0 0 0"/>
      <mass value="0.64"/>
      <inertia ixx="0.00432094922" ixy="-1.14257812e-05" ixz="-9.90234375e-05" iyy="0.00438066797" iyz="-0.000297070313" izz="0.000206398438"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><box size="0.03 0.025 0.25"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><box size="0.03 0.025 0.25"/></geometry>
    </collision>
  </link>
  <joint name="RH_KFE" type="revolute">
    <parent link="RH_thigh"/>
    <child link="RH_calf"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.775" upper="-0.611" effort="55" velocity="15.89"/>
  </joint>
  <link name="RH_calf">
    <inertial>
      <origin xyz="0.00353333333 0 -0.101666667" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000911994167" ixy="0" ixz="-7.33333333e-06" iyy="0.0009161115" iyz="0" izz="1.3439e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.25"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.25"/></geometry>
    </collision>
  </link>
  <joint name="RH_foot_fixed" type="fixed">
    <parent link="RH_calf"/>
    <child link="RH_foot"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
  <!-- RH foot: origin = centre of the contact sphere -->
  <link name="RH_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.6854e-05" ixy="0" ixz="0" iyy="1.6854e-05" iyz="0" izz="1.6854e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>
    </collision>
  </link>

  <!-- ======== arm: 6 DoF, mounted on top of the trunk ======== -->
  <joint name="arm_mount_fixed" type="fixed">
    <parent link="trunk"/>
    <child link="arm_mount"/>
    <origin xyz="0.12 0 0.056" rpy="0 0 0"/>
  </joint>
  <!-- mounting plate, folded into the trunk -->
  <link name="arm_mount">
    <inertial>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000317916667" ixy="0" ixz="0" iyy="0.000317916667" iyz="0" izz="0.000583333333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><box size="0.1 0.1 0.03"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><box size="0.1 0.1 0.03"/></geometry>
    </collision>
  </link>
  <joint name="arm_j1" type="revolute">
    <parent link="arm_mount"/>
    <child link="arm_link1"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="20" velocity="3.14"/>
  </joint>
  <!-- shoulder housing (yaw) -->
  <link name="arm_link1">
    <inertial>
      <origin xyz="0 0.00545454545 0.0495454545" rpy="0 0 0"/>
      <mass value="0.55"/>
      <inertia ixx="0.000664356061" ixy="0" ixz="0" iyy="0.000669469697" iyz="-7.63636364e-05" izz="0.000519886364"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="arm_j2" type="revolute">
    <parent link="arm_link1"/>
    <child link="arm_link2"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.9" upper="1.9" effort="30" velocity="3.14"/>
  </joint>
  <!-- upper arm, 0.28 m (inertia in its principal axes) -->
  <link name="arm_link2">
    <inertial>
      <origin xyz="0.00411764706 0.00176470588 0.107058824" rpy="-0.024587691 0.008641289 -0.08341982"/>
      <mass value="0.85"/>
      <inertia ixx="0.0111760042" ixy="0" ixz="0" iyy="0.0112836936" iyz="0" izz="0.000374395342"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.28"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.28"/></geometry>
    </collision>
  </link>
  <joint name="arm_j3" type="revolute">
    <parent link="arm_link2"/>
    <child link="arm_link3"/>
    <origin xyz="0 0 0.28" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="25" velocity="3.14"/>
  </joint>
  <!-- elbow -->
  <link name="arm_link3">
    <inertial>
      <origin xyz="0 0 0.0171428571" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.00018453869" ixy="0" ixz="0" iyy="0.000227767857" iyz="0" izz="0.000154895833"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="arm_j4" type="revolute">
    <parent link="arm_link3"/>
    <child link="arm_link4"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="10" velocity="6.28"/>
  </joint>
  <!-- forearm, 0.20 m (inertia in its principal axes) -->
  <link name="arm_link4">
    <inertial>
      <origin xyz="0.00355555556 0.00277777778 0.134444444" rpy="0.027841179 0.052235797 -0.062439663"/>
      <mass value="0.45"/>
      <inertia ixx="0.00187893417" ixy="0" ixz="0" iyy="0.00190530476" iyz="0" izz="0.000109594404"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.2"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="arm_j5" type="revolute">
    <parent link="arm_link4"/>
    <child link="arm_link5"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.9" upper="1.9" effort="8" velocity="6.28"/>
  </joint>
  <!-- wrist -->
  <link name="arm_link5">
    <inertial>
      <origin xyz="0 0 0.028" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.00011305" ixy="0" ixz="0" iyy="9.955e-05" iyz="0" izz="9.9e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.04 0.05 0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.04 0.05 0.05"/></geometry>
    </collision>
  </link>
  <joint name="arm_j6" type="revolute">
    <parent link="arm_link5"/>
    <child link="arm_link6"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="5" velocity="6.28"/>
  </joint>
  <!-- flange and gripper stub -->
  <link name="arm_link6">
    <inertial>
      <origin xyz="0.0016 0 0.02" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="6.96666667e-05" ixy="0" ixz="-4.8e-06" iyy="7.84346667e-05" iyz="0" izz="6.81013333e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="arm_ee_fixed" type="fixed">
    <parent link="arm_link6"/>
    <child link="arm_ee"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>
  <!-- end-effector frame (tool centre point), massless -->
  <link name="arm_ee"/>
</robot>
