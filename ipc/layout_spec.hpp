#pragma once
// What a run's shared-memory segment must hold, and where each piece lives in it.
//
// A LayoutSpec is filled by the coordinator and by every solver process from the same robot and
// partition (never from literals); the segment stores the spec it was created for, so an attaching
// process can tell exactly which part differs. SegmentLayout turns a spec into byte offsets once;
// both sides compute it from the (verified equal) spec, so the segment never carries pointers.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace splitmpc::ipc {

/// Layout version of the segment; bump it whenever a shared struct or the offset rules change.
inline constexpr std::uint32_t kLayoutVersion = 3;

/// Longest names the segment stores (fixed char arrays, NUL included).
inline constexpr std::size_t kMaxRunIdLength = 63;
inline constexpr std::size_t kMaxRobotNameLength = 63;
inline constexpr std::size_t kMaxSubsystemNameLength = 31;

/// Any failure to create, attach to or use a segment (names the segment and the cause).
struct IpcError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The segment exists but was made for another robot, partition, size or layout version.
struct LayoutMismatch : IpcError {
  using IpcError::IpcError;
};

/// One subsystem of the partition, as the NLP of its solver sees it.
struct SubsystemSpec {
  std::string name;             ///< e.g. "front" (at most kMaxSubsystemNameLength characters)
  std::int64_t primal_size = 0;     ///< NLP variable count (doubles), solver -> coordinator
  std::int64_t dual_size = 0;       ///< NLP constraint count (doubles, multipliers), solver -> coordinator
  std::int64_t parameter_size = 0;  ///< doubles the coordinator sends each iteration (the other
                                    ///< subsystems' trajectories, consensus target, scaled duals)
  std::int64_t price_size = 0;      ///< doubles of the coupling prices of its last accepted plan,
                                    ///< solver -> coordinator (0: the OCP computes none)
};

/// Sizes of a run. Base-twist trajectories (one per subsystem and the consensus one) are
/// (horizon + 1) x 6 doubles: node after node [linear m/s (3), angular rad/s (3)], base frame.
struct LayoutSpec {
  std::string robot;               ///< robot name of the YAML (at most kMaxRobotNameLength characters)
  int nq = 0;                      ///< configuration size 7 + nj
  int nv = 0;                      ///< velocity size 6 + nj
  int horizon = 0;                 ///< N, intervals of the OCP (nodes 0..N)
  int contacts = 0;                ///< number of contacts of the robot (YAML order)
  std::int64_t reference_size = 0;  ///< doubles of references in the consensus slot (may be 0)
  std::vector<SubsystemSpec> subsystems;

  /// Doubles of one base-twist trajectory: (horizon + 1) * 6.
  std::int64_t baseTwistSize() const { return (static_cast<std::int64_t>(horizon) + 1) * 6; }
  /// Doubles of the MPC tick's initial state: nq + nv.
  std::int64_t initialStateSize() const { return static_cast<std::int64_t>(nq) + nv; }
  /// Bytes of the contact schedule: (horizon + 1) x contacts (row k = node k = 0..N, 1 = in contact).
  std::int64_t contactScheduleSize() const { return (static_cast<std::int64_t>(horizon) + 1) * contacts; }
  /// Subsystem names joined by '/', e.g. "front/hind".
  std::string partitionName() const;
  /// One line for messages, e.g. "robot quadruped, partition front/hind (2 subsystems)".
  std::string describe() const;
  /// Throws std::invalid_argument naming the field, the value and what is expected if a size is
  /// not positive (reference_size and parameter sizes may be 0), a name is empty, too long or
  /// repeated, or there is no subsystem.
  void validate() const;
};

/// 64-bit FNV-1a hash of every field of the spec and of kLayoutVersion (equal specs, equal hash).
std::uint64_t specHash(const LayoutSpec& spec);

/// Byte offsets (from the start of the segment) of everything in the segment, 64-byte aligned.
/// Order: header, subsystem records, consensus header, consensus arrays, then one slot per
/// subsystem (slot header, parameters, primal, dual, base twist, prices).
struct SegmentLayout {
  struct Slot {
    std::size_t header = 0, parameters = 0, primal = 0, dual = 0, twist = 0, prices = 0;
  };
  std::size_t header = 0;
  std::size_t records = 0;            ///< SubsystemRecord[subsystems]
  std::size_t consensus_header = 0;
  std::size_t consensus_twist = 0;    ///< (N+1)*6 doubles
  std::vector<std::size_t> scaled_duals;  ///< per subsystem, (N+1)*6 doubles each
  std::size_t initial_state = 0;      ///< nq + nv doubles
  std::size_t references = 0;         ///< reference_size doubles
  std::size_t contact_schedule = 0;   ///< (N+1) * contacts bytes
  std::vector<Slot> slots;
  std::size_t total_size = 0;         ///< bytes of the whole segment
};

/// Offsets for `spec` (validated first; throws std::invalid_argument like LayoutSpec::validate).
SegmentLayout computeLayout(const LayoutSpec& spec);

}  // namespace splitmpc::ipc
