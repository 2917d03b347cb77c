// Fig. 5: the converged distributed solution matches the centralized solution of the same problem
// (same initial state, reference and OCP settings): base trajectory, joint trajectories and the
// first-node torques.
// The fixed point is the centralized optimum only with the coupling prices (admm/settings.hpp), an option
// that is off in config/admm.yaml (not robust with one Ipopt iteration per ADMM iteration at N =
// 50); the checked cases turn it on, and the default settings' distance is reported beside them.
// Without prices a subsystem ignores how its joints and forces enter the others' copies of the
// base rows and the ADMM converges to a Nash equilibrium of the local problems: measured with rho
// 50 and the split base cost, quadruped 6.6 mm, 0.019 rad, torques 5.7 % of the limit; with arm 6.6
// mm, 0.023 rad, 7.4 % (before 9196709, when the arm's free copy of the base still carried a third
// of the base cost; with the arm's base rows imposed its joints swung to their velocity limits,
// 0.65 rad off).
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <random>

#include "admm_test_util.hpp"
#include "ocp_test_util.hpp"
#include "ocp/solver.hpp"

using namespace splitmpc;

namespace {

constexpr int kNodes = 20;  // as in test_convergence.cpp (run time)

struct Match {
  double base_position = 0.0;     // m, max over nodes
  double base_orientation = 0.0;  // rad, max angle of the relative rotation
  double joints = 0.0;            // rad, max over joints and nodes
  double torque_share = 0.0;      // max |tau_dist - tau_central| / effort limit at node 0
  double residual = 0.0;          // ||r||_2 at the end
  int iterations = 0;
};

enum class Coupling { Plain, Prices, Sharing };

Match compare(const std::string& robot_name, const std::string& partition, Coupling coupling) {
  const model::RobotDescription robot = test::loadRobot(robot_name);
  admm::AdmmSettings as = test::admmSettings();
  as.coupling_prices = coupling == Coupling::Prices;
  // The fixed points compared with the centralized optimum: local costs that add up to the
  // centralized one (split base cost), without the shared correction (config/admm.yaml's closed-
  // loop settings use full base weights in every local cost with base rows, another problem).
  as.split_base_cost = true;
  as.share_base_correction = false;
  as.wrench_sharing = coupling == Coupling::Sharing;
  as.ipopt_iterations = 3;  // converge the local problems at each iteration
  // The same rho at every node (Algorithm 1): the fixed point does not depend on rho_k, but with
  // config/admm.yaml's rho_tail_scale the primal residual falls below epsilon long before the
  // duals and prices settle (with coupling prices, 80 iterations leave the joints 0.024 rad away).
  as.rho_tail_scale = 1.0;
  // The fixed point does not depend on the share weight w; w = 30 reaches it within the 80
  // iterations (w = 100, the closed loop's, takes about 150: docs/log.md, "Share weight 100").
  as.share_weight = 30.0;
  as.max_iterations = 80;
  as.epsilon = 1e-7;
  admm::AdmmDriver driver(robot, ocp::loadPartition(ocp::partitionPath(partition), robot), test::ocpSettings(kNodes), as);
  const model::Model& md = driver.problem(0).model;
  const ocp::OcpProblem central(robot, ocp::centralized(md), test::ocpSettings(kNodes));
  ocp::SubsystemSolver cs(central);
  const ocp::Reference ref = ocp::standingReference(robot, md, kNodes);
  std::mt19937 rng(77);
  Eigen::VectorXd qw, vw, q0, v0;
  test::perturbedStanding(robot, md, 0.03, 0.08, 0.1, rng, qw, vw);  // warm start: another state's plan
  test::perturbedStanding(robot, md, 0.01, -0.05, 0.1, rng, q0, v0);
  REQUIRE(cs.solve(qw, vw, ref, ocp::makeParameters(central), ocp::StartMode::Cold).accepted);
  REQUIRE(driver.initialize(q0, v0, ref, admm::planGuess(central, cs.solution())));
  const std::vector<admm::IterationRecord> recs = driver.run(q0, v0, ref);
  cs.reset();
  const ocp::SolveResult c = cs.solve(q0, v0, ref, ocp::makeParameters(central), ocp::StartMode::Cold);
  REQUIRE(c.status == Ipopt::Solve_Succeeded);
  Match m;
  m.residual = recs.back().residuals.primal;
  m.iterations = static_cast<int>(recs.size());
  Eigen::VectorXd qd, vd, qc, vc;
  for (int k = 0; k <= kNodes; ++k) {
    driver.mergedState(k, qd, vd);
    cs.planState(k, qc, vc);
    m.base_position = std::max(m.base_position, (qd.head<3>() - qc.head<3>()).norm());
    const double dot = std::min(1.0, std::fabs(qd.segment<4>(3).dot(qc.segment<4>(3))));
    m.base_orientation = std::max(m.base_orientation, 2.0 * std::acos(dot));
    m.joints = std::max(m.joints, (qd.tail(md.nj) - qc.tail(md.nj)).cwiseAbs().maxCoeff());
  }
  const Eigen::VectorXd tau_d = driver.mergedTorques(0);
  for (int j = 0; j < md.nj; ++j) {
    const double tc = cs.solution()[central.layout.tau(0, j)];
    m.torque_share = std::max(m.torque_share, std::fabs(tau_d[j] - tc) / robot.limits[static_cast<std::size_t>(j)].effort);
  }
  return m;
}

void report(const std::string& name, const Match& m) {
  WARN(name << ": distributed vs centralized after " << m.iterations << " ADMM iterations (||r|| " << m.residual
            << "): base position " << m.base_position << " m, orientation " << m.base_orientation << " rad, joints "
            << m.joints << " rad, first-node torques " << 100.0 * m.torque_share << " % of the torque limit");
}

}  // namespace

