// The MPC controller: one cycle per state (shifts by the elapsed node periods, ADMM iterations from
// the measured state), the command from the merged plan (node-0 torques, node-1 position and
// velocity), telemetry per cycle, bad states refused before they reach the solvers. In-process
// transport, short horizon (the transport does not change the cycle; test/runtime shows the
// processes give the same iterates).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "common/robot_state.hpp"
#include "coordinator/mpc_controller.hpp"
#include "ocp/partition.hpp"
#include "ocp/settings.hpp"

using namespace splitmpc;

namespace {

lcmt_robot_state stateAt(const model::RobotDescription& robot, int64_t seq, double t) {
  Eigen::VectorXd q = robot.nominalConfiguration();
  q[2] -= 0.005;
  return test::robotStateMessage(robot, q, seq, t);
}

/// ADMM settings under which every capped solve of one Ipopt iteration (the centralized MPC's
/// solver.max_iter = 1, see cappedAtOne) from a perturbed state is rejected: a violation below
/// 1e-12 is not reached in one iteration; the converged start-up solves are accepted.
admm::AdmmSettings rejectingCappedSolves() {
  admm::AdmmSettings as = admm::loadAdmmSettings(admm::defaultAdmmSettingsPath());
  as.accept_infeasibility = 1e-12;
  return as;
}

/// The shipped OCP settings at horizon `nodes`, each warm solve capped after one Ipopt iteration
/// (three may converge a standing problem).
ocp::OcpSettings cappedAtOne(int nodes) {
  ocp::OcpSettings os = ocp::loadOcpSettings(ocp::defaultOcpSettingsPath());
  os.nodes = nodes;
  os.max_iter = 1;
  return os;
}

/// The centralized MPC standing, with the shipped fallback limits.
coordinator::MpcSettings centralizedStand() {
  coordinator::MpcSettings ms;
  ms.mode = "centralized";
  ms.gait.gait = "stand";
  return ms;
}

}  // namespace

TEST_CASE("the MPC controller commands the merged plan and shifts by the elapsed node periods", "[mpc]") {
  const auto robot = model::loadRobotDescription(model::robotYamlPath("quadruped"));
  ocp::OcpSettings os = ocp::loadOcpSettings(ocp::defaultOcpSettingsPath());
  os.nodes = 10;
  const admm::AdmmSettings as = admm::loadAdmmSettings(admm::defaultAdmmSettingsPath());
  admm::AdmmDriver driver(robot, ocp::loadPartition(ocp::partitionPath("quadruped_front_hind"), robot), os, as);
  coordinator::MpcSettings ms;
  ms.gait.gait = "trot";
  ms.admm_iterations = 2;
  ms.period = 1e-9;  // s: every cycle is longer, so each counts as a deadline miss
  coordinator::MpcController mpc(driver, robot, ms);
  mpc.start(robot.nominalConfiguration(), Eigen::VectorXd::Zero(robot.nv()), 0.0);
  CHECK(mpc.telemetry().deadline_misses == 0);  // the start-up is not a cycle
  CHECK(mpc.startupIterations() >= 1);
  CHECK(driver.tick() == 0);

  REQUIRE(mpc.answer(stateAt(robot, 7, 0.02), 5000) == coordinator::StateCheck::kOk);
  CHECK(driver.tick() == 2);  // 0.02 s elapsed at dt = 0.01 s: two shifts
  const lcmt_joint_command& c = mpc.command();
  CHECK(c.state_seq == 7);
  CHECK(c.mpc_tick == 0);
  CHECK(c.utime == 5000);
  const Eigen::VectorXd tau = driver.mergedTorques(0);
  Eigen::VectorXd q1, v1;
  driver.mergedState(1, q1, v1);
  REQUIRE(c.tau_ff.size() == static_cast<std::size_t>(robot.nj()));
  for (int j = 0; j < robot.nj(); ++j) {
    const auto u = static_cast<std::size_t>(j);
    CHECK(c.tau_ff[u] == tau[j]);
    CHECK(c.q_des[u] == q1[7 + j]);
    CHECK(c.v_des[u] == v1[6 + j]);
    CHECK(c.kp[u] == ms.kp);
    CHECK(std::isfinite(c.tau_ff[u]));
  }
  // The plan starts at the measured state (6h): node 0 of the merged plan is the state sent.
  Eigen::VectorXd q0, v0;
  driver.mergedState(0, q0, v0);
  CHECK(q0[2] == Approx(robot.nominalConfiguration()[2] - 0.005).margin(1e-12));
  const lcmt_mpc_telemetry& t = mpc.telemetry();
  CHECK(t.admm_iterations == 2);
  CHECK(t.residual_norm.size() == 2u);
  CHECK(t.num_subsystems == 2);
  CHECK(t.subsystem_name[0] == "front");
  CHECK(t.ipopt_iterations[0] >= 2);
  CHECK(mpc.cycleSeconds().size() == 1u);
  CHECK(t.deadline_misses == 1);

  // A second state one control period later: two more shifts; the command answers it.
  REQUIRE(mpc.answer(stateAt(robot, 8, 0.04), 6000) == coordinator::StateCheck::kOk);
  CHECK(mpc.telemetry().deadline_misses == 2);  // cumulative
  CHECK(driver.tick() == 4);
  CHECK(mpc.command().mpc_tick == 1);
  CHECK(mpc.command().state_seq == 8);
}

