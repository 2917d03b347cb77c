// The stand controller: joint PD on the robot's nominal posture. It is what the coordinator runs
// before the MPC takes over and what it falls back to (safe stand); it also lets the simulator and
// the LCM loop run end to end on their own.
#pragma once

#include <string>
#include <vector>

#include "model/robot_description.hpp"
#include "splitmpc/lcmt_joint_command.hpp"
#include "splitmpc/lcmt_robot_state.hpp"

namespace splitmpc::coordinator {

struct StandSettings {
  double kp = 80.0;  ///< Nm/rad, every joint (capped per joint, see jointGains)
  double kd = 2.0;   ///< Nm s/rad, every joint (capped per joint, see jointGains)
};

/// The simulator (or a robot's joint controller) applies tau = kp (q_des - q) + kd (v_des - v)
/// explicitly at every physics step of `physics_dt` seconds; for a joint of inertia I (the diagonal
/// of M at the nominal posture) that is stable only for kd dt / I < 2 and kp dt^2 / I < 1. A light
/// wrist (I ~ 7e-5 kg m^2) with kd = 1 at 1 kHz has kd dt / I ~ 14, 7 times the limit, and the
/// explicit PD diverges. Per joint j: kd_j = min(kd, 0.2 I_j / dt), kp_j = min(kp, 0.2 I_j / dt^2), i.e. a
/// tenth of the stability limits. Leg joints of the robots here keep the requested gains.
void jointGains(const model::RobotDescription& robot, double kp, double kd, double physics_dt,
                std::vector<double>& kp_out, std::vector<double>& kd_out);

/// Physics step of the simulator's default configuration (config/simulator.yaml: 1 kHz), s.
inline constexpr double kDefaultPhysicsDt = 0.001;

/// Why a state message was not answered; kOk when it was.
enum class StateCheck { kOk, kWrongSize, kNonFinite, kBadQuaternion };

/// Checks an lcmt_robot_state against the robot: sizes (nq = 7 + nj, nv = 6 + nj, num_joints = nj),
/// finite q, v and sim_time, unit base quaternion (|norm - 1| <= 1e-3). `why` (if given) says what
/// is wrong.
StateCheck checkState(const model::RobotDescription& robot, const lcmt_robot_state& state, std::string* why = nullptr);

class StandController {
 public:
  /// Sizes the command once from the robot (nj joints); nothing allocates in answer().
  StandController(const model::RobotDescription& robot, StandSettings settings);

  /// Writes into command() the answer to `state`: q_des = nominal posture, v_des = 0, tau_ff = 0,
  /// gains from the settings, state_seq = state.seq, mpc_tick +1 per answer, utime = now_us.
  /// A state that fails checkState is not answered (command() unchanged); returns the check.
  StateCheck answer(const lcmt_robot_state& state, int64_t now_us, std::string* why = nullptr);

  const lcmt_joint_command& command() const { return command_; }

 private:
  const model::RobotDescription& robot_;
  lcmt_joint_command command_;
};

}  // namespace splitmpc::coordinator
