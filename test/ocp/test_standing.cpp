// Standing: from a perturbed standing state (base 3 cm low, rolled 0.05 rad, random base twist of
// about 0.1 m/s and rad/s, feet on the ground), the centralized plan returns the base to its
// reference height and every constraint holds on the returned plan, checked here with the model
// directly (not through the NLP's own rows and not only through Ipopt's status).
#include <catch2/catch.hpp>

#include <iostream>

#include "model/dynamics.hpp"
#include "ocp_test_util.hpp"
#include "plan_checks.hpp"
#include "ocp/solver.hpp"

using namespace splitmpc;

TEST_CASE("standing: the plan returns the base to its height and satisfies every constraint", "[standing]") {
  const model::RobotDescription robot = model::loadRobotDescription(test::robotYaml("quadruped"));
  ocp::OcpSettings settings = test::settingsWithNodes(50);
  const model::Model model0 = model::buildModel(robot);
  const ocp::OcpProblem problem(robot, ocp::centralized(model0), settings);
  ocp::SubsystemSolver solver(problem);
  std::mt19937 rng(42);
  Eigen::VectorXd q0, v0;
  test::perturbedStanding(robot, problem.model, 0.03, 0.05, 0.1, rng, q0, v0);
  const ocp::Reference ref = ocp::standingReference(robot, problem.model, settings.nodes);
  const ocp::OcpParameters par = ocp::makeParameters(problem);

  const ocp::SolveResult r = solver.solve(q0, v0, ref, par, ocp::StartMode::Cold);
  INFO("status " << r.status << ", iterations " << r.iterations << ", violation " << r.primal_infeasibility
                 << ", solve " << r.solve_seconds << " s");
  REQUIRE(r.accepted);
  CHECK(r.status == Ipopt::Solve_Succeeded);

  const test::PlanReport rep = test::checkPlan(solver, ref);
  WARN(rep.summary());
  // 1e-6: the brief's bound; Ipopt stops at constr_viol_tol = 1e-8 on these rows.
  CHECK(rep.dynamics <= 1e-6);         // N s (dt * inverse-dynamics residual)
  CHECK(rep.integration <= 1e-6);      // m, rad
  CHECK(rep.friction <= 1e-6);         // N
  CHECK(rep.stance_velocity <= 1e-6);  // m/s
  CHECK(rep.touchdown_height <= 1e-6); // m (no touch-down while standing: 0)
  CHECK(rep.swing_height <= 1e-6);     // m
  CHECK(rep.torque_limits <= 1e-6);    // Nm
  CHECK(rep.joint_limits <= 1e-6);     // rad, rad/s
  // Stance heights between touch-downs follow from the Baumgarte rows (not imposed): the feet
  // start on the ground and the second-order drift of semi-implicit Euler stays below 0.1 mm.
  CHECK(rep.stance_height <= 1e-4);

  Eigen::VectorXd q, v;
  solver.planState(settings.nodes, q, v);
  const double z_ref = ref.base_position(2, settings.nodes);
  INFO("base height: start " << q0[2] << " m, end " << q[2] << " m, reference " << z_ref << " m");
  // Started 3 cm low: within 2 mm of the reference at the end of the 0.5 s horizon (the cost
  // trades the last millimetres against torque and posture terms).
  CHECK(std::abs(q[2] - z_ref) <= 2e-3);
  CHECK(std::abs(q0[2] - z_ref) >= 0.029);
}

TEST_CASE("standing: a failed or non-finite solve is not handed on", "[standing]") {
  const model::RobotDescription robot = model::loadRobotDescription(test::robotYaml("quadruped"));
  const ocp::OcpSettings settings = test::settingsWithNodes(20);
  const ocp::OcpProblem problem(robot, ocp::centralized(model::buildModel(robot)), settings);
  ocp::SubsystemSolver solver(problem);
  std::mt19937 rng(8);
  Eigen::VectorXd q0, v0;
  test::perturbedStanding(robot, problem.model, 0.02, 0.0, 0.05, rng, q0, v0);
  ocp::Reference ref = ocp::standingReference(robot, problem.model, settings.nodes);
  const ocp::OcpParameters par = ocp::makeParameters(problem);
  REQUIRE(solver.solve(q0, v0, ref, par, ocp::StartMode::Cold).accepted);
  const Eigen::VectorXd plan = solver.solution();

  // A NaN in the reference makes the cost non-finite: Ipopt fails, the plan is kept.
  ocp::Reference bad = ref;
  bad.base_position(2, 5) = std::nan("");
  const ocp::SolveResult r1 = solver.solve(q0, v0, bad, par, ocp::StartMode::Warm);
  INFO("status " << r1.status);
  CHECK_FALSE(r1.accepted);
  CHECK(solver.solution() == plan);

  // One iteration from a cold start leaves a large violation: not handed on either.
  const ocp::SolveResult r2 = solver.solve(q0, v0, ref, par, ocp::StartMode::Cold, 1);
  INFO("violation after 1 cold iteration " << r2.primal_infeasibility);
  CHECK(r2.primal_infeasibility > settings.accept_infeasibility);
  CHECK_FALSE(r2.accepted);
  CHECK(solver.solution() == plan);
}

TEST_CASE("standing: the limited-memory Hessian option solves the same problem", "[standing]") {
  const model::RobotDescription robot = model::loadRobotDescription(test::robotYaml("quadruped"));
  ocp::OcpSettings settings = test::settingsWithNodes(20);
  settings.hessian = ocp::HessianMode::LimitedMemory;
  settings.linear_solver = ocp::LinearSolver::Mumps;  // the Riccati path takes the Gauss-Newton Hessian only
  settings.cold_max_iter = 300;
  const ocp::OcpProblem problem(robot, ocp::centralized(model::buildModel(robot)), settings);
  ocp::SubsystemSolver solver(problem);
  std::mt19937 rng(8);
  Eigen::VectorXd q0, v0;
  test::perturbedStanding(robot, problem.model, 0.02, 0.0, 0.05, rng, q0, v0);
  const ocp::Reference ref = ocp::standingReference(robot, problem.model, settings.nodes);
  const ocp::SolveResult r = solver.solve(q0, v0, ref, ocp::makeParameters(problem), ocp::StartMode::Cold);
  WARN("limited-memory: status " << r.status << ", iterations " << r.iterations << ", violation " << r.primal_infeasibility);
  CHECK(r.accepted);
  CHECK(r.primal_infeasibility <= 1e-6);
}
