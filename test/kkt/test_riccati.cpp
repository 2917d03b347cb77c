// The Riccati recursion against a dense solve of the same KKT system, on seeded random QPs of
// OCP shape: solution and multipliers, the inertia verdict, rows left over to earlier nodes, a
// fixed initial state, and no allocation after construction.
#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "common/alloc_counter.hpp"
#include "kkt/riccati.hpp"

using splitmpc::kkt::FactorStatus;
using splitmpc::kkt::Riccati;
using splitmpc::kkt::StageQp;
using splitmpc::kkt::StageSolution;

namespace {

struct Shape {
  int N, nx, nu, nc_max;
  std::vector<int> nc;   // per node
  bool fixed_x0 = true;  // x_0 as identity rows of Q_0 without coupling (Ipopt's fixed variables)
  double curvature = 1.0;  // scale of the PSD part of H
  double shift = 1e-2;     // added to the diagonal of R
  int identity_rows = 0;   // E = [0 M; I X] with this many identity rows (the OCP's integration rows)
};

/// Random QP of the given shape: H_k PSD plus shift on R, E_k = I + noise (invertible), C_k dense.
StageQp randomQp(const Shape& sh, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  auto rnd = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) m(i, j) = n(rng);
    return m;
  };
  StageQp qp(sh.N, sh.nx, sh.nu, sh.nc_max);
  for (int k = 0; k <= sh.N; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const int nz = sh.nx + (k < sh.N ? sh.nu : 0);
    const Eigen::MatrixXd F = rnd(nz, nz);
    Eigen::MatrixXd H = sh.curvature * F * F.transpose() / nz;
    if (k < sh.N) H.bottomRightCorner(sh.nu, sh.nu) += sh.shift * Eigen::MatrixXd::Identity(sh.nu, sh.nu);
    if (k == 0 && sh.fixed_x0) {
      H.topRows(sh.nx).setZero();
      H.leftCols(sh.nx).setZero();
      H.topLeftCorner(sh.nx, sh.nx).setIdentity();
    }
    qp.Q[ku] = H.topLeftCorner(sh.nx, sh.nx);
    qp.q[ku] = rnd(sh.nx, 1);
    if (k == 0 && sh.fixed_x0) qp.q[ku].setZero();
    qp.nc[ku] = sh.nc[ku];
    qp.C[ku].topRows(sh.nc[ku]) = rnd(sh.nc[ku], sh.nx);
    qp.c[ku].head(sh.nc[ku]) = rnd(sh.nc[ku], 1);
    if (k == sh.N) break;
    qp.S[ku] = H.bottomLeftCorner(sh.nu, sh.nx);
    qp.R[ku] = H.bottomRightCorner(sh.nu, sh.nu);
    qp.r[ku] = rnd(sh.nu, 1);
    qp.A[ku] = rnd(sh.nx, sh.nx);
    if (k == 0 && sh.fixed_x0) qp.A[ku].setZero();
    qp.B[ku] = rnd(sh.nx, sh.nu);
    qp.E[ku] = Eigen::MatrixXd::Identity(sh.nx, sh.nx) + 0.3 * rnd(sh.nx, sh.nx);
    if (sh.identity_rows > 0) {
      // Rows [dynamics (nx - ni); integration (ni)], columns [q (ni), v (nx - ni)]: E = [0 M; I X].
      const int ni = sh.identity_rows, nm = sh.nx - ni;
      qp.E[ku].setZero();
      const Eigen::MatrixXd Fm = rnd(nm, nm);
      qp.E[ku].topRightCorner(nm, nm) = Fm * Fm.transpose() + Eigen::MatrixXd::Identity(nm, nm);
      qp.E[ku].bottomLeftCorner(ni, ni).setIdentity();
      qp.E[ku].bottomRightCorner(ni, nm) = 0.01 * rnd(ni, nm);
    }
    qp.f[ku] = rnd(sh.nx, 1);
  }
  return qp;
}

/// The dense KKT matrix [H J'; J 0] and right-hand side, variables node after node
/// [x_0 u_0 x_1 ... x_N], rows [transition_0 .. transition_{N-1}, state rows of node 0 .. N].
struct Dense {
  Eigen::MatrixXd K;
  Eigen::VectorXd rhs;
  int nz = 0, nrows = 0;
};

