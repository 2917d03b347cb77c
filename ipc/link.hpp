#pragma once
// The per-iteration interface to the run's segment: CoordinatorLink (creates and owns it) and
// SolverLink (one per solver process, attached to the slot of its subsystem).
//
// One exchange (one ADMM iteration of one subsystem):
//   coordinator: write consensus() and slot(i).parameters  ->  slot(i).postRequest(Solve, it, tick)
//   solver:      waitRequest(timeout) == Ok  ->  read parameters/consensus, solve, write primal,
//                dual, twist and status()  ->  postResponse()
//   coordinator: slot(i).waitResponse(timeout) == Ok  ->  read primal, dual, twist, status()
// The request side (consensus, parameters) must not be rewritten between postRequest and the
// matching Ok response, nor the response side by the solver between postResponse and its next
// request. Sequence numbers pair each response with its request, so a late response to a request
// that timed out is discarded rather than taken for the next one.
//
// Every call below allocates nothing (views are built once, in the constructors) and every wait
// has a timeout: none blocks forever.

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "ipc/segment.hpp"

namespace splitmpc::ipc {

/// A vector of doubles in the segment (64-byte aligned).
using VectorView = Eigen::Map<Eigen::VectorXd, Eigen::Aligned64>;
using ConstVectorView = Eigen::Map<const Eigen::VectorXd, Eigen::Aligned64>;
/// A base-twist trajectory: 6 x (N+1), column k = node k [linear m/s (3), angular rad/s (3)], base frame.
using TwistView = Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic>, Eigen::Aligned64>;
using ConstTwistView = Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic>, Eigen::Aligned64>;
/// Contact schedule: (N+1) x contacts, row k = node k, entry 1 if the contact (YAML order) is active.
using ScheduleMatrix = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ScheduleView = Eigen::Map<ScheduleMatrix>;
using ConstScheduleView = Eigen::Map<const ScheduleMatrix>;

/// Outcome of a wait.
enum class WaitStatus {
  Ok,       ///< the awaited post arrived (a request to serve / the response to the last request)
  Timeout,  ///< nothing arrived before the timeout
  Exit,     ///< (solver side) the coordinator asked to exit: EXIT command or mode EXIT
};

/// "ok", "timeout", "exit".
const char* toString(WaitStatus s);

/// Copies `text` into a fixed error field (truncated, NUL-terminated). Allocation-free.
void setErrorText(char (&field)[kErrorTextSize], const char* text);

/// The consensus slot as the coordinator (writable) or a solver (read-only) sees it.
template <bool Writable>
struct ConsensusViews {
  std::conditional_t<Writable, TwistView, ConstTwistView> twist;  ///< consensus base twist, 6 x (N+1)
  /// Scaled dual of each subsystem (partition order), 6 x (N+1) each.
  std::vector<std::conditional_t<Writable, TwistView, ConstTwistView>> scaled_duals;
  /// The MPC tick's initial state (nq + nv): [q (nq), v (nv)] in the shared conventions.
  std::conditional_t<Writable, VectorView, ConstVectorView> initial_state;
  std::conditional_t<Writable, VectorView, ConstVectorView> references;  ///< reference_size doubles
  std::conditional_t<Writable, ScheduleView, ConstScheduleView> contact_schedule;  ///< (N+1) x contacts
  /// Tick and ADMM iteration the data above belongs to (set by the coordinator with the data).
  std::conditional_t<Writable, std::uint64_t, const std::uint64_t>* tick;
  std::conditional_t<Writable, std::uint64_t, const std::uint64_t>* iteration;
};

/// The coordinator's end of one subsystem slot.
class CoordinatorSlot {
 public:
  const std::string& name() const { return name_; }
  /// Parameters for the next request (parameter_size doubles); write before postRequest.
  VectorView parameters;
  /// The solver's last answer; read after waitResponse returned Ok.
  ConstVectorView primal;  ///< primal_size doubles (the NLP variables)
  ConstVectorView dual;    ///< dual_size doubles (constraint multipliers)
  ConstTwistView twist;    ///< the subsystem's base-twist trajectory, 6 x (N+1)
  ConstVectorView prices;  ///< price_size doubles: coupling prices of its last accepted plan

