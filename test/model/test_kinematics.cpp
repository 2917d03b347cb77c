// Tests of model/kinematics.hpp: frame Jacobians in the three reference frames, frame velocities,
// and the derivatives of frame position and velocity, against central differences.

#include <catch2/catch.hpp>

#include <random>

#include "model/configuration.hpp"
#include "model/kinematics.hpp"
#include "test_util.hpp"

using namespace splitmpc;
using namespace splitmpc::model;

namespace {

/// Central-difference step (m, rad, m/s): truncation h^2 ~ 1e-12 and round-off eps / h ~ 1e-10
/// relative, both far below the 1e-5 tolerance of the issue.
constexpr double kStep = 1e-6;
constexpr double kFdTolerance = 1e-5;

/// Rotation vector (world) of R1 R0^T.
Eigen::Vector3d worldRotation(const Eigen::Matrix3d& R0, const Eigen::Matrix3d& R1) {
  const Eigen::Quaterniond dq(R1 * R0.transpose());
  return quaternionLog<double>(dq.w(), Eigen::Vector3d(dq.x(), dq.y(), dq.z()));
}

std::vector<int> testedFrames(const Model& model) {
  std::vector<int> frames;
  for (std::size_t f = 0; f < model.frames.size(); ++f) frames.push_back(static_cast<int>(f));
  return frames;
}

}  // namespace

TEST_CASE("frame Jacobians are the derivatives of frame placements along the tangent of q", "[kinematics]") {
  for (const std::string& yaml : test::allRobotYamls()) {
    const Model model = buildModel(loadRobotDescription(yaml));
    Data data(model), fd(model);
    std::mt19937 rng(3);
    double worst = 0;
    Eigen::MatrixXd J(6, model.nv), Jw(6, model.nv), Jl(6, model.nv);
    for (int trial = 0; trial < 5; ++trial) {
      const test::State s = test::randomState(model, rng);
      forwardKinematics(model, data, s.q);
      for (int frame : testedFrames(model)) {
        frameJacobian(model, data, frame, ReferenceFrame::LOCAL_WORLD_ALIGNED, J);
        const SE3 oMf = data.oMf[static_cast<std::size_t>(frame)];
        Eigen::MatrixXd D(6, model.nv);
        for (int k = 0; k < model.nv; ++k) {
          Eigen::VectorXd e = Eigen::VectorXd::Zero(model.nv);
          e[k] = kStep;
          forwardKinematics(model, fd, integrate(model, s.q, e));
          const SE3 p = updateFramePlacement(model, fd, frame);
          forwardKinematics(model, fd, integrate(model, s.q, Eigen::VectorXd(-e)));
          const SE3 m = updateFramePlacement(model, fd, frame);
          D.col(k).head<3>() = (p.p - m.p) / (2 * kStep);
          D.col(k).tail<3>() = (worldRotation(oMf.R, p.R) - worldRotation(oMf.R, m.R)) / (2 * kStep);
        }
        worst = std::max(worst, test::relativeError(J, D));
        // The other reference frames are the same motion re-expressed (exact algebra: 1e-12).
        frameJacobian(model, data, frame, ReferenceFrame::WORLD, Jw);
        frameJacobian(model, data, frame, ReferenceFrame::LOCAL, Jl);
        for (int k = 0; k < model.nv; ++k) {
          Eigen::VectorXd lwa(6);
          lwa << Jw.col(k).head<3>() + Jw.col(k).tail<3>().cross(oMf.p), Jw.col(k).tail<3>();
          CHECK((lwa - J.col(k)).norm() < 1e-12);
          CHECK((oMf.actInvMotion(Jw.col(k)) - Jl.col(k)).norm() < 1e-12);
        }
      }
    }
    WARN(yaml << ": worst relative error of frame Jacobians vs central differences: " << worst);
    CHECK(worst < kFdTolerance);
  }
}

TEST_CASE("frame velocities equal J v in every reference frame", "[kinematics]") {
  for (const std::string& yaml : test::allRobotYamls()) {
    const Model model = buildModel(loadRobotDescription(yaml));
    Data data(model);
    std::mt19937 rng(5);
    Eigen::MatrixXd J(6, model.nv);
    for (int trial = 0; trial < 10; ++trial) {
      const test::State s = test::randomState(model, rng);
      forwardKinematics(model, data, s.q, s.v);
      for (int frame : testedFrames(model)) {
        for (ReferenceFrame rf : {ReferenceFrame::WORLD, ReferenceFrame::LOCAL, ReferenceFrame::LOCAL_WORLD_ALIGNED}) {
          frameJacobian(model, data, frame, rf, J);
          const Vec6<double> vf = frameVelocity(model, data, frame, rf);
          // Two evaluations of the same sums in a different order: 1e-12 relative.
          CHECK(test::relativeError(vf, J * s.v) < 1e-12);
        }
      }
    }
  }
}

TEST_CASE("frame velocity derivatives agree with central differences", "[kinematics]") {
  for (const std::string& yaml : test::allRobotYamls()) {
    const Model model = buildModel(loadRobotDescription(yaml));
    Data data(model), fd(model);
    std::mt19937 rng(9);
    double worst_q = 0, worst_v = 0;
    Eigen::MatrixXd dq(6, model.nv), dv(6, model.nv), J(6, model.nv);
    std::vector<int> frames = model.contact_frames;
    frames.insert(frames.end(), model.end_effector_frames.begin(), model.end_effector_frames.end());
    for (int trial = 0; trial < 10; ++trial) {
      const test::State s = test::randomState(model, rng);
      for (int frame : frames) {
        forwardKinematics(model, data, s.q, s.v);
        frameVelocityDerivatives(model, data, frame, dq, dv);
        frameJacobian(model, data, frame, ReferenceFrame::LOCAL_WORLD_ALIGNED, J);
        CHECK(test::relativeError(dv, J) < 1e-14);  // the same columns, computed the same way
        Eigen::MatrixXd Dq(6, model.nv), Dv(6, model.nv);
        for (int k = 0; k < model.nv; ++k) {
          Eigen::VectorXd e = Eigen::VectorXd::Zero(model.nv);
          e[k] = kStep;
          forwardKinematics(model, fd, integrate(model, s.q, e), s.v);
          const Vec6<double> qp = frameVelocity(model, fd, frame, ReferenceFrame::LOCAL_WORLD_ALIGNED);
          forwardKinematics(model, fd, integrate(model, s.q, Eigen::VectorXd(-e)), s.v);
          const Vec6<double> qm = frameVelocity(model, fd, frame, ReferenceFrame::LOCAL_WORLD_ALIGNED);
          Dq.col(k) = (qp - qm) / (2 * kStep);
          forwardKinematics(model, fd, s.q, Eigen::VectorXd(s.v + e));
          const Vec6<double> vp = frameVelocity(model, fd, frame, ReferenceFrame::LOCAL_WORLD_ALIGNED);
          forwardKinematics(model, fd, s.q, Eigen::VectorXd(s.v - e));
          const Vec6<double> vm = frameVelocity(model, fd, frame, ReferenceFrame::LOCAL_WORLD_ALIGNED);
          Dv.col(k) = (vp - vm) / (2 * kStep);
        }
        worst_q = std::max(worst_q, test::relativeError(dq, Dq));
        worst_v = std::max(worst_v, test::relativeError(dv, Dv));
      }
    }
    WARN(yaml << ": worst relative error of frame velocity derivatives vs central differences: d/dq "
              << worst_q << ", d/dv " << worst_v);
    CHECK(worst_q < kFdTolerance);
    CHECK(worst_v < kFdTolerance);
  }
}
