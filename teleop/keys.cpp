#include "teleop/keys.hpp"

namespace splitmpc::teleop {

namespace {

Key plain(unsigned char c) {
  switch (c) {
    case 'w': return Key::kForward;
    case 's': return Key::kBackward;
    case 'a': return Key::kLeft;
    case 'd': return Key::kRight;
    case 'j': return Key::kTurnLeft;
    case 'l': return Key::kTurnRight;
    case ' ': return Key::kStop;
    case '1': return Key::kTrot;
    case '2': return Key::kPace;
    case '3': return Key::kCrawl;
    case '4': return Key::kStand;
    case 'r': return Key::kHigher;
    case 'f': return Key::kLower;
    case 'e': return Key::kArmToggle;
    case 'i': return Key::kArmForward;
    case 'k': return Key::kArmBack;
    case 'u': return Key::kArmLeft;
    case 'o': return Key::kArmRight;
    case 'y': return Key::kArmUp;
    case 'h': return Key::kArmDown;
    case 'q':
    case 0x03:  // Ctrl-C (raw mode: no SIGINT from the terminal)
    case 0x04:  // Ctrl-D
      return Key::kQuit;
    default: return Key::kNone;
  }
}

}  // namespace

Key KeyDecoder::feed(unsigned char c) {
  if (escape_ == 1) {
    escape_ = (c == '[' || c == 'O') ? 2 : 0;
    return Key::kNone;
  }
  if (escape_ == 2) {
    if (c >= 0x20 && c <= 0x3F) return Key::kNone;  // parameters of a sequence, e.g. ESC [ 1 ; 5 A
    escape_ = 0;
    switch (c) {
      case 'A': return Key::kForward;
      case 'B': return Key::kBackward;
      case 'C': return Key::kTurnRight;
      case 'D': return Key::kTurnLeft;
      default: return Key::kNone;
    }
  }
  if (c == 0x1B) {
    escape_ = 1;
    return Key::kNone;
  }
  return plain(c);
}

std::string keyHelp() {
  return "w/s or Up/Down  forward velocity +/-     a/d  lateral velocity left/right\n"
         "j/l or Left/Right  turn left/right        space  stop (velocity and yaw rate 0)\n"
         "1 trot  2 pace  3 crawl  4 stand           r/f  base height up/down\n"
         "e  end-effector target on/off;  i/k forward/back  u/o left/right  y/h up/down\n"
         "q or Ctrl-C  stop the robot and quit\n";
}

}  // namespace splitmpc::teleop
