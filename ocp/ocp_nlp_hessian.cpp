// The exact Lagrangian Hessian of OcpNlp (hessian: exact); see ocp_nlp_hessian.hpp for the method.
// Every gradient below is the analytical gradient of the Jacobian code in ocp_nlp.cpp (same
// formulas, contracted with the multipliers), evaluated on AutoDiffScalar so that its derivative
// with respect to the seeded raw variables is the Hessian block.
#include "ocp/ocp_nlp_hessian.hpp"

#include <algorithm>
#include <cmath>

#include "model/configuration.hpp"
#include "model/dynamics.hpp"
#include "model/kinematics.hpp"

namespace splitmpc::ocp {

namespace {

using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
using ADVec = Eigen::Matrix<AD, Eigen::Dynamic, 1>;
using model::ReferenceFrame;

// Eigen's AutoDiffScalar with dynamic derivative vectors treats an empty vector as "constant",
// but a sum whose right operand is an expression with an empty vector takes that operand's size
// and drops the derivatives of the left one. Every accumulation below therefore goes through
// addScaled, and every constant is created with a zero vector of the seed count (constant()).

/// acc += w a, keeping the derivatives of both whatever their sizes (empty = constant).
void addScaled(AD& acc, const AD& a, double w) {
  acc.value() += w * a.value();
  if (a.derivatives().size() == 0) return;
  if (acc.derivatives().size() == 0) acc.derivatives() = w * a.derivatives();
  else acc.derivatives() += w * a.derivatives();
}

/// acc += a b (product rule), robust to empty derivative vectors.
void addProduct(AD& acc, const AD& a, const AD& b) {
  const double av = a.value(), bv = b.value();
  acc.value() += av * bv;
  const auto d = std::max(acc.derivatives().size(), std::max(a.derivatives().size(), b.derivatives().size()));
  if (d == 0) return;
  if (acc.derivatives().size() == 0) acc.derivatives().setZero(d);
  if (a.derivatives().size() > 0) acc.derivatives() += bv * a.derivatives();
  if (b.derivatives().size() > 0) acc.derivatives() += av * b.derivatives();
}

AD constant(double value, Eigen::Index seeds) { return AD(value, Eigen::VectorXd::Zero(seeds)); }

/// The normalized quaternion n = quat / |quat| of a raw quaternion, R(n) (base -> world) and the
/// raw-quaternion tangent map G = (2 / |quat|) [0 I3] QL(n)^T (3 x 4) of ocp_nlp.hpp.
struct RawBase {
  Eigen::Matrix<AD, 4, 1> n;
  model::Mat3<AD> R;
  Eigen::Matrix<AD, 3, 4> G;
};

RawBase rawBase(const AD& w, const AD& x, const AD& y, const AD& z) {
  using std::sqrt;
  RawBase b;
  const AD norm2 = w * w + x * x + y * y + z * z;
  const AD norm = sqrt(norm2);
  b.n << w / norm, x / norm, y / norm, z / norm;
  b.R = model::quaternionToRotation<AD>(b.n[0], b.n[1], b.n[2], b.n[3]);
  const AD s = 2.0 / norm;
  b.G << -b.n[1], b.n[0], b.n[3], -b.n[2],
         -b.n[2], -b.n[3], b.n[0], b.n[1],
         -b.n[3], b.n[2], -b.n[1], b.n[0];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) b.G(i, j) = AD(b.G(i, j) * s);
  return b;
}

/// Gradient with respect to the raw local state [q_k (nq: position, raw quaternion, owned
/// joints), v_k (nv: base, owned joints)] from the gradients along the tangent of q (g_theta, full
/// nv) and along v (g_v, full nv): d/dp = R g_lin, d/dquat = G^T g_ang, joints unchanged.
void rawStateGradient(const RawBase& b, const ADVec& g_theta, const ADVec& g_v, const std::vector<int>& joints,
                      int nq, ADVec& out) {
  for (int i = 0; i < 3; ++i) {
    AD s = AD(0.0);
    for (int j = 0; j < 3; ++j) addProduct(s, b.R(i, j), g_theta[j]);
    out[i] = s;
  }
  for (int i = 0; i < 4; ++i) {
    AD s = AD(0.0);
    for (int j = 0; j < 3; ++j) addProduct(s, b.G(j, i), g_theta[3 + j]);
    out[3 + i] = s;
  }
  const int nj = static_cast<int>(joints.size());
  for (int a = 0; a < nj; ++a) out[7 + a] = g_theta[6 + joints[static_cast<std::size_t>(a)]];
  for (int i = 0; i < 6; ++i) out[nq + i] = g_v[i];
  for (int a = 0; a < nj; ++a) out[nq + 6 + a] = g_v[6 + joints[static_cast<std::size_t>(a)]];
}

/// H = sym(d g / d z) (d x d) from a gradient on AD seeded on z (d variables).
void symmetricJacobian(const ADVec& g, Eigen::MatrixXd& H) {
  const auto d = g.size();
  H.setZero(d, d);
  for (Eigen::Index i = 0; i < d; ++i)
    if (g[i].derivatives().size() == d) H.row(i) = g[i].derivatives().transpose();
  H = 0.5 * (H + H.transpose()).eval();
}

}  // namespace

