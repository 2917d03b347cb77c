// Tests of model/configuration.hpp: integrate/difference are inverse, keep the quaternion unit,
// follow the documented convention, and their Jacobians agree with central differences.

#include <catch2/catch.hpp>

#include <random>

#include "model/configuration.hpp"
#include "test_util.hpp"

using namespace splitmpc;
using namespace splitmpc::model;

namespace {

/// Central-difference step and tolerance as in the other derivative tests (truncation ~1e-12,
/// round-off ~1e-10 relative; the issue requires 1e-5).
constexpr double kStep = 1e-6;
constexpr double kFdTolerance = 1e-5;

Eigen::VectorXd randomTangent(const Model& model, std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  Eigen::VectorXd d(model.nv);
  for (int i = 0; i < model.nv; ++i) d[i] = n(rng);
  return d;
}

}  // namespace

TEST_CASE("integrate and difference are inverse and follow the documented convention", "[configuration]") {
  const Model model = buildModel(loadRobotDescription(test::toyYaml()));
  std::mt19937 rng(21);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    // Scales from tiny (Taylor branches) to large (angles up to ~pi/2 per axis).
    for (double scale : {1e-7, 1e-3, 0.5}) {
      const Eigen::VectorXd d = randomTangent(model, rng, scale);
      const Eigen::VectorXd q1 = integrate(model, q, d);
      // Round-off of a handful of operations on O(1) numbers: 1e-12 absolute.
      CHECK(std::abs(q1.segment<4>(3).norm() - 1.0) < 1e-12);
      CHECK((difference(model, q, q1) - d).norm() < 1e-12 * std::max(1.0, d.norm()));
      CHECK((integrate(model, q, difference(model, q, q1)) - q1).norm() < 1e-12);
      // Convention: p1 = p + R(q) d_lin; R1 = R Exp(d_ang); joints add.
      const Eigen::Matrix3d R = quaternionToRotation<double>(q[3], q[4], q[5], q[6]);
      const Eigen::Matrix3d R1 = quaternionToRotation<double>(q1[3], q1[4], q1[5], q1[6]);
      CHECK((q1.head<3>() - q.head<3>() - R * d.head<3>()).norm() < 1e-12);
      CHECK((R1 - R * so3Exp<double>(Eigen::Vector3d(d.segment<3>(3)))).norm() < 1e-12);
      CHECK((q1.tail(model.nj) - q.tail(model.nj) - d.tail(model.nj)).norm() < 1e-12);
    }
  }
}

TEST_CASE("integrate and difference Jacobians agree with central differences", "[configuration]") {
  const Model model = buildModel(loadRobotDescription(test::toyYaml()));
  std::mt19937 rng(23);
  const int nv = model.nv;
  double worst = 0;
  Eigen::MatrixXd Jq(nv, nv), Jd(nv, nv), J0(nv, nv), J1(nv, nv);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    for (double scale : {1e-7, 0.5}) {
      const Eigen::VectorXd d = randomTangent(model, rng, scale);
      const Eigen::VectorXd q1 = integrate(model, q, d);
      integrateJacobians(model, q, d, Jq, Jd);
      differenceJacobians(model, q, q1, J0, J1);
      Eigen::MatrixXd Fq(nv, nv), Fd(nv, nv), F0(nv, nv), F1(nv, nv);
      for (int k = 0; k < nv; ++k) {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(nv);
        e[k] = kStep;
        const Eigen::VectorXd me = -e;
        // Outputs measured in the tangent at the unperturbed output point.
        Fq.col(k) = (difference(model, q1, integrate(model, integrate(model, q, e), d)) -
                     difference(model, q1, integrate(model, integrate(model, q, me), d))) / (2 * kStep);
        Fd.col(k) = (difference(model, q1, integrate(model, q, Eigen::VectorXd(d + e))) -
                     difference(model, q1, integrate(model, q, Eigen::VectorXd(d - e)))) / (2 * kStep);
        F0.col(k) = (difference(model, integrate(model, q, e), q1) -
                     difference(model, integrate(model, q, me), q1)) / (2 * kStep);
        F1.col(k) = (difference(model, q, integrate(model, q1, e)) -
                     difference(model, q, integrate(model, q1, me))) / (2 * kStep);
      }
      worst = std::max({worst, test::relativeError(Jq, Fq), test::relativeError(Jd, Fd),
                        test::relativeError(J0, F0), test::relativeError(J1, F1)});
    }
  }
  WARN("worst relative error of integrate/difference Jacobians vs central differences: " << worst);
  CHECK(worst < kFdTolerance);
}

TEST_CASE("SO(3) helpers are accurate on both sides of their small-angle switch", "[configuration]") {
  // Reference: the closed forms evaluated in long double (cancellation there costs ~1e-19 / t^2,
  // below 1e-14 at t = 0.01). The double implementation must match to 1e-12 (exp, Jr, Jr^-1) on
  // either side of the Taylor switch, and log(exp(r)) = r to 1e-14.
  using LD = long double;
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const double t_exp = std::sqrt(kSmallAngleSquared);
  for (double t : {t_exp * (1 - 1e-6), t_exp * (1 + 1e-6), 1e-3, 0.7}) {
    const Eigen::Vector3d r = axis * t;
    const Eigen::Matrix<LD, 3, 1> rl = r.cast<LD>();
    const LD tl = rl.norm();
    const Eigen::Matrix<LD, 3, 3> K = skew<LD>(rl), E = Eigen::Matrix<LD, 3, 3>::Identity();
    Eigen::Matrix<LD, 4, 1> qref;
    qref << std::cos(tl / 2), std::sin(tl / 2) / tl * rl;
    const Eigen::Matrix<LD, 3, 3> Jr = E - (1 - std::cos(tl)) / (tl * tl) * K + (tl - std::sin(tl)) / (tl * tl * tl) * K * K;
    const Eigen::Matrix<LD, 3, 3> JrInv =
        E + K / 2 + (1 / (tl * tl) - (1 + std::cos(tl)) / (2 * tl * std::sin(tl))) * K * K;
    CHECK((quaternionExp<double>(r) - qref.cast<double>()).norm() < 1e-12);
    CHECK((so3RightJacobian<double>(r) - Jr.cast<double>()).norm() < 1e-12);
    CHECK((so3RightJacobianInverse<double>(r) - JrInv.cast<double>()).norm() < 1e-12);
  }
  const double t_log = 2 * std::sqrt(kSmallLogSquared);  // s = sin(t/2) ~ t/2 at the switch
  for (double t : {t_log * (1 - 1e-6), t_log * (1 + 1e-6), 1e-3, 1.0, 3.0}) {
    const Eigen::Vector4d qe = quaternionExp<double>(Eigen::Vector3d(axis * t));
    const Eigen::Vector3d r = quaternionLog<double>(qe[0], Eigen::Vector3d(qe.tail<3>()));
    CHECK((r - axis * t).norm() < 1e-14 * std::max(1.0, t) + 1e-15);
  }
}
