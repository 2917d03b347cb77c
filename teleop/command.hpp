#pragma once
// What the keyboard controller asks of the robot: the operator's command, stepped by keys within
// the limits of the coordinator's gait settings (gait/gait.hpp: max_velocity, max_yaw_rate,
// base_height_limits, read from the same config/gait.yaml), so that every lcmt_user_command it
// sends is one the coordinator takes.

#include <cmath>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "gait/gait.hpp"
#include "model/robot_description.hpp"
#include "teleop/keys.hpp"
#include "splitmpc/lcmt_user_command.hpp"

namespace splitmpc::teleop {

/// config/teleop.yaml: the steps of one key press and the controller's rates.
struct TeleopSettings {
  double velocity_step = 0.1;    // m/s per press, > 0
  double yaw_rate_step = 0.1;    // rad/s per press, > 0
  double height_step = 0.02;     // m per press, > 0
  double ee_step = 0.02;         // m per press of the end-effector target, > 0
  double ee_reach = 0.15;        // m, largest move of the target from its nominal place, per axis, >= 0
  double publish_rate = 10.0;    // Hz, the command is repeated this often (and sent on every change), > 0
  double refresh_rate = 10.0;    // Hz, screen redraws, > 0
  std::string source = "<defaults>";
};

/// Validates (ConfigError naming settings.source, the key, the value and the expectation).
void validateTeleopSettings(const TeleopSettings& settings);
/// Reads config/teleop.yaml-style settings (every key optional, unknown keys refused); throws
/// ConfigError naming the file, the key (with its line), the value and the expectation.
TeleopSettings loadTeleopSettings(const std::string& path);
/// config/teleop.yaml in the source tree.
std::string defaultTeleopSettingsPath();

/// The robot's base as last measured (lcmt_robot_state): where the end-effector target is placed.
struct BasePose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, world
  double yaw = 0.0;                                     // rad, about world z
};

/// What a robot's standing reference (ocp::standingReference) says the keys start from.
struct RobotNominal {
  double base_height = 0.0;  // m, what base_height 0 stands for
  Eigen::Vector3d ee_offset = Eigen::Vector3d::Constant(std::nan(""));  // m, the first end-effector
                             // relative to the base, heading frame; NaN without an end-effector
};
RobotNominal robotNominal(const model::RobotDescription& robot);

class OperatorCommand {
 public:
  /// gait: the coordinator's gait settings (limits and initial command; validated);
  /// nominal_height: the robot's nominal base height, m (what base_height 0 stands for);
  /// ee_offset: the nominal end-effector position relative to the base in the heading frame, m,
  /// or NaN for a robot without an end-effector.
  OperatorCommand(const gait::GaitSettings& gait, const TeleopSettings& settings, double nominal_height,
                  const Eigen::Vector3d& ee_offset);

  /// Applies one key; returns true if the command changed (kQuit and kNone change nothing). A
  /// step past a limit stops at the limit, and note() says so.
  bool apply(Key key);

  /// The message for time utime (us). The end-effector target (world) is the base's pose plus
  /// the target's offset in the heading frame; without a base pose (nullptr), or with one that is
  /// not finite, it is not sent.
  lcmt_user_command message(int64_t utime, const BasePose* base) const;

  const Eigen::Vector2d& velocity() const { return velocity_; }  ///< forward, lateral, m/s
  double yawRate() const { return yaw_rate_; }                    ///< rad/s
  /// m; 0 while the height is the nominal one (what the message carries)
  double baseHeight() const;
  double height() const { return height_; }  ///< m, the height in force (nominal at start)
  const std::string& gait() const { return gait_; }
  bool hasEndEffector() const { return ee_offset_.allFinite(); }
  bool endEffectorActive() const { return ee_active_; }
  /// m, the target relative to the base, heading frame
  const Eigen::Vector3d& endEffectorOffset() const { return ee_offset_; }
  /// What the last key did when it did not do what it says (a limit, no end-effector); empty else.
  const std::string& note() const { return note_; }
  const gait::GaitSettings& limits() const { return limits_; }

 private:
  double step(double value, double direction, double step, double limit_lo, double limit_hi, const char* what);

  gait::GaitSettings limits_;
  TeleopSettings settings_;
  double nominal_height_;
  Eigen::Vector3d ee_nominal_, ee_offset_;
  Eigen::Vector2d velocity_;
  double yaw_rate_, height_;
  std::string gait_;
  bool ee_active_ = false;
  std::string note_;
};

}  // namespace splitmpc::teleop
