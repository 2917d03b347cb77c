// Suite `lcm`: publish-to-handler latency of one lcmt_robot_state (18 joints,
// 4 contacts) in one process, through memq:// and through udpm:// on loopback
// inside the private namespace (scripts/bench runs suites under netns-run).
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <iostream>
#include <random>
#include <vector>

#include "bench/report.hpp"
#include "lcmtypes/lcm_network.hpp"
#include "lcmtypes/sample_messages.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Sink {
  int received = 0;
  void handle(const lcm::ReceiveBuffer*, const std::string&, const splitmpc::lcmt_robot_state*) { ++received; }
};

// Round-trip times in microseconds for `n` messages, after `warmup` untimed ones.
std::vector<double> roundTrips(const std::string& url, int n, int warmup) {
  lcm::LCM lcm(url);
  if (!lcm.good()) throw std::runtime_error("cannot open LCM at " + url);
  std::mt19937_64 rng(7);
  splitmpc::lcmt_robot_state msg = splitmpc::lcmtypes::sampleRobotState(rng);
  msg.num_joints = 12;
  msg.nq = 19;
  msg.nv = 18;
  msg.q.assign(19, 0.1);
  msg.v.assign(18, 0.2);
  msg.joint_torque.assign(12, 1.0);
  msg.num_contacts = 4;
  msg.contact.assign(4, 1);
  msg.contact_force_z.assign(4, 50.0);
  Sink sink;
  lcm.subscribe(splitmpc::lcmtypes::kRobotStateChannel, &Sink::handle, &sink);
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n + warmup; ++i) {
    const int before = sink.received;
    const auto t0 = Clock::now();
    lcm.publish(splitmpc::lcmtypes::kRobotStateChannel, &msg);
    while (sink.received == before)
      if (lcm.handleTimeout(1000) <= 0) throw std::runtime_error("message lost on " + url);
    const auto t1 = Clock::now();
    if (i >= warmup) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  return us;
}

}  // namespace

int main(int argc, char** argv) {
  if (const int rc = splitmpc::bench::checkArguments(argc, argv, "lcm", "Publish-to-handler latency of one lcmt_robot_state through memq:// and udpm:// on loopback.", {}); rc >= 0) return rc;
  using namespace splitmpc;
  bench::pinToCore(0);
  bench::Report report("lcm", 1);
  try {
    lcmtypes::requireSafeLcmUrl(lcmtypes::kDefaultUdpmUrl);
    for (const auto& [name, url] : {std::pair<std::string, std::string>{"memq", "memq://"},
                                    {"udpm", lcmtypes::kDefaultUdpmUrl}}) {
      const auto s = bench::summarize(roundTrips(url, 5000, 200));
      report.add("lcm." + name + "_roundtrip_p50_us", s.p50, "us", "robot_state, 18 dof, publish to handler");
      report.add("lcm." + name + "_roundtrip_p99_us", s.p99, "us");
    }
    report.write(bench::outputDir(argc, argv));
  } catch (const std::exception& e) {
    std::cerr << "bench lcm: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
