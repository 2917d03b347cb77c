#pragma once
// Starting, watching and ending the solver processes of a run (the coordinator's children): one
// `splitmpc_subsystem_solver` per subsystem, fork + exec, each told its core; every child gets
// PR_SET_PDEATHSIG = SIGTERM, so it ends even if the coordinator is killed outright.

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

#include "ipc/link.hpp"
#include "runtime/run_config.hpp"

namespace splitmpc::runtime {

struct SolverLaunch {
  std::string executable;   ///< path of splitmpc_subsystem_solver (defaultSolverExecutable())
  RunConfig config;
  std::string run_id;
  /// Core of subsystem i: cores[i % cores.size()]; empty: subsystem i on core i % (cores online).
  std::vector<int> cores;
  /// Folder of the per-solver logs <dir>/solver_<name>.log (stdout and stderr); empty: inherited.
  std::string log_dir;
};

/// $SPLITMPC_SOLVER_EXE if set, else the build tree's splitmpc_subsystem_solver.
std::string defaultSolverExecutable();

/// Parses "0,1,1" into cores; throws ConfigError naming `what`, the text and the online core count.
std::vector<int> parseCores(const std::string& text, const std::string& what);

class SolverProcesses {
 public:
  /// Starts one solver per subsystem name (partition order). Throws std::runtime_error if the
  /// executable is missing or fork fails (already started children are ended).
  SolverProcesses(const SolverLaunch& launch, const std::vector<std::string>& subsystems);
  /// stop(2 s).
  ~SolverProcesses();
  SolverProcesses(const SolverProcesses&) = delete;
  SolverProcesses& operator=(const SolverProcesses&) = delete;

  /// Waits until every slot of `link` is claimed by its child. Throws std::runtime_error naming
  /// the subsystem, its exit status and log if a child ends first, or on timeout.
  void waitAttached(const ipc::CoordinatorLink& link, std::chrono::milliseconds timeout);
  /// Replaces child i (dead, hung or stopped): SIGKILL, reaped, started again with the same
  /// arguments, and waits until it has claimed its slot of `link`. Throws std::runtime_error as
  /// waitAttached does.
  void restart(int i, const ipc::CoordinatorLink& link, std::chrono::milliseconds timeout);
  /// Ends every child still running: waits up to `grace` (after an exit request they leave by
  /// themselves), then SIGTERM, another `grace`, then SIGKILL; reaps all. Returns the number of
  /// children that had to be signalled.
  int stop(std::chrono::milliseconds grace);

  const std::vector<pid_t>& pids() const { return pids_; }
  const std::vector<int>& cores() const { return cores_; }
  /// Log file of child i ("" if inherited).
  const std::string& logPath(int i) const { return logs_[static_cast<std::size_t>(i)]; }
  /// Exit status text of child i once reaped ("running" before).
  std::string exitText(int i) const;

 private:
  bool reap(int i, bool block);
  /// True once child i holds its slot of `link`; throws (naming `who` + the subsystem, its exit
  /// status and log) if it ended first.
  bool claimed(int i, const ipc::CoordinatorLink& link, const char* who);
  pid_t spawn(int i, bool append);  // fork + exec of child i's stored arguments (log truncated or appended)
  std::vector<std::vector<std::string>> args_;
  std::vector<std::string> names_, logs_;
  std::vector<pid_t> pids_;
  std::vector<int> cores_, status_;
  std::vector<bool> done_;
};

}  // namespace splitmpc::runtime
