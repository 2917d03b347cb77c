#pragma once
// The plain structs that live in the shared-memory segment (layout version kLayoutVersion).
// Changing any of them, or the offset rules of computeLayout, requires bumping kLayoutVersion.
//
// Ownership of writes: the coordinator writes the header, the consensus slot and the request half
// of every subsystem slot; solver i writes only the response half of slot i. Data written before a
// semaphore post is visible to the process that returns from the matching wait (sem_post/sem_wait
// synchronise memory); the sequence numbers and flags that are read without a wait are atomics.

#include <atomic>
#include <cstdint>

#include <boost/interprocess/sync/interprocess_semaphore.hpp>

namespace splitmpc::ipc {

static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "shared atomics must be address-free");
static_assert(std::atomic<std::uint32_t>::is_always_lock_free, "shared atomics must be address-free");
static_assert(std::atomic<std::int32_t>::is_always_lock_free, "shared atomics must be address-free");

/// "SPLITMPC" read as a little-endian 64-bit word; stored last when a segment is created.
inline constexpr std::uint64_t kSegmentMagic = 0x43504d54494c5053ull;

/// Run-wide mode set by the coordinator: solvers leave their loop on EXIT.
enum class Mode : std::uint32_t { Init = 0, Run = 1, Exit = 2 };

/// What the coordinator asks of a solver.
enum class Command : std::uint32_t {
  None = 0,
  Solve = 1,  ///< one ADMM local update: solve the subsystem NLP warm-started from its last iterate
  Shift = 2,  ///< new MPC tick: shift the stored primal-dual solution by one node (no solve)
  Exit = 3,   ///< leave the loop and detach
  Cold = 4,   ///< forget the stored solution and solve cold (start-up of the ADMM)
};

/// Text fields (error messages), NUL-terminated, truncated to fit.
inline constexpr std::size_t kErrorTextSize = 256;

/// The request half of a slot (coordinator writes).
struct Request {
  std::uint64_t iteration;  ///< ADMM iteration within the tick
  std::uint64_t tick;       ///< MPC tick
  Command command;
  std::int32_t max_iterations;  ///< Ipopt iteration cap of a Solve/Cold (< 0: the OCP settings' cap)
};

/// The status half of a slot (solver writes).
struct Status {
  std::int32_t ipopt_status;          ///< Ipopt ApplicationReturnStatus (0 = Solve_Succeeded)
  std::int32_t iterations;            ///< Ipopt iterations of this solve
  double solve_time_s;                ///< wall time of the solve, s
  double primal_infeasibility;        ///< constraint violation at the returned point
  double objective;                   ///< NLP objective at the returned point
  double eval_time_s;                 ///< of solve_time_s, inside the NLP's function evaluations
  std::int32_t accepted;              ///< 1 if the solve became the plan (see ocp::SolveResult)
  std::int32_t warm;                  ///< 1 if it was warm-started
  std::uint64_t iteration;            ///< echo of the request answered
  std::uint64_t tick;                 ///< echo of the request answered
  char error[kErrorTextSize];         ///< empty unless the solver failed
};

namespace detail {

/// The first bytes of every segment of every layout version (never changes): enough to tell a
/// foreign or half-made segment, a version mismatch, and whether the creator is still alive.
struct Preamble {
  std::atomic<std::uint64_t> magic;   ///< kSegmentMagic once creation is complete, else 0
  std::uint32_t layout_version;
  std::int32_t coordinator_pid;
  std::uint64_t coordinator_start_ticks;  ///< /proc/PID/stat starttime (clock ticks after boot)
  std::uint64_t total_size;               ///< bytes
};

struct SegmentHeader {
  Preamble preamble;
  std::uint64_t spec_hash;
  std::int64_t creation_time_ns;  ///< CLOCK_REALTIME, ns since the epoch
  char run_id[64];
  char robot[64];
  std::int32_t nq, nv, horizon, contacts;
  std::int64_t reference_size;
  std::int32_t num_subsystems;
  std::atomic<std::uint32_t> mode;  ///< Mode
  char coordinator_error[kErrorTextSize];
};

/// The spec of one subsystem as stored (so that an attacher can describe a mismatch).
struct SubsystemRecord {
  char name[32];
  std::int64_t primal_size, dual_size, parameter_size, price_size;
};

/// Written by the coordinator before it posts requests of a tick or iteration.
struct ConsensusHeader {
  std::uint64_t tick;       ///< MPC tick the consensus data belongs to
  std::uint64_t iteration;  ///< ADMM iteration the consensus data belongs to
};

struct alignas(64) SlotHeader {
  SlotHeader()
      : request_posted(0), response_posted(0), request{}, request_seq(0), status{}, response_seq(0),
        solver_pid(0), heartbeat(0) {}

  boost::interprocess::interprocess_semaphore request_posted;   ///< coordinator posts, solver waits
  boost::interprocess::interprocess_semaphore response_posted;  ///< solver posts, coordinator waits

  // Coordinator-written (own cache line: no false sharing with the solver's half).
  alignas(64) Request request;
  std::atomic<std::uint64_t> request_seq;

  // Solver-written.
  alignas(64) Status status;
  std::atomic<std::uint64_t> response_seq;  ///< request_seq of the request answered
  std::atomic<std::int32_t> solver_pid;     ///< 0 while no solver is attached
  std::atomic<std::uint64_t> heartbeat;     ///< incremented by the solver on every wait round
};

}  // namespace detail
}  // namespace splitmpc::ipc
