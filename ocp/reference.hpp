#pragma once
// Per-node references of the OCP and the contact schedule, plus a small generator (standing, trot
// in place) for tests and benchmarks. The gait scheduler proper belongs to coordinator/.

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

/// Gait of the trot generator.
struct TrotParams {
  double duty_factor = 0.65;     // stance share of a period (-)
  double step_frequency = 1.35;  // Hz
  double step_height = 0.1;      // m, swing-foot height above its nominal position at mid-swing
};

/// Trot in place: contacts named LF and RH in phase, RF and LH half a period later (any other
/// contact name is an error: std::invalid_argument). Node k is at time t0 + k dt (s); a contact
/// is in stance while its phase is below the duty factor; a swing foot's reference height is its
/// nominal height plus step_height * sin^2(pi s), s in [0, 1] the swing progress (smooth, zero
/// vertical velocity at lift-off and touch-down).
Reference trotReference(const model::RobotDescription& robot, const model::Model& model, int nodes, double dt,
                        double t0, const TrotParams& params = {});

/// World positions (m) of the contact frames at the nominal configuration (3 x ncontacts).
Eigen::Matrix3Xd nominalFootPositions(const model::RobotDescription& robot, const model::Model& model);

}  // namespace splitmpc::ocp
