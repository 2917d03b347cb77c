// teleop/screen: telemetry and robot state summarised, and the screen's text.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "gait/gait.hpp"
#include "teleop/command.hpp"
#include "teleop/screen.hpp"

using namespace splitmpc;
using Catch::Matchers::Contains;

namespace {
lcmt_mpc_telemetry telemetry(int64_t tick, const std::string& mode, double cycle_ms, double residual, int64_t misses) {
  lcmt_mpc_telemetry t;
  t.utime = 0;
  t.mpc_tick = tick;
  t.state_seq = tick;
  t.mode = mode;
  t.admm_iterations = 1;
  t.residual_norm = {residual};
  t.num_subsystems = 0;
  t.cycle_wall_ms = cycle_ms;
  t.deadline_misses = misses;
  return t;
}
}  // namespace

TEST_CASE("telemetry is summarised: the last cycle, the largest, fallback and safe-stand counts", "[operator]") {
  teleop::TelemetrySummary s;
  s.add(telemetry(0, "distributed", 12.0, 0.5, 0));
  s.add(telemetry(1, "fallback", 30.0, 0.7, 1));
  s.add(telemetry(2, "safe_stand", 8.0, 0.0, 1));
  s.add(telemetry(3, "distributed", 15.0, 0.25, 1));
  CHECK(s.cycles == 4);
  CHECK(s.mpc_tick == 3);
  CHECK(s.mode == "distributed");
  CHECK(s.cycle_ms == 15.0);
  CHECK(s.max_cycle_ms == 30.0);
  CHECK(s.residual == 0.25);
  CHECK(s.fallback_cycles == 1);
  CHECK(s.safe_stand_cycles == 1);
  CHECK(s.deadline_misses == 1);
  lcmt_mpc_telemetry none = telemetry(4, "centralized", 5.0, 0.0, 1);
  none.admm_iterations = 0;
  none.residual_norm.clear();
  s.add(none);
  CHECK(s.residual == 0.0);
}

TEST_CASE("the robot's velocity is shown in the heading frame", "[operator]") {
  lcmt_robot_state st{};
  st.sim_time = 1.5;
  st.base_position[0] = 1.0;
  st.base_position[1] = 2.0;
  st.base_position[2] = 0.3;
  st.base_rpy[2] = std::acos(-1.0) / 2;  // facing world +y
  st.base_linear_velocity[1] = 0.4;      // forward, in the world's terms
  st.base_angular_velocity[2] = 0.2;
  teleop::RobotView r;
  r.set(st);
  CHECK(r.received);
  CHECK(r.velocity[0] == Approx(0.4));
  CHECK(r.velocity[1] == Approx(0.0).margin(1e-12));
  CHECK(r.yaw_rate == 0.2);
  CHECK(r.base.position[2] == 0.3);
}

TEST_CASE("the screen shows the command, the robot, the telemetry, the note and the keys", "[operator]") {
  const gait::GaitSettings g = gait::loadGaitSettings(gait::defaultGaitSettingsPath());
  teleop::OperatorCommand c(g, teleop::TeleopSettings{}, 0.3, Eigen::Vector3d::Constant(std::nan("")));
  teleop::RobotView r;
  teleop::TelemetrySummary t;
  std::string s = teleop::renderScreen("quadruped", c, r, t, 0);
  CHECK_THAT(s, Contains("no ROBOT_STATE received yet") && Contains("no MPC_TELEMETRY received yet"));
  CHECK_THAT(s, Contains("end-effector: none on this robot"));
  c.apply(teleop::Key::kForward);
  c.apply(teleop::Key::kCrawl);
  lcmt_robot_state st{};
  st.sim_time = 2.25;
  r.set(st);
  t.add(telemetry(7, "distributed", 21.5, 0.0125, 3));
  t.add(telemetry(8, "fallback", 18.0, 0.02, 3));
  s = teleop::renderScreen("quadruped", c, r, t, 12);
  CHECK_THAT(s, Contains("quadruped, 12 commands sent on USER_COMMAND"));
  CHECK_THAT(s, Contains("gait crawl") && Contains("forward +0.10 m/s"));
  CHECK_THAT(s, Contains("base height 0.300 m (nominal)"));
  CHECK_THAT(s, Contains("sim time 2.25 s"));
  CHECK_THAT(s, Contains("cycle 8, mode fallback, 18.0 ms (max 21.5 ms), residual 2.00e-02"));
  CHECK_THAT(s, Contains("fallback cycles 1, safe-stand cycles 0, deadline misses 3"));
  CHECK_THAT(s, Contains("q or Ctrl-C"));
  CHECK(s.find('\x1b') == std::string::npos);  // no terminal control sequences
}
