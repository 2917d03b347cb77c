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
//
// Instead of `subsystems`, a file may name a rule that derives them from the kinematic tree and
// the contacts (model/limbs.hpp: legs grouped by where their feet are, the other joints an arm):
//
//   robot: solo12
//   auto: front_hind        # front_hind | left_right | per_leg | front_hind_arm (| left_right_arm | per_leg_arm)

#include <string>
#include <vector>

#include "model/robot_description.hpp"
#include "subsystem_solver/subsystem.hpp"

namespace splitmpc::ocp {

/// Loads the partition file `path` for `robot`. Throws splitmpc::ConfigError naming the file, the
/// key (e.g. "subsystems[1].joints[2]"), the value and the expectation for: an unreadable or
/// unparsable file, unknown or missing keys, a partition for another robot, an empty or repeated
/// subsystem name, an empty joint list, an unknown joint or contact name, a joint or contact in two
/// subsystems (overlap), a joint or contact in none (gap); both or neither of `subsystems` and
/// `auto`, and the rule errors of derivePartition.
std::vector<Subsystem> loadPartition(const std::string& path, const model::RobotDescription& robot);

/// The subsystems of `rule` (model::groupLimbs), in its order. `file` and `field` name where the
/// rule comes from in the error messages (e.g. the partition file and "auto (line 2)", or
/// "--partition" and "auto:RULE"). Throws splitmpc::ConfigError as model::groupLimbs does.
std::vector<Subsystem> derivePartition(const model::RobotDescription& robot, const std::string& rule,
                                       const std::string& file, const std::string& field);

/// One line per subsystem, "  NAME: joints A, B, ...; contacts C, ..." (contacts "none"), for the
/// start-up print.
std::string describePartition(const model::RobotDescription& robot, const std::vector<Subsystem>& partition);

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
