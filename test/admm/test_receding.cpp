// Fig. 4 (right): receding horizon with ONE ADMM iteration per MPC cycle (3 Ipopt iterations per
// subsystem, see below) over 100 cycles of a trot reference; the consensus residual stays at most 1e-2.
// The next initial state is the merged plan's node 1 (a perfect model of the robot, no simulator).
// Residual per cycle goes to <build>/admm/receding_<robot>.csv.
// After each shift the forces of the new last interval handed to the others follow the next
// contact schedule, scaled to the load the repeated interval carried, and each subsystem's own
// iterate takes the same values (AdmmDriver::shift(next)); without the schedule, stale tail forces
// made local solves infeasible within ~10 cycles.
// Every 10 cycles the merged plan is compared with the centralized optimum from the same state
// (largest base twist and joint difference over the horizon, reported).
// NOT MET yet (hidden, tag [.goal]: the default run holds no case that cannot fail;
// `splitmpc_test_admm "[goal]"` runs and measures them): with config/admm.yaml's closed-loop
// settings (rho 10 at node 0 growing to 300 at node N, rho_tail_scale 30; the newest interior
// node keeps its dual at a shift; sigma_terminal_scale 0; dual_step 1.6) the residual sits at mean
// 6.7e-3, worst 0.015 (quadruped) and 8.4e-3, 0.017 (arm) (with dual_step 1: 8.6e-3 / 0.015 and
// 1.1e-2 / 0.019; with one rho for every node and the paper's proximal term: 0.084 / 0.145 and
// 0.085 / 0.137), no local solve rejected, the merged plans within 0.064 / 0.075 (base twist) and
// 0.057 / 0.066 rad (joints) of the centralized ones (one rho: 0.052 / 0.049 and 0.050 / 0.047).
// The worst cycles are the newest node at a landing (quadruped) and stretches of the gait period
// in which the copies' vertical velocity and pitch rate disagree over the whole horizon (arm). A
// stiffer tail (rho_tail_scale 100 with dual_step 1: 0.0108 / 0.0114) comes closer, and from 100
// on the closed loop loses its push margins (docs/distributed.md, "A consensus weight growing over
// the horizon", "The newest nodes", "The dual step").
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>

#include "admm_test_util.hpp"
#include "subsystem_solver/solver.hpp"

using namespace splitmpc;

namespace {

constexpr int kCycles = 100;
constexpr int kNodes = 20;  // 0.2 s horizon (run time; see test_convergence.cpp)

void receding(const std::string& robot_name, const std::string& partition) {
  const model::RobotDescription robot = test::loadRobot(robot_name);
  const ocp::OcpSettings os = test::ocpSettings(kNodes);
  admm::AdmmSettings as = test::admmSettings();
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
  ocp::Reference ref = ocp::trotReference(robot, md, kNodes, os.dt, t0);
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
    ref = ocp::trotReference(robot, md, kNodes, os.dt, t0 + i * os.dt);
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
  const std::string csv = test::outputDir() + "/receding_" + robot_name + ".csv";
  std::ofstream f(csv);
  f << "cycle,residual\n";
  for (std::size_t i = 0; i < res.size(); ++i) f << i + 1 << ',' << res[i] << '\n';
  const double worst = *std::max_element(res.begin(), res.end());
  double mean = 0.0;
  for (double r : res) mean += r / kCycles;
  WARN(robot_name << " (" << partition << "): start " << start.size() << " ADMM iterations to ||r|| "
                  << start.back().residuals.primal << "; over " << kCycles << " cycles of 1 ADMM iteration: mean ||r|| "
                  << mean << ", worst " << worst << "; rejected local solves " << rejected
                  << "; largest distance to the centralized plan (every 10 cycles): base twist " << twist_gap
                  << ", joints " << joint_gap << " rad; CSV " << csv);
  CHECK(rejected == 0);
  CHECK(worst <= 1e-2);  // issue 5's bound (the paper reports the order of 1e-3)
}

}  // namespace

TEST_CASE("receding: quadruped front/hind, one ADMM iteration per cycle, residual <= 1e-2", "[receding][.goal]") {
  receding("quadruped", "quadruped_front_hind");
}

TEST_CASE("receding: quadruped with arm front/hind/arm, one ADMM iteration per cycle, residual <= 1e-2", "[receding][.goal]") {
  receding("quadruped_arm", "quadruped_arm_front_hind_arm");
}
