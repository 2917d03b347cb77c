#include "ocp/ocp_nlp.hpp"
#include "ocp/ocp_nlp_hessian.hpp"
#include "ocp/scoped_timer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <unsupported/Eigen/AutoDiff>

#include "model/configuration.hpp"
#include "model/dynamics.hpp"
#include "model/kinematics.hpp"

namespace splitmpc::ocp {

namespace {

constexpr double kInf = 2e19;  // above Ipopt's nlp_upper_bound_inf (1e19): no bound

using model::ReferenceFrame;

/// Rows 1..3 of QL(a): vec(a * b) = vecLeft(a) b for quaternions (w, x, y, z).
Eigen::Matrix<double, 3, 4> vecLeft(const Eigen::Vector4d& a) {
  Eigen::Matrix<double, 3, 4> m;
  m << a[1], a[0], -a[3], a[2],
       a[2], a[3], a[0], -a[1],
       a[3], -a[2], a[1], a[0];
  return m;
}

}  // namespace

OcpNlp::OcpNlp(const OcpProblem& problem) : p_(problem), L_(problem.layout), data_(problem.model) {
  const model::Model& md = p_.model;
  const int N = L_.N;
  n_ = L_.numVariables();
  m_ = L_.numConstraints();
  const int nv = md.nv;
  const int ncontacts = static_cast<int>(md.contact_frames.size());

  x0_ = Eigen::VectorXd::Zero(L_.nx());
  x0_[3] = 1.0;
  par_ = makeParameters(p_);
  lambda_ref_z_ = Eigen::VectorXd::Zero(N);
  start_x_ = Eigen::VectorXd::Zero(n_);
  start_zl_ = Eigen::VectorXd::Zero(n_);
  start_zu_ = Eigen::VectorXd::Zero(n_);
  start_lambda_ = Eigen::VectorXd::Zero(m_);

  qfull_ = Eigen::VectorXd::Zero(md.nq);
  vfull_ = Eigen::VectorXd::Zero(nv);
  afull_ = Eigen::VectorXd::Zero(nv);
  tau_ = Eigen::VectorXd::Zero(nv);
  Dq_ = Eigen::MatrixXd::Zero(nv, nv);
  DqShare_ = Dq_;
  Dv_ = Eigen::MatrixXd::Zero(nv, nv);
  Mn_ = Eigen::MatrixXd::Zero(nv, nv);
  DqBase_ = Eigen::MatrixXd::Zero(nv, 7);
  Jc_.assign(static_cast<std::size_t>(ncontacts), Eigen::MatrixXd::Zero(6, nv));
  J6_ = Eigen::MatrixXd::Zero(6, nv);
  dvdq_ = Eigen::MatrixXd::Zero(6, nv);
  dvdv_ = Eigen::MatrixXd::Zero(6, nv);
  Jpos_.setZero();
  Jquat_.setZero();
  Cq_ = Eigen::MatrixXd::Zero(4, nv);
  Cv_ = Eigen::MatrixXd::Zero(4, nv);
  CqBase_.setZero();
  Jt3_ = Eigen::Matrix3Xd::Zero(3, nv);
  Jraw3_ = Eigen::Matrix3Xd::Zero(3, L_.nq());
  WJ3_ = Eigen::Matrix3Xd::Zero(3, L_.nq());
  Rc_.setIdentity();
  Gc_.setZero();
  contact_local_.assign(static_cast<std::size_t>(ncontacts), -1);
  contact_other_.assign(static_cast<std::size_t>(ncontacts), -1);
  for (int c = 0; c < p_.subsystem.nc(); ++c) contact_local_[static_cast<std::size_t>(p_.subsystem.contacts[static_cast<std::size_t>(c)])] = c;
  for (std::size_t o = 0; o < p_.other_contacts.size(); ++o) contact_other_[static_cast<std::size_t>(p_.other_contacts[o])] = static_cast<int>(o);

  grad_ = Eigen::VectorXd::Zero(n_);
  hdiag_ = Eigen::VectorXd::Zero(n_);
  Hq_.assign(static_cast<std::size_t>(N + 1), Eigen::MatrixXd::Zero(L_.nq(), L_.nq()));

  xl_ = Eigen::VectorXd::Zero(n_);
  xu_ = Eigen::VectorXd::Zero(n_);
  gl_ = Eigen::VectorXd::Zero(m_);
  gu_ = Eigen::VectorXd::Zero(m_);
  scale_x_ = Eigen::VectorXd::Zero(n_);
  scale_grad_ = Eigen::VectorXd::Zero(n_);
  row_scale_ = Eigen::VectorXd::Ones(m_);
  result_.x = Eigen::VectorXd::Zero(n_);
  result_.z_l = Eigen::VectorXd::Zero(n_);
  result_.z_u = Eigen::VectorXd::Zero(n_);
  result_.lambda = Eigen::VectorXd::Zero(m_);
  result_.g = Eigen::VectorXd::Zero(m_);

  // Default reference: nominal standing would need the description; start with an all-stance
  // schedule sized for the model (callers set a real reference before solving).
  ref_.nodes = N;
  ref_.base_position = Eigen::Matrix3Xd::Zero(3, N + 1);
  ref_.base_orientation = Eigen::Vector4d(1, 0, 0, 0).replicate(1, N + 1);
  ref_.base_twist = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, N + 1);
  ref_.posture = Eigen::MatrixXd::Zero(md.nj, N + 1);
  ref_.stance = Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(ncontacts, N + 1, true);
  ref_.foot_position.assign(static_cast<std::size_t>(ncontacts), Eigen::Matrix3Xd::Zero(3, N + 1));
  ref_.end_effector_position.assign(md.end_effector_frames.size(), Eigen::Matrix3Xd::Zero(3, N + 1));
  ref_.end_effector_active.assign(md.end_effector_frames.size(), false);
  setReference(ref_);

  // Structure counts.
  nnz_jac_ = 0;
  forEachJacobianEntry(nullptr, false, [this](int, int, double) { ++nnz_jac_; });
  last_jacobian_ = Eigen::VectorXd::Zero(nnz_jac_);
  last_g_x_ = Eigen::VectorXd::Zero(n_);
  nnz_h_ = 0;
  for (int k = 0; k <= N; ++k) nnz_h_ += L_.nq() * (L_.nq() + 1) / 2 + L_.nv() + (k < N ? L_.nu() : 0);
  if (p_.settings.hessian == HessianMode::Exact) {
    exact_ = std::make_unique<ExactHessian>(*this);
    nnz_h_ = exact_->nonZeros();
  }
}

