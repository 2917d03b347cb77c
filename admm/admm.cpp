#include "admm/admm.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>

#include "admm/in_process_transport.hpp"

namespace splitmpc::admm {

// ---------------------------------------------------------------------------------------------
// Iterates
// ---------------------------------------------------------------------------------------------

void extractIterate(const ocp::OcpProblem& p, const Eigen::VectorXd& x, SubsystemIterate& out) {
  const ocp::Layout& L = p.layout;
  if (x.size() != L.numVariables())
    throw std::invalid_argument("extractIterate: solution has " + std::to_string(x.size()) + " entries (expected " +
                                std::to_string(L.numVariables()) + ")");
  const int N = L.N;
  out.q.resize(L.nj, N + 1);
  out.v.resize(L.nj, N + 1);
  out.a.resize(L.nj, N);
  out.forces.resize(3 * L.nc, N);
  out.twist.resize(6, N + 1);
  out.x.resize(L.nx(), N + 1);
  out.share.resize(L.ns, N);
  const double inv_dt = 1.0 / p.settings.dt;
  for (int k = 0; k <= N; ++k) {
    out.x.col(k) = x.segment(L.x(k), L.nx());
    out.twist.col(k) = x.segment<6>(L.v(k));
    for (int a = 0; a < L.nj; ++a) {
      out.q(a, k) = x[L.jointPosition(k, a)];
      out.v(a, k) = x[L.jointVelocity(k, a)];
    }
    if (k == N) break;
    for (int a = 0; a < L.nj; ++a) out.a(a, k) = (x[L.jointVelocity(k + 1, a)] - x[L.jointVelocity(k, a)]) * inv_dt;
    for (int c = 0; c < L.nc; ++c) out.forces.block<3, 1>(3 * c, k) = x.segment<3>(L.lambda(k, c));
    for (int r = 0; r < L.ns; ++r) out.share(r, k) = x[L.share(k, r)];
  }
}

WholeBodyGuess staticGuess(const ocp::OcpProblem& p, const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                           const ocp::Reference& reference) {
  const model::Model& md = p.model;
  const int N = p.layout.N, nc = static_cast<int>(md.contact_frames.size());
  WholeBodyGuess g;
  g.q = q0.tail(md.nj).replicate(1, N + 1);
  g.v = v0.tail(md.nj).replicate(1, N + 1);
  g.a = Eigen::MatrixXd::Zero(md.nj, N);
  g.forces = Eigen::MatrixXd::Zero(3 * nc, N);
  for (int k = 0; k < N; ++k) {
    const int ns = reference.stanceCount(k);
    for (int c = 0; c < nc; ++c)
      if (ns > 0 && reference.stance(c, k)) g.forces(3 * c + 2, k) = p.total_mass * p.gravity / ns;
  }
  return g;
}

WholeBodyGuess planGuess(const ocp::OcpProblem& p, const Eigen::VectorXd& solution) {
  if (p.subsystem.nj() != p.model.nj || p.subsystem.nc() != static_cast<int>(p.model.contact_frames.size()))
    throw std::invalid_argument("planGuess: problem '" + p.subsystem.name + "' is not centralized");
  SubsystemIterate it;
  extractIterate(p, solution, it);
  return WholeBodyGuess{it.q, it.v, it.a, it.forces};
}

// ---------------------------------------------------------------------------------------------
// Core
// ---------------------------------------------------------------------------------------------

namespace {
/// f(m) for every matrix of a BaseRowPrices.
template <typename F>
void forEachMatrix(ocp::BaseRowPrices& p, F&& f) {
  for (Eigen::MatrixXd* m : {&p.q, &p.v, &p.a, &p.forces, &p.base_q, &p.base_v, &p.base_a}) f(*m);
}
/// f(a_m, b_m) for the matching matrices of two BaseRowPrices.
template <typename F>
void forEachPair(ocp::BaseRowPrices& a, const ocp::BaseRowPrices& b, F&& f) {
  f(a.q, b.q);
  f(a.v, b.v);
  f(a.a, b.a);
  f(a.forces, b.forces);
  f(a.base_q, b.base_q);
  f(a.base_v, b.base_v);
  f(a.base_a, b.base_a);
}
/// Adds to `cost` the prices of one coordinate over the horizon, node after node: pq(k) on its
/// position variable q_index(k) and pv(k) on its velocity variable v_index(k) (nodes 0..N), and
/// pa(k) on the acceleration of interval k, (v_{k+1} - v_k) / dt (k < N).
template <typename QIndex, typename VIndex, typename PQ, typename PV, typename PA>
void addCoordinatePrices(Eigen::VectorXd& cost, int N, double inv_dt, QIndex q_index, VIndex v_index, PQ pq, PV pv,
                         PA pa) {
  for (int k = 0; k <= N; ++k) {
    cost[q_index(k)] += pq(k);
    cost[v_index(k)] += pv(k);
    if (k == N) break;
    const double a = pa(k) * inv_dt;
    cost[v_index(k + 1)] += a;
    cost[v_index(k)] -= a;
  }
}
/// Columns k <- k + 1 for k < cols - 1; the last column kept.
void shiftColumns(Eigen::Ref<Eigen::MatrixXd> m) {
  for (Eigen::Index k = 0; k + 1 < m.cols(); ++k) m.col(k) = m.col(k + 1);
}
}  // namespace

AdmmCore::AdmmCore(std::vector<const ocp::OcpProblem*> problems, AdmmSettings settings)
    : problems_(std::move(problems)), settings_(std::move(settings)) {
  validateAdmmSettings(settings_);
  if (problems_.empty()) throw std::invalid_argument("AdmmCore: no subsystem");
  N_ = problems_[0]->layout.N;
  const model::Model& md = problems_[0]->model;
  for (const auto* p : problems_)
    if (p->layout.N != N_ || p->model.nv != md.nv)
      throw std::invalid_argument("AdmmCore: subsystem '" + p->subsystem.name + "' has another horizon or robot than '" +
                                  problems_[0]->subsystem.name + "'");
  const int S = size();
  z_ = Eigen::MatrixXd::Zero(6, N_ + 1);
  z_prev_ = z_;
  w_sum_ = z_;
  y_.assign(static_cast<std::size_t>(S), z_);
  joint_q_ = Eigen::MatrixXd::Zero(md.nj, N_ + 1);
  joint_v_ = Eigen::MatrixXd::Zero(md.nj, N_ + 1);
  joint_a_ = Eigen::MatrixXd::Zero(md.nj, N_);
  forces_ = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(md.contact_frames.size()), N_);
  share_dual_ = Eigen::MatrixXd::Zero(6, N_);
  share_sum_ = share_dual_;
  prices_ = ocp::makeBaseRowPrices(*problems_[0]);  // sizes from the robot and N only
  price_sum_ = prices_;
  for (int i = 0; i < size(); ++i) base_row_subsystems_ += hasBaseRows(i) ? 1 : 0;
}

