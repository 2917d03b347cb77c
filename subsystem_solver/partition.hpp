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

/// Path of config/partitions/<name>.yaml in the source tree (set at build time).
std::string partitionPath(const std::string& name);

}  // namespace splitmpc::ocp
