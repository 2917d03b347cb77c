// teleop/command: the command the keys make, within the coordinator's limits; config/teleop.yaml.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include "admm/admm.hpp"
#include "gait/gait.hpp"
#include "coordinator/mpc_controller.hpp"
#include "model/config_error.hpp"
#include "model/model.hpp"
#include "model/robot_description.hpp"
#include "teleop/command.hpp"
#include "ocp/settings.hpp"

using namespace splitmpc;
using teleop::Key;
using Catch::Matchers::Contains;

namespace {

gait::GaitSettings shippedGait() { return gait::loadGaitSettings(gait::defaultGaitSettingsPath()); }
teleop::TeleopSettings shippedTeleop() { return teleop::loadTeleopSettings(teleop::defaultTeleopSettingsPath()); }

void press(teleop::OperatorCommand& c, Key k, int times) {
  for (int i = 0; i < times; ++i) c.apply(k);
}

}  // namespace

TEST_CASE("keys step the command from the gait config's initial command", "[operator]") {
  const gait::GaitSettings g = shippedGait();
  const teleop::TeleopSettings s = shippedTeleop();
  teleop::OperatorCommand c(g, s, 0.3, Eigen::Vector3d::Constant(std::nan("")));
  CHECK(c.velocity() == g.velocity);
  CHECK(c.gait() == g.gait);
  CHECK(c.baseHeight() == 0.0);  // nominal
  press(c, Key::kForward, 3);
  CHECK(c.velocity()[0] == Approx(3 * s.velocity_step));
  press(c, Key::kForward, 2);
  CHECK(c.velocity()[0] == Approx(5 * s.velocity_step));
  press(c, Key::kBackward, 5);
  CHECK(c.velocity()[0] == 0.0);  // on the step's grid: back to exactly 0
  CHECK(c.apply(Key::kLeft));
  CHECK(c.velocity()[1] == Approx(s.velocity_step));
  press(c, Key::kTurnLeft, 5);
  CHECK(c.yawRate() == Approx(5 * s.yaw_rate_step));
  CHECK(c.apply(Key::kStop));
  CHECK(c.velocity() == Eigen::Vector2d::Zero());
  CHECK(c.yawRate() == 0.0);
  CHECK_FALSE(c.apply(Key::kStop));  // nothing left to change
  CHECK(c.apply(Key::kCrawl));
  CHECK(c.gait() == "crawl");
  c.apply(Key::kPace);
  CHECK(c.gait() == "pace");
  c.apply(Key::kStand);
  CHECK(c.gait() == "stand");
  c.apply(Key::kTrot);
  CHECK(c.gait() == "trot");
  c.apply(Key::kHigher);
  CHECK(c.baseHeight() == Approx(0.3 + s.height_step));
  c.apply(Key::kLower);
  CHECK(c.baseHeight() == 0.0);  // back to nominal, sent as 0
  CHECK_FALSE(c.apply(Key::kQuit));
  CHECK_FALSE(c.apply(Key::kNone));
  const lcmt_user_command m = c.message(42, nullptr);
  CHECK(m.utime == 42);
  CHECK(m.gait == "trot");
  CHECK_FALSE(m.has_ee_target);
}

TEST_CASE("steps stop at the limits of the gait settings and say so", "[operator]") {
  gait::GaitSettings g = shippedGait();
  g.max_velocity = {0.25, 0.1};
  g.max_yaw_rate = 0.3;
  g.min_base_height = 0.25;
  g.max_base_height = 0.34;
  teleop::OperatorCommand c(g, shippedTeleop(), 0.3, Eigen::Vector3d::Constant(std::nan("")));
  press(c, Key::kForward, 10);
  CHECK(c.velocity()[0] == 0.25);
  CHECK_THAT(c.note(), Contains("forward velocity at its limit 0.25"));
  c.apply(Key::kBackward);
  CHECK(c.velocity()[0] == Approx(0.2));  // back on the grid
  CHECK(c.note().empty());
  press(c, Key::kRight, 5);
  CHECK(c.velocity()[1] == -0.1);
  press(c, Key::kTurnRight, 10);
  CHECK(c.yawRate() == Approx(-0.3));
  press(c, Key::kHigher, 10);
  CHECK(c.height() == 0.34);
  press(c, Key::kLower, 10);
  CHECK(c.height() == 0.25);
  CHECK_THAT(c.note(), Contains("base height at its limit 0.25"));
  // With a lower limit of 0 the keys stop one step above the ground: 0 would mean nominal.
  g.min_base_height = 0.0;
  teleop::OperatorCommand low(g, shippedTeleop(), 0.3, Eigen::Vector3d::Constant(std::nan("")));
  press(low, Key::kLower, 100);
  CHECK(low.baseHeight() == Approx(shippedTeleop().height_step));
}

