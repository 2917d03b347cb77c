#pragma once
// Ipopt's augmented system of the subsystem OCP solved by the stage-wise Riccati recursion
// (kkt/riccati.hpp) instead of a general sparse solver.
//
// Ipopt hands over, in its internal spaces (fixed variables removed, rows split into equalities c
// and inequalities d with slacks s),
//   [W + D_x + dx I   0           J_c'  J_d' ] [sx]   [rx]
//   [0                D_s + ds I  0     -I   ] [ss] = [rs]
//   [J_c              0           -dc I  0   ] [sc]   [rc]
//   [J_d              -I          0     -dd I] [sd]   [rd]
// This solver maps it onto the layout's nodes (layout.hpp) through the TNLP adapter's
// permutations:
//   - node k's unknowns z_k = [x_k, u_k, slacks of the inequality rows among interval k's dynamics
//     and integration rows (an arm's free base rows)]; a fixed variable is an identity row (step 0);
//   - the dynamics and integration rows of interval k are the transition rows E x_{k+1} + A x_k +
//     B u_k (their Jacobian in x_{k+1} is the mass matrix and the identity: invertible);
//   - equality rows of node k + 1's contact block are state rows C x_{k+1};
//   - inequality rows of the friction and contact blocks are eliminated with their slacks into the
//     Hessian of their node (D_s J'J);
//   - W's entries must lie within one node (the Gauss-Newton Hessian).
// The inertia is that of the Riccati recursion: with every stage's reduced Hessian positive definite
// it is the one Ipopt expects. A system where a stage's is not (MUMPS then gives the verdict and
// Ipopt its inertia correction, as on the MUMPS path), a system outside this shape (restoration
// phase: D_c, D_d; regularized rows: dc, dd > 0; a Hessian coupling nodes; dependent rows) and a
// solve that stays above Ipopt's residual ratio of kkt::kResidualRatioMax go to the wrapped general solver (Ipopt's
// MUMPS), and are counted (docs/kkt.md).

#include <vector>

#include <Eigen/Core>
#include <coin-or/IpAlgBuilder.hpp>
#include <coin-or/IpAugSystemSolver.hpp>
#include <coin-or/IpTNLPAdapter.hpp>

#include "kkt/riccati.hpp"
#include "ocp/problem.hpp"

namespace splitmpc::ocp {

/// What the structured solver did since its creation (or the last reset()).
struct KktStatistics {
  long factorizations = 0;   // Riccati factorizations
  long solves = 0;           // right-hand sides solved by the Riccati recursion
  long wrong_inertia = 0;    // factorizations with a reduced Hessian not positive definite (to MUMPS)
  long fallback_calls = 0;   // MultiSolve calls handed to the general solver
  long inaccurate = 0;       // of which because a Riccati solve stayed above the residual bound
  long refinements = 0;      // refinement steps of the Riccati solves
  double factor_seconds = 0.0;  // assembling and factoring
  double solve_seconds = 0.0;   // right-hand sides, in and out of Ipopt's vectors
  /// With StageKktSolver::setResidualCheck(true) only: the largest residual ratio of a Riccati solve
  /// in Ipopt's augmented system, ||K s - r||_inf / (min(||s||_inf, 1e6 ||r||_inf) + ||r||_inf) (the
  /// ratio of Ipopt's iterative refinement).
  double max_relative_residual = 0.0;
  double max_fallback_residual = 0.0;  // the same for the general solver's solves
  void reset() { *this = KktStatistics{}; }
};

class StageKktSolver : public Ipopt::AugSystemSolver {
 public:
  /// `problem` and `adapter` (the TNLPAdapter of the problem's OcpNlp) must outlive the solver.
  StageKktSolver(const OcpProblem& problem, const Ipopt::TNLPAdapter& adapter,
                 Ipopt::SmartPtr<Ipopt::AugSystemSolver> fallback);

