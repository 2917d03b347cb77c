#pragma once
// The solver process's loop (splitmpc_subsystem_solver): attach to the run's segment, claim the
// slot of one subsystem, and serve the coordinator's requests with one SubsystemSolver until an
// exit request, a stop signal or the coordinator's death.
//
// Per request (ipc::Command): Cold = reset + cold solve, Solve = warm solve, both capped by the
// request's max_iterations and fed with the tick's state and reference from the consensus slot
// and the subsystem's packed parameters; Shift = shift the stored solution (no solve). The answer:
// primal = the current plan (NLP vector), dual = the last solve's constraint multipliers,
// twist = the plan's base twist per node, status (Ipopt status, iterations, times, violation,
// accepted). A job that throws (bad sizes, non-finite input) answers with the error text set and
// leaves the plan unchanged; the coordinator turns it into a TransportError.

#include <csignal>
#include <chrono>
#include <ostream>
#include <string>

#include "runtime/run_config.hpp"

namespace splitmpc::runtime {

struct ServiceOptions {
  std::string run_id;
  std::string subsystem;  ///< name of the subsystem in the run's partition
  /// Longest wait for a request before the coordinator's liveness and the stop flag are checked.
  std::chrono::milliseconds poll{100};
  /// Set (to non-zero) by the process's SIGTERM/SIGINT handler: leave the loop at the next poll.
  const volatile std::sig_atomic_t* stop = nullptr;
  std::ostream* log = nullptr;  ///< one line per event (attach, exit, errors); null: silent
};

/// Exit codes of serve() (also the process's).
enum ServiceExit : int {
  kServiceDone = 0,              ///< exit request, mode EXIT or stop flag
  kServiceCoordinatorGone = 3,   ///< the coordinator died without asking to exit
};

/// Serves until done; returns a ServiceExit. Throws ipc::IpcError / LayoutMismatch if the segment
/// cannot be attached (missing, other robot or partition) or the slot is taken, ConfigError if the
/// subsystem is not in the run's partition.
int serve(const Run& run, const ServiceOptions& options);

/// Pins the calling thread to `core` (sched_setaffinity). Throws std::runtime_error naming the
/// core and the online core count if that fails.
void pinToCore(int core);

}  // namespace splitmpc::runtime
