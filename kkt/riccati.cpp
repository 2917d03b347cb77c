#include "kkt/riccati.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace splitmpc::kkt {

namespace {

/// In-place LU with partial pivoting of the square a (n x n): P a = L U, L unit lower. perm[i] is
/// the row of a that became row i. False if a pivot is zero or not finite.
bool luFactor(Eigen::Ref<Eigen::MatrixXd> a, std::vector<int>& perm) {
  const int n = static_cast<int>(a.rows());
  for (int i = 0; i < n; ++i) perm[static_cast<std::size_t>(i)] = i;
  for (int j = 0; j < n; ++j) {
    int p = j;
    double best = std::abs(a(j, j));
    for (int i = j + 1; i < n; ++i)
      if (std::abs(a(i, j)) > best) {
        best = std::abs(a(i, j));
        p = i;
      }
    if (!(best > 0.0) || !std::isfinite(best)) return false;
    if (p != j) {
      a.row(p).swap(a.row(j));
      std::swap(perm[static_cast<std::size_t>(p)], perm[static_cast<std::size_t>(j)]);
    }
    const double inv = 1.0 / a(j, j);
    for (int i = j + 1; i < n; ++i) a(i, j) *= inv;
    const int m = n - j - 1;
    if (m > 0) a.bottomRightCorner(m, m).noalias() -= a.col(j).tail(m) * a.row(j).tail(m);
  }
  return true;
}

/// In-place Cholesky of the n x n leading block of a (lower triangle read and written). False
/// unless every pivot is positive and finite.
bool cholesky(Eigen::Ref<Eigen::MatrixXd> a, int n) {
  for (int j = 0; j < n; ++j) {
    double d = a(j, j);
    if (j > 0) d -= a.row(j).head(j).squaredNorm();
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double l = std::sqrt(d);
    a(j, j) = l;
    const int m = n - j - 1;
    if (m > 0) {
      if (j > 0) a.col(j).segment(j + 1, m).noalias() -= a.block(j + 1, 0, m, j) * a.row(j).head(j).transpose();
      a.col(j).segment(j + 1, m) /= l;
    }
  }
  return true;
}

/// b <- (L L')^{-1} b with L the n x n lower Cholesky factor.
template <typename Rhs>
void choleskySolve(const Eigen::MatrixXd& L, int n, Rhs&& b) {
  const auto Ln = L.topLeftCorner(n, n);
  Ln.triangularView<Eigen::Lower>().solveInPlace(b);
  Ln.triangularView<Eigen::Lower>().transpose().solveInPlace(b);
}

/// The symmetric matrix from the lower triangle of a square block.
void symmetrizeFromLower(Eigen::Ref<Eigen::MatrixXd> a) {
  const int n = static_cast<int>(a.rows());
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < j; ++i) a(i, j) = a(j, i);
}

}  // namespace

// -------------------------------------------------------------------------------------------------
// StageQp, StageSolution
// -------------------------------------------------------------------------------------------------

StageQp::StageQp(int N_, int nx_, int nu_, int nc_max_) : N(N_), nx(nx_), nu(nu_), nc_max(nc_max_) {
  if (N < 1 || nx < 1 || nu < 0 || nc_max < 0)
    throw std::invalid_argument("kkt::StageQp: sizes N " + std::to_string(N) + ", nx " + std::to_string(nx) +
                                ", nu " + std::to_string(nu) + ", nc_max " + std::to_string(nc_max) +
                                " (expected N >= 1, nx >= 1, nu >= 0, nc_max >= 0)");
  const auto n1 = static_cast<std::size_t>(N + 1), n = static_cast<std::size_t>(N);
  nc.assign(n1, 0);
  Q.assign(n1, Eigen::MatrixXd::Zero(nx, nx));
  S.assign(n, Eigen::MatrixXd::Zero(nu, nx));
  R.assign(n, Eigen::MatrixXd::Zero(nu, nu));
  A.assign(n, Eigen::MatrixXd::Zero(nx, nx));
  B.assign(n, Eigen::MatrixXd::Zero(nx, nu));
  E.assign(n, Eigen::MatrixXd::Zero(nx, nx));
  C.assign(n1, Eigen::MatrixXd::Zero(nc_max, nx));
  q.assign(n1, Eigen::VectorXd::Zero(nx));
  r.assign(n, Eigen::VectorXd::Zero(nu));
  f.assign(n, Eigen::VectorXd::Zero(nx));
  c.assign(n1, Eigen::VectorXd::Zero(nc_max));
}

void StageQp::setZero() {
  for (auto* v : {&Q, &S, &R, &A, &B, &E, &C})
    for (auto& m : *v) m.setZero();
  for (auto* v : {&q, &r, &f, &c})
    for (auto& x : *v) x.setZero();
  std::fill(nc.begin(), nc.end(), 0);
}