void AdmmCore::assemble(double beta) {
  const double keep = 1.0 - beta;
  shares_.resize(problems_.size());
  for (std::size_t i = 0; i < problems_.size(); ++i) {
    const ocp::Subsystem& s = problems_[i]->subsystem;
    const SubsystemIterate& it = iterates_[i];
    if (shares_[i].rows() != it.share.rows() || shares_[i].cols() != it.share.cols()) shares_[i] = it.share;
    else shares_[i] = beta * it.share + keep * shares_[i];
    for (int a = 0; a < s.nj(); ++a) {
      const int j = s.joints[static_cast<std::size_t>(a)];
      joint_q_.row(j) = beta * it.q.row(a) + keep * joint_q_.row(j);
      joint_v_.row(j) = beta * it.v.row(a) + keep * joint_v_.row(j);
      joint_a_.row(j) = beta * it.a.row(a) + keep * joint_a_.row(j);
    }
    for (int c = 0; c < s.nc(); ++c) {
      auto f = forces_.middleRows(3 * s.contacts[static_cast<std::size_t>(c)], 3);
      f = beta * it.forces.middleRows(3 * c, 3) + keep * f;
    }
  }
  // Prices: M <- (1 - g) M + g sum_j prices_j over the S_b subsystems with base rows (M = the sum
  // at the first call), g = 4 S_b / (1 + S_b)^2. Subsystem i pays M minus its own last prices if
  // it has base rows, M if not; at a fixed point that is the sum of the others' multipliers times
  // the derivatives of their base rows (the centralized optimality conditions). Plain Jacobi
  // (M = the last sum) does not converge: the sum of the multipliers oscillates with factor -1
  // when every local problem fixes its own total; with g the linearized iteration has a double
  // eigenvalue (1 - S_b) / (1 + S_b) (-1/3 for two subsystems with base rows).
  forEachMatrix(price_sum_, [](Eigen::MatrixXd& m) { m.setZero(); });
  for (std::size_t i = 0; i < problems_.size(); ++i) {
    const ocp::BaseRowPrices& pr = iterates_[i].prices;
    if (!hasBaseRows(static_cast<int>(i)) || pr.q.rows() != prices_.q.rows() || pr.q.cols() != prices_.q.cols()) continue;
    forEachPair(price_sum_, pr, [](Eigen::MatrixXd& sum, const Eigen::MatrixXd& m) { sum += m; });
  }
  const double sb = std::max(1, base_row_subsystems_);
  // (With wrench sharing every local multiplier is pinned by its share's price: no averaging.)
  const double g = prices_started_ && !settings_.wrench_sharing ? 4.0 * sb / ((1.0 + sb) * (1.0 + sb)) : 1.0;
  forEachPair(prices_, price_sum_, [g](Eigen::MatrixXd& m, const Eigen::MatrixXd& sum) { m = (1.0 - g) * m + g * sum; });
  prices_started_ = true;
}