OcpNlp::ExactHessian::ExactHessian(OcpNlp& nlp)
    : nlp_(nlp), p_(nlp.p_), L_(nlp.L_), ad_interval_(nlp.p_.model), ad_node_(nlp.p_.model), nz_(nlp.L_.nx() + nlp.L_.nv() + 3 * nlp.L_.nc) {
  Hz_.assign(static_cast<std::size_t>(L_.N), Eigen::MatrixXd::Zero(nz_, nz_));
  Hx_.assign(static_cast<std::size_t>(L_.N + 1), Eigen::MatrixXd::Zero(L_.nx(), L_.nx()));
  nnz_ = 0;
  forEachEntry(false, 0.0, [this](int, int, double) { ++nnz_; });
}

OcpNlp::ExactHessian::Class OcpNlp::ExactHessian::xClass(int i) const {
  const int nq = L_.nq();
  const int iv = i < nq ? i - 7 : i - nq - 6;  // owned joint, or < 0 for a base variable
  if ((i < nq && i < 7) || (i >= nq && i - nq < 6)) return Class{Class::Base, 0};
  return Class{Class::Joint, 6 + p_.subsystem.joints[static_cast<std::size_t>(iv)]};
}

bool OcpNlp::ExactHessian::coupled(const Class& a, const Class& b) const {
  if (a.kind == Class::Base || b.kind == Class::Base) return true;
  if (a.kind == Class::Joint && b.kind == Class::Joint) return p_.related(a.index, b.index);
  if (a.kind == Class::Force && b.kind == Class::Joint)
    return p_.contact_support[static_cast<std::size_t>(a.index)][static_cast<std::size_t>(b.index)];
  if (a.kind == Class::Joint && b.kind == Class::Force)
    return p_.contact_support[static_cast<std::size_t>(b.index)][static_cast<std::size_t>(a.index)];
  return false;  // two contact forces: the Lagrangian is linear in each
}

