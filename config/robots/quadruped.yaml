# splitmpc robot: 12-DoF Aliengo-class quadruped (about 20.4 kg). Schema: model/robot_description.hpp.
name: quadruped
urdf: quadruped.urdf             # relative to this YAML file
base_link: trunk                 # floating base link of the URDF
joints: [LF_HAA, LF_HFE, LF_KFE, RF_HAA, RF_HFE, RF_KFE, LH_HAA, LH_HFE, LH_KFE, RH_HAA, RH_HFE, RH_KFE]
contacts:                        # point feet, in the order of the contact forces
  - {name: LF, frame: LF_foot, radius: 0.0265}   # frame = centre of the foot sphere; radius m
  - {name: RF, frame: RF_foot, radius: 0.0265}
  - {name: LH, frame: LH_foot, radius: 0.0265}
  - {name: RH, frame: RH_foot, radius: 0.0265}
end_effectors: []
limits: {}                       # joint limits come from the URDF <limit> tags
locked_joints: {}                # {JOINT: rad (m if prismatic)}: URDF joints held at a position;
                                 # every moving URDF joint is in `joints` or here, never both
nominal:
  # Standing: feet straight under the HFE axes. Foot centre below the HFE axis:
  # 0.25 cos(0.78) + 0.25 cos(0.78 - 1.56) = 0.355457 m, plus the foot radius 0.0265 m.
  base_height: 0.381957          # m, base origin above the ground
  posture: {LF_HAA: 0.0, LF_HFE: 0.78, LF_KFE: -1.56,
            RF_HAA: 0.0, RF_HFE: 0.78, RF_KFE: -1.56,
            LH_HAA: 0.0, LH_HFE: 0.78, LH_KFE: -1.56,
            RH_HAA: 0.0, RH_HFE: 0.78, RH_KFE: -1.56}
tuning:                          # the paper's protocol for this robot (model/robot_description.hpp)
  step_frequency: 1.35           # Hz, trot
  step_height: 0.1               # m, swing-foot apex
  push_max_force: 30.0           # N, largest random push on the base
  ipopt_iterations: 1            # per local solve and MPC cycle (distributed), the real-time budget on 2 cores
