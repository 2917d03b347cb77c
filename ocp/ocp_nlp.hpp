#pragma once
// The subsystem OCP as an Ipopt TNLP (eq. 6 of the paper, inverse-dynamics form): variables and
// rows as in layout.hpp, exact sparse constraint Jacobian (analytical RNEA derivatives, raw
// quaternion chain rule), Gauss-Newton Hessian of the least-squares cost by default or, with
// `hessian: exact`, the exact Hessian of the Lagrangian (ocp_nlp_hessian.cpp). The sparsity is
// computed once; the contact schedule acts only through bounds, so the structure never changes.
//
// Raw quaternion: the NLP holds quat (4), the model is evaluated at n = quat / |quat| and its
// derivatives are along the tangent (right perturbation dtheta, base frame). For f(n):
//   df/dquat = df/dtheta * G,  G = (2 / |quat|) [0 I3] QL(n)^T   (3 x 4),
// and for the base position (world) df/dp = df/dp_base R(n)^T.

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <coin-or/IpTNLP.hpp>

#include "model/model.hpp"
#include "ocp/problem.hpp"
#include "ocp/reference.hpp"

namespace splitmpc::ocp {

class OcpNlp : public Ipopt::TNLP {
 public:
  /// Sizes every buffer from `problem` (which must outlive this object).
  explicit OcpNlp(const OcpProblem& problem);
  ~OcpNlp() override;
  OcpNlp(const OcpNlp&) = delete;
  OcpNlp& operator=(const OcpNlp&) = delete;

  // --- per-solve inputs (copied; sizes must match the problem) ---
  /// x_0 of the subsystem (layout nx: q_base raw (normalized here), q_own, v_base, v_own).
  void setInitialState(const Eigen::Ref<const Eigen::VectorXd>& x0);
  void setReference(const Reference& reference);
  void setParameters(const OcpParameters& parameters);
  const OcpParameters& parameters() const { return par_; }
  /// Starting point (n) and, when `with_duals`, bound multipliers z_L, z_U (n) and constraint
  /// multipliers (m) for Ipopt's warm start.
  void setStartingPoint(const Eigen::VectorXd& x, const Eigen::VectorXd& z_l, const Eigen::VectorXd& z_u,
                        const Eigen::VectorXd& lambda, bool with_duals);

  // --- results of the last finalize_solution ---
  struct Result {
    Eigen::VectorXd x, z_l, z_u, lambda, g;  // n, n, n, m, m
    double objective = 0.0;
    double max_violation = 0.0;  // max over rows and variables of the bound violation (row units)
    bool finite = false;
    Ipopt::SolverReturn status = Ipopt::UNASSIGNED;
  };
  const Result& result() const { return result_; }

  /// The iteration cap (Ipopt's max_iter, >= 1) of the next solve; resets the counts below. A
  /// solve stopped by the cap returns its last iterate whatever the final convergence test finds,
  /// so the Jacobian that test asks for at that iterate (and nothing else reads: finalize_solution
  /// takes g and the multipliers) is answered with the values of the previous iterate instead of
  /// an evaluation. Ipopt's reported final dual infeasibility is then the previous Jacobian's; the
  /// returned primal-dual point is the same. 0: every Jacobian is evaluated.
  void setIterationCap(int cap);
  /// Jacobian evaluations computed and answered with the previous values since setIterationCap.
  int jacobianEvaluations() const { return jac_evaluations_; }
  int jacobianReuses() const { return jac_reuses_; }

  /// Seconds spent inside the eval_* callbacks since the last resetEvalTime().
  double evalSeconds() const { return eval_seconds_; }
  void resetEvalTime() { eval_seconds_ = 0.0; }

  // --- direct evaluation (tests) ---
  /// Constraint values g(x) (m), without Ipopt.
  void evaluateConstraints(const Eigen::VectorXd& x, Eigen::VectorXd& g);
  /// Objective value at x.
  double evaluateObjective(const Eigen::VectorXd& x);
  /// Constraint Jacobian at x as a dense m x n matrix (tests only: allocates).
  Eigen::MatrixXd denseJacobian(const Eigen::VectorXd& x);
  /// Bounds of variables (n) and rows (m) for the current x0 and reference.
  void bounds(Eigen::VectorXd& x_l, Eigen::VectorXd& x_u, Eigen::VectorXd& g_l, Eigen::VectorXd& g_u) const;
  int jacobianNonZeros() const { return nnz_jac_; }
  /// Structural non-zeros of eval_h for the configured Hessian mode (lower triangle).
  int hessianNonZeros() const { return nnz_h_; }

