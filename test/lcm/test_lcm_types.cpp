// Every splitmpc LCM type round-trips through memq:// (in-process) and through
// udpm:// (multicast on loopback; this executable runs under scripts/netns-run,
// see CMakeLists.txt, so no packet can leave the private namespace).
#include <catch2/catch.hpp>

#include <lcm/lcm-cpp.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "lcmtypes/lcm_network.hpp"
#include "lcmtypes/sample_messages.hpp"

using namespace splitmpc;

namespace {

template <class Msg>
std::vector<uint8_t> encode(const Msg& m) {
  std::vector<uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  REQUIRE(m.encode(buf.data(), 0, static_cast<int>(buf.size())) == static_cast<int>(buf.size()));
  return buf;
}

// Publishes `sent` on `channel` and waits (at most 2 s) for it to come back.
// The LCM encoding is a fixed function of every field, so equal encodings mean
// every field (and every variable-array length) came back unchanged.
template <class Msg>
Msg roundTrip(lcm::LCM& lcm, const std::string& channel, const Msg& sent) {
  struct Sink {
    Msg last;
    int count = 0;
    void handle(const lcm::ReceiveBuffer*, const std::string&, const Msg* m) {
      last = *m;
      ++count;
    }
  } sink;
  lcm::Subscription* sub = lcm.subscribe(channel, &Sink::handle, &sink);
  REQUIRE(sub != nullptr);
  REQUIRE(lcm.publish(channel, &sent) == 0);
  for (int i = 0; i < 20 && sink.count == 0; ++i) lcm.handleTimeout(100);
  lcm.unsubscribe(sub);
  REQUIRE(sink.count == 1);
  return sink.last;
}

template <class Msg, class Sample>
void checkType(lcm::LCM& lcm, const std::string& channel, Sample sample) {
  std::mt19937_64 rng(20261214);  // fixed seed: the same messages every run
  for (int trial = 0; trial < 10; ++trial) {
    const Msg sent = sample(rng);
    const Msg got = roundTrip(lcm, channel, sent);
    CHECK(got.utime == sent.utime);
    CHECK(encode(got) == encode(sent));
  }
}

void checkAllTypes(const std::string& url) {
  lcm::LCM lcm(url);
  REQUIRE(lcm.good());
  checkType<lcmt_robot_state>(lcm, lcmtypes::kRobotStateChannel, lcmtypes::sampleRobotState);
  checkType<lcmt_joint_command>(lcm, lcmtypes::kJointCommandChannel, lcmtypes::sampleJointCommand);
  checkType<lcmt_user_command>(lcm, lcmtypes::kUserCommandChannel, lcmtypes::sampleUserCommand);
  checkType<lcmt_mpc_telemetry>(lcm, lcmtypes::kTelemetryChannel, lcmtypes::sampleTelemetry);
}

}  // namespace

TEST_CASE("every message type round-trips through memq://", "[lcm]") { checkAllTypes("memq://"); }

TEST_CASE("every message type round-trips through udpm:// inside the private namespace", "[lcm]") {
  // Guard first: if this process could reach a real network, fail rather than send.
  std::string interfaces;
  REQUIRE(lcmtypes::networkIsIsolated(&interfaces));
  INFO("interfaces: " << interfaces);
  checkAllTypes(lcmtypes::kDefaultUdpmUrl);
}

TEST_CASE("variable arrays keep their explicit counts", "[lcm]") {
  lcmt_robot_state m{};
  m.num_joints = 3;
  m.nq = 10;
  m.nv = 9;
  m.q.assign(10, 0.5);
  m.v.assign(9, -0.25);
  m.joint_torque = {1.0, 2.0, 3.0};
  m.num_contacts = 2;
  m.contact = {1, 0};
  m.contact_force_z = {80.0, 0.0};
  std::vector<uint8_t> buf = encode(m);
  lcmt_robot_state back;
  REQUIRE(back.decode(buf.data(), 0, static_cast<int>(buf.size())) == static_cast<int>(buf.size()));
  CHECK(back.q.size() == 10);
  CHECK(back.v.size() == 9);
  CHECK(back.contact == std::vector<int8_t>{1, 0});  // LCM booleans are int8_t in C++
  CHECK(back.joint_torque[2] == 3.0);
  // A truncated buffer must be refused, not read past its end.
  CHECK(back.decode(buf.data(), 0, static_cast<int>(buf.size()) - 1) < 0);
}

TEST_CASE("udpm is refused where another interface is visible", "[lcm]") {
  namespace fs = std::filesystem;
  const fs::path fake = fs::temp_directory_path() / ("splitmpc_fake_net_dev_" + std::to_string(::getpid()));
  const std::string header =
      "Inter-|   Receive                            |  Transmit\n"
      " face |bytes    packets errs drop fifo frame compressed multicast|bytes    packets\n";
  std::ofstream(fake) << header << "    lo:  100  2 0 0 0 0 0 0  100  2 0 0 0 0 0 0\n";
  CHECK(lcmtypes::networkIsIsolated(nullptr, fake.string()));
  CHECK_NOTHROW(lcmtypes::requireSafeLcmUrl(lcmtypes::kDefaultUdpmUrl, fake.string()));

  std::ofstream(fake) << header << "    lo:  100  2 0 0 0 0 0 0  100  2 0 0 0 0 0 0\n"
                      << "  eth0: 9000 50 0 0 0 0 0 0 9000 50 0 0 0 0 0 0\n";
  std::string interfaces;
  CHECK_FALSE(lcmtypes::networkIsIsolated(&interfaces, fake.string()));
  CHECK(interfaces == "lo, eth0");
  CHECK_THROWS_WITH(lcmtypes::requireSafeLcmUrl(lcmtypes::kDefaultUdpmUrl, fake.string()),
                    Catch::Contains("private network namespace") && Catch::Contains("eth0"));
  CHECK_THROWS(lcmtypes::requireSafeLcmUrl("", fake.string()));  // LCM's default is udpm too
  CHECK_NOTHROW(lcmtypes::requireSafeLcmUrl("memq://", fake.string()));
  fs::remove(fake);
  // An unreadable file never counts as isolated.
  CHECK_FALSE(lcmtypes::networkIsIsolated(nullptr, fake.string()));
}