bool AdmmCore::hasBaseRows(int i) const { return problems_[static_cast<std::size_t>(i)]->base_rows; }

void AdmmCore::initialize(const std::vector<SubsystemIterate>& iterates) {
  if (static_cast<int>(iterates.size()) != size()) throw std::invalid_argument("AdmmCore::initialize: wrong number of iterates");
  iterates_ = iterates;
  prices_started_ = false;
  assemble(1.0);
  z_.setZero();
  for (const auto& it : iterates_) z_ += it.twist;
  z_ /= static_cast<double>(size());
  z_prev_ = z_;
  for (auto& y : y_) y.setZero();
  share_dual_.setZero();
  sumShares();
}

void AdmmCore::parameters(int i, ocp::OcpParameters& out) const {
  const ocp::OcpProblem& p = *problems_[static_cast<std::size_t>(i)];
  if (out.other_q.rows() != static_cast<Eigen::Index>(p.other_joints.size()) || out.twist_target.cols() != N_ + 1)
    out = ocp::makeParameters(p);
  for (std::size_t b = 0; b < p.other_joints.size(); ++b) {
    const int j = p.other_joints[b];
    const auto r = static_cast<Eigen::Index>(b);
    out.other_q.row(r) = joint_q_.row(j);
    out.other_v.row(r) = joint_v_.row(j);
    out.other_a.row(r) = joint_a_.row(j);
  }
  for (std::size_t b = 0; b < p.other_contacts.size(); ++b)
    out.other_forces.middleRows(3 * static_cast<Eigen::Index>(b), 3) = forces_.middleRows(3 * p.other_contacts[b], 3);
  // The consensus term 0.5 rho_k |v_base_k - (z_k - y_i,k)|^2 and the proximal term
  // 0.5 sigma_k |x_k - x_k^prev|^2. One subsystem (the centralized MPC) is the plain OCP of
  // eq. (6): no consensus, no proximal term.
  const bool single = size() == 1;
  out.twist_target = z_ - y_[static_cast<std::size_t>(i)];
  out.state_target = iterates_[static_cast<std::size_t>(i)].x;
  for (int k = 0; k <= N_; ++k) {
    out.twist_weight[k] = single ? 0.0 : settings_.rho * consensusScale(settings_.rho_tail_scale, k, N_);
    out.state_weight[k] = single ? 0.0 : (k == N_ ? settings_.sigma * settings_.sigma_terminal_scale : settings_.sigma);
  }
  // The shared correction: the own forces' change from the last iterate counts c_k times.
  const bool correction = settings_.share_base_correction && hasBaseRows(i) && base_row_subsystems_ > 1;
  for (int k = 0; k < N_; ++k) out.base_force_scale[k] = correction ? sharedCorrection(base_row_subsystems_, k, N_) : 1.0;
  out.base_force_reference = iterates_[static_cast<std::size_t>(i)].forces;
  if (settings_.wrench_sharing) {
    sharingParameters(i, out);
    return;
  }
  // Linear cost of the prices on the own joints and forces (a_k = (v_{k+1} - v_k) / dt).
  const ocp::Layout& L = p.layout;
  const double inv_dt = 1.0 / p.settings.dt;
  const bool own = hasBaseRows(i);
  const ocp::BaseRowPrices& mine = iterates_[static_cast<std::size_t>(i)].prices;
  auto own_price = [&](const Eigen::MatrixXd& m, int r, int k) {
    return own && m.rows() > r && m.cols() > k ? m(r, k) : 0.0;
  };
  const ocp::BaseRowPrices& M = prices_;
  auto jp = [&](const Eigen::MatrixXd& total, const Eigen::MatrixXd& m, int r, int k) {
    return total(r, k) - own_price(m, r, k);
  };
  out.linear_cost.setZero();
  for (int a = 0; a < L.nj; ++a) {
    const int j = p.subsystem.joints[static_cast<std::size_t>(a)];
    addCoordinatePrices(
        out.linear_cost, N_, inv_dt, [&](int k) { return L.jointPosition(k, a); }, [&](int k) { return L.jointVelocity(k, a); },
        [&](int k) { return jp(M.q, mine.q, j, k); }, [&](int k) { return jp(M.v, mine.v, j, k); },
        [&](int k) { return jp(M.a, mine.a, j, k); });
  }
  // Base: a subsystem with base rows pays M / S_b minus its own prices, so that every local
  // problem sees an equal share of the multipliers on the base (these terms add up to zero over
  // the subsystems at a fixed point; they only balance the consensus duals).
  if (own) {
    const double share = 1.0 / std::max(1, base_row_subsystems_);
    for (int d = 0; d < 6; ++d)
      addCoordinatePrices(
          out.linear_cost, N_, inv_dt, [&](int k) { return L.q(k) + d; }, [&](int k) { return L.v(k) + d; },
          [&](int k) { return share * M.base_q(d, k) - own_price(mine.base_q, d, k); },
          [&](int k) { return share * M.base_v(d, k) - own_price(mine.base_v, d, k); },
          [&](int k) { return share * M.base_a(d, k) - own_price(mine.base_a, d, k); });
    for (int k = 0; k <= N_; ++k) out.linear_cost[L.q(k) + 6] += share * M.base_q(6, k) - own_price(mine.base_q, 6, k);
  }
  // Forces: with the shared correction the own base rows weigh the own forces c_k times, so their
  // multipliers are 1 / c_k of an uncorrected solve's; the own share taken off M is
  // scaled back (at a fixed point the forces then see exactly the sum of the multipliers, M).
  for (int c = 0; c < L.nc; ++c) {
    const int cg = p.subsystem.contacts[static_cast<std::size_t>(c)];
    for (int k = 0; k < N_; ++k)
      for (int d = 0; d < 3; ++d)
        out.linear_cost[L.lambda(k, c) + d] += M.forces(3 * cg + d, k) - out.base_force_scale[k] * own_price(mine.forces, 3 * cg + d, k);
  }
}

