#pragma once
// A partition of the robot into ADMM subsystems, declared in YAML (config/partitions/*.yaml):
//
//   robot: quadruped
//   subsystems:
//     - {name: front, joints: [LF_HAA, ...], contacts: [LF, RF]}
//     - {name: hind,  joints: [LH_HAA, ...], contacts: [LH, RH]}
//
// Every joint and contact of the robot belongs to exactly one subsystem; a subsystem owns at least
// one joint; contacts may be empty. The order of `subsystems` is the order of the ADMM iterates.
// Optional, for the closed-loop MPC over this partition (coordinator):
//
//   mpc: {admm_iterations: 2, ipopt_iterations: 2}
//
// ADMM iterations per MPC cycle and Ipopt iterations per local solve (the latter overrides
// config/admm.yaml's ipopt_iterations); loadCycleBudget.

#include <string>
#include <vector>

#include "model/robot_description.hpp"
#include "subsystem_solver/subsystem.hpp"

namespace splitmpc::ocp {

/// Loads the partition file `path` for `robot`. Throws splitmpc::ConfigError naming the file, the
/// key (e.g. "subsystems[1].joints[2]"), the value and the expectation for: an unreadable or
/// unparsable file, unknown or missing keys, a partition for another robot, an empty or repeated
/// subsystem name, an empty joint list, an unknown joint or contact name, a joint or contact in two
/// subsystems (overlap), a joint or contact in none (gap).
std::vector<Subsystem> loadPartition(const std::string& path, const model::RobotDescription& robot);

/// Per-cycle iteration budget of the closed-loop MPC over a partition (the file's `mpc` key).
/// 0: not set (the coordinator's default of 1 ADMM iteration per cycle; admm.yaml's
/// ipopt_iterations).
struct CycleBudget {
  int admm_iterations = 0;   ///< ADMM iterations per MPC cycle, 1..20 when set
  int ipopt_iterations = 0;  ///< Ipopt iterations per local solve, 1..100 when set
};

/// Reads the optional `mpc` key of the partition file `path` (the rest is loadPartition's). Throws
/// splitmpc::ConfigError naming the file, key and value for an unreadable file, an `mpc` that is
/// not a mapping, unknown keys, and values that are not integers in range.
CycleBudget loadCycleBudget(const std::string& path);

/// Path of config/partitions/<name>.yaml in the source tree (set at build time).
std::string partitionPath(const std::string& name);

}  // namespace splitmpc::ocp
