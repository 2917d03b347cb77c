// Suite `ocp`: the centralized whole-body MPC on Ipopt (ocp/), N = 50, dt = 0.01 s,
// one core (pinned), one BLAS thread. Per robot (quadruped, quadruped_arm):
//   <robot>.centralized.cold_solve_ms        cold solve to convergence (median of 3)
//   <robot>.centralized.cold_iterations      its Ipopt iterations
//   <robot>.centralized.warm_solve_ms        warm MPC solve capped at solver.max_iter = 3 (median)
//   <robot>.centralized.warm_iterations      iterations per warm solve (mean)
//   <robot>.centralized.ipopt_iteration_ms   wall time per Ipopt iteration over the warm solves
//   <robot>.centralized.riccati_over_mumps   that time per iteration over the same loop's with
//                                            `linear_solver: mumps`, both measured in this run
//   <robot>.centralized.warm_fixed_ms        a warm solve's time beyond its iterations: the intercept
//                                            of the mean solve time against the mean iterations of the
//                                            loops capped at 1, 2 and 3 iterations
//   <robot>.centralized.kkt_factor_ms, kkt_solve_ms   per Ipopt iteration: the Riccati path's
//                                            assembly and factorization, and its right-hand sides
//   <robot>.centralized.eval_share           time in the TNLP eval_* callbacks / solve time
//   <robot>.centralized.warm_infeasibility   worst primal infeasibility of the warm solves, cap 3
//   <robot>.centralized.warm_infeasibility_1iter / _2iter   the same with caps of 1 and 2
//   quadruped.centralized.exact_hessian_iteration_ms   per Ipopt iteration of the same warm MPC
//                                            loop with `hessian: exact` (ratio to GN in the note)
//   quadruped.centralized.warm_solve_ms_other_core_busy   the same warm MPC loop while a second
//                                            process runs it on the other core (2 cores)
//   machine.parallel_solve_slowdown          that median over the one measured alone: how much one
//                                            solve slows when the other core solves too (1: the two
//                                            cores scale; 2: together they do the work of one), the
//                                            bound it puts on a speed-up from running subsystems in
//                                            parallel on this machine
// The MPC loop: 40 cycles of the closed loop's trot (config/gait.yaml at zero commanded velocity,
// gait::ReferenceGenerator; duty 0.65, 1.35 Hz on both robots) from standing; the next state is the
// plan's node 1 with a seeded push on the base twist (0.02 m/s, rad/s rms), one node shift per
// cycle. Infeasibility in row units (dynamics N s, integration m / rad, contacts m/s / m).
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <numeric>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench/report.hpp"
#include "gait/gait.hpp"
#include "ocp/ocp_nlp.hpp"
#include "ocp/reference.hpp"
#include "ocp/settings.hpp"
#include "ocp/solver.hpp"

