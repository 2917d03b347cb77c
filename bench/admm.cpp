// Bench suite admm: consensus ADMM over subsystems (admm/admm.hpp) next to the centralized
// OCP of the same problem, on one core with one BLAS thread.
//
// Problem (both robots): standing reference, the paper's horizon (N = 50, dt = 10 ms), initial
// state = nominal configuration with a seeded random base twist (0.1 m/s, rad/s per component);
// warm start = the centralized plan from the same configuration with another random twist, mapped
// to every subsystem (AdmmDriver::initialize). Then Algorithm 1 with config/admm.yaml but one Ipopt
// iteration per subsystem per ADMM iteration (the paper's single Newton step, the closed-loop
// budget of both robots and the centralized figure's unit), up to 40 iterations.
// Figures per robot:
//   <robot>.admm.iterations_to_1e-3          first ADMM iteration with ||r||_2 < 1e-3
//   <robot>.admm.<subsystem>.iteration_ms    median local solve time per ADMM iteration
//   <robot>.<subsystem>.ipopt_iteration_ms   the same: one Ipopt iteration per local solve
//   <robot>.admm.subsystem_iteration_ms_max  median over ADMM iterations of the slowest subsystem
//   <robot>.centralized.iteration_ms         median warm centralized solve of 1 Ipopt iteration
//   <robot>.admm.{coupling_relaxation_1, rho_tail_scale_1, dual_step_1}.iterations_to_1e-3
//                                            the options against the default
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "bench/report.hpp"
#include "admm/admm.hpp"
#include "model/robot_description.hpp"
#include "ocp/partition.hpp"
#include "ocp/reference.hpp"
#include "ocp/settings.hpp"
#include "ocp/solver.hpp"

using namespace splitmpc;