void AdmmCore::sumShares() {
  share_sum_.setZero();
  for (const auto& s : shares_)
    if (s.rows() == 6 && s.cols() == N_) share_sum_ += s;
}

void AdmmCore::sharingParameters(int i, ocp::OcpParameters& out) const {
  // Shares: rows_i = s_i + (sum_j s_j - s_i)^prev; target s_i^prev - mean_j s_j^prev - u.
  const ocp::OcpProblem& p = *problems_[static_cast<std::size_t>(i)];
  const ocp::Layout& L = p.layout;
  const SubsystemIterate& it = iterates_[static_cast<std::size_t>(i)];
  const double S = std::max(1, base_row_subsystems_), inv_dt = 1.0 / p.settings.dt;
  out.share_tracking_weight = settings_.share_weight;
  out.linear_cost.setZero();
  if (!hasBaseRows(i)) {
    // No base rows (the arm): its joints pay the mean of the others' prices, w u d(rows)/d(joint)
    // at a fixed point (M: their sum, not averaged over iterations with wrench_sharing).
    const ocp::BaseRowPrices& M = prices_;
    for (int a = 0; a < L.nj; ++a) {
      const int j = p.subsystem.joints[static_cast<std::size_t>(a)];
      addCoordinatePrices(
          out.linear_cost, N_, inv_dt, [&](int k) { return L.jointPosition(k, a); },
          [&](int k) { return L.jointVelocity(k, a); }, [&](int k) { return M.q(j, k) / S; },
          [&](int k) { return M.v(j, k) / S; }, [&](int k) { return M.a(j, k) / S; });
    }
    return;
  }
  const Eigen::MatrixXd& mine_share = shares_[static_cast<std::size_t>(i)];
  if (L.ns != 6 || mine_share.cols() != N_) return;
  out.share_offset = share_sum_ - mine_share;
  out.share_target = mine_share - share_sum_ / S - share_dual_;
  // Base: the S copies of the rows add S w u d(rows)/d(base) to the summed base conditions;
  // each copy takes back (S - 1) / S of its own last base prices.
  const ocp::BaseRowPrices& mine = it.prices;
  if (mine.base_q.cols() != N_ + 1) return;
  // With the shared correction (parameters() set base_force_scale above 1) the own forces count
  // c_k times in the own rows: their conditions take back (c_k - 1) of their own prices (at a
  // fixed point: w u once).
  if (out.base_force_scale[0] > 1.0)
    for (int c = 0; c < L.nc; ++c) {
      const int cg = p.subsystem.contacts[static_cast<std::size_t>(c)];
      for (int k = 0; k < N_; ++k)
        for (int d = 0; d < 3; ++d) out.linear_cost[L.lambda(k, c) + d] -= (out.base_force_scale[k] - 1.0) * mine.forces(3 * cg + d, k);
    }
  const double back = -(S - 1.0) / S;
  for (int d = 0; d < 6; ++d)
    addCoordinatePrices(
        out.linear_cost, N_, inv_dt, [&](int k) { return L.q(k) + d; }, [&](int k) { return L.v(k) + d; },
        [&](int k) { return back * mine.base_q(d, k); }, [&](int k) { return back * mine.base_v(d, k); },
        [&](int k) { return back * mine.base_a(d, k); });
  for (int k = 0; k <= N_; ++k) out.linear_cost[L.q(k) + 6] += back * mine.base_q(6, k);
}

