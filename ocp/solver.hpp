#pragma once
// The MPC solver of one subsystem OCP: the TNLP and the IpoptApplication are created once; every
// solve(x0, reference, parameters) reuses them (ReOptimizeTNLP after the first), warm-started from
// the previous solution shifted by shift(). A solution is handed on (accepted) only when it is
// finite and Ipopt succeeded, or stopped at the iteration cap below the accepted violation;
// otherwise the previous plan is kept and the result says so.

#include <memory>

#include <Eigen/Core>
#include <coin-or/IpIpoptApplication.hpp>

#include "ocp/kkt_solver.hpp"
#include "ocp/ocp_nlp.hpp"
#include "ocp/problem.hpp"
#include "ocp/reference.hpp"

namespace splitmpc::ocp {

enum class StartMode {
  Warm,  // previous (shifted) primal-dual solution, warm_start_init_point = yes, settings.max_iter
  Cold,  // x0 repeated over the horizon, default Ipopt initialization, settings.cold_max_iter
};

struct SolveResult {
  Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
  int iterations = 0;
  /// Largest bound violation over variables and rows at the returned point (row units: dynamics
  /// N s, integration m or rad, contact m/s or m, friction N).
  double primal_infeasibility = 0.0;
  double objective = 0.0;
  bool accepted = false;   // became the current plan
  bool warm = false;       // warm-started
  double solve_seconds = 0.0;  // wall time of the Ipopt call
  double eval_seconds = 0.0;   // of which inside the TNLP's eval_* callbacks
};

class SubsystemSolver {
 public:
  /// `problem` must outlive the solver.
  explicit SubsystemSolver(const OcpProblem& problem);

  /// x_0 of the subsystem (layout nx) from the full robot state q (nq), v (nv).
  Eigen::VectorXd subsystemState(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;

  /// Solves from the robot state q0 (nq), v0 (nv) for `reference` and `parameters`.
  /// max_iter < 0: the cap of the start mode from the settings. Warm falls back to Cold when no
  /// previous solution exists.
  SolveResult solve(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const Reference& reference,
                    const OcpParameters& parameters, StartMode mode = StartMode::Warm, int max_iter = -1);

  /// Moves the stored primal and dual solution one node earlier (the last node repeated), as the
  /// warm start of the next solve. The current plan (solution(), planState) is not moved.
  void shift();

  /// Forgets the stored solution (the next solve is cold).
  void reset() { has_solution_ = false; }

  bool hasSolution() const { return has_solution_; }
  /// The current plan: NLP vector (layout.numVariables()) of the last accepted solve.
  const Eigen::VectorXd& solution() const { return solution_; }
  /// Full robot q (nq) and v (nv) at node k of the current plan (others from the parameters).
  void planState(int k, Eigen::VectorXd& q, Eigen::VectorXd& v) const;

  /// Coupling prices of the current plan (computed at each accepted solve when
  /// settings.base_row_prices; zero otherwise). See BaseRowPrices.
  const BaseRowPrices& prices() const { return prices_; }

  const OcpProblem& problem() const { return problem_; }
  OcpNlp& nlp() { return *nlp_; }
  Ipopt::IpoptApplication& application() { return *app_; }

  /// What the Riccati path's linear solver did (settings.linear_solver riccati, after the first
  /// solve; nullptr otherwise).
  const KktStatistics* kktStatistics() const;
  /// The Riccati path's augmented-system solver (after the first solve; nullptr otherwise).
  StageKktSolver* kktSolver();
  /// Tests: check the residual of every Riccati solve in Ipopt's system (KktStatistics).
  void setResidualCheck(bool on);
  /// Tests: evaluate the Jacobian of a capped solve's final convergence test too (default: its
  /// previous values answer it, OcpNlp::setIterationCap).
  void setFinalJacobianReuse(bool on) { reuse_final_jacobian_ = on; }

 private:
  void coldGuess(const Eigen::VectorXd& x0, const Reference& reference);

  const OcpProblem& problem_;
  Ipopt::SmartPtr<OcpNlp> nlp_;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  // Riccati path: Ipopt runs on the NLP through our own adapter, with an algorithm whose
  // augmented-system solver is a StageKktSolver (kkt_solver.hpp).
  Ipopt::SmartPtr<Ipopt::TNLPAdapter> adapter_;
  Ipopt::SmartPtr<Ipopt::AlgorithmBuilder> builder_;
  bool first_ = true;
  bool has_solution_ = false;
  bool reuse_final_jacobian_ = true;
  Eigen::VectorXd solution_;
  Eigen::VectorXd guess_x_, guess_zl_, guess_zu_, guess_lambda_;
  BaseRowPrices prices_;
};

}  // namespace splitmpc::ocp