  bool InitializeImpl(const Ipopt::OptionsList& options, const std::string& prefix) override;
  Ipopt::ESymSolverStatus MultiSolve(const Ipopt::SymMatrix* W, double W_factor, const Ipopt::Vector* D_x,
                                     double delta_x, const Ipopt::Vector* D_s, double delta_s,
                                     const Ipopt::Matrix* J_c, const Ipopt::Vector* D_c, double delta_c,
                                     const Ipopt::Matrix* J_d, const Ipopt::Vector* D_d, double delta_d,
                                     std::vector<Ipopt::SmartPtr<const Ipopt::Vector>>& rhs_x,
                                     std::vector<Ipopt::SmartPtr<const Ipopt::Vector>>& rhs_s,
                                     std::vector<Ipopt::SmartPtr<const Ipopt::Vector>>& rhs_c,
                                     std::vector<Ipopt::SmartPtr<const Ipopt::Vector>>& rhs_d,
                                     std::vector<Ipopt::SmartPtr<Ipopt::Vector>>& sol_x,
                                     std::vector<Ipopt::SmartPtr<Ipopt::Vector>>& sol_s,
                                     std::vector<Ipopt::SmartPtr<Ipopt::Vector>>& sol_c,
                                     std::vector<Ipopt::SmartPtr<Ipopt::Vector>>& sol_d, bool check_NegEVals,
                                     Ipopt::Index numberOfNegEVals) override;
  Ipopt::Index NumberOfNegEVals() const override;
  bool ProvidesInertia() const override { return true; }
  bool IncreaseQuality() override;

  const KktStatistics& statistics() const { return stats_; }
  KktStatistics& statistics() { return stats_; }
  /// Tests: after every Riccati solve, the residual in Ipopt's system (allocates).
  void setResidualCheck(bool on) { check_residuals_ = on; }
  /// Tests: every system to the general solver (its residuals measured alike).
  void setForceFallback(bool on) { force_fallback_ = on; }

 private:
  // Where a row of Ipopt's c or d vector goes.
  enum class RowKind : unsigned char {
    Transition,  // dynamics or integration row t of interval k (an equality, or an inequality with a slack control)
    State,       // equality of node k's contact block: row `slot` of C_k
    Eliminated,  // inequality of a friction or contact block, eliminated into node k's Hessian
  };
  struct RowMap {
    RowKind kind = RowKind::Transition;
    int node = 0;   // interval k (Transition) or node (State, Eliminated)
    int index = 0;  // transition row t, C row, or eliminated row of the node
    int slack = -1; // Transition inequality: its control index in z's u part
  };
  struct VarMap {
    int node = 0;
    int pos = 0;  // in z_node = [x, u]
  };
  /// Rebuilds the maps for new spaces; false if the structure is not one of this solver's.
  bool mapStructure(const Ipopt::Matrix& J_c, const Ipopt::Matrix& J_d);
  bool mapHessian(const Ipopt::SymMatrix* W);
  /// Fills the Riccati QP's matrices from Ipopt's.
  void assemble(const Ipopt::SymMatrix* W, double W_factor, const Ipopt::Vector* D_x, double delta_x,
                const Ipopt::Vector* D_s, double delta_s, const Ipopt::Matrix& J_c, const Ipopt::Matrix& J_d);
  void fillJacobian(const Ipopt::Matrix& J, const std::vector<RowMap>& rmap, const std::vector<double*>& dest,
                    const std::vector<int>& elim, const std::vector<int>& row);
  /// False if the solve's residual stays above the bound (the outputs are then not written).
  bool solveOne(const Ipopt::Vector& rx, const Ipopt::Vector& rs, const Ipopt::Vector& rc, const Ipopt::Vector& rd,
                Ipopt::Vector& sx, Ipopt::Vector& ss, Ipopt::Vector& sc, Ipopt::Vector& sd);
  double residualRatio(const Ipopt::SymMatrix* W, double W_factor, const Ipopt::Vector* D_x, double delta_x,
                       const Ipopt::Vector* D_s, double delta_s, const Ipopt::Matrix& J_c, const Ipopt::Matrix& J_d,
                       const Ipopt::Vector& rx, const Ipopt::Vector& rs, const Ipopt::Vector& rc,
                       const Ipopt::Vector& rd, const Ipopt::Vector& sx, const Ipopt::Vector& ss,
                       const Ipopt::Vector& sc, const Ipopt::Vector& sd) const;
  double& hessianEntry(int node, int a, int b);  // z_node's (a, b) entry of the QP's H
  bool systemChanged(const Ipopt::SymMatrix* W, double W_factor, const Ipopt::Vector* D_x, double delta_x,
                     const Ipopt::Vector* D_s, double delta_s, const Ipopt::Matrix* J_c, const Ipopt::Matrix* J_d);