Residuals AdmmCore::update(const std::vector<SubsystemIterate>& iterates) {
  if (static_cast<int>(iterates.size()) != size()) throw std::invalid_argument("AdmmCore::update: wrong number of iterates");
  iterates_ = iterates;
  assemble(settings_.coupling_relaxation);
  const int S = size();
  z_prev_ = z_;
  w_sum_.setZero();
  for (int i = 0; i < S; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    w_sum_ += iterates_[ui].twist + y_[ui];
  }
  z_ = w_sum_ / static_cast<double>(S);
  for (int i = 0; i < S; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    y_[ui] += settings_.dual_step * (iterates_[ui].twist - z_);
  }
  Residuals r;
  if (settings_.wrench_sharing) {
    sumShares();
    share_dual_ += share_sum_ / static_cast<double>(std::max(1, base_row_subsystems_));  // u += mean_j s_j
    r.base_rows = share_sum_.norm();
  }
  double primal2 = 0.0, pair2 = 0.0;
  for (int i = 0; i < S; ++i) {
    primal2 += (iterates_[static_cast<std::size_t>(i)].twist - z_).squaredNorm();
    for (int j = i + 1; j < S; ++j)
      pair2 += (iterates_[static_cast<std::size_t>(i)].twist - iterates_[static_cast<std::size_t>(j)].twist).squaredNorm();
  }
  r.primal = std::sqrt(primal2);
  r.pairwise = std::sqrt(pair2);
  double dual2 = 0.0;
  for (int k = 0; k <= N_; ++k)
    dual2 += std::pow(settings_.rho * consensusScale(settings_.rho_tail_scale, k, N_), 2) * (z_.col(k) - z_prev_.col(k)).squaredNorm();
  r.dual = std::sqrt(static_cast<double>(S) * dual2);
  return r;
}