TEST_CASE("the end-effector target follows the base at its offset, within reach", "[operator]") {
  const teleop::TeleopSettings s = shippedTeleop();
  const auto robot = model::loadRobotDescription(model::robotYamlPath("quadruped_arm"));
  const teleop::RobotNominal n = teleop::robotNominal(robot);
  REQUIRE(n.ee_offset.allFinite());
  CHECK(n.base_height > 0.0);
  teleop::OperatorCommand c(shippedGait(), s, n.base_height, n.ee_offset);
  CHECK(c.hasEndEffector());
  CHECK_FALSE(c.apply(Key::kArmUp));  // off: the arm keys do nothing
  CHECK_THAT(c.note(), Contains("e turns it on"));
  CHECK(c.apply(Key::kArmToggle));
  teleop::BasePose base;
  base.position = {1.0, 2.0, 0.3};
  base.yaw = std::acos(-1.0) / 2;  // facing +y: the heading frame's x is the world's y
  lcmt_user_command m = c.message(0, &base);
  REQUIRE(m.has_ee_target);
  CHECK(m.ee_target[0] == Approx(1.0 - n.ee_offset[1]));
  CHECK(m.ee_target[1] == Approx(2.0 + n.ee_offset[0]));
  CHECK(m.ee_target[2] == Approx(0.3 + n.ee_offset[2]));
  c.apply(Key::kArmForward);
  m = c.message(0, &base);
  CHECK(m.ee_target[1] == Approx(2.0 + n.ee_offset[0] + s.ee_step));
  press(c, Key::kArmUp, 100);
  CHECK(c.endEffectorOffset()[2] == Approx(n.ee_offset[2] + s.ee_reach));
  CHECK_THAT(c.note(), Contains("end-effector offset at its limit"));
  CHECK_FALSE(c.message(0, nullptr).has_ee_target);  // no pose measured yet
  base.position[0] = std::nan("");
  CHECK_FALSE(c.message(0, &base).has_ee_target);    // nor from a pose that is not finite
  // A robot without an end-effector.
  teleop::OperatorCommand legs(shippedGait(), s, n.base_height, Eigen::Vector3d::Constant(std::nan("")));
  CHECK_FALSE(legs.apply(Key::kArmToggle));
  CHECK_THAT(legs.note(), Contains("no end-effector"));
  CHECK_FALSE(legs.message(0, &base).has_ee_target);
}

TEST_CASE("no key sequence makes a command the coordinator refuses", "[operator]") {
  // The coordinator's own check (MpcController::applyUserCommand, centralized with the in-process
  // solver, N = 10; nothing is solved) on every message after every key of seeded random
  // sequences, under the shipped limits and under tight ones given to both.
  const auto robot = model::loadRobotDescription(model::robotYamlPath("quadruped_arm"));
  const teleop::RobotNominal n = teleop::robotNominal(robot);
  ocp::OcpSettings os = ocp::loadOcpSettings(ocp::defaultOcpSettingsPath());
  os.nodes = 10;
  const model::Model md = model::buildModel(robot);
  gait::GaitSettings tight = shippedGait();
  tight.max_velocity = {0.25, 0.05};
  tight.max_yaw_rate = 0.15;
  tight.min_base_height = 0.28;
  tight.max_base_height = 0.31;
  for (const gait::GaitSettings& g : {shippedGait(), tight}) {
    admm::AdmmDriver driver(robot, {ocp::centralized(md)}, os, admm::loadAdmmSettings(admm::defaultAdmmSettingsPath()));
    coordinator::MpcSettings ms;
    ms.gait = g;
    coordinator::MpcController mpc(driver, robot, ms);
    teleop::OperatorCommand c(g, shippedTeleop(), n.base_height, n.ee_offset);
    std::mt19937 rng(28);
    std::uniform_int_distribution<int> pick(static_cast<int>(Key::kNone), static_cast<int>(Key::kQuit));
    teleop::BasePose base;
    base.position = {0.0, 0.0, n.base_height};
    long refused = 0, presses = 0;
    bool at_velocity_limit = false, at_yaw_limit = false;
    for (int i = 0; i < 3000; ++i) {
      c.apply(static_cast<Key>(pick(rng)));
      at_velocity_limit = at_velocity_limit || std::abs(c.velocity()[0]) == g.max_velocity[0];
      at_yaw_limit = at_yaw_limit || std::abs(c.yawRate()) == Approx(g.max_yaw_rate);
      base.yaw += 0.01;
      std::string why;
      const lcmt_user_command m = c.message(i, &base);
      ++presses;
      if (!mpc.applyUserCommand(m, &why)) {
        ++refused;
        FAIL_CHECK("refused: " << why << " (velocity " << m.base_velocity[0] << ", " << m.base_velocity[1] << ", yaw rate "
                               << m.yaw_rate << ", height " << m.base_height << ", gait " << m.gait << ")");
      }
    }
    CHECK(presses == 3000);
    CHECK(refused == 0);
    // The tight limits were reached (so the check covered them).
    if (g.max_velocity[0] < 1.0) {
      CHECK(at_velocity_limit);
      CHECK(at_yaw_limit);
    }
  }
}

TEST_CASE("teleop settings load from YAML, bad files are refused naming file, key and value", "[operator]") {
  const teleop::TeleopSettings d = shippedTeleop();
  CHECK(d.velocity_step == 0.1);
  CHECK(d.publish_rate == 10.0);
  const std::string f = "/tmp/splitmpc_test_teleop_" + std::to_string(::getpid()) + ".yaml";
  auto refused = [&](const std::string& text) {
    { std::ofstream(f) << text; }
    try {
      teleop::loadTeleopSettings(f);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK_THAT(refused("velocity_step: 0\n"), Contains(f) && Contains("velocity_step: 0 (expected m/s > 0)"));
  CHECK_THAT(refused("speed: 1\n"), Contains("speed") && Contains("unknown key"));
  CHECK_THAT(refused("publish_rate: fast\n"), Contains("publish_rate") && Contains("'fast' is not a number"));
  CHECK_THAT(refused("ee_reach: -0.1\n"), Contains("ee_reach: -0.1 (expected m >= 0)"));
  CHECK_THAT(refused("[1, 2\n"), Contains("not valid YAML"));
  CHECK(refused("yaw_rate_step: 0.25\n") == "accepted");
  CHECK(teleop::loadTeleopSettings(f).yaw_rate_step == 0.25);
  std::remove(f.c_str());
  CHECK_THAT(refused(""), Contains("accepted"));
  std::remove(f.c_str());
  CHECK_THROWS_WITH(teleop::loadTeleopSettings(f), Contains(f) && Contains("cannot be read"));
}
