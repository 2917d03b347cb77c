// Tests of model/dynamics.hpp: RNEA/CRBA/nonlinear-effects consistency, the analytical RNEA
// derivatives and the contact-force derivative against central differences and against forward-mode
// automatic differentiation (Eigen AutoDiffScalar) of the templated RNEA.

#include <catch2/catch.hpp>

#include <random>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/AutoDiff>

#include "model/configuration.hpp"
#include "model/dynamics.hpp"
#include "test_util.hpp"

using namespace splitmpc;
using namespace splitmpc::model;

namespace {

/// Central-difference step (tangent units: m, rad, m/s): the truncation error h^2 |f'''| ~ 1e-12
/// and the round-off eps |f| / h ~ 1e-10 (|f| ~ 1e2 N) are both far below the 1e-5 tolerance.
constexpr double kStep = 1e-6;
/// Required agreement with central differences (issue 3).
constexpr double kFdTolerance = 1e-5;

template <typename F>
Eigen::MatrixXd centralDifferenceTangent(const Model& model, const Eigen::VectorXd& q, F f) {
  const Eigen::VectorXd f0 = f(q);
  Eigen::MatrixXd D(f0.size(), model.nv);
  for (int k = 0; k < model.nv; ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(model.nv);
    e[k] = kStep;
    const Eigen::VectorXd qp = integrate(model, q, e);
    const Eigen::VectorXd qm = integrate(model, q, Eigen::VectorXd(-e));
    D.col(k) = (f(qp) - f(qm)) / (2 * kStep);
  }
  return D;
}

template <typename F>
Eigen::MatrixXd centralDifference(const Eigen::VectorXd& x, F f) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd D(f0.size(), x.size());
  for (int k = 0; k < x.size(); ++k) {
    Eigen::VectorXd xp = x, xm = x;
    xp[k] += kStep;
    xm[k] -= kStep;
    D.col(k) = (f(xp) - f(xm)) / (2 * kStep);
  }
  return D;
}

}  // namespace

TEST_CASE("RNEA equals M a + b, CRBA is symmetric, gravity is b at zero velocity", "[dynamics]") {
  for (const std::string& yaml : test::allRobotYamls()) {
    const Model model = buildModel(loadRobotDescription(yaml));
    Data data(model);
    std::mt19937 rng(7);
    for (int trial = 0; trial < 20; ++trial) {
      const test::State s = test::randomState(model, rng);
      const Eigen::VectorXd tau = rnea(model, data, s.q, s.v, s.a);
      const Eigen::MatrixXd M = crba(model, data, s.q);
      const Eigen::VectorXd b = nonLinearEffects(model, data, s.q, s.v);
      const Eigen::VectorXd g = computeGravity(model, data, s.q);
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv);
      // Same sums evaluated in a different order: agreement to round-off (1e-12 relative).
      CHECK(test::relativeError(M * s.a + b, tau) < 1e-12);
      CHECK(test::relativeError(M, M.transpose()) < 1e-14);
      CHECK(test::relativeError(g, rnea(model, data, s.q, zero, zero)) < 1e-12);
      // M positive definite: smallest eigenvalue > 0.
      CHECK(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff() > 0.0);
    }
    // At rest the base wrench balances gravity: force m g up, expressed in the base frame.
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq);
    q[3] = 1.0;
    const Eigen::VectorXd g = computeGravity(model, data, q);
    CHECK(g.head<3>().isApprox(Eigen::Vector3d(0, 0, 9.81 * model.totalMass()), 1e-12));
  }
}

