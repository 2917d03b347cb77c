#pragma once
// Spatial algebra for the dynamics core, templated on the scalar type (double, AutoDiffScalar).
// Conventions (fixed for the whole module):
//  - a motion (twist) is a 6-vector [linear (3); angular (3)], a force (wrench) is [force; torque];
//  - a placement SE3 {R, p} maps coordinates of a child frame to its parent: x_parent = R x + p;
//  - world-frame spatial quantities are Pluecker coordinates at the world origin (the linear part
//    of a twist is the velocity of the body point that coincides with the world origin).
// Everything is fixed-size: nothing here allocates.

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace splitmpc::model {

template <typename S> using Vec3 = Eigen::Matrix<S, 3, 1>;
template <typename S> using Mat3 = Eigen::Matrix<S, 3, 3>;
template <typename S> using Vec6 = Eigen::Matrix<S, 6, 1>;
template <typename S> using Mat6 = Eigen::Matrix<S, 6, 6>;
template <typename S> using VectorX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <typename S> using MatrixX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <typename S> using Matrix6X = Eigen::Matrix<S, 6, Eigen::Dynamic>;
template <typename S> using Matrix3X = Eigen::Matrix<S, 3, Eigen::Dynamic>;

/// [a]x: the 3x3 matrix with skew(a) b = a x b.
template <typename S>
Mat3<S> skew(const Vec3<S>& a) {
  Mat3<S> m;
  m << S(0), -a[2], a[1], a[2], S(0), -a[0], -a[1], a[0], S(0);
  return m;
}

/// Motion cross product m1 x m2 (6-vectors [lin; ang]): the derivative of a twist moving with m1.
template <typename S, typename A, typename B>
Vec6<S> crossMotion(const Eigen::MatrixBase<A>& m1, const Eigen::MatrixBase<B>& m2) {
  const Vec3<S> v1 = m1.template head<3>(), w1 = m1.template tail<3>();
  const Vec3<S> v2 = m2.template head<3>(), w2 = m2.template tail<3>();
  Vec6<S> r;
  r.template head<3>() = w1.cross(v2) + v1.cross(w2);
  r.template tail<3>() = w1.cross(w2);
  return r;
}

/// Force cross product m x* f (m a twist, f a wrench): the derivative of a wrench moving with m.
template <typename S, typename A, typename B>
Vec6<S> crossForce(const Eigen::MatrixBase<A>& m, const Eigen::MatrixBase<B>& f) {
  const Vec3<S> v = m.template head<3>(), w = m.template tail<3>();
  const Vec3<S> fl = f.template head<3>(), fa = f.template tail<3>();
  Vec6<S> r;
  r.template head<3>() = w.cross(fl);
  r.template tail<3>() = w.cross(fa) + v.cross(fl);
  return r;
}

/// Rigid transform {R, p}: x_parent = R x_child + p (R rotation child->parent, p in m).
template <typename S>
struct SE3Tpl {
  Mat3<S> R = Mat3<S>::Identity();
  Vec3<S> p = Vec3<S>::Zero();

  SE3Tpl() = default;
  SE3Tpl(const Mat3<S>& R_, const Vec3<S>& p_) : R(R_), p(p_) {}

  static SE3Tpl Identity() { return SE3Tpl(); }

  /// this * other (compose: other's child frame expressed in this parent).
  SE3Tpl operator*(const SE3Tpl& o) const { return SE3Tpl(R * o.R, R * o.p + p); }
  SE3Tpl inverse() const { return SE3Tpl(R.transpose(), -(R.transpose() * p)); }
  /// A point of the child frame expressed in the parent frame.
  Vec3<S> actPoint(const Vec3<S>& x) const { return R * x + p; }

  /// Twist given in the child frame -> same twist in the parent frame (6-vector [lin; ang]).
  template <typename D>
  Vec6<S> actMotion(const Eigen::MatrixBase<D>& m) const {
    Vec6<S> r;
    r.template tail<3>() = R * m.template tail<3>();
    r.template head<3>() = R * m.template head<3>() + p.cross(Vec3<S>(r.template tail<3>()));
    return r;
  }
  /// Twist given in the parent frame -> child frame.
  template <typename D>
  Vec6<S> actInvMotion(const Eigen::MatrixBase<D>& m) const {
    Vec6<S> r;
    const Vec3<S> w = m.template tail<3>();
    r.template tail<3>() = R.transpose() * w;
    r.template head<3>() = R.transpose() * (Vec3<S>(m.template head<3>()) - p.cross(w));
    return r;
  }
  /// Wrench given in the child frame -> parent frame.
  template <typename D>
  Vec6<S> actForce(const Eigen::MatrixBase<D>& f) const {
    Vec6<S> r;
    r.template head<3>() = R * f.template head<3>();
    r.template tail<3>() = R * f.template tail<3>() + p.cross(Vec3<S>(r.template head<3>()));
    return r;
  }
  /// Wrench given in the parent frame -> child frame.
  template <typename D>
  Vec6<S> actInvForce(const Eigen::MatrixBase<D>& f) const {
    Vec6<S> r;
    const Vec3<S> fl = f.template head<3>();
    r.template head<3>() = R.transpose() * fl;
    r.template tail<3>() = R.transpose() * (Vec3<S>(f.template tail<3>()) - p.cross(fl));
    return r;
  }

  template <typename T>
  SE3Tpl<T> cast() const {
    return SE3Tpl<T>(R.template cast<T>(), p.template cast<T>());
  }
};
using SE3 = SE3Tpl<double>;

/// Rotation about the unit axis `a` by `angle` rad (Rodrigues).
template <typename S>
Mat3<S> axisAngleRotation(const Vec3<S>& a, const S& angle) {
  using std::cos;
  using std::sin;
  const S c = cos(angle), s = sin(angle), t = S(1) - c;
  Mat3<S> m;
  m << t * a[0] * a[0] + c, t * a[0] * a[1] - s * a[2], t * a[0] * a[2] + s * a[1],
       t * a[0] * a[1] + s * a[2], t * a[1] * a[1] + c, t * a[1] * a[2] - s * a[0],
       t * a[0] * a[2] - s * a[1], t * a[1] * a[2] + s * a[0], t * a[2] * a[2] + c;
  return m;
}

/// Rotation matrix of the unit quaternion (w, x, y, z) (rotating the body frame to the world).
template <typename S>
Mat3<S> quaternionToRotation(const S& w, const S& x, const S& y, const S& z) {
  Mat3<S> m;
  m << S(1) - S(2) * (y * y + z * z), S(2) * (x * y - w * z), S(2) * (x * z + w * y),
       S(2) * (x * y + w * z), S(1) - S(2) * (x * x + z * z), S(2) * (y * z - w * x),
       S(2) * (x * z - w * y), S(2) * (y * z + w * x), S(1) - S(2) * (x * x + y * y);
  return m;
}

/// Rigid-body inertia in a body frame: mass (kg), centre of mass (m, body frame), rotational
/// inertia about the centre of mass (kg m^2, body axes).
struct BodyInertia {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();
};

/// A spatial inertia in world Pluecker coordinates, additive over bodies: mass m (kg), first moment
/// mc = m * com (kg m, world), rotational inertia about the world origin Io (kg m^2). As a 6x6 map
/// from a twist [v; w] to a momentum: [[m E, -[mc]x], [[mc]x, Io]].
template <typename S>
struct WorldInertiaTpl {
  S m = S(0);
  Vec3<S> mc = Vec3<S>::Zero();
  Mat3<S> Io = Mat3<S>::Zero();

  void setZero() {
    m = S(0);
    mc.setZero();
    Io.setZero();
  }
  WorldInertiaTpl& operator+=(const WorldInertiaTpl& o) {
    m += o.m;
    mc += o.mc;
    Io += o.Io;
    return *this;
  }
  /// Momentum (wrench-like 6-vector) of twist `t`: I t.
  template <typename D>
  Vec6<S> apply(const Eigen::MatrixBase<D>& t) const {
    const Vec3<S> v = t.template head<3>(), w = t.template tail<3>();
    Vec6<S> r;
    r.template head<3>() = m * v - mc.cross(w);
    r.template tail<3>() = mc.cross(v) + Io * w;
    return r;
  }
};

/// World inertia of a body placed at oMb with body inertia (mass m, com c, Ic) cast to S.
template <typename S>
WorldInertiaTpl<S> worldInertia(const SE3Tpl<S>& oMb, const S& mass, const Vec3<S>& com,
                                const Mat3<S>& inertia_com) {
  WorldInertiaTpl<S> I;
  const Vec3<S> c = oMb.R * com + oMb.p;
  I.m = mass;
  I.mc = mass * c;
  // Io = R Ic R^T + m ([c]x [c]x^T) = R Ic R^T + m (|c|^2 E - c c^T)
  I.Io.noalias() = oMb.R * inertia_com * oMb.R.transpose();
  I.Io.noalias() -= mass * c * c.transpose();
  I.Io.diagonal().array() += mass * c.squaredNorm();
  return I;
}

// ---------------------------------------------------------------------------------------------
// SO(3) exponential map and its Jacobians (rotation vectors in rad).
// ---------------------------------------------------------------------------------------------

/// Below this squared angle (rad^2) exp, Jr and Jr^-1 switch to their Taylor series truncated
/// after the theta^4 term: the first dropped term is below 1e-16 there, while the closed forms lose
/// at most ~1e-12 to cancellation just above it.
constexpr double kSmallAngleSquared = 1e-4;
/// The log series (in sin^2(theta/2)) converges more slowly: its first dropped term is
/// 0.4 s^4, below 1e-16 for s^2 < 1e-8.
constexpr double kSmallLogSquared = 1e-8;

/// Quaternion (w, x, y, z) of the rotation vector `r` (rad): exp(r / 2).
template <typename S>
Eigen::Matrix<S, 4, 1> quaternionExp(const Vec3<S>& r) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S t2 = r.squaredNorm();
  S c, k;  // cos(theta/2), sin(theta/2)/theta
  if (t2 < S(kSmallAngleSquared)) {
    c = S(1) - t2 / S(8) + t2 * t2 / S(384);
    k = S(0.5) - t2 / S(48) + t2 * t2 / S(3840);
  } else {
    const S t = sqrt(t2);
    c = cos(t / S(2));
    k = sin(t / S(2)) / t;
  }
  Eigen::Matrix<S, 4, 1> q;
  q << c, k * r[0], k * r[1], k * r[2];
  return q;
}