StageSolution::StageSolution(const StageQp& qp) {
  x.assign(static_cast<std::size_t>(qp.N + 1), Eigen::VectorXd::Zero(qp.nx));
  u.assign(static_cast<std::size_t>(qp.N), Eigen::VectorXd::Zero(qp.nu));
  y.assign(static_cast<std::size_t>(qp.N), Eigen::VectorXd::Zero(qp.nx));
  v.assign(static_cast<std::size_t>(qp.N + 1), Eigen::VectorXd::Zero(qp.nc_max));
}

// -------------------------------------------------------------------------------------------------
// Riccati
// -------------------------------------------------------------------------------------------------

Riccati::Riccati(const StageQp& qp) : N_(qp.N), nx_(qp.nx), nu_(qp.nu) {
  // Rows pending on a node: its own state rows plus at most nx left over (more would be dependent).
  ng_max_ = qp.nc_max + nx_;
  const int nmax = std::max(nu_, nx_);
  auto make = [&](Stage& s, int nu) {
    Transition& t = s.tr;
    for (auto* v : {&t.core_rows, &t.core_cols, &t.unit_rows, &t.unit_cols}) v->assign(static_cast<std::size_t>(nx_), 0);
    t.unit_pivot = Eigen::VectorXd::Zero(nx_);
    t.Eu = Eigen::MatrixXd::Zero(nx_, nx_);
    t.inv = Eigen::MatrixXd::Zero(nx_, nx_);
    s.AB = Eigen::MatrixXd::Zero(nx_, nx_ + nu_);
    s.Hbar = Eigen::MatrixXd::Zero(nx_ + nu_, nx_ + nu_);
    s.P = Eigen::MatrixXd::Zero(nx_, nx_);
    s.G = Eigen::MatrixXd::Zero(ng_max_, nx_);
    s.K = Eigen::MatrixXd::Zero(nu, nx_);
    s.T = Eigen::MatrixXd::Zero(ng_max_, ng_max_);
    s.U1 = Eigen::MatrixXd::Zero(ng_max_, ng_max_);
    s.cols.assign(static_cast<std::size_t>(nu), 0);
    s.Y = Eigen::MatrixXd::Zero(nu, nu);
    s.Z = Eigen::MatrixXd::Zero(nu, nu);
    s.L = Eigen::MatrixXd::Zero(nu, nu);
  };
  st_.resize(static_cast<std::size_t>(N_ + 1));
  for (auto& s : st_) make(s, nu_);
  make(first_, nx_);
  PA_ = Eigen::MatrixXd::Zero(nx_, nx_);
  PAB_ = Eigen::MatrixXd::Zero(nx_, nx_ + nu_);
  gather_ = Eigen::MatrixXd::Zero(nx_, nx_ + nu_);
  core_lu_ = Eigen::MatrixXd::Zero(nx_, nx_);
  for (auto* v : {&core_perm_, &col_count_, &col_row_}) v->assign(static_cast<std::size_t>(nx_), 0);
  gather_nx_ = Eigen::VectorXd::Zero(nx_);
  D_ = Eigen::MatrixXd::Zero(ng_max_, nx_ + nu_);
  left_ = Eigen::MatrixXd::Zero(ng_max_, nx_);
  tmp_nu_nx_ = Eigen::MatrixXd::Zero(nmax, nmax);
  tmp_nu_nu_ = Eigen::MatrixXd::Zero(nmax, nmax);
  Du0_ = Eigen::MatrixXd::Zero(ng_max_, nx_);
  for (auto* m : {&Sx_, &H_, &V_, &W_, &Kp_, &G1_}) *m = Eigen::MatrixXd::Zero(nu_, nx_);
  Zp_ = Eigen::MatrixXd::Zero(nmax, nmax);
  Rp_ = Eigen::MatrixXd::Zero(nmax, nmax);
  Dx0_ = Eigen::MatrixXd::Zero(ng_max_, 0);
  chat_.assign(static_cast<std::size_t>(N_), Eigen::VectorXd::Zero(nx_));
  p_.assign(static_cast<std::size_t>(N_ + 1), Eigen::VectorXd::Zero(nx_));
  g_.assign(static_cast<std::size_t>(N_ + 1), Eigen::VectorXd::Zero(ng_max_));
  mu_.assign(static_cast<std::size_t>(N_ + 1), Eigen::VectorXd::Zero(ng_max_));
  rbar_stage_.assign(static_cast<std::size_t>(N_), Eigen::VectorXd::Zero(nu_));
  d_ = Eigen::VectorXd::Zero(ng_max_);
  td_ = Eigen::VectorXd::Zero(ng_max_);
  w_ = Eigen::VectorXd::Zero(nmax);
  tmp_nu_ = Eigen::VectorXd::Zero(nmax);
  tmp_nx_ = Eigen::VectorXd::Zero(nx_);
  gu_ = Eigen::VectorXd::Zero(nmax);
  eta_ = Eigen::VectorXd::Zero(ng_max_);
  scratch_nx_ = Eigen::VectorXd::Zero(nx_);
  tr_a_ = Eigen::VectorXd::Zero(nx_);
  tr_b_ = Eigen::VectorXd::Zero(nx_);
  tr_z_ = Eigen::VectorXd::Zero(nx_);
  res_q_.assign(static_cast<std::size_t>(N_ + 1), Eigen::VectorXd::Zero(nx_));
  res_r_.assign(static_cast<std::size_t>(N_), Eigen::VectorXd::Zero(nu_));
  res_f_.assign(static_cast<std::size_t>(N_), Eigen::VectorXd::Zero(nx_));
  res_c_.assign(static_cast<std::size_t>(N_ + 1), Eigen::VectorXd::Zero(qp.nc_max));
  corr_ = StageSolution(qp);
}

