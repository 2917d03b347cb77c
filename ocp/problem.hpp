#pragma once
// The immutable description of one subsystem OCP (model, subsystem, settings, layout and the
// structural facts derived from them once) and the per-solve parameters through which the joints
// and contacts the subsystem does not own enter (issue 5's decomposed dynamics and ADMM terms).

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
  /// False for a subsystem without contacts when settings.free_base_dynamics (an arm in the ADMM):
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

/// Factor of the consensus weight at node k of N: 1 + (tail_scale - 1) k / N, from 1 at node 0 to
/// tail_scale at node N (AdmmSettings::rho_tail_scale).
inline double consensusScale(double tail_scale, int k, int N) {
  return 1.0 + (tail_scale - 1.0) * static_cast<double>(k) / static_cast<double>(N);
}

/// Per-solve parameters (all sizes fixed by the problem; see makeParameters).
struct OcpParameters {
  Eigen::MatrixXd other_q;       // n_other x (N+1), rad: angles of the joints not owned
  Eigen::MatrixXd other_v;       // n_other x (N+1), rad/s
  Eigen::MatrixXd other_a;       // n_other x N, rad/s^2: (v_{k+1} - v_k) / dt of the others' plan
  Eigen::MatrixXd other_forces;  // 3 n_other_contacts x N, N, world: forces of the contacts not owned
  Eigen::Matrix<double, 6, Eigen::Dynamic> twist_target;  // 6 x (N+1), base frame: ADMM consensus target
  double rho = 0.0;              // weight of 0.5 rho_k |v_base_k - twist_target_k|^2 at node 0
  double rho_tail_scale = 1.0;   // >= 1: rho_k = rho * consensusScale(rho_tail_scale, k, N) (1: rho at every node)
  Eigen::MatrixXd proximal_x;    // nx x (N+1): proximal target of x_k (layout order)
  double sigma = 0.0;            // weight of 0.5 sigma |x_k - proximal_x_k|^2 at nodes 0 .. N - 1
  double sigma_terminal_scale = 1.0;  // >= 0: the weight at node N is sigma * sigma_terminal_scale
  /// Shared correction of the base wrench (ADMM option share_base_correction): the base rows count
  /// the own contact forces as force_share * lambda - (force_share - 1) * own_forces, i.e. they
  /// assume that each of the force_share subsystems with base rows changes its part of the base
  /// wrench as this one does, so each closes 1 / force_share of the gap left by the last iterate
  /// (plain Jacobi: every subsystem closes all of it, and a correction of the measured state is
  /// applied force_share times). 1: off. Exact at a fixed point (lambda = own_forces).
  /// force_share_fade in [0, 1] lets the factor fall over the horizon: interval k counts
  /// forceShareAt(*this, k, N) = 1 + (force_share - 1) (1 - force_share_fade k / N) (0: force_share
  /// at every interval; 1: from force_share at interval 0 to nearly 1 at the last). A correction
  /// of the measured state is common to the subsystems at the first intervals; at the newest
  /// intervals their force changes are the contact events of the new tail, which differ between
  /// the subsystems and are not repeated by the others.
  Eigen::MatrixXd own_forces;    // 3 nc x N, N, world: this subsystem's forces of the last iterate
  double force_share = 1.0;      // >= 1
  double force_share_fade = 0.0; // in [0, 1]
  /// n (layout.numVariables()): linear cost term linear_cost . x, the coupling prices of the ADMM
  /// (the other subsystems' base-row multipliers times the derivatives of their base rows with
  /// respect to this subsystem's joints and forces; see CouplingPrices).
  Eigen::VectorXd linear_cost;
  /// Wrench sharing (ADMM option wrench_sharing; layout.ns = 6, else 0 x N): the base rows of
  /// interval k equal s_k + others_share_k, s_k (this subsystem's share of the base wrench
  /// balance) priced by 0.5 share_weight |s_k - share_target_k|^2. Row units (dt N, dt N m).
  Eigen::MatrixXd others_share;  // 6 x N: the sum of the other subsystems' last shares
  Eigen::MatrixXd share_target;  // 6 x N: s_k^prev - mean_j s_j,k^prev - u_k (sharing ADMM)
  double share_weight = 0.0;     // 1 / row unit^2
};

/// The shared correction's factor of interval k (OcpParameters::force_share, force_share_fade).
inline double forceShareAt(const OcpParameters& p, int k, int N) {
  return 1.0 + (p.force_share - 1.0) * (1.0 - p.force_share_fade * k / N);
}

/// What a solved subsystem reports about its base dynamics rows: mu_k^T d(base rows_k)/d(quantity)
/// for every joint and contact force of the robot (own and others'), with mu_k the Ipopt
/// multipliers of its 6 base rows of interval k (Lagrangian f + mu^T g). The ADMM averages them
/// over the subsystems and adds the result to each owner's cost as a linear term
/// (OcpParameters::linear_cost): every subsystem then sees the effect of its joints and forces on
/// the base dynamics of the whole robot, and the fixed point satisfies the centralized optimality
/// conditions (the replicated base rows' multipliers add up to the centralized one) instead of
/// being a Nash equilibrium of the local problems.
struct CouplingPrices {
  Eigen::MatrixXd q;       // nj x (N+1), YAML joint order: per joint angle at node k (k < N used)
  Eigen::MatrixXd v;       // nj x (N+1): per joint velocity at node k
  Eigen::MatrixXd a;       // nj x N: per joint acceleration of interval k
  Eigen::MatrixXd forces;  // 3 nc x N, YAML contact order: per contact force component
  Eigen::MatrixXd base_q;  // 7 x (N+1): per base position and raw quaternion coordinate at node k
  Eigen::MatrixXd base_v;  // 6 x (N+1): per base twist coordinate at node k
  Eigen::MatrixXd base_a;  // 6 x N: per base acceleration coordinate of interval k
};

/// Zero prices of the right sizes.
CouplingPrices makeCouplingPrices(const OcpProblem& problem);

/// Zero parameters of the right sizes (rho = sigma = 0: the centralized problem).
OcpParameters makeParameters(const OcpProblem& problem);

/// Throws std::invalid_argument naming the member whose size does not match the problem.
void checkParameters(const OcpProblem& problem, const OcpParameters& parameters);

}  // namespace splitmpc::ocp