TEST_CASE("the MPC controller refuses bad states before they reach the solvers", "[mpc]") {
  const auto robot = model::loadRobotDescription(model::robotYamlPath("quadruped"));
  ocp::OcpSettings os = ocp::loadOcpSettings(ocp::defaultOcpSettingsPath());
  os.nodes = 5;
  admm::AdmmDriver driver(robot, {ocp::centralized(model::buildModel(robot))}, os,
                          admm::loadAdmmSettings(admm::defaultAdmmSettingsPath()));
  coordinator::MpcSettings ms;
  ms.mode = "centralized";
  coordinator::MpcController mpc(driver, robot, ms);
  mpc.start(robot.nominalConfiguration(), Eigen::VectorXd::Zero(robot.nv()), 0.0);
  lcmt_robot_state nan = stateAt(robot, 1, 0.02);
  nan.v[3] = std::numeric_limits<double>::quiet_NaN();
  std::string why;
  CHECK(mpc.answer(nan, 1, &why) == coordinator::StateCheck::kNonFinite);
  CHECK(why == "non-finite value in v");
  lcmt_robot_state short_state = stateAt(robot, 2, 0.02);
  short_state.q.pop_back();
  CHECK(mpc.answer(short_state, 1, &why) == coordinator::StateCheck::kWrongSize);
  CHECK(driver.tick() == 0);  // nothing was shifted or solved
  CHECK(mpc.command().mpc_tick == -1);
  CHECK(mpc.cycleSeconds().empty());
  CHECK(mpc.telemetry().mode == "centralized");
}

