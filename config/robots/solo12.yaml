# Solo12 (Open Dynamic Robot Initiative, about 2.5 kg, 0.16 m thigh and shank) as published in
# example-robot-data 6.0.0 (scripts/install-deps installs it). Schema: model/robot_description.hpp.
name: solo12
urdf: package://example-robot-data/robots/solo_description/robots/solo12.urdf
base_link: base_link             # floating base link of the URDF
joints: [FL_HAA, FL_HFE, FL_KFE, FR_HAA, FR_HFE, FR_KFE, HL_HAA, HL_HFE, HL_KFE, HR_HAA, HR_HFE, HR_KFE]
contacts:                        # point feet, in the order of the contact forces
  # Names as the gaits know them (gait/gait.hpp: LF, RF, LH, RH); FOOT frame = centre of the
  # URDF's foot mesh, a ball of radius 0.016 m.
  - {name: LF, frame: FL_FOOT, radius: 0.016}
  - {name: RF, frame: FR_FOOT, radius: 0.016}
  - {name: LH, frame: HL_FOOT, radius: 0.016}
  - {name: RH, frame: HR_FOOT, radius: 0.016}
end_effectors: []
# The URDF's <limit> (1000 Nm, 1000 rad/s) are placeholders: the actuators' 2.7 Nm peak torque
# (Grimminger et al., RA-L 2020) and a joint speed the MPC may plan with.
limits:
  FL_HAA: {effort: 2.7, velocity: 20.0}
  FL_HFE: {effort: 2.7, velocity: 20.0}
  FL_KFE: {effort: 2.7, velocity: 20.0}
  FR_HAA: {effort: 2.7, velocity: 20.0}
  FR_HFE: {effort: 2.7, velocity: 20.0}
  FR_KFE: {effort: 2.7, velocity: 20.0}
  HL_HAA: {effort: 2.7, velocity: 20.0}
  HL_HFE: {effort: 2.7, velocity: 20.0}
  HL_KFE: {effort: 2.7, velocity: 20.0}
  HR_HAA: {effort: 2.7, velocity: 20.0}
  HR_HFE: {effort: 2.7, velocity: 20.0}
  HR_KFE: {effort: 2.7, velocity: 20.0}
locked_joints: {}                # every moving joint of the URDF is in `joints`
nominal:
  # Standing: feet straight under the HFE axes (KFE = -2 HFE), knees of the front legs back and of
  # the hind legs forward as in the package's SRDF. Foot centre below the HFE axis:
  # 2 x 0.16 cos(0.8) = 0.222946 m, plus the foot radius 0.016 m.
  base_height: 0.238946          # m, base origin above the ground
  posture: {FL_HAA: 0.0, FL_HFE: 0.8, FL_KFE: -1.6,
            FR_HAA: 0.0, FR_HFE: 0.8, FR_KFE: -1.6,
            HL_HAA: 0.0, HL_HFE: -0.8, HL_KFE: 1.6,
            HR_HAA: 0.0, HR_HFE: -0.8, HR_KFE: 1.6}
