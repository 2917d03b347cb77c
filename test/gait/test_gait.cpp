// Gaits and references: the schedule of each gait, the base moving with the command, swing feet
// from lift-off to a touch-down point ahead of the hip, raised by the step height at mid-swing; a
// fill allocates nothing after the first (it runs in the control loop).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "common/alloc_counter.hpp"
#include "gait/gait.hpp"
#include "model/config_error.hpp"

using namespace splitmpc;
using Catch::Matchers::Contains;

namespace {

struct Setup {
  model::RobotDescription robot = model::loadRobotDescription(model::robotYamlPath("quadruped"));
  model::Model md = model::buildModel(robot);
};

int contactIndex(const model::RobotDescription& robot, const std::string& name) {
  for (std::size_t c = 0; c < robot.contacts.size(); ++c)
    if (robot.contacts[c].name == name) return static_cast<int>(c);
  return -1;
}

}  // namespace

TEST_CASE("gait schedules: trot pairs diagonals, pace pairs sides, crawl keeps three feet down", "[gait]") {
  Setup s;
  const int N = 100;  // 1 s at dt 0.01: more than one period of every gait
  for (const std::string gait : {"trot", "pace", "crawl", "stand"}) {
    // The shipped settings with this gait, as a USER_COMMAND's gait switch gives it.
    gait::GaitSettings g = gait::loadGaitSettings(gait::defaultGaitSettingsPath());
    g.gait = gait;
    gait::ReferenceGenerator gen(s.robot, s.md, N, 0.01, g);
    ocp::Reference r;
    gen.fill(0.0, s.robot.nominalConfiguration(), r);
    const int lf = contactIndex(s.robot, "LF"), rf = contactIndex(s.robot, "RF"), lh = contactIndex(s.robot, "LH"),
              rh = contactIndex(s.robot, "RH");
    int min_stance = 4;
    for (int k = 0; k <= N; ++k) {
      min_stance = std::min(min_stance, r.stanceCount(k));
      if (gait == "trot") {
        CHECK(r.stance(lf, k) == r.stance(rh, k));
        CHECK(r.stance(rf, k) == r.stance(lh, k));
      }
      if (gait == "pace") {
        CHECK(r.stance(lf, k) == r.stance(lh, k));
        CHECK(r.stance(rf, k) == r.stance(rh, k));
      }
    }
    INFO(gait);
    if (gait == "stand") CHECK(min_stance == 4);
    if (gait == "crawl") CHECK(min_stance == 3);  // crawl_duty_factor 0.8 and quarter offsets: one foot up at a time
    if (gait == "trot" || gait == "pace") CHECK(min_stance == 2);
    // Stance share of each foot over whole periods equals the duty factor (1 node of 0.01 s).
    if (gait != "stand") {
      const int period_nodes = static_cast<int>(std::lround(100.0 / gen.stepFrequency()));
      int stance = 0;
      for (int k = 0; k < period_nodes; ++k) stance += r.stance(lf, k) ? 1 : 0;
      CHECK(std::abs(stance - g.duty() * period_nodes) <= 1.0);
      CHECK(g.duty() == (gait == "crawl" ? 0.8 : 0.65));
    }
  }
}

TEST_CASE("the base reference moves with the commanded velocity and yaw rate from the measured base", "[gait]") {
  Setup s;
  gait::GaitSettings g;
  g.velocity = {0.3, 0.1};
  g.yaw_rate = 0.5;
  const int N = 50;
  gait::ReferenceGenerator gen(s.robot, s.md, N, 0.01, g);
  Eigen::VectorXd q = s.robot.nominalConfiguration();
  q[0] = 1.0;
  q[1] = -2.0;
  const double yaw0 = 0.3;
  q.segment<4>(3) << std::cos(yaw0 / 2), 0.0, 0.0, std::sin(yaw0 / 2);
  ocp::Reference r;
  gen.fill(2.0, q, r);
  CHECK(r.base_position(0, 0) == Approx(1.0));
  CHECK(r.base_position(1, 0) == Approx(-2.0));
  CHECK(r.base_position(2, 0) == Approx(s.robot.nominalConfiguration()[2]));
  // The position derivative is R(yaw_k) v: central differences of the exact arc (step 0.01 s,
  // error O(dt^2 w^2 |v|) ~ 1e-5 m/s).
  for (int k = 1; k < N; ++k) {
    const double yaw = yaw0 + 0.5 * k * 0.01;
    const Eigen::Vector2d vel = (r.base_position.col(k + 1).head<2>() - r.base_position.col(k - 1).head<2>()) / 0.02;
    const Eigen::Vector2d expected(std::cos(yaw) * 0.3 - std::sin(yaw) * 0.1, std::sin(yaw) * 0.3 + std::cos(yaw) * 0.1);
    CHECK((vel - expected).norm() < 1e-4);
    CHECK(gait::yawOf(r.base_orientation.col(k)) == Approx(yaw).margin(1e-12));
    CHECK(r.base_twist(0, k) == 0.3);
    CHECK(r.base_twist(5, k) == 0.5);
  }
}