template <typename Emit>
void OcpNlp::ExactHessian::forEachEntry(bool compute, double obj_factor, Emit&& emit) {
  const int nq = L_.nq(), nv = L_.nv(), nx = L_.nx(), N = L_.N;
  for (int k = 0; k <= N; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const int x0 = L_.x(k);
    // x_k block: cost (Gauss-Newton + point curvature), contact rows of node k, dynamics of
    // interval k (q_k, v_k), integration of interval k (quat_k) and k - 1 (v_k base).
    for (int i = 0; i < nx; ++i) {
      const Class ci = xClass(i);
      for (int j = 0; j <= i; ++j) {
        if (!coupled(ci, xClass(j))) continue;
        double val = 0.0;
        if (compute) {
          if (i < nq) val = obj_factor * nlp_.Hq_[ku](i, j);
          else if (i == j) val = obj_factor * nlp_.hdiag_[x0 + i];
          val += Hx_[ku](i, j);
          if (k < N) val += Hz_[ku](i, j);
          if (k > 0 && j >= nq) val += Hz_[ku - 1](nx + i - nq, nx + j - nq);
        }
        emit(x0 + i, x0 + j, val);
      }
    }
    if (k == N) break;
    // u_k: the cost's diagonal (torques and forces enter the rows linearly).
    for (int i = 0; i < L_.nu(); ++i)
      emit(L_.u(k) + i, L_.u(k) + i, compute ? obj_factor * nlp_.hdiag_[L_.u(k) + i] : 0.0);
    // (lambda_k, q_k): J_c(q_k)^T lambda_c of the dynamics rows.
    for (int i = 0; i < 3 * L_.nc; ++i) {
      const Class ci{Class::Force, p_.subsystem.contacts[static_cast<std::size_t>(i / 3)]};
      for (int j = 0; j < nq; ++j)
        if (coupled(ci, xClass(j))) emit(L_.lambda(k, 0) + i, L_.q(k) + j, compute ? Hz_[ku](nx + nv + i, j) : 0.0);
    }
    // (v_{k+1}, q_k): M(q_k) a_k of the dynamics rows, R(quat_k) v_{k+1} and quat_k * exp(omega dt).
    for (int i = 0; i < nv; ++i) {
      const Class ci = xClass(nq + i);
      for (int j = 0; j < nq; ++j)
        if (coupled(ci, xClass(j))) emit(L_.v(k + 1) + i, L_.q(k) + j, compute ? Hz_[ku](nx + i, j) : 0.0);
    }
  }
}

void OcpNlp::ExactHessian::structure(int* iRow, int* jCol) {
  int nz = 0;
  forEachEntry(false, 0.0, [&](int r, int c, double) {
    iRow[nz] = r;
    jCol[nz] = c;
    ++nz;
  });
}

bool OcpNlp::ExactHessian::values(const double* x, double obj_factor, const double* lambda, double* values) {
  for (int k = 0; k < L_.N; ++k) {
    intervalDynamics(x, lambda, k);
    intervalIntegration(x, lambda, k);
  }
  for (int k = 0; k <= L_.N; ++k) node(x, obj_factor, lambda, k);
  int nz = 0;
  bool finite = true;
  forEachEntry(true, obj_factor, [&](int, int, double v) {
    values[nz++] = v;
    finite = finite && std::isfinite(v);
  });
  return finite;
}