Dense dense(const StageQp& qp) {
  const int nx = qp.nx, nu = qp.nu, N = qp.N;
  auto xo = [&](int k) { return k * (nx + nu); };
  auto uo = [&](int k) { return k * (nx + nu) + nx; };
  int ncs = 0;
  for (int k = 0; k <= N; ++k) ncs += qp.nc[static_cast<std::size_t>(k)];
  Dense d;
  d.nz = N * (nx + nu) + nx;
  d.nrows = N * nx + ncs;
  const int n = d.nz + d.nrows;
  d.K = Eigen::MatrixXd::Zero(n, n);
  d.rhs = Eigen::VectorXd::Zero(n);
  auto sym = [](const Eigen::MatrixXd& m) {
    Eigen::MatrixXd s = m.triangularView<Eigen::Lower>();
    s.triangularView<Eigen::StrictlyUpper>() = m.triangularView<Eigen::StrictlyLower>().transpose();
    return s;
  };
  int row = d.nz;
  for (int k = 0; k <= N; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    d.K.block(xo(k), xo(k), nx, nx) = sym(qp.Q[ku]);
    d.rhs.segment(xo(k), nx) = qp.q[ku];
    if (k == N) break;
    d.K.block(uo(k), uo(k), nu, nu) = sym(qp.R[ku]);
    d.K.block(uo(k), xo(k), nu, nx) = qp.S[ku];
    d.K.block(xo(k), uo(k), nx, nu) = qp.S[ku].transpose();
    d.rhs.segment(uo(k), nu) = qp.r[ku];
    auto J = [&](int c0, const Eigen::MatrixXd& m) {
      d.K.block(row, c0, m.rows(), m.cols()) = m;
      d.K.block(c0, row, m.cols(), m.rows()) = m.transpose();
    };
    J(xo(k), qp.A[ku]);
    J(uo(k), qp.B[ku]);
    J(xo(k + 1), qp.E[ku]);
    d.rhs.segment(row, nx) = qp.f[ku];
    row += nx;
  }
  for (int k = 0; k <= N; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const int nc = qp.nc[ku];
    d.K.block(row, xo(k), nc, nx) = qp.C[ku].topRows(nc);
    d.K.block(xo(k), row, nx, nc) = qp.C[ku].topRows(nc).transpose();
    d.rhs.segment(row, nc) = qp.c[ku].head(nc);
    row += nc;
  }
  return d;
}

Eigen::VectorXd stack(const StageQp& qp, const StageSolution& s) {
  const Dense d = dense(qp);
  Eigen::VectorXd out(d.nz + d.nrows);
  int o = 0;
  for (int k = 0; k <= qp.N; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    out.segment(o, qp.nx) = s.x[ku];
    o += qp.nx;
    if (k == qp.N) break;
    out.segment(o, qp.nu) = s.u[ku];
    o += qp.nu;
  }
  for (int k = 0; k < qp.N; ++k) {
    out.segment(o, qp.nx) = s.y[static_cast<std::size_t>(k)];
    o += qp.nx;
  }
  for (int k = 0; k <= qp.N; ++k) {
    const int nc = qp.nc[static_cast<std::size_t>(k)];
    out.segment(o, nc) = s.v[static_cast<std::size_t>(k)].head(nc);
    o += nc;
  }
  return out;
}

int negativeEigenvalues(const Eigen::MatrixXd& K) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(K, Eigen::EigenvaluesOnly);
  return static_cast<int>((es.eigenvalues().array() < 0.0).count());
}

/// Relative residual of the Riccati solution in the dense system.
double solveResidual(StageQp& qp, Riccati& ric, StageSolution& sol) {
  ric.solve(qp, sol);
  const Dense d = dense(qp);
  const Eigen::VectorXd z = stack(qp, sol);
  return (d.K * z - d.rhs).norm() / d.rhs.norm();
}

}  // namespace

