# splitmpc robot: the quadruped with a 6-DoF arm on the trunk (about 23.4 kg, arm 3.05 kg incl. its
# mounting plate, 0.62 m from the shoulder pitch axis to the end effector). Schema: model/robot_description.hpp.
name: quadruped_arm
urdf: quadruped_arm.urdf         # relative to this YAML file
base_link: trunk                 # floating base link of the URDF
joints: [LF_HAA, LF_HFE, LF_KFE, RF_HAA, RF_HFE, RF_KFE, LH_HAA, LH_HFE, LH_KFE, RH_HAA, RH_HFE, RH_KFE,
         arm_j1, arm_j2, arm_j3, arm_j4, arm_j5, arm_j6]
contacts:                        # point feet, in the order of the contact forces
  - {name: LF, frame: LF_foot, radius: 0.0265}   # frame = centre of the foot sphere; radius m
  - {name: RF, frame: RF_foot, radius: 0.0265}
  - {name: LH, frame: LH_foot, radius: 0.0265}
  - {name: RH, frame: RH_foot, radius: 0.0265}
end_effectors:
  - {name: ee, frame: arm_ee}
limits: {}                       # joint limits come from the URDF <limit> tags
locked_joints: {}                # {JOINT: rad (m if prismatic)}: URDF joints held at a position;
                                 # every moving URDF joint is in `joints` or here, never both
nominal:
  # Legs as for `quadruped` (feet under the HFE axes); arm folded above the front of the trunk
  # (upper arm leaning back, forearm forward, end effector about 0.35 m above the base origin).
  base_height: 0.381957          # m, base origin above the ground
  posture: {LF_HAA: 0.0, LF_HFE: 0.78, LF_KFE: -1.56,
            RF_HAA: 0.0, RF_HFE: 0.78, RF_KFE: -1.56,
            LH_HAA: 0.0, LH_HFE: 0.78, LH_KFE: -1.56,
            RH_HAA: 0.0, RH_HFE: 0.78, RH_KFE: -1.56,
            arm_j1: 0.0, arm_j2: -0.6, arm_j3: 2.2, arm_j4: 0.0, arm_j5: 0.4, arm_j6: 0.0}
tuning:                          # the paper's protocol for this robot (model/robot_description.hpp)
  step_frequency: 1.35           # Hz, trot
  step_height: 0.1               # m, swing-foot apex
  push_max_force: 30.0           # N, largest random push on the base
  ipopt_iterations: 1            # per local solve and MPC cycle (distributed), the real-time budget on 2 cores