OcpNlp::~OcpNlp() = default;

// ---------------------------------------------------------------------------------------------
// Inputs
// ---------------------------------------------------------------------------------------------

void OcpNlp::setInitialState(const Eigen::Ref<const Eigen::VectorXd>& x0) {
  if (x0.size() != L_.nx())
    throw std::invalid_argument("OcpNlp::setInitialState: x0 has " + std::to_string(x0.size()) + " entries (expected " +
                                std::to_string(L_.nx()) + ")");
  if (!x0.allFinite()) throw std::invalid_argument("OcpNlp::setInitialState: x0 is not finite");
  x0_ = x0;
  const double nq = x0_.segment<4>(3).norm();
  if (!(nq > 0.0)) throw std::invalid_argument("OcpNlp::setInitialState: zero base quaternion");
  x0_.segment<4>(3) /= nq;
}

void OcpNlp::setReference(const Reference& r) {
  const model::Model& md = p_.model;
  const int cols = L_.N + 1;
  const auto nc = static_cast<Eigen::Index>(md.contact_frames.size());
  const bool ok = r.nodes == L_.N && r.base_position.cols() == cols && r.base_orientation.cols() == cols &&
                  r.base_twist.cols() == cols && r.posture.rows() == md.nj && r.posture.cols() == cols &&
                  r.stance.rows() == nc && r.stance.cols() == cols &&
                  r.foot_position.size() == static_cast<std::size_t>(nc) &&
                  r.end_effector_position.size() == md.end_effector_frames.size() &&
                  r.end_effector_active.size() == md.end_effector_frames.size();
  if (!ok) throw std::invalid_argument("OcpNlp::setReference: sizes do not match the problem (N = " + std::to_string(L_.N) + ")");
  for (const auto& f : r.foot_position)
    if (f.cols() != cols) throw std::invalid_argument("OcpNlp::setReference: foot_position has the wrong size");
  for (const auto& e : r.end_effector_position)
    if (e.cols() != cols) throw std::invalid_argument("OcpNlp::setReference: end_effector_position has the wrong size");
  ref_ = r;
  for (int k = 0; k < L_.N; ++k) {
    const int ns = r.stanceCount(k);
    lambda_ref_z_[k] = ns > 0 ? p_.total_mass * p_.gravity / ns : 0.0;
  }
}

void OcpNlp::setParameters(const OcpParameters& parameters) {
  checkParameters(p_, parameters);
  par_ = parameters;
}

void OcpNlp::setStartingPoint(const Eigen::VectorXd& x, const Eigen::VectorXd& z_l, const Eigen::VectorXd& z_u,
                              const Eigen::VectorXd& lambda, bool with_duals) {
  if (x.size() != n_) throw std::invalid_argument("OcpNlp::setStartingPoint: x has the wrong size");
  start_x_ = x;
  start_duals_ = with_duals;
  if (with_duals) {
    if (z_l.size() != n_ || z_u.size() != n_ || lambda.size() != m_)
      throw std::invalid_argument("OcpNlp::setStartingPoint: multipliers have the wrong size");
    start_zl_ = z_l;
    start_zu_ = z_u;
    start_lambda_ = lambda;
  }
}

// ---------------------------------------------------------------------------------------------
// Node assembly
// ---------------------------------------------------------------------------------------------

void OcpNlp::nodeState(const double* x, int k, Eigen::VectorXd& q, Eigen::VectorXd& v) const {
  const Eigen::Vector4d quat(x[L_.quaternion(k)], x[L_.quaternion(k) + 1], x[L_.quaternion(k) + 2], x[L_.quaternion(k) + 3]);
  for (int i = 0; i < 3; ++i) q[i] = x[L_.basePosition(k) + i];
  q.segment<4>(3) = quat / quat.norm();
  for (int i = 0; i < 6; ++i) v[i] = x[L_.v(k) + i];
  for (int a = 0; a < L_.nj; ++a) {
    const int j = p_.subsystem.joints[static_cast<std::size_t>(a)];
    q[7 + j] = x[L_.jointPosition(k, a)];
    v[6 + j] = x[L_.jointVelocity(k, a)];
  }
  for (std::size_t b = 0; b < p_.other_joints.size(); ++b) {
    const int j = p_.other_joints[b];
    q[7 + j] = par_.other_q(static_cast<Eigen::Index>(b), k);
    v[6 + j] = par_.other_v(static_cast<Eigen::Index>(b), k);
  }
}

void OcpNlp::assemble(const double* x, int k) { nodeState(x, k, qfull_, vfull_); }

void OcpNlp::assembleAcceleration(const double* x, int k) {
  const double inv_dt = 1.0 / p_.settings.dt;
  for (int i = 0; i < 6; ++i) afull_[i] = (x[L_.v(k + 1) + i] - x[L_.v(k) + i]) * inv_dt;
  for (int a = 0; a < L_.nj; ++a) {
    const int j = p_.subsystem.joints[static_cast<std::size_t>(a)];
    afull_[6 + j] = (x[L_.jointVelocity(k + 1, a)] - x[L_.jointVelocity(k, a)]) * inv_dt;
  }
  for (std::size_t b = 0; b < p_.other_joints.size(); ++b)
    afull_[6 + p_.other_joints[b]] = par_.other_a(static_cast<Eigen::Index>(b), k);
}

double OcpNlp::contactForce(const double* x, int k, int c, int d) const {
  const int lc = contact_local_[static_cast<std::size_t>(c)];
  if (lc >= 0) return x[L_.lambda(k, lc) + d];
  return par_.other_forces(3 * contact_other_[static_cast<std::size_t>(c)] + d, k);
}

bool OcpNlp::isTouchdown(int k, int c) const { return k >= 1 && ref_.stance(c, k) && !ref_.stance(c, k - 1); }

void OcpNlp::tangentMap(const double* x, int k, Eigen::Matrix3d& R, Eigen::Matrix<double, 3, 4>& G) const {
  const int o = L_.quaternion(k);
  const Eigen::Vector4d quat(x[o], x[o + 1], x[o + 2], x[o + 3]);
  const double nrm = quat.norm();
  const Eigen::Vector4d n = quat / nrm;
  R = model::quaternionToRotation<double>(n[0], n[1], n[2], n[3]);
  // (2 / |quat|) [0 I3] QL(n)^T: delta_theta = 2 vec(conj(n) * delta_quat) / |quat|.
  G << -n[1], n[0], n[3], -n[2],
       -n[2], -n[3], n[0], n[1],
       -n[3], n[2], -n[1], n[0];
  G *= 2.0 / nrm;
}