TEST_CASE("the Riccati recursion solves the KKT system of random OCP-shaped QPs", "[kkt]") {
  std::mt19937 rng(11);
  // (N, nx, nu): a small OCP; state rows at some nodes, below nu and (node 5) above it, so that
  // rows are left over to earlier nodes.
  const std::vector<Shape> shapes = {
      {6, 5, 3, 4, {0, 0, 0, 0, 0, 0, 0}},
      {6, 5, 3, 4, {0, 2, 0, 3, 1, 0, 2}},
      {8, 6, 2, 4, {0, 0, 1, 0, 0, 4, 0, 0, 3}},  // node 5: 4 rows, 2 controls: 2 rows left over
      {5, 4, 3, 3, {0, 1, 1, 1, 1, 1}, false},    // x_0 free
      {6, 7, 3, 4, {0, 2, 0, 3, 1, 0, 2}, true, 1.0, 1e-2, 4},  // the OCP's E = [0 M; I X]
  };
  for (const Shape& sh : shapes) {
    StageQp qp = randomQp(sh, rng);
    Riccati ric(qp);
    REQUIRE(ric.factor(qp) == FactorStatus::Ok);
    StageSolution sol(qp);
    // The dense solve: the Riccati solution satisfies the KKT system to rounding (1e-9 relative:
    // the sizes are small and the random data well conditioned; a sign or index error shows as O(1)).
    CHECK(solveResidual(qp, ric, sol) < 1e-9);
    const Dense d = dense(qp);
    CHECK(negativeEigenvalues(d.K) == d.nrows);  // what Ok promises: as many negative eigenvalues as rows
    // A second right-hand side with the same factorization.
    for (auto& v : qp.q) v.setRandom();
    for (auto& v : qp.f) v.setRandom();
    if (sh.fixed_x0) qp.q[0].setZero();
    CHECK(solveResidual(qp, ric, sol) < 1e-9);
  }
}

TEST_CASE("an indefinite reduced Hessian is reported, and so are dependent rows", "[kkt]") {
  std::mt19937 rng(12);
  Shape sh{6, 5, 3, 4, {0, 1, 0, 2, 0, 0, 1}};
  StageQp qp = randomQp(sh, rng);
  Riccati ric(qp);
  REQUIRE(ric.factor(qp) == FactorStatus::Ok);
  // A negative direction in one control: the KKT matrix gains a negative eigenvalue.
  qp.R[3](1, 1) -= 50.0;
  CHECK(ric.factor(qp) == FactorStatus::NotPositiveDefinite);
  CHECK(negativeEigenvalues(dense(qp).K) > dense(qp).nrows);
  qp.R[3](1, 1) += 50.0;
  REQUIRE(ric.factor(qp) == FactorStatus::Ok);
  // Two equal state rows at node 3: the rows are dependent and the KKT matrix singular.
  qp.nc[3] = 2;
  qp.C[3].row(1) = qp.C[3].row(0);
  CHECK(ric.factor(qp) == FactorStatus::Singular);
  // More rows on node 1 than x_0 (fixed) and u_0 can meet: singular too.
  qp.C[3].row(1).setRandom();
  REQUIRE(ric.factor(qp) == FactorStatus::Ok);
  qp.nc[1] = 4;
  qp.C[1].setRandom();
  CHECK(ric.factor(qp) == FactorStatus::Singular);
}

TEST_CASE("the Riccati recursion allocates nothing after construction", "[kkt][no_alloc]") {
#if !SPLITMPC_COUNT_ALLOCATIONS
  WARN("allocation counting is unavailable under AddressSanitizer; test skipped");
#else
  REQUIRE(splitmpc::test::counterSeesAllocations());
  std::mt19937 rng(13);
  const Shape sh{10, 8, 4, 4, {0, 2, 0, 4, 1, 0, 3, 0, 2, 0, 1}};
  StageQp qp = randomQp(sh, rng);
  Riccati ric(qp);
  StageSolution sol(qp);
  REQUIRE(ric.factor(qp) == FactorStatus::Ok);
  ric.solve(qp, sol);
  qp.nc[3] = 2;  // the active sizes change between factorizations
  const long n = splitmpc::test::allocationsDuring([&] {
    if (ric.factor(qp) == FactorStatus::Ok) ric.solve(qp, sol);
  });
  CHECK(n == 0);
#endif
}