bool Riccati::factorTransition(const Eigen::MatrixXd& E, Transition& t) {
  const int n = nx_;
  for (int j = 0; j < n; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    col_count_[ju] = static_cast<int>((E.col(j).array() != 0.0).count());
    if (col_count_[ju] == 1) E.col(j).cwiseAbs().maxCoeff(&col_row_[ju]);
  }
  // Rows holding a single-entry column (at most one such column per row, else E is singular).
  std::vector<int>& row_unit = core_perm_;  // scratch here: per row, its single-entry column or -1
  std::fill(row_unit.begin(), row_unit.end(), -1);
  for (int j = 0; j < n; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    if (col_count_[ju] == 0) return false;
    if (col_count_[ju] != 1) continue;
    int& slot = row_unit[static_cast<std::size_t>(col_row_[ju])];
    if (slot >= 0) return false;
    slot = j;
  }
  t.ncore = t.nunit = 0;
  for (int i = 0; i < n; ++i) {
    const int j = row_unit[static_cast<std::size_t>(i)];
    if (j >= 0) {
      t.unit_rows[static_cast<std::size_t>(t.nunit)] = i;
      t.unit_cols[static_cast<std::size_t>(t.nunit)] = j;
      t.unit_pivot[t.nunit] = E(i, j);
      ++t.nunit;
    } else {
      t.core_rows[static_cast<std::size_t>(t.ncore++)] = i;
    }
  }
  int nc = 0;
  for (int j = 0; j < n; ++j)
    if (col_count_[static_cast<std::size_t>(j)] != 1 || row_unit[static_cast<std::size_t>(col_row_[static_cast<std::size_t>(j)])] != j)
      t.core_cols[static_cast<std::size_t>(nc++)] = j;
  if (nc != t.ncore) return false;
  for (int u = 0; u < t.nunit; ++u)
    for (int c = 0; c < t.ncore; ++c)
      t.Eu(u, c) = E(t.unit_rows[static_cast<std::size_t>(u)], t.core_cols[static_cast<std::size_t>(c)]);
  auto lu = core_lu_.topLeftCorner(t.ncore, t.ncore);
  for (int c2 = 0; c2 < t.ncore; ++c2)
    for (int c = 0; c < t.ncore; ++c)
      lu(c, c2) = E(t.core_rows[static_cast<std::size_t>(c)], t.core_cols[static_cast<std::size_t>(c2)]);
  if (!luFactor(lu, core_perm_)) return false;
  // The core's inverse U^{-1} L^{-1} P (columns: the core rows in their order).
  auto inv = t.inv.topLeftCorner(t.ncore, t.ncore);
  inv.setZero();
  for (int c = 0; c < t.ncore; ++c) inv(c, core_perm_[static_cast<std::size_t>(c)]) = 1.0;
  lu.triangularView<Eigen::UnitLower>().solveInPlace(inv);
  lu.triangularView<Eigen::Upper>().solveInPlace(inv);
  return inv.allFinite();
}

void Riccati::solveTransition(const Transition& t, Eigen::Ref<Eigen::MatrixXd> x, Eigen::Ref<Eigen::MatrixXd> scratch,
                              Eigen::Ref<Eigen::MatrixXd> gather) const {
  const int nc = t.ncore, nu = t.nunit;
  // Core unknowns: the core rows against the core columns.
  for (int c = 0; c < nc; ++c) gather.row(c) = x.row(t.core_rows[static_cast<std::size_t>(c)]);
  auto core = scratch.topRows(nc);
  core.noalias() = t.inv.topLeftCorner(nc, nc) * gather.topRows(nc);
  // Single-entry columns from their rows.
  for (int u = 0; u < nu; ++u) scratch.row(nc + u) = x.row(t.unit_rows[static_cast<std::size_t>(u)]);
  if (nu > 0 && nc > 0) scratch.middleRows(nc, nu).noalias() -= t.Eu.topLeftCorner(nu, nc) * core;
  for (int c = 0; c < nc; ++c) x.row(t.core_cols[static_cast<std::size_t>(c)]) = scratch.row(c);
  for (int u = 0; u < nu; ++u) x.row(t.unit_cols[static_cast<std::size_t>(u)]) = scratch.row(nc + u) / t.unit_pivot[u];
}

