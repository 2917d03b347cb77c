# Partition of a robot into ADMM subsystems (ocp/partition.hpp, loadPartition).
# Schema:
#   robot: <name of config/robots/<name>.yaml>      the partition is refused for another robot
#   subsystems:                                      one local OCP each, in this order
#     - {name: <unique>, joints: [<joint>, ...], contacts: [<contact>, ...]}
# Every joint and every contact of the robot belongs to exactly one subsystem (no overlap, no gap);
# a subsystem owns at least one joint; contacts may be empty (e.g. an arm). Names as in the robot YAML.
robot: quadruped
subsystems:
  - {name: LF, joints: [LF_HAA, LF_HFE, LF_KFE], contacts: [LF]}
  - {name: RF, joints: [RF_HAA, RF_HFE, RF_KFE], contacts: [RF]}
  - {name: LH, joints: [LH_HAA, LH_HFE, LH_KFE], contacts: [LH]}
  - {name: RH, joints: [RH_HAA, RH_HFE, RH_KFE], contacts: [RH]}
