# Vendor-style test robot for the model tests (see vendor.urdf): massless sensor frames, a fixed
# payload chain, a continuous lidar joint, gripper fingers locked at a position.
name: vendor
urdf: vendor.urdf
base_link: trunk
joints: [LF_hip, LF_knee, RF_hip, RF_knee, LH_hip, LH_knee, RH_hip, RH_knee, arm_yaw, lidar_spin]
locked_joints: {finger_right_joint: 0.4, finger_left_joint: 0.02}   # rad, m
contacts:
  - {name: LF, frame: LF_foot, radius: 0.02}
  - {name: RF, frame: RF_foot, radius: 0.02}
  - {name: LH, frame: LH_foot, radius: 0.02}
  - {name: RH, frame: RH_foot, radius: 0.02}
end_effectors: [{name: ee, frame: arm_ee}, {name: camera, frame: camera_optical}]
limits: {}
nominal:
  base_height: 0.3
  posture: {LF_hip: 0.3, LF_knee: -0.8, RF_hip: 0.3, RF_knee: -0.8, LH_hip: 0.3, LH_knee: -0.8,
            RH_hip: 0.3, RH_knee: -0.8, arm_yaw: 0.0, lidar_spin: 10.0}