TEST_CASE("swing feet rise by the step height and land ahead of the hip", "[gait]") {
  Setup s;
  gait::GaitSettings g;
  g.velocity = {0.3, 0.0};
  const int N = 100;
  gait::ReferenceGenerator gen(s.robot, s.md, N, 0.01, g);
  ocp::Reference r;
  const Eigen::VectorXd q = s.robot.nominalConfiguration();
  gen.fill(0.0, q, r);
  const Eigen::Matrix3Xd feet = ocp::nominalFootPositions(s.robot, s.md);
  const double t_stance = g.duty_factor / gen.stepFrequency();
  for (std::size_t c = 0; c < s.robot.contacts.size(); ++c) {
    const auto ci = static_cast<Eigen::Index>(c);
    double peak = -1.0;
    int landings = 0;
    for (int k = 1; k <= N; ++k) {
      peak = std::max(peak, r.foot_position[c](2, k) - feet(2, ci));
      // At the last swing node before touch-down the foot is near its landing point: the hip's
      // position then plus half a stance stride (0.3 m/s x t_stance / 2).
      if (!r.stance(ci, k - 1) && k < N && r.stance(ci, k + 1) && !r.stance(ci, k)) {
        const double hip_x = r.base_position(0, k + 1) + (feet(0, ci) - q[0]);
        CHECK(r.foot_position[c](0, k) == Approx(hip_x + 0.3 * t_stance / 2).margin(0.01));
        CHECK(r.foot_position[c](2, k) - feet(2, ci) < 0.02);  // coming down
        ++landings;
      }
    }
    INFO(s.robot.contacts[c].name);
    CHECK(landings >= 1);  // 1 s holds at least one touch-down per foot
    // Sampled at 0.01 s, the sin^2 bump's peak is within 1% of the step height.
    CHECK(peak == Approx(gen.stepHeight()).epsilon(0.01));
  }
}

TEST_CASE("bad gait settings and commands are refused naming the key and value", "[gait]") {
  Setup s;
  gait::GaitSettings g;
  g.source = "config/gait.yaml";
  g.duty_factor = 1.2;
  CHECK_THROWS_WITH(gait::validateGaitSettings(g),
                    Contains("config/gait.yaml: duty_factor: 1.2") && Contains("(expected a number in (0, 1))"));
  g.duty_factor = 0.65;
  g.gait = "gallop";
  CHECK_THROWS_WITH(gait::validateGaitSettings(g), Contains("gait: 'gallop' (expected trot, pace, crawl or stand)"));
  g.gait = "trot";
  gait::ReferenceGenerator gen(s.robot, s.md, 10, 0.01, g);
  CHECK_THROWS_WITH(gen.setCommand({std::nan(""), 0.0}, 0.0, 0.0, ""), Contains("velocity[0]"));
  CHECK_THROWS_WITH(gen.setCommand({0.1, 0.0}, 0.0, 0.0, "gallop"), Contains("gallop"));
  CHECK(gen.settings().velocity[0] == 0.0);  // the previous command stays
  // A command outside the settings' limits is refused naming the limit.
  CHECK_THROWS_WITH(gen.setCommand({g.max_velocity[0] + 0.1, 0.0}, 0.0, 0.0, ""), Contains("max_velocity"));
  CHECK_THROWS_WITH(gen.setCommand({0.1, 0.0}, -g.max_yaw_rate - 0.1, 0.0, ""), Contains("max_yaw_rate"));
  CHECK_THROWS_WITH(gen.setCommand({0.1, 0.0}, 0.0, g.max_base_height + 0.1, ""), Contains("base_height_limits"));
  gen.setCommand({0.2, 0.0}, 0.1, 0.0, "pace");
  CHECK(gen.settings().gait == "pace");
  CHECK(gen.settings().velocity[0] == 0.2);
}

