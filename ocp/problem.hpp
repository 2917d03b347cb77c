#pragma once
// The immutable description of one subsystem OCP (model, subsystem, settings, layout and the
// structural facts derived from them once) and the per-solve parameters through which the joints
// and contacts the subsystem does not own enter, with the generic cost and base-row terms.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/model.hpp"
#include "model/robot_description.hpp"
#include "ocp/layout.hpp"
#include "ocp/settings.hpp"
#include "ocp/subsystem.hpp"

namespace splitmpc::ocp {

struct OcpProblem {
  /// Builds the model from `robot` and derives the structure. Throws splitmpc::ConfigError if a
  /// joint of settings.weights.joint_position_overrides is not a joint of the robot. Without base
  /// rows (see base_rows) the stored settings have zero base weights.
  OcpProblem(const model::RobotDescription& robot, Subsystem subsystem, OcpSettings settings);

  std::string robot_name;
  model::Model model;
  Subsystem subsystem;
  OcpSettings settings;
  Layout layout;
  /// False for a subsystem without contacts when settings.free_base_dynamics (an arm in a split):
  /// its 6 base dynamics rows are free and its copy of the base has no tracking cost of its own.
  bool base_rows = true;

  std::vector<int> other_joints;       // joints not owned (parameters), ascending YAML indices
  std::vector<int> other_contacts;     // contacts not owned (their forces are parameters)
  Eigen::VectorXd posture_weight;      // per owned joint (layout order), 1/rad^2
  std::vector<int> tracked_end_effectors;  // end-effectors moved by an owned joint
  double total_mass = 0.0;             // kg
  double gravity = 9.81;               // m/s^2, |model.gravity|
  /// related(i, j) (nv x nv): velocity indices i and j are on one root-to-leaf path, i.e. the
  /// structural non-zeros of M, dtau/dq, dtau/dv (entries of unrelated branches are zero).
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> related;
  /// in_support[c][i]: velocity index i moves contact c (all contacts, YAML order).
  std::vector<std::vector<bool>> contact_support;
  /// Position of each owned joint in the layout, per YAML joint (-1: not owned).
  std::vector<int> local_joint;
};

/// Per-solve parameters (all sizes fixed by the problem; see makeParameters). Besides the joints
/// and contacts the subsystem does not own, they are generic terms of the cost and of the base
/// dynamics rows that a caller fills (the terms by which a split of the robot keeps its
/// subsystems consistent); zero weights, unit force scales and zero offsets leave the plain OCP.
struct OcpParameters {
  // The joints and contacts not owned (decomposed dynamics, eq. 10 of the paper).
  Eigen::MatrixXd other_q;       // n_other x (N+1), rad: angles of the joints not owned
  Eigen::MatrixXd other_v;       // n_other x (N+1), rad/s
  Eigen::MatrixXd other_a;       // n_other x N, rad/s^2: (v_{k+1} - v_k) / dt of the others' plan
  Eigen::MatrixXd other_forces;  // 3 n_other_contacts x N, N, world: forces of the contacts not owned
  // Base twist tracking: cost 0.5 twist_weight_k |v_base_k - twist_target_k|^2 at nodes 0..N.
  Eigen::Matrix<double, 6, Eigen::Dynamic> twist_target;  // 6 x (N+1), [m/s; rad/s], base frame
  Eigen::VectorXd twist_weight;  // N+1, >= 0, s^2/m^2 (s^2/rad^2)
  // State tracking: cost 0.5 state_weight_k |x_k - state_target_k|^2 at nodes 0..N (layout order;
  // the quaternion's raw coordinates compared directly).
  Eigen::MatrixXd state_target;  // nx x (N+1)
  Eigen::VectorXd state_weight;  // N+1, >= 0, per state unit^-2
  /// Scaled own contact forces in the base dynamics rows: the 6 base rows of interval k count each
  /// own contact force as c_k lambda_k - (c_k - 1) base_force_reference_k, c_k = base_force_scale_k
  /// (1: the force itself; the joint rows always count lambda_k). Exact when lambda_k equals the
  /// reference.
  Eigen::VectorXd base_force_scale;       // N, finite, -
  Eigen::MatrixXd base_force_reference;   // 3 nc x N, N, world
  /// n (layout.numVariables()): linear cost term linear_cost . x (units: cost per variable unit).
  Eigen::VectorXd linear_cost;
  /// The share block (layout.ns = 6, else 0 x N): the base rows of interval k equal
  /// s_k + share_offset_k, with the share variables s_k priced by
  /// 0.5 share_tracking_weight |s_k - share_target_k|^2. Row units: dt N and dt N m.
  Eigen::MatrixXd share_offset;  // ns x N
  Eigen::MatrixXd share_target;  // ns x N
  double share_tracking_weight = 0.0;  // >= 0, 1 / row unit^2
};

/// What a solved subsystem reports about its base dynamics rows: mu_k^T d(base rows_k)/d(quantity)
/// for every joint and contact force of the robot (own and others') and every base coordinate,
/// with mu_k the Ipopt multipliers of its 6 base rows of interval k (Lagrangian f + mu^T g). A
/// caller that splits the robot can charge them to the owners of those quantities as a linear
/// cost (OcpParameters::linear_cost).
struct BaseRowPrices {
  Eigen::MatrixXd q;       // nj x (N+1), YAML joint order: per joint angle at node k (k < N used)
  Eigen::MatrixXd v;       // nj x (N+1): per joint velocity at node k
  Eigen::MatrixXd a;       // nj x N: per joint acceleration of interval k
  Eigen::MatrixXd forces;  // 3 nc x N, YAML contact order: per contact force component
  Eigen::MatrixXd base_q;  // 7 x (N+1): per base position and raw quaternion coordinate at node k
  Eigen::MatrixXd base_v;  // 6 x (N+1): per base twist coordinate at node k
  Eigen::MatrixXd base_a;  // 6 x N: per base acceleration coordinate of interval k
};

/// Zero prices of the right sizes.
BaseRowPrices makeBaseRowPrices(const OcpProblem& problem);

/// Parameters of the right sizes for the plain OCP: the others' trajectories zero, every weight
/// zero, every base force scale 1, offsets and the linear cost zero.
OcpParameters makeParameters(const OcpProblem& problem);

/// Throws std::invalid_argument naming the member whose size does not match the problem, or a
/// weight that is negative or not finite, or a base force scale that is not finite.
void checkParameters(const OcpProblem& problem, const OcpParameters& parameters);

}  // namespace splitmpc::ocp
