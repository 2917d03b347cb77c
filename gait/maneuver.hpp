#pragma once
// Maneuvers: planned whole-body motions that replace the gait's references for a while (the
// paper's rearing onto the hind feet, Fig. 1 top). A maneuver is a sequence of phases, each with
// its contact schedule and the pose reached at its end (trunk pitch, joint posture); between the
// end of one phase and the next, the pose moves along a smoothstep (zero velocity at both ends),
// and after the last phase its pose and schedule hold. The base follows from the pose: it is
// placed so that the mean of the maneuver's pivot contacts (feet that stay on the ground
// throughout) stays where it started, at the nominal stance of the start. So a reference is one
// kinematically consistent configuration per node: base pose and posture, the feet where the
// forward kinematics of that configuration puts them, the base twist its time derivative.
//
// Files: config/maneuvers/NAME.yaml (schema below, loadManeuverSettings).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/model.hpp"
#include "model/robot_description.hpp"
#include "ocp/reference.hpp"

namespace splitmpc::gait {

struct ManeuverPhase {
  std::string name;
  double duration = 0.0;               // s, > 0
  std::vector<std::string> stance;     // contact names on the ground during the phase
  double pitch = 0.0;                  // rad, trunk pitch at the phase's end, nose-up positive
  std::vector<std::string> joints;     // posture at the phase's end: these joints (names) ...
  std::vector<double> angles;          // ... at these angles (rad); every other joint nominal
  double velocity = 0.0;               // m/s, forward speed of the pivot at the phase's end
  // Stepping: these contacts (not in `stance`) step in turn, contact j of n on the ground while
  // ((s - phase start) / step_period + j / n) mod 1 < step_duty, swinging from one touch-down to
  // the next with a step_height apex; the phase lasts a whole number of periods.
  std::vector<std::string> stepping;
  double step_period = 0.0;            // s, > 0 when stepping
  double step_duty = 0.0;              // stance share of a period, in (0, 1)
  double step_height = 0.0;            // m, >= 0
};

struct ManeuverSettings {
  std::string name;                    // the file's stem (stand_up)
  std::vector<std::string> pivot;      // contacts on the ground (or stepping) in every phase; their
                                       // mean stays where it started, moved by the phases' velocity
  // For the simulator's statistics of a run of this maneuver (scripts/demo passes them as
  // --fall-tilt and --hold-pitch): roll or pitch beyond fall_tilt counts as a fall; the summary's
  // pitch_hold_s is the longest time the trunk stayed at least hold_pitch nose-up.
  double fall_tilt = 0.5;              // rad, in (0, pi)
  double hold_pitch = 0.0;             // rad, in [0, fall_tilt)
  std::vector<ManeuverPhase> phases;   // at least one
  std::string source = "<defaults>";
};

/// Reads a maneuver file: keys pivot, fall_tilt, hold_pitch, phases (a list of mappings with name,
/// duration, stance, and optional pitch and posture {JOINT: rad}); unknown keys refused. Throws
/// ConfigError naming the file, the key (with its line), the value and the expectation. The robot's
/// names are checked by ManeuverReference.
ManeuverSettings loadManeuverSettings(const std::string& path);
/// config/maneuvers/NAME.yaml in the source tree.
std::string maneuverPath(const std::string& name);

class ManeuverReference {
 public:
  /// Checks the settings against the robot (ConfigError naming settings.source, the phase, the key
  /// and the name: a contact or joint the robot does not have, a pivot contact not in stance in
  /// some phase, an angle outside the joint's limits). `robot` and `model` must outlive it.
  ManeuverReference(const model::RobotDescription& robot, const model::Model& model, ManeuverSettings settings);

  const ManeuverSettings& settings() const { return settings_; }
  /// s, the sum of the phases' durations.
  double duration() const { return duration_; }
  /// Index of the phase at time s since the start (the last phase after the end).
  int phaseAt(double s) const;
  /// Trunk pitch (rad, nose-up positive) of the reference at time s since the start.
  double pitchAt(double s) const;
  /// m, the pivot's forward travel from the start at time s (the integral of the velocity).
  double distanceAt(double s) const;

  /// Starts the maneuver with the base at world xy `position` and heading `yaw` (rad): the pivot
  /// is held where the nominal stance there puts it.
  void start(const Eigen::Vector2d& position, double yaw);
  /// References of nodes k = 0..ref.nodes at times s + k dt since the start (ref sized by the
  /// caller, e.g. ocp::standingReference). While contacts step (node 0 in a stepping phase), the
  /// whole reference moves in xy so that node 0's base is at `base_xy`, the measured base (world,
  /// m): the touch-downs follow the robot, as the gait's do; that offset stays for the phases
  /// after. Allocates nothing.
  void fill(double s, double dt, const Eigen::Vector2d& base_xy, ocp::Reference& ref);

 private:
  /// The phase at time s and the progress u in [0, 1] through it.
  std::size_t progressAt(double s, double& u) const;
  /// Configuration (nq) of the reference at time s into q_.
  void configurationAt(double s);
  /// World mean (m) of the pivot contacts at q_ (updates the forward kinematics in data_).
  Eigen::Vector3d pivotMean();
  /// World position (m) of contact c in the reference configuration at time s (configurationAt).
  Eigen::Vector3d footAt(double s, int c);
  /// A stepping contact c (index j of n in its phase i) at time s: whether on the ground, and where
  /// (touch-down places: footAt at the touch-down, half a stance's travel ahead).
  bool steppingFoot(int i, int j, double s, Eigen::Vector3d& p);

  const model::RobotDescription& robot_;
  const model::Model& model_;
  ManeuverSettings settings_;
  std::vector<Eigen::VectorXd> key_posture_;   // per phase: posture at its end (nj)
  std::vector<std::vector<bool>> key_stance_;  // per phase: per contact
  std::vector<std::vector<int>> key_stepping_; // per phase: the stepping contacts' indices
  std::vector<double> key_distance_;           // per phase: the pivot's travel at its end (m)
  std::vector<double> key_end_;                // per phase: end time (s)
  std::vector<int> pivot_;                     // contact indices
  double duration_ = 0.0;
  Eigen::Vector3d pivot_start_ = Eigen::Vector3d::Zero();  // world, m
  double yaw_ = 0.0;
  Eigen::Vector2d shift_ = Eigen::Vector2d::Zero();  // m, world xy offset of the reference (fill)
  model::Data data_;
  Eigen::VectorXd q_;                          // the configuration of the last configurationAt
};

}  // namespace splitmpc::gait
