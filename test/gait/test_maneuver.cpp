// Maneuvers (gait/maneuver.hpp) with the shipped config/maneuvers/stand_up.yaml (and the end of
// stand_up_and_down.yaml): the schedule of its phases, the pivot feet kept where they stood, the base twist the derivative of the base
// pose, the poses of the phases' ends reached, the generator handing over to the maneuver from the
// measured base; bad files refused naming file, key and value; a fill allocates nothing.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <Eigen/Geometry>

#include "common/alloc_counter.hpp"
#include "gait/gait.hpp"
#include "gait/maneuver.hpp"
#include "model/config_error.hpp"
#include "model/kinematics.hpp"

using namespace splitmpc;
using Catch::Matchers::Contains;

namespace {

struct Setup {
  model::RobotDescription robot = model::loadRobotDescription(model::robotYamlPath("quadruped"));
  model::Model md = model::buildModel(robot);
  gait::ManeuverSettings settings = gait::loadManeuverSettings(gait::maneuverPath("stand_up"));
};

/// World height (m) of the foot centres standing: the foot radius.
double nominalHeight(const Setup& s) { return ocp::nominalFootPositions(s.robot, s.md)(2, 0); }

/// Nose-up pitch (rad) of a quaternion (w x y z) without roll.
double pitchUp(const Eigen::Vector4d& q) { return -std::asin(std::clamp(2.0 * (q[0] * q[2] - q[3] * q[1]), -1.0, 1.0)); }

}  // namespace

TEST_CASE("stand_up: the phases' schedule, the pivot feet fixed, the phases' poses reached", "[gait]") {
  Setup s;
  gait::ManeuverReference m(s.robot, s.md, s.settings);
  double total = 0.0;
  for (const auto& p : s.settings.phases) total += p.duration;
  CHECK(m.duration() == Approx(total).epsilon(1e-12));
  REQUIRE(s.settings.pivot == std::vector<std::string>{"LH", "RH"});
  REQUIRE(s.settings.phases.size() == 7);
  REQUIRE(s.settings.phases[3].stepping == std::vector<std::string>{"LH", "RH"});
  const double stepping_from = s.settings.phases[0].duration + s.settings.phases[1].duration + s.settings.phases[2].duration;
  const Eigen::Matrix3Xd nominal = ocp::nominalFootPositions(s.robot, s.md);
  const Eigen::Vector2d start(0.3, -0.2);
  const double yaw = 0.4;
  m.start(start, yaw);
  ocp::Reference r = ocp::standingReference(s.robot, s.md, 0);
  model::Data data(s.md);
  double max_pitch = 0.0;
  // Every 10 ms up to the stepping (settle, push, rear): the base xy given to fill is not used.
  for (double t = 0.0; t < stepping_from; t += 0.01) {
    m.fill(t, 0.01, Eigen::Vector2d(5.0, 5.0), r);
    const auto& stance = s.settings.phases[static_cast<std::size_t>(m.phaseAt(t))].stance;
    for (std::size_t c = 0; c < s.robot.contacts.size(); ++c) {
      const bool in = std::find(stance.begin(), stance.end(), s.robot.contacts[c].name) != stance.end();
      CHECK(r.stance(static_cast<Eigen::Index>(c), 0) == in);
    }
    // The pivot feet (LH, RH) stay at their nominal places around the start pose: 1e-9 m covers
    // the rounding of the forward kinematics.
    for (int c : {2, 3}) {
      Eigen::Vector3d expected;
      expected.head<2>() = start + Eigen::Rotation2Dd(yaw) * nominal.col(c).head<2>();
      expected[2] = nominal(2, c);
      CHECK((r.foot_position[static_cast<std::size_t>(c)].col(0) - expected).norm() < 1e-9);
    }
    // The reference is one configuration: the forward kinematics of its base pose and posture
    // puts the feet where foot_position says.
    Eigen::VectorXd q(s.robot.nq());
    q << r.base_position.col(0), r.base_orientation.col(0), r.posture.col(0);
    model::forwardKinematics(s.md, data, q);
    for (std::size_t c = 0; c < s.robot.contacts.size(); ++c)
      CHECK((model::updateFramePlacement(s.md, data, s.md.contact_frames[c]).p - r.foot_position[c].col(0)).norm() < 1e-9);
    CHECK(pitchUp(r.base_orientation.col(0)) == Approx(m.pitchAt(t)).margin(1e-9));
    max_pitch = std::max(max_pitch, m.pitchAt(t));
  }
  // The rear's end pose: pitch 1.25 rad, held through the stepping and the walk.
  CHECK(m.pitchAt(stepping_from) == Approx(1.25).margin(1e-12));
  CHECK(m.pitchAt(m.duration() + 1.0) == Approx(1.25).margin(1e-12));
  CHECK(max_pitch <= 1.25 + 1e-12);
  CHECK(s.settings.hold_pitch == 1.2);
  // The walk: 0.2 m/s over 4 + 6 + 4 periods of 0.74 s, rising and falling along smoothsteps
  // (half the speed on average over each ramp): 0.1 x 2.96 + 0.2 x 4.44 + 0.1 x 2.96 m.
  CHECK(m.distanceAt(m.duration()) == Approx(0.1 * 2.96 + 0.2 * 4.44 + 0.1 * 2.96).margin(1e-9));
  CHECK(m.distanceAt(stepping_from + s.settings.phases[3].duration) == 0.0);
}

