// The Riccati path under Ipopt against the MUMPS path on the centralized OCP of both robots
// (config/ocp.yaml, N = 50): a cold solve and 40 warm MPC cycles of a trot with perturbed states
// give the same Ipopt iterations, objective and primal-dual solution (1e-6 relative, the multipliers
// 1.5e-6: both paths solve each Newton system to about 1e-9 and Ipopt's filter line search takes the
// same steps; the bound leaves room for the rounding of 40 chained cycles), and at most 1 % of the systems go to
// the general solver (a reduced Hessian not positive definite, or a solve above the residual
// bound: StageKktSolver). Every Riccati solve handed to Ipopt has a residual in Ipopt's own
// augmented system below 1e-9 by Ipopt's ratio ||K s - r|| / (min(||s||, 1e6 ||r||) + ||r||) (max
// norms; kkt::kResidualRatioMax, which both paths refine to); MUMPS's own solves of the same kind of systems (10 further
// warm cycles with every system handed to it) are reported beside it (about 2e-9 to 7e-9: with
// barrier terms up to about 1e10 in K, Ipopt refines them).
#include <catch2/catch.hpp>

#include <random>

#include "common/gait_reference.hpp"
#include "ocp_test_util.hpp"
#include "ocp/kkt_solver.hpp"
#include "ocp/solver.hpp"

using namespace splitmpc;

namespace {

double relativeGap(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

void comparePaths(const std::string& robot_name) {
  const model::RobotDescription robot = model::loadRobotDescription(test::robotYaml(robot_name));
  ocp::OcpSettings s = ocp::loadOcpSettings(ocp::defaultOcpSettingsPath());
  ocp::OcpSettings sm = s, sr = s;
  sm.linear_solver = ocp::LinearSolver::Mumps;
  sr.linear_solver = ocp::LinearSolver::Riccati;
  const model::Model model = model::buildModel(robot);
  const ocp::OcpProblem pm(robot, ocp::centralized(model), sm), pr(robot, ocp::centralized(model), sr);
  ocp::SubsystemSolver mumps(pm), riccati(pr);
  riccati.setResidualCheck(true);
  const ocp::OcpParameters par = ocp::makeParameters(pm);
  std::mt19937 rng(21);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd q = robot.nominalConfiguration(), v = Eigen::VectorXd::Zero(model.nv);
  const double t0 = 0.2;
  test::ShippedGait gait(robot, model, s.nodes, s.dt);
  ocp::Reference ref = gait.at(t0);
  double worst_x = 0.0, worst_dual = 0.0;
  int iterations = 0, rejected = 0;
  for (int cycle = 0; cycle <= 40; ++cycle) {
    const ocp::StartMode mode = cycle == 0 ? ocp::StartMode::Cold : ocp::StartMode::Warm;
    if (cycle > 0) {
      mumps.planState(1, q, v);
      for (int d = 0; d < 6; ++d) v[d] += 0.02 * n(rng);  // a push-like disturbance of the base twist
      mumps.shift();
      riccati.shift();
      ref = gait.at(t0 + cycle * s.dt);
    }
    const ocp::SolveResult rm = mumps.solve(q, v, ref, par, mode);
    const ocp::SolveResult rr = riccati.solve(q, v, ref, par, mode);
    INFO(robot_name << " cycle " << cycle);
    CHECK(rr.accepted == rm.accepted);  // a rejected solve (the previous plan kept) must be rejected by both
    rejected += rm.accepted ? 0 : 1;
    CHECK(rr.iterations == rm.iterations);
    CHECK(std::abs(rr.objective - rm.objective) <= 1e-6 * std::max(1.0, std::abs(rm.objective)));
    const ocp::OcpNlp::Result& a = riccati.nlp().result();
    const ocp::OcpNlp::Result& b = mumps.nlp().result();
    worst_x = std::max(worst_x, relativeGap(a.x, b.x));
    worst_dual = std::max({worst_dual, relativeGap(a.lambda, b.lambda), relativeGap(a.z_l, b.z_l), relativeGap(a.z_u, b.z_u)});
    iterations += rm.iterations;
  }
  const ocp::KktStatistics& st = *riccati.kktStatistics();
  WARN(robot_name << ": " << iterations << " Ipopt iterations, " << rejected << " solves rejected; largest relative gap x " << worst_x << ", multipliers "
                  << worst_dual << "; " << st.factorizations << " Riccati factorizations, " << st.solves << " solves, "
                  << st.wrong_inertia << " not positive definite, " << st.inaccurate << " inaccurate, " << st.fallback_calls
                  << " systems to MUMPS; largest relative residual " << st.max_relative_residual);
  const long fallbacks = st.fallback_calls;
  const double riccati_residual = st.max_relative_residual;
  // The same residual measure on MUMPS's solves of the same systems (a further 10 warm cycles with
  // every system handed to it): the floor that rounding puts on this measure for these matrices.
  riccati.kktSolver()->setForceFallback(true);
  for (int cycle = 41; cycle <= 50; ++cycle) {
    riccati.planState(1, q, v);
    riccati.shift();
    ref = gait.at(t0 + cycle * s.dt);
    riccati.solve(q, v, ref, par, ocp::StartMode::Warm);
  }
  WARN(robot_name << ": largest residual ratio of MUMPS's solves " << st.max_fallback_residual);
  CHECK(worst_x <= 1e-6);
  // 1.5e-6 for the multipliers: the arm's gap (its one inaccurate Riccati solve goes to MUMPS) moves
  // with the references' last bit: 6.6e-7 on ocp::trotReference, 1.35e-6 on the gait generator's trot
  // (the same references but for 2e-16 m in the feet); the quadruped's stays at 6e-10.
  CHECK(worst_dual <= 1.5e-6);
  CHECK(riccati_residual <= 1e-9);  // the requirement (issue 25), whatever kkt::kResidualRatioMax is set to
  CHECK(st.solves > 0);
  CHECK(fallbacks * 100 <= st.factorizations);
}

}  // namespace

TEST_CASE("kkt solver: the Riccati path takes the MUMPS path's iterates, quadruped centralized", "[kkt_solver]") {
  comparePaths("quadruped");
}

TEST_CASE("kkt solver: the Riccati path takes the MUMPS path's iterates, quadruped with arm centralized", "[kkt_solver]") {
  comparePaths("quadruped_arm");
}
