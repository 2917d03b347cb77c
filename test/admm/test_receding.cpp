// Fig. 4 (right): receding horizon with ONE ADMM iteration per MPC cycle (3 Ipopt iterations per
// subsystem, see below) over 100 cycles of a trot reference; issue 5 asks that the consensus
// residual stay at most 1e-2 (met with the stiff tail below, not with the closed-loop settings).
// The next initial state is the merged plan's node 1 (a perfect model of the robot, no simulator).
// Residual per cycle goes to <build>/admm/receding_<robot>[_<label>].csv.
// After each shift the forces of the new last interval handed to the others follow the next
// contact schedule, scaled to the load the repeated interval carried, and each subsystem's own
// iterate takes the same values (AdmmDriver::shift(next)); without the schedule, stale tail forces
// made local solves infeasible within ~10 cycles.
// Every 10 cycles the merged plan is compared with the centralized optimum from the same state
// (largest base twist and joint difference over the horizon, reported).
//
// Two settings (docs/log.md, "The shared correction over the horizon"):
// - config/admm.yaml as shipped for the closed loop (rho_tail_scale 30), run by default: mean 5.7e-3,
//   worst 0.0144 (quadruped) and 7.5e-3, 0.0133 (arm), no local solve rejected, the merged plans
//   within 0.065 / 0.072 (base twist) and 0.057 / 0.065 rad (joints) of the centralized ones; the
//   bounds are at the test cases. Issue 5's worst residual of 1e-2 is not met with them.
// - config/admm.yaml with a stiffer tail, rho_tail_scale 100 (rho 10 at node 0 growing to 1000 at
//   node N), hidden ([.tail100]): 1e-2 holds, measured worst 8.2e-3 (quadruped) and 7.9e-3 (arm),
//   mean 2.8e-3 and 4.4e-3, no local solve rejected; the merged plans 0.089 / 0.10 (base twist) and
//   0.074 / 0.088 rad (joints) from the centralized ones. The closed loop does not ship it: in
//   scripts/demo (N = 50, pushes) the quadruped then overshoots the commanded 0.3 m/s by a third
//   (seeds 3, 81) or tilts 0.26 rad with about 90 rejected local solves in 250 cycles (seeds 36,
//   51), and the arm robot tilts 0.22 to 0.32 rad.
// With the closed-loop settings the worst cycles are contact events at the newest intervals (at a
// landing the halves' lateral forces change in opposite directions, and each half's copy of the
// base sees only its own change until the next iteration; the shared correction falls over the
// horizon so as not to double it there, docs/distributed.md, "The shared correction").
// The distance to the centralized plan means something: a consensus frozen to z (one rho of 1e4
// at every node, docs/log.md, "Open-loop receding horizon against the settings") strays 0.177
// (twist) and 0.157 rad (joints) from it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>

#include "admm_test_util.hpp"
#include "common/gait_reference.hpp"
#include "ocp/solver.hpp"

using namespace splitmpc;

