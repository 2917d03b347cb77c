#include "ocp/packing.hpp"

#include <stdexcept>
#include <string>

namespace splitmpc::ocp {

namespace {

/// Copies matrices to or from a flat buffer, column-major, advancing a cursor.
template <bool Pack>
struct Cursor {
  std::conditional_t<Pack, double*, const double*> p;
  template <typename M>
  void matrix(M& m) {
    const Eigen::Index n = m.size();
    if constexpr (Pack) {
      Eigen::Map<Eigen::VectorXd>(p, n) = Eigen::Map<const Eigen::VectorXd>(m.data(), n);
    } else {
      Eigen::Map<Eigen::VectorXd>(m.data(), n) = Eigen::Map<const Eigen::VectorXd>(p, n);
    }
    p += n;
  }
  void scalar(double& v) {
    if constexpr (Pack) *p = v;
    else v = *p;
    ++p;
  }
};

/// Counts the doubles a Cursor would move (packedParameterSize: the same walk, no buffer).
struct Counter {
  std::int64_t n = 0;
  template <typename M>
  void matrix(const M& m) { n += m.size(); }
  void scalar(double) { ++n; }
};

template <typename P, typename C>
void walkParameters(P& par, C& c) {
  c.matrix(par.other_q);
  c.matrix(par.other_v);
  c.matrix(par.other_a);
  c.matrix(par.other_forces);
  c.matrix(par.twist_target);
  c.matrix(par.twist_weight);
  c.matrix(par.state_target);
  c.matrix(par.state_weight);
  c.matrix(par.base_force_scale);
  c.matrix(par.base_force_reference);
  c.matrix(par.linear_cost);
  c.matrix(par.share_offset);
  c.matrix(par.share_target);
  c.scalar(par.share_tracking_weight);
}

template <typename P, typename C>
void walkPrices(P& pr, C& c) {
  for (auto* m : {&pr.q, &pr.v, &pr.a, &pr.forces, &pr.base_q, &pr.base_v, &pr.base_a}) c.matrix(*m);
}

void checkPrices(const OcpProblem& problem, const BaseRowPrices& pr, const char* who) {
  const int N = problem.layout.N;
  const Eigen::Index nj = problem.model.nj, nf = 3 * static_cast<Eigen::Index>(problem.model.contact_frames.size());
  auto is = [](const Eigen::MatrixXd& m, Eigen::Index r, Eigen::Index c) { return m.rows() == r && m.cols() == c; };
  if (!(is(pr.q, nj, N + 1) && is(pr.v, nj, N + 1) && is(pr.a, nj, N) && is(pr.forces, nf, N) &&
        is(pr.base_q, 7, N + 1) && is(pr.base_v, 6, N + 1) && is(pr.base_a, 6, N)))
    throw std::invalid_argument(std::string(who) + ": the prices' sizes differ from makeBaseRowPrices' for subsystem " +
                                problem.subsystem.name);
}

void requireReferenceSizes(const model::Model& md, int N, const Reference& r, const char* who) {
  const Eigen::Index cols = N + 1;
  bool ok = r.nodes == N && r.base_position.cols() == cols && r.base_orientation.cols() == cols &&
            r.base_twist.cols() == cols && r.posture.rows() == md.nj && r.posture.cols() == cols &&
            r.stance.rows() == static_cast<Eigen::Index>(md.contact_frames.size()) && r.stance.cols() == cols &&
            r.foot_position.size() == md.contact_frames.size() &&
            r.end_effector_position.size() == md.end_effector_frames.size() &&
            r.end_effector_active.size() == md.end_effector_frames.size();
  for (const auto& f : r.foot_position) ok = ok && f.cols() == cols;
  for (const auto& e : r.end_effector_position) ok = ok && e.cols() == cols;
  if (!ok)
    throw std::invalid_argument(std::string(who) + ": the reference's sizes do not match robot " + md.name +
                                " with horizon N = " + std::to_string(N));
}

}  // namespace

std::int64_t packedParameterSize(const OcpProblem& problem) {
  OcpParameters p = makeParameters(problem);
  Counter c;
  walkParameters(p, c);
  return c.n;
}

void packParameters(const OcpProblem& problem, const OcpParameters& parameters, double* out) {
  checkParameters(problem, parameters);
  Cursor<true> c{out};
  walkParameters(const_cast<OcpParameters&>(parameters), c);  // Pack only reads
}

void unpackParameters(const OcpProblem& problem, const double* in, OcpParameters& parameters) {
  checkParameters(problem, parameters);
  Cursor<false> c{in};
  walkParameters(parameters, c);
}

std::int64_t packedPriceSize(const OcpProblem& problem) {
  if (!problem.settings.base_row_prices) return 0;
  BaseRowPrices p = makeBaseRowPrices(problem);
  Counter c;
  walkPrices(p, c);
  return c.n;
}

void packPrices(const OcpProblem& problem, const BaseRowPrices& prices, double* out) {
  checkPrices(problem, prices, "packPrices");
  Cursor<true> c{out};
  walkPrices(const_cast<BaseRowPrices&>(prices), c);  // Pack only reads
}

void unpackPrices(const OcpProblem& problem, const double* in, BaseRowPrices& prices) {
  checkPrices(problem, prices, "unpackPrices");
  Cursor<false> c{in};
  walkPrices(prices, c);
}

std::int64_t packedReferenceSize(const model::Model& md, int N) {
  const std::int64_t cols = N + 1;
  const auto nc = static_cast<std::int64_t>(md.contact_frames.size());
  const auto ne = static_cast<std::int64_t>(md.end_effector_frames.size());
  return cols * (3 + 4 + 6 + md.nj + 3 * nc + 3 * ne) + ne;
}

Reference referenceLike(const model::Model& md, int N) {
  const Eigen::Index cols = N + 1;
  const auto nc = static_cast<Eigen::Index>(md.contact_frames.size());
  Reference r;
  r.nodes = N;
  r.base_position = Eigen::Matrix3Xd::Zero(3, cols);
  r.base_orientation = Eigen::Vector4d(1, 0, 0, 0).replicate(1, cols);
  r.base_twist = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, cols);
  r.posture = Eigen::MatrixXd::Zero(md.nj, cols);
  r.stance = Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(nc, cols, true);
  r.foot_position.assign(static_cast<std::size_t>(nc), Eigen::Matrix3Xd::Zero(3, cols));
  r.end_effector_position.assign(md.end_effector_frames.size(), Eigen::Matrix3Xd::Zero(3, cols));
  r.end_effector_active.assign(md.end_effector_frames.size(), false);
  return r;
}

namespace {
template <bool Pack, typename R>
void walkReference(R& r, Cursor<Pack>& c) {
  c.matrix(r.base_position);
  c.matrix(r.base_orientation);
  c.matrix(r.base_twist);
  c.matrix(r.posture);
  for (auto& f : r.foot_position) c.matrix(f);
  for (auto& e : r.end_effector_position) c.matrix(e);
}
}  // namespace

void packReference(const model::Model& md, int N, const Reference& reference, double* out) {
  requireReferenceSizes(md, N, reference, "packReference");
  Cursor<true> c{out};
  walkReference(const_cast<Reference&>(reference), c);  // Pack only reads
  for (bool a : reference.end_effector_active) *c.p++ = a ? 1.0 : 0.0;
}

void unpackReference(const model::Model& md, int N, const double* in, Reference& reference) {
  requireReferenceSizes(md, N, reference, "unpackReference");
  Cursor<false> c{in};
  walkReference(reference, c);
  for (std::size_t e = 0; e < reference.end_effector_active.size(); ++e) reference.end_effector_active[e] = *c.p++ != 0.0;
}

}  // namespace splitmpc::ocp