  /// The prices of the base rows for the plan x with constraint multipliers lambda (m), for the parameters
  /// last set (see BaseRowPrices). Allocates nothing once `out` has makeBaseRowPrices' sizes.
  void baseRowPrices(const Eigen::VectorXd& x, const Eigen::Ref<const Eigen::VectorXd>& lambda, BaseRowPrices& out);

  /// Full robot configuration (nq, normalized quaternion) and velocity (nv) at node k of the NLP
  /// vector x, joints not owned taken from the parameters.
  void nodeState(const double* x, int k, Eigen::VectorXd& q, Eigen::VectorXd& v) const;

  // --- Ipopt::TNLP ---
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Index nele_jac,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele_hess, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override;
  /// Records the iteration and the restoration phase for setIterationCap.
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj_value,
                             Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number mu, Ipopt::Number d_norm,
                             Ipopt::Number regularization_size, Ipopt::Number alpha_du, Ipopt::Number alpha_pr,
                             Ipopt::Index ls_trials, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  /// Ipopt's gradient-based scaling (nlp_scaling_method user-scaling, SubsystemSolver): the
  /// objective factor min(1, kScalingMaxGradient / max |grad f|) over the free variables at the
  /// starting point, as Ipopt computes it, at every solve; the rows' factors min(1,
  /// kScalingMaxGradient / max_j |J_ij|) from the Jacobian at the last cold solve's starting point
  /// (none when no row exceeds the bound). This spares a warm solve the Jacobian evaluation that
  /// Ipopt's own gradient-based scaling makes at every start.
  bool get_scaling_parameters(Ipopt::Number& obj_scaling, bool& use_x_scaling, Ipopt::Index n,
                              Ipopt::Number* x_scaling, bool& use_g_scaling, Ipopt::Index m,
                              Ipopt::Number* g_scaling) override;
  /// The bound on a scaled gradient entry (Ipopt's nlp_scaling_max_gradient default).
  static constexpr double kScalingMaxGradient = 100.0;
  /// The smallest scaling factor (Ipopt's nlp_scaling_min_value default).
  static constexpr double kScalingMinFactor = 1e-8;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number* z_L,
                         const Ipopt::Number* z_U, Ipopt::Index m, const Ipopt::Number* g,
                         const Ipopt::Number* lambda, Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  void tangentMap(const double* x, int k, Eigen::Matrix3d& R, Eigen::Matrix<double, 3, 4>& G) const;
  void assemble(const double* x, int k);             // qfull_, vfull_ at node k
  void assembleAcceleration(const double* x, int k);  // afull_ for interval k
  double contactForce(const double* x, int k, int c, int d) const;  // lambda of contact c (YAML) at k
  bool isTouchdown(int k, int c) const;  // stance at k after swing at k-1 (c YAML index)

  void computeConstraints(const double* x, double* g);
  double computeCost(const double* x, bool derivatives);
  void computeNodeDynamicsDerivatives(const double* x, int k);
  void computeNodeIntegrationDerivatives(const double* x, int k);
  void prepareNodeContacts(const double* x, int k);  // kinematics at node k for the contact rows
  void computeNodeContactDerivatives(int c_local);
  /// Visits every Jacobian entry in one fixed order: emit(row, col, value). With compute = false
  /// only the (row, col) pairs are meaningful (structure pass).
  template <typename Emit>
  void forEachJacobianEntry(const double* x, bool compute, Emit&& emit);
  /// Calls point(frame, target, weight) for each point residual of node k under `ref`: every own
  /// swing foot (weight s * swing_foot) and every tracked end-effector whose target is active
  /// (s * end_effector); s is the node's state scale (terminal_scale at node N, else 1).
  template <typename Point>
  void forEachPointResidual(const Reference& ref, int k, double s, Point&& point) const {
    const model::Model& md = p_.model;
    const CostWeights& W = p_.settings.weights;
    for (int c = 0; c < L_.nc; ++c) {
      const auto cf = static_cast<std::size_t>(p_.subsystem.contacts[static_cast<std::size_t>(c)]);
      if (!ref.stance(static_cast<Eigen::Index>(cf), k))
        point(md.contact_frames[cf], Eigen::Vector3d(ref.foot_position[cf].col(k)), Eigen::Vector3d(s * W.swing_foot));
    }
    for (int e : p_.tracked_end_effectors) {
      const auto eu = static_cast<std::size_t>(e);
      if (ref.end_effector_active[eu])
        point(md.end_effector_frames[eu], Eigen::Vector3d(ref.end_effector_position[eu].col(k)),
              Eigen::Vector3d(s * W.end_effector));
    }
  }
  /// Adds 0.5 w |r|^2 of a residual r = J_raw dq_k + ... (3 rows, nonlinear in q_k) at node k.
  void addPointResidual(int k, const Eigen::Vector3d& r, const Eigen::Vector3d& w, const Eigen::Matrix3Xd& Jt,
                        const Eigen::Matrix3d& R, const Eigen::Matrix<double, 3, 4>& G, bool derivatives, double& f);

