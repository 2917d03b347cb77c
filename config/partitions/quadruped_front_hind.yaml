# Partition of a robot into ADMM subsystems (subsystem_solver/partition.hpp, loadPartition).
# Schema:
#   robot: <name of config/robots/<name>.yaml>      the partition is refused for another robot
#   subsystems:                                      one local OCP each, in this order
#     - {name: <unique>, joints: [<joint>, ...], contacts: [<contact>, ...]}
# Every joint and every contact of the robot belongs to exactly one subsystem (no overlap, no gap);
# a subsystem owns at least one joint; contacts may be empty (e.g. an arm). Names as in the robot YAML.
#   mpc: {admm_iterations: K, ipopt_iterations: M}  optional: the closed-loop MPC's iterations per cycle
#                                                    (default 1 ADMM iteration, admm.yaml's ipopt_iterations)
robot: quadruped
subsystems:
  - {name: front, joints: [LF_HAA, LF_HFE, LF_KFE, RF_HAA, RF_HFE, RF_KFE], contacts: [LF, RF]}
  - {name: hind, joints: [LH_HAA, LH_HFE, LH_KFE, RH_HAA, RH_HFE, RH_KFE], contacts: [LH, RH]}
# Closed loop: 1 ADMM iteration of 2 Ipopt iterations per MPC cycle, the real-time budget on 2 cores
# (100 seeded push trials stand as with 3: docs/log.md, 2026-12-20, late night).
mpc: {admm_iterations: 1, ipopt_iterations: 2}
