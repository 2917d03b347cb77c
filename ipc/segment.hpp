#pragma once
// The run's shared-memory segment: a POSIX shared-memory object /dev/shm/splitmpc_<run_id> holding
// the structs of segment_format.hpp at the offsets of computeLayout(spec).
//
// The coordinator creates it (Segment::create: replaces a segment left by a dead run, refuses one
// whose coordinator is alive, zeroes and initialises everything, removes it in its destructor);
// each solver process attaches (Segment::attach: checks magic, layout version, spec and size, and
// says which differs). Segment only maps and validates; CoordinatorLink / SolverLink (link.hpp) are
// the per-iteration interface.

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include <boost/interprocess/mapped_region.hpp>

#include "ipc/layout_spec.hpp"
#include "ipc/segment_format.hpp"

namespace splitmpc::ipc {

/// POSIX shared-memory name (without the leading '/') of the segment of `run_id`:
/// "splitmpc_<run_id>". Throws std::invalid_argument if run_id is empty, longer than
/// kMaxRunIdLength or has characters other than [A-Za-z0-9_.-].
std::string segmentName(const std::string& run_id);

/// Start time of process `pid` (clock ticks after boot, field 22 of /proc/PID/stat), 0 if the
/// process does not exist. Allocation-free.
std::uint64_t processStartTicks(pid_t pid);

/// True if process `pid` exists, is not a zombie and (when start_ticks != 0) started at
/// start_ticks, i.e. is the same process and not a later one that reused the pid. Allocation-free.
bool processAlive(pid_t pid, std::uint64_t start_ticks);

class Segment {
 public:
  /// Creates the segment of `run_id` for `spec` (owner: removed by the destructor). If a segment of
  /// that name exists and its coordinator is dead (or it was never completed), removes it, logs
  /// one line on stderr and creates a fresh one; if its coordinator is alive, throws IpcError.
  static Segment create(const std::string& run_id, const LayoutSpec& spec);

  /// Attaches to the existing segment of `run_id`. Throws IpcError if it does not exist or is not
  /// a complete splitmpc segment, LayoutMismatch (naming the field and both values) if its layout
  /// version, robot, partition, sizes, spec hash or byte size differ from what `spec` gives.
  static Segment attach(const std::string& run_id, const LayoutSpec& spec);

  Segment(Segment&& other) noexcept;
  Segment& operator=(Segment&& other) noexcept;
  Segment(const Segment&) = delete;
  Segment& operator=(const Segment&) = delete;
  /// The owner removes the segment's name (processes still attached keep their mapping).
  ~Segment();

  const std::string& runId() const { return run_id_; }
  const std::string& name() const { return name_; }
  bool isOwner() const { return owner_; }
  const LayoutSpec& spec() const { return spec_; }
  const SegmentLayout& layout() const { return layout_; }
  /// The line logged by create() when it replaced a stale segment, else empty.
  const std::string& replacedStaleSegment() const { return replaced_; }

  /// Object of type T at byte `offset` of the segment.
  template <typename T>
  T* at(std::size_t offset) const {
    return reinterpret_cast<T*>(static_cast<char*>(region_.get_address()) + offset);
  }
  detail::SegmentHeader& header() const { return *at<detail::SegmentHeader>(layout_.header); }
  detail::SlotHeader& slotHeader(int i) const { return *at<detail::SlotHeader>(layout_.slots[static_cast<std::size_t>(i)].header); }

 private:
  Segment() = default;
  void release() noexcept;

  std::string run_id_, name_;
  bool owner_ = false;
  LayoutSpec spec_;
  SegmentLayout layout_;
  boost::interprocess::mapped_region region_;
  std::string replaced_;
  int signal_entry_ = -1;  // index in the table of owned segments used by removeOwnedSegmentsFromSignal
};

/// For a SIGTERM/SIGINT handler of the coordinator: for every segment this process owns, sets mode
/// EXIT, posts every slot's request semaphore (so waiting solvers see EXIT at once) and
/// shm_unlink()s its name. Uses only lock-free atomics, sem_post and shm_unlink (async-signal-safe);
/// call it from a handler that runs while the owning Segment objects are alive (their destructors
/// unregister them before unmapping).
void removeOwnedSegmentsFromSignal() noexcept;

}  // namespace splitmpc::ipc