// ---------------------------------------------------------------------------------------------
// Constraints
// ---------------------------------------------------------------------------------------------

void OcpNlp::computeConstraints(const double* x, double* g) {
  const model::Model& md = p_.model;
  const double dt = p_.settings.dt, mu = p_.settings.friction_coefficient, kb = p_.settings.baumgarte_gain;
  const int ncontacts = static_cast<int>(md.contact_frames.size());
  for (int k = 0; k < L_.N; ++k) {
    // Dynamics: dt * (rnea(q, v, a) - sum_c J_c^T lambda_c - S tau) on base and owned rows.
    const double share_k = par_.base_force_scale[k];
    assemble(x, k);
    assembleAcceleration(x, k);
    model::rnea(md, data_, qfull_, vfull_, afull_);
    tau_ = data_.tau;
    for (int c = 0; c < ncontacts; ++c) {
      model::frameJacobian(md, data_, md.contact_frames[static_cast<std::size_t>(c)], ReferenceFrame::LOCAL_WORLD_ALIGNED, J6_);
      const Eigen::Vector3d lam(contactForce(x, k, c, 0), contactForce(x, k, c, 1), contactForce(x, k, c, 2));
      tau_.noalias() -= J6_.topRows<3>().transpose() * lam;
      const int lc = contact_local_[static_cast<std::size_t>(c)];
      if (lc >= 0 && share_k != 1.0) {
        // Scaled own force: base rows count (c_k - 1) (lambda - reference) more of it.
        const Eigen::Vector3d extra = (share_k - 1.0) * (lam - par_.base_force_reference.block<3, 1>(3 * lc, k));
        tau_.head<6>().noalias() -= J6_.topLeftCorner<3, 6>().transpose() * extra;
      }
    }
    const int rd = L_.dynamics(k);
    for (int i = 0; i < 6; ++i) g[rd + i] = dt * tau_[i];
    for (int i = 0; i < L_.ns; ++i) g[rd + i] -= x[L_.share(k, i)] + par_.share_offset(i, k);
    for (int a = 0; a < L_.nj; ++a)
      g[rd + 6 + a] = dt * (tau_[6 + p_.subsystem.joints[static_cast<std::size_t>(a)]] - x[L_.tau(k, a)]);

    // Integration: q_{k+1} - q_k (+) v_{k+1} dt (raw quaternion).
    const int ri = L_.integration(k);
    const int qk = L_.q(k), qn = L_.q(k + 1), vn = L_.v(k + 1);
    const Eigen::Vector4d quat(x[qk + 3], x[qk + 4], x[qk + 5], x[qk + 6]);
    const Eigen::Matrix3d R = model::quaternionToRotation<double>(quat[0], quat[1], quat[2], quat[3]);
    const Eigen::Vector3d vl(x[vn], x[vn + 1], x[vn + 2]);
    const Eigen::Vector3d dp = R * vl * dt;
    for (int i = 0; i < 3; ++i) g[ri + i] = x[qn + i] - x[qk + i] - dp[i];
    const Eigen::Vector3d w(x[vn + 3] * dt, x[vn + 4] * dt, x[vn + 5] * dt);
    const Eigen::Vector4d qe = model::quaternionMultiply<double>(quat, model::quaternionExp<double>(w));
    for (int i = 0; i < 4; ++i) g[ri + 3 + i] = x[qn + 3 + i] - qe[i];
    for (int a = 0; a < L_.nj; ++a)
      g[ri + 7 + a] = x[L_.jointPosition(k + 1, a)] - x[L_.jointPosition(k, a)] - dt * x[L_.jointVelocity(k + 1, a)];

    // Friction pyramid.
    for (int c = 0; c < L_.nc; ++c) {
      const int rf = L_.friction(k, c), l = L_.lambda(k, c);
      g[rf + 0] = x[l] - mu * x[l + 2];
      g[rf + 1] = -x[l] - mu * x[l + 2];
      g[rf + 2] = x[l + 1] - mu * x[l + 2];
      g[rf + 3] = -x[l + 1] - mu * x[l + 2];
    }

    // Contact rows of node k + 1: foot velocity + Baumgarte term, foot height above the ground.
    if (L_.nc > 0) {
      assemble(x, k + 1);
      model::forwardKinematics(md, data_, qfull_, vfull_);
      for (int c = 0; c < L_.nc; ++c) {
        const int cf = p_.subsystem.contacts[static_cast<std::size_t>(c)];
        const int frame = md.contact_frames[static_cast<std::size_t>(cf)];
        const model::Vec6<double> vel = model::frameVelocity(md, data_, frame, ReferenceFrame::LOCAL_WORLD_ALIGNED);
        const double h = data_.oMf[static_cast<std::size_t>(frame)].p[2] - md.contact_radius[static_cast<std::size_t>(cf)];
        const int rc = L_.contact(k + 1, c);
        g[rc + 0] = vel[0];
        g[rc + 1] = vel[1];
        g[rc + 2] = vel[2] + kb * h;
        g[rc + 3] = h;
      }
    }
  }
}

void OcpNlp::computeNodeDynamicsDerivatives(const double* x, int k) {
  const model::Model& md = p_.model;
  const double dt = p_.settings.dt;
  const double share_k = par_.base_force_scale[k];
  assemble(x, k);
  assembleAcceleration(x, k);
  model::computeRNEADerivatives(md, data_, qfull_, vfull_, afull_);
  Dq_ = data_.dtau_dq;
  for (std::size_t c = 0; c < md.contact_frames.size(); ++c) {
    const int ci = static_cast<int>(c);
    const Eigen::Vector3d minus_lam(-contactForce(x, k, ci, 0), -contactForce(x, k, ci, 1), -contactForce(x, k, ci, 2));
    model::addJacobianTransposeForceDerivative(md, data_, md.contact_frames[c], minus_lam, Dq_);
    const int lc = contact_local_[c];
    if (lc >= 0 && share_k != 1.0) {
      // d/dq of the scaled own force's extra base-row term (rows 0..5 only).
      const Eigen::Vector3d minus_extra = -(share_k - 1.0) * (-minus_lam - par_.base_force_reference.block<3, 1>(3 * lc, k));
      DqShare_.setZero();
      model::addJacobianTransposeForceDerivative(md, data_, md.contact_frames[c], minus_extra, DqShare_);
      Dq_.topRows<6>() += DqShare_.topRows<6>();
    }
    model::frameJacobian(md, data_, md.contact_frames[c], ReferenceFrame::LOCAL_WORLD_ALIGNED, Jc_[c]);
  }
  Dq_ *= dt;
  Dv_ = dt * data_.dtau_dv - data_.M;
  Mn_ = data_.M;
  Eigen::Matrix3d R;
  Eigen::Matrix<double, 3, 4> G;
  tangentMap(x, k, R, G);
  DqBase_.leftCols<3>().noalias() = Dq_.leftCols<3>() * R.transpose();
  DqBase_.rightCols<4>().noalias() = Dq_.middleCols<3>(3) * G;
}