TEST_CASE("stand_up_and_down ends standing on four feet", "[gait]") {
  Setup s;
  gait::ManeuverReference m(s.robot, s.md, gait::loadManeuverSettings(gait::maneuverPath("stand_up_and_down")));
  m.start(Eigen::Vector2d::Zero(), 0.0);
  ocp::Reference r = ocp::standingReference(s.robot, s.md, 0);
  // After the end: the nominal posture, pitch 0, the base at the nominal height above the pivot
  // (the stepping's measured-base offset aside: none here, no fill in the stepping).
  m.fill(m.duration() + 0.5, 0.01, Eigen::Vector2d::Zero(), r);
  CHECK(r.stanceCount(0) == 4);
  CHECK(m.pitchAt(m.duration() + 0.5) == 0.0);
  CHECK((r.posture.col(0) - s.robot.nominal_posture).norm() < 1e-12);
  CHECK(r.base_position(2, 0) == Approx(s.robot.nominal_base_height).margin(1e-9));
  CHECK(m.distanceAt(m.duration()) == 0.0);
}

TEST_CASE("stand_up: the hind feet step in turn, the reference follows the measured base", "[gait]") {
  Setup s;
  gait::ManeuverReference m(s.robot, s.md, s.settings);
  m.start(Eigen::Vector2d::Zero(), 0.0);
  const gait::ManeuverPhase& hold = s.settings.phases[3];
  const double from = s.settings.phases[0].duration + s.settings.phases[1].duration + s.settings.phases[2].duration;
  const double T = hold.step_period, duty = hold.step_duty;
  const int N = 100;
  ocp::Reference r = ocp::standingReference(s.robot, s.md, N);
  model::Data data(s.md);
  // One fill from the hold's start: node k at from + k dt covers 1.35 periods.
  const double dt = 0.01;
  const Eigen::Vector2d base(0.02, -0.01);
  m.fill(from, dt, base, r);
  CHECK((r.base_position.col(0).head<2>() - base).norm() < 1e-12);
  int lifts[2] = {0, 0};
  for (int k = 0; k <= N; ++k) {
    const double u = k * dt / T;
    for (int j = 0; j < 2; ++j) {
      const int c = 2 + j;  // LH, RH: offsets 0 and 1/2
      const double f = u + 0.5 * j - std::floor(u + 0.5 * j);
      INFO("node " << k << ", contact " << c);
      // Away from the switching instants (1e-9 of a period), the schedule of the phase.
      if (std::abs(f - duty) > 1e-9 && f > 1e-9) CHECK(r.stance(c, k) == (f < duty));
      if (k > 0 && r.stance(c, k - 1) && !r.stance(c, k)) ++lifts[j];
      // A foot on the ground stays where it touched down (within the fill).
      if (k > 0 && r.stance(c, k) && r.stance(c, k - 1))
        CHECK((r.foot_position[static_cast<std::size_t>(c)].col(k) - r.foot_position[static_cast<std::size_t>(c)].col(k - 1)).norm() < 1e-12);
      // Mid-swing: the apex, step_height above the ground.
      if (std::abs(f - (1.0 + duty) / 2) < 1e-9)
        CHECK(r.foot_position[static_cast<std::size_t>(c)](2, k) == Approx(nominalHeight(s) + hold.step_height).margin(1e-9));
    }
    // Both hind feet down at the start; the front feet where the configuration puts them.
    Eigen::VectorXd q(s.robot.nq());
    q << r.base_position.col(k), r.base_orientation.col(k), r.posture.col(k);
    model::forwardKinematics(s.md, data, q);
    for (std::size_t c = 0; c < 2; ++c) {
      CHECK_FALSE(r.stance(static_cast<Eigen::Index>(c), k));
      CHECK((model::updateFramePlacement(s.md, data, s.md.contact_frames[c]).p - r.foot_position[c].col(k)).norm() < 1e-9);
    }
  }
  CHECK(r.stanceCount(0) == 2);
  CHECK(lifts[0] == 1);  // LH lifts at 0.65 T, RH at 0.15 T and again at 1.15 T
  CHECK(lifts[1] == 2);
  // Another measured base moves the whole reference by the difference.
  ocp::Reference r2 = r;
  const Eigen::Vector2d moved = base + Eigen::Vector2d(-0.05, 0.03);
  m.fill(from, dt, moved, r2);
  for (int k = 0; k <= N; ++k) {
    CHECK((r2.base_position.col(k).head<2>() - r.base_position.col(k).head<2>() - (moved - base)).norm() < 1e-12);
    for (std::size_t c = 0; c < 4; ++c)
      CHECK((r2.foot_position[c].col(k).head<2>() - r.foot_position[c].col(k).head<2>() - (moved - base)).norm() < 1e-12);
  }
}