void AdmmCore::shift() {
  shiftColumns(z_);
  shiftColumns(z_prev_);
  // Duals: node k < N - 1 takes node k + 1's and keeps its unscaled dual rho_{k+1} y. The new last
  // interior node N - 1 keeps the dual it held and the terminal node keeps its own: the terminal
  // node's dual balances the copies' terminal costs (terminal_scale), a worse guess for an interior
  // node than an interior node's dual (docs/distributed.md, "What shift() keeps").
  const double t = settings_.rho_tail_scale;
  for (int k = 0; k + 1 < N_; ++k) {
    const double ratio = consensusScale(t, k + 1, N_) / consensusScale(t, k, N_);  // exactly 1 at t = 1
    for (auto& y : y_) y.col(k) = ratio * y.col(k + 1);
  }
  for (auto& it : iterates_) {
    shiftColumns(it.q);
    shiftColumns(it.v);
    shiftColumns(it.a);
    shiftColumns(it.forces);
    shiftColumns(it.twist);
    shiftColumns(it.x);
    shiftColumns(it.share);
    forEachMatrix(it.prices, [](Eigen::MatrixXd& m) { shiftColumns(m); });
  }
  shiftColumns(joint_q_);
  shiftColumns(joint_v_);
  shiftColumns(joint_a_);
  shiftColumns(forces_);
  forEachMatrix(prices_, [](Eigen::MatrixXd& m) { shiftColumns(m); });
  shiftColumns(share_dual_);
  shiftColumns(share_sum_);
  for (auto& s : shares_) shiftColumns(s);
}

void AdmmCore::shift(const ocp::Reference& next) {
  shift();
  const ocp::OcpProblem& p = *problems_[0];
  const int k = N_ - 1;
  const int ns = next.stanceCount(k);
  const Eigen::Index nc = forces_.rows() / 3;
  double fz_before = 0.0, fz_after = 0.0;
  for (Eigen::Index c = 0; c < nc; ++c) fz_before += forces_(3 * c + 2, k);
  for (Eigen::Index c = 0; c < nc; ++c) {
    auto f = forces_.block<3, 1>(3 * c, k);
    if (!next.stance(c, k)) f.setZero();
    else if (f[2] <= 0.0) f = Eigen::Vector3d(0.0, 0.0, p.total_mass * p.gravity / ns);  // ns >= 1 here
    fz_after += f[2];
  }
  // The repeated interval carried the robot with the old stance set; with the new one the feet in
  // stance share that same vertical load (scaled together), so the guess neither drops a lifted
  // foot's load nor counts a landing foot on top of the others.
  if (fz_before > 0.0 && fz_after > 0.0) forces_.col(k) *= fz_before / fz_after;
  // Each subsystem's own forces of that new interval as handed on: its base rows count their
  // change from the last iterate (share_base_correction), which at this interval is the guess the
  // others see, not the stale repeated value (a lifted foot's old load entered its rows with the
  // wrong sign).
  for (std::size_t i = 0; i < iterates_.size(); ++i) {
    const std::vector<int>& own = problems_[i]->subsystem.contacts;
    for (std::size_t c = 0; c < own.size(); ++c)
      iterates_[i].forces.block<3, 1>(3 * static_cast<Eigen::Index>(c), k) = forces_.block<3, 1>(3 * own[c], k);
  }
}

void printVariables(std::ostream& os, const std::vector<const ocp::OcpProblem*>& problems) {
  for (const auto* p : problems) {
    const ocp::Layout& L = p->layout;
    // The paper's figures: 61 per node for the whole quadruped (nj 12, 4 contacts), 37 for half of
    // it (6 joints, 2 contacts), 31 for the 6-DoF arm (no contact).
    std::string paper = "-";
    if (L.nj == 12 && L.nc == 4) paper = "61 (centralized quadruped)";
    if (L.nj == 6 && L.nc == 2) paper = "37 (half quadruped)";
    if (L.nj == 6 && L.nc == 0) paper = "31 (arm)";
    os << p->robot_name << " / " << p->subsystem.name << ": ";
    L.printPerNode(os);
    os << "; paper: " << paper << '\n';
  }
}

// ---------------------------------------------------------------------------------------------
// Driver
// ---------------------------------------------------------------------------------------------

namespace {
constexpr double kColdShareWeight = 1e6;  // 1 / (row unit)^2: a share of 1e-3 (0.1 N dt) costs 0.5
}  // namespace

