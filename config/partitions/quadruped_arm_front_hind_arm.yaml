# Partition of a robot into ADMM subsystems (ocp/partition.hpp, loadPartition).
# Schema:
#   robot: <name of config/robots/<name>.yaml>      the partition is refused for another robot
#   subsystems:                                      one local OCP each, in this order
#     - {name: <unique>, joints: [<joint>, ...], contacts: [<contact>, ...]}
# Every joint and every contact of the robot belongs to exactly one subsystem (no overlap, no gap);
# a subsystem owns at least one joint; contacts may be empty (e.g. an arm). Names as in the robot YAML.
robot: quadruped_arm
subsystems:
  - {name: front, joints: [LF_HAA, LF_HFE, LF_KFE, RF_HAA, RF_HFE, RF_KFE], contacts: [LF, RF]}
  - {name: hind, joints: [LH_HAA, LH_HFE, LH_KFE, RH_HAA, RH_HFE, RH_KFE], contacts: [LH, RH]}
  - {name: arm, joints: [arm_j1, arm_j2, arm_j3, arm_j4, arm_j5, arm_j6], contacts: []}
