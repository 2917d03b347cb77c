<?xml version="1.0"?>
<!-- splitmpc robot "quadruped": Aliengo-class quadruped. Primitive geometry only.
     Units: m, kg, kg m^2, rad, Nm, rad/s. Frames: x forward, y left, z up.
     Every inertial is about the centre of mass, in the frame given by its origin.
     The quadruped part is identical in quadruped.urdf and quadruped_arm.urdf. -->
<robot name="quadruped">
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
</robot>
