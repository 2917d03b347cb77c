// Trot over the horizon (the closed loop's gait, config/gait.yaml; duty 0.65, diagonal pairs, the
// quadruped's 1.35 Hz and 0.1 m): swing feet reach the step height, stance feet stay put, and every
// constraint holds on the plan.
#include <catch2/catch.hpp>

#include "common/gait_reference.hpp"
#include "model/kinematics.hpp"
#include "ocp_test_util.hpp"
#include "plan_checks.hpp"
#include "ocp/solver.hpp"

using namespace splitmpc;

TEST_CASE("trot: swing feet reach the step height and stance feet stay put", "[trot]") {
  const model::RobotDescription robot = model::loadRobotDescription(test::robotYaml("quadruped"));
  const ocp::OcpSettings settings = test::settingsWithNodes(50);
  const ocp::OcpProblem problem(robot, ocp::centralized(model::buildModel(robot)), settings);
  const model::Model& md = problem.model;
  ocp::SubsystemSolver solver(problem);
  // t0 = 0.2 s: LF/RH swing during phases [0.65, 1) = t in [0.48, 0.74) s (nodes 28..49 of the
  // horizon, mid-swing at node 41), RF/LH swing t in [0.11, 0.37) s (nodes 0..16, mid-swing 6) -
  // both pairs lift, one from the measured stance start, and LF/RH touch down at node 50.
  const double t0 = 0.2;
  const Eigen::VectorXd q0 = robot.nominalConfiguration();
  test::ShippedGait gait(robot, md, settings.nodes, settings.dt);
  const ocp::Reference ref = gait.at(t0);
  const Eigen::VectorXd v0 = Eigen::VectorXd::Zero(md.nv);
  const ocp::SolveResult r = solver.solve(q0, v0, ref, ocp::makeParameters(problem), ocp::StartMode::Cold);
  INFO("status " << r.status << ", iterations " << r.iterations << ", violation " << r.primal_infeasibility);
  REQUIRE(r.accepted);
  CHECK(r.status == Ipopt::Solve_Succeeded);

  const test::PlanReport rep = test::checkPlan(solver, ref);
  WARN(rep.summary());
  CHECK(rep.dynamics <= 1e-6);
  CHECK(rep.integration <= 1e-6);
  CHECK(rep.friction <= 1e-6);
  CHECK(rep.stance_velocity <= 1e-6);
  CHECK(rep.touchdown_height <= 1e-6);
  CHECK(rep.swing_height <= 1e-6);
  CHECK(rep.torque_limits <= 1e-6);
  CHECK(rep.joint_limits <= 1e-6);

  // Per contact: highest swing-foot height above its nominal (ground) height, and the largest
  // horizontal slip of a stance foot from where its stance began within the horizon.
  const Eigen::Matrix3Xd nominal = ocp::nominalFootPositions(robot, md);
  model::Data data(md);
  Eigen::VectorXd q, v;
  std::ostringstream os;
  for (int c = 0; c < static_cast<int>(md.contact_frames.size()); ++c) {
    const int f = md.contact_frames[static_cast<std::size_t>(c)];
    double peak = -1.0, slip = 0.0;
    bool swung = false;
    Eigen::Vector3d anchor = Eigen::Vector3d::Constant(std::nan(""));
    for (int k = 0; k <= settings.nodes; ++k) {
      solver.planState(k, q, v);
      model::forwardKinematics(md, data, q);
      const Eigen::Vector3d p = model::updateFramePlacement(md, data, f).p;
      if (!ref.stance(c, k)) {
        swung = true;
        peak = std::max(peak, p[2] - nominal(2, c));
        anchor.setConstant(std::nan(""));
      } else {
        if (std::isnan(anchor[0])) anchor = p;
        slip = std::max(slip, (p - anchor).head<2>().norm());
      }
    }
    os << robot.contacts[static_cast<std::size_t>(c)].name << ": swing peak " << peak << " m, stance slip " << slip << " m; ";
    INFO(os.str());
    REQUIRE(swung);
    // Step height 0.1 m reference, tracked by a soft cost (weight 5000 / m^2 on z): within 1 cm.
    CHECK(peak >= gait.generator().stepHeight() - 0.01);
    CHECK(peak <= gait.generator().stepHeight() + 0.01);
    // The stance rows impose zero foot velocity at every node; semi-implicit Euler moves the foot
    // only to second order in dt: below 1 mm over a stance.
    CHECK(slip <= 1e-3);
  }
  WARN(os.str());
}