// Dynamics rows of interval k: phi = mu^T (rnea(q_k, v_k, a_k) - sum_c J_c(q_k)^T lambda_c) with
// mu = dt * (row multipliers) on the base and owned-joint rows (the torque term is linear).
// Gradient: tangent of q: (dtau_dq + d(-J^T lambda)/dq)^T mu; v_k: dtau_dv^T mu - M mu / dt;
// v_{k+1}: M mu / dt; owned lambda_c: -J_c mu (linear rows of the LWA Jacobian).
void OcpNlp::ExactHessian::intervalDynamics(const double* x, const double* lambda, int k) {
  const model::Model& md = p_.model;
  const auto& joints = p_.subsystem.joints;
  const OcpParameters& par = nlp_.par_;
  const double dt = p_.settings.dt;
  const double share_k = par.base_force_scale[k];  // OcpParameters::base_force_scale
  const int nq = L_.nq(), nv = L_.nv(), nx = L_.nx(), nj = L_.nj;
  ADVec z(nz_);
  for (int i = 0; i < nz_; ++i) {
    const int g = i < nx ? L_.x(k) + i : (i < nx + nv ? L_.v(k + 1) + (i - nx) : L_.lambda(k, 0) + (i - nx - nv));
    z[i] = AD(x[g], nz_, i);
  }
  const RawBase b = rawBase(z[3], z[4], z[5], z[6]);
  ADVec q(md.nq), v(md.nv), a(md.nv);
  for (int i = 0; i < 3; ++i) q[i] = z[i];
  for (int i = 0; i < 4; ++i) q[3 + i] = b.n[i];
  for (int i = 0; i < 6; ++i) {
    v[i] = z[nq + i];
    a[i] = AD((z[nx + i] - z[nq + i]) / dt);
  }
  for (int o = 0; o < nj; ++o) {
    const int j = joints[static_cast<std::size_t>(o)];
    q[7 + j] = z[7 + o];
    v[6 + j] = z[nq + 6 + o];
    a[6 + j] = AD((z[nx + 6 + o] - z[nq + 6 + o]) / dt);
  }
  for (std::size_t o = 0; o < p_.other_joints.size(); ++o) {
    const int j = p_.other_joints[o];
    const auto oi = static_cast<Eigen::Index>(o);
    q[7 + j] = constant(par.other_q(oi, k), nz_);
    v[6 + j] = constant(par.other_v(oi, k), nz_);
    a[6 + j] = constant(par.other_a(oi, k), nz_);
  }
  model::computeRNEADerivatives(md, ad_interval_, q, v, a);
  model::MatrixX<AD> Dq = ad_interval_.dtau_dq;
  for (std::size_t c = 0; c < md.contact_frames.size(); ++c) {
    const int lc = nlp_.contact_local_[c];
    model::Vec3<AD> minus_lam;
    for (int d = 0; d < 3; ++d)
      minus_lam[d] = lc >= 0 ? AD(-z[nx + nv + 3 * lc + d])
                             : constant(-par.other_forces(3 * nlp_.contact_other_[c] + d, k), nz_);
    model::addJacobianTransposeForceDerivative(md, ad_interval_, md.contact_frames[c], minus_lam, Dq);
    if (lc >= 0 && share_k != 1.0) {
      // Scaled own force (OcpParameters::base_force_scale): base rows also carry
      // -J^T (c_k - 1) (lambda - reference).
      model::Vec3<AD> minus_extra;
      for (int d = 0; d < 3; ++d)
        minus_extra[d] = (minus_lam[d] + constant(par.base_force_reference(3 * lc + d, k), nz_)) * (share_k - 1.0);
      model::MatrixX<AD> extra = model::MatrixX<AD>::Constant(md.nv, md.nv, constant(0.0, nz_));
      model::addJacobianTransposeForceDerivative(md, ad_interval_, md.contact_frames[c], minus_extra, extra);
      for (int r = 0; r < 6; ++r)
        for (int i = 0; i < md.nv; ++i) Dq(r, i) += extra(r, i);
    }
  }
  Eigen::VectorXd mu = Eigen::VectorXd::Zero(md.nv);
  const int rd = L_.dynamics(k);
  for (int i = 0; i < 6; ++i) mu[i] = dt * lambda[rd + i];
  for (int o = 0; o < nj; ++o) mu[6 + joints[static_cast<std::size_t>(o)]] = dt * lambda[rd + 6 + o];

  ADVec g_theta(md.nv), g_v(md.nv), m_mu(md.nv);
  for (int i = 0; i < md.nv; ++i) {
    AD sq = constant(0.0, nz_), sv = constant(0.0, nz_), sm = constant(0.0, nz_);
    for (int r = 0; r < md.nv; ++r) {
      if (mu[r] == 0.0) continue;
      addScaled(sq, Dq(r, i), mu[r]);
      addScaled(sv, ad_interval_.dtau_dv(r, i), mu[r]);
      addScaled(sm, ad_interval_.M(r, i), mu[r] / dt);  // M symmetric: (M mu)_i / dt
    }
    g_theta[i] = sq;
    m_mu[i] = sm;
    addScaled(sv, sm, -1.0);
    g_v[i] = sv;
  }
  ADVec grad(nz_);
  rawStateGradient(b, g_theta, g_v, joints, nq, grad);
  for (int i = 0; i < 6; ++i) grad[nx + i] = m_mu[i];
  for (int o = 0; o < nj; ++o) grad[nx + 6 + o] = m_mu[6 + joints[static_cast<std::size_t>(o)]];
  model::Matrix6X<AD> J6(6, md.nv);
  for (int lc = 0; lc < L_.nc; ++lc) {
    const int cf = p_.subsystem.contacts[static_cast<std::size_t>(lc)];
    model::frameJacobian(md, ad_interval_, md.contact_frames[static_cast<std::size_t>(cf)], ReferenceFrame::LOCAL_WORLD_ALIGNED, J6);
    for (int d = 0; d < 3; ++d) {
      AD s = constant(0.0, nz_);
      for (int i = 0; i < md.nv; ++i)
        if (mu[i] != 0.0) addScaled(s, J6(d, i), -mu[i] * (i < 6 ? share_k : 1.0));
      grad[nx + nv + 3 * lc + d] = s;
    }
  }
  symmetricJacobian(grad, Hz_[static_cast<std::size_t>(k)]);
}