/// Rotation vector (rad) of the unit quaternion (w, x, y, z): the inverse of quaternionExp,
/// choosing the representative with angle in [0, pi].
template <typename S>
Vec3<S> quaternionLog(S w, Vec3<S> xyz) {
  using std::atan2;
  using std::sqrt;
  if (w < S(0)) {  // q and -q are the same rotation; take the shorter way
    w = -w;
    xyz = -xyz;
  }
  const S s2 = xyz.squaredNorm();
  S k;  // theta / sin(theta/2)
  if (s2 < S(kSmallLogSquared)) {
    // theta = 2 atan(s / w) = 2 (s/w - s^3 / (3 w^3) + ...)
    k = S(2) / w - S(2) * s2 / (S(3) * w * w * w);
  } else {
    const S s = sqrt(s2);
    k = S(2) * atan2(s, w) / s;
  }
  return k * xyz;
}

/// Hamilton product of quaternions (w, x, y, z).
template <typename S>
Eigen::Matrix<S, 4, 1> quaternionMultiply(const Eigen::Matrix<S, 4, 1>& a, const Eigen::Matrix<S, 4, 1>& b) {
  Eigen::Matrix<S, 4, 1> r;
  r << a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
       a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
       a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
       a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
  return r;
}

/// Exp(r): rotation matrix of the rotation vector r (rad).
template <typename S>
Mat3<S> so3Exp(const Vec3<S>& r) {
  const Eigen::Matrix<S, 4, 1> q = quaternionExp<S>(r);
  return quaternionToRotation<S>(q[0], q[1], q[2], q[3]);
}