namespace {

constexpr int kCycles = 100;
constexpr int kNodes = 20;  // 0.2 s horizon (run time; see test_convergence.cpp)

/// Bounds of one receding run: the worst and the mean ADMM residual over the cycles, and the
/// largest distance of the merged plan to the centralized one (base twist, joints in rad).
struct RecedingBounds {
  double worst, mean, twist_gap, joint_gap;
};

/// rho_tail_scale 0: config/admm.yaml's; `label` names the CSV.
void receding(const std::string& robot_name, const std::string& partition, double rho_tail_scale, const std::string& label,
              const RecedingBounds& bounds) {
  const model::RobotDescription robot = test::loadRobot(robot_name);
  const ocp::OcpSettings os = test::ocpSettings(kNodes);
  admm::AdmmSettings as = test::admmSettings();
  if (rho_tail_scale > 0.0) as.rho_tail_scale = rho_tail_scale;
  // Ipopt iterations per ADMM iteration in the MPC loop: one interior-point iteration does not
  // restore feasibility after the shift and a new contact schedule (the OCP bench: violation ~1
  // after 1 iteration, 1e-4 after 3), so the MPC cycle takes 3, as the centralized MPC does.
  as.ipopt_iterations = 3;
  admm::AdmmDriver driver(robot, ocp::loadPartition(ocp::partitionPath(partition), robot), os, as);
  const model::Model& md = driver.problem(0).model;
  const ocp::OcpProblem central(robot, ocp::centralized(md), os);
  ocp::SubsystemSolver cs(central);
  Eigen::VectorXd q = robot.nominalConfiguration(), v = Eigen::VectorXd::Zero(md.nv);
  const double t0 = 0.2;
  test::ShippedGait gait(robot, md, kNodes, os.dt);
  ocp::Reference ref = gait.at(t0);
  // Start: the centralized plan as the whole-body guess, then ADMM to convergence (<= 20 its).
  REQUIRE(cs.solve(q, v, ref, ocp::makeParameters(central), ocp::StartMode::Cold).accepted);
  REQUIRE(driver.initialize(q, v, ref, admm::planGuess(central, cs.solution())));
  const std::vector<admm::IterationRecord> start = driver.run(q, v, ref);
  std::vector<double> res;
  int rejected = 0;
  double twist_gap = 0.0, joint_gap = 0.0;  // largest |merged - centralized| over the horizon
  Eigen::VectorXd qk, vk;
  for (int i = 1; i <= kCycles; ++i) {
    driver.mergedState(1, q, v);
    ref = gait.at(t0 + i * os.dt);
    driver.shift(ref);
    const admm::IterationRecord r = driver.iterate(q, v, ref);
    for (const auto& s : r.solves) rejected += s.accepted ? 0 : 1;
    res.push_back(r.residuals.primal);
    // Every 10 cycles the merged plan against the centralized optimum from the same state: a small
    // residual alone does not show a good plan (a large rho freezes every base copy to z).
    if (i % 10 == 0) {
      ocp::SubsystemSolver ccold(central);
      REQUIRE(ccold.solve(q, v, ref, ocp::makeParameters(central), ocp::StartMode::Cold).accepted);
      admm::SubsystemIterate c;
      admm::extractIterate(central, ccold.solution(), c);
      for (int k = 0; k <= kNodes; ++k) {
        driver.mergedState(k, qk, vk);  // twist: mean of the subsystems' copies; joints: their owners'
        twist_gap = std::max(twist_gap, (vk.head<6>() - c.twist.col(k)).cwiseAbs().maxCoeff());
        joint_gap = std::max(joint_gap, (qk.tail(md.nj) - c.q.col(k)).cwiseAbs().maxCoeff());
      }
    }

  }
  const std::string csv = test::outputDir() + "/receding_" + robot_name + (label.empty() ? "" : "_" + label) + ".csv";
  std::ofstream f(csv);
  f << "cycle,residual\n";
  for (std::size_t i = 0; i < res.size(); ++i) f << i + 1 << ',' << res[i] << '\n';
  const double worst = *std::max_element(res.begin(), res.end());
  double mean = 0.0;
  for (double r : res) mean += r / kCycles;
  WARN(robot_name << " (" << partition << ", rho_tail_scale " << as.rho_tail_scale << "): start " << start.size() << " ADMM iterations to ||r|| "
                  << start.back().residuals.primal << "; over " << kCycles << " cycles of 1 ADMM iteration: mean ||r|| "
                  << mean << ", worst " << worst << "; rejected local solves " << rejected
                  << "; largest distance to the centralized plan (every 10 cycles): base twist " << twist_gap
                  << ", joints " << joint_gap << " rad; CSV " << csv);
  CHECK(rejected == 0);
  CHECK(worst <= bounds.worst);
  CHECK(mean <= bounds.mean);
  CHECK(twist_gap <= bounds.twist_gap);
  CHECK(joint_gap <= bounds.joint_gap);
}

}  // namespace

