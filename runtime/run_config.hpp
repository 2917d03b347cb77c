#pragma once
// What a distributed (or centralized) run is built from, loaded the same way by the coordinator and
// by every solver process: the robot, the partition, the OCP and ADMM settings (files given on the
// command line), and the shared-memory layout they imply.

#include <string>
#include <vector>

#include "admm/settings.hpp"
#include "ipc/layout_spec.hpp"
#include "model/robot_description.hpp"
#include "ocp/partition.hpp"
#include "ocp/problem.hpp"
#include "ocp/settings.hpp"
#include "ocp/subsystem.hpp"

namespace splitmpc::runtime {

/// Files of a run. The solver processes get these paths (and `nodes`) on their command line.
struct RunConfig {
  std::string robot_yaml;      ///< config/robots/<name>.yaml
  std::string partition_yaml;  ///< config/partitions/*.yaml; empty (and no rule): centralized (one subsystem owns all)
  std::string partition_rule;  ///< non-empty: the partition derived by this rule (ocp::derivePartition), no file
  std::string ocp_yaml;        ///< config/ocp.yaml
  std::string admm_yaml;       ///< config/admm.yaml
  int nodes = 0;               ///< > 0: overrides the OCP horizon N of ocp_yaml
};

/// The loaded run.
struct Run {
  RunConfig config;
  model::RobotDescription robot;
  std::vector<ocp::Subsystem> partition;  ///< partition order (centralized: one subsystem)
  ocp::OcpSettings ocp;                   ///< as loaded, for the robot (ocp::forRobot; with the nodes override)
  admm::AdmmSettings admm;               ///< as loaded, for the robot (admm::forRobot)
};

/// Sets the partition of `config` from a --partition argument: "auto" (the rule front_hind) or
/// "auto:RULE" derive it from the kinematic tree (partition_rule); NAME without '/' and ".yaml" is
/// config/partitions/NAME.yaml; anything else is a partition YAML path.
void setPartition(RunConfig& config, const std::string& argument);

/// The --partition argument that setPartition turns back into `config`'s partition ("auto:RULE" or
/// the YAML path; empty for a centralized run).
std::string partitionArgument(const RunConfig& config);

/// Loads and validates every file (throws splitmpc::ConfigError naming file, key, value).
Run loadRun(const RunConfig& config);

/// The local problems of the run exactly as the ADMM driver builds them (subsystemSettings).
std::vector<ocp::OcpProblem> buildProblems(const Run& run);

/// The segment layout for the run's problems (partition order): sizes from the robot, the horizon
/// and each subsystem's NLP (variables, constraints, packed parameters), references packed by
/// ocp::packReference.
ipc::LayoutSpec layoutSpec(const std::vector<const ocp::OcpProblem*>& problems);

/// Command-line arguments of `splitmpc_subsystem_solver` for `subsystem` of the run (without the
/// program name): --run-id, --robot, --partition (partitionArgument, if any), --ocp, --admm, --nodes (if set),
/// --subsystem, --core (if >= 0).
std::vector<std::string> solverArguments(const RunConfig& config, const std::string& run_id, const std::string& subsystem,
                                         int core);

}  // namespace splitmpc::runtime
