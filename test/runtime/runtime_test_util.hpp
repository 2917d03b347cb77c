#pragma once
// Shared set-up of the runtime tests: run files, unique run ids, segment checks.
#include <sys/stat.h>
#include <unistd.h>

#include <string>

#include "ipc/segment.hpp"
#include "model/robot_description.hpp"
#include "runtime/run_config.hpp"
#include "ocp/partition.hpp"

namespace splitmpc::test {

/// The run of `robot` split by config/partitions/<partition>.yaml ("" = centralized), config/ocp.yaml
/// with horizon `nodes`, config/admm.yaml.
inline runtime::RunConfig runConfig(const std::string& robot, const std::string& partition, int nodes) {
  const std::string dir = SPLITMPC_CONFIG_DIR;
  runtime::RunConfig c;
  c.robot_yaml = dir + "/robots/" + robot + ".yaml";
  if (!partition.empty()) runtime::setPartition(c, partition);  // NAME or auto[:RULE]
  c.ocp_yaml = dir + "/ocp.yaml";
  c.admm_yaml = dir + "/admm.yaml";
  c.nodes = nodes;
  return c;
}

/// A run id unique to this process and call.
inline std::string uniqueRunId(const std::string& what) {
  static int counter = 0;
  return "test_" + what + "_" + std::to_string(::getpid()) + "_" + std::to_string(++counter);
}

inline bool segmentExists(const std::string& run_id) {
  struct stat st {};
  return ::stat(("/dev/shm/" + ipc::segmentName(run_id)).c_str(), &st) == 0;
}

/// True if process `pid` exists and is not a zombie.
inline bool alive(pid_t pid) { return ipc::processAlive(pid, 0); }

/// Folder for logs of the runtime tests (created).
inline std::string outputDir() {
  const std::string d = SPLITMPC_TEST_OUTPUT_DIR;
  ::mkdir(d.c_str(), 0755);
  return d;
}

}  // namespace splitmpc::test
