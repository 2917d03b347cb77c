// teleop/keys: bytes of a raw terminal to keys.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "teleop/keys.hpp"

using splitmpc::teleop::Key;
using splitmpc::teleop::KeyDecoder;

namespace {
std::vector<Key> decode(const std::string& bytes) {
  KeyDecoder d;
  std::vector<Key> keys;
  for (unsigned char c : bytes) {
    const Key k = d.feed(c);
    if (k != Key::kNone) keys.push_back(k);
  }
  return keys;
}
}  // namespace

TEST_CASE("letters, digits and space are the bound keys", "[operator]") {
  CHECK(decode("wsadjl ") == std::vector<Key>{Key::kForward, Key::kBackward, Key::kLeft, Key::kRight, Key::kTurnLeft,
                                               Key::kTurnRight, Key::kStop});
  CHECK(decode("1234") == std::vector<Key>{Key::kTrot, Key::kPace, Key::kCrawl, Key::kStand});
  CHECK(decode("rfeikuoyh") == std::vector<Key>{Key::kHigher, Key::kLower, Key::kArmToggle, Key::kArmForward, Key::kArmBack,
                                                Key::kArmLeft, Key::kArmRight, Key::kArmUp, Key::kArmDown});
  CHECK(decode("q") == std::vector<Key>{Key::kQuit});
  CHECK(decode("\x03") == std::vector<Key>{Key::kQuit});  // Ctrl-C in raw mode
  CHECK(decode("\x04") == std::vector<Key>{Key::kQuit});  // Ctrl-D
  CHECK(decode("xzW9\n\t").empty());                      // unbound
}

TEST_CASE("arrows arrive as escape sequences over several bytes", "[operator]") {
  CHECK(decode("\x1b[A\x1b[B\x1b[C\x1b[D") == std::vector<Key>{Key::kForward, Key::kBackward, Key::kTurnRight, Key::kTurnLeft});
  CHECK(decode("\x1bOA") == std::vector<Key>{Key::kForward});           // application cursor mode
  CHECK(decode("\x1b[1;5A") == std::vector<Key>{Key::kForward});        // with a modifier parameter
  // An unknown sequence is dropped whole (its final byte is not taken for a key); a byte after a
  // lone ESC is dropped with it; decoding goes on after either.
  CHECK(decode("\x1b[15~w") == std::vector<Key>{Key::kForward});
  CHECK(decode("\x1bww") == std::vector<Key>{Key::kForward});
  KeyDecoder d;
  CHECK(d.feed(0x1b) == Key::kNone);
  CHECK(d.feed('[') == Key::kNone);
  CHECK(d.feed('A') == Key::kForward);
}

TEST_CASE("the help names every group of keys", "[operator]") {
  const std::string h = splitmpc::teleop::keyHelp();
  for (const char* s : {"w/s", "a/d", "j/l", "space", "1 trot", "2 pace", "3 crawl", "4 stand", "r/f", "e ", "q or Ctrl-C"}) {
    INFO(s);
    CHECK(h.find(s) != std::string::npos);
  }
}