void Riccati::solveTransitionTransposed(const Transition& t, Eigen::Ref<Eigen::VectorXd> y) const {
  // E' w = y: a single-entry column j of E is the row j of E', giving w at its row directly.
  const int nc = t.ncore, nu = t.nunit;
  auto a = tr_a_.head(nu);
  for (int u = 0; u < nu; ++u) a[u] = y[t.unit_cols[static_cast<std::size_t>(u)]] / t.unit_pivot[u];
  auto b = tr_b_.head(nc);
  for (int c = 0; c < nc; ++c) b[c] = y[t.core_cols[static_cast<std::size_t>(c)]];
  if (nu > 0 && nc > 0) b.noalias() -= t.Eu.topLeftCorner(nu, nc).transpose() * a;
  // Ec' z = b: z = Ec^{-T} b, indexed by the core rows.
  auto z = tr_z_.head(nc);
  z.noalias() = t.inv.topLeftCorner(nc, nc).transpose() * b;
  for (int c = 0; c < nc; ++c) y[t.core_rows[static_cast<std::size_t>(c)]] = z[c];
  for (int u = 0; u < nu; ++u) y[t.unit_rows[static_cast<std::size_t>(u)]] = a[u];
}

bool Riccati::factorStage(Stage& st, const Eigen::Ref<const Eigen::MatrixXd>& Rbar, int nu, int ng,
                          Eigen::Ref<Eigen::MatrixXd> Du, Eigen::Ref<Eigen::MatrixXd> Dx, Eigen::MatrixXd& left,
                          FactorStatus& status) {
  const int nxs = static_cast<int>(Dx.cols());
  auto T = st.T.topLeftCorner(ng, ng);
  T.setIdentity();
  for (int j = 0; j < nu; ++j) st.cols[static_cast<std::size_t>(j)] = j;
  const double scale_u = ng > 0 && nu > 0 ? Du.topLeftCorner(ng, nu).cwiseAbs().maxCoeff() : 0.0;
  const double scale_x = ng > 0 && nxs > 0 ? Dx.topRows(ng).cwiseAbs().maxCoeff() : 0.0;
  if (!std::isfinite(scale_u) || !std::isfinite(scale_x)) {
    status = FactorStatus::Singular;
    return false;
  }
  // Gaussian elimination with complete pivoting on Du (columns through st.cols).
  int r = 0;
  const int steps = std::min(ng, nu);
  for (int i = 0; i < steps; ++i) {
    int pi = i, pj = i;
    double best = 0.0;
    for (int jj = i; jj < nu; ++jj) {
      const int col = st.cols[static_cast<std::size_t>(jj)];
      for (int ii = i; ii < ng; ++ii) {
        const double a = std::abs(Du(ii, col));
        if (a > best) {
          best = a;
          pi = ii;
          pj = jj;
        }
      }
    }
    if (!(best > rank_tolerance * scale_u)) break;
    if (pi != i) {
      Du.row(pi).head(nu).swap(Du.row(i).head(nu));
      if (nxs > 0) Dx.row(pi).swap(Dx.row(i));
      T.row(pi).swap(T.row(i));
    }
    std::swap(st.cols[static_cast<std::size_t>(i)], st.cols[static_cast<std::size_t>(pj)]);
    const int col = st.cols[static_cast<std::size_t>(i)];
    const double piv = Du(i, col);
    for (int j = i + 1; j < ng; ++j) {
      const double f = Du(j, col) / piv;
      if (f == 0.0) continue;
      Du.row(j).head(nu) -= f * Du.row(i).head(nu);
      Du(j, col) = 0.0;
      if (nxs > 0) Dx.row(j) -= f * Dx.row(i);
      T.row(j) -= f * T.row(i);
    }
    ++r;
  }
  st.rank = r;
  st.nl = ng - r;
  // Rows left over: they no longer involve u; a row that does not involve x either is dependent.
  for (int j = r; j < ng; ++j) {
    const double a = nxs > 0 ? Dx.row(j).cwiseAbs().maxCoeff() : 0.0;
    if (!(a > rank_tolerance * std::max(scale_x, scale_u))) {
      status = FactorStatus::Singular;
      return false;
    }
    left.row(j - r) = Dx.row(j);
  }
  // U1 (r x r, upper triangular in the pivot order), Y = P [U1^{-1}; 0], Z = P [Zp; I] with
  // Zp = -U1^{-1} U2 (P: the column order st.cols).
  auto U1 = st.U1.topLeftCorner(r, r);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < r; ++j) U1(i, j) = j >= i ? Du(i, st.cols[static_cast<std::size_t>(j)]) : 0.0;
  const int nw = nu - r;
  auto Y = st.Y.topLeftCorner(nu, r);
  auto Z = st.Z.topLeftCorner(nu, nw);
  Y.setZero();
  Z.setZero();
  auto Ui = tmp_nu_nu_.topLeftCorner(r, r);
  Ui.setIdentity();
  U1.triangularView<Eigen::Upper>().solveInPlace(Ui);
  for (int i = 0; i < r; ++i) Y.row(st.cols[static_cast<std::size_t>(i)]) = Ui.row(i);
  auto Zp = Zp_.topLeftCorner(r, nw);
  if (nw > 0) {
    for (int j = 0; j < nw; ++j)
      for (int i = 0; i < r; ++i) Zp(i, j) = -Du(i, st.cols[static_cast<std::size_t>(r + j)]);
    U1.triangularView<Eigen::Upper>().solveInPlace(Zp);
    for (int i = 0; i < r; ++i) Z.row(st.cols[static_cast<std::size_t>(i)]) = Zp.row(i);
    for (int j = 0; j < nw; ++j) Z(st.cols[static_cast<std::size_t>(r + j)], j) = 1.0;
  }
  // Rbar in the pivot order, Rp = P' Rbar P, and the reduced Hessian Z' Rbar Z = Rp_ff + Zp' Rp_pf +
  // Rp_fp Zp + Zp' Rp_pp Zp through RZ = Rp [Zp; I] (pivot rows p, free rows f).
  auto Rp = Rp_.topLeftCorner(nu, nu);
  for (int j = 0; j < nu; ++j)
    for (int i = 0; i < nu; ++i)
      Rp(i, j) = Rbar(st.cols[static_cast<std::size_t>(i)], st.cols[static_cast<std::size_t>(j)]);
  auto RZ = tmp_nu_nx_.topLeftCorner(nu, nw);
  RZ = Rp.rightCols(nw);
  if (r > 0) RZ.noalias() += Rp.leftCols(r) * Zp;
  auto Lw = st.L.topLeftCorner(nw, nw);
  Lw = RZ.bottomRows(nw);
  if (r > 0) Lw.noalias() += Zp.transpose() * RZ.topRows(r);
  if (!cholesky(st.L, nw)) {
    status = FactorStatus::NotPositiveDefinite;
    return false;
  }
  return true;
}

