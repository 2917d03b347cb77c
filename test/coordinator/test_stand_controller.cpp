// The stand controller answers valid states with the nominal-posture PD command and refuses
// states that do not fit the robot.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "common/robot_state.hpp"
#include "coordinator/stand_controller.hpp"
#include "model/dynamics.hpp"

using namespace splitmpc;

namespace {

lcmt_robot_state standingState(const model::RobotDescription& robot, int64_t seq) {
  return test::robotStateMessage(robot, robot.nominalConfiguration(), seq, 0.0);
}

}  // namespace

TEST_CASE("stand controller answers with the nominal posture and echoes the state", "[coordinator]") {
  const auto robot = model::loadRobotDescription(model::robotYamlPath("quadruped_arm"));
  coordinator::StandController ctl(robot, {60.0, 1.5});
  REQUIRE(ctl.answer(standingState(robot, 41), 1000) == coordinator::StateCheck::kOk);
  REQUIRE(ctl.answer(standingState(robot, 42), 2000) == coordinator::StateCheck::kOk);
  const auto& c = ctl.command();
  CHECK(c.state_seq == 42);
  CHECK(c.mpc_tick == 1);
  CHECK(c.utime == 2000);
  REQUIRE(c.num_joints == robot.nj());
  REQUIRE(c.q_des.size() == static_cast<std::size_t>(robot.nj()));
  std::vector<double> kp, kd;
  coordinator::jointGains(robot, 60.0, 1.5, coordinator::kDefaultPhysicsDt, kp, kd);
  for (int j = 0; j < robot.nj(); ++j) {
    const auto u = static_cast<std::size_t>(j);
    CHECK(c.q_des[u] == robot.nominal_posture[j]);
    CHECK(c.v_des[u] == 0.0);
    CHECK(c.tau_ff[u] == 0.0);
    // The requested gains, capped per joint (jointGains; tested below).
    CHECK(c.kp[u] == kp[u]);
    CHECK(c.kd[u] == kd[u]);
    CHECK(c.kp[u] <= 60.0);
    CHECK(c.kd[u] <= 1.5);
  }
  CHECK(c.kp[1] == 60.0);  // LF_HFE keeps both
  CHECK(c.kd[1] == 1.5);
}

TEST_CASE("joint gains are capped to a tenth of the explicit-PD stability limits", "[coordinator]") {
  const auto robot = model::loadRobotDescription(model::robotYamlPath("quadruped_arm"));
  const model::Model md = model::buildModel(robot);
  model::Data data(md);
  model::crba(md, data, robot.nominalConfiguration());
  std::vector<double> kp, kd;
  const double dt = 0.001;
  coordinator::jointGains(robot, 30.0, 1.0, dt, kp, kd);
  REQUIRE(kp.size() == static_cast<std::size_t>(robot.nj()));
  int capped = 0;
  for (int j = 0; j < robot.nj(); ++j) {
    const auto u = static_cast<std::size_t>(j);
    const double inertia = data.M(6 + j, 6 + j);
    INFO(robot.joints[u] << ": I = " << inertia << ", kp " << kp[u] << ", kd " << kd[u]);
    CHECK(kd[u] * dt / inertia <= 0.2 + 1e-12);  // explicit damping stable below 2
    CHECK(kp[u] * dt * dt / inertia <= 0.2 + 1e-12);  // explicit stiffness stable below 1
    CHECK(kp[u] <= 30.0);
    CHECK(kd[u] <= 1.0);
    capped += kd[u] < 1.0 ? 1 : 0;
  }
  // The wrist (arm_j4, arm_j6: I = 5e-4, 7e-5 kg m^2) is capped, the legs are not.
  CHECK(capped >= 2);
  for (int j = 0; j < 12; ++j) CHECK(kd[static_cast<std::size_t>(j)] == 1.0);
}

TEST_CASE("stand controller refuses states that do not fit the robot", "[coordinator]") {
  const auto quadruped = model::loadRobotDescription(model::robotYamlPath("quadruped"));
  const auto arm = model::loadRobotDescription(model::robotYamlPath("quadruped_arm"));
  coordinator::StandController ctl(quadruped, {});
  REQUIRE(ctl.answer(standingState(quadruped, 1), 10) == coordinator::StateCheck::kOk);

  std::string why;
  CHECK(ctl.answer(standingState(arm, 2), 20, &why) == coordinator::StateCheck::kWrongSize);
  CHECK(why.find("18 joints") != std::string::npos);
  CHECK(why.find("robot quadruped has 12") != std::string::npos);

  auto nan = standingState(quadruped, 3);
  nan.v[7] = std::numeric_limits<double>::quiet_NaN();
  CHECK(ctl.answer(nan, 30, &why) == coordinator::StateCheck::kNonFinite);

  auto inf = standingState(quadruped, 4);
  inf.q[9] = std::numeric_limits<double>::infinity();
  CHECK(ctl.answer(inf, 40) == coordinator::StateCheck::kNonFinite);

  auto quat = standingState(quadruped, 5);
  quat.q[3] = 0.5;  // |quat| = 0.5
  CHECK(ctl.answer(quat, 50, &why) == coordinator::StateCheck::kBadQuaternion);

  auto short_q = standingState(quadruped, 6);
  short_q.q.pop_back();  // count says nq, the array is shorter
  CHECK(ctl.answer(short_q, 60) == coordinator::StateCheck::kWrongSize);

  // Refused states leave the last good answer in place.
  CHECK(ctl.command().state_seq == 1);
  CHECK(ctl.command().utime == 10);
  CHECK(ctl.command().mpc_tick == 0);
}
