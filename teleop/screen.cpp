#include "teleop/screen.hpp"

#include <cmath>
#include <cstdio>

namespace splitmpc::teleop {

void TelemetrySummary::add(const lcmt_mpc_telemetry& t) {
  ++cycles;
  mpc_tick = t.mpc_tick;
  mode = t.mode;
  cycle_ms = t.cycle_wall_ms;
  if (t.cycle_wall_ms > max_cycle_ms) max_cycle_ms = t.cycle_wall_ms;
  admm_iterations = t.admm_iterations;
  residual = t.residual_norm.empty() ? 0.0 : t.residual_norm.back();
  deadline_misses = t.deadline_misses;
  if (t.mode == "fallback") ++fallback_cycles;
  if (t.mode == "safe_stand") ++safe_stand_cycles;
}

void RobotView::set(const lcmt_robot_state& s) {
  received = true;
  sim_time = s.sim_time;
  base.position = Eigen::Vector3d(s.base_position[0], s.base_position[1], s.base_position[2]);
  base.yaw = s.base_rpy[2];
  const double c = std::cos(base.yaw), sn = std::sin(base.yaw);
  const double vx = s.base_linear_velocity[0], vy = s.base_linear_velocity[1];
  velocity = Eigen::Vector2d(c * vx + sn * vy, -sn * vx + c * vy);  // world -> heading frame
  yaw_rate = s.base_angular_velocity[2];
}

namespace {

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}

}  // namespace

std::string renderScreen(const std::string& robot, const OperatorCommand& c, const RobotView& r,
                         const TelemetrySummary& t, long commands_sent) {
  const gait::GaitSettings& lim = c.limits();
  std::string s = "splitmpc teleop: " + robot + ", " + std::to_string(commands_sent) + " commands sent on USER_COMMAND\n\n";
  s += "command   gait " + c.gait() + "\n";
  s += format("          forward %+.2f m/s  lateral %+.2f m/s  yaw rate %+.2f rad/s", c.velocity()[0], c.velocity()[1],
              c.yawRate()) +
       "\n";
  s += format("          limits  |forward| %.2f, |lateral| %.2f m/s, |yaw rate| %.2f rad/s", lim.max_velocity[0],
              lim.max_velocity[1], lim.max_yaw_rate) +
       "\n";
  s += format("          base height %.3f m", c.height()) + (c.baseHeight() == 0.0 ? " (nominal)" : "") + "\n";
  if (!c.hasEndEffector()) s += "          end-effector: none on this robot\n";
  else if (!c.endEffectorActive()) s += "          end-effector target: off (the arm holds its posture or task)\n";
  else {
    const Eigen::Vector3d& e = c.endEffectorOffset();
    s += format("          end-effector target: %+.3f %+.3f %+.3f m from the base (heading frame)", e[0], e[1], e[2]) +
         (r.received ? "" : ", waiting for ROBOT_STATE") + "\n";
  }
  s += "\n";
  if (r.received) {
    s += format("robot     sim time %.2f s  forward %+.2f m/s  lateral %+.2f m/s  yaw rate %+.2f rad/s", r.sim_time,
                r.velocity[0], r.velocity[1], r.yaw_rate) +
         "\n";
    s += format("          base at %.2f, %.2f, %.2f m, yaw %+.2f rad", r.base.position[0], r.base.position[1],
                r.base.position[2], r.base.yaw) +
         "\n";
  } else {
    s += "robot     no ROBOT_STATE received yet\n\n";
  }
  if (t.cycles > 0) {
    s += "mpc       cycle " + std::to_string(t.mpc_tick) + ", mode " + t.mode +
         format(", %.1f ms (max %.1f ms), residual %.2e m/s after %.0f ADMM iteration(s)", t.cycle_ms, t.max_cycle_ms,
                t.residual, t.admm_iterations) +
         "\n";
    s += "          fallback cycles " + std::to_string(t.fallback_cycles) + ", safe-stand cycles " +
         std::to_string(t.safe_stand_cycles) + ", deadline misses " + std::to_string(t.deadline_misses) + "\n";
  } else {
    s += "mpc       no MPC_TELEMETRY received yet\n\n";
  }
  s += "\n" + (c.note().empty() ? std::string() : "note: " + c.note()) + "\n\n";
  s += keyHelp();
  return s;
}

}  // namespace splitmpc::teleop