/// Right Jacobian of SO(3): Exp(r + d) ~ Exp(r) Exp(Jr(r) d).
template <typename S>
Mat3<S> so3RightJacobian(const Vec3<S>& r) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S t2 = r.squaredNorm();
  S a, b;  // (1 - cos t) / t^2, (t - sin t) / t^3
  if (t2 < S(kSmallAngleSquared)) {
    a = S(0.5) - t2 / S(24) + t2 * t2 / S(720);
    b = S(1) / S(6) - t2 / S(120) + t2 * t2 / S(5040);
  } else {
    const S t = sqrt(t2);
    a = (S(1) - cos(t)) / t2;
    b = (t - sin(t)) / (t2 * t);
  }
  const Mat3<S> K = skew<S>(r);
  return Mat3<S>::Identity() - a * K + b * K * K;
}

/// Inverse of the right Jacobian of SO(3): Log(Exp(r) Exp(d)) ~ r + JrInv(r) d.
template <typename S>
Mat3<S> so3RightJacobianInverse(const Vec3<S>& r) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S t2 = r.squaredNorm();
  S c;  // 1/t^2 - (1 + cos t) / (2 t sin t)
  if (t2 < S(kSmallAngleSquared)) {
    c = S(1) / S(12) + t2 / S(720) + t2 * t2 / S(30240);
  } else {
    const S t = sqrt(t2);
    c = S(1) / t2 - (S(1) + cos(t)) / (S(2) * t * sin(t));
  }
  const Mat3<S> K = skew<S>(r);
  return Mat3<S>::Identity() + S(0.5) * K + c * K * K;
}

}  // namespace splitmpc::model
