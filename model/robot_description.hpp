#pragma once
// A robot as read from config/robots/<name>.yaml and the URDF it points to: joint order, contacts,
// end-effectors, limits and nominal posture, validated once at load time. Everything downstream
// (dynamics model, simulator MJCF, OCP sizes) derives its sizes from this description.
//
// Robot YAML schema (keys in any order, no others; units rad, m, s, kg, N, Nm):
//   name: NAME                  robot name
//   urdf: FILE                  URDF path, relative to the YAML's folder (or absolute), or
//                               package://PACKAGE/PATH: PATH in the installed package PACKAGE
//                               (packageShareDir()/PACKAGE/PATH, e.g. example-robot-data)
//   base_link: LINK             root link of the URDF, the floating base
//   joints: [JOINT, ...]        actuated joints, the order of q, v, tau; revolute or continuous
//   locked_joints: {JOINT: POS} optional; joints held at POS (rad for revolute/continuous, m for
//                               prismatic; within the URDF <limit> of a revolute/prismatic joint)
//   contacts: [{name, frame: LINK, radius: m}, ...]   point feet, order of the contact forces
//   end_effectors: [{name, frame: LINK}, ...]          optional
//   limits: {JOINT: {lower, upper, velocity, effort}}  optional overrides of the URDF <limit>
//   nominal: {base_height: m, posture: {JOINT: rad, ...}}  every joint of `joints`
//   tuning: {step_frequency: Hz, step_height: m, push_max_force: N, ipopt_iterations: K,
//            share_weight: 1/(dt N)^2, joint_velocity_weight: s^2/rad^2}
//                               optional, each key optional: values of this robot that replace the
//                               defaults (the gait's dimensionless step frequency and height of
//                               config/gait.yaml times the nominal base height; config/simulator.yaml's
//                               push force per kg times the mass; config/admm.yaml's Ipopt iterations
//                               of each local solve per ADMM iteration, the distributed MPC's budget
//                               per cycle, and its share_weight, admm::forRobot; config/ocp.yaml's
//                               weights.joint_velocity, ocp::forRobot);
//                               the paper's robots carry the paper's values
//
// URDF rules (what a published vendor URDF may contain):
//   * Every non-fixed joint is either in `joints` or in `locked_joints`; otherwise loading fails
//     naming the YAML, the joint and both options. A joint is never in both.
//   * A locked joint becomes a fixed joint at its position (see RobotDescription::urdf).
//   * Links attached by fixed joints (chains included) are merged into the body they hang from:
//     mass added, centre of mass averaged, rotational inertia moved by the parallel-axis theorem;
//     each link stays a named frame. Such links may be massless (no <inertial>, or mass 0 with all
//     inertia entries 0), e.g. sensor and camera frames, or point masses (inertia 0).
//   * Each link's <inertial>: mass >= 0 kg; mass 0 only with a zero inertia; inertia symmetric
//     positive semi-definite.
//   * Each body (the base, or a link reached through a joint of `joints`, with the links merged
//     into it) must have a mass > 0 kg and a positive definite inertia about its centre of mass
//     with principal moments I1 + I2 >= I3 (a link merged into a body may violate it alone).
//   * A `continuous` joint is a revolute joint without position limits: lower = -inf, upper = +inf
//     (the URDF's lower/upper are ignored, as the URDF specification says), unless the YAML
//     `limits` gives both lower and upper. Its velocity and effort limits come from its URDF
//     <limit> or the YAML `limits`; without either, loading fails. Consumers that need finite
//     bounds treat an infinite position limit as "no bound".
//   * <visual>/<collision> geometry is not needed by the dynamics: mesh files are never opened
//     here (the simulator's MJCF draws the visual meshes it can read, simulator/mjcf.hpp).
//   * Kinematic loops (a link that is the child of two joints, or links not below the root) and
//     moving joints of other types (prismatic unless locked, floating, planar) are refused.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <urdf_model/model.h>
#include <urdf_world/types.h>