TEST_CASE("centralized: with coupling prices the converged front/hind solution matches the centralized one", "[centralized]") {
  report("quadruped, default settings (no coupling prices)", compare("quadruped", "quadruped_front_hind", Coupling::Plain));
  const Match m = compare("quadruped", "quadruped_front_hind", Coupling::Prices);
  report("quadruped, coupling prices", m);
  // Bounds of issue 5: 1 cm, 0.02 rad, 0.02 rad, 5 % of the torque limit.
  CHECK(m.residual < 1e-3);
  CHECK(m.base_position <= 0.01);
  CHECK(m.base_orientation <= 0.02);
  CHECK(m.joints <= 0.02);
  CHECK(m.torque_share <= 0.05);
}

TEST_CASE("centralized: with coupling prices the converged front/hind/arm solution matches the centralized one", "[centralized]") {
  report("quadruped_arm, default settings (no coupling prices)", compare("quadruped_arm", "quadruped_arm_front_hind_arm", Coupling::Plain));
  const Match m = compare("quadruped_arm", "quadruped_arm_front_hind_arm", Coupling::Prices);
  report("quadruped_arm, coupling prices", m);
  CHECK(m.residual < 1e-3);
  CHECK(m.base_position <= 0.01);
  CHECK(m.base_orientation <= 0.02);
  CHECK(m.joints <= 0.02);
  CHECK(m.torque_share <= 0.05);
}

// Wrench sharing (admm/settings.hpp): the fixed point is the centralized optimum itself, so the bounds are
// ten times tighter than issue 5's (measured while this was written, 80 iterations: quadruped
// 0.0 mm, 0.1 mrad, torques 0.04 % of the limit; with arm 0.0 mm, 0.1 mrad, 0.10 %). With the
// replicated rows (prices or not) the distance stays at millimetres and 1 to 2 centiradians
// whatever the iteration count (the fixed point is not unique; docs/distributed.md, "The replicated base rows").
TEST_CASE("centralized: with wrench sharing the converged solutions are the centralized ones", "[centralized]") {
  for (const auto& [robot, partition] : {std::pair<std::string, std::string>{"quadruped", "quadruped_front_hind"},
                                         {"quadruped_arm", "quadruped_arm_front_hind_arm"}}) {
    const Match m = compare(robot, partition, Coupling::Sharing);
    report(robot + ", wrench sharing", m);
    CHECK(m.residual < 1e-3);
    CHECK(m.base_position <= 0.001);
    CHECK(m.base_orientation <= 0.002);
    CHECK(m.joints <= 0.002);
    CHECK(m.torque_share <= 0.005);
  }
}