FactorStatus Riccati::factor(const StageQp& qp) {
  if (qp.N != N_ || qp.nx != nx_ || qp.nu != nu_ || qp.nc_max + nx_ != ng_max_)
    throw std::invalid_argument("kkt::Riccati::factor: the QP's sizes differ from the workspace's");
  factored_ = false;
  FactorStatus status = FactorStatus::Ok;
  // Node N.
  Stage& last = st_[static_cast<std::size_t>(N_)];
  last.P = qp.Q[static_cast<std::size_t>(N_)];
  symmetrizeFromLower(last.P);
  last.ng = qp.nc[static_cast<std::size_t>(N_)];
  last.nl = 0;
  last.G.topRows(last.ng) = qp.C[static_cast<std::size_t>(N_)].topRows(last.ng);

  for (int k = N_ - 1; k >= 0; --k) {
    const auto ku = static_cast<std::size_t>(k);
    Stage& s = st_[ku];
    const Stage& nxt = st_[ku + 1];
    // Explicit transition: x_{k+1} = Ahat x_k + Bhat u_k + E^{-1} f_k.
    if (!factorTransition(qp.E[ku], s.tr)) return FactorStatus::Singular;
    s.AB.leftCols(nx_) = -qp.A[ku];
    s.AB.rightCols(nu_) = -qp.B[ku];
    solveTransition(s.tr, s.AB, PAB_, gather_);
    // Stage Hessian with the cost-to-go of x_{k+1} (lower triangle; Rbar made symmetric).
    PAB_.noalias() = nxt.P * s.AB;
    s.Hbar.topLeftCorner(nx_, nx_) = qp.Q[ku];
    s.Hbar.bottomLeftCorner(nu_, nx_) = qp.S[ku];
    s.Hbar.bottomRightCorner(nu_, nu_) = qp.R[ku];
    s.Hbar.triangularView<Eigen::Lower>() += s.AB.transpose() * PAB_;
    symmetrizeFromLower(s.Hbar.bottomRightCorner(nu_, nu_));
    s.P = s.Hbar.topLeftCorner(nx_, nx_);  // Qbar (lower triangle), completed to P_k below
    // The rows pending on x_{k+1} in (x_k, u_k): [Dx Du] = G_{k+1} AB.
    const int ng = nxt.ng;
    auto D = D_.topRows(ng);
    D.noalias() = nxt.G.topRows(ng) * s.AB;
    auto Dx = D.leftCols(nx_);
    if (!factorStage(s, s.Rbar(), nu_, ng, D.rightCols(nu_), Dx, left_, status)) return status;
    const int r = s.rank, nw = nu_ - r;
    // In the pivot order u = P [u_p; u_f] the feasible controls are u = -Y F x + Z w, i.e.
    // u_p = -G1 x + Zp w, u_f = w, with G1 = U1^{-1} F (F: the top r rows of T Dx). With Sp, Rp
    // (Sbar's rows and Rbar in that order): Sx = Sp - Rp [G1; 0] is u's cross term with x at w = 0,
    // Stil = Z' Sx (in u's order) = Sx_f + Zp' Sx_p, V = L^{-1} Stil and W = (Z' Rbar Z)^{-1} Stil
    // = L^{-T} V give w = -W x.
    auto G1 = G1_.topLeftCorner(r, nx_);
    G1 = Dx.topRows(r);
    s.U1.topLeftCorner(r, r).triangularView<Eigen::Upper>().solveInPlace(G1);
    auto Sx = Sx_.topLeftCorner(nu_, nx_);
    const auto Sbar = s.Sbar();
    for (int i = 0; i < nu_; ++i) Sx.row(i) = Sbar.row(s.cols[static_cast<std::size_t>(i)]);
    auto H = H_.topLeftCorner(r, nx_);  // Sp_p - Rp_pp G1 / 2, for the symmetric term of P below
    H = Sx.topRows(r);
    const auto Rp = Rp_.topLeftCorner(nu_, nu_);
    if (r > 0) {
      Sx.noalias() -= Rp.leftCols(r) * G1;
      H.noalias() -= 0.5 * Rp.topLeftCorner(r, r) * G1;
    }
    auto V = V_.topLeftCorner(nw, nx_);
    V = Sx.bottomRows(nw);
    const auto Zp = Zp_.topLeftCorner(r, nw);
    if (r > 0 && nw > 0) V.noalias() += Zp.transpose() * Sx.topRows(r);
    const auto Lw = s.L.topLeftCorner(nw, nw);
    Lw.triangularView<Eigen::Lower>().solveInPlace(V);
    auto W = W_.topLeftCorner(nw, nx_);
    W = V;
    Lw.triangularView<Eigen::Lower>().transpose().solveInPlace(W);
    // K in the pivot order: K_p = -G1 - Zp W, K_f = -W; then back to u's order.
    auto Kp = Kp_.topLeftCorner(nu_, nx_);
    Kp.topRows(r) = -G1;
    if (r > 0 && nw > 0) Kp.topRows(r).noalias() -= Zp * W;
    Kp.bottomRows(nw) = -W;
    for (int i = 0; i < nu_; ++i) s.K.row(s.cols[static_cast<std::size_t>(i)]) = Kp.row(i);
    // P_k = Qbar + Sbar' K + K' Sbar + K' Rbar K = Qbar - (G1' H + H' G1) - V' V (lower triangle).
    if (r > 0) {
      auto GH = PA_.topLeftCorner(nx_, nx_);
      GH.noalias() = G1.transpose() * H;
      for (int j = 0; j < nx_; ++j)
        for (int i = j; i < nx_; ++i) s.P(i, j) -= GH(i, j) + GH(j, i);
    }
    if (nw > 0) s.P.selfadjointView<Eigen::Lower>().rankUpdate(V.transpose(), -1.0);
    symmetrizeFromLower(s.P);
    // Rows pending on x_k: its own state rows, then those left over.
    const int nc = qp.nc[ku];
    if (nc + s.nl > ng_max_) return FactorStatus::Singular;
    s.G.topRows(nc) = qp.C[ku].topRows(nc);
    s.G.middleRows(nc, s.nl) = left_.topRows(s.nl);
    s.ng = nc + s.nl;
  }
  // The last problem in x_0: min 0.5 x' P_0 x - p_0' x s.t. G_0 x = g_0.
  const Stage& s0 = st_[0];
  Du0_.topRows(s0.ng) = s0.G.topRows(s0.ng);
  if (!factorStage(first_, s0.P, nx_, s0.ng, Du0_.topRows(s0.ng), Dx0_.topRows(s0.ng), left_, status)) return status;
  if (first_.nl > 0) return FactorStatus::Singular;
  factored_ = true;
  return FactorStatus::Ok;
}