namespace {

constexpr int kNodes = 50;
constexpr int kMaxIterations = 40;

struct Run {
  int to_eps = -1;                      // first iteration below 1e-3 (-1: none within the cap)
  std::vector<std::vector<double>> ms;  // per subsystem: solve ms per ADMM iteration
  std::vector<double> slowest;          // per ADMM iteration: max over subsystems, ms
  double final_residual = 0.0;
};

Run runAdmm(const model::RobotDescription& robot, const std::vector<ocp::Subsystem>& parts, const ocp::OcpSettings& os,
            admm::AdmmSettings as, const ocp::OcpProblem& central, const Eigen::VectorXd& guess_plan,
            const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const ocp::Reference& ref) {
  as.max_iterations = kMaxIterations;
  admm::AdmmDriver driver(robot, parts, os, as);
  Run run;
  run.ms.resize(parts.size());
  if (!driver.initialize(q0, v0, ref, admm::planGuess(central, guess_plan))) std::cerr << "bench admm: a cold local solve failed\n";
  for (int n = 0; n < kMaxIterations; ++n) {
    const admm::IterationRecord r = driver.iterate(q0, v0, ref);
    double slow = 0.0;
    for (std::size_t i = 0; i < r.solves.size(); ++i) {
      run.ms[i].push_back(1e3 * r.solves[i].solve_seconds);
      slow = std::max(slow, 1e3 * r.solves[i].solve_seconds);
    }
    run.slowest.push_back(slow);
    run.final_residual = r.residuals.primal;
    if (run.to_eps < 0 && r.residuals.primal < 1e-3) {
      run.to_eps = n + 1;
      break;
    }
  }
  return run;
}

void benchRobot(const std::string& name, const std::string& partition, bench::Report& report) {
  const model::RobotDescription robot = model::loadRobotDescription(model::robotYamlPath(name));
  const std::vector<ocp::Subsystem> parts = ocp::loadPartition(ocp::partitionPath(partition), robot);
  ocp::OcpSettings os = ocp::loadOcpSettings(ocp::defaultOcpSettingsPath());
  os.nodes = kNodes;
  admm::AdmmSettings as = admm::loadAdmmSettings(admm::defaultAdmmSettingsPath());
  // One Ipopt iteration per local solve, the work unit of the centralized figure below (the
  // closed-loop settings take 3 per ADMM iteration).
  as.ipopt_iterations = 1;
  const ocp::OcpProblem central(robot, ocp::centralized(model::buildModel(robot)), os);
  const model::Model& md = central.model;
  const ocp::Reference ref = ocp::standingReference(robot, md, kNodes);
  std::mt19937 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::VectorXd q0 = robot.nominalConfiguration();
  Eigen::VectorXd v0 = Eigen::VectorXd::Zero(md.nv), vw = v0;
  for (int d = 0; d < 6; ++d) v0[d] = 0.1 * n01(rng);
  for (int d = 0; d < 6; ++d) vw[d] = 0.1 * n01(rng);

  ocp::SubsystemSolver cs(central);
  if (!cs.solve(q0, vw, ref, ocp::makeParameters(central), ocp::StartMode::Cold).accepted)
    std::cerr << "bench admm: centralized cold solve failed\n";
  const Eigen::VectorXd guess = cs.solution();
  // Centralized: warm solves of one Ipopt iteration from the initial state (same work unit as one
  // ADMM iteration of a subsystem).
  std::vector<double> central_ms;
  for (int r = 0; r < 15; ++r) central_ms.push_back(1e3 * cs.solve(q0, v0, ref, ocp::makeParameters(central), ocp::StartMode::Warm, 1).solve_seconds);

  const std::string p = name + ".";
  const Run base = runAdmm(robot, parts, os, as, central, guess, q0, v0, ref);
  report.add(p + "admm.iterations_to_1e-3", base.to_eps, "iterations",
             "rho " + std::to_string(as.rho) + " (rho_tail_scale " + std::to_string(as.rho_tail_scale) +
                 "), 1 Ipopt iteration per ADMM iteration, N = 50; final ||r|| " +
                 std::to_string(base.final_residual) + (base.to_eps < 0 ? " (not reached within 40)" : ""));
  for (std::size_t i = 0; i < parts.size(); ++i) {
    report.add(p + "admm." + parts[i].name + ".iteration_ms", bench::summarize(base.ms[i]).p50, "ms", "median per ADMM iteration");
    // One Ipopt iteration per local solve: the same median is the time of an Ipopt iteration of
    // that subsystem's warm solve, its fixed part included.
    report.add(p + parts[i].name + ".ipopt_iteration_ms", bench::summarize(base.ms[i]).p50, "ms",
               std::string("median warm local solve of 1 Ipopt iteration, linear solver ") +
                   (os.linear_solver == ocp::LinearSolver::Riccati ? "riccati" : "mumps"));
  }
  report.add(p + "admm.subsystem_iteration_ms_max", bench::summarize(base.slowest).p50, "ms",
             "median over ADMM iterations of the slowest subsystem (sequential driver, 1 core)");
  report.add(p + "centralized.iteration_ms", bench::summarize(central_ms).p50, "ms", "median of 15 warm solves capped at 1 Ipopt iteration");

  admm::AdmmSettings plain = as;
  plain.coupling_relaxation = 1.0;
  const Run c = runAdmm(robot, parts, os, plain, central, guess, q0, v0, ref);
  report.add(p + "admm.coupling_relaxation_1.iterations_to_1e-3", c.to_eps, "iterations",
             "others' last iterate undamped (the paper); final ||r|| " + std::to_string(c.final_residual));
  admm::AdmmSettings flat = as;
  flat.rho_tail_scale = 1.0;
  const Run t = runAdmm(robot, parts, os, flat, central, guess, q0, v0, ref);
  report.add(p + "admm.rho_tail_scale_1.iterations_to_1e-3", t.to_eps, "iterations",
             "rho the same at every node (the paper); final ||r|| " + std::to_string(t.final_residual));
  admm::AdmmSettings unit_step = as;
  unit_step.dual_step = 1.0;
  const Run d = runAdmm(robot, parts, os, unit_step, central, guess, q0, v0, ref);
  report.add(p + "admm.dual_step_1.iterations_to_1e-3", d.to_eps, "iterations",
             "dual step 1 (the paper); final ||r|| " + std::to_string(d.final_residual));
}

}  // namespace

int main(int argc, char** argv) {
  if (const int rc = splitmpc::bench::checkArguments(argc, argv, "admm", "Per-iteration time of each ADMM subsystem next to the centralized solve of the same problem; iterations to 1e-3.", {}); rc >= 0) return rc;
  if (!std::getenv("OPENBLAS_NUM_THREADS"))
    std::cerr << "bench admm: OPENBLAS_NUM_THREADS is not set (scripts/bench sets it to 1); figures may use more threads\n";
  const bool pinned = bench::pinToCore(1) || bench::pinToCore(0);
  if (!pinned) std::cerr << "bench admm: could not pin to a core\n";
  std::cout << bench::machineDescription() << std::endl;
  bench::Report report("admm", 1);
  benchRobot("quadruped", "quadruped_front_hind", report);
  benchRobot("quadruped_arm", "quadruped_arm_front_hind_arm", report);
  report.write(bench::outputDir(argc, argv));
  return 0;
}
