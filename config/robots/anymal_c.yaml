# ANYmal C (ANYbotics, about 52 kg) as published in example-robot-data 6.0.0 (scripts/install-deps
# installs it): massless camera and sensor frames on fixed joints fold into the trunk.
# Schema: model/robot_description.hpp.
name: anymal_c
urdf: package://example-robot-data/robots/anymal_c_simple_description/urdf/anymal.urdf
base_link: base                  # floating base link of the URDF
joints: [LF_HAA, LF_HFE, LF_KFE, RF_HAA, RF_HFE, RF_KFE, LH_HAA, LH_HFE, LH_KFE, RH_HAA, RH_HFE, RH_KFE]
contacts:                        # point feet, in the order of the contact forces
  # The URDF's foot is a sphere of radius 0.03 m whose centre is 0.0225 m up the shank from the FOOT
  # frame; the schema puts the sphere's centre at a link, so the sphere here is centred at FOOT (the
  # foot reaches 0.0225 m further along the shank than the vendor's collision sphere).
  - {name: LF, frame: LF_FOOT, radius: 0.03}
  - {name: RF, frame: RF_FOOT, radius: 0.03}
  - {name: LH, frame: LH_FOOT, radius: 0.03}
  - {name: RH, frame: RH_FOOT, radius: 0.03}
end_effectors: []
limits: {}                       # joint limits come from the URDF <limit> tags (80 Nm, 7.5 rad/s)
locked_joints: {}                # every moving joint of the URDF is in `joints`
nominal:
  # The package's SRDF "standing" posture; base height = the lowest foot centre below the base
  # origin plus the foot radius (test/simulator/test_robots.cpp checks that the feet touch the floor).
  base_height: 0.561975          # m, base origin above the ground
  posture: {LF_HAA: -0.1, LF_HFE: 0.7, LF_KFE: -1.0,
            RF_HAA: 0.1, RF_HFE: 0.7, RF_KFE: -1.0,
            LH_HAA: -0.1, LH_HFE: -0.7, LH_KFE: 1.0,
            RH_HAA: 0.1, RH_HFE: -0.7, RH_KFE: 1.0}
tuning:
  # With config/admm.yaml's 100 the distributed MPC's consensus is unstable for this robot: standing
  # still without pushes, the residual doubles every cycle from the eighth (0.005 to 0.73 in six
  # cycles) and the local solves are rejected; it stays at 0.005 with 0.5 and 2 (0.29 with 5).
  # The quadruped and solo12 stand stable with 3000 (docs/log.md, 2026-12-21 evening).
  share_weight: 0.5              # replaces config/admm.yaml's share_weight
