// The stand controller: joint PD on the robot's nominal posture. It is what the coordinator runs
// before the MPC takes over and what it falls back to (safe stand); it also lets the simulator and
// the LCM loop run end to end on their own.
#pragma once

#include <string>

#include "model/robot_description.hpp"
#include "splitmpc/lcmt_joint_command.hpp"
#include "splitmpc/lcmt_robot_state.hpp"

namespace splitmpc::coordinator {

struct StandSettings {
  double kp = 80.0;  ///< Nm/rad, every joint
  double kd = 2.0;   ///< Nm s/rad, every joint
};

/// Why a state message was not answered; kOk when it was.
enum class StateCheck { kOk, kWrongSize, kNonFinite, kBadQuaternion };

/// Checks an lcmt_robot_state against the robot: sizes (nq = 7 + nj, nv = 6 + nj, num_joints = nj),
/// finite q and v, unit base quaternion (|norm - 1| <= 1e-3). `why` (if given) says what is wrong.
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