void OcpNlp::computeNodeIntegrationDerivatives(const double* x, int k) {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 7, 1>>;
  const double dt = p_.settings.dt;
  const int qk = L_.q(k), vn = L_.v(k + 1);
  AD quat[4];
  for (int i = 0; i < 4; ++i) quat[i] = AD(x[qk + 3 + i], 7, i);
  model::Vec3<AD> vl, w;
  for (int i = 0; i < 3; ++i) {
    vl[i] = AD(x[vn + i], 7, 4 + i);
    w[i] = AD(x[vn + 3 + i] * dt, Eigen::Matrix<double, 7, 1>::Unit(4 + i) * dt);
  }
  const model::Mat3<AD> R = model::quaternionToRotation<AD>(quat[0], quat[1], quat[2], quat[3]);
  const model::Vec3<AD> dp = R * vl;
  for (int i = 0; i < 3; ++i) Jpos_.row(i) = dp[i].derivatives().transpose() * dt;
  Eigen::Matrix<AD, 4, 1> q4;
  q4 << quat[0], quat[1], quat[2], quat[3];
  const Eigen::Matrix<AD, 4, 1> qe = model::quaternionMultiply<AD>(q4, model::quaternionExp<AD>(w));
  for (int i = 0; i < 4; ++i) Jquat_.row(i) = qe[i].derivatives().transpose();
}

void OcpNlp::prepareNodeContacts(const double* x, int k) {
  assemble(x, k);
  model::forwardKinematics(p_.model, data_, qfull_, vfull_);
  tangentMap(x, k, Rc_, Gc_);
}

void OcpNlp::computeNodeContactDerivatives(int c_local) {
  const model::Model& md = p_.model;
  const double kb = p_.settings.baumgarte_gain;
  const int cf = p_.subsystem.contacts[static_cast<std::size_t>(c_local)];
  const int frame = md.contact_frames[static_cast<std::size_t>(cf)];
  model::frameVelocityDerivatives(md, data_, frame, dvdq_, dvdv_);
  // dv_dv is the LWA Jacobian, whose linear rows are also d(position)/d(tangent of q).
  Cq_.topRows<3>() = dvdq_.topRows<3>();
  Cq_.row(2) += kb * dvdv_.row(2);
  Cq_.row(3) = dvdv_.row(2);
  Cv_.topRows<3>() = dvdv_.topRows<3>();
  Cv_.row(3).setZero();
  CqBase_.leftCols<3>().noalias() = Cq_.leftCols<3>() * Rc_.transpose();
  CqBase_.rightCols<4>().noalias() = Cq_.middleCols<3>(3) * Gc_;
}

