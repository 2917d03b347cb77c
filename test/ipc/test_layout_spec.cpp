// LayoutSpec validation, spec hash and the offsets of computeLayout.
#include <catch2/catch.hpp>

#include <algorithm>
#include <utility>

#include "ipc/segment_format.hpp"
#include "ipc_test_util.hpp"

using namespace splitmpc;
using Catch::Matchers::Contains;

namespace {
ipc::LayoutSpec quadrupedSpec() { return test::specFor("quadruped", test::frontHind(), 50); }
}  // namespace

TEST_CASE("specs derived from the robots have the paper's per-node sizes", "[layout]") {
  const ipc::LayoutSpec q = quadrupedSpec();
  REQUIRE(q.subsystems.size() == 2);
  // 37 variables per node for a half quadruped (paper, Sec. III): N nodes with controls + terminal state.
  CHECK(q.subsystems[0].primal_size == 50 * 37 + 25);
  CHECK(q.subsystems[1].primal_size == 50 * 37 + 25);
  CHECK(q.baseTwistSize() == 51 * 6);
  CHECK(q.initialStateSize() == 19 + 18);
  CHECK(q.contactScheduleSize() == 51 * 4);
  CHECK(q.describe() == "robot quadruped, partition front/hind (2 subsystems)");
  const ipc::LayoutSpec a = test::specFor("quadruped_arm", test::frontHindArm(), 50);
  // 31 variables per node for the arm: 13 base + 6 q + 6 v + 6 tau.
  CHECK(a.subsystems[2].primal_size == 50 * 31 + 25);
  CHECK(a.partitionName() == "front/hind/arm");
}

TEST_CASE("invalid specs are refused naming the field, value and expectation", "[layout]") {
  const ipc::LayoutSpec good = quadrupedSpec();
  REQUIRE_NOTHROW(good.validate());
  auto with = [&good](auto change) {
    ipc::LayoutSpec s = good;
    change(s);
    return s;
  };
  CHECK_THROWS_WITH(with([](ipc::LayoutSpec& s) { s.horizon = 0; }).validate(),
                    "LayoutSpec: horizon: 0 (expected > 0)");
  CHECK_THROWS_WITH(with([](ipc::LayoutSpec& s) { s.robot.clear(); }).validate(),
                    "LayoutSpec: robot: is empty (expected a name)");
  CHECK_THROWS_WITH(with([](ipc::LayoutSpec& s) { s.subsystems[1].name = "front"; }).validate(),
                    "LayoutSpec: subsystems[1].name: 'front' appears twice (expected unique names)");
  CHECK_THROWS_WITH(with([](ipc::LayoutSpec& s) { s.subsystems[0].primal_size = -3; }).validate(),
                    "LayoutSpec: subsystems[0].primal_size: -3 (expected > 0)");
  CHECK_THROWS_WITH(with([](ipc::LayoutSpec& s) { s.subsystems[0].name = std::string(40, 'x'); }).validate(),
                    Contains("has 40 characters (expected at most 31)"));
  CHECK_THROWS_WITH(with([](ipc::LayoutSpec& s) { s.subsystems.clear(); }).validate(),
                    "LayoutSpec: subsystems: is empty (expected at least one subsystem)");
  CHECK_THROWS_AS(ipc::computeLayout(with([](ipc::LayoutSpec& s) { s.nv = -1; })), std::invalid_argument);
}

