#pragma once
// Per-node references of the OCP and the contact schedule, and the standing reference. The gaits
// that fill them (the closed loop's, the tests' and the benchmarks') are gait/'s.

#include <vector>

#include <Eigen/Core>

#include "model/model.hpp"
#include "model/robot_description.hpp"

namespace splitmpc::ocp {

/// References for nodes k = 0..N (every matrix has N + 1 columns).
struct Reference {
  int nodes = 0;                                       // N
  Eigen::Matrix3Xd base_position;                      // 3 x (N+1), m, world
  Eigen::Matrix4Xd base_orientation;                   // 4 x (N+1), unit quaternion (w x y z) base->world
  Eigen::Matrix<double, 6, Eigen::Dynamic> base_twist; // 6 x (N+1), [m/s; rad/s], base frame
  Eigen::MatrixXd posture;                             // nj x (N+1), rad, every joint (YAML order)
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> stance;  // ncontacts x (N+1): true = stance
  std::vector<Eigen::Matrix3Xd> foot_position;         // per contact: 3 x (N+1), m, world (swing nodes)
  std::vector<Eigen::Matrix3Xd> end_effector_position; // per end-effector: 3 x (N+1), m, world
  std::vector<bool> end_effector_active;               // per end-effector: track its target or not

  /// Number of contacts in stance at node k.
  int stanceCount(int k) const { return static_cast<int>(stance.col(k).count()); }
};

/// Standing: every contact in stance, base at (0, 0, nominal height) with identity orientation and
/// zero twist, nominal posture, feet at their nominal positions, end-effector targets inactive
/// (set at their nominal positions).
Reference standingReference(const model::RobotDescription& robot, const model::Model& model, int nodes);

/// World positions (m) of the contact frames at the nominal configuration (3 x ncontacts).
Eigen::Matrix3Xd nominalFootPositions(const model::RobotDescription& robot, const model::Model& model);

}  // namespace splitmpc::ocp
