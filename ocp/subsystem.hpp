#pragma once
// A subsystem of the robot: the joints and contacts whose variables one OCP owns. The centralized
// problem is the subsystem that owns every joint and contact; issue 5's partitions are lists of
// subsystems. The joints and contacts a subsystem does not own enter its OCP as parameters.

#include <string>
#include <vector>

#include "model/model.hpp"
#include "model/robot_description.hpp"

namespace splitmpc::ocp {

struct Subsystem {
  std::string name;
  std::vector<int> joints;    // owned joints, YAML joint indices in ascending order
  std::vector<int> contacts;  // owned contacts, YAML contact indices in ascending order

  int nj() const { return static_cast<int>(joints.size()); }
  int nc() const { return static_cast<int>(contacts.size()); }
};

/// The subsystem that owns every joint and contact of `model` (name "centralized").
Subsystem centralized(const model::Model& model);

/// A subsystem from joint and contact names of `robot` (any order; the result is sorted). `source`
/// names where the lists come from (e.g. "config/partition.yaml:
/// subsystems[1]") for the error messages. Throws splitmpc::ConfigError for an unknown or repeated
/// joint or contact name, or an empty joint list.
Subsystem makeSubsystem(const model::RobotDescription& robot, const std::string& name, const std::vector<std::string>& joints,
                        const std::vector<std::string>& contacts, const std::string& source);

}  // namespace splitmpc::ocp
