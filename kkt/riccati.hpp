#pragma once
// A Riccati recursion for the Newton system of an optimal control problem whose transition rows are
// implicit but invertible in the next state, with pure-state equality rows at the nodes.
//
// The stage-structured equality-constrained QP, nodes k = 0..N, z_k = [x_k; u_k] (z_N = x_N):
//
//   min  sum_k 0.5 z_k' H_k z_k - h_k' z_k,   H_k = [Q_k S_k'; S_k R_k],  h_k = [q_k; r_k]
//   s.t. E_k x_{k+1} + A_k x_k + B_k u_k = f_k    (k < N, nx rows; multiplier y_k; E_k invertible)
//        C_k x_k = c_k                            (k <= N, nc_k rows; multiplier v_k)
//
// with the KKT conditions H z + J' [y; v] = h, J z = [f; c] (the sign convention of Ipopt's
// augmented system). The factorization eliminates the transition rows through E_k^{-1} and runs the
// backward recursion of the cost-to-go P_k on x_k; the state rows of node k + 1 are expressed in
// (x_k, u_k) and split by a rank-revealing elimination into the rows u_k can satisfy and the rest,
// which move on to node k as rows on x_k (the generalized Riccati recursion). Node 0 ends the
// recursion with x_0 as the unknown of a last small problem (a fixed x_0 is written as identity
// rows of Q_0 with no coupling, so that its step is zero).
//
// Inertia: the KKT matrix has exactly as many negative eigenvalues as rows (and is nonsingular) if
// and only if every stage's reduced Hessian (R_k + B^_k' P_{k+1} B^_k on the null space of the
// stage's constraint rows) is positive definite and the rows are independent; factor() reports
// which of these fails.
//
// Sizes come from the constructor; nc_k may change between factorizations up to nc_max. Nothing
// allocates after construction.

#include <vector>

#include <Eigen/Core>

namespace splitmpc::kkt {

/// The accuracy a solve is refined to and judged by: the residual ratio ||K z - rhs|| / (min(||z||,
/// 1e6 ||rhs||) + ||rhs||) (max norms; Ipopt's measure of a linear solve, whose residual_ratio_max
/// the NLP solver sets to this value).
inline constexpr double kResidualRatioMax = 1e-9;

/// The QP's data, filled by the caller. Blocks hold the active sizes in their top-left corner.
struct StageQp {
  StageQp() = default;
  /// N intervals, nx states and nu controls per node, at most nc_max state rows per node.
  StageQp(int N, int nx, int nu, int nc_max);

  int N = 0, nx = 0, nu = 0, nc_max = 0;
  std::vector<int> nc;                    // N + 1: active state rows of node k
  std::vector<Eigen::MatrixXd> Q;         // N + 1: nx x nx (symmetric; lower triangle read)
  std::vector<Eigen::MatrixXd> S;         // N: nu x nx
  std::vector<Eigen::MatrixXd> R;         // N: nu x nu (symmetric; lower triangle read)
  std::vector<Eigen::MatrixXd> A, B, E;   // N: nx x nx, nx x nu, nx x nx
  std::vector<Eigen::MatrixXd> C;         // N + 1: nc_max x nx (first nc[k] rows active)
  std::vector<Eigen::VectorXd> q, r, f, c;  // N + 1: nx; N: nu; N: nx; N + 1: nc_max

  /// Zeroes every matrix and vector and sets nc to 0.
  void setZero();
};

/// The QP's solution: primal z and the multipliers of the transition and state rows.
struct StageSolution {
  StageSolution() = default;
  explicit StageSolution(const StageQp& qp);
  std::vector<Eigen::VectorXd> x, u, y, v;  // N + 1: nx; N: nu; N: nx; N + 1: nc_max (first nc[k])
};

enum class FactorStatus {
  Ok,                   // the KKT matrix is nonsingular with the inertia of a well-posed QP
  NotPositiveDefinite,  // a stage's reduced Hessian is not positive definite (too many negative eigenvalues)
  Singular,             // an E_k is singular, or the constraint rows are dependent
};

class Riccati {
 public:
  Riccati() = default;
  /// Workspace for QPs of qp's sizes.
  explicit Riccati(const StageQp& qp);

