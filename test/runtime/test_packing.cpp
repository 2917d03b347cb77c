// ocp/packing: parameters and references survive the flat layout of the segment
// bitwise, and wrong sizes are refused before anything is written.
#include <catch2/catch.hpp>

#include <random>

#include "common/gait_reference.hpp"
#include "runtime_test_util.hpp"
#include "ocp/packing.hpp"

using namespace splitmpc;

namespace {

template <typename M>
void randomize(M& m, std::mt19937_64& rng) {
  std::normal_distribution<double> d(0.0, 3.0);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = d(rng);
}

}  // namespace

TEST_CASE("packed parameters and references round-trip bitwise", "[packing]") {
  std::mt19937_64 rng(7);
  for (const auto& [robot, partition] : {std::pair<std::string, std::string>{"quadruped", "quadruped_front_hind"},
                                         {"quadruped_arm", "quadruped_arm_front_hind_arm"}}) {
    const runtime::Run run = runtime::loadRun(test::runConfig(robot, partition, 7));
    const std::vector<ocp::OcpProblem> problems = runtime::buildProblems(run);
    for (const ocp::OcpProblem& p : problems) {
      ocp::OcpParameters a = ocp::makeParameters(p), b = ocp::makeParameters(p);
      randomize(a.other_q, rng);
      randomize(a.other_v, rng);
      randomize(a.other_a, rng);
      randomize(a.other_forces, rng);
      randomize(a.twist_target, rng);
      randomize(a.twist_weight, rng);
      a.twist_weight = a.twist_weight.cwiseAbs();  // weights >= 0
      randomize(a.state_target, rng);
      randomize(a.state_weight, rng);
      a.state_weight = a.state_weight.cwiseAbs();
      randomize(a.base_force_scale, rng);
      randomize(a.base_force_reference, rng);
      randomize(a.linear_cost, rng);
      randomize(a.share_offset, rng);
      randomize(a.share_target, rng);
      a.share_tracking_weight = 123.25;
      std::vector<double> buf(static_cast<std::size_t>(ocp::packedParameterSize(p)), -1.0);
      ocp::packParameters(p, a, buf.data());
      ocp::unpackParameters(p, buf.data(), b);
      // Exact: the values are copied, never computed.
      CHECK(b.other_q == a.other_q);
      CHECK(b.other_v == a.other_v);
      CHECK(b.other_a == a.other_a);
      CHECK(b.other_forces == a.other_forces);
      CHECK(b.twist_target == a.twist_target);
      CHECK(b.twist_weight == a.twist_weight);
      CHECK(b.state_target == a.state_target);
      CHECK(b.state_weight == a.state_weight);
      CHECK(b.base_force_scale == a.base_force_scale);
      CHECK(b.base_force_reference == a.base_force_reference);
      CHECK(b.linear_cost == a.linear_cost);
      CHECK(b.share_offset == a.share_offset);
      CHECK(b.share_target == a.share_target);
      CHECK(b.share_tracking_weight == a.share_tracking_weight);
      // Wrong sizes are refused.
      ocp::OcpParameters bad = ocp::makeParameters(p);
      bad.twist_target.resize(6, 3);
      CHECK_THROWS_AS(ocp::packParameters(p, bad, buf.data()), std::invalid_argument);
    }
    const model::Model& md = problems[0].model;
    ocp::Reference r = test::ShippedGait(run.robot, md, 7, 0.01).at(0.3), back = ocp::referenceLike(md, 7);
    randomize(r.base_position, rng);
    randomize(r.posture, rng);
    for (std::size_t e = 0; e < r.end_effector_active.size(); ++e) r.end_effector_active[e] = e % 2 == 0;
    std::vector<double> buf(static_cast<std::size_t>(ocp::packedReferenceSize(md, 7)));
    ocp::packReference(md, 7, r, buf.data());
    ocp::unpackReference(md, 7, buf.data(), back);
    CHECK(back.base_position == r.base_position);
    CHECK(back.base_orientation == r.base_orientation);
    CHECK(back.base_twist == r.base_twist);
    CHECK(back.posture == r.posture);
    for (std::size_t c = 0; c < r.foot_position.size(); ++c) CHECK(back.foot_position[c] == r.foot_position[c]);
    for (std::size_t e = 0; e < r.end_effector_position.size(); ++e) {
      CHECK(back.end_effector_position[e] == r.end_effector_position[e]);
      CHECK(back.end_effector_active[e] == r.end_effector_active[e]);
    }
    ocp::Reference wrong = ocp::referenceLike(md, 6);
    CHECK_THROWS_AS(ocp::unpackReference(md, 7, buf.data(), wrong), std::invalid_argument);
  }
}

TEST_CASE("packed base-row prices round-trip bitwise, and a run without prices ships none", "[packing]") {
  std::mt19937_64 rng(11);
  const runtime::Run run = runtime::loadRun(test::runConfig("quadruped_arm", "quadruped_arm_front_hind_arm", 7));
  const std::vector<ocp::OcpProblem> problems = runtime::buildProblems(run);
  for (const ocp::OcpProblem& shipped : problems) {
    INFO(shipped.subsystem.name);
    ocp::OcpProblem p = shipped;
    p.settings.base_row_prices = true;
    const ocp::BaseRowPrices zero = ocp::makeBaseRowPrices(p);
    ocp::BaseRowPrices a = zero, b = zero;
    for (auto* m : {&a.q, &a.v, &a.a, &a.forces, &a.base_q, &a.base_v, &a.base_a}) randomize(*m, rng);
    const std::int64_t n = a.q.size() + a.v.size() + a.a.size() + a.forces.size() + a.base_q.size() +
                           a.base_v.size() + a.base_a.size();
    REQUIRE(ocp::packedPriceSize(p) == n);
    std::vector<double> buf(static_cast<std::size_t>(n), -1.0);
    ocp::packPrices(p, a, buf.data());
    ocp::unpackPrices(p, buf.data(), b);
    // Exact: the values are copied, never computed.
    for (const auto& [x, y] : {std::pair{&a.q, &b.q}, {&a.v, &b.v}, {&a.a, &b.a}, {&a.forces, &b.forces},
                               {&a.base_q, &b.base_q}, {&a.base_v, &b.base_v}, {&a.base_a, &b.base_a}})
      CHECK(*x == *y);
    ocp::BaseRowPrices bad = zero;
    bad.forces.resize(3, 7);
    CHECK_THROWS_AS(ocp::packPrices(p, bad, buf.data()), std::invalid_argument);
    CHECK_THROWS_AS(ocp::unpackPrices(p, buf.data(), bad), std::invalid_argument);
    p.settings.base_row_prices = false;
    CHECK(ocp::packedPriceSize(p) == 0);
  }
}
