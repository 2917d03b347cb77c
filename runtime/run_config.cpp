#include "runtime/run_config.hpp"

#include "model/config_error.hpp"
#include "ocp/packing.hpp"
#include "ocp/partition.hpp"

namespace splitmpc::runtime {

Run loadRun(const RunConfig& config) {
  Run run;
  run.config = config;
  run.robot = model::loadRobotDescription(config.robot_yaml);
  run.ocp = ocp::forRobot(ocp::loadOcpSettings(config.ocp_yaml), run.robot);
  if (config.nodes < 0)
    throw ConfigError("nodes: " + std::to_string(config.nodes) + " (expected a horizon >= 1, or 0 for the file's)");
  if (config.nodes > 0) {
    run.ocp.nodes = config.nodes;
    run.ocp.source += " (nodes " + std::to_string(config.nodes) + " from the command line)";
    ocp::validateOcpSettings(run.ocp);
  }
  run.admm = admm::forRobot(admm::loadAdmmSettings(config.admm_yaml), run.robot);
  if (!config.partition_rule.empty()) {
    if (!config.partition_yaml.empty())
      throw ConfigError("--partition: both the rule '" + config.partition_rule + "' and the file '" + config.partition_yaml +
                        "' (expected one of them)");
    run.partition = ocp::derivePartition(run.robot, config.partition_rule, "--partition", "auto:" + config.partition_rule);
  } else if (config.partition_yaml.empty()) {
    const model::Model md = model::buildModel(run.robot);
    run.partition = {ocp::centralized(md)};
  } else {
    run.partition = ocp::loadPartition(config.partition_yaml, run.robot);
  }
  return run;
}

void setPartition(RunConfig& config, const std::string& argument) {
  const std::string prefix = "auto:";
  config.partition_yaml.clear();
  config.partition_rule.clear();
  if (argument == "auto")
    config.partition_rule = "front_hind";
  else if (argument.compare(0, prefix.size(), prefix) == 0)
    config.partition_rule = argument.substr(prefix.size());
  else if (argument.find('/') == std::string::npos && argument.find(".yaml") == std::string::npos)
    config.partition_yaml = ocp::partitionPath(argument);
  else
    config.partition_yaml = argument;
}

std::string partitionArgument(const RunConfig& config) {
  return config.partition_rule.empty() ? config.partition_yaml : "auto:" + config.partition_rule;
}

std::vector<ocp::OcpProblem> buildProblems(const Run& run) {
  const ocp::OcpSettings local = admm::subsystemSettings(run.ocp, run.partition, run.admm);
  std::vector<ocp::OcpProblem> out;
  out.reserve(run.partition.size());
  for (const ocp::Subsystem& s : run.partition) out.emplace_back(run.robot, s, local);
  return out;
}

ipc::LayoutSpec layoutSpec(const std::vector<const ocp::OcpProblem*>& problems) {
  if (problems.empty()) throw std::invalid_argument("layoutSpec: no subsystem");
  const ocp::OcpProblem& p0 = *problems.front();
  ipc::LayoutSpec spec;
  spec.robot = p0.robot_name;
  spec.nq = p0.model.nq;
  spec.nv = p0.model.nv;
  spec.horizon = p0.layout.N;
  spec.contacts = static_cast<int>(p0.model.contact_frames.size());
  spec.reference_size = ocp::packedReferenceSize(p0.model, p0.layout.N);
  for (const ocp::OcpProblem* p : problems) {
    ipc::SubsystemSpec s;
    s.name = p->subsystem.name;
    s.primal_size = p->layout.numVariables();
    s.dual_size = p->layout.numConstraints();
    s.parameter_size = ocp::packedParameterSize(*p);
    s.price_size = ocp::packedPriceSize(*p);
    spec.subsystems.push_back(s);
  }
  spec.validate();
  return spec;
}

std::vector<std::string> solverArguments(const RunConfig& config, const std::string& run_id, const std::string& subsystem,
                                         int core) {
  std::vector<std::string> a = {"--run-id", run_id, "--robot", config.robot_yaml, "--ocp", config.ocp_yaml,
                                "--admm", config.admm_yaml, "--subsystem", subsystem};
  if (const std::string p = partitionArgument(config); !p.empty()) a.insert(a.end(), {"--partition", p});
  if (config.nodes > 0) a.insert(a.end(), {"--nodes", std::to_string(config.nodes)});
  if (core >= 0) a.insert(a.end(), {"--core", std::to_string(core)});
  return a;
}

}  // namespace splitmpc::runtime
