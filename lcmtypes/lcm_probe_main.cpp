// splitmpc_lcm_probe: publishes seeded random instances of every splitmpc LCM
// type on its channel, so that decoders and lcm-spy can be checked without a
// running controller. The values are random test data, not robot data.
//
//   splitmpc_lcm_probe [--url URL] [--rate HZ] [--duration S] [--seed N] [--garbage]
// --garbage also publishes, on ROBOT_STATE and USER_COMMAND, packets that do not decode (random
// bytes, and valid encodings cut short), to check that receivers drop and count them.
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "lcmtypes/lcm_network.hpp"
#include "lcmtypes/sample_messages.hpp"

namespace {

[[noreturn]] void usage(const std::string& error) {
  std::cerr << "splitmpc_lcm_probe: " << error
            << "\nusage: splitmpc_lcm_probe [--url URL] [--rate HZ (0.1..1000)] [--duration S (>0)] [--seed N] [--garbage]\n";
  std::exit(2);
}

double number(const char* flag, const char* text, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(v >= lo && v <= hi))
    usage(std::string(flag) + ": '" + text + "' is not a number in [" + std::to_string(lo) + ", " +
          std::to_string(hi) + "]");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace splitmpc;
  std::string url = lcmtypes::kDefaultUdpmUrl;
  double rate = 10.0, duration = 10.0;
  unsigned long seed = 1;
  bool garbage = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--garbage") {
      garbage = true;
      continue;
    }
    if (i + 1 >= argc) usage("missing value after " + a);
    if (a == "--url") url = argv[++i];
    else if (a == "--rate") rate = number("--rate", argv[++i], 0.1, 1000);
    else if (a == "--duration") duration = number("--duration", argv[++i], 1e-3, 1e6);
    else if (a == "--seed") seed = static_cast<unsigned long>(number("--seed", argv[++i], 0, 4e9));
    else usage("unknown option " + a);
  }
  try {
    lcmtypes::requireSafeLcmUrl(url);
  } catch (const std::exception& e) {
    std::cerr << "splitmpc_lcm_probe: " << e.what() << "\n";
    return 2;
  }
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::cerr << "splitmpc_lcm_probe: cannot open LCM at " << url << "\n";
    return 1;
  }
  std::mt19937_64 rng(seed);
  const auto period = std::chrono::duration<double>(1.0 / rate);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration);
  long published = 0;
  for (auto next = std::chrono::steady_clock::now(); next < end; next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period)) {
    const auto state = lcmtypes::sampleRobotState(rng);
    const auto command = lcmtypes::sampleJointCommand(rng);
    const auto user = lcmtypes::sampleUserCommand(rng);
    const auto telemetry = lcmtypes::sampleTelemetry(rng);
    bool ok = lcm.publish(lcmtypes::kRobotStateChannel, &state) == 0;
    ok = lcm.publish(lcmtypes::kJointCommandChannel, &command) == 0 && ok;
    ok = lcm.publish(lcmtypes::kUserCommandChannel, &user) == 0 && ok;
    ok = lcm.publish(lcmtypes::kTelemetryChannel, &telemetry) == 0 && ok;
    if (!ok) {
      std::cerr << "splitmpc_lcm_probe: publish failed on " << url << "\n";
      return 1;
    }
    published += 4;
    if (garbage) {
      // Random bytes, and a valid state encoding cut short (its hash is right, its arrays are not).
      unsigned char junk[64];
      for (unsigned char& b : junk) b = static_cast<unsigned char>(rng());
      std::vector<unsigned char> cut(static_cast<std::size_t>(state.getEncodedSize()));
      state.encode(cut.data(), 0, static_cast<int>(cut.size()));
      ok = lcm.publish(lcmtypes::kRobotStateChannel, junk, sizeof junk) == 0;
      ok = lcm.publish(lcmtypes::kUserCommandChannel, junk, sizeof junk / 2) == 0 && ok;
      ok = lcm.publish(lcmtypes::kRobotStateChannel, cut.data(), static_cast<unsigned>(cut.size() / 2)) == 0 && ok;
      if (!ok) {
        std::cerr << "splitmpc_lcm_probe: publish failed on " << url << "\n";
        return 1;
      }
      published += 3;
    }
    std::this_thread::sleep_until(next);
  }
  std::cout << "splitmpc_lcm_probe: published " << published << " messages on 4 channels (" << url << ")\n";
  return 0;
}
