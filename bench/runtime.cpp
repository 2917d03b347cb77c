// Benchmark suite "runtime": the multi-process runtime (issue 6).
// 1. Handoff latency through one slot of the run's shared-memory segment, coordinator and a solver
//    process (fork), with the payload of the front half of the quadruped (its packed parameters one
//    way, its NLP variables and base twist back). 2 cores (coordinator on core 0, solver on core 1)
//    and 1 core (both on core 0).
// 2. MPC cycles end to end through the real solver processes (splitmpc_subsystem_solver), N = 50,
//    config/ocp.yaml and config/admm.yaml as the coordinator uses them: per cycle one shift and one
//    ADMM iteration (the paper's real-time iteration) on the closed loop's references (config/gait.yaml:
//    a trot at zero commanded velocity, from the standing configuration), the next initial state
//    taken from the plan (open loop: no simulator). Distributed (front/hind) on 2 cores and on 1
//    core, centralized (one process) in the same run. Coordination = cycle wall time minus the
//    slowest subsystem's solve time (packing, handoffs, waits, the ADMM update, the shift).
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "admm/admm.hpp"
#include "bench/report.hpp"
#include "gait/gait.hpp"
#include "ipc/link.hpp"
#include "model/robot_description.hpp"
#include "runtime/process_runtime.hpp"
#include "ocp/partition.hpp"
#include "ocp/settings.hpp"

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kWarmup = 2000;
constexpr int kExchanges = 20000;
constexpr std::chrono::microseconds kTimeout{1000000};  // a stalled exchange fails the bench, not hangs it

/// The solver process: answers every request on slot "front" by reading the parameters into its
/// own buffer (as a solver copies them into its NLP) and publishing a base-twist trajectory.
int solverProcess(const std::string& run_id, const splitmpc::ipc::LayoutSpec& spec, int core) {
  splitmpc::bench::pinToCore(core);
  splitmpc::ipc::SolverLink link(run_id, spec, "front");
  Eigen::VectorXd in(link.parameters.size());
  Eigen::MatrixXd twist = Eigen::MatrixXd::Constant(6, spec.horizon + 1, 0.25);
  for (;;) {
    const auto w = link.waitRequest(kTimeout);
    if (w == splitmpc::ipc::WaitStatus::Exit) return 0;
    if (w != splitmpc::ipc::WaitStatus::Ok) return 1;
    in = link.parameters;
    twist(0, 0) = in[0];
    link.primal.setConstant(in[1]);
    link.twist = twist;
    link.status().iterations = 1;
    link.postResponse();
  }
}

struct Result {
  std::vector<double> roundtrip_us;
  bool ok = false;
};

