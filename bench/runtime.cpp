// Benchmark suite "runtime": the multi-process runtime (issue 6). So far: handoff latency through
// one slot of the run's shared-memory segment, coordinator and a solver process (fork), with the
// payload of a half-quadruped subsystem (its NLP variables one way, the base-twist trajectory back).
// On 2 cores (coordinator on core 0, solver on core 1) and on 1 core (both on core 0).
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "bench/report.hpp"
#include "ipc/link.hpp"
#include "model/robot_description.hpp"

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kWarmup = 2000;
constexpr int kExchanges = 20000;
constexpr std::chrono::microseconds kTimeout{1000000};  // a stalled exchange fails the bench, not hangs it

/// The spec of the quadruped split into front and hind halves, horizon N. The parameters of a
/// subsystem are the other half's NLP variables: per node [q_base 7, q 6, v_base 6, v 6, tau 6,
/// lambda 2 x 3] = 37, terminal state 13 + 12 (N * 37 + 25 doubles).
splitmpc::ipc::LayoutSpec halvesSpec(const splitmpc::model::RobotDescription& robot, int N) {
  splitmpc::ipc::LayoutSpec spec;
  spec.robot = robot.name;
  spec.nq = robot.nq();
  spec.nv = robot.nv();
  spec.horizon = N;
  spec.contacts = static_cast<int>(robot.contacts.size());
  spec.reference_size = (N + 1) * 13;
  struct Half {
    const char *name, *left, *right;  // subsystem name, prefixes of its joints and contacts
  };
  for (const Half& half : {Half{"front", "LF", "RF"}, Half{"hind", "LH", "RH"}}) {
    const std::string a = half.left, b = half.right;
    std::int64_t n = 0, c = 0;
    for (const std::string& j : robot.joints) n += (j.rfind(a, 0) == 0 || j.rfind(b, 0) == 0) ? 1 : 0;
    for (const auto& k : robot.contacts) c += (k.name.rfind(a, 0) == 0 || k.name.rfind(b, 0) == 0) ? 1 : 0;
    splitmpc::ipc::SubsystemSpec s;
    s.name = half.name;
    s.primal_size = N * (13 + 3 * n + 3 * c) + 13 + 2 * n;
    s.dual_size = N * ((6 + n) + (7 + n) + 8 * c);
    s.parameter_size = s.primal_size;  // the other half's variables (same size by symmetry)
    spec.subsystems.push_back(s);
  }
  return spec;
}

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
  r.roundtrip_us.reserve(kExchanges);
  bool ok = true;
  for (int k = 0; k < kWarmup + kExchanges && ok; ++k) {
    const auto t0 = Clock::now();
    slot.parameters = payload;
    slot.postRequest(splitmpc::ipc::Command::Solve, static_cast<std::uint64_t>(k), 0);
    ok = slot.waitResponse(kTimeout) == splitmpc::ipc::WaitStatus::Ok;
    back = slot.twist;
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

}  // namespace

int main(int argc, char** argv) {
  const auto robot = splitmpc::model::loadRobotDescription(splitmpc::model::robotYamlPath("quadruped"));
  const splitmpc::ipc::LayoutSpec spec = halvesSpec(robot, 50);
  const auto& front = spec.subsystems[0];
  const std::string payload = std::to_string(front.parameter_size) + " doubles in, " +
                              std::to_string(spec.baseTwistSize()) + " back";

  splitmpc::bench::Report report("runtime", 2);
  const Result two = measure(spec, 0, 1);
  const Result one = measure(spec, 0, 0);
  if (!two.ok || !one.ok) {
    std::fprintf(stderr, "bench runtime: an exchange failed or timed out\n");
    return 1;
  }
  const auto rt2 = splitmpc::bench::summarize(two.roundtrip_us);
  const auto rt1 = splitmpc::bench::summarize(one.roundtrip_us);
  const std::string n = std::to_string(rt2.count) + " exchanges";
  report.add("ipc.handoff_p50_us", rt2.p50 / 2, "us", "one-way = round trip / 2; 2 cores; " + payload + "; " + n);
  report.add("ipc.handoff_p99_us", rt2.p99 / 2, "us", "2 cores; " + goal(rt2.p99 / 2));
  report.add("ipc.roundtrip_p50_us", rt2.p50, "us", "2 cores; copies of both payloads included");
  report.add("ipc.roundtrip_p99_us", rt2.p99, "us", "2 cores; max " + std::to_string(static_cast<int>(rt2.max)) + " us");
  report.add("ipc.handoff_p50_us_1core", rt1.p50 / 2, "us", "1 core: both processes on core 0");
  report.add("ipc.handoff_p99_us_1core", rt1.p99 / 2, "us", "1 core; " + goal(rt1.p99 / 2));
  report.write(splitmpc::bench::outputDir(argc, argv));
  return 0;
}