  const OcpProblem& problem_;
  const Layout& L_;
  const Ipopt::TNLPAdapter& adapter_;
  Ipopt::SmartPtr<Ipopt::AugSystemSolver> fallback_;
  KktStatistics stats_;

  int nu_layout_ = 0;   // u's size in the layout; slack controls follow
  int slacks_ = 0;      // slack controls per node (inequalities among the transition rows)
  std::vector<int> slack_of_row_;  // per transition row t: its slack control (or -1)
  kkt::StageQp qp_;
  kkt::Riccati riccati_;
  kkt::StageSolution sol_;

  // Structure (rebuilt for new spaces; capacities reserved once).
  Ipopt::SmartPtr<const Ipopt::MatrixSpace> jc_space_, jd_space_;
  Ipopt::SmartPtr<const Ipopt::SymMatrixSpace> w_space_;
  bool structure_ok_ = false, hessian_ok_ = false, w_mapped_ = false;
  std::vector<VarMap> var_;        // per Ipopt x index
  std::vector<VarMap> fixed_;      // full-space positions of fixed variables
  std::vector<RowMap> crow_, drow_;
  std::vector<double*> jc_dest_, jd_dest_;   // per triplet: destination in the QP (nullptr: eliminated row)
  std::vector<int> jc_elim_, jd_elim_;       // per triplet of an eliminated row: column in the node's row matrix
  std::vector<int> jc_row_, jd_row_;         // per triplet: its row in Ipopt's c or d
  std::vector<double*> w_dest_;              // per triplet of W: destination (lower triangle of H)
  std::vector<char> free_scratch_;           // per TNLP variable: not fixed
  std::vector<Ipopt::Index> irow_, jcol_;
  std::vector<double> values_;
  std::vector<int> elim_count_;              // per node: eliminated rows
  std::vector<Eigen::MatrixXd> elim_J_;      // per node: rows x nz, the eliminated rows' Jacobian
  std::vector<Eigen::VectorXd> elim_w_;      // per node: D_s + ds of each eliminated row
  Eigen::MatrixXd elim_scaled_;              // scratch: weighted rows
  std::vector<int> nz_;                      // per node: size of z

  // Values (the factorized system).
  Ipopt::TaggedObject::Tag w_tag_ = 0, dx_tag_ = 0, ds_tag_ = 0, jc_tag_ = 0, jd_tag_ = 0;
  double w_factor_ = -1.0, delta_x_ = -1.0, delta_s_ = -1.0;
  bool have_system_ = false;
  bool system_to_fallback_ = false;  // the current system is the general solver's
  bool from_fallback_ = false;       // the last MultiSolve was answered by the general solver
  bool check_residuals_ = false;
  bool force_fallback_ = false;
  kkt::FactorStatus status_ = kkt::FactorStatus::Singular;
  Ipopt::Index neg_evals_ = 0;
  // Scratch of the right-hand sides (Ipopt's vectors as arrays).
  std::vector<double> rx_, rs_, rc_, rd_, sx_, ss_, sc_, sd_, ds_;
};

/// Builds Ipopt's algorithm with a StageKktSolver over the default augmented-system solver.
class StageKktBuilder : public Ipopt::AlgorithmBuilder {
 public:
  StageKktBuilder(const OcpProblem& problem, const Ipopt::TNLPAdapter& adapter) : problem_(problem), adapter_(adapter) {}
  Ipopt::SmartPtr<Ipopt::AugSystemSolver> AugSystemSolverFactory(const Ipopt::Journalist& jnlst,
                                                                 const Ipopt::OptionsList& options,
                                                                 const std::string& prefix) override;
  /// The solver the last build created (nullptr before).
  StageKktSolver* solver() const { return solver_; }
  /// StageKktSolver::setResidualCheck for the current solver and those built later.
  void setResidualCheck(bool on) {
    check_residuals_ = on;
    if (solver_) solver_->setResidualCheck(on);
  }

 private:
  const OcpProblem& problem_;
  const Ipopt::TNLPAdapter& adapter_;
  StageKktSolver* solver_ = nullptr;
  bool check_residuals_ = false;
};

}  // namespace splitmpc::ocp