  /// Publishes a request (command, ADMM iteration, MPC tick, Ipopt cap: < 0 the solver's
  /// settings) and wakes the solver.
  void postRequest(Command command, std::uint64_t iteration, std::uint64_t tick, int max_iterations = -1);
  /// Waits up to `timeout` for the response to the last request; stale responses are dropped.
  /// Returns Exit instead of Timeout if the run's mode is EXIT (e.g. set by a signal handler).
  WaitStatus waitResponse(std::chrono::microseconds timeout);
  /// Status of the last response (valid after waitResponse returned Ok).
  const Status& status() const { return slot_->status; }
  /// Sequence number of the last request posted (1, 2, ...) and of the last response seen.
  std::uint64_t requestSeq() const;
  std::uint64_t responseSeq() const;
  /// pid of the attached solver (0 if none) and its heartbeat counter (grows while it waits).
  pid_t solverPid() const;
  std::uint64_t heartbeat() const;

 private:
  friend class CoordinatorLink;
  CoordinatorSlot(const Segment& segment, int index);
  std::string name_;
  detail::SlotHeader* slot_;
  const detail::SegmentHeader* header_;
};

/// The coordinator's end: creates (and at destruction removes) the segment of the run.
class CoordinatorLink {
 public:
  /// Creates the segment of `run_id` for `spec` (see Segment::create) and sets mode RUN.
  CoordinatorLink(const std::string& run_id, const LayoutSpec& spec);

  int numSubsystems() const { return static_cast<int>(slots_.size()); }
  /// Slot of subsystem i (partition order, 0 <= i < numSubsystems()).
  CoordinatorSlot& slot(int i) { return slots_[static_cast<std::size_t>(i)]; }
  const CoordinatorSlot& slot(int i) const { return slots_[static_cast<std::size_t>(i)]; }
  /// Index of the subsystem called `name`, -1 if none.
  int indexOf(const std::string& name) const;
  ConsensusViews<true>& consensus() { return consensus_; }

  Mode mode() const;
  /// Sets mode EXIT and posts an EXIT request to every slot (solvers return Exit from their wait).
  void requestExit();
  /// The coordinator's error field in the header (read by solvers and tools).
  void setError(const char* text);
  const Segment& segment() const { return segment_; }

 private:
  Segment segment_;
  std::vector<CoordinatorSlot> slots_;
  ConsensusViews<true> consensus_;
};

/// A solver process's end: attached to the segment, owner of the response side of one slot.
class SolverLink {
  // Declared first: the views below are built from them.
  Segment segment_;
  int index_;
  detail::SlotHeader* slot_;

 public:
  /// Attaches to the segment of `run_id` (see Segment::attach: throws LayoutMismatch if `spec`
  /// differs) and claims the slot of `subsystem`. Throws IpcError if the subsystem is not in the
  /// spec or its slot is claimed by another live solver.
  SolverLink(const std::string& run_id, const LayoutSpec& spec, const std::string& subsystem);
  /// Releases the slot (solver pid 0).
  ~SolverLink();
  SolverLink(const SolverLink&) = delete;
  SolverLink& operator=(const SolverLink&) = delete;

  int index() const { return index_; }
  /// Waits up to `timeout` for a new request; Ok: request() holds it, Exit: leave the loop.
  /// Beats the heartbeat once per call.
  WaitStatus waitRequest(std::chrono::microseconds timeout);
  /// The request being served (a copy, stable while the coordinator waits).
  const Request& request() const { return request_; }
  /// Fill before postResponse (the error field stays as set until overwritten).
  Status& status() { return slot_->status; }
  /// Publishes primal, dual, twist, prices and status() as the answer to request() and wakes the
  /// coordinator.
  void postResponse();

  ConstVectorView parameters;  ///< parameter_size doubles of request()
  VectorView primal;           ///< primal_size doubles
  VectorView dual;             ///< dual_size doubles
  TwistView twist;             ///< this subsystem's base-twist trajectory, 6 x (N+1)
  VectorView prices;           ///< price_size doubles (written with an accepted plan)
  const ConsensusViews<false>& consensus() const { return consensus_; }

  Mode mode() const;
  /// True while the coordinator that created the segment runs (pid and start time). Allocation-free.
  bool coordinatorAlive() const;
  /// The coordinator's error field.
  const char* coordinatorError() const;
  const Segment& segment() const { return segment_; }

 private:
  Request request_{};
  std::uint64_t request_seq_ = 0;   // sequence number of request_
  std::uint64_t answered_seq_ = 0;  // sequence number of the last request answered
  ConsensusViews<false> consensus_;
};

}  // namespace splitmpc::ipc