AdmmDriver::AdmmDriver(const model::RobotDescription& robot, const std::vector<ocp::Subsystem>& partition,
                       const ocp::OcpSettings& ocp_settings, AdmmSettings settings, const TransportFactory& transport) {
  const int S = static_cast<int>(partition.size());
  const ocp::OcpSettings local = subsystemSettings(ocp_settings, partition, settings);
  std::vector<const ocp::OcpProblem*> ptrs;
  for (const ocp::Subsystem& s : partition) {
    problems_.push_back(std::make_unique<ocp::OcpProblem>(robot, s, local));
    ptrs.push_back(problems_.back().get());
  }
  for (const auto& p : problems_) parameters_.push_back(ocp::makeParameters(*p));
  transport_ = transport ? transport(ptrs) : std::make_unique<InProcessTransport>(ptrs);
  if (!transport_ || transport_->size() != S)
    throw std::invalid_argument("AdmmDriver: the transport does not serve the " + std::to_string(S) + " subsystems");
  iterates_.resize(static_cast<std::size_t>(S));
  core_ = std::make_unique<AdmmCore>(ptrs, std::move(settings));
}

bool AdmmDriver::initialize(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const ocp::Reference& reference) {
  return initialize(q0, v0, reference, staticGuess(*problems_[0], q0, v0, reference));
}

bool AdmmDriver::initialize(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const ocp::Reference& reference,
                            const WholeBodyGuess& guess) {
  transport_->setTick(q0, v0, reference, tick_);
  iteration_ = 0;
  for (int i = 0; i < size(); ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const ocp::OcpProblem& p = *problems_[ui];
    ocp::OcpParameters& par = parameters_[ui];
    par = ocp::makeParameters(p);
    for (std::size_t b = 0; b < p.other_joints.size(); ++b) {
      const auto r = static_cast<Eigen::Index>(b);
      par.other_q.row(r) = guess.q.row(p.other_joints[b]);
      par.other_v.row(r) = guess.v.row(p.other_joints[b]);
      par.other_a.row(r) = guess.a.row(p.other_joints[b]);
    }
    for (std::size_t b = 0; b < p.other_contacts.size(); ++b)
      par.other_forces.middleRows(3 * static_cast<Eigen::Index>(b), 3) = guess.forces.middleRows(3 * p.other_contacts[b], 3);
    // Wrench sharing: the cold plans keep their shares at 0 (others' shares 0 too), i.e. each
    // satisfies the whole robot's base rows with the guess of the others; the shares then start
    // consistent (their sum is 0). With a zero weight the rows would be free in the cold solve.
    par.share_tracking_weight = kColdShareWeight;
    // A copy of the base without rows carries no cost of its own (OcpProblem): in the cold solve
    // it follows the reference twist with the consensus weight, else it would be left anywhere.
    if (!p.base_rows) {
      par.twist_target = reference.base_twist;
      par.twist_weight.setConstant(core_->settings().rho);
    }
    transport_->start(i, Job::Cold, par, -1, iteration_);
  }
  bool ok = true;
  for (int i = 0; i < size(); ++i) {
    ok = transport_->finish(i).accepted && ok;
    takeIterate(i);
  }
  core_->initialize(iterates_);
  return ok;
}

int AdmmDriver::ipoptIterations() const {
  return size() == 1 ? problem(0).settings.max_iter : core_->settings().ipopt_iterations;
}

IterationRecord AdmmDriver::iterate(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const ocp::Reference& reference,
                                    int ipopt_cap) {
  IterationRecord rec;
  const int cap = ipopt_cap > 0 ? ipopt_cap : ipoptIterations();
  transport_->setTick(q0, v0, reference, tick_);
  ++iteration_;
  // All parameters from the previous iterate first (Jacobi order: each solve independent).
  for (int i = 0; i < size(); ++i) core_->parameters(i, parameters_[static_cast<std::size_t>(i)]);
  for (int i = 0; i < size(); ++i) transport_->start(i, Job::Warm, parameters_[static_cast<std::size_t>(i)], cap, iteration_);
  // Every job is finished even if one fails (nothing stays pending); the first failure is thrown
  // after, and then the core is not updated with that iteration.
  std::exception_ptr failure;
  for (int i = 0; i < size(); ++i) {
    try {
      rec.solves.push_back(transport_->finish(i));
    } catch (const TransportError&) {
      if (!failure) failure = std::current_exception();
      rec.solves.emplace_back();
      continue;
    }
    takeIterate(i);
  }
  last_solves_ = rec.solves;
  if (failure) std::rethrow_exception(failure);
  rec.residuals = core_->update(iterates_);
  transport_->publishConsensus(core_->consensus(), core_->duals());
  return rec;
}

