// Receding horizon on a trot: 20 shifted, warm-started solves (primal and dual solution moved by
// one node, ReOptimizeTNLP) stay feasible and need fewer Ipopt iterations than cold starts of the
// same problems (every other cycle, to keep the test short); with the MPC cap of settings.max_iter = 3 iterations they stay feasible too.
#include <catch2/catch.hpp>

#include <numeric>

#include "common/gait_reference.hpp"
#include "ocp_test_util.hpp"
#include "plan_checks.hpp"
#include "ocp/solver.hpp"

using namespace splitmpc;

namespace {

struct Loop {
  std::vector<int> warm_iterations, cold_iterations, cold_cycles;  // cold_cycles: index into warm_*
  std::vector<double> warm_violation;
  int accepted = 0;
};

/// 20 MPC cycles from standing into a trot: the next state is the plan's node 1 (a perfect
/// model) plus a small seeded push on the base twist, so that each cycle has something to correct.
Loop run(int warm_cap, bool with_cold) {
  const model::RobotDescription robot = model::loadRobotDescription(test::robotYaml("quadruped"));
  const ocp::OcpSettings settings = test::settingsWithNodes(50);
  const ocp::OcpProblem problem(robot, ocp::centralized(model::buildModel(robot)), settings);
  ocp::SubsystemSolver mpc(problem), cold(problem);
  const ocp::OcpParameters par = ocp::makeParameters(problem);
  std::mt19937 rng(2024);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd q = robot.nominalConfiguration(), v = Eigen::VectorXd::Zero(problem.model.nv);
  const double t0 = 0.2;
  test::ShippedGait gait(robot, problem.model, settings.nodes, settings.dt);
  ocp::Reference ref = gait.at(t0);
  const ocp::SolveResult first = mpc.solve(q, v, ref, par, ocp::StartMode::Cold);
  REQUIRE(first.accepted);
  Loop loop;
  for (int i = 1; i <= 20; ++i) {
    mpc.planState(1, q, v);
    for (int d = 0; d < 6; ++d) v[d] += 0.02 * n(rng);  // m/s, rad/s
    mpc.shift();
    ref = gait.at(t0 + i * settings.dt);
    const ocp::SolveResult w = mpc.solve(q, v, ref, par, ocp::StartMode::Warm, warm_cap);
    loop.warm_iterations.push_back(w.iterations);
    loop.warm_violation.push_back(w.primal_infeasibility);
    loop.accepted += w.accepted ? 1 : 0;
    if (with_cold && i % 2 == 0) {  // every other cycle: cold solves cost ~6x a warm one
      loop.cold_cycles.push_back(i - 1);
      const ocp::SolveResult c = cold.solve(q, v, ref, par, ocp::StartMode::Cold);
      CHECK(c.accepted);
      loop.cold_iterations.push_back(c.iterations);
    }
  }
  return loop;
}

double mean(const std::vector<int>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); }

}  // namespace

TEST_CASE("receding: warm-started solves converge in fewer iterations than cold ones", "[receding]") {
  const Loop loop = run(100, true);
  std::ostringstream os;
  os << "iterations warm:";
  for (int it : loop.warm_iterations) os << ' ' << it;
  os << " (mean " << mean(loop.warm_iterations) << "); cold:";
  for (int it : loop.cold_iterations) os << ' ' << it;
  os << " (mean " << mean(loop.cold_iterations) << "); worst warm violation "
     << *std::max_element(loop.warm_violation.begin(), loop.warm_violation.end());
  WARN(os.str());
  CHECK(loop.accepted == 20);
  // Converged solves: Ipopt stops at constr_viol_tol = 1e-8; 1e-6 is the brief's bound.
  CHECK(*std::max_element(loop.warm_violation.begin(), loop.warm_violation.end()) <= 1e-6);
  CHECK(mean(loop.warm_iterations) < mean(loop.cold_iterations));
  // And cycle by cycle, on the problems solved both ways.
  for (std::size_t j = 0; j < loop.cold_cycles.size(); ++j)
    CHECK(loop.warm_iterations[static_cast<std::size_t>(loop.cold_cycles[j])] < loop.cold_iterations[j]);
}

