// The dynamics core against MuJoCo 2.2 (an independent implementation fed by the MJCF that
// simulator/mjcf generates from the same robot description): for 100 seeded random states of each
// robot, M(q), b(q, v), contact and end-effector positions and Jacobians must agree.
//
// Conventions mapped: MuJoCo's free-joint qvel is [R v_lin; omega] (world linear velocity) and its
// joints are in tree order. With v_mj = P v, P = blkdiag(R, I, joint permutation):
//   M = P^T M_mj P,  b = P^T (b_mj + M_mj dP v)  with dP v = [R (omega x v_lin); 0; 0]
// (our base linear velocity lives in the moving base frame, whose rotation MuJoCo's world-frame
// coordinate does not see), and J = J_mj P for Jacobians.
//
// The MJCF gives MuJoCo each body's principal inertia and axes (diagonalized to double precision
// by simulator/mjcf), so the compiled model is compared as it is.

#include <catch2/catch.hpp>

#include <random>
#include <sstream>

#include <Eigen/Geometry>

#include <mujoco/mujoco.h>

#include "model/dynamics.hpp"
#include "model/kinematics.hpp"
#include "simulator/mjcf.hpp"
#include "test_util.hpp"

using namespace splitmpc;
using namespace splitmpc::model;

namespace {

struct MujocoOracle {
  simulator::MjModelPtr m;
  simulator::MjDataPtr d;
  simulator::MujocoMap map;
  Eigen::MatrixXd P;  // nv x nv (ours -> MuJoCo velocity)

  explicit MujocoOracle(const RobotDescription& robot)
      : m(simulator::loadMujocoModel(robot)), d(mj_makeData(m.get())), map(simulator::mapMujocoModel(*m, robot)) {}

  void set(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    map.toMujoco(q, v, d->qpos, d->qvel);
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = 0.0;
    mj_forward(m.get(), d.get());
    const int nv = m->nv;
    P = Eigen::MatrixXd::Zero(nv, 6 + map.nj());
    const Eigen::Matrix3d R = quaternionToRotation<double>(q[3], q[4], q[5], q[6]);
    P.block<3, 3>(map.base_dof_adr, 0) = R;
    P.block<3, 3>(map.base_dof_adr + 3, 3).setIdentity();
    for (int j = 0; j < map.nj(); ++j) P(map.joint_dof_adr[static_cast<std::size_t>(j)], 6 + j) = 1.0;
  }
  Eigen::MatrixXd massMatrix() const {
    Eigen::Matrix<mjtNum, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> full(m->nv, m->nv);
    mj_fullM(m.get(), full.data(), d->qM);
    return full;
  }
  Eigen::VectorXd bias() const { return Eigen::Map<const Eigen::VectorXd>(d->qfrc_bias, m->nv); }
  /// 6 x nv(MuJoCo) [jacp; jacr] of the origin of `site` (world axes).
  Eigen::MatrixXd siteJacobian(int site) const {
    Eigen::Matrix<mjtNum, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jp(3, m->nv), jr(3, m->nv);
    mj_jacSite(m.get(), d.get(), jp.data(), jr.data(), site);
    Eigen::MatrixXd J(6, m->nv);
    J << jp, jr;
    return J;
  }
  Eigen::Vector3d sitePosition(int site) const { return Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * site); }
};

}  // namespace