  /// Factors the matrices of qp (Q, S, R, A, B, E, C, nc); the vectors are not read.
  FactorStatus factor(const StageQp& qp);
  /// Solves for the vectors of qp (q, r, f, c) with the last successful factorization of the same
  /// matrices, then refines the solution with the residual in qp's system while that shrinks (at
  /// most refinement_steps times) and its ratio ||K z - rhs|| / (min(||z||, 1e6 r) + r) (max
  /// norms) is above refinement_tolerance, with r = rhs_scale (0: qp's right-hand side's size).
  void solve(const StageQp& qp, StageSolution& out, double rhs_scale = 0.0);

  /// The residual ratio of `sol` in qp's KKT system: ||K z - rhs||_inf / (min(||z||_inf,
  /// 1e6 ||rhs||_inf) + ||rhs||_inf) (Ipopt's measure of a linear solve).
  double residualRatio(const StageQp& qp, const StageSolution& sol);

  int refinement_steps = 3;
  double refinement_tolerance = kResidualRatioMax;
  /// Refinement steps taken since construction.
  long refinements() const { return refinements_; }
  /// Largest entry of K z - rhs after the last solve, and the largest entry of that solution.
  double lastResidual() const { return last_residual_; }
  double lastSolutionSize() const { return last_solution_; }

  /// A pivot of the rank-revealing elimination below rank_tolerance times the largest entry of
  /// its matrix counts as zero.
  double rank_tolerance = 1e-11;

 private:
  /// E_k factored through its structure: a column of E with a single non-zero (an integration
  /// row's identity on q_{k+1}) is solved by substitution from its row; the other rows and columns
  /// form the core (the mass matrix block), inverted through its LU with partial pivoting so that
  /// each solve is one product.
  struct Transition {
    int ncore = 0, nunit = 0;
    std::vector<int> core_rows, core_cols;  // ncore each
    std::vector<int> unit_rows, unit_cols;  // nunit each: row u's single-entry column
    Eigen::VectorXd unit_pivot;             // nunit: E(unit_rows[u], unit_cols[u])
    Eigen::MatrixXd Eu;                     // nunit x ncore: E(unit rows, core columns)
    Eigen::MatrixXd inv;                    // ncore x ncore: E(core rows, core columns)^{-1}
  };
  struct Stage {
    Transition tr;             // E_k
    Eigen::MatrixXd AB;        // nx x (nx + nu): [Ahat Bhat] = -E^{-1} [A B]
    Eigen::MatrixXd Hbar;      // (nx + nu) square: [Qbar Sbar'; Sbar Rbar] = H_k + AB' P_{k+1} AB
    Eigen::MatrixXd P;         // nx x nx: cost-to-go Hessian of x_k
    Eigen::MatrixXd G;         // ng_max x nx: pending rows on x_k (C_k, then the rows left over)
    int ng = 0;                // active rows of G
    int nl = 0;                // of which left over from this stage (the last nl)
    Eigen::MatrixXd K;         // nu x nx: u_k = K x_k + k
    Eigen::MatrixXd T;         // ng_max x ng_max: row transform of the constraints of x_{k+1}
    Eigen::MatrixXd U1;        // ng_max x ng_max: upper triangular pivot block (rank x rank)
    std::vector<int> cols;     // nu: column order of the elimination (pivots first)
    int rank = 0;
    Eigen::MatrixXd Y, Z;      // nu x rank, nu x (nu - rank): particular and null-space maps
    Eigen::MatrixXd L;         // nu x nu: Cholesky factor of Z' Rbar Z ((nu - rank) square)
    auto Ahat() const { return AB.leftCols(AB.rows()); }
    auto Bhat() const { return AB.rightCols(AB.cols() - AB.rows()); }
    auto Rbar() const { return Hbar.bottomRightCorner(Hbar.rows() - AB.rows(), Hbar.rows() - AB.rows()); }
    auto Sbar() const { return Hbar.bottomLeftCorner(Hbar.rows() - AB.rows(), AB.rows()); }
  };

