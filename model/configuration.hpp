#pragma once
// The configuration manifold of a floating-base robot: q (nq = 7 + nj) = [base position in world
// (m, 3); unit quaternion base->world (w, x, y, z) (4); joint angles (rad)], tangent vectors
// (nv = 6 + nj) = [base linear part in the base frame (3); base rotation vector in the base frame
// (3); joint increments].
//
// Integration convention (the same as MuJoCo's qpos integration, so the OCP and the simulator
// agree): for q1 = integrate(q, d) with d = v dt,
//   p1 = p + R(quat) d_lin           (base-frame linear velocity rotated with the start orientation)
//   quat1 = quat * exp(d_ang / 2)    (body-frame angular velocity, quaternion exponential)
//   joints1 = joints + d_joints.
// This is R^3 x SO(3), not the coupled SE(3) exponential; to first order at d = 0 both agree, so
// derivatives with respect to q taken along the tangent d (see the dynamics and kinematics
// derivatives) are the same for both. difference(q0, q1) is the exact inverse:
// integrate(q0, difference(q0, q1)) = q1.

#include <random>

#include <Eigen/Core>

#include "model/model.hpp"
#include "model/spatial.hpp"

namespace splitmpc::model {

/// q1 (nq) = q (nq) (+) d (nv), see the file comment. The quaternion of q must be unit.
template <typename Dq, typename Dd, typename Dout>
void integrate(const Model& model, const Eigen::MatrixBase<Dq>& q, const Eigen::MatrixBase<Dd>& d,
               const Eigen::MatrixBase<Dout>& q1_out) {
  using S = typename Dq::Scalar;
  auto& q1 = const_cast<Eigen::MatrixBase<Dout>&>(q1_out);
  const Mat3<S> R = quaternionToRotation<S>(q[3], q[4], q[5], q[6]);
  const Vec3<S> dl = d.template head<3>();
  q1.template head<3>() = q.template head<3>() + R * dl;
  Eigen::Matrix<S, 4, 1> quat;
  quat << q[3], q[4], q[5], q[6];
  const Vec3<S> da = d.template segment<3>(3);
  q1.template segment<4>(3) = quaternionMultiply<S>(quat, quaternionExp<S>(da));
  q1.tail(model.nj) = q.tail(model.nj) + d.tail(model.nj);
}

/// Convenience overload returning q1 (allocates: not for the control loop).
template <typename S = double>
VectorX<S> integrate(const Model& model, const VectorX<S>& q, const VectorX<S>& d) {
  VectorX<S> q1(model.nq);
  integrate(model, q, d, q1);
  return q1;
}

/// d (nv) = q1 (-) q0: the tangent with integrate(q0, d) = q1 (base part in the base frame of q0;
/// rotation vector of the shortest rotation, angle <= pi).
template <typename D0, typename D1, typename Dout>
void difference(const Model& model, const Eigen::MatrixBase<D0>& q0, const Eigen::MatrixBase<D1>& q1,
                const Eigen::MatrixBase<Dout>& d_out) {
  using S = typename D0::Scalar;
  auto& d = const_cast<Eigen::MatrixBase<Dout>&>(d_out);
  const Mat3<S> R0 = quaternionToRotation<S>(q0[3], q0[4], q0[5], q0[6]);
  const Vec3<S> dp = q1.template head<3>() - q0.template head<3>();
  d.template head<3>() = R0.transpose() * dp;
  Eigen::Matrix<S, 4, 1> inv0, b;
  inv0 << q0[3], -q0[4], -q0[5], -q0[6];
  b << q1[3], q1[4], q1[5], q1[6];
  const Eigen::Matrix<S, 4, 1> r = quaternionMultiply<S>(inv0, b);
  d.template segment<3>(3) = quaternionLog<S>(r[0], Vec3<S>(r.template tail<3>()));
  d.tail(model.nj) = q1.tail(model.nj) - q0.tail(model.nj);
}

template <typename S = double>
VectorX<S> difference(const Model& model, const VectorX<S>& q0, const VectorX<S>& q1) {
  VectorX<S> d(model.nv);
  difference(model, q0, q1, d);
  return d;
}

/// Jacobians of q1 = integrate(q, d) in tangent coordinates (nv x nv each): a tangent perturbation
/// e of q maps to dq_dq e at q1, a perturbation of d maps to dq_dd (perturbation at q1).
/// With E = Exp(d_ang): dq_dq = [[E^T, -E^T [d_lin]x, 0], [0, E^T, 0], [0, 0, I]],
/// dq_dd = [[E^T, 0, 0], [0, Jr(d_ang), 0], [0, 0, I]].
template <typename Dq, typename Dd, typename Dq_, typename Dd_>
void integrateJacobians(const Model& model, const Eigen::MatrixBase<Dq>& /*q*/, const Eigen::MatrixBase<Dd>& d,
                        const Eigen::MatrixBase<Dq_>& dq_dq_out, const Eigen::MatrixBase<Dd_>& dq_dd_out) {
  using S = typename Dd::Scalar;
  auto& Jq = const_cast<Eigen::MatrixBase<Dq_>&>(dq_dq_out);
  auto& Jd = const_cast<Eigen::MatrixBase<Dd_>&>(dq_dd_out);
  const Vec3<S> dl = d.template head<3>();
  const Vec3<S> da = d.template segment<3>(3);
  const Mat3<S> Et = so3Exp<S>(da).transpose();
  Jq.setZero();
  Jd.setZero();
  Jq.template block<3, 3>(0, 0) = Et;
  Jq.template block<3, 3>(0, 3) = -Et * skew<S>(dl);
  Jq.template block<3, 3>(3, 3) = Et;
  Jd.template block<3, 3>(0, 0) = Et;
  Jd.template block<3, 3>(3, 3) = so3RightJacobian<S>(da);
  for (int i = 6; i < model.nv; ++i) {
    Jq(i, i) = S(1);
    Jd(i, i) = S(1);
  }
}

/// Jacobians of d = difference(q0, q1) with respect to tangent perturbations of q0 and q1
/// (nv x nv each). With D = Exp(d_ang):
/// dd_dq0 = [[-I, [d_lin]x, 0], [0, -Jr^-1(d_ang) D^T, 0], [0, 0, -I]],
/// dd_dq1 = [[R0^T R1, 0, 0], [0, Jr^-1(d_ang), 0], [0, 0, I]].
template <typename D0, typename D1, typename J0, typename J1>
void differenceJacobians(const Model& model, const Eigen::MatrixBase<D0>& q0, const Eigen::MatrixBase<D1>& q1,
                         const Eigen::MatrixBase<J0>& dd_dq0_out, const Eigen::MatrixBase<J1>& dd_dq1_out) {
  using S = typename D0::Scalar;
  auto& J0m = const_cast<Eigen::MatrixBase<J0>&>(dd_dq0_out);
  auto& J1m = const_cast<Eigen::MatrixBase<J1>&>(dd_dq1_out);
  const Mat3<S> R0 = quaternionToRotation<S>(q0[3], q0[4], q0[5], q0[6]);
  const Mat3<S> R1 = quaternionToRotation<S>(q1[3], q1[4], q1[5], q1[6]);
  const Vec3<S> dp = q1.template head<3>() - q0.template head<3>();
  const Vec3<S> dl = R0.transpose() * dp;
  Eigen::Matrix<S, 4, 1> inv0, b;
  inv0 << q0[3], -q0[4], -q0[5], -q0[6];
  b << q1[3], q1[4], q1[5], q1[6];
  const Eigen::Matrix<S, 4, 1> r = quaternionMultiply<S>(inv0, b);
  const Vec3<S> da = quaternionLog<S>(r[0], Vec3<S>(r.template tail<3>()));
  const Mat3<S> JrInv = so3RightJacobianInverse<S>(da);
  J0m.setZero();
  J1m.setZero();
  J0m.template block<3, 3>(0, 0) = -Mat3<S>::Identity();
  J0m.template block<3, 3>(0, 3) = skew<S>(dl);
  J0m.template block<3, 3>(3, 3) = -JrInv * so3Exp<S>(da).transpose();
  J1m.template block<3, 3>(0, 0) = R0.transpose() * R1;
  J1m.template block<3, 3>(3, 3) = JrInv;
  for (int i = 6; i < model.nv; ++i) {
    J0m(i, i) = S(-1);
    J1m(i, i) = S(1);
  }
}

/// Normalizes the base quaternion of q in place.
template <typename D>
void normalizeConfiguration(const Eigen::MatrixBase<D>& q_out) {
  auto& q = const_cast<Eigen::MatrixBase<D>&>(q_out);
  q.template segment<4>(3).normalize();
}

/// A random configuration for tests and benchmarks: base position uniform in [-1, 1]^3 m, a
/// uniformly random orientation, joints uniform within their limits, or in [-pi, pi] rad (every
/// angle) for a joint without position limits (allocates).
template <typename Rng>
Eigen::VectorXd randomConfiguration(const Model& model, Rng& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd q(model.nq);
  for (int i = 0; i < 3; ++i) q[i] = u(rng);
  Eigen::Vector4d quat(n(rng), n(rng), n(rng), n(rng));
  q.segment<4>(3) = quat.normalized();
  for (int j = 0; j < model.nj; ++j) {
    const JointLimits& l = model.limits[static_cast<std::size_t>(j)];
    constexpr double kPi = 3.14159265358979323846;
    std::uniform_real_distribution<double> uj(l.positionLimited() ? l.lower : -kPi, l.positionLimited() ? l.upper : kPi);
    q[7 + j] = uj(rng);
  }
  return q;
}

}  // namespace splitmpc::model