TEST_CASE("user commands change the references, bad ones are refused and the previous one stays", "[mpc]") {
  const auto robot = model::loadRobotDescription(model::robotYamlPath("quadruped"));
  ocp::OcpSettings os = ocp::loadOcpSettings(ocp::defaultOcpSettingsPath());
  os.nodes = 5;
  admm::AdmmDriver driver(robot, {ocp::centralized(model::buildModel(robot))}, os,
                          admm::loadAdmmSettings(admm::defaultAdmmSettingsPath()));
  coordinator::MpcController mpc(driver, robot, {});
  lcmt_user_command c{};
  c.base_velocity[0] = 0.4;
  c.base_velocity[1] = -0.1;
  c.yaw_rate = 0.2;
  c.base_height = 0.0;
  c.gait = "pace";
  c.has_ee_target = false;
  std::string why;
  REQUIRE(mpc.applyUserCommand(c, &why));
  const Eigen::VectorXd q = robot.nominalConfiguration();
  const ocp::Reference& r = mpc.referenceAt(0.0, q);
  CHECK(r.base_twist(0, 3) == 0.4);
  CHECK(r.base_twist(1, 3) == -0.1);
  CHECK(r.base_twist(5, 3) == 0.2);
  CHECK(mpc.references().settings().gait == "pace");
  lcmt_user_command bad = c;
  bad.base_velocity[0] = std::numeric_limits<double>::infinity();
  CHECK_FALSE(mpc.applyUserCommand(bad, &why));
  CHECK(why.find("velocity[0]") != std::string::npos);
  bad = c;
  bad.gait = "gallop";
  CHECK_FALSE(mpc.applyUserCommand(bad, &why));
  CHECK(why.find("gallop") != std::string::npos);
  CHECK(mpc.references().settings().velocity[0] == 0.4);  // the previous command stays
  CHECK(mpc.references().settings().gait == "pace");

  // During a maneuver a command is refused, naming the maneuver, and changes nothing.
  coordinator::MpcSettings with_maneuver;
  with_maneuver.maneuver = gait::loadManeuverSettings(gait::maneuverPath("stand_up"));
  coordinator::MpcController rearing(driver, robot, with_maneuver);
  CHECK_FALSE(rearing.applyUserCommand(c, &why));
  CHECK(why == "the maneuver 'stand_up' is running (its references replace the command's)");
  CHECK(rearing.references().settings().gait == "trot");
  CHECK(rearing.references().settings().velocity[0] == 0.0);
}

TEST_CASE("rejected solves fall back to the shifted previous plan, then to the safe stand", "[mpc][faults]") {
  // The shipped limits (MpcSettings' defaults: more than 5 failed cycles in a row, or a plan older
  // than 10 nodes): cycles 0.01 s apart reach the count first (6 failed cycles, plan 6 nodes old),
  // cycles 0.04 s apart the age (3 failed cycles, plan 12 nodes old).
  const coordinator::MpcSettings shipped;
  REQUIRE(shipped.max_failed_cycles == 5);
  REQUIRE(shipped.max_plan_age == 10);
  for (const double spacing : {0.01, 0.04}) {
    INFO("cycles " << spacing << " s apart");
    const auto robot = model::loadRobotDescription(model::robotYamlPath("quadruped"));
    const ocp::OcpSettings os = cappedAtOne(20);
    admm::AdmmDriver driver(robot, {ocp::centralized(model::buildModel(robot))}, os, rejectingCappedSolves());
    coordinator::MpcController mpc(driver, robot, centralizedStand());
    mpc.start(robot.nominalConfiguration(), Eigen::VectorXd::Zero(robot.nv()), 0.0);
    const Eigen::VectorXd plan = driver.plan(0);  // the accepted start-up plan
    const ocp::Layout& L = driver.problem(0).layout;
    const int nodes_per_cycle = static_cast<int>(std::lround(spacing / os.dt));
    int cycle = 0;
    auto too_old = [&] { return nodes_per_cycle * cycle > shipped.max_plan_age; };
    while (true) {
      ++cycle;
      REQUIRE(mpc.answer(stateAt(robot, cycle, spacing * cycle), 0) == coordinator::StateCheck::kOk);
      if (cycle > shipped.max_failed_cycles || too_old()) break;
      INFO("cycle " << cycle);
      CHECK(mpc.telemetry().mode == "fallback");
      CHECK(driver.plan(0) == plan);  // nothing accepted
      // Commanded from the start-up plan as many nodes later as the cycles' time.
      const int age = nodes_per_cycle * cycle;
      for (int a = 0; a < L.nj; ++a) {
        CHECK(mpc.command().tau_ff[static_cast<std::size_t>(a)] == plan[L.tau(age, a)]);
        CHECK(mpc.command().q_des[static_cast<std::size_t>(a)] == plan[L.jointPosition(age + 1, a)]);
      }
    }
    // The cycle past a limit: the safe stand.
    CHECK(cycle == (spacing < 0.02 ? shipped.max_failed_cycles + 1 : 3));
    CHECK(mpc.telemetry().mode == "safe_stand");
    for (int j = 0; j < robot.nj(); ++j) {
      CHECK(mpc.command().tau_ff[static_cast<std::size_t>(j)] == 0.0);
      CHECK(mpc.command().q_des[static_cast<std::size_t>(j)] == robot.nominal_posture[j]);
    }
    CHECK(mpc.fallbackCycles() == cycle);
    CHECK(mpc.safeStandCycles() == 1);
    CHECK(mpc.rejectedSolves() >= cycle);
  }
}