namespace {

/// The shipped closed loop's ADMM (config/admm.yaml for the robot, config/ocp.yaml, N = 50, one
/// ADMM iteration per cycle) on the Riccati and on the MUMPS path, side by side: a start-up to
/// convergence and 40 receding cycles with every subsystem's Ipopt iterations equal and its plan
/// equal to 1e-6 relative (both paths solve each Newton system to about 1e-9; the bound leaves
/// room for the rounding of chained ADMM iterations and cycles), and no system of a local problem
/// handed to MUMPS on the Riccati path.
void linearSolversAgree(const std::string& robot_name, const std::string& partition) {
  const model::RobotDescription robot = test::loadRobot(robot_name);
  ocp::OcpSettings os = ocp::loadOcpSettings(std::string(SPLITMPC_CONFIG_DIR) + "/ocp.yaml");
  const admm::AdmmSettings as = admm::forRobot(test::admmSettings(), robot);
  const std::vector<ocp::Subsystem> parts = ocp::loadPartition(ocp::partitionPath(partition), robot);
  ocp::OcpSettings om = os, orc = os;
  om.linear_solver = ocp::LinearSolver::Mumps;
  orc.linear_solver = ocp::LinearSolver::Riccati;
  admm::AdmmDriver dm(robot, parts, om, as), dr(robot, parts, orc, as);
  const model::Model& md = dm.problem(0).model;
  Eigen::VectorXd q = robot.nominalConfiguration(), v = Eigen::VectorXd::Zero(md.nv);
  const double t0 = 0.2;
  test::ShippedGait gait(robot, md, os.nodes, os.dt);
  ocp::Reference ref = gait.at(t0);
  REQUIRE(dm.initialize(q, v, ref));
  REQUIRE(dr.initialize(q, v, ref));
  dm.run(q, v, ref);
  dr.run(q, v, ref);
  double worst = 0.0;
  int solves = 0;
  for (int i = 1; i <= 40; ++i) {
    dm.mergedState(1, q, v);
    ref = gait.at(t0 + i * os.dt);
    dm.shift(ref);
    dr.shift(ref);
    const admm::IterationRecord a = dm.iterate(q, v, ref), b = dr.iterate(q, v, ref);
    for (int s = 0; s < dm.size(); ++s) {
      INFO(robot_name << " " << partition << " cycle " << i << " subsystem " << s << " status mumps "
                      << a.solves[static_cast<std::size_t>(s)].status << " riccati " << b.solves[static_cast<std::size_t>(s)].status
                      << " viol " << a.solves[static_cast<std::size_t>(s)].primal_infeasibility << " / "
                      << b.solves[static_cast<std::size_t>(s)].primal_infeasibility);
      CHECK(b.solves[static_cast<std::size_t>(s)].iterations == a.solves[static_cast<std::size_t>(s)].iterations);
      CHECK(b.solves[static_cast<std::size_t>(s)].accepted == a.solves[static_cast<std::size_t>(s)].accepted);
      const Eigen::VectorXd& pm = dm.plan(s);
      const Eigen::VectorXd& pr = dr.plan(s);
      worst = std::max(worst, (pr - pm).cwiseAbs().maxCoeff() / std::max(1.0, pm.cwiseAbs().maxCoeff()));
      ++solves;
    }
  }
  WARN(robot_name << " " << partition << ": " << solves << " local solves, largest relative plan gap Riccati/MUMPS "
                  << worst);
  CHECK(worst <= 1e-6);
}

}  // namespace

TEST_CASE("receding: the Riccati and MUMPS paths agree on every shipped partition", "[receding][kkt_solver]") {
  linearSolversAgree("quadruped", "quadruped_front_hind");
  linearSolversAgree("quadruped", "quadruped_left_right");
  linearSolversAgree("quadruped", "quadruped_per_leg");
  linearSolversAgree("quadruped_arm", "quadruped_arm_front_hind_arm");
  linearSolversAgree("quadruped_arm", "quadruped_arm_per_leg_arm");
}

// The shipped settings (config/admm.yaml). Measured: quadruped worst 0.0144, mean 5.74e-3, plan
// 0.0647 (twist) and 0.0569 rad (joints) from the centralized one; arm robot 0.0133, 7.53e-3,
// 0.0717 and 0.0653 rad. The bounds are 12 to 15 % above (the run is deterministic); the shared
// correction without its fall over the horizon exceeds them (quadruped mean 6.7e-3, arm robot
// worst 0.0170, docs/log.md, "The shared correction over the horizon").
TEST_CASE("receding: quadruped front/hind, one ADMM iteration per cycle, shipped settings", "[receding]") {
  receding("quadruped", "quadruped_front_hind", 0.0, "", {0.016, 6.5e-3, 0.075, 0.065});
}

TEST_CASE("receding: quadruped with arm front/hind/arm, one ADMM iteration per cycle, shipped settings", "[receding]") {
  receding("quadruped_arm", "quadruped_arm_front_hind_arm", 0.0, "", {0.016, 8.5e-3, 0.082, 0.075});
}

// Issue 5's bound, worst residual <= 1e-2 (the paper reports the order of 1e-3), is reached with a
// stiffer tail that does not ship (rho_tail_scale 100, see the file comment): hidden, run with
// `splitmpc_test_admm "[tail100]"`.
TEST_CASE("receding: quadruped front/hind, one ADMM iteration per cycle, stiff tail, residual <= 1e-2",
          "[receding][.tail100]") {
  receding("quadruped", "quadruped_front_hind", 100.0, "tail100", {1e-2, 1e-2, 0.12, 0.10});
}

TEST_CASE("receding: quadruped with arm front/hind/arm, one ADMM iteration per cycle, stiff tail, residual <= 1e-2",
          "[receding][.tail100]") {
  receding("quadruped_arm", "quadruped_arm_front_hind_arm", 100.0, "tail100", {1e-2, 1e-2, 0.12, 0.10});
}