void Riccati::feedforward(const Stage& st, const Eigen::Ref<const Eigen::MatrixXd>& Rbar, int nu,
                          const Eigen::Ref<const Eigen::VectorXd>& e,
                          const Eigen::Ref<const Eigen::VectorXd>& rbar, Eigen::Ref<Eigen::VectorXd> u) {
  const int r = st.rank, nw = nu - r;
  auto up = tmp_nu_.head(nu);
  up.noalias() = st.Y.topLeftCorner(nu, r) * e.head(r);
  auto g = gu_.head(nu);
  g.noalias() = Rbar * up;
  g -= rbar;
  auto w = w_.head(nw);
  w.noalias() = st.Z.topLeftCorner(nu, nw).transpose() * g;
  choleskySolve(st.L, nw, w);
  u = up;
  u.noalias() -= st.Z.topLeftCorner(nu, nw) * w;
}

void Riccati::solve(const StageQp& qp, StageSolution& out, double rhs_scale) {
  if (!factored_) throw std::logic_error("kkt::Riccati::solve: no successful factorization");
  solveFor(qp, qp.q, qp.r, qp.f, qp.c, out);
  // Progress is judged on the largest residual entry; the stop on the ratio.
  double ratio = residual(qp, out), res = last_residual_;
  auto done = [&] {
    if (rhs_scale <= 0.0) return ratio <= refinement_tolerance;
    return res <= refinement_tolerance * (std::min(last_solution_, 1e6 * rhs_scale) + rhs_scale);
  };
  for (int step = 0; step < refinement_steps && !done(); ++step) {
    solveFor(qp, res_q_, res_r_, res_f_, res_c_, corr_);
    ++refinements_;
    for (int k = 0; k <= N_; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      out.x[ku] += corr_.x[ku];
      out.v[ku].head(qp.nc[ku]) += corr_.v[ku].head(qp.nc[ku]);
      if (k == N_) break;
      out.u[ku] += corr_.u[ku];
      out.y[ku] += corr_.y[ku];
    }
    const double next_ratio = residual(qp, out), next = last_residual_;
    if (!(next < res)) {  // no longer converging: undo the step if it did not help
      if (next > res)
        for (int k = 0; k <= N_; ++k) {
          const auto ku = static_cast<std::size_t>(k);
          out.x[ku] -= corr_.x[ku];
          out.v[ku].head(qp.nc[ku]) -= corr_.v[ku].head(qp.nc[ku]);
          if (k == N_) break;
          out.u[ku] -= corr_.u[ku];
          out.y[ku] -= corr_.y[ku];
        }
      break;
    }
    ratio = next_ratio;
    res = next;
  }
}