  /// Factors the problem of u (dimension nu) min 0.5 u' Rbar u + u' (Sbar x) - ... s.t. Du u + Dx x
  /// = ...: fills T, rank, U1, cols, Y, Z, L and the rows left over (st.nl of them, written to
  /// `left` (nl x nx)). Returns false (status set) on failure.
  bool factorStage(Stage& st, const Eigen::Ref<const Eigen::MatrixXd>& Rbar, int nu, int ng,
                   Eigen::Ref<Eigen::MatrixXd> Du, Eigen::Ref<Eigen::MatrixXd> Dx, Eigen::MatrixXd& left,
                   FactorStatus& status);
  /// u = Y e + Z w with w the minimizer for the linear term rbar (u' Rbar u / 2 - rbar' u): the
  /// feedforward part of the stage (x = 0), e the top part of the transformed rhs.
  /// The recursion for right-hand sides q, r, f, c (qp's matrices).
  void solveFor(const StageQp& qp, const std::vector<Eigen::VectorXd>& q, const std::vector<Eigen::VectorXd>& r,
                const std::vector<Eigen::VectorXd>& f, const std::vector<Eigen::VectorXd>& c, StageSolution& out);
  /// res = rhs - K sol (res_q, res_r, res_f, res_c); returns the residual ratio and sets
  /// last_residual_ (its largest entry).
  double residual(const StageQp& qp, const StageSolution& sol);
  double last_residual_ = 0.0, last_solution_ = 0.0;
  void feedforward(const Stage& st, const Eigen::Ref<const Eigen::MatrixXd>& Rbar, int nu,
                   const Eigen::Ref<const Eigen::VectorXd>& e,
                   const Eigen::Ref<const Eigen::VectorXd>& rbar, Eigen::Ref<Eigen::VectorXd> u);

  int N_ = 0, nx_ = 0, nu_ = 0, ng_max_ = 0;
  std::vector<Stage> st_;      // N + 1: stage k (index N: node N, only P and G used); plus node 0's
  Stage first_;                // the last problem, in x_0 (nu = nx)
  bool factorTransition(const Eigen::MatrixXd& E, Transition& t);
  /// x <- E^{-1} x (x: nx x m); scratch and gather of at least x's size.
  void solveTransition(const Transition& t, Eigen::Ref<Eigen::MatrixXd> x, Eigen::Ref<Eigen::MatrixXd> scratch,
                       Eigen::Ref<Eigen::MatrixXd> gather) const;
  /// y <- E^{-T} y.
  void solveTransitionTransposed(const Transition& t, Eigen::Ref<Eigen::VectorXd> y) const;
  // Scratch.
  Eigen::MatrixXd PA_, PAB_, D_, left_, tmp_nu_nx_, tmp_nu_nu_, Du0_, Dx0_;
  Eigen::MatrixXd gather_;                 // nx x (nx + nu): the core rows of a transition solve
  // Scratch of factorTransition: the core's LU (top-left ncore x ncore) and its row permutation
  // (also the rows' single-entry columns before), per column of E its non-zeros and the row of one.
  Eigen::MatrixXd core_lu_;
  std::vector<int> core_perm_, col_count_, col_row_;
  Eigen::VectorXd gather_nx_;              // nx: the same for a vector
  Eigen::MatrixXd Sx_, H_, V_, W_, Kp_;  // nu x nx: the stage's feedback terms (factor)
  Eigen::MatrixXd G1_;       // nu x nx: U1^{-1} F, the pivot controls' feedback (u_p = -G1 x at w = 0)
  Eigen::MatrixXd Zp_, Rp_;  // of the stage being factored: Z's pivot rows -U1^{-1} U2 (rank x (nu -
                             // rank)), Rbar with rows and columns in the order cols (nu x nu)
  std::vector<Eigen::VectorXd> chat_, p_, g_, mu_;  // per node: E^{-1} f, p_k, rhs of G_k, multipliers of G_k
  std::vector<Eigen::VectorXd> rbar_stage_;         // per stage: the linear term of u_k
  std::vector<Eigen::VectorXd> res_q_, res_r_, res_f_, res_c_;  // residual of a solution (refinement)
  StageSolution corr_;                              // correction of a refinement step
  Eigen::VectorXd d_, td_, w_, tmp_nu_, tmp_nx_, gu_, eta_, scratch_nx_;
  mutable Eigen::VectorXd tr_a_, tr_b_, tr_z_;  // scratch of the transposed transition solve
  bool factored_ = false;
  long refinements_ = 0;
};

}  // namespace splitmpc::kkt