namespace {

std::vector<std::vector<std::string>> csvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    rows.emplace_back();
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) rows.back().push_back(cell);
  }
  return rows;
}

}  // namespace

TEST_CASE("the per-cycle CSV records hold the reserved cycles: timing, mode, solves, joints, base", "[mpc]") {
  const auto robot = model::loadRobotDescription(model::robotYamlPath("quadruped"));
  const ocp::OcpSettings os = cappedAtOne(5);
  // Every capped solve rejected: a fallback cycle, then the safe stand.
  admm::AdmmDriver driver(robot, {ocp::centralized(model::buildModel(robot))}, os, rejectingCappedSolves());
  coordinator::MpcSettings ms = centralizedStand();
  ms.max_failed_cycles = 1;  // a fallback cycle and a safe-stand cycle within the 3 recorded here
  coordinator::MpcController mpc(driver, robot, ms);
  mpc.recordCycles(2);
  mpc.start(robot.nominalConfiguration(), Eigen::VectorXd::Zero(robot.nv()), 0.0);
  for (int cycle = 1; cycle <= 3; ++cycle)
    REQUIRE(mpc.answer(stateAt(robot, cycle, 0.02 * cycle), 0) == coordinator::StateCheck::kOk);
  CHECK(mpc.recordedCycles() == 2u);
  CHECK(mpc.unrecordedCycles() == 1);

  std::ostringstream cycles, joints;
  mpc.writeCycleCsv(cycles);
  mpc.writeJointCsv(joints);
  const auto c = csvRows(cycles.str());
  REQUIRE(c.size() == 3u);  // header + the 2 reserved cycles
  CHECK(c[0] == std::vector<std::string>{"cycle", "sim_time_s", "cycle_s", "residual", "mode",
                                         "solve_s_" + driver.problem(0).subsystem.name,
                                         "ipopt_iterations_" + driver.problem(0).subsystem.name});
  for (std::size_t r = 1; r < c.size(); ++r) REQUIRE(c[r].size() == c[0].size());
  CHECK(c[1][0] == "0");
  CHECK(std::stod(c[1][1]) == Approx(0.02));
  CHECK(std::stod(c[2][1]) == Approx(0.04));
  CHECK(std::stod(c[1][2]) == Approx(mpc.cycleSeconds()[0]).epsilon(1e-8));
  CHECK(c[1][4] == "fallback");
  CHECK(c[2][4] == "safe_stand");
  CHECK(std::stod(c[1][5]) > 0.0);  // the Ipopt call's wall time
  CHECK(std::stoi(c[1][6]) == 1);   // one capped Ipopt iteration

  const auto j = csvRows(joints.str());
  REQUIRE(j.size() == 3u);
  const std::size_t nj = static_cast<std::size_t>(robot.nj()), base = 2 + 2 * nj;
  REQUIRE(j[0].size() == base + 13u);  // cycle, time, q and v per joint, base pose (7) and twist (6)
  CHECK(j[0][2] == "q_" + robot.joints[0]);
  CHECK(j[0][2 + nj] == "v_" + robot.joints[0]);
  CHECK(j[0][base] == "base_x");
  CHECK(j[0][base + 3] == "base_qw");
  CHECK(j[0][base + 12] == "base_wz");
  for (std::size_t r = 1; r < j.size(); ++r) REQUIRE(j[r].size() == j[0].size());
  for (int k = 0; k < robot.nj(); ++k)
    CHECK(std::stod(j[1][2 + static_cast<std::size_t>(k)]) == Approx(robot.nominal_posture[k]));
  const Eigen::VectorXd q0 = robot.nominalConfiguration();
  CHECK(std::stod(j[1][base + 2]) == Approx(q0[2] - 0.005));  // stateAt lowers the base by 5 mm
  CHECK(std::stod(j[1][base + 3]) == Approx(q0[3]));          // quaternion w first, as in q
  for (std::size_t d = 7; d < 13; ++d) CHECK(std::stod(j[1][base + d]) == Approx(0.0).margin(1e-12));
}

