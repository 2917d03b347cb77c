// Faults of the solver processes in the middle of an MPC trot (real splitmpc_subsystem_solver
// processes, front/hind, N = 10, trot reference at 0.3 m/s, the coordinator's MpcController with
// ProcessRuntime's restart as its recovery): a solver killed with SIGKILL, or stopped with SIGSTOP
// (hung), is detected, the cycle is commanded from the remaining plans, the process is replaced
// and re-attached, its subsystem re-solved cold, and the next cycles are normal again, within 1 s
// of the fault. A solver stopped for less than the timeout and continued (SIGCONT) only delays
// its answer: no restart, consensus goes on.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>

#include "common/robot_state.hpp"
#include "coordinator/mpc_controller.hpp"
#include "runtime/process_runtime.hpp"
#include "ocp/partition.hpp"
#include "ocp/settings.hpp"

using namespace splitmpc;

namespace {

lcmt_robot_state stateAt(const model::RobotDescription& robot, int64_t seq, double t) {
  return test::robotStateMessage(robot, robot.nominalConfiguration(), seq, t);
}

coordinator::MpcSettings trotSettings() {
  coordinator::MpcSettings ms;
  ms.gait.gait = "trot";
  ms.gait.velocity[0] = 0.3;
  return ms;
}

runtime::Run frontHindRun() {
  runtime::RunConfig config;
  config.robot_yaml = model::robotYamlPath("quadruped");
  config.partition_yaml = ocp::partitionPath("quadruped_front_hind");
  config.ocp_yaml = ocp::defaultOcpSettingsPath();
  config.admm_yaml = admm::defaultAdmmSettingsPath();
  config.nodes = 10;
  return runtime::loadRun(config);
}

/// The distributed MPC on a trot reference through real solver processes, the process restart as
/// its recovery, answering a standing state every 20 ms; `timeout` is the hung-solver bound.
struct TrotRun {
  runtime::Run run;
  runtime::ProcessRuntime rt;
  admm::AdmmDriver driver;
  coordinator::MpcController mpc;
  int seq = 0;
  TrotRun(const std::string& run_id, std::chrono::milliseconds timeout)
      : run(frontHindRun()),
        rt(run, options(run_id)),
        driver(run.robot, run.partition, run.ocp, run.admm, rt.transportFactory()),
        mpc(driver, run.robot, trotSettings()) {
    mpc.setRecovery([this](int i) { rt.restartSolver(i); });
    mpc.start(run.robot.nominalConfiguration(), Eigen::VectorXd::Zero(run.robot.nv()), 0.0);
    rt.transport().setTimeout(timeout);
  }
  static runtime::RuntimeOptions options(const std::string& run_id) {
    runtime::RuntimeOptions opt;
    opt.run_id = run_id;
    return opt;
  }
  /// Runs cycles until one is commanded from the new consensus ("distributed"), then requires
  /// three more such cycles: the loop is normal before a fault is injected. The first cycle
  /// after the start-up is commanded from the shifted start-up plan ("fallback") when one of its
  /// capped local solves is rejected (violation above admm.yaml's accept_infeasibility).
  void reachNormal() {
    int k = 0;
    while (cycle() != "distributed" && ++k < 5) {
    }
    REQUIRE(k < 5);
    for (int n = 0; n < 3; ++n) CHECK(cycle() == "distributed");
  }
  /// One MPC cycle; returns the telemetry mode.
  std::string cycle() {
    ++seq;
    REQUIRE(mpc.answer(stateAt(run.robot, seq, 0.02 * seq), 0) == coordinator::StateCheck::kOk);
    return mpc.telemetry().mode;
  }
};

void faultAndRecover(int signal_number) {
  // A hung solver is noticed after the shipped timeout (the coordinator's default, 500 ms).
  TrotRun t("test_faults_" + std::to_string(::getpid()) + "_" + std::to_string(signal_number),
            runtime::RuntimeOptions{}.hung_timeout);
  runtime::ProcessRuntime& rt = t.rt;
  coordinator::MpcController& mpc = t.mpc;
  auto cycle = [&t] { return t.cycle(); };
  t.reachNormal();
  const pid_t victim = rt.processes().pids()[1];
  ::kill(victim, signal_number);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string during = cycle();  // detects the fault, replaces the process, re-solves hind
  std::string after;
  int cycles_to_normal = 0;
  do {
    after = cycle();
    ++cycles_to_normal;
  } while (after != "distributed" && cycles_to_normal < 20);
  const double recovery_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO("signal " << signal_number << ": fault cycle mode " << during << ", failure: " << mpc.lastSolverFailure()
                 << "; normal again after " << cycles_to_normal << " cycles, " << recovery_s << " s");
  CHECK(mpc.solverRestarts() == 1);
  CHECK(rt.restarts() == 1);
  CHECK(after == "distributed");
  CHECK(recovery_s < 1.0);  // the bound for resuming consensus (not a speed benchmark)
  const pid_t replacement = rt.processes().pids()[1];
  CHECK(replacement != victim);
  CHECK(ipc::processAlive(replacement, 0));
  CHECK_FALSE(ipc::processAlive(victim, 0));
  CHECK(rt.link().slot(1).solverPid() == replacement);
  CHECK(mpc.lastSolverFailure().find("subsystem hind") != std::string::npos);
  rt.shutdown();
}

}  // namespace

TEST_CASE("a solver stopped briefly (SIGSTOP then SIGCONT within the timeout) delays one cycle and is not restarted", "[faults]") {
  TrotRun t("test_faults_cont_" + std::to_string(::getpid()), std::chrono::milliseconds(1000));
  runtime::ProcessRuntime& rt = t.rt;
  coordinator::MpcController& mpc = t.mpc;
  auto cycle = [&t] { return t.cycle(); };
  t.reachNormal();
  const pid_t victim = rt.processes().pids()[0];
  ::kill(victim, SIGSTOP);
  // Continued 150 ms later by another process, while the coordinator waits for its answer.
  const pid_t waker = ::fork();
  REQUIRE(waker >= 0);
  if (waker == 0) {
    ::usleep(150000);
    ::kill(victim, SIGCONT);
    ::_exit(0);
  }
  const std::string during = cycle();
  int st = 0;
  ::waitpid(waker, &st, 0);
  std::string after;
  for (int k = 0; k < 3; ++k) after = cycle();
  INFO("cycle with the stopped solver: mode " << during << "; failure text: '" << mpc.lastSolverFailure() << "'");
  CHECK(during == "distributed");  // its answer came late, within the timeout
  CHECK(after == "distributed");
  CHECK(mpc.solverRestarts() == 0);
  CHECK(rt.restarts() == 0);
  CHECK(rt.processes().pids()[0] == victim);
  CHECK(ipc::processAlive(victim, 0));
  rt.shutdown();
}

TEST_CASE("a solver killed with SIGKILL mid-trot is replaced and the MPC resumes within 1 s", "[faults]") {
  faultAndRecover(SIGKILL);
}

TEST_CASE("a solver stopped with SIGSTOP (hung) mid-trot is detected, replaced and the MPC resumes within 1 s", "[faults]") {
  faultAndRecover(SIGSTOP);
}
