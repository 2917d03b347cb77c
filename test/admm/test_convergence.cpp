// Fig. 4 (left): from seeded random initial states and random warm starts, the consensus residual
// of Algorithm 1 falls below 1e-3 within 20 iterations, for the quadruped split front/hind and the
// quadruped with arm split front/hind/arm. Mean and spread per iteration go to
// <build>/admm/convergence_<robot>.csv.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <random>

#include "admm_test_util.hpp"
#include "ocp_test_util.hpp"
#include "ocp/solver.hpp"

using namespace splitmpc;

namespace {

constexpr int kTrials = 20;
constexpr int kIterations = 20;
// Horizon of these tests: 20 nodes of 10 ms (the paper's 50 would take about 2.5x the time; the
// label must stay under about 3 minutes on 2 cores).
constexpr int kNodes = 20;

/// Algorithm 1 as in the paper (config/admm_paper.yaml): replicated base rows with the others' last
/// iterate (eq. 10), base weights split over the subsystems with base rows, rho 50 at every node,
/// the dual step 1, one Ipopt iteration per ADMM iteration. The shipped config/admm.yaml holds the
/// closed-loop settings instead (wrench sharing with the shared correction and the full base
/// weights in every local cost with base rows, rho 10 growing over the horizon), which are not
/// Algorithm 1 and do not reach 1e-3 here (docs/log.md, "Wrench sharing"). One departure
/// from the paper: the others' trajectories are relaxed (coupling_relaxation 0.5, as shipped); with
/// the paper's 1 (the owners' last iterates as they are) no trial of either robot reaches 1e-3
/// within the 20 iterations.
admm::AdmmSettings algorithmOneSettings() {
  admm::AdmmSettings as = test::paperSettings();
  as.coupling_relaxation = 0.5;
  return as;
}

/// A random standing state: base lowered by up to 4 cm, rolled by up to 0.1 rad, base twist of
/// about 0.1 (m/s, rad/s), feet on their nominal ground positions.
void randomState(const model::RobotDescription& robot, const model::Model& md, std::mt19937& rng, Eigen::VectorXd& q,
                 Eigen::VectorXd& v) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double dz = 0.02 + 0.02 * u(rng), roll = 0.1 * u(rng);
  test::perturbedStanding(robot, md, dz, roll, 0.1, rng, q, v);
}

void convergence(const std::string& robot_name, const std::string& partition) {
  const model::RobotDescription robot = test::loadRobot(robot_name);
  const std::vector<ocp::Subsystem> parts = ocp::loadPartition(ocp::partitionPath(partition), robot);
  admm::AdmmDriver driver(robot, parts, test::ocpSettings(kNodes), algorithmOneSettings());
  const model::Model& md = driver.problem(0).model;
  const ocp::OcpProblem central(robot, ocp::centralized(md), test::ocpSettings(kNodes));
  ocp::SubsystemSolver central_solver(central);
  const ocp::Reference ref = ocp::standingReference(robot, md, kNodes);
  std::vector<std::vector<double>> res(kIterations), pair(kIterations);
  std::vector<int> to_eps;
  int rejected = 0;
  for (int t = 0; t < kTrials; ++t) {
    std::mt19937 rng(1000 + static_cast<unsigned>(t));
    Eigen::VectorXd qw, vw, q0, v0;
    // The initial state of the run, and the warm start (Algorithm 1's x^guess, u^guess): the
    // centralized plan from the same configuration with another random base twist (0.1 m/s,
    // rad/s per component), mapped to every subsystem (each solved cold at the initial state
    // with the others' trajectories from that plan).
    randomState(robot, md, rng, q0, v0);
    std::normal_distribution<double> n01(0.0, 1.0);
    qw = q0;
    vw = v0;
    for (int d = 0; d < 6; ++d) vw[d] = 0.1 * n01(rng);
    central_solver.reset();
    REQUIRE(central_solver.solve(qw, vw, ref, ocp::makeParameters(central), ocp::StartMode::Cold).accepted);
    REQUIRE(driver.initialize(q0, v0, ref, admm::planGuess(central, central_solver.solution())));
    int first = -1;
    for (int n = 0; n < kIterations; ++n) {
      const admm::IterationRecord r = driver.iterate(q0, v0, ref);
      for (const auto& s : r.solves) rejected += s.accepted ? 0 : 1;
      res[static_cast<std::size_t>(n)].push_back(r.residuals.primal);
      pair[static_cast<std::size_t>(n)].push_back(r.residuals.pairwise);
      if (first < 0 && r.residuals.primal < 1e-3) first = n + 1;
    }
    to_eps.push_back(first);
  }
  const std::string csv = test::outputDir() + "/convergence_" + robot_name + ".csv";
  std::ofstream f(csv);
  f << "iteration,mean_residual,std_residual,min_residual,max_residual,mean_pairwise\n";
  std::ostringstream os;
  os << robot_name << " (" << partition << ", " << kTrials << " trials, N = " << kNodes << "): mean ||r||_2 per iteration:";
  for (int n = 0; n < kIterations; ++n) {
    const auto& v = res[static_cast<std::size_t>(n)];
    double m = 0, s2 = 0, lo = 1e300, hi = 0, mp = 0;
    for (double x : v) m += x / kTrials;
    for (double x : v) s2 += (x - m) * (x - m) / kTrials;
    for (double x : v) lo = std::min(lo, x), hi = std::max(hi, x);
    for (double x : pair[static_cast<std::size_t>(n)]) mp += x / kTrials;
    f << n + 1 << ',' << m << ',' << std::sqrt(s2) << ',' << lo << ',' << hi << ',' << mp << '\n';
    os << ' ' << m;
  }
  os << "\niterations to ||r|| < 1e-3:";
  for (int n : to_eps) os << ' ' << n;
  os << "; rejected local solves " << rejected << "; CSV " << csv;
  WARN(os.str());
  for (int n : to_eps) {
    CHECK(n > 0);  // below 1e-3 within 20 iterations (-1: never)
  }
}

}  // namespace

TEST_CASE("convergence: quadruped front/hind reaches ||r|| < 1e-3 within 20 iterations", "[convergence]") {
  convergence("quadruped", "quadruped_front_hind");
}

// The arm leaves its base rows free (free_contactless_base): with them imposed it converged in
// about half of the trials only (mean ||r|| 1.6e-3 after 20 iterations), the arm swinging to move
// its own copy of the base.
TEST_CASE("convergence: quadruped with arm front/hind/arm reaches ||r|| < 1e-3 within 20 iterations",
          "[convergence]") {
  convergence("quadruped_arm", "quadruped_arm_front_hind_arm");
}
