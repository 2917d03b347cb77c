# ANYmal B (ANYbotics) with a 6-DoF Kinova Jaco2 arm (j2s6s200) on the front of the trunk, about
# 36 kg, as published in example-robot-data 6.0.0 (scripts/install-deps installs it). The gripper's
# finger joints are fixed joints in this URDF. Schema: model/robot_description.hpp.
name: anymal_kinova
urdf: package://example-robot-data/robots/anymal_b_simple_description/robots/anymal-kinova.urdf
base_link: base                  # floating base link of the URDF
joints: [LF_HAA, LF_HFE, LF_KFE, RF_HAA, RF_HFE, RF_KFE, LH_HAA, LH_HFE, LH_KFE, RH_HAA, RH_HFE, RH_KFE,
         j2s6s200_joint_1, j2s6s200_joint_2, j2s6s200_joint_3, j2s6s200_joint_4, j2s6s200_joint_5, j2s6s200_joint_6]
contacts:                        # point feet, in the order of the contact forces
  # The URDF's foot is a sphere of radius 0.031 m whose centre is 0.02325 m up the shank from the
  # FOOT frame; the schema puts the sphere's centre at a link, so the sphere here is centred at FOOT.
  - {name: LF, frame: LF_FOOT, radius: 0.031}
  - {name: RF, frame: RF_FOOT, radius: 0.031}
  - {name: LH, frame: LH_FOOT, radius: 0.031}
  - {name: RH, frame: RH_FOOT, radius: 0.031}
end_effectors:
  - {name: ee, frame: j2s6s200_end_effector}   # between the fingers, 0.16 m beyond the wrist
limits: {}                       # joint limits come from the URDF <limit> tags
locked_joints: {}                # every moving joint of the URDF is in `joints`
nominal:
  # The package's SRDF "standing_with_arm_up" posture; base height = the lowest foot centre below
  # the base origin plus the foot radius (test/simulator/test_robots.cpp checks it).
  base_height: 0.510198          # m, base origin above the ground
  posture: {LF_HAA: -0.1, LF_HFE: 0.7, LF_KFE: -1.0,
            RF_HAA: 0.1, RF_HFE: 0.7, RF_KFE: -1.0,
            LH_HAA: -0.1, LH_HFE: -0.7, LH_KFE: 1.0,
            RH_HAA: 0.1, RH_HFE: -0.7, RH_KFE: 1.0,
            j2s6s200_joint_1: 4.71238898038469, j2s6s200_joint_2: 3.665191429188092,
            j2s6s200_joint_3: 1.0471975511965976, j2s6s200_joint_4: 0.0,
            j2s6s200_joint_5: 2.0943951023931953, j2s6s200_joint_6: 0.0}
tuning:
  # config/ocp.yaml's 0.1 lets the MPC plan leg and arm motions this robot's MuJoCo model cannot
  # follow: from the first swing (0.14 s) every warm solve is rejected and the robot holds the safe
  # stand. 1.0 trots it centralized with the end-effector spiral (docs/log.md, 2026-12-21 evening).
  joint_velocity_weight: 1.0     # s^2/rad^2, replaces config/ocp.yaml's weights.joint_velocity
  # Distributed with config/admm.yaml's share weight 100 its consensus is marginal standing still
  # (residual 0.62) and in the trot the MPC holds the safe stand (0.04 m/s); with 20 it stands
  # stable (0.011) and trots with the spiral, though with a residual of about 1.2 and some falls
  # in the push trials (docs/log.md, 2026-12-21 evening).
  share_weight: 20.0             # replaces config/admm.yaml's share_weight
