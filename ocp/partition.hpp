#pragma once
// A partition of the robot into subsystems, declared in YAML (config/partitions/*.yaml):
//
//   robot: quadruped
//   subsystems:
//     - {name: front, joints: [LF_HAA, ...], contacts: [LF, RF]}
//     - {name: hind,  joints: [LH_HAA, ...], contacts: [LH, RH]}
//
// Every joint and contact of the robot belongs to exactly one subsystem; a subsystem owns at least
// one joint; contacts may be empty. The order of `subsystems` is the order of the subsystems everywhere (solvers, iterates, logs).
//
// Instead of `subsystems`, a file may name a rule that derives them from the kinematic tree and
// the contacts (model/limbs.hpp: legs grouped by where their feet are, the other joints an arm):
//
//   robot: solo12
//   auto: front_hind        # front_hind | left_right | per_leg | front_hind_arm (| left_right_arm | per_leg_arm)

#include <string>
#include <vector>

#include "model/robot_description.hpp"
#include "ocp/subsystem.hpp"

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

/// Path of config/partitions/<name>.yaml in the source tree (set at build time).
std::string partitionPath(const std::string& name);

}  // namespace splitmpc::ocp
