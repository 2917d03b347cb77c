#pragma once
// Gaits and the MPC's references (Section IV of the paper): a periodic contact schedule per gait,
// base references integrated from the commanded velocity and yaw rate, and swing-foot references
// (lift-off to a touch-down point ahead of the hip, raised at mid-swing by step_height_ratio times
// the robot's nominal base height, so that the step scales with the legs).
//
// Gaits are phase patterns over the contacts, by contact name (LF, RF, LH, RH): a contact is in
// stance while its phase (t * f + offset, modulo 1) is below the duty factor. The step frequency f
// and height scale with the legs (dynamic similarity, equal Froude numbers): f = step_frequency_froude
// sqrt(|g| / h) and the apex step_height_ratio h, h the robot's nominal base height, unless the robot
// YAML's `tuning` gives them (model/robot_description.hpp).
//   trot   LF, RH 0.0; RF, LH 0.5   (duty 0.65, 1.35 Hz: the paper's)
//   pace   LF, LH 0.0; RF, RH 0.5
//   crawl  LF 0.0, RH 0.25, RF 0.5, LH 0.75 (its own duty factor, 0.8: three feet on the ground)
//   stand  every contact in stance

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gait/maneuver.hpp"
#include "model/model.hpp"
#include "model/robot_description.hpp"
#include "ocp/reference.hpp"

namespace splitmpc::gait {

struct GaitSettings {
  std::string gait = "trot";     // trot | pace | crawl | stand
  double duty_factor = 0.65;     // stance share of a period, (0, 1): trot and pace
  double crawl_duty_factor = 0.8;  // the crawl's, in (0.75, 1): three feet always on the ground
  double step_frequency_froude = 0.2664;  // step frequency x sqrt(h / |g|) (1.35 Hz at h = 0.382 m), in (0, 2]
  double step_height_ratio = 0.2618;  // swing-foot apex / nominal base height, in [0, 1]
  // The command until an lcmt_user_command arrives.
  Eigen::Vector2d velocity{0.0, 0.0};  // forward, lateral in the heading frame, m/s
  double yaw_rate = 0.0;               // rad/s
  double base_height = 0.0;            // m; 0 = the robot's nominal height
  // Limits of the command, wherever it comes from (the gait file, the coordinator's command line,
  // lcmt_user_command on USER_COMMAND): a command outside them is refused. The keyboard
  // controller (teleop/) steps within the same limits, read from the same file.
  Eigen::Vector2d max_velocity{2.0, 2.0};  // m/s, largest |forward|, |lateral|, >= 0
  double max_yaw_rate = 3.0;               // rad/s, largest |yaw rate|, >= 0
  double min_base_height = 0.0;            // m, range of a base_height other than 0 (nominal),
  double max_base_height = 1.0;            //    0 <= min <= max
  // End-effector task (robots with an end-effector): "none" holds the arm in its posture;
  // "spiral" moves every end-effector around a triangle in the plane across the heading (lateral
  // and vertical), centred at its nominal place relative to the moving base, so that its world
  // path is a triangular spiral along the walk (the paper's Fig. 1 task).
  std::string ee_task = "none";
  double spiral_radius = 0.08;  // m, distance of the triangle's corners from its centre
  double spiral_period = 2.0;   // s per lap of the triangle
  std::string source = "<defaults>";

  /// The stance share of a period of `gait`: crawl_duty_factor for the crawl, else duty_factor.
  double duty() const { return gait == "crawl" ? crawl_duty_factor : duty_factor; }
};

/// Phase offset of `contact` in `gait` (throws std::invalid_argument naming the contact and gait
/// for a contact name the gait does not know or an unknown gait).
double phaseOffset(const std::string& gait, const std::string& contact);

/// Validates (ConfigError naming settings.source, the key, the value and the expectation).
void validateGaitSettings(const GaitSettings& settings);

/// Reads config/gait.yaml-style settings (every key optional, unknown keys refused); throws
/// ConfigError naming the file, the key (with its line), the value and the expectation.
GaitSettings loadGaitSettings(const std::string& path);
/// config/gait.yaml in the source tree.
std::string defaultGaitSettingsPath();

class ReferenceGenerator {
 public:
  /// `robot` and `model` must outlive the generator. N nodes at dt (s).
  ReferenceGenerator(const model::RobotDescription& robot, const model::Model& model, int N, double dt,
                     GaitSettings settings);