namespace {

using namespace splitmpc;

constexpr int kCycles = 40;

/// The closed loop's references for `nodes` at dt (s): config/gait.yaml's gait and command.
gait::ReferenceGenerator shippedGait(const model::RobotDescription& robot, const model::Model& model, int nodes, double dt) {
  return gait::ReferenceGenerator(robot, model, nodes, dt, gait::loadGaitSettings(gait::defaultGaitSettingsPath()));
}

/// Its references at t + k dt (s) for the robot standing at its nominal configuration.
ocp::Reference standingGaitReference(const model::RobotDescription& robot, const model::Model& model, int nodes,
                                     double dt, double t) {
  gait::ReferenceGenerator references = shippedGait(robot, model, nodes, dt);
  ocp::Reference ref;
  references.fill(t, robot.nominalConfiguration(), ref);
  return ref;
}

struct LoopStats {
  std::vector<double> solve_ms, violation;
  std::vector<int> iterations;
  double solve_s = 0.0, eval_s = 0.0;
  int accepted = 0;
  ocp::KktStatistics kkt;  // the warm solves' (Riccati path)
  double meanIterations() const { return std::accumulate(iterations.begin(), iterations.end(), 0.0) / iterations.size(); }
  double meanSolveMs() const { return std::accumulate(solve_ms.begin(), solve_ms.end(), 0.0) / solve_ms.size(); }
};

LoopStats mpcLoop(const model::RobotDescription& robot, const ocp::OcpProblem& problem, int cap) {
  ocp::SubsystemSolver mpc(problem);
  const ocp::OcpParameters par = ocp::makeParameters(problem);
  const ocp::OcpSettings& s = problem.settings;
  std::mt19937 rng(77);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd q = robot.nominalConfiguration(), v = Eigen::VectorXd::Zero(problem.model.nv);
  const double t0 = 0.2;
  const Eigen::VectorXd standing = q;
  gait::ReferenceGenerator references = shippedGait(robot, problem.model, s.nodes, s.dt);
  ocp::Reference ref;
  references.fill(t0, standing, ref);
  mpc.solve(q, v, ref, par, ocp::StartMode::Cold);
  LoopStats st;
  const ocp::KktStatistics cold = mpc.kktStatistics() ? *mpc.kktStatistics() : ocp::KktStatistics{};
  for (int i = 1; i <= kCycles; ++i) {
    mpc.planState(1, q, v);
    for (int d = 0; d < 6; ++d) v[d] += 0.02 * n(rng);
    mpc.shift();
    references.fill(t0 + i * s.dt, standing, ref);
    const ocp::SolveResult r = mpc.solve(q, v, ref, par, ocp::StartMode::Warm, cap);
    st.solve_ms.push_back(1e3 * r.solve_seconds);
    st.violation.push_back(r.primal_infeasibility);
    st.iterations.push_back(r.iterations);
    st.solve_s += r.solve_seconds;
    st.eval_s += r.eval_seconds;
    st.accepted += r.accepted ? 1 : 0;
  }
  if (const ocp::KktStatistics* k = mpc.kktStatistics()) {
    st.kkt = *k;
    st.kkt.factorizations -= cold.factorizations;
    st.kkt.solves -= cold.solves;
    st.kkt.fallback_calls -= cold.fallback_calls;
    st.kkt.wrong_inertia -= cold.wrong_inertia;
    st.kkt.factor_seconds -= cold.factor_seconds;
    st.kkt.solve_seconds -= cold.solve_seconds;
    st.kkt.refinements -= cold.refinements;
  }
  return st;
}

/// The warm MPC loop alone, then while a forked copy of it runs on the other core (pinned there,
/// ended with SIGKILL afterwards, PR_SET_PDEATHSIG if this process dies first), then alone again;
/// reports the median with the copy running and its ratio to the median of the two runs alone.
void parallelSlowdown(const model::RobotDescription& robot, const ocp::OcpProblem& problem, bench::Report& report) {
  if (sysconf(_SC_NPROCESSORS_ONLN) < 2) {
    std::cerr << "bench ocp: one core online, no parallel_solve_slowdown\n";
    return;
  }
  cpu_set_t own;
  CPU_ZERO(&own);
  sched_getaffinity(0, sizeof own, &own);
  const int other = CPU_ISSET(0, &own) ? 1 : 0;
  const LoopStats before = mpcLoop(robot, problem, problem.settings.max_iter);
  std::cout.flush();  // the copy must not repeat buffered output
  const pid_t child = fork();
  if (child < 0) {
    std::cerr << "bench ocp: fork failed, no parallel_solve_slowdown\n";
    return;
  }
  if (child == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    bench::pinToCore(other);
    for (;;) mpcLoop(robot, problem, problem.settings.max_iter);
  }
  // Let the copy get past its cold solve before measuring.
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const LoopStats busy = mpcLoop(robot, problem, problem.settings.max_iter);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  const LoopStats after = mpcLoop(robot, problem, problem.settings.max_iter);
  std::vector<double> alone = before.solve_ms;
  alone.insert(alone.end(), after.solve_ms.begin(), after.solve_ms.end());
  const double alone_ms = bench::summarize(alone).p50, busy_ms = bench::summarize(busy.solve_ms).p50;
  report.add(problem.robot_name + ".centralized.warm_solve_ms_other_core_busy", busy_ms, "ms",
             "median over " + std::to_string(kCycles) + " MPC cycles while the same loop runs on core " +
                 std::to_string(other) + " (2 cores)");
  report.add("machine.parallel_solve_slowdown", busy_ms / alone_ms, "x",
             "warm solve with the other core solving too over alone (" + std::to_string(alone_ms) +
                 " ms, median of the loops just before and after), same run; 1 = the cores scale, 2 = two "
                 "cores do the work of one");
}

void benchRobot(const std::string& name, bench::Report& report) {
  const model::RobotDescription robot = model::loadRobotDescription(model::robotYamlPath(name));
  const ocp::OcpSettings settings = ocp::loadOcpSettings(ocp::defaultOcpSettingsPath());
  const ocp::OcpProblem problem(robot, ocp::centralized(model::buildModel(robot)), settings);
  const std::string p = name + ".centralized.";
  std::cout << name << ": " << problem.layout.numVariables() << " variables, " << problem.layout.numConstraints()
            << " constraints; ";
  problem.layout.printPerNode(std::cout);
  std::cout << std::endl;

  // Cold solves (median of 3) on the first trot problem.
  std::vector<double> cold_ms;
  int cold_it = 0;
  for (int rep = 0; rep < 3; ++rep) {
    ocp::SubsystemSolver cold(problem);
    const ocp::Reference ref = standingGaitReference(robot, problem.model, settings.nodes, settings.dt, 0.2);
    const ocp::SolveResult r = cold.solve(robot.nominalConfiguration(), Eigen::VectorXd::Zero(problem.model.nv), ref,
                                          ocp::makeParameters(problem), ocp::StartMode::Cold);
    cold_ms.push_back(1e3 * r.solve_seconds);
    cold_it = r.iterations;
  }
  report.add(p + "cold_solve_ms", bench::summarize(cold_ms).p50, "ms", "median of 3, to tol 1e-6");
  report.add(p + "cold_iterations", cold_it, "iterations");

  const LoopStats w3 = mpcLoop(robot, problem, settings.max_iter);
  const LoopStats w2 = mpcLoop(robot, problem, 2);
  const LoopStats w1 = mpcLoop(robot, problem, 1);
  const double total_it = std::accumulate(w3.iterations.begin(), w3.iterations.end(), 0.0);
  report.add(p + "warm_solve_ms", bench::summarize(w3.solve_ms).p50, "ms",
             "median over " + std::to_string(kCycles) + " MPC cycles, cap " + std::to_string(settings.max_iter) +
                 " iterations, p90 " + std::to_string(bench::summarize(w3.solve_ms).p90));
  report.add(p + "warm_iterations", total_it / kCycles, "iterations", "mean per warm solve");
  const double it_ms = 1e3 * w3.solve_s / total_it;
  report.add(p + "ipopt_iteration_ms", it_ms, "ms",
             std::string("warm solve time / iterations, linear solver ") +
                 (settings.linear_solver == ocp::LinearSolver::Riccati ? "riccati" : "mumps"));
  // The same loop on MUMPS, in this run.
  ocp::OcpSettings mumps_settings = settings;
  mumps_settings.linear_solver = ocp::LinearSolver::Mumps;
  const ocp::OcpProblem mumps_problem(robot, ocp::centralized(model::buildModel(robot)), mumps_settings);
  const LoopStats wm = mpcLoop(robot, mumps_problem, settings.max_iter);
  const double mumps_it = std::accumulate(wm.iterations.begin(), wm.iterations.end(), 0.0);
  const double mumps_ms = 1e3 * wm.solve_s / mumps_it;
  report.add(p + "mumps_ipopt_iteration_ms", mumps_ms, "ms", "the same warm loop with linear_solver mumps");
  report.add(p + "riccati_over_mumps", it_ms / mumps_ms, "x",
             "per Ipopt iteration, both in this run (" + std::to_string(it_ms) + " / " + std::to_string(mumps_ms) +
                 " ms); iterations per warm solve " + std::to_string(total_it / kCycles) + " / " +
                 std::to_string(mumps_it / kCycles));
  // Fixed cost of a warm solve: least-squares line through (mean iterations, mean solve ms) of caps 1..3.
  {
    const double xs[3] = {w1.meanIterations(), w2.meanIterations(), w3.meanIterations()};
    const double ys[3] = {w1.meanSolveMs(), w2.meanSolveMs(), w3.meanSolveMs()};
    const double mx = (xs[0] + xs[1] + xs[2]) / 3, my = (ys[0] + ys[1] + ys[2]) / 3;
    double sxy = 0.0, sxx = 0.0;
    for (int i = 0; i < 3; ++i) {
      sxy += (xs[i] - mx) * (ys[i] - my);
      sxx += (xs[i] - mx) * (xs[i] - mx);
    }
    const double slope = sxx > 0.0 ? sxy / sxx : 0.0;
    report.add(p + "warm_fixed_ms", my - slope * mx, "ms",
               "intercept of mean warm solve time on mean iterations (caps 1, 2, 3); slope " + std::to_string(slope) +
                   " ms per iteration; goal <= 2 ms");
  }
  if (w3.kkt.factorizations > 0) {
    report.add(p + "kkt_factor_ms", 1e3 * w3.kkt.factor_seconds / total_it, "ms",
               "Riccati assembly + factorization per Ipopt iteration (" + std::to_string(w3.kkt.factorizations) +
                   " factorizations, " + std::to_string(w3.kkt.wrong_inertia) + " not positive definite, " +
                   std::to_string(w3.kkt.fallback_calls) + " systems to MUMPS over the warm loop)");
    report.add(p + "kkt_solve_ms", 1e3 * w3.kkt.solve_seconds / total_it, "ms",
               "Riccati right-hand sides per Ipopt iteration (" + std::to_string(w3.kkt.solves) + " solves, " +
                   std::to_string(w3.kkt.refinements) + " refinement steps)");
  }
  const double share = w3.eval_s / w3.solve_s;
  report.add(p + "eval_share", share, "fraction", std::string("goal <= 0.10: ") + (share <= 0.10 ? "met" : "not met"));
  const double worst3 = *std::max_element(w3.violation.begin(), w3.violation.end());
  report.add(p + "warm_infeasibility", worst3, "row units",
             std::string("worst of ") + std::to_string(kCycles) + " warm solves capped at 3 iterations; goal <= 1e-4: " +
                 (worst3 <= 1e-4 ? "met" : "not met") + "; accepted " + std::to_string(w3.accepted) + "/" +
                 std::to_string(kCycles));
  report.add(p + "warm_infeasibility_2iter", *std::max_element(w2.violation.begin(), w2.violation.end()), "row units",
             "cap 2 iterations, worst of " + std::to_string(kCycles));
  report.add(p + "warm_infeasibility_1iter", *std::max_element(w1.violation.begin(), w1.violation.end()), "row units",
             "cap 1 iteration, worst of " + std::to_string(kCycles));

  if (name != "quadruped") return;
  parallelSlowdown(robot, problem, report);
  // The exact Lagrangian Hessian option in the same loop (same seeds, cap, references).
  ocp::OcpSettings exact_settings = settings;
  exact_settings.hessian = ocp::HessianMode::Exact;
  exact_settings.linear_solver = ocp::LinearSolver::Mumps;  // the Riccati path takes the Gauss-Newton Hessian only
  const ocp::OcpProblem exact_problem(robot, ocp::centralized(model::buildModel(robot)), exact_settings);
  const LoopStats we = mpcLoop(robot, exact_problem, settings.max_iter);
  // One eval_h (values) at the nominal standing state repeated over the horizon, unit multipliers,
  // best of 5, for both options.
  auto evalHms = [&](const ocp::OcpProblem& pr) {
    ocp::OcpNlp nlp(pr);
    const ocp::Layout& L = pr.layout;
    nlp.setReference(standingGaitReference(robot, pr.model, L.N, settings.dt, 0.2));
    Eigen::VectorXd x = Eigen::VectorXd::Zero(L.numVariables()), lambda = Eigen::VectorXd::Ones(L.numConstraints());
    for (int k = 0; k <= L.N; ++k) x.segment(L.q(k), L.nq()) = robot.nominalConfiguration();
    std::vector<double> values(static_cast<std::size_t>(nlp.hessianNonZeros()));
    double best = 1e30;
    for (int rep = 0; rep < 5; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      nlp.eval_h(L.numVariables(), x.data(), true, 1.0, L.numConstraints(), lambda.data(), true, nlp.hessianNonZeros(),
                 nullptr, nullptr, values.data());
      best = std::min(best, 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return best;
  };
  const double eval_h_exact = evalHms(exact_problem), eval_h_gn = evalHms(problem);
  const double exact_it = std::accumulate(we.iterations.begin(), we.iterations.end(), 0.0);
  const double exact_ms = 1e3 * we.solve_s / exact_it, gn_ms = 1e3 * w3.solve_s / total_it;
  report.add(p + "exact_hessian_iteration_ms", exact_ms, "ms",
             std::to_string(exact_ms / gn_ms) + " x the Gauss-Newton ipopt_iteration_ms of this run (" +
                 std::to_string(gn_ms) + " ms); eval share " + std::to_string(we.eval_s / we.solve_s) +
                 "; iterations per warm solve " + std::to_string(exact_it / kCycles) + "; accepted " +
                 std::to_string(we.accepted) + "/" + std::to_string(kCycles) + "; worst infeasibility " +
                 std::to_string(*std::max_element(we.violation.begin(), we.violation.end())) + "; one eval_h " +
                 std::to_string(eval_h_exact) + " ms (Gauss-Newton " + std::to_string(eval_h_gn) + " ms)");
}

}  // namespace

int main(int argc, char** argv) {
  if (const int rc = splitmpc::bench::checkArguments(argc, argv, "ocp", "The centralized whole-body MPC on Ipopt (N = 50): cold and warm solves, per iteration, both robots.", {}); rc >= 0) return rc;
  if (!std::getenv("OPENBLAS_NUM_THREADS")) {
    std::cerr << "bench ocp: OPENBLAS_NUM_THREADS is not set (scripts/bench sets it to 1); figures may use more threads\n";
  }
  const bool pinned = bench::pinToCore(1) || bench::pinToCore(0);
  if (!pinned) std::cerr << "bench ocp: could not pin to a core\n";
  std::cout << bench::machineDescription() << std::endl;
  bench::Report report("ocp", 1);
  benchRobot("quadruped", report);
  benchRobot("quadruped_arm", report);
  report.write(bench::outputDir(argc, argv));
  return 0;
}