// Integration rows of interval k: phi = -lambda_p^T R(quat_k) v_lin,{k+1} dt - lambda_quat^T
// (quat_k * exp(omega_{k+1} dt)) on the raw quaternion, as eval_g (the other terms are linear).
// Ten variables [quat_k, v_lin,{k+1}, omega_{k+1}]: nested second-order forward mode.
void OcpNlp::ExactHessian::intervalIntegration(const double* x, const double* lambda, int k) {
  constexpr int D = 10;
  using In = Eigen::AutoDiffScalar<Eigen::Matrix<double, D, 1>>;
  using Out = Eigen::AutoDiffScalar<Eigen::Matrix<In, D, 1>>;
  const double dt = p_.settings.dt;
  const int nx = L_.nx();
  int index[D], local[D];
  for (int i = 0; i < 4; ++i) {
    index[i] = L_.quaternion(k) + i;
    local[i] = 3 + i;
  }
  for (int i = 0; i < 6; ++i) {
    index[4 + i] = L_.v(k + 1) + i;
    local[4 + i] = nx + i;
  }
  Out y[D];
  for (int i = 0; i < D; ++i) y[i] = Out(In(x[index[i]], D, i), D, i);
  const model::Mat3<Out> R = model::quaternionToRotation<Out>(y[0], y[1], y[2], y[3]);
  const int ri = L_.integration(k);
  Out phi = Out(0.0);
  for (int i = 0; i < 3; ++i) {
    Out dp = Out(0.0);
    for (int j = 0; j < 3; ++j) dp += R(i, j) * y[4 + j];
    phi -= Out(lambda[ri + i] * dt) * dp;
  }
  model::Vec3<Out> w;
  for (int i = 0; i < 3; ++i) w[i] = y[7 + i] * Out(dt);
  Eigen::Matrix<Out, 4, 1> quat;
  quat << y[0], y[1], y[2], y[3];
  const Eigen::Matrix<Out, 4, 1> qe = model::quaternionMultiply<Out>(quat, model::quaternionExp<Out>(w));
  for (int i = 0; i < 4; ++i) phi -= Out(lambda[ri + 3 + i]) * qe[i];
  Eigen::MatrixXd& H = Hz_[static_cast<std::size_t>(k)];
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j) H(local[i], local[j]) += phi.derivatives()[i].derivatives()[j];
}

