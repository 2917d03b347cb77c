#pragma once
// A robot as read from config/robots/<name>.yaml and the URDF it points to: joint order, contacts,
// end-effectors, limits and nominal posture, validated once at load time. Everything downstream
// (dynamics model, simulator MJCF, OCP sizes) derives its sizes from this description.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <urdf_model/model.h>
#include <urdf_world/types.h>

namespace splitmpc::model {

/// Limits of one revolute joint: lower/upper position (rad), velocity (rad/s), effort (Nm).
struct JointLimits {
  double lower, upper, velocity, effort;
};

/// A point foot: `frame` is a URDF link placed at the centre of the foot sphere; radius in m.
struct ContactSpec {
  std::string name, frame;
  double radius;
};

/// An end-effector: `frame` is a URDF link (typically attached by a fixed joint).
struct EndEffectorSpec {
  std::string name, frame;
};

struct RobotDescription {
  std::string name;
  std::string yaml_path, urdf_path;          // as resolved (urdf relative to the YAML's folder)
  urdf::ModelInterfaceSharedPtr urdf;        // parsed once by urdfdom
  std::string base_link;                     // root link of the URDF, the floating base
  std::vector<std::string> joints;           // YAML order = order of q, v, tau
  std::vector<JointLimits> limits;           // per joint, YAML order (URDF <limit>, YAML override)
  std::vector<ContactSpec> contacts;         // YAML order = order of the contact forces
  std::vector<EndEffectorSpec> end_effectors;
  double nominal_base_height = 0.0;          // m, base origin above the ground at nominal posture
  Eigen::VectorXd nominal_posture;           // rad, size joints.size(), YAML joint order

  /// Number of actuated joints nj (= joints.size()).
  int nj() const { return static_cast<int>(joints.size()); }
  /// Configuration size nq = 7 + nj (base position, quaternion (w,x,y,z), joint angles).
  int nq() const { return 7 + nj(); }
  /// Velocity size nv = 6 + nj (base linear, base angular in the base frame, joint rates).
  int nv() const { return 6 + nj(); }
  /// Index of `joint` in `joints` (YAML order), or -1 if absent.
  int jointIndex(const std::string& joint) const;

  /// q (nq): base at (0, 0, nominal_base_height) m in world, identity orientation (w=1),
  /// joints at nominal_posture (rad).
  Eigen::VectorXd nominalConfiguration() const;
};

/// Loads and validates a robot YAML and its URDF (path in the YAML relative to the YAML's folder).
/// Throws splitmpc::ConfigError naming file, element, value and expectation on any problem:
/// unreadable/unparsable files, missing keys, unknown or duplicate names, non-revolute or unlisted
/// moving joints, non-positive masses, inertias that are not positive definite or violate the
/// triangle inequality, links not below the root (joint loops), bad limits, postures outside the
/// limits, non-finite numbers, <origin> offsets beyond 1e3 m, masses beyond 1e6 kg, inertia
/// entries beyond 1e6 kg m^2.
RobotDescription loadRobotDescription(const std::string& yaml_path);

/// Path of the YAML of the robot `name` in the source tree's config/robots/ folder (set at build
/// time), e.g. robotYamlPath("quadruped") -> ".../config/robots/quadruped.yaml".
std::string robotYamlPath(const std::string& name);

}  // namespace splitmpc::model