TEST_CASE("stand_up: the base twist is the time derivative of the base pose", "[gait]") {
  Setup s;
  gait::ManeuverReference m(s.robot, s.md, s.settings);
  m.start(Eigen::Vector2d::Zero(), 0.0);
  ocp::Reference r = ocp::standingReference(s.robot, s.md, 50);
  const double dt = 0.01;
  for (double t0 : {0.0, 0.6, 1.0}) {  // settle/push, push/rear, rear/hold
    m.fill(t0, dt, Eigen::Vector2d::Zero(), r);
    for (int k = 1; k < 50; ++k) {
      // Across a phase boundary the acceleration jumps (one smoothstep ends, the next begins) and
      // the 2-node difference is off by about the jump times dt / 4: those nodes are skipped.
      if (m.phaseAt(t0 + (k - 1) * dt) != m.phaseAt(t0 + (k + 1) * dt)) continue;
      const Eigen::Vector4d& qk = r.base_orientation.col(k);
      const Eigen::Matrix3d R = Eigen::Quaterniond(qk[0], qk[1], qk[2], qk[3]).toRotationMatrix();
      const Eigen::Vector3d v = R.transpose() * (r.base_position.col(k + 1) - r.base_position.col(k - 1)) / (2 * dt);
      const double w = -(pitchUp(r.base_orientation.col(k + 1)) - pitchUp(r.base_orientation.col(k - 1))) / (2 * dt);
      // Central differences over 2 nodes against the reference's 1 ms ones: the base moves along
      // smoothsteps of 0.4 s or more (jerk below 2e3 m/s^3 here), so they agree to 5e-3.
      CHECK((r.base_twist.col(k).head<3>() - v).norm() < 5e-3);
      CHECK(std::abs(r.base_twist(4, k) - w) < 5e-3);
      CHECK(std::abs(r.base_twist(3, k)) + std::abs(r.base_twist(5, k)) == 0.0);
    }
  }
}