TEST_CASE("analytical RNEA derivatives agree with central differences", "[dynamics]") {
  for (const std::string& yaml : test::allRobotYamls()) {
    const Model model = buildModel(loadRobotDescription(yaml));
    Data data(model), fd(model);
    std::mt19937 rng(11);
    double worst_q = 0, worst_v = 0, worst_a = 0;
    for (int trial = 0; trial < 20; ++trial) {
      const test::State s = test::randomState(model, rng);
      computeRNEADerivatives(model, data, s.q, s.v, s.a);
      const Eigen::MatrixXd Dq = centralDifferenceTangent(model, s.q, [&](const Eigen::VectorXd& q) {
        return Eigen::VectorXd(rnea(model, fd, q, s.v, s.a));
      });
      const Eigen::MatrixXd Dv = centralDifference(s.v, [&](const Eigen::VectorXd& v) {
        return Eigen::VectorXd(rnea(model, fd, s.q, v, s.a));
      });
      const Eigen::MatrixXd Da = centralDifference(s.a, [&](const Eigen::VectorXd& a) {
        return Eigen::VectorXd(rnea(model, fd, s.q, s.v, a));
      });
      worst_q = std::max(worst_q, test::relativeError(data.dtau_dq, Dq));
      worst_v = std::max(worst_v, test::relativeError(data.dtau_dv, Dv));
      worst_a = std::max(worst_a, test::relativeError(data.M, Da));
      CHECK(test::relativeError(data.tau, rnea(model, fd, s.q, s.v, s.a)) < 1e-13);
    }
    WARN(yaml << ": worst relative error vs central differences: dtau/dq " << worst_q << ", dtau/dv "
              << worst_v << ", dtau/da " << worst_a);
    CHECK(worst_q < kFdTolerance);
    CHECK(worst_v < kFdTolerance);
    CHECK(worst_a < kFdTolerance);
  }
}

TEST_CASE("analytical RNEA derivatives agree with automatic differentiation of the templated RNEA", "[dynamics][autodiff]") {
  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  for (const std::string& yaml : test::allRobotYamls()) {
    const Model model = buildModel(loadRobotDescription(yaml));
    Data data(model);
    DataTpl<AD> ad(model);
    const int nv = model.nv;
    std::mt19937 rng(13);
    for (int trial = 0; trial < 5; ++trial) {
      const test::State s = test::randomState(model, rng);
      computeRNEADerivatives(model, data, s.q, s.v, s.a);
      // Seeds: tangent of q (nv), v (nv). q(d) = integrate(q, d) at d = 0.
      VectorX<AD> d(nv), v(nv), a(nv), q(model.nq);
      for (int i = 0; i < nv; ++i) {
        d[i] = AD(0.0, Eigen::VectorXd::Unit(2 * nv, i));
        v[i] = AD(s.v[i], Eigen::VectorXd::Unit(2 * nv, nv + i));
        a[i] = AD(s.a[i], Eigen::VectorXd::Zero(2 * nv));
      }
      const VectorX<AD> q0 = s.q.cast<AD>();
      integrate(model, q0, d, q);
      const VectorX<AD>& tau = rnea(model, ad, q, v, a);
      Eigen::MatrixXd Jq(nv, nv), Jv(nv, nv);
      for (int i = 0; i < nv; ++i) {
        Jq.row(i) = tau[i].derivatives().head(nv).transpose();
        Jv.row(i) = tau[i].derivatives().tail(nv).transpose();
        CHECK(std::abs(tau[i].value() - data.tau[i]) < 1e-10 * std::max(1.0, std::abs(data.tau[i])));
      }
      // Both are exact derivatives evaluated in double: agreement to round-off (1e-10 relative).
      CHECK(test::relativeError(data.dtau_dq, Jq) < 1e-10);
      CHECK(test::relativeError(data.dtau_dv, Jv) < 1e-10);
    }
  }
}

