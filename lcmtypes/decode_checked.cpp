#include "lcmtypes/decode_checked.hpp"

#include <cstdint>

namespace splitmpc::lcmtypes {

namespace {

/// Walks an LCM encoding (big-endian, as lcm_coretypes.h writes it) without decoding it; every
/// step fails (and later steps do nothing) when the packet is too short or a length is impossible.
class Layout {
 public:
  Layout(const void* data, int size) : p_(static_cast<const std::uint8_t*>(data)), size_(size < 0 ? 0 : size) {}

  bool ok() const { return ok_; }

  /// The 8-byte type hash equals `hash`.
  void hash(int64_t hash) {
    std::uint64_t h = 0;
    if (!take(8)) return;
    for (int i = 0; i < 8; ++i) h = (h << 8) | p_[pos_ - 8 + i];
    ok_ = static_cast<int64_t>(h) == hash;
  }

  /// `bytes` of fixed-size fields.
  void skip(std::int64_t bytes) { take(bytes); }

  /// An int32 count followed by count elements of at least `element_bytes` each; returns the count
  /// (0 on failure). The elements are skipped when `skip_elements` (fixed-size elements).
  std::int32_t array(std::int64_t element_bytes, bool skip_elements = true) {
    const std::int32_t n = int32();
    if (!ok_) return 0;
    if (n < 0 || static_cast<std::int64_t>(n) * element_bytes > size_ - pos_) {
      ok_ = false;
      return 0;
    }
    if (skip_elements) take(static_cast<std::int64_t>(n) * element_bytes);
    return n;
  }

  /// An LCM string: int32 length including the terminating 0 (>= 1), then that many bytes.
  void string() {
    const std::int32_t n = int32();
    if (!ok_) return;
    if (n < 1) {
      ok_ = false;
      return;
    }
    take(n);
  }

 private:
  bool take(std::int64_t bytes) {
    if (!ok_ || bytes < 0 || bytes > size_ - pos_) return ok_ = false;
    pos_ += bytes;
    return true;
  }

  std::int32_t int32() {
    if (!take(4)) return 0;
    const std::uint32_t v = (std::uint32_t{p_[pos_ - 4]} << 24) | (std::uint32_t{p_[pos_ - 3]} << 16) |
                            (std::uint32_t{p_[pos_ - 2]} << 8) | std::uint32_t{p_[pos_ - 1]};
    return static_cast<std::int32_t>(v);
  }

  const std::uint8_t* p_;
  std::int64_t size_;
  std::int64_t pos_ = 0;
  bool ok_ = true;
};

template <class Message>
int decodeIfFits(const Layout& layout, const void* data, int size, Message& out) {
  return layout.ok() ? out.decode(data, 0, size) : -1;
}

}  // namespace

// Each walk follows the field order of lcmtypes/<type>.lcm; a changed type changes its hash, and
// the round trips in test/faults/test_fuzz.cpp fail until the walk here follows.

int decodeChecked(const void* data, int size, lcmt_robot_state& out) {
  Layout l(data, size);
  l.hash(lcmt_robot_state::getHash());
  l.skip(8 + 8 + 8);                  // utime, seq, sim_time
  l.array(8);                         // nq, q
  l.array(8);                         // nv, v
  l.skip(8 * (3 + 4 + 3 + 3 + 3));    // base position, quaternion, rpy, linear and angular velocity
  l.array(8);                         // num_joints, joint_torque
  l.array(1 + 8);                     // num_contacts, contact, contact_force_z
  return decodeIfFits(l, data, size, out);
}

int decodeChecked(const void* data, int size, lcmt_user_command& out) {
  Layout l(data, size);
  l.hash(lcmt_user_command::getHash());
  l.skip(8 + 8 * 2 + 8 + 8);  // utime, base_velocity, yaw_rate, base_height
  l.string();                 // gait
  l.skip(1 + 8 * 3);          // has_ee_target, ee_target
  return decodeIfFits(l, data, size, out);
}

int decodeChecked(const void* data, int size, lcmt_joint_command& out) {
  Layout l(data, size);
  l.hash(lcmt_joint_command::getHash());
  l.skip(8 + 8 + 8);  // utime, mpc_tick, state_seq
  l.array(5 * 8);     // num_joints, tau_ff, q_des, v_des, kp, kd
  return decodeIfFits(l, data, size, out);
}

int decodeChecked(const void* data, int size, lcmt_mpc_telemetry& out) {
  Layout l(data, size);
  l.hash(lcmt_mpc_telemetry::getHash());
  l.skip(8 + 8 + 8);  // utime, mpc_tick, state_seq
  l.string();         // mode
  l.array(8);         // admm_iterations, residual_norm
  // num_subsystems: per subsystem a name (>= 5 bytes), solve_time_ms, ipopt_status, ipopt_iterations.
  const std::int32_t subsystems = l.array(5 + 8 + 4 + 4, false);
  for (std::int32_t i = 0; i < subsystems && l.ok(); ++i) l.string();
  l.skip(static_cast<std::int64_t>(subsystems) * (8 + 4 + 4));
  l.skip(8 + 8);  // cycle_wall_ms, deadline_misses
  return decodeIfFits(l, data, size, out);
}

}  // namespace splitmpc::lcmtypes