// Node k: contact rows of node k (k >= 1; owned contacts: foot velocity + Baumgarte term, height)
// and the curvature of the cost's point residuals, sum_i c_i r_i(q_k) with c = obj_factor w r
// (constant), whose Hessian is the part of d2(0.5 w |r|^2) the Gauss-Newton term leaves out.
void OcpNlp::ExactHessian::node(const double* x, double obj_factor, const double* lambda, int k) {
  const model::Model& md = p_.model;
  const auto& joints = p_.subsystem.joints;
  const OcpParameters& par = nlp_.par_;
  const Reference& ref = nlp_.ref_;
  const CostWeights& W = p_.settings.weights;
  const int nq = L_.nq(), nx = L_.nx(), nj = L_.nj;
  Eigen::MatrixXd& H = Hx_[static_cast<std::size_t>(k)];
  H.setZero();
  const bool contacts = k >= 1 && L_.nc > 0;
  bool points = false;
  for (int c = 0; c < L_.nc; ++c) points = points || !ref.stance(p_.subsystem.contacts[static_cast<std::size_t>(c)], k);
  for (int e : p_.tracked_end_effectors) points = points || ref.end_effector_active[static_cast<std::size_t>(e)];
  if (!contacts && !points) return;

  ADVec z(nx);
  for (int i = 0; i < nx; ++i) z[i] = AD(x[L_.x(k) + i], nx, i);
  const RawBase b = rawBase(z[3], z[4], z[5], z[6]);
  ADVec q(md.nq), v(md.nv);
  for (int i = 0; i < 3; ++i) q[i] = z[i];
  for (int i = 0; i < 4; ++i) q[3 + i] = b.n[i];
  for (int i = 0; i < 6; ++i) v[i] = z[nq + i];
  for (int o = 0; o < nj; ++o) {
    const int j = joints[static_cast<std::size_t>(o)];
    q[7 + j] = z[7 + o];
    v[6 + j] = z[nq + 6 + o];
  }
  for (std::size_t o = 0; o < p_.other_joints.size(); ++o) {
    const int j = p_.other_joints[o];
    q[7 + j] = constant(par.other_q(static_cast<Eigen::Index>(o), k), nx);
    v[6 + j] = constant(par.other_v(static_cast<Eigen::Index>(o), k), nx);
  }
  model::forwardKinematics(md, ad_node_, q, v);
  ADVec g_theta = ADVec::Constant(md.nv, constant(0.0, nx)), g_v = ADVec::Constant(md.nv, constant(0.0, nx));
  model::Matrix6X<AD> dq(6, md.nv), dv(6, md.nv);
  if (contacts) {
    const double kb = p_.settings.baumgarte_gain;
    for (int lc = 0; lc < L_.nc; ++lc) {
      const int cf = p_.subsystem.contacts[static_cast<std::size_t>(lc)];
      model::frameVelocityDerivatives(md, ad_node_, md.contact_frames[static_cast<std::size_t>(cf)], dq, dv);
      const int rc = L_.contact(k, lc);
      const double l0 = lambda[rc], l1 = lambda[rc + 1], l2 = lambda[rc + 2], l3 = lambda[rc + 3];
      for (int i = 0; i < md.nv; ++i) {
        addScaled(g_theta[i], dq(0, i), l0);
        addScaled(g_theta[i], dq(1, i), l1);
        addScaled(g_theta[i], dq(2, i), l2);
        addScaled(g_theta[i], dv(2, i), kb * l2 + l3);
        addScaled(g_v[i], dv(0, i), l0);
        addScaled(g_v[i], dv(1, i), l1);
        addScaled(g_v[i], dv(2, i), l2);
      }
    }
  }
  if (points) {
    const double s = k == L_.N ? W.terminal_scale : 1.0;
    auto point = [&](int frame, const Eigen::Vector3d& target, const Eigen::Vector3d& w) {
      model::frameJacobian(md, ad_node_, frame, ReferenceFrame::LOCAL_WORLD_ALIGNED, dq);  // updates oMf[frame]
      const model::Vec3<AD>& p = ad_node_.oMf[static_cast<std::size_t>(frame)].p;
      for (int d = 0; d < 3; ++d) {
        const double c = obj_factor * w[d] * (p[d].value() - target[d]);
        for (int i = 0; i < md.nv; ++i) addScaled(g_theta[i], dq(d, i), c);
      }
    };
    nlp_.forEachPointResidual(ref, k, s, point);
  }
  ADVec grad(nx);
  rawStateGradient(b, g_theta, g_v, joints, nq, grad);
  symmetricJacobian(grad, H);
}

}  // namespace splitmpc::ocp