TEST_CASE("derivative of J^T lambda agrees with central differences", "[dynamics]") {
  for (const std::string& yaml : test::allRobotYamls()) {
    const Model model = buildModel(loadRobotDescription(yaml));
    Data data(model), fd(model);
    std::mt19937 rng(17);
    std::normal_distribution<double> n(0.0, 50.0);  // N, a typical foot force
    std::vector<int> frames = model.contact_frames;
    frames.insert(frames.end(), model.end_effector_frames.begin(), model.end_effector_frames.end());
    double worst = 0;
    Eigen::MatrixXd Jf(6, model.nv);
    for (int trial = 0; trial < 10; ++trial) {
      const test::State s = test::randomState(model, rng);
      for (int frame : frames) {
        const Eigen::Vector3d lambda(n(rng), n(rng), n(rng));
        Eigen::MatrixXd D = Eigen::MatrixXd::Zero(model.nv, model.nv);
        forwardKinematics(model, data, s.q);
        addJacobianTransposeForceDerivative(model, data, frame, lambda, D);
        const Eigen::MatrixXd Dfd = centralDifferenceTangent(model, s.q, [&](const Eigen::VectorXd& q) {
          forwardKinematics(model, fd, q);
          frameJacobian(model, fd, frame, ReferenceFrame::LOCAL_WORLD_ALIGNED, Jf);
          return Eigen::VectorXd(Jf.topRows<3>().transpose() * lambda);
        });
        worst = std::max(worst, test::relativeError(D, Dfd));
        // "adds": a second call doubles the result (same deterministic sums: exactly).
        const Eigen::MatrixXd once = D;
        addJacobianTransposeForceDerivative(model, data, frame, lambda, D);
        CHECK((D - 2 * once).norm() == 0.0);
      }
    }
    WARN(yaml << ": worst relative error of d(J^T lambda)/dq vs central differences: " << worst);
    CHECK(worst < kFdTolerance);
  }
}

TEST_CASE("every algorithm instantiates with AutoDiffScalar and returns the double values", "[dynamics][autodiff]") {
  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  const Model model = buildModel(loadRobotDescription(test::robotYaml("quadruped_arm")));
  Data data(model);
  DataTpl<AD> ad(model);
  std::mt19937 rng(19);
  const test::State s = test::randomState(model, rng);
  const VectorX<AD> q = s.q.cast<AD>(), v = s.v.cast<AD>(), a = s.a.cast<AD>();
  auto values = [](const MatrixX<AD>& m) {
    Eigen::MatrixXd r(m.rows(), m.cols());
    for (Eigen::Index i = 0; i < m.size(); ++i) r(i) = m(i).value();
    return r;
  };
  // Same operations on the same values: identical up to expression-order round-off (1e-13).
  CHECK(test::relativeError(values(crba(model, ad, q)), crba(model, data, s.q)) < 1e-13);
  CHECK(test::relativeError(values(nonLinearEffects(model, ad, q, v)), nonLinearEffects(model, data, s.q, s.v)) < 1e-13);
  CHECK(test::relativeError(values(computeGravity(model, ad, q)), computeGravity(model, data, s.q)) < 1e-13);
  computeRNEADerivatives(model, ad, q, v, a);
  computeRNEADerivatives(model, data, s.q, s.v, s.a);
  CHECK(test::relativeError(values(ad.dtau_dq), data.dtau_dq) < 1e-13);
  forwardKinematics(model, ad, q, v);
  forwardKinematics(model, data, s.q, s.v);
  Matrix6X<AD> Jad(6, model.nv), dqad(6, model.nv), dvad(6, model.nv);
  Eigen::MatrixXd J(6, model.nv), dq(6, model.nv), dv(6, model.nv);
  const int ee = model.end_effector_frames.at(0);
  frameJacobian(model, ad, ee, ReferenceFrame::LOCAL, Jad);
  frameJacobian(model, data, ee, ReferenceFrame::LOCAL, J);
  CHECK(test::relativeError(values(Jad), J) < 1e-13);
  frameVelocityDerivatives(model, ad, ee, dqad, dvad);
  frameVelocityDerivatives(model, data, ee, dq, dv);
  CHECK(test::relativeError(values(dqad), dq) < 1e-13);
  const Vec3<AD> com = centerOfMass(model, ad, q);
  CHECK((Eigen::Vector3d(com[0].value(), com[1].value(), com[2].value()) - centerOfMass(model, data, s.q)).norm() < 1e-13);
}