TEST_CASE("the end-effector spiral is a world trajectory: triangle corners around the commanded path", "[gait]") {
  const auto robot = model::loadRobotDescription(model::robotYamlPath("quadruped_arm"));
  const model::Model md = model::buildModel(robot);
  gait::GaitSettings g;
  g.velocity = {0.3, 0.0};
  g.ee_task = "spiral";
  g.spiral_radius = 0.08;
  g.spiral_period = 2.0;
  gait::ReferenceGenerator gen(robot, md, 20, 0.01, g);
  CHECK(std::isnan(gen.endEffectorTarget(0, 0.0)[0]));  // no anchor yet
  Eigen::VectorXd q = robot.nominalConfiguration();
  q[0] = 0.5;  // the anchor: the base where the first fill finds it
  ocp::Reference r;
  gen.fill(0.0, q, r);
  REQUIRE(r.end_effector_active.size() == 1);
  CHECK(r.end_effector_active[0]);
  const ocp::Reference nominal = ocp::standingReference(robot, md, 20);
  const Eigen::Vector3d offset = nominal.end_effector_position[0].col(0) - nominal.base_position.col(0);
  // Corners at t = 0, T/3, 2T/3: (lateral, vertical) = r (cos a, sin a), a = 90, 210, 330 deg,
  // around the nominal end-effector place of the base moving at 0.3 m/s from x = 0.5.
  const double pi = std::acos(-1.0);
  for (int i = 0; i < 3; ++i) {
    const double t = i * 2.0 / 3.0, a = pi / 2 + i * 2 * pi / 3;
    const Eigen::Vector3d p = gen.endEffectorTarget(0, t);
    CHECK(p[0] == Approx(0.5 + 0.3 * t + offset[0]).margin(1e-12));
    CHECK(p[1] == Approx(q[1] + offset[1] + 0.08 * std::cos(a)).margin(1e-12));
    CHECK(p[2] == Approx(nominal.base_position(2, 0) + offset[2] + 0.08 * std::sin(a)).margin(1e-12));
  }
  // A later fill from a different measured base does not move the world trajectory.
  Eigen::VectorXd q2 = q;
  q2[0] += 0.2;
  gen.fill(1.0, q2, r);
  CHECK((r.end_effector_position[0].col(0) - gen.endEffectorTarget(0, 1.0)).norm() == Approx(0.0).margin(1e-12));
  CHECK(r.end_effector_position[0](0, 0) == Approx(0.5 + 0.3 * 1.0 + offset[0]).margin(1e-12));
  // An operator target replaces the task.
  gen.setEndEffectorTarget(true, Eigen::Vector3d(1.0, 2.0, 0.5));
  CHECK(gen.endEffectorTarget(0, 3.0) == Eigen::Vector3d(1.0, 2.0, 0.5));
}