double Riccati::residualRatio(const StageQp& qp, const StageSolution& sol) { return residual(qp, sol); }

double Riccati::residual(const StageQp& qp, const StageSolution& sol) {
  double res = 0.0, rhs = 0.0, z = 0.0;
  for (int k = 0; k <= N_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const int nc = qp.nc[ku];
    Eigen::VectorXd& rq = res_q_[ku];
    rq = qp.q[ku];
    rq.noalias() -= qp.Q[ku].selfadjointView<Eigen::Lower>() * sol.x[ku];
    rq.noalias() -= qp.C[ku].topRows(nc).transpose() * sol.v[ku].head(nc);
    if (k > 0) rq.noalias() -= qp.E[ku - 1].transpose() * sol.y[ku - 1];
    Eigen::VectorXd& rc = res_c_[ku];
    rc.head(nc) = qp.c[ku].head(nc);
    rc.head(nc).noalias() -= qp.C[ku].topRows(nc) * sol.x[ku];
    rhs = std::max({rhs, qp.q[ku].cwiseAbs().maxCoeff(), nc > 0 ? qp.c[ku].head(nc).cwiseAbs().maxCoeff() : 0.0});
    z = std::max({z, sol.x[ku].cwiseAbs().maxCoeff(), nc > 0 ? sol.v[ku].head(nc).cwiseAbs().maxCoeff() : 0.0});
    if (k < N_) {
      rq.noalias() -= qp.S[ku].transpose() * sol.u[ku];
      rq.noalias() -= qp.A[ku].transpose() * sol.y[ku];
      Eigen::VectorXd& rr = res_r_[ku];
      rr = qp.r[ku];
      rr.noalias() -= qp.S[ku] * sol.x[ku];
      rr.noalias() -= qp.R[ku].selfadjointView<Eigen::Lower>() * sol.u[ku];
      rr.noalias() -= qp.B[ku].transpose() * sol.y[ku];
      Eigen::VectorXd& rf = res_f_[ku];
      rf = qp.f[ku];
      rf.noalias() -= qp.E[ku] * sol.x[ku + 1];
      rf.noalias() -= qp.A[ku] * sol.x[ku];
      rf.noalias() -= qp.B[ku] * sol.u[ku];
      res = std::max({res, rr.cwiseAbs().maxCoeff(), rf.cwiseAbs().maxCoeff()});
      rhs = std::max({rhs, qp.r[ku].cwiseAbs().maxCoeff(), qp.f[ku].cwiseAbs().maxCoeff()});
      z = std::max({z, sol.u[ku].cwiseAbs().maxCoeff(), sol.y[ku].cwiseAbs().maxCoeff()});
    }
    res = std::max({res, rq.cwiseAbs().maxCoeff(), nc > 0 ? rc.head(nc).cwiseAbs().maxCoeff() : 0.0});
  }
  last_residual_ = res;
  last_solution_ = z;
  if (rhs + z == 0.0) return res;
  return res / (std::min(z, 1e6 * rhs) + rhs);
}