TEST_CASE("M, b, frame positions and Jacobians agree with MuJoCo on 100 random states", "[mujoco]") {
  // The published robots of example-robot-data (solo12, anymal_c, anymal_kinova) as well: massless
  // frames and fixed chains folded into their bodies, inertias with off-diagonal terms.
  for (const std::string& yaml : {test::robotYaml("quadruped"), test::robotYaml("quadruped_arm"), test::vendorYaml(),
                                  test::robotYaml("solo12"), test::robotYaml("anymal_c"), test::robotYaml("anymal_kinova")}) {
    DYNAMIC_SECTION(yaml) {
      const RobotDescription robot = loadRobotDescription(yaml);
      const Model model = buildModel(robot);
      Data data(model);
      MujocoOracle mj(robot);
      REQUIRE(mj.m->nv == model.nv);
      REQUIRE(mj.m->nq == model.nq);
      // A joint without position limits (continuous) is an unlimited hinge, the others are limited.
      for (int j = 0; j < model.nj; ++j)
        CHECK((mj.m->jnt_limited[mj.map.joint_id[static_cast<std::size_t>(j)]] != 0) ==
              robot.limits[static_cast<std::size_t>(j)].positionLimited());
      std::mt19937 rng(20240503);
      double worst_M = 0, worst_b = 0, worst_p = 0, worst_J = 0;
      Eigen::MatrixXd Jf(6, model.nv);
      for (int trial = 0; trial < 100; ++trial) {
        const test::State s = test::randomState(model, rng);
        mj.set(s.q, s.v);

        const Eigen::MatrixXd Mmj = mj.massMatrix();
        const Eigen::MatrixXd M_expected = mj.P.transpose() * Mmj * mj.P;
        crba(model, data, s.q);
        worst_M = std::max(worst_M, test::relativeError(data.M, M_expected));

        Eigen::VectorXd dPv = Eigen::VectorXd::Zero(model.nv);
        const Eigen::Matrix3d R = quaternionToRotation<double>(s.q[3], s.q[4], s.q[5], s.q[6]);
        dPv.segment<3>(mj.map.base_dof_adr) = R * s.v.segment<3>(3).cross(s.v.head<3>());
        const Eigen::VectorXd b_expected = mj.P.transpose() * (mj.bias() + Mmj * dPv);
        nonLinearEffects(model, data, s.q, s.v);
        worst_b = std::max(worst_b, test::relativeError(data.nle, b_expected));

        forwardKinematics(model, data, s.q);
        std::vector<std::pair<int, int>> frames;  // (our frame, MuJoCo site)
        for (std::size_t c = 0; c < robot.contacts.size(); ++c)
          frames.emplace_back(model.contact_frames[c], mj.map.contact_site[c]);
        for (std::size_t e = 0; e < robot.end_effectors.size(); ++e)
          frames.emplace_back(model.end_effector_frames[e], mj.map.end_effector_site[e]);
        for (const auto& [frame, site] : frames) {
          frameJacobian(model, data, frame, ReferenceFrame::LOCAL_WORLD_ALIGNED, Jf);
          worst_J = std::max(worst_J, test::relativeError(Jf, mj.siteJacobian(site) * mj.P));
          worst_p = std::max(worst_p, test::relativeError(data.oMf[static_cast<std::size_t>(frame)].p,
                                                          mj.sitePosition(site)));
        }
      }
      // Both sides evaluate the same rigid-body model in double precision with different
      // algorithms; 1e-8 (relative to the Frobenius norm, floor 1) leaves room for the ~1e-13
      // round-off of an 18-24-body tree while catching any modelling difference (a wrong inertia
      // term or frame shows up at 1e-3 or above).
      INFO(yaml << ": worst relative errors M " << worst_M << ", b " << worst_b << ", positions "
                      << worst_p << ", Jacobians " << worst_J);
      CHECK(worst_M < 1e-8);
      CHECK(worst_b < 1e-8);
      CHECK(worst_p < 1e-8);
      CHECK(worst_J < 1e-8);
      WARN(yaml << ": worst relative errors vs MuJoCo: M " << worst_M << ", b " << worst_b
                      << ", positions " << worst_p << ", Jacobians " << worst_J);
    }
  }
}

TEST_CASE("integrate(q, v dt) is MuJoCo's qpos integration", "[mujoco][configuration]") {
  // The OCP integrates with model::integrate and the simulator with mj_integratePos: they must
  // describe the same motion for the same v (converted with the robots helper's MujocoMap).
  for (const std::string robot_name : {"quadruped", "quadruped_arm"}) {
    const RobotDescription robot = loadRobotDescription(test::robotYaml(robot_name));
    const Model model = buildModel(robot);
    MujocoOracle mj(robot);
    std::mt19937 rng(41);
    double worst = 0;
    for (int trial = 0; trial < 100; ++trial) {
      const test::State s = test::randomState(model, rng);
      for (double dt : {1e-3, 0.02, 0.1}) {
        mj.map.toMujoco(s.q, s.v, mj.d->qpos, mj.d->qvel);
        mj_integratePos(mj.m.get(), mj.d->qpos, mj.d->qvel, dt);
        Eigen::VectorXd q_mj(model.nq), v_unused(model.nv);
        mj.map.fromMujoco(mj.d->qpos, mj.d->qvel, q_mj, v_unused);
        const Eigen::VectorXd q1 = integrate(model, s.q, Eigen::VectorXd(s.v * dt));
        // Same quaternion up to sign; MuJoCo renormalizes, which changes nothing beyond 1e-15.
        Eigen::VectorXd diff = q1 - q_mj;
        if ((q1.segment<4>(3) + q_mj.segment<4>(3)).norm() < diff.segment<4>(3).norm())
          diff.segment<4>(3) = q1.segment<4>(3) + q_mj.segment<4>(3);
        worst = std::max(worst, diff.norm());
      }
    }
    WARN(robot_name << ": worst |integrate - mj_integratePos| = " << worst);
    // Closed-form rotations on both sides: round-off only (1e-12 absolute on O(1) entries).
    CHECK(worst < 1e-12);
  }
}
