#pragma once
// The newest message of a channel, for a receiver whose work per message takes longer than the
// interval between messages (the coordinator against the real-time simulator's 500 Hz states):
// every queued packet is decoded and counted, and only the newest is handed on, so that the
// receiver never works on a stale one while newer ones wait in LCM's queue.
//
//   LatestMessage<lcmt_robot_state> latest;       // its handler: latest.offer(rbuf->data, rbuf->data_size)
//   handleQueued(lcm, 100);                       // wait for one message, then take all that are queued
//   if (const lcmt_robot_state* s = latest.take()) answer(*s);
//
// Nothing allocates once the message's sizes have settled (decoding in place, swapping buffers).

#include <utility>

#include <lcm/lcm-cpp.hpp>

#include "lcmtypes/decode_checked.hpp"

namespace splitmpc::lcmtypes {

template <class Message>
class LatestMessage {
 public:
  /// Decodes a packet (decodeChecked) and keeps it as the newest; a packet that does not decode is
  /// counted and dropped, and the message kept before it stays. Returns whether it decoded.
  bool offer(const void* data, int size) {
    if (decodeChecked(data, size, incoming_) < 0) {
      ++undecodable_;
      return false;
    }
    ++received_;
    if (pending_) ++superseded_;
    std::swap(newest_, incoming_);
    pending_ = true;
    return true;
  }
  /// The newest message not yet taken (valid until the next offer), or nullptr.
  const Message* take() {
    if (!pending_) return nullptr;
    pending_ = false;
    return &newest_;
  }
  long received() const { return received_; }      ///< packets that decoded
  long superseded() const { return superseded_; }  ///< of them, replaced by a newer one before take()
  long undecodable() const { return undecodable_; }

 private:
  Message newest_, incoming_;
  bool pending_ = false;
  long received_ = 0, superseded_ = 0, undecodable_ = 0;
};

/// Waits up to timeout_ms for a message on `lcm` and dispatches it, then dispatches every message
/// already queued, at most max_queued of them (a bound against a flood). Returns the count
/// dispatched, or -1 on an LCM error.
inline int handleQueued(lcm::LCM& lcm, int timeout_ms, int max_queued = 1000) {
  const int first = lcm.handleTimeout(timeout_ms);
  if (first <= 0) return first;
  int n = 1;
  for (; n <= max_queued; ++n) {
    const int r = lcm.handleTimeout(0);
    if (r < 0) return -1;
    if (r == 0) break;
  }
  return n;
}

}  // namespace splitmpc::lcmtypes