TEST_CASE("a phase's velocity moves the pivot along the heading by its integral", "[gait]") {
  Setup s;
  const std::string f = "/tmp/splitmpc_test_maneuver_walk_" + std::to_string(::getpid()) + ".yaml";
  {
    std::ofstream(f) << "pivot: [LH, RH]\nphases:\n"
                        "  - {name: go, duration: 1.48, stance: [LF, RF], velocity: 0.2,\n"
                        "     stepping: {contacts: [LH, RH], period: 0.74, duty: 0.65, height: 0.05}}\n"
                        "  - {name: on, duration: 1.0, stance: [LF, RF, LH, RH], velocity: 0.2}\n";
  }
  gait::ManeuverReference m(s.robot, s.md, gait::loadManeuverSettings(f));
  std::remove(f.c_str());
  // The velocity rises along a smoothstep over the first phase (mean 0.1 m/s), then stays.
  CHECK(m.distanceAt(0.0) == 0.0);
  CHECK(m.distanceAt(0.74) == Approx(1.48 * 0.2 * (0.125 - 0.03125)).margin(1e-12));  // u = 1/2: u^3 - u^4 / 2
  CHECK(m.distanceAt(1.48) == Approx(0.148).margin(1e-12));
  CHECK(m.distanceAt(2.48) == Approx(0.348).margin(1e-12));
  CHECK(m.distanceAt(3.48) == Approx(0.548).margin(1e-12));  // the last velocity goes on
  double numeric = 0.0;
  for (int i = 0; i < 1480; ++i) {
    const double t = (i + 0.5) * 1e-3, u = t / 1.48;
    numeric += 1e-3 * 0.2 * u * u * (3 - 2 * u);
  }
  CHECK(m.distanceAt(1.48) == Approx(numeric).margin(1e-8));
}

TEST_CASE("the generator hands over to the maneuver from the measured base", "[gait]") {
  Setup s;
  gait::ReferenceGenerator gen(s.robot, s.md, 20, 0.01, gait::loadGaitSettings(gait::defaultGaitSettingsPath()));
  gen.setManeuver(s.settings);
  REQUIRE(gen.maneuver() != nullptr);
  Eigen::VectorXd q = s.robot.nominalConfiguration();
  q[0] = 1.0;
  q[1] = 2.0;
  const double yaw = -0.3;
  q.segment<4>(3) << std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2);
  ocp::Reference r;
  gen.fill(10.0, q, r);  // the maneuver's clock starts here
  CHECK(gen.timeSinceStart(11.5) == 1.5);
  CHECK(r.base_position(0, 0) == Approx(1.0).margin(1e-9));
  CHECK(r.base_position(1, 0) == Approx(2.0).margin(1e-9));
  CHECK(gait::yawOf(r.base_orientation.col(0)) == Approx(yaw).margin(1e-12));
  gen.fill(11.2, q, r);  // in the rear: hind feet only, pitching up
  CHECK(r.stanceCount(0) == 2);
  CHECK(r.stance(0, 0) == false);
  CHECK(pitchUp(r.base_orientation.col(0)) == Approx(gen.maneuver()->pitchAt(1.2)).margin(1e-9));
  CHECK(gen.maneuver()->pitchAt(1.2) > 1.0);
}