void Riccati::solveFor(const StageQp& qp, const std::vector<Eigen::VectorXd>& q, const std::vector<Eigen::VectorXd>& r,
                       const std::vector<Eigen::VectorXd>& f, const std::vector<Eigen::VectorXd>& c, StageSolution& out) {
  // Backward: the cost-to-go's linear terms and the pending rows' right-hand sides.
  const auto Nu = static_cast<std::size_t>(N_);
  p_[Nu] = q[Nu];
  const int ncN = qp.nc[Nu];
  g_[Nu].head(ncN) = c[Nu].head(ncN);
  for (int k = N_ - 1; k >= 0; --k) {
    const auto ku = static_cast<std::size_t>(k);
    const Stage& s = st_[ku];
    const Stage& nxt = st_[ku + 1];
    chat_[ku] = f[ku];
    solveTransition(s.tr, chat_[ku], scratch_nx_, gather_nx_);
    tmp_nx_ = p_[ku + 1];
    tmp_nx_.noalias() -= nxt.P * chat_[ku];
    Eigen::VectorXd& rbar = rbar_stage_[ku];
    rbar = r[ku];
    rbar.noalias() += s.Bhat().transpose() * tmp_nx_;
    Eigen::VectorXd& pk = p_[ku];
    pk = q[ku];
    pk.noalias() += s.Ahat().transpose() * tmp_nx_;
    const int ng = nxt.ng;
    auto d = d_.head(ng);
    d = g_[ku + 1].head(ng);
    d.noalias() -= nxt.G.topRows(ng) * chat_[ku];
    auto td = td_.head(ng);
    td.noalias() = s.T.topLeftCorner(ng, ng) * d;
    Eigen::VectorXd& kff = out.u[ku];
    feedforward(s, s.Rbar(), nu_, td.head(s.rank), rbar, kff);
    // p_k = qbar - Sbar' k - K' (Rbar k - rbar).
    pk.noalias() -= s.Sbar().transpose() * kff;
    auto g = gu_.head(nu_);
    g.noalias() = s.Rbar() * kff;
    g -= rbar;
    pk.noalias() -= s.K.transpose() * g;
    const int nc = qp.nc[ku];
    g_[ku].head(nc) = c[ku].head(nc);
    g_[ku].segment(nc, s.nl) = td.segment(s.rank, s.nl);
  }
  // x_0.
  const Stage& s0 = st_[0];
  {
    auto td = td_.head(s0.ng);
    td.noalias() = first_.T.topLeftCorner(s0.ng, s0.ng) * g_[0].head(s0.ng);
    feedforward(first_, s0.P, nx_, td.head(first_.rank), p_[0], out.x[0]);
  }
  // Forward: controls and states.
  for (int k = 0; k < N_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const Stage& s = st_[ku];
    out.u[ku].noalias() += s.K * out.x[ku];
    out.x[ku + 1] = chat_[ku];
    out.x[ku + 1].noalias() += s.Ahat() * out.x[ku];
    out.x[ku + 1].noalias() += s.Bhat() * out.u[ku];
  }
  // Multipliers of the pending rows, forward: mu_{k+1} = T_k' [eta_top; mu_k's rows left over].
  auto topMultipliers = [&](const Stage& st, const Eigen::Ref<const Eigen::VectorXd>& gu,
                            Eigen::Ref<Eigen::VectorXd> eta) {
    const int r = st.rank;
    for (int i = 0; i < r; ++i) eta[i] = -gu[st.cols[static_cast<std::size_t>(i)]];
    st.U1.topLeftCorner(r, r).triangularView<Eigen::Upper>().transpose().solveInPlace(eta.head(r));
  };
  {
    auto g = gu_.head(nx_);
    g.noalias() = s0.P * out.x[0];
    g -= p_[0];
    auto eta = eta_.head(s0.ng);
    topMultipliers(first_, g, eta);
    mu_[0].head(s0.ng).noalias() = first_.T.topLeftCorner(s0.ng, s0.ng).transpose() * eta;
  }
  for (int k = 0; k < N_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const Stage& s = st_[ku];
    const Stage& nxt = st_[ku + 1];
    const int ng = nxt.ng;
    auto g = gu_.head(nu_);
    g.noalias() = s.Rbar() * out.u[ku];
    g.noalias() += s.Sbar() * out.x[ku];
    g -= rbar_stage_[ku];
    auto eta = eta_.head(ng);
    topMultipliers(s, g, eta);
    const int nc = qp.nc[ku];
    eta.segment(s.rank, s.nl) = mu_[ku].segment(nc, s.nl);
    mu_[ku + 1].head(ng).noalias() = s.T.topLeftCorner(ng, ng).transpose() * eta;
    // lambda_{k+1} = p_{k+1} - P_{k+1} x_{k+1} - G_{k+1}' mu_{k+1}; y_k = E_k^{-T} lambda_{k+1}.
    Eigen::VectorXd& y = out.y[ku];
    y = p_[ku + 1];
    y.noalias() -= nxt.P * out.x[ku + 1];
    y.noalias() -= nxt.G.topRows(ng).transpose() * mu_[ku + 1].head(ng);
    solveTransitionTransposed(s.tr, y);
  }
  for (int k = 0; k <= N_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const int nc = qp.nc[ku];
    out.v[ku].head(nc) = mu_[ku].head(nc);
  }
}

}  // namespace splitmpc::kkt
