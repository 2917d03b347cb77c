#include "ocp/kkt_solver.hpp"

#include <algorithm>
#include <cmath>

#include <coin-or/IpExpansionMatrix.hpp>
#include <coin-or/IpTripletHelper.hpp>

#include "ocp/scoped_timer.hpp"

namespace splitmpc::ocp {

namespace {

using Ipopt::Index;
using Ipopt::TripletHelper;

Ipopt::TaggedObject::Tag tagOf(const Ipopt::TaggedObject* o) { return o ? o->GetTag() : 0; }

}  // namespace

StageKktSolver::StageKktSolver(const OcpProblem& problem, const Ipopt::TNLPAdapter& adapter,
                               Ipopt::SmartPtr<Ipopt::AugSystemSolver> fallback)
    : problem_(problem), L_(problem.layout), adapter_(adapter), fallback_(fallback) {
  nu_layout_ = L_.nu();
  slack_of_row_.assign(static_cast<std::size_t>(L_.nx()), -1);
  const int n = L_.numVariables(), m = L_.numConstraints();
  const auto N1 = static_cast<std::size_t>(L_.N + 1);
  var_.reserve(static_cast<std::size_t>(n));
  fixed_.reserve(static_cast<std::size_t>(n));
  crow_.reserve(static_cast<std::size_t>(m));
  drow_.reserve(static_cast<std::size_t>(m));
  elim_count_.assign(N1, 0);
  nz_.assign(N1, 0);
  for (auto* v : {&rx_, &sx_}) v->assign(static_cast<std::size_t>(n), 0.0);
  for (auto* v : {&rs_, &rc_, &rd_, &ss_, &sc_, &sd_, &ds_}) v->assign(static_cast<std::size_t>(m), 0.0);
}

bool StageKktSolver::InitializeImpl(const Ipopt::OptionsList& options, const std::string& prefix) {
  return fallback_->Initialize(Jnlst(), IpNLP(), IpData(), IpCq(), options, prefix);
}

// -------------------------------------------------------------------------------------------------
// Structure
// -------------------------------------------------------------------------------------------------

bool StageKktSolver::mapStructure(const Ipopt::Matrix& J_c, const Ipopt::Matrix& J_d) {
  Ipopt::SmartPtr<const Ipopt::ExpansionMatrix> Px, PxL, PxU, Pc, Pd;
  adapter_.GetPermutationMatrices(Px, PxL, PxU, Pc, Pd);
  const int n_full = L_.numVariables(), m_full = L_.numConstraints();
  const int nx = L_.nx(), N = L_.N, stride = L_.nodeStride(), rows = L_.rowStride();
  const Index n = J_c.NCols(), mc = J_c.NRows(), md = J_d.NRows();
  if (J_d.NCols() != n || n > n_full || mc + md != m_full || !IsValid(Pc) || !IsValid(Pd)) return false;

  // Variables: Ipopt index -> (node, position in z); the rest are fixed.
  auto place = [&](int f) {
    const int k = std::min(f / stride, N);
    return VarMap{k, f - L_.x(k)};
  };
  var_.resize(static_cast<std::size_t>(n));
  std::vector<char>& is_free = free_scratch_;
  is_free.assign(static_cast<std::size_t>(n_full), 0);
  const Index* full = IsValid(Px) ? Px->ExpandedPosIndices() : nullptr;
  for (Index i = 0; i < n; ++i) {
    const int f = full ? full[i] : i;
    var_[static_cast<std::size_t>(i)] = place(f);
    is_free[static_cast<std::size_t>(f)] = 1;
  }
  fixed_.clear();
  for (int f = 0; f < n_full; ++f)
    if (!is_free[static_cast<std::size_t>(f)]) fixed_.push_back(place(f));

  // Slack controls: one per transition row that is an inequality somewhere (the same rows at
  // every interval for this OCP: an arm's free base rows).
  const Index* cg = Pc->ExpandedPosIndices();
  const Index* dg = Pd->ExpandedPosIndices();
  std::fill(slack_of_row_.begin(), slack_of_row_.end(), -1);
  int slacks = 0;
  for (Index i = 0; i < md; ++i) {
    const int t = dg[i] % rows;
    if (t < nx && slack_of_row_[static_cast<std::size_t>(t)] < 0) slack_of_row_[static_cast<std::size_t>(t)] = slacks++;
  }
  if (slacks != slacks_ || qp_.N == 0) {  // sizes change: only at the first structure of a problem
    slacks_ = slacks;
    const int nu = nu_layout_ + slacks_;
    qp_ = kkt::StageQp(N, nx, nu, L_.contactRows());
    riccati_ = kkt::Riccati(qp_);
    sol_ = kkt::StageSolution(qp_);
    const int elim_max = L_.frictionRows() + L_.contactRows();
    elim_J_.assign(static_cast<std::size_t>(N + 1), Eigen::MatrixXd::Zero(std::max(elim_max, 1), nx + nu));
    elim_w_.assign(static_cast<std::size_t>(N + 1), Eigen::VectorXd::Zero(std::max(elim_max, 1)));
    elim_scaled_ = Eigen::MatrixXd::Zero(std::max(elim_max, 1), nx + nu);
    for (int k = 0; k <= N; ++k) nz_[static_cast<std::size_t>(k)] = nx + (k < N ? nu : 0);
  }
  for (const auto& f : fixed_)
    if (f.pos >= nz_[static_cast<std::size_t>(f.node)]) return false;

  // Rows.
  std::fill(qp_.nc.begin(), qp_.nc.end(), 0);
  std::fill(elim_count_.begin(), elim_count_.end(), 0);
  const int friction_end = nx + L_.frictionRows();
  auto classify = [&](int g, bool equality, RowMap& r) {
    const int k = g / rows, o = g % rows;
    if (o < nx) {
      r = RowMap{RowKind::Transition, k, o, equality ? -1 : nu_layout_ + slack_of_row_[static_cast<std::size_t>(o)]};
      return true;
    }
    const int node = o < friction_end ? k : k + 1;
    if (equality) {
      if (o < friction_end) return false;  // an equality among the friction rows: not this OCP's shape
      int& nc = qp_.nc[static_cast<std::size_t>(node)];
      if (nc >= qp_.nc_max) return false;
      r = RowMap{RowKind::State, node, nc++, -1};
      return true;
    }
    int& ne = elim_count_[static_cast<std::size_t>(node)];
    if (ne >= elim_J_[static_cast<std::size_t>(node)].rows()) return false;
    r = RowMap{RowKind::Eliminated, node, ne++, -1};
    return true;
  };
  crow_.resize(static_cast<std::size_t>(mc));
  drow_.resize(static_cast<std::size_t>(md));
  for (Index i = 0; i < mc; ++i)
    if (!classify(cg[i], true, crow_[static_cast<std::size_t>(i)])) return false;
  for (Index i = 0; i < md; ++i)
    if (!classify(dg[i], false, drow_[static_cast<std::size_t>(i)])) return false;

  // Jacobian triplets -> destinations in the QP.
  auto mapJacobian = [&](const Ipopt::Matrix& J, const std::vector<RowMap>& rmap, std::vector<double*>& dest,
                         std::vector<int>& elim, std::vector<int>& row) {
    const Index nnz = TripletHelper::GetNumberEntries(J);
    irow_.resize(static_cast<std::size_t>(nnz));
    jcol_.resize(static_cast<std::size_t>(nnz));
    dest.resize(static_cast<std::size_t>(nnz));
    elim.resize(static_cast<std::size_t>(nnz));
    row.resize(static_cast<std::size_t>(nnz));
    TripletHelper::FillRowCol(nnz, J, irow_.data(), jcol_.data());
    for (Index e = 0; e < nnz; ++e) {
      const RowMap& r = rmap[static_cast<std::size_t>(irow_[static_cast<std::size_t>(e)] - 1)];
      const VarMap& v = var_[static_cast<std::size_t>(jcol_[static_cast<std::size_t>(e)] - 1)];
      const auto ku = static_cast<std::size_t>(r.node);
      double* d = nullptr;
      int el = -1;
      switch (r.kind) {
        case RowKind::Transition:
          if (v.node == r.node)
            d = v.pos < nx ? &qp_.A[ku](r.index, v.pos) : &qp_.B[ku](r.index, v.pos - nx);
          else if (v.node == r.node + 1 && v.pos < nx)
            d = &qp_.E[ku](r.index, v.pos);
          else
            return false;
          break;
        case RowKind::State:
          if (v.node != r.node || v.pos >= nx) return false;
          d = &qp_.C[ku](r.index, v.pos);
          break;
        case RowKind::Eliminated:
          if (v.node != r.node) return false;
          el = v.pos;
          break;
      }
      dest[static_cast<std::size_t>(e)] = d;
      elim[static_cast<std::size_t>(e)] = el;
      row[static_cast<std::size_t>(e)] = irow_[static_cast<std::size_t>(e)] - 1;
    }
    return true;
  };
  return mapJacobian(J_c, crow_, jc_dest_, jc_elim_, jc_row_) && mapJacobian(J_d, drow_, jd_dest_, jd_elim_, jd_row_);
}

double& StageKktSolver::hessianEntry(int node, int a, int b) {
  const int nx = L_.nx();
  const auto ku = static_cast<std::size_t>(node);
  if (a < b) std::swap(a, b);  // lower triangle: a >= b
  if (b >= nx) return qp_.R[ku](a - nx, b - nx);
  if (a >= nx) return qp_.S[ku](a - nx, b);
  return qp_.Q[ku](a, b);
}

bool StageKktSolver::mapHessian(const Ipopt::SymMatrix* W) {
  w_dest_.clear();
  if (!W) return true;
  const Index nnz = TripletHelper::GetNumberEntries(*W);
  irow_.resize(static_cast<std::size_t>(nnz));
  jcol_.resize(static_cast<std::size_t>(nnz));
  w_dest_.resize(static_cast<std::size_t>(nnz));
  TripletHelper::FillRowCol(nnz, *W, irow_.data(), jcol_.data());
  for (Index e = 0; e < nnz; ++e) {
    const VarMap& a = var_[static_cast<std::size_t>(irow_[static_cast<std::size_t>(e)] - 1)];
    const VarMap& b = var_[static_cast<std::size_t>(jcol_[static_cast<std::size_t>(e)] - 1)];
    if (a.node != b.node) return false;  // a Hessian coupling nodes (the exact Hessian)
    w_dest_[static_cast<std::size_t>(e)] = &hessianEntry(a.node, a.pos, b.pos);
  }
  return true;
}

// -------------------------------------------------------------------------------------------------
// Values
// -------------------------------------------------------------------------------------------------

void StageKktSolver::assemble(const Ipopt::SymMatrix* W, double W_factor, const Ipopt::Vector* D_x, double delta_x,
                              const Ipopt::Vector* D_s, double delta_s, const Ipopt::Matrix& J_c,
                              const Ipopt::Matrix& J_d) {
  const int nx = L_.nx(), N = L_.N;
  // Everything but nc (set by the structure) to zero.
  for (auto* v : {&qp_.Q, &qp_.S, &qp_.R, &qp_.A, &qp_.B, &qp_.E, &qp_.C})
    for (auto& mat : *v) mat.setZero();
  for (int k = 0; k <= N; ++k) elim_J_[static_cast<std::size_t>(k)].setZero();

  // Hessian: W_factor W + D_x + delta_x I; fixed variables and unused slack controls: identity.
  if (W && W_factor != 0.0 && !w_dest_.empty()) {
    const Index nnz = static_cast<Index>(w_dest_.size());
    values_.resize(static_cast<std::size_t>(nnz));
    TripletHelper::FillValues(nnz, *W, values_.data());
    for (Index e = 0; e < nnz; ++e) *w_dest_[static_cast<std::size_t>(e)] += W_factor * values_[static_cast<std::size_t>(e)];
  }
  const Index n = static_cast<Index>(var_.size());
  if (D_x) TripletHelper::FillValuesFromVector(n, *D_x, sx_.data());
  for (Index i = 0; i < n; ++i) {
    const VarMap& v = var_[static_cast<std::size_t>(i)];
    hessianEntry(v.node, v.pos, v.pos) += (D_x ? sx_[static_cast<std::size_t>(i)] : 0.0) + delta_x;
  }
  for (const VarMap& f : fixed_) hessianEntry(f.node, f.pos, f.pos) = 1.0;
  for (int k = 0; k < N; ++k)
    for (int s = 0; s < slacks_; ++s) qp_.R[static_cast<std::size_t>(k)](nu_layout_ + s, nu_layout_ + s) = 1.0;

  // Jacobians.
  const Index md = static_cast<Index>(drow_.size());
  if (D_s) TripletHelper::FillValuesFromVector(md, *D_s, ds_.data());
  for (Index i = 0; i < md; ++i) ds_[static_cast<std::size_t>(i)] = (D_s ? ds_[static_cast<std::size_t>(i)] : 0.0) + delta_s;
  fillJacobian(J_c, crow_, jc_dest_, jc_elim_, jc_row_);
  fillJacobian(J_d, drow_, jd_dest_, jd_elim_, jd_row_);
  // Slack controls of inequality transition rows: -1 in B, D_s + ds on the diagonal of R.
  for (Index i = 0; i < md; ++i) {
    const RowMap& r = drow_[static_cast<std::size_t>(i)];
    if (r.kind == RowKind::Transition) {
      const auto ku = static_cast<std::size_t>(r.node);
      qp_.B[ku](r.index, r.slack) = -1.0;
      qp_.R[ku](r.slack, r.slack) = ds_[static_cast<std::size_t>(i)];
    } else if (r.kind == RowKind::Eliminated) {
      elim_w_[static_cast<std::size_t>(r.node)][r.index] = ds_[static_cast<std::size_t>(i)];
    }
  }
  // Eliminated inequalities: H_k += J' diag(D_s + ds) J over the node's rows.
  const int nu = qp_.nu;
  for (int k = 0; k <= N; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const int ne = elim_count_[ku];
    if (ne == 0) continue;
    const int nz = nz_[ku];
    const auto J = elim_J_[ku].topLeftCorner(ne, nz);
    auto Sc = elim_scaled_.topLeftCorner(ne, nz);
    Sc = elim_w_[ku].head(ne).asDiagonal() * J;
    qp_.Q[ku].noalias() += J.leftCols(nx).transpose() * Sc.leftCols(nx);
    if (k < N) {
      qp_.S[ku].noalias() += J.rightCols(nu).transpose() * Sc.leftCols(nx);
      qp_.R[ku].noalias() += J.rightCols(nu).transpose() * Sc.rightCols(nu);
    }
  }
}

void StageKktSolver::fillJacobian(const Ipopt::Matrix& J, const std::vector<RowMap>& rmap,
                                  const std::vector<double*>& dest, const std::vector<int>& elim,
                                  const std::vector<int>& row) {
  const Index nnz = static_cast<Index>(dest.size());
  values_.resize(static_cast<std::size_t>(nnz));
  TripletHelper::FillValues(nnz, J, values_.data());
  for (Index e = 0; e < nnz; ++e) {
    const auto eu = static_cast<std::size_t>(e);
    if (dest[eu]) {
      *dest[eu] += values_[eu];
    } else {
      const RowMap& r = rmap[static_cast<std::size_t>(row[eu])];
      elim_J_[static_cast<std::size_t>(r.node)](r.index, elim[eu]) += values_[eu];
    }
  }
}

// -------------------------------------------------------------------------------------------------
// Solve
// -------------------------------------------------------------------------------------------------

bool StageKktSolver::solveOne(const Ipopt::Vector& rx, const Ipopt::Vector& rs, const Ipopt::Vector& rc,
                              const Ipopt::Vector& rd, Ipopt::Vector& sx, Ipopt::Vector& ss, Ipopt::Vector& sc,
                              Ipopt::Vector& sd) {
  const int nx = L_.nx(), N = L_.N, nu = qp_.nu;
  const Index n = static_cast<Index>(var_.size()), mc = static_cast<Index>(crow_.size()),
              md = static_cast<Index>(drow_.size());
  TripletHelper::FillValuesFromVector(n, rx, rx_.data());
  TripletHelper::FillValuesFromVector(md, rs, rs_.data());
  TripletHelper::FillValuesFromVector(mc, rc, rc_.data());
  TripletHelper::FillValuesFromVector(md, rd, rd_.data());
  for (auto* v : {&qp_.q, &qp_.r, &qp_.f, &qp_.c})
    for (auto& x : *v) x.setZero();
  for (Index i = 0; i < n; ++i) {
    const VarMap& v = var_[static_cast<std::size_t>(i)];
    const auto ku = static_cast<std::size_t>(v.node);
    (v.pos < nx ? qp_.q[ku][v.pos] : qp_.r[ku][v.pos - nx]) = rx_[static_cast<std::size_t>(i)];
  }
  for (Index i = 0; i < mc; ++i) {
    const RowMap& r = crow_[static_cast<std::size_t>(i)];
    const auto ku = static_cast<std::size_t>(r.node);
    (r.kind == RowKind::Transition ? qp_.f[ku][r.index] : qp_.c[ku][r.index]) = rc_[static_cast<std::size_t>(i)];
  }
  for (Index i = 0; i < md; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const RowMap& r = drow_[iu];
    const auto ku = static_cast<std::size_t>(r.node);
    if (r.kind == RowKind::Transition) {
      qp_.f[ku][r.index] = rd_[iu];
      qp_.r[ku][r.slack] = rs_[iu];
    } else {
      // h += J_i' (rs_i + (D_s + ds)_i rd_i).
      const double a = rs_[iu] + ds_[iu] * rd_[iu];
      if (a == 0.0) continue;
      const auto J = elim_J_[ku].row(r.index);
      qp_.q[ku].noalias() += a * J.head(nx).transpose();
      if (r.node < N) qp_.r[ku].noalias() += a * J.segment(nx, nu).transpose();
    }
  }
  // Refinement target: Ipopt's residual ratio below kkt::kResidualRatioMax (its
  // residual_ratio_max) with Ipopt's right-hand side; the original system's residual equals the
  // reduced one's up to rounding.
  double rhs_max = 0.0;
  for (Index i = 0; i < n; ++i) rhs_max = std::max(rhs_max, std::abs(rx_[static_cast<std::size_t>(i)]));
  for (Index i = 0; i < mc; ++i) rhs_max = std::max(rhs_max, std::abs(rc_[static_cast<std::size_t>(i)]));
  for (Index i = 0; i < md; ++i)
    rhs_max = std::max({rhs_max, std::abs(rs_[static_cast<std::size_t>(i)]), std::abs(rd_[static_cast<std::size_t>(i)])});
  const long refined = riccati_.refinements();
  riccati_.solve(qp_, sol_, rhs_max);
  stats_.refinements += riccati_.refinements() - refined;
  // A solve that refinement could not bring to that ratio is not handed on: the system
  // goes to the general solver (a nearly singular reduced Hessian, where the recursion's growth
  // outruns its accuracy).
  const double scale = std::min(riccati_.lastSolutionSize(), 1e6 * rhs_max) + rhs_max;
  if (!(riccati_.lastResidual() <= kkt::kResidualRatioMax * scale)) return false;
  for (Index i = 0; i < n; ++i) {
    const VarMap& v = var_[static_cast<std::size_t>(i)];
    const auto ku = static_cast<std::size_t>(v.node);
    sx_[static_cast<std::size_t>(i)] = v.pos < nx ? sol_.x[ku][v.pos] : sol_.u[ku][v.pos - nx];
  }
  for (Index i = 0; i < mc; ++i) {
    const RowMap& r = crow_[static_cast<std::size_t>(i)];
    const auto ku = static_cast<std::size_t>(r.node);
    sc_[static_cast<std::size_t>(i)] = r.kind == RowKind::Transition ? sol_.y[ku][r.index] : sol_.v[ku][r.index];
  }
  for (Index i = 0; i < md; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const RowMap& r = drow_[iu];
    const auto ku = static_cast<std::size_t>(r.node);
    if (r.kind == RowKind::Transition) {
      sd_[iu] = sol_.y[ku][r.index];
      ss_[iu] = sol_.u[ku][r.slack];
    } else {
      // ss_i = J_i z - rd_i, sd_i = (D_s + ds)_i ss_i - rs_i.
      const auto J = elim_J_[ku].row(r.index);
      double jz = J.head(nx).dot(sol_.x[ku]);
      if (r.node < N) jz += J.segment(nx, nu).dot(sol_.u[ku]);
      ss_[iu] = jz - rd_[iu];
      sd_[iu] = ds_[iu] * ss_[iu] - rs_[iu];
    }
  }
  TripletHelper::PutValuesInVector(n, sx_.data(), sx);
  TripletHelper::PutValuesInVector(md, ss_.data(), ss);
  TripletHelper::PutValuesInVector(mc, sc_.data(), sc);
  TripletHelper::PutValuesInVector(md, sd_.data(), sd);
  return true;
}

bool StageKktSolver::systemChanged(const Ipopt::SymMatrix* W, double W_factor, const Ipopt::Vector* D_x,
                                   double delta_x, const Ipopt::Vector* D_s, double delta_s, const Ipopt::Matrix* J_c,
                                   const Ipopt::Matrix* J_d) {
  const bool changed = !have_system_ || tagOf(W) != w_tag_ || W_factor != w_factor_ || tagOf(D_x) != dx_tag_ ||
                       delta_x != delta_x_ || tagOf(D_s) != ds_tag_ || delta_s != delta_s_ ||
                       tagOf(J_c) != jc_tag_ || tagOf(J_d) != jd_tag_;
  w_tag_ = tagOf(W);
  w_factor_ = W_factor;
  dx_tag_ = tagOf(D_x);
  delta_x_ = delta_x;
  ds_tag_ = tagOf(D_s);
  delta_s_ = delta_s;
  jc_tag_ = tagOf(J_c);
  jd_tag_ = tagOf(J_d);
  return changed;
}

Ipopt::ESymSolverStatus StageKktSolver::MultiSolve(
    const Ipopt::SymMatrix* W, double W_factor, const Ipopt::Vector* D_x, double delta_x, const Ipopt::Vector* D_s,
    double delta_s, const Ipopt::Matrix* J_c, const Ipopt::Vector* D_c, double delta_c, const Ipopt::Matrix* J_d,
    const Ipopt::Vector* D_d, double delta_d, std::vector<Ipopt::SmartPtr<const Ipopt::Vector>>& rhs_x,
    std::vector<Ipopt::SmartPtr<const Ipopt::Vector>>& rhs_s, std::vector<Ipopt::SmartPtr<const Ipopt::Vector>>& rhs_c,
    std::vector<Ipopt::SmartPtr<const Ipopt::Vector>>& rhs_d, std::vector<Ipopt::SmartPtr<Ipopt::Vector>>& sol_x,
    std::vector<Ipopt::SmartPtr<Ipopt::Vector>>& sol_s, std::vector<Ipopt::SmartPtr<Ipopt::Vector>>& sol_c,
    std::vector<Ipopt::SmartPtr<Ipopt::Vector>>& sol_d, bool check_NegEVals, Ipopt::Index numberOfNegEVals) {
  // The wrapped general solver, for the systems this one does not take.
  auto general = [&] {
    ++stats_.fallback_calls;
    from_fallback_ = true;
    const Ipopt::ESymSolverStatus st =
        fallback_->MultiSolve(W, W_factor, D_x, delta_x, D_s, delta_s, J_c, D_c, delta_c, J_d, D_d, delta_d, rhs_x,
                              rhs_s, rhs_c, rhs_d, sol_x, sol_s, sol_c, sol_d, check_NegEVals, numberOfNegEVals);
    if (check_residuals_ && st == Ipopt::SYMSOLVER_SUCCESS && !D_c && !D_d && delta_c == 0.0 && delta_d == 0.0)
      for (std::size_t i = 0; i < rhs_x.size(); ++i)
        stats_.max_fallback_residual = std::max(
            stats_.max_fallback_residual,
            residualRatio(W_factor != 0.0 ? W : nullptr, W_factor, D_x, delta_x, D_s, delta_s, *J_c, *J_d, *rhs_x[i],
                          *rhs_s[i], *rhs_c[i], *rhs_d[i], *sol_x[i], *sol_s[i], *sol_c[i], *sol_d[i]));
    return st;
  };
  // Regularized rows (Ipopt's answer to a singular system) and the restoration phase's D_c, D_d.
  if (force_fallback_ || D_c || D_d || delta_c != 0.0 || delta_d != 0.0 || !J_c || !J_d) {
    have_system_ = false;
    return general();
  }
  // W_factor 0 (Ipopt's least-square multipliers: H = D_x + delta_x I): W is not read.
  const Ipopt::SymMatrix* Wr = W_factor != 0.0 ? W : nullptr;
  if (systemChanged(Wr, W_factor, D_x, delta_x, D_s, delta_s, J_c, J_d)) {
    ScopedTimer timer(stats_.factor_seconds);
    have_system_ = true;
    system_to_fallback_ = false;
    if (J_c->OwnerSpace() != jc_space_ || J_d->OwnerSpace() != jd_space_) {
      jc_space_ = J_c->OwnerSpace();
      jd_space_ = J_d->OwnerSpace();
      structure_ok_ = mapStructure(*J_c, *J_d);
      w_space_ = nullptr;
      w_mapped_ = false;
    }
    if (structure_ok_) {
      const Ipopt::SmartPtr<const Ipopt::SymMatrixSpace> ws = Wr ? Wr->OwnerSymMatrixSpace() : nullptr;
      if (!w_mapped_ || ws != w_space_) {
        w_space_ = ws;
        w_mapped_ = true;
        hessian_ok_ = mapHessian(Wr);
      }
    }
    if (!structure_ok_ || !hessian_ok_) {
      system_to_fallback_ = true;
    } else {
      assemble(Wr, W_factor, D_x, delta_x, D_s, delta_s, *J_c, *J_d);
      status_ = riccati_.factor(qp_);
      ++stats_.factorizations;
      if (status_ == kkt::FactorStatus::Singular) system_to_fallback_ = true;
    }
  }
  if (system_to_fallback_) return general();
  from_fallback_ = false;
  const Ipopt::Index rows = J_c->NRows() + J_d->NRows();
  if (status_ == kkt::FactorStatus::NotPositiveDefinite) {
    // A stage's reduced Hessian is not positive definite, so the inertia is wrong unless rounding
    // decided a pivot near zero: the general solver gives the verdict (and Ipopt its inertia
    // correction) on this system, as it would on the MUMPS path.
    ++stats_.wrong_inertia;
    system_to_fallback_ = true;
    return general();
  }
  neg_evals_ = rows;
  ScopedTimer timer(stats_.solve_seconds);
  for (std::size_t i = 0; i < rhs_x.size(); ++i) {
    if (!solveOne(*rhs_x[i], *rhs_s[i], *rhs_c[i], *rhs_d[i], *sol_x[i], *sol_s[i], *sol_c[i], *sol_d[i])) {
      ++stats_.inaccurate;
      system_to_fallback_ = true;
      return general();
    }
    ++stats_.solves;
    if (check_residuals_)
      stats_.max_relative_residual =
          std::max(stats_.max_relative_residual,
                   residualRatio(Wr, W_factor, D_x, delta_x, D_s, delta_s, *J_c, *J_d, *rhs_x[i], *rhs_s[i], *rhs_c[i],
                                 *rhs_d[i], *sol_x[i], *sol_s[i], *sol_c[i], *sol_d[i]));
  }
  return Ipopt::SYMSOLVER_SUCCESS;
}

double StageKktSolver::residualRatio(const Ipopt::SymMatrix* W, double W_factor, const Ipopt::Vector* D_x,
                                     double delta_x, const Ipopt::Vector* D_s, double delta_s, const Ipopt::Matrix& J_c,
                                     const Ipopt::Matrix& J_d, const Ipopt::Vector& rx, const Ipopt::Vector& rs,
                                     const Ipopt::Vector& rc, const Ipopt::Vector& rd, const Ipopt::Vector& sx,
                                     const Ipopt::Vector& ss, const Ipopt::Vector& sc, const Ipopt::Vector& sd) const {
  // The four block rows of the augmented system (dc = dd = 0, no D_c, D_d on this path).
  Ipopt::SmartPtr<Ipopt::Vector> ex = sx.MakeNewCopy();
  if (D_x) ex->ElementWiseMultiply(*D_x);
  else ex->Set(0.0);
  ex->Axpy(delta_x, sx);
  if (W) W->MultVector(W_factor, sx, 1.0, *ex);
  J_c.TransMultVector(1.0, sc, 1.0, *ex);
  J_d.TransMultVector(1.0, sd, 1.0, *ex);
  ex->Axpy(-1.0, rx);
  Ipopt::SmartPtr<Ipopt::Vector> es = ss.MakeNewCopy();
  if (D_s) es->ElementWiseMultiply(*D_s);
  else es->Set(0.0);
  es->Axpy(delta_s, ss);
  es->Axpy(-1.0, sd);
  es->Axpy(-1.0, rs);
  Ipopt::SmartPtr<Ipopt::Vector> ec = rc.MakeNew();
  J_c.MultVector(1.0, sx, 0.0, *ec);
  ec->Axpy(-1.0, rc);
  Ipopt::SmartPtr<Ipopt::Vector> ed = rd.MakeNew();
  J_d.MultVector(1.0, sx, 0.0, *ed);
  ed->Axpy(-1.0, ss);
  ed->Axpy(-1.0, rd);
  const double res = std::max({ex->Amax(), es->Amax(), ec->Amax(), ed->Amax()});
  const double rhs = std::max({rx.Amax(), rs.Amax(), rc.Amax(), rd.Amax()});
  const double sol = std::max({sx.Amax(), ss.Amax(), sc.Amax(), sd.Amax()});
  if (rhs + sol == 0.0) return res;
  return res / (std::min(sol, 1e6 * rhs) + rhs);
}

Ipopt::Index StageKktSolver::NumberOfNegEVals() const {
  return from_fallback_ ? fallback_->NumberOfNegEVals() : neg_evals_;
}

bool StageKktSolver::IncreaseQuality() {
  if (from_fallback_) return fallback_->IncreaseQuality();
  // The recursion has no quality knob: the same system goes to the general solver instead.
  system_to_fallback_ = true;
  return true;
}

Ipopt::SmartPtr<Ipopt::AugSystemSolver> StageKktBuilder::AugSystemSolverFactory(const Ipopt::Journalist& jnlst,
                                                                               const Ipopt::OptionsList& options,
                                                                               const std::string& prefix) {
  Ipopt::SmartPtr<Ipopt::AugSystemSolver> general = AlgorithmBuilder::AugSystemSolverFactory(jnlst, options, prefix);
  solver_ = new StageKktSolver(problem_, adapter_, general);
  solver_->setResidualCheck(check_residuals_);
  return solver_;
}

}  // namespace splitmpc::ocp
