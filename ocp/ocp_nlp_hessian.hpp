#pragma once
// The exact Hessian of the Lagrangian of OcpNlp (`hessian: exact`), internal to the OCP library:
//   L(x) = obj_factor f(x) + sum_i lambda_i g_i(x)
// with respect to the raw NLP variables (raw quaternion and its normalization included, exactly as
// eval_g and eval_f evaluate them), lower triangle.
//
// How: the cost's linear residuals have an exact Gauss-Newton Hessian (the default path's Hq_ and
// hdiag_); everything nonlinear is differentiated once more by forward-mode automatic
// differentiation of its analytical gradient, seeded on the local variables only:
//  - interval k, dynamics rows: the gradient of lambda^T g_dyn with respect to
//    z = [q_k, v_k, v_{k+1}, lambda_k] built from the analytical RNEA derivatives, J^T lambda
//    derivative and frame Jacobians (the same formulas as the constraint Jacobian), on
//    S = AutoDiffScalar seeded on z; its Jacobian is the Hessian block (symmetrized);
//  - interval k, integration rows (quat_k, v_{k+1} base): nested second-order forward mode on
//    the row values (10 variables);
//  - node k: contact rows (velocity + Baumgarte, height) and the curvature of the point residuals
//    (swing feet, end-effectors), sum_i (obj_factor w_i r_i) d2 r_i, by AD of their gradients
//    seeded on x_k = [q_k, v_k]. The orientation residual is linear in the raw quaternion (no
//    curvature).
// Structure (computed once): per node the lower triangle of the x_k block, the diagonal of u_k,
// and the blocks (v_{k+1}, q_k) and (lambda_k, q_k), keeping only entries of coupled variables:
// base variables couple with everything, two joints iff they lie on one root-to-leaf path, a
// contact force with the joints that move its foot. Linear rows contribute nothing.
//
// Allocation: the AD scalars (dynamic derivative vectors) allocate on every operation. This is
// accepted for this option only; the default Gauss-Newton path stays allocation-free.

#include <vector>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "model/model.hpp"
#include "ocp/ocp_nlp.hpp"

namespace splitmpc::ocp {

class OcpNlp::ExactHessian {
 public:
  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;

  explicit ExactHessian(OcpNlp& nlp);

  int nonZeros() const { return nnz_; }
  /// Row and column (C style) of every structural non-zero, in the order of values().
  void structure(int* iRow, int* jCol);
  /// Values of the Lagrangian Hessian at x (needs nlp.computeCost(x, true) at this x for the
  /// Gauss-Newton part). lambda: m constraint multipliers. Returns false if a value is not finite.
  bool values(const double* x, double obj_factor, const double* lambda, double* values);

 private:
  /// Structural class of a variable: base (couples with all), joint (full velocity index), force
  /// of contact (YAML index).
  struct Class {
    enum Kind { Base, Joint, Force } kind = Base;
    int index = 0;
  };
  Class xClass(int i) const;  // local index in x_k = [q_k, v_k]
  bool coupled(const Class& a, const Class& b) const;

  /// Visits every structural non-zero in one fixed order: emit(row, col, value); value is
  /// meaningful only when `compute` (from Hx_, Hz_ and the Gauss-Newton blocks).
  template <typename Emit>
  void forEachEntry(bool compute, double obj_factor, Emit&& emit);

  void intervalDynamics(const double* x, const double* lambda, int k);    // into Hz_[k]
  void intervalIntegration(const double* x, const double* lambda, int k);  // adds to Hz_[k]
  void node(const double* x, double obj_factor, const double* lambda, int k);  // into Hx_[k]

  OcpNlp& nlp_;
  const OcpProblem& p_;
  const Layout& L_;
  // One workspace per seed count: AutoDiffScalar resizes the empty derivative vectors of the
  // model constants in a workspace to the seed count of their first use, so a workspace must
  // always see the same count (nz for the intervals, nx for the nodes).
  model::DataTpl<AD> ad_interval_, ad_node_;
  int nnz_ = 0;
  int nz_ = 0;                      // local variables of an interval: nx + nv + 3 nc
  std::vector<Eigen::MatrixXd> Hz_;  // per interval k: nz x nz over [q_k, v_k, v_{k+1}, lambda_k]
  std::vector<Eigen::MatrixXd> Hx_;  // per node k: nx x nx over [q_k, v_k]
};

}  // namespace splitmpc::ocp
