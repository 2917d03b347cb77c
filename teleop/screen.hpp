#pragma once
// The keyboard controller's screen: what it receives (MPC_TELEMETRY, ROBOT_STATE), summarised as
// it arrives, and the text of one refreshed screen (command, robot, telemetry, keys).

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "teleop/command.hpp"
#include "splitmpc/lcmt_mpc_telemetry.hpp"
#include "splitmpc/lcmt_robot_state.hpp"

namespace splitmpc::teleop {

/// The coordinator's telemetry so far: the last cycle and counts since the controller started.
struct TelemetrySummary {
  long cycles = 0;               // messages received
  int64_t mpc_tick = -1;         // of the last message
  std::string mode;              // of the last message
  double cycle_ms = 0.0;         // last cycle, state received to command sent, ms
  double max_cycle_ms = 0.0;     // largest cycle_ms received, ms
  double residual = 0.0;         // last ||r||_2 of the cycle's last ADMM iteration, m/s (0 without ADMM)
  int admm_iterations = 0;       // of the last cycle
  int64_t deadline_misses = 0;   // the coordinator's cumulative count, of the last message
  long fallback_cycles = 0;      // cycles received in mode fallback
  long safe_stand_cycles = 0;    // cycles received in mode safe_stand

  void add(const lcmt_mpc_telemetry& t);
};

/// The robot's last measured state (lcmt_robot_state), in the operator's terms.
struct RobotView {
  bool received = false;
  double sim_time = 0.0;                           // s
  BasePose base;                                   // world position (m) and yaw (rad)
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // forward, lateral in the heading frame, m/s
  double yaw_rate = 0.0;                           // rad/s, about world z

  void set(const lcmt_robot_state& s);
};

/// The screen's text (lines separated by '\n', no terminal control sequences): the command in
/// force and its limits, the robot's measured motion, the telemetry, the last note, the keys.
std::string renderScreen(const std::string& robot, const OperatorCommand& command, const RobotView& robot_view,
                         const TelemetrySummary& telemetry, long commands_sent);

}  // namespace splitmpc::teleop