namespace splitmpc::model {

/// Limits of one revolute or continuous joint: lower/upper position (rad), velocity (rad/s), effort
/// (Nm). Velocity and effort are finite and > 0. Position limits are finite with lower < upper, or
/// lower = -inf and upper = +inf for a continuous joint without position limits (positionLimited()
/// false); code that needs finite bounds must test positionLimited().
struct JointLimits {
  double lower, upper, velocity, effort;

  bool positionLimited() const { return lower > -std::numeric_limits<double>::infinity() || upper < std::numeric_limits<double>::infinity(); }
};

/// A URDF joint held at a fixed position (YAML `locked_joints`).
struct LockedJoint {
  std::string name;
  std::string type;  // URDF type before locking: "revolute", "continuous" or "prismatic"
  double position;   // rad (revolute, continuous) or m (prismatic)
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
  // Parsed once by urdfdom, then with every locked joint turned into a fixed joint whose <origin>
  // includes the locked position (origin * rotation about the axis, or origin * translation along
  // it), so that every consumer walking the tree sees the robot as modelled.
  urdf::ModelInterfaceSharedPtr urdf;
  std::string base_link;                     // root link of the URDF, the floating base
  std::vector<std::string> joints;           // YAML order = order of q, v, tau
  std::vector<LockedJoint> locked_joints;    // YAML `locked_joints`, in file order
  std::vector<JointLimits> limits;           // per joint, YAML order (URDF <limit>, YAML override)
  std::vector<ContactSpec> contacts;         // YAML order = order of the contact forces
  std::vector<EndEffectorSpec> end_effectors;
  double nominal_base_height = 0.0;          // m, base origin above the ground at nominal posture
  Eigen::VectorXd nominal_posture;           // rad, size joints.size(), YAML joint order
  // YAML `tuning` (empty: the scaled default): trot step frequency (Hz, > 0), swing-foot apex above
  // its stance height (m, >= 0), largest push on the base in the simulator (N, >= 0); Ipopt
  // iterations of each local solve per ADMM iteration (1..100; empty: config/admm.yaml's) and the
  // ADMM's share weight (> 0; empty: config/admm.yaml's share_weight); the OCP's joint velocity
  // weight (s^2/rad^2, >= 0; empty: config/ocp.yaml's weights.joint_velocity).
  std::optional<double> step_frequency, step_height, push_max_force, share_weight, joint_velocity_weight;
  std::optional<int> ipopt_iterations;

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
/// Throws splitmpc::ConfigError naming file, element, value and expectation on any problem (see
/// the rules in the file comment): unreadable/unparsable files, missing keys, unknown or duplicate
/// names, unsupported, unlisted or doubly listed moving joints, lock positions outside the limits,
/// negative masses, link inertias that are not positive semi-definite, bodies without mass or with
/// an inertia that is not positive definite or violates the triangle inequality, kinematic
/// loops, bad limits, postures outside the limits, non-finite numbers, <origin> offsets beyond
/// 1e3 m, masses beyond 1e6 kg, inertia entries beyond 1e6 kg m^2.
RobotDescription loadRobotDescription(const std::string& yaml_path);

/// Folder holding the installed packages that package://PACKAGE/PATH URIs name (set at build time:
/// SPLITMPC_ROBOT_DATA_DIR's share/ folder, where scripts/install-deps installs example-robot-data).
std::string packageShareDir();

/// The file a URDF resource URI names (a <mesh filename>): package://PACKAGE/PATH under
/// packageShareDir(), file://PATH, an absolute path, or a path relative to the folder of
/// `urdf_path`. The file is not opened and need not exist; "" for an empty URI, a package:// URI
/// without a path, or another scheme (http://, ...).
std::string resolveResourcePath(const std::string& urdf_path, const std::string& uri);

/// Path of the YAML of the robot `name` in the source tree's config/robots/ folder (set at build
/// time), e.g. robotYamlPath("quadruped") -> ".../config/robots/quadruped.yaml".
std::string robotYamlPath(const std::string& name);

}  // namespace splitmpc::model
