// The stand controller answers valid states with the nominal-posture PD command and refuses
// states that do not fit the robot.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "coordinator/stand_controller.hpp"

using namespace splitmpc;

namespace {

lcmt_robot_state standingState(const model::RobotDescription& robot, int64_t seq) {
  lcmt_robot_state s{};
  s.seq = seq;
  s.num_joints = robot.nj();
  s.nq = robot.nq();
  s.nv = robot.nv();
  const Eigen::VectorXd q = robot.nominalConfiguration();
  s.q.assign(q.data(), q.data() + q.size());
  s.v.assign(static_cast<std::size_t>(s.nv), 0.0);
  return s;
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
  for (int j = 0; j < robot.nj(); ++j) {
    const auto u = static_cast<std::size_t>(j);
    CHECK(c.q_des[u] == robot.nominal_posture[j]);
    CHECK(c.v_des[u] == 0.0);
    CHECK(c.tau_ff[u] == 0.0);
    CHECK(c.kp[u] == 60.0);
    CHECK(c.kd[u] == 1.5);
  }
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
