#pragma once
// The keyboard controller's keys: bytes from a terminal in raw mode (one byte per key, arrows as
// the escape sequences ESC [ A..D or ESC O A..D) to the actions of the operator's command.

#include <string>

namespace splitmpc::teleop {

enum class Key {
  kNone,  // an unbound byte, or an escape sequence not complete yet
  kForward, kBackward,        // forward velocity +/- one step
  kLeft, kRight,              // lateral velocity +/- one step (left is +)
  kTurnLeft, kTurnRight,      // yaw rate +/- one step (left, counter-clockwise, is +)
  kStop,                      // velocity and yaw rate 0
  kTrot, kPace, kCrawl, kStand,
  kHigher, kLower,            // base height +/- one step
  kArmToggle,                 // the end-effector target on/off
  kArmForward, kArmBack, kArmLeft, kArmRight, kArmUp, kArmDown,  // move the target one step
  kQuit,
};

/// Turns the byte stream of a raw terminal into keys; an escape sequence spans several calls.
class KeyDecoder {
 public:
  /// Feeds one byte; returns the key it completes, kNone for an unbound byte or within an escape
  /// sequence (an unknown sequence is dropped whole).
  Key feed(unsigned char byte);

 private:
  int escape_ = 0;  // 0 no sequence, 1 after ESC, 2 after ESC [ or ESC O
};

/// The key bindings as lines of help text (one line per group of keys).
std::string keyHelp();

}  // namespace splitmpc::teleop