template <typename Emit>
void OcpNlp::forEachJacobianEntry(const double* x, bool compute, Emit&& emit) {
  const double dt = p_.settings.dt, mu = p_.settings.friction_coefficient;
  const auto& joints = p_.subsystem.joints;
  const int nj = L_.nj;
  for (int k = 0; k < L_.N; ++k) {
    // Dynamics rows.
    if (compute) computeNodeDynamicsDerivatives(x, k);
    const double share_k = par_.base_force_scale[k];
    for (int r = 0; r < L_.dynamicsRows(); ++r) {
      const int row = L_.dynamics(k) + r;
      const int i = r < 6 ? r : 6 + joints[static_cast<std::size_t>(r - 6)];
      for (int b = 0; b < 3; ++b) emit(row, L_.basePosition(k) + b, DqBase_(i, b));
      for (int b = 0; b < 4; ++b) emit(row, L_.quaternion(k) + b, DqBase_(i, 3 + b));
      for (int a = 0; a < nj; ++a) {
        const int ja = 6 + joints[static_cast<std::size_t>(a)];
        if (p_.related(i, ja)) emit(row, L_.jointPosition(k, a), Dq_(i, ja));
      }
      for (int b = 0; b < 6; ++b) emit(row, L_.v(k) + b, Dv_(i, b));
      for (int a = 0; a < nj; ++a) {
        const int ja = 6 + joints[static_cast<std::size_t>(a)];
        if (p_.related(i, ja)) emit(row, L_.jointVelocity(k, a), Dv_(i, ja));
      }
      if (r >= 6) emit(row, L_.tau(k, r - 6), -dt);
      else if (L_.ns > 0) emit(row, L_.share(k, r), -1.0);
      for (int c = 0; c < L_.nc; ++c) {
        const auto cf = static_cast<std::size_t>(p_.subsystem.contacts[static_cast<std::size_t>(c)]);
        if (!p_.contact_support[cf][static_cast<std::size_t>(i)]) continue;
        const double share = i < 6 ? share_k : 1.0;  // OcpParameters::base_force_scale
        for (int d = 0; d < 3; ++d) emit(row, L_.lambda(k, c) + d, -dt * share * Jc_[cf](d, i));
      }
      for (int b = 0; b < 6; ++b) emit(row, L_.v(k + 1) + b, Mn_(i, b));
      for (int a = 0; a < nj; ++a) {
        const int ja = 6 + joints[static_cast<std::size_t>(a)];
        if (p_.related(i, ja)) emit(row, L_.jointVelocity(k + 1, a), Mn_(i, ja));
      }
    }
    // Integration rows.
    if (compute) computeNodeIntegrationDerivatives(x, k);
    const int ri = L_.integration(k);
    for (int i = 0; i < 3; ++i) {
      emit(ri + i, L_.basePosition(k) + i, -1.0);
      for (int b = 0; b < 4; ++b) emit(ri + i, L_.quaternion(k) + b, -Jpos_(i, b));
      emit(ri + i, L_.basePosition(k + 1) + i, 1.0);
      for (int b = 0; b < 3; ++b) emit(ri + i, L_.v(k + 1) + b, -Jpos_(i, 4 + b));
    }
    for (int i = 0; i < 4; ++i) {
      for (int b = 0; b < 4; ++b) emit(ri + 3 + i, L_.quaternion(k) + b, -Jquat_(i, b));
      emit(ri + 3 + i, L_.quaternion(k + 1) + i, 1.0);
      for (int b = 0; b < 3; ++b) emit(ri + 3 + i, L_.v(k + 1) + 3 + b, -Jquat_(i, 4 + b));
    }
    for (int a = 0; a < nj; ++a) {
      emit(ri + 7 + a, L_.jointPosition(k, a), -1.0);
      emit(ri + 7 + a, L_.jointPosition(k + 1, a), 1.0);
      emit(ri + 7 + a, L_.jointVelocity(k + 1, a), -dt);
    }
    // Friction rows.
    for (int c = 0; c < L_.nc; ++c) {
      const int rf = L_.friction(k, c), l = L_.lambda(k, c);
      emit(rf + 0, l, 1.0);
      emit(rf + 0, l + 2, -mu);
      emit(rf + 1, l, -1.0);
      emit(rf + 1, l + 2, -mu);
      emit(rf + 2, l + 1, 1.0);
      emit(rf + 2, l + 2, -mu);
      emit(rf + 3, l + 1, -1.0);
      emit(rf + 3, l + 2, -mu);
    }
    // Contact rows of node k + 1.
    if (L_.nc > 0) {
      const int kk = k + 1;
      if (compute) prepareNodeContacts(x, kk);
      for (int c = 0; c < L_.nc; ++c) {
        const auto cf = static_cast<std::size_t>(p_.subsystem.contacts[static_cast<std::size_t>(c)]);
        if (compute) computeNodeContactDerivatives(c);
        for (int rr = 0; rr < 4; ++rr) {
          const int row = L_.contact(kk, c) + rr;
          for (int b = 0; b < 3; ++b) emit(row, L_.basePosition(kk) + b, CqBase_(rr, b));
          for (int b = 0; b < 4; ++b) emit(row, L_.quaternion(kk) + b, CqBase_(rr, 3 + b));
          for (int a = 0; a < nj; ++a) {
            const int ja = 6 + joints[static_cast<std::size_t>(a)];
            if (p_.contact_support[cf][static_cast<std::size_t>(ja)]) emit(row, L_.jointPosition(kk, a), Cq_(rr, ja));
          }
          if (rr == 3) continue;
          for (int b = 0; b < 6; ++b) emit(row, L_.v(kk) + b, Cv_(rr, b));
          for (int a = 0; a < nj; ++a) {
            const int ja = 6 + joints[static_cast<std::size_t>(a)];
            if (p_.contact_support[cf][static_cast<std::size_t>(ja)]) emit(row, L_.jointVelocity(kk, a), Cv_(rr, ja));
          }
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Cost
// ---------------------------------------------------------------------------------------------

void OcpNlp::addPointResidual(int k, const Eigen::Vector3d& r, const Eigen::Vector3d& w, const Eigen::Matrix3Xd& Jt,
                              const Eigen::Matrix3d& R, const Eigen::Matrix<double, 3, 4>& G, bool derivatives,
                              double& f) {
  f += 0.5 * r.dot(w.cwiseProduct(r));
  if (!derivatives) return;
  Jraw3_.leftCols<3>().noalias() = Jt.leftCols<3>() * R.transpose();
  Jraw3_.middleCols<4>(3).noalias() = Jt.middleCols<3>(3) * G;
  for (int a = 0; a < L_.nj; ++a) Jraw3_.col(7 + a) = Jt.col(6 + p_.subsystem.joints[static_cast<std::size_t>(a)]);
  WJ3_.noalias() = w.asDiagonal() * Jraw3_;
  const Eigen::Vector3d wr = w.cwiseProduct(r);
  grad_.segment(L_.q(k), L_.nq()).noalias() += Jraw3_.transpose() * wr;
  Hq_[static_cast<std::size_t>(k)].noalias() += Jraw3_.transpose() * WJ3_;
}

double OcpNlp::computeCost(const double* x, bool derivatives) {
  const model::Model& md = p_.model;
  const CostWeights& W = p_.settings.weights;
  const auto& joints = p_.subsystem.joints;
  if (derivatives) {
    grad_.setZero();
    hdiag_.setZero();
  }
  double f = 0.0;
  for (int k = 0; k <= L_.N; ++k) {
    const double s = k == L_.N ? W.terminal_scale : 1.0;
    const int q0 = L_.q(k), v0 = L_.v(k);
    Eigen::MatrixXd& H = Hq_[static_cast<std::size_t>(k)];
    if (derivatives) H.setZero();
    // q-block term on local index iq of q_k, or a diagonal term elsewhere (iq < 0).
    auto term = [&](int idx, int iq, double r, double w) {
      f += 0.5 * w * r * r;
      if (!derivatives) return;
      grad_[idx] += w * r;
      if (iq >= 0) H(iq, iq) += w;
      else hdiag_[idx] += w;
    };
    for (int i = 0; i < 3; ++i) term(q0 + i, i, x[q0 + i] - ref_.base_position(i, k), s * W.base_position[i]);
    {
      const Eigen::Vector4d qr = ref_.base_orientation.col(k);
      const Eigen::Matrix<double, 3, 4> Lo = vecLeft(Eigen::Vector4d(qr[0], -qr[1], -qr[2], -qr[3]));
      const Eigen::Vector4d quat(x[q0 + 3], x[q0 + 4], x[q0 + 5], x[q0 + 6]);
      const Eigen::Vector3d r = Lo * quat;
      const Eigen::Vector3d w = s * W.base_orientation;
      f += 0.5 * r.dot(w.cwiseProduct(r));
      if (derivatives) {
        grad_.segment<4>(q0 + 3) += Lo.transpose() * w.cwiseProduct(r);
        H.block<4, 4>(3, 3) += Lo.transpose() * w.asDiagonal() * Lo;
      }
    }
    for (int a = 0; a < L_.nj; ++a)
      term(L_.jointPosition(k, a), 7 + a, x[L_.jointPosition(k, a)] - ref_.posture(joints[static_cast<std::size_t>(a)], k),
           s * p_.posture_weight[a]);
    for (int i = 0; i < 6; ++i)
      term(v0 + i, -1, x[v0 + i] - ref_.base_twist(i, k),
           s * (i < 3 ? W.base_linear_velocity[i] : W.base_angular_velocity[i - 3]));
    for (int a = 0; a < L_.nj; ++a) term(L_.jointVelocity(k, a), -1, x[L_.jointVelocity(k, a)], s * W.joint_velocity);
    const double twist_k = par_.twist_weight[k];
    if (twist_k > 0.0)
      for (int i = 0; i < 6; ++i) term(v0 + i, -1, x[v0 + i] - par_.twist_target(i, k), twist_k);
    const double state_k = par_.state_weight[k];
    if (state_k > 0.0)
      for (int i = 0; i < L_.nx(); ++i)
        term(L_.x(k) + i, i < L_.nq() ? i : -1, x[L_.x(k) + i] - par_.state_target(i, k), state_k);
    if (k < L_.N) {
      for (int a = 0; a < L_.nj; ++a) term(L_.tau(k, a), -1, x[L_.tau(k, a)], W.joint_torque);
      for (int r = 0; r < L_.ns; ++r)
        term(L_.share(k, r), -1, x[L_.share(k, r)] - par_.share_target(r, k), par_.share_tracking_weight);
      for (int c = 0; c < L_.nc; ++c) {
        const int cf = p_.subsystem.contacts[static_cast<std::size_t>(c)];
        const bool stance = ref_.stance(cf, k);
        for (int d = 0; d < 3; ++d) {
          const double target = (stance && d == 2) ? lambda_ref_z_[k] : 0.0;
          term(L_.lambda(k, c) + d, -1, x[L_.lambda(k, c) + d] - target, W.contact_force[d]);
        }
      }
    }
    // The linear cost term over the node's variables.
    if (par_.linear_cost.size() == n_) {
      const int o = L_.x(k), len = L_.nodeSize(k);
      f += par_.linear_cost.segment(o, len).dot(Eigen::Map<const Eigen::VectorXd>(x + o, len));
      if (derivatives) grad_.segment(o, len) += par_.linear_cost.segment(o, len);
    }
    // Nonlinear point residuals: swing feet (owned) and tracked end-effectors.
    bool any = false;
    for (int c = 0; c < L_.nc && !any; ++c) any = !ref_.stance(p_.subsystem.contacts[static_cast<std::size_t>(c)], k);
    for (int e : p_.tracked_end_effectors) any = any || ref_.end_effector_active[static_cast<std::size_t>(e)];
    if (!any) continue;
    assemble(x, k);
    model::forwardKinematics(md, data_, qfull_);
    Eigen::Matrix3d R;
    Eigen::Matrix<double, 3, 4> G;
    tangentMap(x, k, R, G);
    auto point = [&](int frame, const Eigen::Vector3d& target, const Eigen::Vector3d& w) {
      const Eigen::Vector3d r = model::updateFramePlacement(md, data_, frame).p - target;
      if (derivatives) {
        model::frameJacobian(md, data_, frame, ReferenceFrame::LOCAL_WORLD_ALIGNED, J6_);
        Jt3_ = J6_.topRows<3>();
      }
      addPointResidual(k, r, w, Jt3_, R, G, derivatives, f);
    };
    forEachPointResidual(ref_, k, s, point);
  }
  return f;
}

void OcpNlp::baseRowPrices(const Eigen::VectorXd& x, const Eigen::Ref<const Eigen::VectorXd>& lambda, BaseRowPrices& out) {
  const model::Model& md = p_.model;
  const double dt = p_.settings.dt;
  out.q.setZero();
  out.v.setZero();
  out.a.setZero();
  out.forces.setZero();
  out.base_q.setZero();
  out.base_v.setZero();
  out.base_a.setZero();
  for (int k = 0; k < L_.N; ++k) {
    const Eigen::Matrix<double, 6, 1> mu = lambda.segment<6>(L_.dynamics(k));
    if (mu.isZero(0.0)) continue;  // free base rows (no contacts) or an idle interval
    computeNodeDynamicsDerivatives(x.data(), k);  // rows g = dt (RNEA - J^T lambda) - dt S tau
    for (int j = 0; j < md.nj; ++j) {
      out.q(j, k) = mu.dot(Dq_.block<6, 1>(0, 6 + j));
      out.v(j, k) = dt * mu.dot(data_.dtau_dv.block<6, 1>(0, 6 + j));
      out.a(j, k) = dt * mu.dot(Mn_.block<6, 1>(0, 6 + j));
    }
    out.base_q.col(k).noalias() = DqBase_.topLeftCorner<6, 7>().transpose() * mu;
    out.base_v.col(k) = dt * data_.dtau_dv.topLeftCorner<6, 6>().transpose() * mu;
    out.base_a.col(k) = dt * Mn_.topLeftCorner<6, 6>().transpose() * mu;
    // d(rows)/d(lambda_c) = -dt J_c^T (linear rows of the LWA Jacobian, base columns).
    for (std::size_t c = 0; c < md.contact_frames.size(); ++c)
      out.forces.block<3, 1>(3 * static_cast<Eigen::Index>(c), k) = -dt * Jc_[c].topLeftCorner<3, 6>() * mu;
  }
}

// ---------------------------------------------------------------------------------------------
// Direct evaluation (tests)
// ---------------------------------------------------------------------------------------------

void OcpNlp::evaluateConstraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  g.resize(m_);
  computeConstraints(x.data(), g.data());
}

double OcpNlp::evaluateObjective(const Eigen::VectorXd& x) { return computeCost(x.data(), false); }

Eigen::MatrixXd OcpNlp::denseJacobian(const Eigen::VectorXd& x) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m_, n_);
  forEachJacobianEntry(x.data(), true, [&J](int r, int c, double v) { J(r, c) += v; });
  return J;
}

void OcpNlp::bounds(Eigen::VectorXd& x_l, Eigen::VectorXd& x_u, Eigen::VectorXd& g_l, Eigen::VectorXd& g_u) const {
  x_l.resize(n_);
  x_u.resize(n_);
  g_l.resize(m_);
  g_u.resize(m_);
  const_cast<OcpNlp*>(this)->get_bounds_info(n_, x_l.data(), x_u.data(), m_, g_l.data(), g_u.data());
}

// ---------------------------------------------------------------------------------------------
// Ipopt::TNLP
// ---------------------------------------------------------------------------------------------

bool OcpNlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                          IndexStyleEnum& index_style) {
  n = n_;
  m = m_;
  nnz_jac_g = nnz_jac_;
  nnz_h_lag = p_.settings.hessian == HessianMode::LimitedMemory ? 0 : nnz_h_;
  index_style = C_STYLE;
  return true;
}

bool OcpNlp::get_bounds_info(Ipopt::Index, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index, Ipopt::Number* g_l,
                             Ipopt::Number* g_u) {
  const model::Model& md = p_.model;
  const auto& joints = p_.subsystem.joints;
  for (int i = 0; i < n_; ++i) {
    x_l[i] = -kInf;
    x_u[i] = kInf;
  }
  for (int i = 0; i < L_.nx(); ++i) x_l[i] = x_u[i] = x0_[i];  // initial state (6h), made a parameter
  for (int k = 0; k <= L_.N; ++k) {
    for (int a = 0; a < L_.nj; ++a) {
      const model::JointLimits& lim = md.limits[static_cast<std::size_t>(joints[static_cast<std::size_t>(a)])];
      if (k > 0) {
        if (lim.positionLimited()) {  // else (continuous joint) no bound: the -kInf/kInf above
          x_l[L_.jointPosition(k, a)] = lim.lower;
          x_u[L_.jointPosition(k, a)] = lim.upper;
        }
        x_l[L_.jointVelocity(k, a)] = -lim.velocity;
        x_u[L_.jointVelocity(k, a)] = lim.velocity;
      }
      if (k < L_.N) {
        x_l[L_.tau(k, a)] = -lim.effort;
        x_u[L_.tau(k, a)] = lim.effort;
      }
    }
    if (k == L_.N) break;
    for (int c = 0; c < L_.nc; ++c) {
      const int cf = p_.subsystem.contacts[static_cast<std::size_t>(c)];
      const int l = L_.lambda(k, c);
      if (ref_.stance(cf, k)) {
        x_l[l + 2] = 0.0;
        x_u[l + 2] = p_.settings.max_normal_force;
      } else {
        for (int d = 0; d < 3; ++d) x_l[l + d] = x_u[l + d] = 0.0;
      }
    }
  }
  for (int k = 0; k < L_.N; ++k) {
    for (int r = 0; r < L_.dynamicsRows(); ++r) g_l[L_.dynamics(k) + r] = g_u[L_.dynamics(k) + r] = 0.0;
    if (!p_.base_rows)
      for (int r = 0; r < 6; ++r) {
        g_l[L_.dynamics(k) + r] = -kInf;
        g_u[L_.dynamics(k) + r] = kInf;
      }
    for (int r = 0; r < L_.integrationRows(); ++r) g_l[L_.integration(k) + r] = g_u[L_.integration(k) + r] = 0.0;
    for (int c = 0; c < L_.nc; ++c) {
      const int cf = p_.subsystem.contacts[static_cast<std::size_t>(c)];
      const bool stance_k = ref_.stance(cf, k);
      for (int r = 0; r < 4; ++r) {
        g_l[L_.friction(k, c) + r] = -kInf;
        g_u[L_.friction(k, c) + r] = stance_k ? 0.0 : kInf;  // swing: lambda = 0, the rows are idle
      }
      const int kk = k + 1;
      const int rc = L_.contact(kk, c);
      if (ref_.stance(cf, kk)) {
        for (int r = 0; r < 3; ++r) g_l[rc + r] = g_u[rc + r] = 0.0;
        // Height equality only at touch-down: later stance heights follow from the Baumgarte
        // velocity rows, and imposing both would make the rows nearly dependent. Not at node 1:
        // there the foot is where the measured state puts it (a foot still a centimetre up at
        // its scheduled touch-down cannot reach the floor in one interval); the Baumgarte row
        // brings it down over the next nodes.
        if (isTouchdown(kk, cf) && kk >= 2) {
          g_l[rc + 3] = g_u[rc + 3] = 0.0;
        } else {
          g_l[rc + 3] = -kInf;
          g_u[rc + 3] = kInf;
        }
      } else {
        for (int r = 0; r < 3; ++r) {
          g_l[rc + r] = -kInf;
          g_u[rc + r] = kInf;
        }
        g_l[rc + 3] = 0.0;  // swing foot above the ground
        g_u[rc + 3] = kInf;
      }
    }
  }
  return true;
}

bool OcpNlp::get_starting_point(Ipopt::Index, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                                Ipopt::Number* z_U, Ipopt::Index, bool init_lambda, Ipopt::Number* lambda) {
  if (init_x) {
    for (int i = 0; i < n_; ++i) x[i] = start_x_[i];
    for (int i = 0; i < L_.nx(); ++i) x[i] = x0_[i];
  }
  if (init_z) {
    for (int i = 0; i < n_; ++i) {
      z_L[i] = start_duals_ ? start_zl_[i] : 0.0;
      z_U[i] = start_duals_ ? start_zu_[i] : 0.0;
    }
  }
  if (init_lambda)
    for (int i = 0; i < m_; ++i) lambda[i] = start_duals_ ? start_lambda_[i] : 0.0;
  return true;
}

bool OcpNlp::get_scaling_parameters(Ipopt::Number& obj_scaling, bool& use_x_scaling, Ipopt::Index, Ipopt::Number*,
                                    bool& use_g_scaling, Ipopt::Index, Ipopt::Number* g_scaling) {
  // The starting point as Ipopt's adapter evaluates it: fixed variables (lower == upper bound,
  // made parameters) at their bound.
  get_bounds_info(n_, xl_.data(), xu_.data(), m_, gl_.data(), gu_.data());
  get_starting_point(n_, true, scale_x_.data(), false, nullptr, nullptr, m_, false, nullptr);
  for (int i = 0; i < n_; ++i)
    if (xl_[i] == xu_[i]) scale_x_[i] = xl_[i];
  obj_scaling = 1.0;
  if (eval_grad_f(n_, scale_x_.data(), true, scale_grad_.data())) {
    double max_grad = 0.0;
    for (int i = 0; i < n_; ++i)
      if (xl_[i] != xu_[i]) max_grad = std::max(max_grad, std::abs(scale_grad_[i]));
    if (max_grad > kScalingMaxGradient) obj_scaling = kScalingMaxGradient / max_grad;
    obj_scaling = std::max(obj_scaling, kScalingMinFactor);
  }
  use_x_scaling = false;
  if (!start_duals_ || jac_rows_.empty()) {  // a cold solve (the first one sizes the structure)
    if (jac_rows_.empty()) {
      jac_rows_.resize(static_cast<std::size_t>(nnz_jac_));
      jac_values_ = Eigen::VectorXd::Zero(nnz_jac_);
      std::vector<Ipopt::Index> cols(static_cast<std::size_t>(nnz_jac_));
      eval_jac_g(n_, nullptr, false, m_, nnz_jac_, jac_rows_.data(), cols.data(), nullptr);
    }
    row_scaling_ = false;
    row_scale_.setZero();
    if (eval_jac_g(n_, scale_x_.data(), true, m_, nnz_jac_, nullptr, nullptr, jac_values_.data())) {
      for (int e = 0; e < nnz_jac_; ++e) {
        double& r = row_scale_[jac_rows_[static_cast<std::size_t>(e)]];
        r = std::max(r, std::abs(jac_values_[e]));
      }
      row_scaling_ = row_scale_.maxCoeff() > kScalingMaxGradient;
    }
    for (int i = 0; i < m_; ++i)
      row_scale_[i] = row_scale_[i] > kScalingMaxGradient ? std::max(kScalingMaxGradient / row_scale_[i], kScalingMinFactor) : 1.0;
  }
  use_g_scaling = row_scaling_;
  if (row_scaling_)
    for (int i = 0; i < m_; ++i) g_scaling[i] = row_scale_[i];
  return true;
}

bool OcpNlp::eval_f(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj_value) {
  ScopedTimer t(eval_seconds_);
  if (new_x) ++x_version_;
  obj_value = computeCost(x, false);
  return std::isfinite(obj_value);
}

bool OcpNlp::eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad_f) {
  ScopedTimer t(eval_seconds_);
  if (new_x) ++x_version_;
  computeCost(x, true);
  hess_version_ = grad_version_ = x_version_;
  for (int i = 0; i < n_; ++i) grad_f[i] = grad_[i];
  return grad_.allFinite();
}