TEST_CASE("gait settings load from YAML, bad files are refused naming file, key and value", "[gait]") {
  const gait::GaitSettings d = gait::loadGaitSettings(gait::defaultGaitSettingsPath());
  CHECK(d.gait == "trot");
  CHECK(d.duty_factor == 0.65);
  CHECK(d.crawl_duty_factor == 0.8);
  // The code's defaults are the shipped file's values, field by field.
  const gait::GaitSettings code;
  CHECK(code.gait == d.gait);
  CHECK(code.duty_factor == d.duty_factor);
  CHECK(code.crawl_duty_factor == d.crawl_duty_factor);
  CHECK(code.step_frequency_froude == d.step_frequency_froude);
  CHECK(code.step_height_ratio == d.step_height_ratio);
  CHECK(code.velocity == d.velocity);
  CHECK(code.yaw_rate == d.yaw_rate);
  CHECK(code.base_height == d.base_height);
  CHECK(code.max_velocity == d.max_velocity);
  CHECK(code.max_yaw_rate == d.max_yaw_rate);
  CHECK(code.min_base_height == d.min_base_height);
  CHECK(code.max_base_height == d.max_base_height);
  CHECK(code.ee_task == d.ee_task);
  CHECK(code.spiral_radius == d.spiral_radius);
  CHECK(code.spiral_period == d.spiral_period);
  CHECK(d.step_frequency_froude == 0.2664);
  CHECK(d.step_height_ratio == 0.2618);
  const std::string f = "/tmp/splitmpc_test_gait_" + std::to_string(::getpid()) + ".yaml";
  auto refused = [&](const std::string& text) {
    { std::ofstream(f) << text; }
    try {
      gait::loadGaitSettings(f);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK_THAT(refused("gait: pace\nspeed: 1\n"), Contains(f) && Contains("speed") && Contains("unknown key"));
  CHECK_THAT(refused("step_frequency_froude: 0\n"),
             Contains("step_frequency_froude: 0") && Contains("(expected a step frequency x sqrt(h / g) in (0, 2])"));
  CHECK_THAT(refused("velocity: 0.3\n"), Contains("velocity") && Contains("list of 2 numbers"));
  CHECK_THAT(refused("velocity: [0.3, nan]\n"), Contains("velocity[1]"));
  CHECK_THAT(refused("ee_task: wave\n"), Contains("ee_task: 'wave' (expected none or spiral)"));
  // The command's limits come from the file and bound the file's own command.
  CHECK_THAT(refused("max_velocity: [0.5, 0.2]\nvelocity: [0.6, 0.0]\n"),
             Contains("velocity[0]: 0.6") && Contains("m/s in [-0.5, 0.5], max_velocity"));
  CHECK_THAT(refused("max_yaw_rate: -1\n"), Contains("max_yaw_rate: -1"));
  CHECK_THAT(refused("base_height_limits: [0.4, 0.2]\n"), Contains("base_height_limits: [0.4, 0.2]") && Contains("0 <= min <= max"));
  CHECK_THAT(refused("base_height_limits: [0.2, 0.4]\nbase_height: 0.5\n"),
             Contains("base_height: 0.5") && Contains("0 (nominal) or m in [0.2, 0.4]"));
  CHECK(refused("base_height_limits: [0.2, 0.4]\nbase_height: 0\n") == "accepted");  // 0: nominal
  CHECK_THAT(refused("crawl_duty_factor: 0.7\n"),
             Contains("crawl_duty_factor: 0.7") && Contains("(expected a number in (0.75, 1): three feet on the ground)"));
  CHECK(refused("gait: crawl\ncrawl_duty_factor: 0.85\nvelocity: [0.2, 0.0]\n") == "accepted");
  const gait::GaitSettings c = gait::loadGaitSettings(f);
  CHECK(c.gait == "crawl");
  CHECK(c.duty() == 0.85);
  CHECK(c.velocity[0] == 0.2);
  std::remove(f.c_str());
}

TEST_CASE("step frequency and height scale with the robot's legs (equal Froude numbers)", "[gait]") {
  // Shipped settings: the dimensionless gait tuned on the quadruped (h = 0.382 m, 1.35 Hz and 0.1 m)
  // on solo12 (h = 0.239 m) steps faster and lower, on anymal_c (0.562 m) slower and higher.
  // Tolerance 1e-3 relative: the shipped ratios are rounded to 4 digits. The paper's robots carry
  // the paper's values in their YAML's tuning: exactly 1.35 Hz and 0.1 m.
  const gait::GaitSettings g = gait::loadGaitSettings(gait::defaultGaitSettingsPath());
  struct Case {
    std::string robot;
    double frequency, height;  // Hz, m: f = 0.2664 sqrt(9.81 / h), 0.2618 h
  };
  for (const Case& c : {Case{"quadruped", 1.35, 0.1}, Case{"solo12", 1.7069, 0.062556}, Case{"anymal_c", 1.1130, 0.14713}}) {
    INFO(c.robot);
    const model::RobotDescription robot = model::loadRobotDescription(model::robotYamlPath(c.robot));
    const model::Model md = model::buildModel(robot);
    const gait::ReferenceGenerator gen(robot, md, 10, 0.01, g);
    CHECK(gen.stepFrequency() == Approx(c.frequency).epsilon(1e-3));
    CHECK(gen.stepHeight() == Approx(c.height).epsilon(1e-3));
    CHECK(robot.step_frequency.has_value() == (c.robot == "quadruped"));
  }
  for (const char* name : {"quadruped", "quadruped_arm"}) {
    INFO(name);
    const model::RobotDescription robot = model::loadRobotDescription(model::robotYamlPath(name));
    const model::Model md = model::buildModel(robot);
    const gait::ReferenceGenerator gen(robot, md, 10, 0.01, g);
    CHECK(gen.stepFrequency() == 1.35);
    CHECK(gen.stepHeight() == 0.1);
  }
}

TEST_CASE("a fill allocates nothing after the first", "[gait][no_alloc]") {
#if !SPLITMPC_COUNT_ALLOCATIONS
  WARN("allocation counting is unavailable under AddressSanitizer; test skipped");
#else
  REQUIRE(test::counterSeesAllocations());
  // The arm robot walking and turning with the spiral task: every branch of fill (stance and
  // swing feet, end-effector targets) within the 200 nodes of the loop below.
  const model::RobotDescription robot = model::loadRobotDescription(model::robotYamlPath("quadruped_arm"));
  const model::Model md = model::buildModel(robot);
  gait::GaitSettings g = gait::loadGaitSettings(gait::defaultGaitSettingsPath());
  g.velocity = {0.3, 0.1};
  g.yaw_rate = 0.2;
  g.ee_task = "spiral";
  gait::ReferenceGenerator gen(robot, md, 20, 0.01, g);
  const Eigen::VectorXd q = robot.nominalConfiguration();
  ocp::Reference r;
  gen.fill(0.0, q, r);
  const long count = test::allocationsDuring([&] {
    for (int i = 1; i <= 200; ++i) gen.fill(0.01 * i, q, r);
  });
  CHECK(count == 0);
  REQUIRE(r.end_effector_active.size() == 1);
  CHECK(r.end_effector_active[0]);
#endif
}
