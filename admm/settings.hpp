#pragma once
// Settings of the consensus ADMM (config/admm.yaml), their loader, and the OCP settings of the local
// problems they imply (subsystemSettings). The solver processes need only this part of the ADMM.

#include <string>
#include <vector>

#include "model/robot_description.hpp"
#include "ocp/settings.hpp"
#include "ocp/subsystem.hpp"

namespace splitmpc::admm {

/// Settings of the ADMM (config/admm.yaml; every key optional, unknown keys refused). The defaults
/// are the shipped closed-loop values of config/admm.yaml; the paper's Algorithm 1 is
/// config/admm_paper.yaml.
struct AdmmSettings {
  double rho = 10.0;         // consensus weight (cost 0.5 rho_k |v_base_k - (z_k - y_i,k)|^2), > 0
  // rho_k = rho (1 + (rho_tail_scale - 1) k / N), >= 1 (consensusScale; 1: rho at every
  // node, as in the paper). In the receding horizon, with one ADMM iteration per cycle, a node k
  // from the end has had only k ADMM iterations since it entered the horizon, and the residual
  // sits at the newest nodes; a stiffer consensus there lets them catch up, while the first
  // nodes, whose plan is applied, keep rho.
  // shift() keeps rho_k y_k (the unscaled dual) of a node as it moves one node earlier.
  double rho_tail_scale = 30.0;
  double sigma = 1.0;        // proximal weight (cost 0.5 sigma |x_i - x_i^prev|^2), >= 0
  // The proximal weight at the terminal node N is sigma * sigma_terminal_scale, >= 0 (1: sigma at
  // every node, as in the paper). In the receding horizon the terminal node is the newest and
  // least converged one; the proximal term there slows its consensus (docs/distributed.md,
  // "sigma, sigma_terminal_scale").
  double sigma_terminal_scale = 0.0;
  double epsilon = 1e-3;     // stopping threshold on ||r||_2 (m/s and rad/s mixed), > 0
  int max_iterations = 20;   // ADMM iteration cap of run(), >= 1
  int ipopt_iterations = 3;  // Ipopt iterations per subsystem per ADMM iteration, >= 1 (see forRobot)
  // theta in (0, (1 + sqrt 5) / 2): the dual step, y_i += theta (v_i - z) (1: plain ADMM, the
  // paper). Above 1 the duals integrate the residual faster; for convex problems ADMM converges
  // for every theta below the golden ratio (Glowinski's step; Fortin and Glowinski 1983). Only the
  // y_i take the step; the sharing dual u (wrench_sharing) keeps step 1. In the receding horizon
  // with one ADMM iteration per cycle the duals follow a moving problem, and a longer step lets
  // them keep up (docs/distributed.md, "dual_step").
  double dual_step = 1.6;
  // A local solve capped at ipopt_iterations is handed on when its largest constraint violation
  // (row units, see ocp::SolveResult) is below this, in (0, 1) (replaces the OCP settings' value).
  double accept_infeasibility = 0.5;
  // beta in (0, 1]: the others' trajectories handed to a subsystem are beta * (owner's new iterate)
  // + (1 - beta) * (what was handed before) (1: the owner's last iterate, as in the paper). Below 1
  // it damps the Jacobi over-correction of the coupling (two subsystems correcting the same base
  // error with their own forces at once).
  double coupling_relaxation = 0.5;
  // Base terms of the cost (base position, orientation, twist weights) in every local problem
  // with base rows: false = the full weights in each (every such subsystem carries the whole base
  // dynamics, so the centralized optimum is a fixed point with zero duals up to the rows a
  // subsystem does not have); true = divided by the number of subsystems with base rows (the
  // local costs sum to the centralized one). A free copy of the base (below) has none either way.
  bool split_base_cost = false;
  // A subsystem without contacts (an arm) leaves its base dynamics rows free: its coupling wrench
  // (eq. 7a) is whatever makes its copy of the base follow the consensus, and its effect on the
  // base reaches the others through its joint trajectories (and the coupling prices). With the
  // rows imposed, the arm can move its copy of the base only by swinging itself. That free copy
  // has no base tracking cost (OcpProblem::base_rows), and in the cold start of initialize() it
  // follows the reference twist with weight rho at every node (rho_tail_scale applies to the
  // consensus of the ADMM iterations, not to this start guess). Applies when the partition has
  // two subsystems or more and one of them has contacts.
  bool free_contactless_base = true;
  // Coupling prices (ocp::BaseRowPrices): each local cost gets the other subsystems' base-row
  // multipliers times the derivatives of their base rows with respect to its joints and forces, so
  // that the fixed point is the centralized optimum rather than a Nash equilibrium of the local
  // problems (with split_base_cost). See AdmmCore::parameters. Off by default: the prices come
  // from the local multipliers and are only as good as the local solves; with one Ipopt
  // iteration per ADMM iteration the ADMM does not converge with them (docs/log.md).
  // test_centralized.cpp runs them with converged local solves.
  bool coupling_prices = false;
  // Shared correction of the base wrench (ocp::OcpParameters::base_force_scale, filled by
  // sharedCorrection): each of the S_b subsystems with base rows counts the change of its own
  // contact forces from its last iterate c_k times in its base rows, c_k = 1 + (S_b - 1)(1 - k/N)
  // at interval k, so that at the first intervals it closes 1 / S_b of the base-wrench gap and the
  // S_b corrections add up to one. Without it every subsystem corrects an error of the measured
  // state in full with its own forces, as if the others' forces stayed fixed, and in closed loop
  // with one ADMM iteration per cycle the correction is applied S_b times (the front/hind force
  // split oscillates with period two cycles). The factor falls to about 1 at the newest
  // intervals, where the force changes are the contact events entering the horizon, which differ
  // between the subsystems (docs/distributed.md, "The shared correction"). Exact at a fixed point.
  bool share_base_correction = true;
  // Wrench sharing (sharing ADMM on the base dynamics): the base rows of each of the S_b
  // subsystems with base rows carry a share s_i (6 per interval, row units): rows_i = s_i +
  // sum_{j != i} s_j^prev, and the coupling sum_i s_i = 0 (the whole robot's base rows) is
  // enforced by one scaled dual u for all: the local cost adds 0.5 w |s_i - s_i^prev +
  // mean_j s_j^prev + u|^2 (w = share_weight) and u += mean_j s_j after each iteration. At a
  // fixed point every local multiplier of the base rows is the common w u, so the local joint and
  // force conditions are the centralized ones without coupling prices; each base copy pays
  // -(S_b - 1) / S_b of its rows' multipliers times their base derivatives (the rows count S_b
  // times on the base), and a subsystem without base rows (the arm with free_contactless_base)
  // pays the mean of the others' prices on its joints. With replicated hard rows
  // (wrench_sharing false) the split of the rows' multiplier between the copies is free and the fixed
  // point is not unique (docs/distributed.md, "Why wrench sharing"). Combines with share_base_correction (the own forces'
  // conditions then take back (S_b - 1) of their own prices), not with coupling_prices.
  bool wrench_sharing = true;
  double share_weight = 100.0;  // w, 1 / (row unit)^2 (rows are dt times a wrench: dt N, dt N m), > 0
  std::string source = "<defaults>";  // file or "<defaults>", for error messages
};

/// Factor of the consensus weight at node k of N: 1 + (tail_scale - 1) k / N, from 1 at node 0 to
/// tail_scale at node N (AdmmSettings::rho_tail_scale).
inline double consensusScale(double tail_scale, int k, int N) {
  return 1.0 + (tail_scale - 1.0) * static_cast<double>(k) / static_cast<double>(N);
}

/// The shared correction's factor at interval k of N for S_b subsystems with base rows:
/// 1 + (S_b - 1)(1 - k / N) (AdmmSettings::share_base_correction; 1 for S_b = 1).
inline double sharedCorrection(int base_row_subsystems, int k, int N) {
  return 1.0 + (base_row_subsystems - 1.0) * (1.0 - 1.0 * k / N);
}

/// Reads and validates an ADMM settings YAML. Throws splitmpc::ConfigError naming the file, the
/// key, the value and the expectation.
AdmmSettings loadAdmmSettings(const std::string& path);
/// Same checks on settings built in code (errors name settings.source).
void validateAdmmSettings(const AdmmSettings& settings);
/// config/admm.yaml in the source tree.
std::string defaultAdmmSettingsPath();
/// `settings` for `robot`: its YAML's tuning.ipopt_iterations and tuning.share_weight replace
/// settings.ipopt_iterations and settings.share_weight where it sets them.
AdmmSettings forRobot(AdmmSettings settings, const model::RobotDescription& robot);

/// OCP settings of the local problems of `partition`: with admm.split_base_cost the base terms of
/// the cost (base position, orientation, linear and angular velocity weights) divided by the number
/// of subsystems with base dynamics rows (a subsystem whose rows are free, see
/// free_contactless_base, carries no base cost: OcpProblem zeroes it, so the local base costs still
/// add up to the centralized one); free_base_dynamics only for a split with contacts somewhere;
/// accept_infeasibility from the ADMM settings. Everything else unchanged. Throws
/// std::invalid_argument for an empty partition.
ocp::OcpSettings subsystemSettings(const ocp::OcpSettings& settings, const std::vector<ocp::Subsystem>& partition,
                                   const AdmmSettings& admm);

}  // namespace splitmpc::admm