  /// New command: velocity (heading frame, m/s), yaw rate (rad/s), base height (m, 0 = nominal),
  /// gait name (empty: unchanged). Throws std::invalid_argument for an unknown gait or a
  /// non-finite value (the previous command stays).
  void setCommand(const Eigen::Vector2d& velocity, double yaw_rate, double base_height, const std::string& gait);

  /// References for nodes k = 0..N at times t + k dt from the measured configuration q (nq): base
  /// from q's position and yaw moving with the command, twist = the command, nominal posture,
  /// schedule of the gait, swing-foot positions, end-effector targets. `ref` is resized only on
  /// the first call. The first call also anchors the end-effector task in the world: the spiral
  /// follows the path the command gives from the base's pose at that first call (not the measured
  /// base), so it is a fixed world trajectory.
  void fill(double t, const Eigen::VectorXd& q, ocp::Reference& ref);

  const GaitSettings& settings() const { return settings_; }
  /// Hz: the robot YAML's tuning.step_frequency, else step_frequency_froude sqrt(|g| / h), h the
  /// robot's nominal base height (m).
  double stepFrequency() const;
  /// m, the swing-foot apex above its stance height: the robot YAML's tuning.step_height, else
  /// step_height_ratio h.
  double stepHeight() const;

  /// The world target of end-effector e at time t (s): the operator's target if one is set, else
  /// the spiral task (around the commanded base path from the anchor); NaN before the anchor or
  /// without a task.
  Eigen::Vector3d endEffectorTarget(int e, double t) const;
  bool endEffectorTaskActive() const { return user_target_ || settings_.ee_task == "spiral"; }
  /// An operator's end-effector target (world, m) replaces the task while `active`.
  void setEndEffectorTarget(bool active, const Eigen::Vector3d& target);

  /// The maneuver's references replace the gait's. Its clock starts at the first fill, from the
  /// measured base's xy and heading there (at once if a fill came before); its last pose holds
  /// after its end. Throws ConfigError as ManeuverReference does for names the robot lacks.
  void setManeuver(ManeuverSettings maneuver);
  /// The maneuver, if one is set.
  const ManeuverReference* maneuver() const { return maneuver_ ? &*maneuver_ : nullptr; }
  /// s since the first fill (the maneuver's clock).
  double timeSinceStart(double t) const { return anchored_ ? t - anchor_t_ : 0.0; }

 private:
  const model::RobotDescription& robot_;
  const model::Model& model_;
  int N_;
  double dt_;
  GaitSettings settings_;
  ocp::Reference base_;                 // standing reference (posture, end-effectors)
  Eigen::Matrix3Xd foot_offset_;        // nominal foot positions relative to the base, yaw frame
  double nominal_height_ = 0.0;
  std::vector<double> offsets_;         // per contact: phase offset of the gait
  Eigen::Matrix3Xd ee_offset_;          // nominal end-effector positions relative to the base, yaw frame
  bool user_target_ = false;
  bool anchored_ = false;
  double anchor_t_ = 0.0, anchor_yaw_ = 0.0;
  Eigen::Vector2d anchor_p_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d user_target_position_ = Eigen::Vector3d::Zero();
  std::optional<ManeuverReference> maneuver_;
};

/// Yaw (rad) of the base quaternion (w, x, y, z).
double yawOf(const Eigen::Vector4d& quaternion);

}  // namespace splitmpc::gait