/// Round trips of one exchange each (parameters in, twist back), coordinator on `coordinator_core`.
Result measure(const splitmpc::ipc::LayoutSpec& spec, int coordinator_core, int solver_core) {
  const std::string run_id = "bench_runtime_" + std::to_string(::getpid()) + "_" + std::to_string(solver_core);
  Result r;
  splitmpc::ipc::CoordinatorLink link(run_id, spec);
  const pid_t child = ::fork();
  if (child == 0) ::_exit(solverProcess(run_id, spec, solver_core));
  splitmpc::bench::pinToCore(coordinator_core);
  splitmpc::ipc::CoordinatorSlot& slot = link.slot(0);
  Eigen::VectorXd payload = Eigen::VectorXd::LinSpaced(slot.parameters.size(), -1.0, 1.0);
  Eigen::MatrixXd back(6, spec.horizon + 1);
  Eigen::VectorXd primal(slot.primal.size());
  r.roundtrip_us.reserve(kExchanges);
  bool ok = true;
  for (int k = 0; k < kWarmup + kExchanges && ok; ++k) {
    const auto t0 = Clock::now();
    slot.parameters = payload;
    slot.postRequest(splitmpc::ipc::Command::Solve, static_cast<std::uint64_t>(k), 0);
    ok = slot.waitResponse(kTimeout) == splitmpc::ipc::WaitStatus::Ok;
    back = slot.twist;
    primal = slot.primal;
    const auto t1 = Clock::now();
    ok = ok && back(0, 0) == payload[0];
    if (k >= kWarmup) r.roundtrip_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  link.requestExit();
  int status = 0;
  ::waitpid(child, &status, 0);
  r.ok = ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return r;
}

std::string goal(double p99_us) {
  return std::string("goal <= 50 us: ") + (p99_us <= 50.0 ? "met" : "not met");
}

struct Cycles {
  std::vector<double> cycle_ms, coordination_share;
  long rejected = 0;
  double residual_mean = 0.0;
};

/// `count` MPC cycles of `run` through its solver processes on `cores` (coordinator on core 0).
Cycles cycles(const splitmpc::runtime::Run& run, const std::vector<int>& cores, const std::string& tag, int count) {
  namespace sm = splitmpc;
  constexpr int kWarm = 5;
  sm::runtime::RuntimeOptions opt;
  opt.run_id = "bench_cycle_" + std::to_string(::getpid()) + "_" + tag;
  opt.cores = cores;
  sm::runtime::ProcessRuntime rt(run, opt);
  sm::admm::AdmmDriver d(run.robot, run.partition, run.ocp, run.admm, rt.transportFactory());
  sm::bench::pinToCore(0);
  const sm::model::Model& md = d.problem(0).model;
  const int N = d.problem(0).layout.N;
  const double dt = run.ocp.dt;
  Eigen::VectorXd q = run.robot.nominalConfiguration(), v = Eigen::VectorXd::Zero(md.nv);
  double t = 0.2;
  const Eigen::VectorXd standing = q;
  sm::gait::ReferenceGenerator references(run.robot, md, N, dt, sm::gait::loadGaitSettings(sm::gait::defaultGaitSettingsPath()));
  sm::ocp::Reference ref;
  references.fill(t, standing, ref);
  d.initialize(q, v, ref);
  d.run(q, v, ref);
  Cycles c;
  for (int k = 0; k < kWarm + count; ++k) {
    d.mergedState(1, q, v);
    t += dt;
    references.fill(t, standing, ref);
    const auto t0 = Clock::now();
    d.shift(ref);
    const sm::admm::IterationRecord r = d.iterate(q, v, ref);
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    double slowest = 0.0;
    for (const auto& s : r.solves) slowest = std::max(slowest, s.solve_seconds);
    if (k < kWarm) continue;
    for (const auto& s : r.solves) c.rejected += s.accepted ? 0 : 1;
    c.cycle_ms.push_back(1e3 * wall);
    c.coordination_share.push_back((wall - slowest) / wall);
    c.residual_mean += r.residuals.primal / count;
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  if (const int rc = splitmpc::bench::checkArguments(argc, argv, "runtime", "The multi-process runtime: shared-memory handoff latency and MPC cycles through the solver processes.", {}); rc >= 0) return rc;
  namespace sm = splitmpc;
  sm::runtime::RunConfig config;
  config.robot_yaml = sm::model::robotYamlPath("quadruped");
  config.partition_yaml = sm::ocp::partitionPath("quadruped_front_hind");
  config.ocp_yaml = sm::ocp::defaultOcpSettingsPath();
  config.admm_yaml = sm::admm::defaultAdmmSettingsPath();
  const sm::runtime::Run run = sm::runtime::loadRun(config);
  const std::vector<sm::ocp::OcpProblem> problems = sm::runtime::buildProblems(run);
  std::vector<const sm::ocp::OcpProblem*> ptrs;
  for (const auto& p : problems) ptrs.push_back(&p);
  const sm::ipc::LayoutSpec spec = sm::runtime::layoutSpec(ptrs);
  const auto& front = spec.subsystems[0];
  const std::string payload = std::to_string(front.parameter_size) + " doubles in, " +
                              std::to_string(front.primal_size + spec.baseTwistSize()) + " back";

  sm::bench::Report report("runtime", 2);
  const Result two = measure(spec, 0, 1);
  const Result one = measure(spec, 0, 0);
  if (!two.ok || !one.ok) {
    std::fprintf(stderr, "bench runtime: an exchange failed or timed out\n");
    return 1;
  }
  const auto rt2 = sm::bench::summarize(two.roundtrip_us);
  const auto rt1 = sm::bench::summarize(one.roundtrip_us);
  const std::string n = std::to_string(rt2.count) + " exchanges";
  report.add("ipc.handoff_p50_us", rt2.p50 / 2, "us", "one-way = round trip / 2; 2 cores; " + payload + "; " + n);
  report.add("ipc.handoff_p99_us", rt2.p99 / 2, "us", "2 cores; " + goal(rt2.p99 / 2));
  report.add("ipc.roundtrip_p50_us", rt2.p50, "us", "2 cores; copies of both payloads included");
  report.add("ipc.roundtrip_p99_us", rt2.p99, "us", "2 cores; max " + std::to_string(static_cast<int>(rt2.max)) + " us");
  report.add("ipc.handoff_p50_us_1core", rt1.p50 / 2, "us", "1 core: both processes on core 0");
  report.add("ipc.handoff_p99_us_1core", rt1.p99 / 2, "us", "1 core; " + goal(rt1.p99 / 2));

  // MPC cycles: distributed on 2 and 1 cores, centralized, in the same run.
  constexpr int kCycles = 40;
  sm::runtime::RunConfig central_config = config;
  central_config.partition_yaml.clear();
  const sm::runtime::Run central = sm::runtime::loadRun(central_config);
  const Cycles d2 = cycles(run, {0, 1}, "d2", kCycles);
  const Cycles d1 = cycles(run, {0}, "d1", kCycles);
  const Cycles c1 = cycles(central, {1}, "c", kCycles);
  const auto s2 = sm::bench::summarize(d2.cycle_ms), s1 = sm::bench::summarize(d1.cycle_ms),
             sc = sm::bench::summarize(c1.cycle_ms);
  const auto share2 = sm::bench::summarize(d2.coordination_share);
  const auto share1 = sm::bench::summarize(d1.coordination_share);
  const auto sharec = sm::bench::summarize(c1.coordination_share);
  const std::string what = std::to_string(kCycles) + " cycles, N = " + std::to_string(run.ocp.nodes) + ", 1 ADMM iteration x " +
                           std::to_string(run.admm.ipopt_iterations) + " Ipopt iteration(s) per cycle";
  report.add("quadruped.distributed.cycle_p50_ms", s2.p50, "ms", "front/hind on 2 cores (cores 0, 1); " + what);
  report.add("quadruped.distributed.cycle_p99_ms", s2.p99, "ms", "2 cores");
  report.add("quadruped.distributed.cycle_p50_ms_1core", s1.p50, "ms", "front/hind both on core 0");
  report.add("quadruped.centralized.cycle_p50_ms", sc.p50, "ms", "one solver process on core 1; " + what);
  report.add("quadruped.centralized.cycle_p99_ms", sc.p99, "ms", "1 core");
  report.add("quadruped.speedup_p50", sc.p50 / s2.p50, "x", "centralized p50 / distributed p50 on 2 cores, same run");
  report.add("quadruped.speedup_p50_1core", sc.p50 / s1.p50, "x", "centralized p50 / distributed p50 on 1 core");
  const std::string share_goal = std::string("goal <= 5%: ") + (share2.p50 <= 0.05 ? "met" : "not met");
  report.add("quadruped.coordination_share", share2.p50, "-", "median over cycles, distributed on 2 cores; " + share_goal);
  report.add("quadruped.coordination_share_1core", share1.p50, "-", "distributed on 1 core (the solvers take turns)");
  report.add("quadruped.centralized.coordination_share", sharec.p50, "-", "the same path with one process");
  report.add("quadruped.distributed.rejected_solves", static_cast<double>(d2.rejected), "-",
             "local solves not handed on (2 cores run), of " + std::to_string(2 * kCycles));
  report.add("quadruped.distributed.residual_mean", d2.residual_mean, "m/s", "||r||_2 after each cycle, 2 cores run");
  report.write(sm::bench::outputDir(argc, argv));
  return 0;
}