TEST_CASE("receding: capped at 3 iterations per cycle the plans stay feasible", "[receding]") {
  const Loop loop = run(-1, false);  // settings.max_iter = 3
  std::ostringstream os;
  os << "capped warm solves: violation per cycle:";
  for (double v : loop.warm_violation) os << ' ' << v;
  WARN(os.str());
  CHECK(loop.accepted == 20);
  for (int it : loop.warm_iterations) CHECK(it <= 3);
  // 1e-4: the MPC goal of issue 4 for a capped warm solve (row units, see SolveResult).
  CHECK(*std::max_element(loop.warm_violation.begin(), loop.warm_violation.end()) <= 1e-4);
}

namespace {

/// Cold solve, then `cycles` capped warm MPC cycles (as run() above), twice: with the NLP's own
/// scaling (OcpNlp::get_scaling_parameters, shipped) and with Ipopt's gradient-based scaling; the
/// largest difference of the two plans over the cycles, and whether any Jacobian row of the first
/// start exceeds the scaling bound (so that the rows are scaled).
struct ScalingComparison {
  double max_difference = 0.0;
  int accepted = 0, iterations_differ = 0;
  bool rows_scaled = false;
};

/// The next MPC cycle of two solvers of the same problem: the state becomes `lead`'s node 1 plus a
/// seeded push on the base twist, and both shift.
void nextCycle(ocp::SubsystemSolver& lead, ocp::SubsystemSolver& other, Eigen::VectorXd& q, Eigen::VectorXd& v,
               std::mt19937& rng, std::normal_distribution<double>& n) {
  lead.planState(1, q, v);
  for (int d = 0; d < 6; ++d) v[d] += 0.02 * n(rng);  // m/s, rad/s
  lead.shift();
  other.shift();
}

ScalingComparison compareScaling(const ocp::OcpSettings& settings, int cycles) {
  const model::RobotDescription robot = model::loadRobotDescription(test::robotYaml("quadruped"));
  const ocp::OcpProblem problem(robot, ocp::centralized(model::buildModel(robot)), settings);
  ocp::SubsystemSolver own(problem), ipopt(problem);
  ipopt.application().Options()->SetStringValue("nlp_scaling_method", "gradient-based");
  const ocp::OcpParameters par = ocp::makeParameters(problem);
  std::mt19937 rng(2024);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd q = robot.nominalConfiguration(), v = Eigen::VectorXd::Zero(problem.model.nv);
  const double t0 = 0.2;
  test::ShippedGait gait(robot, problem.model, settings.nodes, settings.dt);
  ScalingComparison out;
  {
    ocp::Reference ref = gait.at(t0);
    ocp::OcpNlp probe(problem);
    probe.setReference(ref);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(problem.layout.numVariables());
    for (int k = 0; k <= settings.nodes; ++k) x.segment(problem.layout.x(k), problem.layout.nx()) = own.subsystemState(q, v);
    out.rows_scaled = probe.denseJacobian(x).cwiseAbs().rowwise().maxCoeff().maxCoeff() > ocp::OcpNlp::kScalingMaxGradient;
  }
  for (int i = 0; i <= cycles; ++i) {
    if (i > 0) nextCycle(own, ipopt, q, v, rng, n);
    const ocp::Reference ref = gait.at(t0 + i * settings.dt);
    const ocp::StartMode mode = i == 0 ? ocp::StartMode::Cold : ocp::StartMode::Warm;
    const ocp::SolveResult a = own.solve(q, v, ref, par, mode), b = ipopt.solve(q, v, ref, par, mode);
    out.accepted += a.accepted && b.accepted ? 1 : 0;
    out.iterations_differ += a.iterations != b.iterations ? 1 : 0;
    out.max_difference = std::max(out.max_difference, (own.solution() - ipopt.solution()).cwiseAbs().maxCoeff());
  }
  return out;
}

}  // namespace

