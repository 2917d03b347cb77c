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
};

struct ManeuverSettings {
  std::string name;                    // the file's stem (stand_up)
  std::vector<std::string> pivot;      // contacts in stance in every phase; their mean is held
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

  /// Starts the maneuver with the base at world xy `position` and heading `yaw` (rad): the pivot
  /// is held where the nominal stance there puts it.
  void start(const Eigen::Vector2d& position, double yaw);
  /// References of nodes k = 0..ref.nodes at times s + k dt since the start (ref sized by the
  /// caller, e.g. ocp::standingReference). Allocates nothing.
  void fill(double s, double dt, ocp::Reference& ref);

 private:
  /// Configuration (nq) of the reference at time s into q_.
  void configurationAt(double s);
  /// World mean (m) of the pivot contacts at q_ (updates the forward kinematics in data_).
  Eigen::Vector3d pivotMean();

  const model::RobotDescription& robot_;
  const model::Model& model_;
  ManeuverSettings settings_;
  std::vector<Eigen::VectorXd> key_posture_;   // per phase: posture at its end (nj)
  std::vector<std::vector<bool>> key_stance_;  // per phase: per contact
  std::vector<double> key_end_;                // per phase: end time (s)
  std::vector<int> pivot_;                     // contact indices
  double duration_ = 0.0;
  Eigen::Vector3d pivot_start_ = Eigen::Vector3d::Zero();  // world, m
  double yaw_ = 0.0;
  model::Data data_;
  Eigen::VectorXd q_, q_ahead_, q_behind_;
};

}  // namespace splitmpc::gait
