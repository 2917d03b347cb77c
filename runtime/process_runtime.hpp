#pragma once
// The multi-process runtime of one run, as the coordinator holds it: the segment (created from the
// run's problems), the solver children, and the ShmTransport the ADMM driver uses. Use:
//
//   runtime::ProcessRuntime rt(run, options);
//   admm::AdmmDriver driver(run.robot, run.partition, run.ocp, run.admm, rt.transportFactory());
//   ... driver.initialize / iterate / shift ...
//   rt.shutdown();   // also done by the destructor: exit request, children reaped, segment removed
//
// The factory is called once by the driver's constructor with the driver's problems: it creates
// the segment, starts one solver per subsystem (pinned to its core) and waits until all attached.

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "admm/transport.hpp"
#include "ipc/link.hpp"
#include "runtime/run_config.hpp"
#include "runtime/shm_transport.hpp"
#include "runtime/solver_processes.hpp"

namespace splitmpc::runtime {

struct RuntimeOptions {
  std::string run_id;                      ///< segment /dev/shm/splitmpc_<run_id>
  std::string executable = defaultSolverExecutable();
  std::vector<int> cores;                  ///< see SolverLaunch::cores
  std::string log_dir;                     ///< see SolverLaunch::log_dir
  std::chrono::milliseconds attach_timeout{30000};
  /// Longest wait for one answer (a cold solve of the centralized arm robot takes a few seconds).
  std::chrono::milliseconds answer_timeout{60000};
  /// After start-up: a solver silent this long is taken for hung and replaced (the coordinator
  /// sets it on the transport once the start-up solves are done; its --solver-timeout).
  std::chrono::milliseconds hung_timeout{500};
};

class ProcessRuntime {
 public:
  ProcessRuntime(const Run& run, RuntimeOptions options);
  ~ProcessRuntime();
  ProcessRuntime(const ProcessRuntime&) = delete;
  ProcessRuntime& operator=(const ProcessRuntime&) = delete;

  /// For the AdmmDriver constructor (one use).
  admm::TransportFactory transportFactory();
  /// Exit request to every solver, children reaped (SIGTERM/SIGKILL after a grace), segment
  /// removed. Idempotent. Returns the number of children that had to be signalled.
  int shutdown(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));

  /// Replaces the solver process of subsystem i (dead, hung or stopped) by a new one, attached
  /// and ready for a Cold job (see AdmmDriver::restartSubsystem). Returns the seconds it took.
  double restartSolver(int i);
  int restarts() const { return restarts_; }

  bool started() const { return link_ != nullptr; }
  ipc::CoordinatorLink& link() { return *link_; }
  SolverProcesses& processes() { return *processes_; }
  ShmTransport& transport() { return *transport_; }
  const RuntimeOptions& options() const { return options_; }

 private:
  Run run_;
  RuntimeOptions options_;
  std::unique_ptr<ipc::CoordinatorLink> link_;
  std::unique_ptr<SolverProcesses> processes_;
  ShmTransport* transport_ = nullptr;  // owned by the driver
  int restarts_ = 0;
};

}  // namespace splitmpc::runtime