TEST_CASE("the spec hash changes with every field", "[layout]") {
  const ipc::LayoutSpec base = quadrupedSpec();
  const std::uint64_t h = ipc::specHash(base);
  CHECK(ipc::specHash(quadrupedSpec()) == h);
  std::vector<std::pair<const char*, ipc::LayoutSpec>> changed;
  auto add = [&](const char* what, auto change) {
    ipc::LayoutSpec s = base;
    change(s);
    changed.emplace_back(what, s);
  };
  add("robot", [](ipc::LayoutSpec& s) { s.robot = "quadruped_arm"; });
  add("nq", [](ipc::LayoutSpec& s) { s.nq += 1; });
  add("nv", [](ipc::LayoutSpec& s) { s.nv += 1; });
  add("horizon", [](ipc::LayoutSpec& s) { s.horizon += 1; });
  add("contacts", [](ipc::LayoutSpec& s) { s.contacts += 1; });
  add("reference_size", [](ipc::LayoutSpec& s) { s.reference_size += 1; });
  add("name", [](ipc::LayoutSpec& s) { s.subsystems[0].name = "fore"; });
  add("primal", [](ipc::LayoutSpec& s) { s.subsystems[1].primal_size += 1; });
  add("dual", [](ipc::LayoutSpec& s) { s.subsystems[1].dual_size += 1; });
  add("parameter", [](ipc::LayoutSpec& s) { s.subsystems[0].parameter_size += 1; });
  add("price", [](ipc::LayoutSpec& s) { s.subsystems[1].price_size += 1; });
  add("order", [](ipc::LayoutSpec& s) { std::swap(s.subsystems[0], s.subsystems[1]); });
  add("count", [](ipc::LayoutSpec& s) { s.subsystems.pop_back(); });
  for (const auto& [what, spec] : changed) {
    INFO(what);
    CHECK(ipc::specHash(spec) != h);
  }
}

TEST_CASE("layout offsets are aligned, ordered, disjoint and cover every array", "[layout]") {
  for (const ipc::LayoutSpec& spec :
       {quadrupedSpec(), test::specFor("quadruped_arm", test::frontHindArm(), 50),
        test::specFor("quadruped", {{"all", {"L", "R"}}}, 7)}) {
    const ipc::SegmentLayout L = ipc::computeLayout(spec);
    // (offset, bytes) of every region in layout order.
    std::vector<std::pair<std::size_t, std::size_t>> regions;
    const auto doubles = [](std::int64_t n) { return static_cast<std::size_t>(n) * sizeof(double); };
    regions.emplace_back(L.header, sizeof(ipc::detail::SegmentHeader));
    regions.emplace_back(L.records, spec.subsystems.size() * sizeof(ipc::detail::SubsystemRecord));
    regions.emplace_back(L.consensus_header, sizeof(ipc::detail::ConsensusHeader));
    regions.emplace_back(L.consensus_twist, doubles(spec.baseTwistSize()));
    REQUIRE(L.scaled_duals.size() == spec.subsystems.size());
    for (std::size_t o : L.scaled_duals) regions.emplace_back(o, doubles(spec.baseTwistSize()));
    regions.emplace_back(L.initial_state, doubles(spec.initialStateSize()));
    regions.emplace_back(L.references, doubles(spec.reference_size));
    regions.emplace_back(L.contact_schedule, static_cast<std::size_t>(spec.contactScheduleSize()));
    REQUIRE(L.slots.size() == spec.subsystems.size());
    for (std::size_t i = 0; i < L.slots.size(); ++i) {
      regions.emplace_back(L.slots[i].header, sizeof(ipc::detail::SlotHeader));
      regions.emplace_back(L.slots[i].parameters, doubles(spec.subsystems[i].parameter_size));
      regions.emplace_back(L.slots[i].primal, doubles(spec.subsystems[i].primal_size));
      regions.emplace_back(L.slots[i].dual, doubles(spec.subsystems[i].dual_size));
      regions.emplace_back(L.slots[i].twist, doubles(spec.baseTwistSize()));
      regions.emplace_back(L.slots[i].prices, doubles(spec.subsystems[i].price_size));
    }
    INFO(spec.describe());
    CHECK(regions.front().first == 0);
    for (std::size_t r = 0; r < regions.size(); ++r) {
      INFO("region " << r);
      CHECK(regions[r].first % 64 == 0);
      const std::size_t end = regions[r].first + regions[r].second;
      if (r + 1 < regions.size()) CHECK(end <= regions[r + 1].first);
      else CHECK(end <= L.total_size);
    }
    CHECK(L.total_size % 64 == 0);
  }
}
