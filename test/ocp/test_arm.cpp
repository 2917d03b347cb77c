// The quadruped with the arm tracks an end-effector target while standing.
#include <catch2/catch.hpp>

#include "model/kinematics.hpp"
#include "ocp_test_util.hpp"
#include "plan_checks.hpp"
#include "ocp/solver.hpp"

using namespace splitmpc;

TEST_CASE("arm: the end effector reaches a target while the robot stands", "[arm]") {
  const model::RobotDescription robot = model::loadRobotDescription(test::robotYaml("quadruped_arm"));
  const ocp::OcpSettings settings = test::settingsWithNodes(50);
  const ocp::OcpProblem problem(robot, ocp::centralized(model::buildModel(robot)), settings);
  const model::Model& md = problem.model;
  REQUIRE(md.end_effector_frames.size() == 1);
  ocp::SubsystemSolver solver(problem);
  ocp::Reference ref = ocp::standingReference(robot, md, settings.nodes);
  // Target 15 cm forward, 10 cm left and 5 cm down from the nominal end-effector position.
  const Eigen::Vector3d start = ref.end_effector_position[0].col(0);
  const Eigen::Vector3d target = start + Eigen::Vector3d(0.15, 0.10, -0.05);
  ref.end_effector_position[0].colwise() = target;
  ref.end_effector_active[0] = true;
  const Eigen::VectorXd q0 = robot.nominalConfiguration();
  const ocp::SolveResult r = solver.solve(q0, Eigen::VectorXd::Zero(md.nv), ref, ocp::makeParameters(problem),
                                          ocp::StartMode::Cold);
  INFO("status " << r.status << ", iterations " << r.iterations << ", violation " << r.primal_infeasibility);
  REQUIRE(r.accepted);
  CHECK(r.status == Ipopt::Solve_Succeeded);
  const test::PlanReport rep = test::checkPlan(solver, ref);
  WARN(rep.summary());
  CHECK(rep.dynamics <= 1e-6);
  CHECK(rep.stance_velocity <= 1e-6);
  CHECK(rep.friction <= 1e-6);
  CHECK(rep.torque_limits <= 1e-6);
  CHECK(rep.joint_limits <= 1e-6);

  model::Data data(md);
  Eigen::VectorXd q, v;
  std::ostringstream os;
  os << "end-effector error (m) per 10 nodes:";
  double err_end = 0.0;
  for (int k = 0; k <= settings.nodes; ++k) {
    solver.planState(k, q, v);
    model::forwardKinematics(md, data, q);
    const double e = (model::updateFramePlacement(md, data, md.end_effector_frames[0]).p - target).norm();
    if (k % 10 == 0) os << ' ' << e;
    if (k == settings.nodes) err_end = e;
  }
  solver.planState(settings.nodes, q, v);
  os << "; base moved " << (q.head<3>() - q0.head<3>()).norm() << " m";
  WARN(os.str());
  // Started 0.187 m away; the soft target (weight 3000 / m^2, 10x at the last node) is reached
  // within 1 cm by the end of the 0.5 s horizon.
  CHECK((start - target).norm() > 0.18);
  CHECK(err_end <= 0.01);
}
