#pragma once
// How the ADMM driver reaches the solvers of its subsystems (Algorithm 1's local updates): in this
// process (InProcessTransport, admm/in_process_transport.hpp, sequential) or in one solver process
// per subsystem over the run's shared-memory segment (runtime/shm_transport.hpp). The driver
// writes the same sequence of calls to either, so for the same problem both give the same iterates.
//
// Protocol: setTick() once per tick (and whenever the state or reference changes), then for every
// subsystem start(i, ...) followed, for every subsystem, by finish(i). Jobs of different subsystems
// started before any finish may run concurrently (the process transport does); a second start(i)
// before finish(i) is a programming error (std::logic_error).

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "ocp/problem.hpp"
#include "ocp/reference.hpp"
#include "ocp/solver.hpp"

namespace splitmpc::admm {

/// A local job.
enum class Job {
  Cold,   ///< forget the stored solution, solve cold (the OCP settings' cold cap unless given)
  Warm,   ///< solve warm-started from the stored (shifted) solution
  Shift,  ///< shift the stored primal-dual solution one node earlier (no solve)
};

/// A solver did not answer in time, failed outside Ipopt, or the run is ending. The message names
/// the subsystem, the job and the cause.
struct TransportError : std::runtime_error {
  explicit TransportError(const std::string& what, int subsystem_index = -1)
      : std::runtime_error(what), subsystem(subsystem_index) {}
  int subsystem;  ///< the subsystem whose solver failed (partition order), -1 if none in particular
};

class SubsystemTransport {
 public:
  virtual ~SubsystemTransport() = default;
  virtual int size() const = 0;
  /// Robot state (q0: nq, v0: nv) and reference used by the solves started from now on, and the
  /// MPC tick they belong to.
  virtual void setTick(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const ocp::Reference& reference,
                       std::uint64_t tick) = 0;
  /// Consensus z (6 x (N+1)) and scaled duals y_i after an update, for observers of the run (the
  /// solvers take their targets from the parameters). Default: ignored.
  virtual void publishConsensus(const Eigen::Matrix<double, 6, Eigen::Dynamic>& /*z*/,
                                const std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>>& /*y*/) {}
  /// Starts `job` on subsystem i with `parameters` (ignored by Shift) and Ipopt cap `max_iter`
  /// (< 0: the settings' cap of the start mode); `iteration` is the ADMM iteration within the tick.
  virtual void start(int i, Job job, const ocp::OcpParameters& parameters, int max_iter, std::uint64_t iteration) = 0;
  /// Waits for the job of subsystem i. Returns its result (Shift: accepted, no iterations).
  /// Throws TransportError if the solver does not answer or failed.
  virtual const ocp::SolveResult& finish(int i) = 0;
  /// The current plan of subsystem i (NLP vector of its last accepted solve), valid after finish(i).
  virtual const Eigen::VectorXd& plan(int i) const = 0;
  /// Coupling prices of subsystem i's current plan (zero unless the OCP settings compute them),
  /// valid after finish(i).
  virtual const ocp::BaseRowPrices& prices(int i) const = 0;
  /// After a TransportError: waits (briefly) for every job still pending and forgets them, so that
  /// new jobs can start. Default: nothing pending can outlive a call (in-process).
  virtual void abandonPending() {}
};

/// Builds the transport for the driver's problems (one per subsystem, partition order).
using TransportFactory =
    std::function<std::unique_ptr<SubsystemTransport>(const std::vector<const ocp::OcpProblem*>& problems)>;

}  // namespace splitmpc::admm
