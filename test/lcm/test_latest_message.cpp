// LatestMessage and handleQueued (lcmtypes/latest_message.hpp): of the packets queued on a channel,
// every one is decoded and counted and only the newest is handed on; an undecodable packet never
// replaces a good one. Through memq:// (in-process LCM, a real queue and dispatch).
#include <catch2/catch.hpp>

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "lcmtypes/latest_message.hpp"
#include "lcmtypes/lcm_network.hpp"
#include "lcmtypes/sample_messages.hpp"

using namespace splitmpc;

namespace {

std::vector<uint8_t> encode(const lcmt_robot_state& m) {
  std::vector<uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  REQUIRE(m.encode(buf.data(), 0, static_cast<int>(buf.size())) == static_cast<int>(buf.size()));
  return buf;
}

struct Receiver {
  lcmtypes::LatestMessage<lcmt_robot_state> latest;
  void onRaw(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    latest.offer(rbuf->data, static_cast<int>(rbuf->data_size));
  }
};

}  // namespace

TEST_CASE("of the queued states only the newest is handed on, undecodable packets dropped", "[lcm]") {
  lcm::LCM lcm("memq://");
  REQUIRE(lcm.good());
  Receiver rx;
  const std::string channel = lcmtypes::kRobotStateChannel;
  lcm.subscribe(channel, &Receiver::onRaw, &rx);
  std::mt19937_64 rng(20261220);  // fixed seed: the same messages every run
  std::vector<lcmt_robot_state> sent;
  for (int i = 0; i < 3; ++i) {
    sent.push_back(lcmtypes::sampleRobotState(rng));
    sent.back().seq = i + 1;
    REQUIRE(lcm.publish(channel, &sent.back()) == 0);
  }
  // A truncated encoding of a fourth state after the good ones.
  const std::vector<uint8_t> fourth = encode(lcmtypes::sampleRobotState(rng));
  const std::vector<uint8_t> cut(fourth.begin(), fourth.begin() + 20);
  REQUIRE(lcm.publish(channel, cut.data(), static_cast<unsigned>(cut.size())) == 0);

  CHECK(lcmtypes::handleQueued(lcm, 100) == 4);
  const lcmt_robot_state* got = rx.latest.take();
  REQUIRE(got != nullptr);
  CHECK(got->seq == 3);
  CHECK(encode(*got) == encode(sent[2]));
  CHECK(rx.latest.take() == nullptr);  // taken once
  CHECK(rx.latest.received() == 3);
  CHECK(rx.latest.superseded() == 2);
  CHECK(rx.latest.undecodable() == 1);

  // Nothing queued: the wait times out, nothing to take.
  CHECK(lcmtypes::handleQueued(lcm, 0) == 0);
  CHECK(rx.latest.take() == nullptr);

  // A flood is taken in bounded rounds: at most 1 + max_queued messages per call.
  for (int i = 0; i < 5; ++i) {
    sent[0].seq = 10 + i;
    REQUIRE(lcm.publish(channel, &sent[0]) == 0);
  }
  CHECK(lcmtypes::handleQueued(lcm, 100, 2) == 3);
  CHECK(rx.latest.take()->seq == 12);
  CHECK(lcmtypes::handleQueued(lcm, 100, 2) == 2);
  CHECK(rx.latest.take()->seq == 14);
  CHECK(rx.latest.superseded() == 2 + 2 + 1);
}
