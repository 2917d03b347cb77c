#include "ocp/solver.hpp"

#include <chrono>
#include <stdexcept>

#include <coin-or/IpSolveStatistics.hpp>

namespace splitmpc::ocp {

SubsystemSolver::SubsystemSolver(const OcpProblem& problem) : problem_(problem) {
  nlp_ = new OcpNlp(problem_);
  app_ = IpoptApplicationFactory();
  const OcpSettings& s = problem_.settings;
  Ipopt::OptionsList& o = *app_->Options();
  o.SetStringValue("sb", "yes");
  o.SetIntegerValue("print_level", s.print_level);
  o.SetStringValue("linear_solver", "mumps");
  o.SetIntegerValue("mumps_permuting_scaling", s.mumps_permuting_scaling);
  // Fixed variables (e.g. a swing foot's forces) leave the problem without bound multipliers, as
  // in Ipopt 3.11: 3.14's make_parameter returns multipliers for them, and once such a variable
  // is free again (touch-down, after the shift) they warm-start it far from complementarity.
  o.SetStringValue("fixed_variable_treatment", "make_parameter_nodual");
  // Iterative refinement only when a solve's residual ratio is above residual_ratio_max (the
  // Riccati recursion refines its own solves; Ipopt's default of one step doubles the solves).
  o.SetIntegerValue("min_refinement_steps", 0);
  // A solve is accurate at a residual ratio of 1e-9 (Ipopt's default 1e-10 refines about half
  // of the Riccati path's solves once more for no change in the steps that matters).
  o.SetNumericValue("residual_ratio_max", kkt::kResidualRatioMax);
  // Ipopt's gradient-based scaling, computed by the NLP (OcpNlp::get_scaling_parameters) without
  // the Jacobian evaluation Ipopt's own makes at the start of every solve.
  o.SetStringValue("nlp_scaling_method", "user-scaling");
  o.SetStringValue("hessian_approximation", s.hessian == HessianMode::LimitedMemory ? "limited-memory" : "exact");
  o.SetNumericValue("tol", s.tol);
  o.SetNumericValue("constr_viol_tol", s.constr_viol_tol);
  o.SetNumericValue("acceptable_tol", s.acceptable_tol);
  o.SetNumericValue("acceptable_constr_viol_tol", s.accept_infeasibility * 1e-2);
  if (app_->Initialize() != Ipopt::Solve_Succeeded) throw std::runtime_error("SubsystemSolver: Ipopt failed to initialize");
  if (s.linear_solver == LinearSolver::Riccati) {
    adapter_ = new Ipopt::TNLPAdapter(Ipopt::GetRawPtr(nlp_), Ipopt::ConstPtr(app_->Jnlst()));
    builder_ = new StageKktBuilder(problem_, *adapter_);
  }
  const int n = problem_.layout.numVariables(), m = problem_.layout.numConstraints();
  solution_ = Eigen::VectorXd::Zero(n);
  guess_x_ = Eigen::VectorXd::Zero(n);
  guess_zl_ = Eigen::VectorXd::Zero(n);
  guess_zu_ = Eigen::VectorXd::Zero(n);
  guess_lambda_ = Eigen::VectorXd::Zero(m);
  prices_ = makeBaseRowPrices(problem_);
}

Eigen::VectorXd SubsystemSolver::subsystemState(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  const model::Model& md = problem_.model;
  if (q.size() != md.nq || v.size() != md.nv)
    throw std::invalid_argument("SubsystemSolver: state has sizes " + std::to_string(q.size()) + ", " +
                                std::to_string(v.size()) + " (expected nq = " + std::to_string(md.nq) +
                                ", nv = " + std::to_string(md.nv) + ")");
  const Layout& L = problem_.layout;
  Eigen::VectorXd x0(L.nx());
  x0.head<7>() = q.head<7>();
  x0.segment<6>(L.nq()) = v.head<6>();
  for (int a = 0; a < L.nj; ++a) {
    const int j = problem_.subsystem.joints[static_cast<std::size_t>(a)];
    x0[7 + a] = q[7 + j];
    x0[L.nq() + 6 + a] = v[6 + j];
  }
  return x0;
}

void SubsystemSolver::coldGuess(const Eigen::VectorXd& x0, const Reference& reference) {
  const Layout& L = problem_.layout;
  guess_x_.setZero();
  for (int k = 0; k <= L.N; ++k) {
    guess_x_.segment(L.x(k), L.nx()) = x0;
    if (k == L.N) break;
    const int ns = reference.stanceCount(k);
    for (int c = 0; c < L.nc; ++c) {
      const int cf = problem_.subsystem.contacts[static_cast<std::size_t>(c)];
      if (reference.stance(cf, k) && ns > 0) guess_x_[L.lambda(k, c) + 2] = problem_.total_mass * problem_.gravity / ns;
    }
  }
  guess_zl_.setZero();
  guess_zu_.setZero();
  guess_lambda_.setZero();
}

SolveResult SubsystemSolver::solve(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const Reference& reference,
                                   const OcpParameters& parameters, StartMode mode, int max_iter) {
  const OcpSettings& s = problem_.settings;
  const Eigen::VectorXd x0 = subsystemState(q0, v0);
  nlp_->setInitialState(x0);
  nlp_->setReference(reference);
  nlp_->setParameters(parameters);
  SolveResult r;
  r.warm = mode == StartMode::Warm && has_solution_;
  if (!r.warm) coldGuess(x0, reference);
  nlp_->setStartingPoint(guess_x_, guess_zl_, guess_zu_, guess_lambda_, r.warm);

  Ipopt::OptionsList& o = *app_->Options();
  const int cap = max_iter >= 0 ? max_iter : (r.warm ? s.max_iter : s.cold_max_iter);
  o.SetIntegerValue("max_iter", cap);
  nlp_->setIterationCap(reuse_final_jacobian_ ? cap : 0);
  if (r.warm) {
    o.SetStringValue("warm_start_init_point", "yes");
    o.SetNumericValue("mu_init", s.warm_mu_init);
    o.SetNumericValue("bound_push", s.warm_bound_push);
    o.SetNumericValue("bound_frac", s.warm_bound_push);
    o.SetNumericValue("warm_start_bound_push", s.warm_bound_push);
    o.SetNumericValue("warm_start_bound_frac", s.warm_bound_push);
    o.SetNumericValue("warm_start_slack_bound_push", s.warm_bound_push);
    o.SetNumericValue("warm_start_slack_bound_frac", s.warm_bound_push);
    o.SetNumericValue("warm_start_mult_bound_push", s.warm_mult_bound_push);
  } else {
    o.SetStringValue("warm_start_init_point", "no");
    o.SetNumericValue("mu_init", 0.1);
    o.SetNumericValue("bound_push", 0.01);
    o.SetNumericValue("bound_frac", 0.01);
  }

  nlp_->resetEvalTime();
  const auto t0 = std::chrono::steady_clock::now();
  if (Ipopt::IsValid(adapter_)) {
    const Ipopt::SmartPtr<Ipopt::NLP> nlp = Ipopt::GetRawPtr(adapter_);
    r.status = first_ ? app_->OptimizeNLP(nlp, builder_) : app_->ReOptimizeNLP(nlp);
  } else {
    r.status = first_ ? app_->OptimizeTNLP(nlp_) : app_->ReOptimizeTNLP(nlp_);
  }
  r.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.eval_seconds = nlp_->evalSeconds();
  first_ = false;
  if (Ipopt::IsValid(app_->Statistics())) r.iterations = app_->Statistics()->IterationCount();

  const OcpNlp::Result& res = nlp_->result();
  r.primal_infeasibility = res.max_violation;
  r.objective = res.objective;
  const bool converged = r.status == Ipopt::Solve_Succeeded || r.status == Ipopt::Solved_To_Acceptable_Level;
  const bool capped = r.status == Ipopt::Maximum_Iterations_Exceeded && res.max_violation <= s.accept_infeasibility;
  r.accepted = res.finite && (converged || capped) && res.status != Ipopt::UNASSIGNED;
  if (r.accepted) {
    solution_ = res.x;
    guess_x_ = res.x;
    guess_zl_ = res.z_l;
    guess_zu_ = res.z_u;
    guess_lambda_ = res.lambda;
    has_solution_ = true;
    if (s.base_row_prices) nlp_->baseRowPrices(res.x, res.lambda, prices_);
  }
  return r;
}

void SubsystemSolver::shift() {
  const Layout& L = problem_.layout;
  const int stride = L.nodeStride();
  // Node k <- node k + 1 for the N - 1 full nodes; x_{N-1} <- x_N, u_{N-1} kept; x_N kept.
  auto shiftVars = [&](Eigen::VectorXd& v) {
    const int full = (L.N - 1) * stride;
    for (int i = 0; i < full; ++i) v[i] = v[i + stride];
    for (int i = 0; i < L.nx(); ++i) v[full + i] = v[L.x(L.N) + i];
  };
  shiftVars(guess_x_);
  shiftVars(guess_zl_);
  shiftVars(guess_zu_);
  const int rows = L.rowStride();
  for (int i = 0; i < (L.N - 1) * rows; ++i) guess_lambda_[i] = guess_lambda_[i + rows];
}

const KktStatistics* SubsystemSolver::kktStatistics() const {
  if (!Ipopt::IsValid(builder_)) return nullptr;
  const StageKktSolver* k = static_cast<const StageKktBuilder&>(*builder_).solver();
  return k ? &k->statistics() : nullptr;
}

StageKktSolver* SubsystemSolver::kktSolver() {
  return Ipopt::IsValid(builder_) ? static_cast<StageKktBuilder&>(*builder_).solver() : nullptr;
}

void SubsystemSolver::setResidualCheck(bool on) {
  if (Ipopt::IsValid(builder_)) static_cast<StageKktBuilder&>(*builder_).setResidualCheck(on);
}

void SubsystemSolver::planState(int k, Eigen::VectorXd& q, Eigen::VectorXd& v) const {
  q.resize(problem_.model.nq);
  v.resize(problem_.model.nv);
  nlp_->nodeState(solution_.data(), k, q, v);
}

}  // namespace splitmpc::ocp