bool OcpNlp::eval_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index, Ipopt::Number* g) {
  ScopedTimer t(eval_seconds_);
  if (new_x) ++x_version_;
  computeConstraints(x, g);
  for (int i = 0; i < n_; ++i) last_g_x_[i] = x[i];
  for (int i = 0; i < m_; ++i)
    if (!std::isfinite(g[i])) return false;
  return true;
}

bool OcpNlp::eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index, Ipopt::Index,
                        Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  ScopedTimer t(eval_seconds_);
  if (new_x) ++x_version_;
  int nz = 0;
  if (values == nullptr) {
    forEachJacobianEntry(nullptr, false, [&](int r, int c, double) {
      iRow[nz] = r;
      jCol[nz] = c;
      ++nz;
    });
    return true;
  }
  // The final convergence test of a capped solve, at the accepted trial point.
  bool at_last_trial = true;
  for (int i = 0; i < n_ && at_last_trial; ++i) at_last_trial = x[i] == last_g_x_[i];
  if (iteration_cap_ > 0 && last_iteration_ == iteration_cap_ - 1 && !restoration_ && have_jacobian_ && at_last_trial) {
    for (int e = 0; e < nnz_jac_; ++e) values[e] = last_jacobian_[e];
    ++jac_reuses_;
    return jacobian_finite_;
  }
  bool finite = true;
  forEachJacobianEntry(x, true, [&](int, int, double v) {
    last_jacobian_[nz] = v;
    values[nz++] = v;
    finite = finite && std::isfinite(v);
  });
  have_jacobian_ = true;
  jacobian_finite_ = finite;
  ++jac_evaluations_;
  return finite;
}