std::vector<IterationRecord> AdmmDriver::run(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const ocp::Reference& reference,
                                           int ipopt_cap) {
  std::vector<IterationRecord> out;
  for (int n = 0; n < core_->settings().max_iterations; ++n) {
    out.push_back(iterate(q0, v0, reference, ipopt_cap));
    if (out.back().residuals.primal < core_->settings().epsilon) break;
  }
  return out;
}

void AdmmDriver::takeIterate(int i) {
  const auto ui = static_cast<std::size_t>(i);
  extractIterate(*problems_[ui], transport_->plan(i), iterates_[ui]);
  iterates_[ui].prices = transport_->prices(i);
}

ocp::SolveResult AdmmDriver::restartSubsystem(int i, const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                                              const ocp::Reference& reference) {
  const auto ui = static_cast<std::size_t>(i);
  transport_->abandonPending();
  transport_->setTick(q0, v0, reference, tick_);
  core_->parameters(i, parameters_[ui]);
  transport_->start(i, Job::Cold, parameters_[ui], -1, iteration_);
  const ocp::SolveResult r = transport_->finish(i);
  takeIterate(i);
  return r;
}

std::exception_ptr AdmmDriver::shiftSolvers() {
  last_solves_.clear();
  for (int i = 0; i < size(); ++i) transport_->start(i, Job::Shift, parameters_[static_cast<std::size_t>(i)], -1, 0);
  std::exception_ptr failure;
  for (int i = 0; i < size(); ++i) {
    try {
      transport_->finish(i);
    } catch (const TransportError&) {
      if (!failure) failure = std::current_exception();
    }
  }
  ++tick_;
  iteration_ = 0;
  return failure;
}

void AdmmDriver::shift() {
  const std::exception_ptr failure = shiftSolvers();
  core_->shift();  // the core moves with the tick even if a solver failed to shift
  if (failure) std::rethrow_exception(failure);
}

void AdmmDriver::shift(const ocp::Reference& next) {
  const std::exception_ptr failure = shiftSolvers();
  core_->shift(next);
  if (failure) std::rethrow_exception(failure);
}

void AdmmDriver::mergedState(int k, Eigen::VectorXd& q, Eigen::VectorXd& v) const {
  const model::Model& md = problems_[0]->model;
  q = Eigen::VectorXd::Zero(md.nq);
  v = Eigen::VectorXd::Zero(md.nv);
  Eigen::Vector4d quat = Eigen::Vector4d::Zero();
  for (int i = 0; i < size(); ++i) {
    const SubsystemIterate& it = core_->iterate(i);
    q.head<3>() += it.x.col(k).head<3>();
    Eigen::Vector4d qi = it.x.col(k).segment<4>(3);
    quat += qi / qi.norm();
    v.head<6>() += it.twist.col(k);
  }
  q.head<3>() /= static_cast<double>(size());
  v.head<6>() /= static_cast<double>(size());
  q.segment<4>(3) = quat.normalized();
  // Joints from their owners' latest iterate (not the relaxed trajectories handed to the others).
  for (int i = 0; i < size(); ++i) {
    const ocp::Subsystem& s = problems_[static_cast<std::size_t>(i)]->subsystem;
    const SubsystemIterate& it = core_->iterate(i);
    for (int a = 0; a < s.nj(); ++a) {
      q[7 + s.joints[static_cast<std::size_t>(a)]] = it.q(a, k);
      v[6 + s.joints[static_cast<std::size_t>(a)]] = it.v(a, k);
    }
  }
}

Eigen::VectorXd AdmmDriver::mergedTorques(int k) const {
  const model::Model& md = problems_[0]->model;
  Eigen::VectorXd tau(md.nj);
  for (int i = 0; i < size(); ++i) {
    const ocp::OcpProblem& p = *problems_[static_cast<std::size_t>(i)];
    const Eigen::VectorXd& x = transport_->plan(i);
    for (int a = 0; a < p.layout.nj; ++a) tau[p.subsystem.joints[static_cast<std::size_t>(a)]] = x[p.layout.tau(k, a)];
  }
  return tau;
}

}  // namespace splitmpc::admm