  // The exact Lagrangian Hessian (HessianMode::Exact only; ocp_nlp_hessian.cpp).
  class ExactHessian;
  std::unique_ptr<ExactHessian> exact_;

  const OcpProblem& p_;
  const Layout& L_;
  model::Data data_;
  int n_ = 0, m_ = 0, nnz_jac_ = 0, nnz_h_ = 0;

  // Inputs.
  Eigen::VectorXd x0_;
  Reference ref_;
  OcpParameters par_;
  Eigen::VectorXd start_x_, start_zl_, start_zu_, start_lambda_;
  bool start_duals_ = false;
  Eigen::VectorXd lambda_ref_z_;  // per node (N): reference normal force per stance foot (N)

  // Scratch (sized once).
  Eigen::VectorXd qfull_, vfull_, afull_, tau_;
  Eigen::MatrixXd Dq_, Dv_, Mn_;        // nv x nv: scaled dynamics derivatives (tangent)
  Eigen::MatrixXd DqShare_;             // nv x nv: d/dq of the scaled own force's term (base_force_scale)
  Eigen::MatrixXd DqBase_;              // nv x 7: raw base columns of Dq_
  std::vector<Eigen::MatrixXd> Jc_;     // per contact (YAML): 6 x nv LWA Jacobian
  Eigen::MatrixXd J6_, dvdq_, dvdv_;    // 6 x nv
  Eigen::Matrix<double, 3, 7> Jpos_;    // integration position rows wrt [quat_k, vlin_{k+1}]
  Eigen::Matrix<double, 4, 7> Jquat_;   // integration quaternion rows wrt [quat_k, omega_{k+1}]
  Eigen::MatrixXd Cq_, Cv_;             // 4 x nv: contact rows wrt tangent q and v
  Eigen::Matrix<double, 4, 7> CqBase_;  // raw base columns of Cq_
  Eigen::Matrix3Xd Jt3_;                // 3 x nv
  Eigen::Matrix3Xd Jraw3_, WJ3_;        // 3 x nq_own
  Eigen::Matrix3d Rc_;                  // R(n) of the node of the contact rows being filled
  Eigen::Matrix<double, 3, 4> Gc_;      // G(quat) of that node
  std::vector<int> contact_local_;      // per contact (YAML): index among owned contacts or -1
  std::vector<int> contact_other_;      // per contact (YAML): index among other contacts or -1

  // Cost derivatives (filled by computeCost(derivatives = true)).
  Eigen::VectorXd grad_;                // n
  Eigen::VectorXd hdiag_;               // n: diagonal of the GN Hessian outside the q blocks
  std::vector<Eigen::MatrixXd> Hq_;     // per node: nq_own x nq_own GN block of q_k
  long x_version_ = 0, hess_version_ = -1, grad_version_ = -1;

  Eigen::VectorXd xl_, xu_, gl_, gu_;   // bounds scratch of finalize_solution and the scaling

  // Scaling (get_scaling_parameters).
  Eigen::VectorXd scale_x_, scale_grad_;  // n: the starting point as Ipopt evaluates it, its gradient
  std::vector<Ipopt::Index> jac_rows_;    // nnz: row of each Jacobian entry
  Eigen::VectorXd jac_values_, row_scale_;  // nnz; m: the rows' factors
  bool row_scaling_ = false;
  // The capped solve's last Jacobian (setIterationCap).
  int iteration_cap_ = 0, last_iteration_ = -1, jac_evaluations_ = 0, jac_reuses_ = 0;
  bool restoration_ = false, have_jacobian_ = false, jacobian_finite_ = false;
  Eigen::VectorXd last_g_x_;     // n: the point of the last eval_g (the accepted trial point)
  Eigen::VectorXd last_jacobian_;  // nnz: the values of the last evaluated Jacobian
  Result result_;
  double eval_seconds_ = 0.0;
};

}  // namespace splitmpc::ocp