void OcpNlp::setIterationCap(int cap) {
  iteration_cap_ = std::max(cap, 0);
  last_iteration_ = -1;
  restoration_ = false;
  have_jacobian_ = false;
  jac_evaluations_ = jac_reuses_ = 0;
}

bool OcpNlp::intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number, Ipopt::Number,
                                   Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                                   Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                                   Ipopt::IpoptCalculatedQuantities*) {
  if (mode == Ipopt::RestorationPhaseMode) restoration_ = true;
  else last_iteration_ = iter;
  return true;
}

bool OcpNlp::eval_h(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index,
                    const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol,
                    Ipopt::Number* values) {
  if (p_.settings.hessian == HessianMode::LimitedMemory) return false;
  ScopedTimer t(eval_seconds_);
  if (new_x) ++x_version_;
  if (p_.settings.hessian == HessianMode::Exact) {
    if (values == nullptr) {
      exact_->structure(iRow, jCol);
      return true;
    }
    if (hess_version_ != x_version_) {
      computeCost(x, true);  // the Gauss-Newton part (exact for the linear residuals)
      hess_version_ = x_version_;
    }
    return exact_->values(x, obj_factor, lambda, values);  // allocates (exact mode only)
  }
  int nz = 0;
  const int nq = L_.nq();
  if (values == nullptr) {
    for (int k = 0; k <= L_.N; ++k) {
      for (int i = 0; i < nq; ++i)
        for (int j = 0; j <= i; ++j) {
          iRow[nz] = L_.q(k) + i;
          jCol[nz] = L_.q(k) + j;
          ++nz;
        }
      const int rest = L_.nodeSize(k) - nq;
      for (int i = 0; i < rest; ++i) {
        iRow[nz] = jCol[nz] = L_.v(k) + i;
        ++nz;
      }
    }
    return true;
  }
  if (hess_version_ != x_version_) {
    computeCost(x, true);
    hess_version_ = x_version_;
  }
  for (int k = 0; k <= L_.N; ++k) {
    const Eigen::MatrixXd& H = Hq_[static_cast<std::size_t>(k)];
    for (int i = 0; i < nq; ++i)
      for (int j = 0; j <= i; ++j) values[nz++] = obj_factor * H(i, j);
    const int rest = L_.nodeSize(k) - nq;
    for (int i = 0; i < rest; ++i) values[nz++] = obj_factor * hdiag_[L_.v(k) + i];
  }
  return true;
}

