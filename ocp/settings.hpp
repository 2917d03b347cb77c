#pragma once
// Settings of the whole-body OCP and its Ipopt solver (config/ocp.yaml): horizon, contact model,
// cost weights and solver options, with in-class defaults and one validating loader.

#include <map>
#include <string>

#include <Eigen/Core>

#include "model/robot_description.hpp"

namespace splitmpc::ocp {

/// How the Hessian of the Lagrangian is given to Ipopt.
enum class HessianMode {
  GaussNewton,    // J_r^T W J_r of the least-squares cost (PSD, constraint curvature ignored)
  LimitedMemory,  // Ipopt's L-BFGS approximation (hessian_approximation limited-memory)
  Exact,          // exact Hessian of obj_factor f + lambda^T g in the raw NLP variables (automatic
                  // differentiation; eval_h allocates in this mode only, see ocp_nlp_hessian.cpp)
};

/// The linear solver under Ipopt's augmented system.
enum class LinearSolver {
  Riccati,  // the stage-wise Riccati recursion of kkt/ (StageKktSolver; Gauss-Newton Hessian only)
  Mumps,    // Ipopt's MUMPS (general sparse LDL', symbolic analysis at every solve)
};

/// Weights of the least-squares cost 0.5 * sum_k r_k^T W r_k (diagonal W; units: 1/unit^2 of r).
struct CostWeights {
  Eigen::Vector3d base_position{100.0, 100.0, 500.0};      // world x y z, 1/m^2
  Eigen::Vector3d base_orientation{500.0, 500.0, 200.0};    // vec(conj(quat_ref) * quat), -
  Eigen::Vector3d base_linear_velocity{10.0, 10.0, 10.0};   // base frame, s^2/m^2
  Eigen::Vector3d base_angular_velocity{10.0, 10.0, 10.0};  // base frame, s^2/rad^2
  double joint_position = 10.0;                             // 1/rad^2, every owned joint
  std::map<std::string, double> joint_position_overrides;  // per joint name, 1/rad^2
  double joint_velocity = 0.1;                              // s^2/rad^2
  double joint_torque = 1e-3;                               // 1/(Nm)^2
  Eigen::Vector3d contact_force{1e-3, 1e-3, 1e-3};          // world x y z, 1/N^2 (vs weight share)
  Eigen::Vector3d swing_foot{5000.0, 5000.0, 20000.0};     // world x y z, 1/m^2 (swing nodes)
  Eigen::Vector3d end_effector{3000.0, 3000.0, 3000.0};     // world x y z, 1/m^2
  double terminal_scale = 10.0;                             // state weights at node N multiplied by it
};

struct OcpSettings {
  // Horizon.
  int nodes = 50;     // N: shooting intervals (states 0..N, inputs 0..N-1)
  double dt = 0.01;   // s per interval
  // Contact model.
  double friction_coefficient = 0.6;  // mu of the linear pyramid |f_x|, |f_y| <= mu f_z
  double max_normal_force = 600.0;    // N, upper bound on f_z of a stance foot
  double baumgarte_gain = 20.0;       // 1/s, stance foot z velocity = -K_b (p_z - r)
  CostWeights weights;
  // Solver.
  HessianMode hessian = HessianMode::GaussNewton;
  LinearSolver linear_solver = LinearSolver::Riccati;
  int max_iter = 3;                  // Ipopt iterations per warm solve (the centralized MPC's per cycle)
  int cold_max_iter = 200;           // Ipopt iterations of a cold solve
  double tol = 1e-6;                 // Ipopt tol (scaled NLP error)
  double constr_viol_tol = 1e-8;     // Ipopt constr_viol_tol (unscaled, constraint units)
  double acceptable_tol = 1e-4;      // Ipopt acceptable_tol
  double warm_mu_init = 1e-6;        // mu_init of warm-started solves
  double warm_bound_push = 1e-6;     // bound_push / bound_frac of warm-started solves
  double warm_mult_bound_push = 1e-6;  // warm_start_mult_bound_push
  double accept_infeasibility = 1e-2;  // a capped solve is handed on only below this violation
  int print_level = 0;               // Ipopt print_level (0: silent)
  // MUMPS column permutation/scaling in the analysis phase (Ipopt mumps_permuting_scaling, 0..7).
  // The analysis runs at every solve (the TNLP adapter rebuilds its spaces); 0 (off) was chosen
  // over Ipopt's default after a same-run comparison on one core (docs/log.md).
  int mumps_permuting_scaling = 0;
  // Structure of a subsystem's problem inside a split of the robot (set in code by the caller that
  // splits it, not read from ocp.yaml): a subsystem without contacts leaves its 6 base dynamics
  // rows free (its coupling wrench F_i of eq. 7a is whatever its other terms make it, and
  // OcpProblem zeroes its base weights: that copy of the base has no tracking cost of its own) ...
  bool free_base_dynamics = false;
  // ... every accepted solve computes the prices of its base rows (BaseRowPrices) ...
  bool base_row_prices = false;
  // ... and the base rows carry a share variable s_k per row (the share block of OcpParameters:
  // base rows = s_k + share_offset_k, s_k priced by 0.5 w |s_k - share_target_k|^2).
  bool base_share = false;

  /// Where these settings came from (file path or "<defaults>"), for error messages.
  std::string source = "<defaults>";
};

/// Reads and validates an OCP settings YAML; every key is optional (defaults above), unknown keys
/// are refused. Throws splitmpc::ConfigError naming the file, the key, the value and what was
/// expected.
OcpSettings loadOcpSettings(const std::string& path);

/// Validates settings built in code (same checks as loadOcpSettings; errors name settings.source).
void validateOcpSettings(const OcpSettings& settings);

/// `settings` with the values the robot YAML's `tuning` replaces (model/robot_description.hpp):
/// weights.joint_velocity from tuning.joint_velocity_weight. `source` then names the robot YAML too.
OcpSettings forRobot(OcpSettings settings, const model::RobotDescription& robot);

/// Path of config/ocp.yaml in the source tree (set at build time).
std::string defaultOcpSettingsPath();

}  // namespace splitmpc::ocp