TEST_CASE("receding: the NLP's scaling is Ipopt's gradient-based scaling, without its Jacobian at every start",
          "[receding]") {
  // Shipped settings: no Jacobian row above the bound (the largest is about 21 for the quadruped),
  // so the rows are unscaled and the objective factor is Ipopt's, computed at every start: the
  // same plans bit for bit over a cold solve and 20 capped warm cycles.
  const ScalingComparison shipped = compareScaling(test::settingsWithNodes(50), 20);
  CHECK_FALSE(shipped.rows_scaled);
  CHECK(shipped.accepted == 21);
  CHECK(shipped.iterations_differ == 0);
  CHECK(shipped.max_difference == 0.0);
  // A Baumgarte gain of 400 1/s (with dt 2 ms, as gain * dt < 1 requires) puts the contact rows'
  // entries above the bound: the rows are scaled
  // from the cold start's Jacobian, exactly as Ipopt scales them there (the cold solve agrees bit
  // for bit; later starts keep the cold start's row factors, where Ipopt recomputes them).
  ocp::OcpSettings stiff = test::settingsWithNodes(20);
  stiff.dt = 0.002;
  stiff.baumgarte_gain = 400.0;
  const ScalingComparison scaled = compareScaling(stiff, 0);
  CHECK(scaled.rows_scaled);
  CHECK(scaled.accepted == 1);
  CHECK(scaled.iterations_differ == 0);
  CHECK(scaled.max_difference == 0.0);
}

TEST_CASE("receding: a capped solve's final convergence test reuses the previous Jacobian, with the same plans",
          "[receding]") {
  // The shipped budget of a local solve (2 Ipopt iterations) on the centralized quadruped: the
  // same 20 warm cycles with the final Jacobian reused (shipped) and evaluated. The returned
  // iterates must agree bit for bit, and every solve stopped by the cap evaluates one Jacobian
  // fewer (cap instead of cap + 1).
  const model::RobotDescription robot = model::loadRobotDescription(test::robotYaml("quadruped"));
  const ocp::OcpSettings settings = test::settingsWithNodes(50);
  const ocp::OcpProblem problem(robot, ocp::centralized(model::buildModel(robot)), settings);
  ocp::SubsystemSolver reuse(problem), evaluate(problem);
  evaluate.setFinalJacobianReuse(false);
  const ocp::OcpParameters par = ocp::makeParameters(problem);
  std::mt19937 rng(2024);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd q = robot.nominalConfiguration(), v = Eigen::VectorXd::Zero(problem.model.nv);
  const double t0 = 0.2;
  test::ShippedGait gait(robot, problem.model, settings.nodes, settings.dt);
  constexpr int kCap = 2;
  int capped = 0;
  for (int i = 0; i <= 20; ++i) {
    if (i > 0) nextCycle(reuse, evaluate, q, v, rng, n);
    const ocp::Reference ref = gait.at(t0 + i * settings.dt);
    const ocp::StartMode mode = i == 0 ? ocp::StartMode::Cold : ocp::StartMode::Warm;
    const int cap = i == 0 ? -1 : kCap;
    const ocp::SolveResult a = reuse.solve(q, v, ref, par, mode, cap), b = evaluate.solve(q, v, ref, par, mode, cap);
    CAPTURE(i);
    REQUIRE(a.accepted);
    REQUIRE(b.accepted);
    CHECK(a.iterations == b.iterations);
    CHECK((reuse.solution() - evaluate.solution()).cwiseAbs().maxCoeff() == 0.0);
    const int reused = reuse.nlp().jacobianReuses();
    CHECK(evaluate.nlp().jacobianReuses() == 0);
    CHECK(reuse.nlp().jacobianEvaluations() + reused == evaluate.nlp().jacobianEvaluations());
    CHECK(reused == (a.status == Ipopt::Maximum_Iterations_Exceeded ? 1 : 0));
    if (a.status == Ipopt::Maximum_Iterations_Exceeded) {
      ++capped;
      CHECK(reuse.nlp().jacobianEvaluations() == kCap);
    }
  }
  CHECK(capped >= 18);  // nearly every warm cycle stops at the cap, so the reuse is exercised
}