TEST_CASE("bad maneuver files are refused naming file, key and value", "[gait]") {
  Setup s;
  const std::string f = "/tmp/splitmpc_test_maneuver_" + std::to_string(::getpid()) + ".yaml";
  auto refused = [&](const std::string& text) {
    { std::ofstream(f) << text; }
    try {
      gait::ManeuverReference m(s.robot, s.md, gait::loadManeuverSettings(f));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string head = "pivot: [LH, RH]\nphases:\n";
  CHECK(refused(head + "  - {name: a, duration: 1, stance: [LH, RH], pitch: 0.5, posture: {LF_HFE: 1.0}}\n") == "accepted");
  CHECK_THAT(refused(head + "  - {name: a, duration: 1, stance: [LH, RH]}\nspeed: 1\n"),
             Contains(f) && Contains("speed") && Contains("unknown key"));
  CHECK_THAT(refused("phases:\n  - {name: a, duration: 1, stance: [LH]}\n"), Contains("pivot: missing"));
  CHECK_THAT(refused(head + "  - {name: up, duration: 0, stance: [LH, RH]}\n"),
             Contains("phases[0] (up).duration") && Contains("0 (expected s in (0, 600])"));
  CHECK_THAT(refused(head + "  - {name: up, stance: [LH, RH]}\n"), Contains("phases[0] (up).duration") && Contains("missing"));
  CHECK_THAT(refused(head + "  - {name: up, duration: 1, stance: [LH]}\n"),
             Contains("phases[0] (up).stance") && Contains("pivot contact 'RH'"));
  const std::string stepping = "stepping: {contacts: [LH, RH], period: 0.5, duty: 0.6, height: 0.05}";
  CHECK(refused(head + "  - {name: s, duration: 1, stance: [], " + stepping + "}\n") == "accepted");
  CHECK_THAT(refused(head + "  - {name: s, duration: 1.2, stance: [], " + stepping + "}\n"),
             Contains("(s).duration") && Contains("1.2 (expected a whole number of stepping periods of 0.5 s)"));
  CHECK_THAT(refused(head + "  - {name: s, duration: 1, stance: [LH], " + stepping + "}\n"),
             Contains("'LH' is also in stance"));
  CHECK_THAT(refused(head + "  - {name: s, duration: 1, stance: [], stepping: {contacts: [LH, RH], period: 0.5}}\n"),
             Contains("(s).stepping") && Contains("incomplete"));
  CHECK_THAT(refused(head + "  - {name: s, duration: 1, stance: [], stepping: {contacts: [LH, RH], period: 0.5, duty: 1, height: 0}}\n"),
             Contains("(s).stepping.duty") && Contains("1 (expected a stance share in (0, 1))"));
  CHECK_THAT(refused(head + "  - {name: s, duration: 1, stance: [LH, RH], velocity: 3}\n"),
             Contains("(s).velocity") && Contains("3 (expected m/s in [-2, 2])"));
  CHECK_THAT(refused(head + "  - {name: up, duration: 1, stance: [LH, RH, XX]}\n"),
             Contains("'XX' is not a contact of quadruped"));
  CHECK_THAT(refused(head + "  - {name: up, duration: 1, stance: [LH, RH], posture: {LF_KNEE: 1}}\n"),
             Contains("'LF_KNEE' is not a joint of quadruped"));
  CHECK_THAT(refused(head + "  - {name: up, duration: 1, stance: [LH, RH], posture: {LF_KFE: 0.5}}\n"),
             Contains("posture.LF_KFE: 0.5 (expected rad within the joint's limits [-2.775, -0.611])"));
  CHECK_THAT(refused(head + "  - {name: up, duration: 1, stance: [LH, RH], pitch: 2}\n"), Contains("(up).pitch") && Contains("2 (expected rad in (-1.5, 1.5))"));
  CHECK_THAT(refused("fall_tilt: 1.0\nhold_pitch: 1.2\n" + head + "  - {name: a, duration: 1, stance: [LH, RH]}\n"),
             Contains("hold_pitch") && Contains("1.2 (expected rad in [0, fall_tilt 1))"));
  CHECK_THAT(refused("pivot: [LH, RH]\nphases: []\n"), Contains("phases") && Contains("non-empty list"));
  std::remove(f.c_str());
}

TEST_CASE("a maneuver's fill allocates nothing after the first", "[gait][no_alloc]") {
#if !SPLITMPC_COUNT_ALLOCATIONS
  WARN("allocation counting is unavailable under AddressSanitizer; test skipped");
#else
  REQUIRE(test::counterSeesAllocations());
  Setup s;
  gait::ReferenceGenerator gen(s.robot, s.md, 50, 0.01, gait::loadGaitSettings(gait::defaultGaitSettingsPath()));
  gen.setManeuver(s.settings);
  const Eigen::VectorXd q = s.robot.nominalConfiguration();
  ocp::Reference r;
  gen.fill(0.0, q, r);
  // Every phase and beyond the end, at the MPC's period.
  const long count = test::allocationsDuring([&] {
    for (int i = 1; i <= 400; ++i) gen.fill(0.02 * i, q, r);
  });
  CHECK(count == 0);
#endif
}
