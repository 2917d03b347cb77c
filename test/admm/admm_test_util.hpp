#pragma once
// Shared set-up of the ADMM tests: robots, partitions, settings and the CSV output folder.
#include <string>

#include "admm/admm.hpp"
#include "model/robot_description.hpp"
#include "ocp/partition.hpp"
#include "ocp/settings.hpp"

namespace splitmpc::test {

inline model::RobotDescription loadRobot(const std::string& name) {
  return model::loadRobotDescription(std::string(SPLITMPC_CONFIG_DIR) + "/robots/" + name + ".yaml");
}

/// config/ocp.yaml with `nodes` shooting intervals.
inline ocp::OcpSettings ocpSettings(int nodes) {
  ocp::OcpSettings s = ocp::loadOcpSettings(std::string(SPLITMPC_CONFIG_DIR) + "/ocp.yaml");
  s.nodes = nodes;
  return s;
}

/// config/admm.yaml (the shipped closed-loop settings).
inline admm::AdmmSettings admmSettings() { return admm::loadAdmmSettings(std::string(SPLITMPC_CONFIG_DIR) + "/admm.yaml"); }
/// config/admm_paper.yaml (the paper's Algorithm 1).
inline admm::AdmmSettings paperSettings() {
  return admm::loadAdmmSettings(std::string(SPLITMPC_CONFIG_DIR) + "/admm_paper.yaml");
}

/// Folder of the CSV files in the build tree (created if missing).
std::string outputDir();

}  // namespace splitmpc::test
