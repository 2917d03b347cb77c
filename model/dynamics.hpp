#pragma once
// Inverse dynamics (RNEA), mass matrix (CRBA), nonlinear effects, gravity and their exact
// derivatives, for the floating-base tree of model.hpp, in the inverse-dynamics form
//     tau = M(q) a + b(q, v)         (tau, a, b: nv; M: nv x nv)
// where tau = [base wrench (force N; torque Nm), base frame; joint torques Nm, YAML order],
// a = dv/dt in the coordinates of v (base part: derivative of the base-frame twist).
// Algorithms run in world Pluecker coordinates; the derivatives are the recursive analytical
// derivatives of RNEA (Carpentier & Mansard, RSS 2018), derived and written here from the math.
// Derivatives with respect to q are taken along the tangent of configuration.hpp (base: right
// perturbation in the base frame, the same v-sized vector as integrate).
// Templated on the scalar type of the Data; nothing allocates.

#include <Eigen/Core>

#include "model/kinematics.hpp"
#include "model/model.hpp"
#include "model/spatial.hpp"

namespace splitmpc::model {

namespace detail {

/// RNEA with optional zero velocity/acceleration (has_v/has_a false: v or a treated as zero and
/// the corresponding argument ignored). Writes data.oMi, J, v, a, oI, f and returns data.tau.
template <typename S, typename Dq, typename Dv, typename Da>
const VectorX<S>& rneaImpl(const Model& model, DataTpl<S>& data, const Eigen::MatrixBase<Dq>& q,
                           const Eigen::MatrixBase<Dv>& v, bool has_v, const Eigen::MatrixBase<Da>& a,
                           bool has_a) {
  for (int i = 0; i < model.nbodies; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    kinematicsStep(model, data, i, q);
    if (i == 0) {
      data.v[0] = has_v ? data.oMi[0].actMotion(v.template head<6>()) : Vec6<S>::Zero();
      data.a[0] = data.a_root;
      if (has_a) data.a[0] += data.oMi[0].actMotion(a.template head<6>());
    } else {
      const auto pu = static_cast<std::size_t>(model.parent[iu]);
      const int k = model.idx_v[iu];
      const Vec6<S> s = data.J.col(k);
      data.a[iu] = data.a[pu];
      if (has_v) {
        data.v[iu] = data.v[pu] + s * v[k];
        data.a[iu] += crossMotion<S>(data.v[iu], s) * v[k];
      } else {
        data.v[iu].setZero();
      }
      if (has_a) data.a[iu] += s * a[k];
    }
    data.oI[iu] = worldInertia<S>(data.oMi[iu], data.mass[iu], data.com[iu], data.inertia_com[iu]);
    data.f[iu] = data.oI[iu].apply(data.a[iu]);
    if (has_v) data.f[iu] += crossForce<S>(data.v[iu], data.oI[iu].apply(data.v[iu]));
  }
  for (int i = model.nbodies - 1; i > 0; --i) {
    const auto iu = static_cast<std::size_t>(i);
    data.tau[model.idx_v[iu]] = data.J.col(model.idx_v[iu]).dot(data.f[iu]);
    data.f[static_cast<std::size_t>(model.parent[iu])] += data.f[iu];
  }
  data.tau.template head<6>() = data.oMi[0].actInvForce(data.f[0]);
  return data.tau;
}

}  // namespace detail

/// Inverse dynamics tau = M(q) a + b(q, v) (nv, see the file comment) for q (nq), v (nv), a (nv);
/// result in data.tau.
template <typename S, typename Dq, typename Dv, typename Da>
const VectorX<S>& rnea(const Model& model, DataTpl<S>& data, const Eigen::MatrixBase<Dq>& q,
                       const Eigen::MatrixBase<Dv>& v, const Eigen::MatrixBase<Da>& a) {
  return detail::rneaImpl(model, data, q, v, true, a, true);
}

/// b(q, v) = C(q, v) v + g(q) (nv), result in data.nle.
template <typename S, typename Dq, typename Dv>
const VectorX<S>& nonLinearEffects(const Model& model, DataTpl<S>& data, const Eigen::MatrixBase<Dq>& q,
                                   const Eigen::MatrixBase<Dv>& v) {
  data.nle = detail::rneaImpl(model, data, q, v, true, v, false);
  return data.nle;
}

/// Gravity term g(q) (nv), result in data.g.
template <typename S, typename Dq>
const VectorX<S>& computeGravity(const Model& model, DataTpl<S>& data, const Eigen::MatrixBase<Dq>& q) {
  data.g = detail::rneaImpl(model, data, q, q, false, q, false);
  return data.g;
}

/// Mass matrix M(q) (nv x nv, symmetric, full storage) by the composite-rigid-body algorithm;
/// result in data.M. Also leaves data.oMi / data.J (forward kinematics) up to date.
template <typename S, typename Dq>
const MatrixX<S>& crba(const Model& model, DataTpl<S>& data, const Eigen::MatrixBase<Dq>& q) {
  for (int i = 0; i < model.nbodies; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    detail::kinematicsStep(model, data, i, q);
    data.Ic[iu] = worldInertia<S>(data.oMi[iu], data.mass[iu], data.com[iu], data.inertia_com[iu]);
  }
  for (int i = model.nbodies - 1; i >= 0; --i) {
    const auto iu = static_cast<std::size_t>(i);
    const auto& sup = model.support[iu];
    const int first = model.idx_v[iu];
    for (int c = 0; c < model.nv_body[iu]; ++c) {
      const int jc = first + c;
      const Vec6<S> u = data.Ic[iu].apply(data.J.col(jc));
      for (int k : sup) {
        const S m = u.dot(data.J.col(k));
        data.M(jc, k) = m;
        data.M(k, jc) = m;
      }
    }
    if (i > 0) data.Ic[static_cast<std::size_t>(model.parent[iu])] += data.Ic[iu];
  }
  return data.M;
}

/// Analytical derivatives of tau = rnea(q, v, a): data.dtau_dq (nv x nv, along the tangent of q),
/// data.dtau_dv (nv x nv), data.M (= dtau/da, nv x nv), and data.tau. Also leaves the forward
/// kinematics (data.oMi, J, v) up to date.
template <typename S, typename Dq, typename Dv, typename Da>
void computeRNEADerivatives(const Model& model, DataTpl<S>& data, const Eigen::MatrixBase<Dq>& q,
                            const Eigen::MatrixBase<Dv>& v, const Eigen::MatrixBase<Da>& a) {
  // Forward pass: kinematics, per-column derivative directions, body wrenches, Coriolis maps.
  for (int i = 0; i < model.nbodies; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    detail::kinematicsStep(model, data, i, q);
    const int first = model.idx_v[iu];
    if (i == 0) {
      data.v[0] = data.oMi[0].actMotion(v.template head<6>());
      data.a[0] = data.a_root + data.oMi[0].actMotion(a.template head<6>());
      for (int c = 0; c < 6; ++c) {
        const Vec6<S> s = data.J.col(c);
        data.dVdq.col(c).setZero();                                  // v_parent = 0
        data.dAdq.col(c) = crossMotion<S>(data.a_root, s);            // a_parent x s
        data.dAdv.col(c) = crossMotion<S>(data.v[0], s);              // v_joint x s
      }
    } else {
      const auto pu = static_cast<std::size_t>(model.parent[iu]);
      const Vec6<S> s = data.J.col(first);
      const Vec6<S>& vp = data.v[pu];
      data.v[iu] = vp + s * v[first];
      const Vec6<S> dJ = crossMotion<S>(data.v[iu], s);
      data.a[iu] = data.a[pu] + s * a[first] + dJ * v[first];
      const Vec6<S> vps = crossMotion<S>(vp, s);
      data.dVdq.col(first) = vps;
      data.dAdq.col(first) = crossMotion<S>(data.a[pu], s) + crossMotion<S>(vp, dJ);
      data.dAdv.col(first) = dJ + vps;
    }
    WorldInertiaTpl<S>& I = data.oI[iu];
    I = worldInertia<S>(data.oMi[iu], data.mass[iu], data.com[iu], data.inertia_com[iu]);
    const Vec6<S> h = I.apply(data.v[iu]);
    data.f[iu] = I.apply(data.a[iu]) + crossForce<S>(data.v[iu], h);
    // Coriolis map B(m) = I (m x v) + m x* (I v) + v x* (I m) = [[0, -2 [h_lin]x], [0, B22]] m.
    const Vec3<S> vl = data.v[iu].template head<3>(), w = data.v[iu].template tail<3>();
    const Mat3<S> W = skew<S>(w);
    Mat3<S>& B22 = data.B22[iu];
    B22.noalias() = W * I.Io;
    B22.noalias() -= I.Io * W;
    B22.noalias() -= vl * I.mc.transpose();
    B22.noalias() -= I.mc * vl.transpose();
    B22.diagonal().array() += S(2) * vl.dot(I.mc);
    B22 -= skew<S>(Vec3<S>(h.template tail<3>()));
    data.Bh[iu] = h.template head<3>();
    data.Ic[iu] = I;
  }
  // Backward pass: composite quantities of each subtree and the entries of every derivative.
  for (int i = model.nbodies - 1; i >= 0; --i) {
    const auto iu = static_cast<std::size_t>(i);
    const auto& sup = model.support[iu];
    const int nvb = model.nv_body[iu];
    const std::size_t nanc = sup.size() - static_cast<std::size_t>(nvb);  // strict ancestors
    const int first = model.idx_v[iu];
    const WorldInertiaTpl<S>& Ic = data.Ic[iu];
    const Vec3<S>& Bh = data.Bh[iu];
    const Mat3<S>& B22 = data.B22[iu];
    const Vec6<S>& F = data.f[iu];
    for (int c = 0; c < nvb; ++c) {
      const int jc = first + c;
      const Vec6<S> s = data.J.col(jc);
      data.tau[jc] = s.dot(F);
      const Vec6<S> u = Ic.apply(s);
      // (B^T s) has a zero linear part; its angular part:
      const Vec3<S> wa = S(2) * Bh.cross(Vec3<S>(s.template head<3>())) + B22.transpose() * s.template tail<3>();
      for (int k : sup) {  // k on the path root..this body: the derivative uses this subtree
        const Vec6<S> sk = data.J.col(k);
        data.dtau_dq(jc, k) = u.dot(data.dAdq.col(k)) + wa.dot(data.dVdq.col(k).template tail<3>());
        data.dtau_dv(jc, k) = wa.dot(sk.template tail<3>()) + u.dot(data.dAdv.col(k));
        const S m = u.dot(sk);
        data.M(jc, k) = m;
        data.M(k, jc) = m;
      }
      if (nanc == 0) continue;
      // Ancestors' torques depend on this column through this subtree only.
      const Vec6<S> dq = data.dVdq.col(jc);
      const Vec3<S> dqa = dq.template tail<3>();
      const Vec3<S> sa = s.template tail<3>();
      Vec6<S> Gq = Ic.apply(data.dAdq.col(jc)) + crossForce<S>(s, F);
      Gq.template head<3>() -= S(2) * Bh.cross(dqa);
      Gq.template tail<3>() += B22 * dqa;
      Vec6<S> Gv = Ic.apply(data.dAdv.col(jc));
      Gv.template head<3>() -= S(2) * Bh.cross(sa);
      Gv.template tail<3>() += B22 * sa;
      for (std::size_t n = 0; n < nanc; ++n) {
        const int anc = sup[n];
        data.dtau_dq(anc, jc) = data.J.col(anc).dot(Gq);
        data.dtau_dv(anc, jc) = data.J.col(anc).dot(Gv);
      }
    }
    if (i > 0) {
      const auto pu = static_cast<std::size_t>(model.parent[iu]);
      data.Ic[pu] += Ic;
      data.Bh[pu] += Bh;
      data.B22[pu] += B22;
      data.f[pu] += F;
    }
  }
  // The base rows were computed for the world-frame base columns, which are exactly the base
  // tangent directions; tau's base part likewise equals actInvForce(f[0]).
}

/// Adds to dtau_dq (nv x nv) the derivative, along the tangent of q, of J(q)^T lambda where J is
/// the LOCAL_WORLD_ALIGNED linear Jacobian (3 x nv) of frame `frame` and lambda (3, N) a force
/// applied at the frame origin, fixed in world axes (the contact term of M a + b = S tau + J^T
/// lambda). Needs forwardKinematics(q) (updates data.oMf[frame]).
template <typename S, typename Dl, typename Dout>
void addJacobianTransposeForceDerivative(const Model& model, DataTpl<S>& data, int frame,
                                         const Eigen::MatrixBase<Dl>& lambda,
                                         const Eigen::MatrixBase<Dout>& dtau_dq_out) {
  auto& out = const_cast<Eigen::MatrixBase<Dout>&>(dtau_dq_out);
  const Vec3<S> p = updateFramePlacement(model, data, frame).p;
  const Vec3<S> l = lambda;
  const auto& sup = model.support[static_cast<std::size_t>(model.frames[static_cast<std::size_t>(frame)].body)];
  for (std::size_t a = 0; a < sup.size(); ++a) {
    const int k = sup[a];
    const Vec6<S> sk = data.J.col(k);
    const Vec3<S> jk = sk.template head<3>() + sk.template tail<3>().cross(p);
    for (std::size_t b = 0; b < sup.size(); ++b) {
      const int m = sup[b];
      const Vec6<S> sm = data.J.col(m);
      if (b <= a || (k < 6 && m < 6)) {
        // m moves the column of k (m on the path to k, or both base columns).
        out(k, m) += jk.dot(l.cross(Vec3<S>(sm.template tail<3>())));
      } else {
        // m is below k: it moves only the application point.
        const Vec3<S> jm = sm.template head<3>() + sm.template tail<3>().cross(p);
        out(k, m) += sk.template tail<3>().dot(jm.cross(l));
      }
    }
  }
}

/// Centre of mass of the whole robot in world coordinates (m) at q (nq); leaves the forward
/// kinematics up to date.
template <typename S, typename Dq>
Vec3<S> centerOfMass(const Model& model, DataTpl<S>& data, const Eigen::MatrixBase<Dq>& q) {
  forwardKinematics(model, data, q);
  Vec3<S> mc = Vec3<S>::Zero();
  S m = S(0);
  for (int i = 0; i < model.nbodies; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    mc += data.mass[iu] * data.oMi[iu].actPoint(data.com[iu]);
    m += data.mass[iu];
  }
  return mc / m;
}

}  // namespace splitmpc::model