void OcpNlp::finalize_solution(Ipopt::SolverReturn status, Ipopt::Index, const Ipopt::Number* x,
                               const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index,
                               const Ipopt::Number* g, const Ipopt::Number* lambda, Ipopt::Number obj_value,
                               const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  iteration_cap_ = 0;  // evaluations after the solve (tests, prices) are computed
  Result& r = result_;
  r.status = status;
  r.objective = obj_value;
  bool finite = std::isfinite(obj_value);
  for (int i = 0; i < n_; ++i) {
    r.x[i] = x[i];
    r.z_l[i] = z_L[i];
    r.z_u[i] = z_U[i];
    finite = finite && std::isfinite(x[i]) && std::isfinite(z_L[i]) && std::isfinite(z_U[i]);
  }
  for (int i = 0; i < m_; ++i) {
    r.g[i] = g[i];
    r.lambda[i] = lambda[i];
    finite = finite && std::isfinite(g[i]) && std::isfinite(lambda[i]);
  }
  r.finite = finite;
  get_bounds_info(n_, xl_.data(), xu_.data(), m_, gl_.data(), gu_.data());
  double viol = 0.0;
  for (int i = 0; i < n_; ++i) viol = std::max({viol, xl_[i] - x[i], x[i] - xu_[i]});
  for (int i = 0; i < m_; ++i) viol = std::max({viol, gl_[i] - g[i], g[i] - gu_[i]});
  r.max_violation = finite ? viol : std::numeric_limits<double>::infinity();
}

}  // namespace splitmpc::ocp