namespace {

/// The distributed MPC with the shipped partition, settings and cycle budget (N = 50) answering one
/// standing state while commanded to trot at `velocity` m/s.
struct StartUp {
  bool converged = false;
  double residual = 0.0;
  long rejected_first_cycle = 0, fallback = 0;
};

/// The start-up at `velocity` with the shipped front/hind partition and settings (or
/// `ipopt_iterations` per local solve when > 0).
StartUp startAt(double velocity, int ipopt_iterations = 0) {
  const auto robot = model::loadRobotDescription(model::robotYamlPath("quadruped"));
  const ocp::OcpSettings os = ocp::loadOcpSettings(ocp::defaultOcpSettingsPath());
  admm::AdmmSettings as = admm::forRobot(admm::loadAdmmSettings(admm::defaultAdmmSettingsPath()), robot);
  const std::string partition = ocp::partitionPath("quadruped_front_hind");
  if (ipopt_iterations > 0) as.ipopt_iterations = ipopt_iterations;
  admm::AdmmDriver driver(robot, ocp::loadPartition(partition, robot), os, as);
  coordinator::MpcSettings ms;
  ms.gait = gait::loadGaitSettings(gait::defaultGaitSettingsPath());
  ms.gait.gait = "trot";
  ms.gait.velocity = Eigen::Vector2d(velocity, 0.0);
  coordinator::MpcController mpc(driver, robot, ms);
  std::string why;
  REQUIRE(mpc.answer(test::robotStateMessage(robot, robot.nominalConfiguration(), 0, 0.0), 0, &why) ==
          coordinator::StateCheck::kOk);
  StartUp out;
  out.converged = mpc.startupConverged();
  out.residual = mpc.startupResidual();
  for (const auto& s : driver.lastSolves()) out.rejected_first_cycle += s.accepted ? 0 : 1;
  out.fallback = mpc.fallbackCycles();
  return out;
}

}  // namespace

TEST_CASE("a start-up whose capped local solves are rejected runs again with converged ones", "[mpc]") {
  // With 2 Ipopt iterations per local solve the capped start-up at the paper's 0.3 m/s succeeds
  // and is kept as it is.
  const StartUp slow = startAt(0.3, 2);
  CHECK_FALSE(slow.converged);
  CHECK(slow.residual < 0.05);
  CHECK(slow.rejected_first_cycle == 0);
  // With the shipped single iteration the capped solves of the start-up at 0.3 m/s are rejected
  // too: it runs again to convergence, and the first cycle's capped solves are accepted.
  const StartUp shipped = startAt(0.3);
  CHECK(shipped.converged);
  CHECK(shipped.residual < 0.05);
  CHECK(shipped.rejected_first_cycle == 0);
  CHECK(shipped.fallback == 0);
  // At 0.5 m/s the first ADMM iteration's capped solves stay above their acceptance bound (a
  // violation of about 1.3 against 0.5) and, rejected, never move: the residual stayed at 1.71 and
  // every cycle was a fallback. Run again to convergence, the start-up ends with the consensus
  // (0.008 measured; bound 0.05, the capped 0.3 m/s start-up's order) and the first cycle's capped
  // solves are accepted.
  const StartUp fast = startAt(0.5);
  CHECK(fast.converged);
  CHECK(fast.residual < 0.05);
  CHECK(fast.rejected_first_cycle == 0);
  CHECK(fast.fallback == 0);
}
