// splitmpc_subsystem_solver: one subsystem's OCP solver process of a run (runtime/solver_service.hpp).
// Thin main: command line, core pinning, one BLAS thread, signals. Started by the coordinator.
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <iostream>
#include <string>

#include "app/program.hpp"
#include "ipc/layout_spec.hpp"
#include "model/config_error.hpp"
#include "runtime/solver_service.hpp"
#include "ocp/partition.hpp"
#include "ocp/settings.hpp"

namespace {

const char* kUsage =
    "usage: splitmpc_subsystem_solver --run-id ID --subsystem NAME [options]\n"
    "  --run-id ID         run whose segment /dev/shm/splitmpc_ID to attach (made by the coordinator)\n"
    "  --subsystem NAME    subsystem of the partition to solve (centralized run: 'centralized')\n"
    "  --robot FILE        robot YAML (default config/robots/quadruped.yaml)\n"
    "  --partition P       partition YAML, or auto[:RULE] to derive it from the tree (default: none =\n"
    "                      centralized, one subsystem owns all)\n"
    "  --ocp FILE          OCP settings (default config/ocp.yaml)\n"
    "  --admm FILE         ADMM settings (default config/admm.yaml)\n"
    "  --nodes N           override the OCP horizon N\n"
    "  --core C            pin to core C (default: not pinned)\n"
    "Exit codes: 0 exit request or SIGTERM/SIGINT, 1 failure, 2 bad command line or config,\n"
    "3 the coordinator died without asking to exit.\n";

}  // namespace

int main(int argc, char** argv) {
  // One BLAS thread per solver process: OpenBLAS reads the variable when it is loaded, before
  // main, so without it set the process re-executes itself once with it.
  if (const char* t = std::getenv("OPENBLAS_NUM_THREADS"); t == nullptr || std::string(t) != "1") {
    ::setenv("OPENBLAS_NUM_THREADS", "1", 1);
    ::execv("/proc/self/exe", argv);
    std::cerr << "splitmpc_subsystem_solver: cannot re-execute with OPENBLAS_NUM_THREADS=1\n";
    return 1;
  }
  splitmpc::runtime::RunConfig config;
  config.robot_yaml = splitmpc::model::robotYamlPath("quadruped");
  config.ocp_yaml = splitmpc::ocp::defaultOcpSettingsPath();
  config.admm_yaml = splitmpc::admm::defaultAdmmSettingsPath();
  splitmpc::runtime::ServiceOptions options;
  int core = -1;
  try {
    const bool go = splitmpc::app::forEachOption(argc, argv, kUsage, [&](const std::string& a, const std::string& v) {
      if (a == "--run-id") options.run_id = v;
      else if (a == "--subsystem") options.subsystem = v;
      else if (a == "--robot") config.robot_yaml = v;
      else if (a == "--partition") splitmpc::runtime::setPartition(config, v);
      else if (a == "--ocp") config.ocp_yaml = v;
      else if (a == "--admm") config.admm_yaml = v;
      else if (a == "--nodes" || a == "--core") {
        char* end = nullptr;
        const long n = std::strtol(v.c_str(), &end, 10);
        if (v.empty() || *end != '\0' || n < 0 || n > 100000)
          throw splitmpc::ConfigError(a + ": '" + v + "' (expected a non-negative integer)");
        (a == "--nodes" ? config.nodes : core) = static_cast<int>(n);
      } else {
        throw splitmpc::ConfigError(a + ": unknown option");
      }
    });
    if (!go) return 0;
    if (options.run_id.empty() || options.subsystem.empty())
      throw splitmpc::ConfigError("--run-id and --subsystem are required");
  } catch (const std::exception& e) {
    std::cerr << "splitmpc_subsystem_solver: " << e.what() << "\n" << kUsage;
    return 2;
  }
  options.stop = splitmpc::app::stopOnSignals();
  options.log = &std::cerr;
  try {
    if (core >= 0) splitmpc::runtime::pinToCore(core);
    const splitmpc::runtime::Run run = splitmpc::runtime::loadRun(config);
    return splitmpc::runtime::serve(run, options);
  } catch (const splitmpc::ConfigError& e) {
    std::cerr << "splitmpc_subsystem_solver: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "splitmpc_subsystem_solver (" << options.subsystem << "): " << e.what() << "\n";
    return 1;
  }
}
