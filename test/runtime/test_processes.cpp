// The multi-process runtime: solver processes (the real splitmpc_subsystem_solver executable) driven
// through the segment give the in-process driver's iterates; a layout mismatch is refused with a
// clear error; solvers end with their coordinator, even when it is killed.
#include <catch2/catch.hpp>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include "admm/admm.hpp"
#include "common/gait_reference.hpp"
#include "runtime/process_runtime.hpp"
#include "runtime_test_util.hpp"

using namespace splitmpc;
using Catch::Matchers::Contains;

namespace {

constexpr int kNodes = 10;  // short horizon: the equality does not depend on N, the run time does

/// Everything the driver hands on, per step: plans of every subsystem, consensus, residuals.
struct Trace {
  std::vector<std::vector<Eigen::VectorXd>> plans;  // [step][subsystem]
  std::vector<Eigen::MatrixXd> consensus;
  std::vector<double> primal, dual;
  std::vector<int> iterations;
};

void record(admm::AdmmDriver& d, Trace& t) {
  std::vector<Eigen::VectorXd> p;
  for (int i = 0; i < d.size(); ++i) p.push_back(d.plan(i));
  t.plans.push_back(p);
  t.consensus.push_back(d.core().consensus());
}

/// Algorithm 1 on a trot reference: initialize (cold), 3 ADMM iterations, one MPC shift, 2 more.
Trace drive(admm::AdmmDriver& d, const runtime::Run& run) {
  const model::Model& md = d.problem(0).model;
  Trace t;
  Eigen::VectorXd q = run.robot.nominalConfiguration(), v = Eigen::VectorXd::Zero(md.nv);
  q[2] -= 0.01;  // not the reference: the first solves have work to do
  const double dt = run.ocp.dt;
  test::ShippedGait gait(run.robot, md, kNodes, dt);
  ocp::Reference ref = gait.at(0.2);
  REQUIRE(d.initialize(q, v, ref));
  record(d, t);
  for (int step = 0; step < 5; ++step) {
    if (step == 3) {
      d.mergedState(1, q, v);
      ref = gait.at(0.2 + dt);
      d.shift(ref);
    }
    const admm::IterationRecord r = d.iterate(q, v, ref);
    t.primal.push_back(r.residuals.primal);
    t.dual.push_back(r.residuals.dual);
    for (const auto& s : r.solves) t.iterations.push_back(s.iterations);
    record(d, t);
  }
  return t;
}

double maxDifference(const Trace& a, const Trace& b) {
  double worst = 0.0;
  REQUIRE(a.plans.size() == b.plans.size());
  for (std::size_t s = 0; s < a.plans.size(); ++s) {
    for (std::size_t i = 0; i < a.plans[s].size(); ++i)
      worst = std::max(worst, (a.plans[s][i] - b.plans[s][i]).cwiseAbs().maxCoeff());
    worst = std::max(worst, (a.consensus[s] - b.consensus[s]).cwiseAbs().maxCoeff());
  }
  for (std::size_t s = 0; s < a.primal.size(); ++s)
    worst = std::max({worst, std::abs(a.primal[s] - b.primal[s]), std::abs(a.dual[s] - b.dual[s])});
  return worst;
}

/// The Cpus_allowed_list of process `pid` ("0", "0-1", ...), from /proc.
std::string allowedCpus(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("Cpus_allowed_list:", 0) == 0) {
      const std::size_t v = line.find_first_not_of(" \t", line.find(':') + 1);
      return v == std::string::npos ? std::string() : line.substr(v);
    }
  return "<no Cpus_allowed_list in /proc/" + std::to_string(pid) + "/status>";
}

void compareWithInProcess(const std::string& robot, const std::string& partition) {
  const runtime::Run run = runtime::loadRun(test::runConfig(robot, partition, kNodes));
  admm::AdmmDriver local(run.robot, run.partition, run.ocp, run.admm);
  const Trace expected = drive(local, run);

  runtime::RuntimeOptions opt;
  opt.run_id = test::uniqueRunId("equal");
  opt.log_dir = test::outputDir();
  runtime::ProcessRuntime rt(run, opt);
  Trace got;
  {
    admm::AdmmDriver remote(run.robot, run.partition, run.ocp, run.admm, rt.transportFactory());
    REQUIRE(test::segmentExists(opt.run_id));
    for (pid_t pid : rt.processes().pids()) CHECK(test::alive(pid));
    // Each solver runs pinned to its core (solver i on core i mod cores online: the default).
    const long online = ::sysconf(_SC_NPROCESSORS_ONLN);
    for (std::size_t i = 0; i < rt.processes().pids().size(); ++i) {
      const int core = rt.processes().cores()[i];
      CHECK(core == static_cast<int>(static_cast<long>(i) % online));
      CHECK(allowedCpus(rt.processes().pids()[i]) == std::to_string(core));
    }
    got = drive(remote, run);
  }
  const std::vector<pid_t> pids = rt.processes().pids();
  CHECK(rt.shutdown() == 0);  // every solver left on the exit request, none had to be signalled
  for (pid_t pid : pids) CHECK_FALSE(test::alive(pid));
  CHECK_FALSE(test::segmentExists(opt.run_id));

  // The bound is 1e-9; the processes run the same code on bitwise the same inputs (the
  // segment copies doubles), so the difference is expected to be exactly 0.
  const double diff = maxDifference(expected, got);
  INFO(robot << " / " << (partition.empty() ? "centralized" : partition) << ": max |in-process - processes| = " << diff);
  CHECK(diff <= 1e-9);
  CHECK(got.iterations == expected.iterations);
  // The comparison is not vacuous: the iterates moved.
  CHECK((expected.plans.front()[0] - expected.plans.back()[0]).cwiseAbs().maxCoeff() > 1e-6);
}

}  // namespace

TEST_CASE("solver processes reproduce the in-process iterates: quadruped front/hind", "[processes]") {
  compareWithInProcess("quadruped", "quadruped_front_hind");
}

TEST_CASE("solver processes reproduce the in-process iterates: quadruped_arm front/hind/arm", "[processes]") {
  // Derived from the tree (equal to config/partitions/quadruped_arm_front_hind_arm.yaml, test/admm):
  // the solver processes derive it again from their --partition argument.
  compareWithInProcess("quadruped_arm", "auto:front_hind_arm");
}

TEST_CASE("the partition argument: names, paths and auto[:RULE] round-trip to the solver processes", "[processes]") {
  runtime::RunConfig c;
  runtime::setPartition(c, "auto");
  CHECK(c.partition_rule == "front_hind");
  CHECK(c.partition_yaml.empty());
  CHECK(runtime::partitionArgument(c) == "auto:front_hind");
  runtime::setPartition(c, "auto:per_leg");
  CHECK(c.partition_rule == "per_leg");
  runtime::setPartition(c, "quadruped_per_leg");
  CHECK(c.partition_rule.empty());
  CHECK(c.partition_yaml == std::string(SPLITMPC_CONFIG_DIR) + "/partitions/quadruped_per_leg.yaml");
  runtime::setPartition(c, "my/partition.yaml");
  CHECK(runtime::partitionArgument(c) == "my/partition.yaml");
  // What the coordinator hands to a solver is what the solver turns back into the same config.
  runtime::setPartition(c, "auto:left_right");
  const std::vector<std::string> args = runtime::solverArguments(c, "id", "left", -1);
  const auto it = std::find(args.begin(), args.end(), "--partition");
  REQUIRE(it + 1 < args.end());
  runtime::RunConfig back;
  runtime::setPartition(back, *(it + 1));
  CHECK(back.partition_rule == "left_right");
  // An unknown rule is refused by loadRun with the argument named.
  runtime::RunConfig bad = test::runConfig("quadruped", "auto:diagonal", kNodes);
  CHECK_THROWS_WITH(runtime::loadRun(bad), Contains("--partition: auto:diagonal: 'diagonal' is not a partition rule"));
}

TEST_CASE("the centralized mode runs through the same path: one solver process owns the whole body", "[processes]") {
  compareWithInProcess("quadruped", "");
}

TEST_CASE("a solver started for another partition is refused with a clear error", "[processes]") {
  // The coordinator's segment is made for front/hind; the solver loads left/right and attaches.
  const runtime::Run run = runtime::loadRun(test::runConfig("quadruped", "quadruped_front_hind", kNodes));
  const std::vector<ocp::OcpProblem> problems = runtime::buildProblems(run);
  std::vector<const ocp::OcpProblem*> ptrs;
  for (const auto& p : problems) ptrs.push_back(&p);
  const std::string id = test::uniqueRunId("mismatch");
  ipc::CoordinatorLink link(id, runtime::layoutSpec(ptrs));
  runtime::SolverLaunch launch;
  launch.executable = runtime::defaultSolverExecutable();
  launch.config = test::runConfig("quadruped", "quadruped_left_right", kNodes);
  launch.run_id = id;
  launch.log_dir = test::outputDir() + "/mismatch";
  ::mkdir(launch.log_dir.c_str(), 0755);
  runtime::SolverProcesses procs(launch, {"left"});
  std::string what;
  try {
    procs.waitAttached(link, std::chrono::milliseconds(20000));
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  CHECK_THAT(what, Contains("the solver of left") && Contains("ended before attaching: exit code 1"));
  std::ifstream log(procs.logPath(0));
  std::stringstream text;
  text << log.rdbuf();
  INFO("solver log: " << text.str());
  // Segment::attach names the field and both values.
  CHECK_THAT(text.str(), Contains("partition") && Contains("front/hind") && Contains("left/right"));
}

TEST_CASE("solver processes end when their coordinator is killed", "[processes]") {
  // A coordinator child starts the solvers and reports their pids, then is SIGKILLed: no handler
  // runs, so only PR_SET_PDEATHSIG (and the liveness check) can end the solvers.
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  const std::string id = test::uniqueRunId("killed");
  const pid_t coordinator = ::fork();
  REQUIRE(coordinator >= 0);
  if (coordinator == 0) {
    int code = 1;
    try {
      const runtime::Run run = runtime::loadRun(test::runConfig("quadruped", "quadruped_front_hind", kNodes));
      runtime::RuntimeOptions opt;
      opt.run_id = id;
      runtime::ProcessRuntime rt(run, opt);
      admm::AdmmDriver d(run.robot, run.partition, run.ocp, run.admm, rt.transportFactory());
      pid_t pids[2] = {rt.processes().pids()[0], rt.processes().pids()[1]};
      if (::write(fds[1], pids, sizeof(pids)) == sizeof(pids)) code = 0;
      for (;;) ::pause();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "coordinator child: %s\n", e.what());
    }
    ::_exit(code);
  }
  pid_t pids[2] = {0, 0};
  const bool got = ::read(fds[0], pids, sizeof(pids)) == sizeof(pids);
  ::kill(coordinator, SIGKILL);
  int st = 0;
  ::waitpid(coordinator, &st, 0);
  REQUIRE(got);
  // Both solvers end within 5 s (they are not our children: poll their liveness).
  bool ended = false;
  for (int attempt = 0; attempt < 500 && !ended; ++attempt) {
    ended = !test::alive(pids[0]) && !test::alive(pids[1]);
    if (!ended) ::usleep(10000);
  }
  CHECK(ended);
  // The killed coordinator could not remove its segment: the next run replaces it (ipc tests);
  // here it is removed so that nothing is left behind.
  ::shm_unlink(("/" + ipc::segmentName(id)).c_str());
  ::close(fds[0]);
  ::close(fds[1]);
}

namespace {

/// Children of `parent` (from /proc/*/stat).
std::vector<pid_t> childrenOf(pid_t parent) {
  std::vector<pid_t> out;
  DIR* d = ::opendir("/proc");
  if (!d) return out;
  while (dirent* e = ::readdir(d)) {
    const pid_t pid = static_cast<pid_t>(std::atoi(e->d_name));
    if (pid <= 0) continue;
    std::ifstream f("/proc/" + std::string(e->d_name) + "/stat");
    std::string line;
    std::getline(f, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) out.push_back(pid);
  }
  ::closedir(d);
  return out;
}

/// Starts the coordinator executable (distributed, quadruped front/hind, N = 10, memq:// so that no
/// network is needed: no state arrives, it waits in its loop), waits for "ready", signals it and
/// checks that it exits 0, every solver process ended and the segment is gone.
void signalCoordinator(int sig) {
  const std::string id = test::uniqueRunId(sig == SIGINT ? "sigint" : "sigterm");
  const std::string out = test::outputDir() + "/coordinator_" + id + ".log";
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execl(SPLITMPC_COORDINATOR_EXE, SPLITMPC_COORDINATOR_EXE, "--mode", "distributed", "--partition",
            "quadruped_front_hind", "--nodes", "10", "--run-id", id.c_str(), "--lcm-url", "memq://", nullptr);
    ::_exit(127);
  }
  bool ready = false;
  std::string text;
  for (int attempt = 0; attempt < 3000 && !ready; ++attempt) {  // up to 60 s (start-up solves)
    std::ifstream f(out);
    std::stringstream ss;
    ss << f.rdbuf();
    text = ss.str();
    ready = text.find("splitmpc_coordinator: ready") != std::string::npos;
    if (!ready) ::usleep(20000);
  }
  INFO("coordinator output:\n" << text);
  const std::vector<pid_t> solvers = childrenOf(pid);
  const bool had_segment = test::segmentExists(id);
  ::kill(pid, sig);
  int st = 0;
  ::waitpid(pid, &st, 0);
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  INFO("coordinator output after the signal:\n" << ss.str());
  REQUIRE(ready);
  CHECK(solvers.size() == 2);
  CHECK(had_segment);
  CHECK(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 0);
  for (pid_t s : solvers) CHECK_FALSE(test::alive(s));  // reaped by the coordinator before it exits
  CHECK_FALSE(test::segmentExists(id));
  CHECK_THAT(ss.str(), Contains("solver processes ended, segment removed"));
}

}  // namespace

TEST_CASE("SIGTERM to the coordinator ends every solver process and removes the segment", "[processes][signals]") {
  signalCoordinator(SIGTERM);
}

TEST_CASE("SIGINT to the coordinator ends every solver process and removes the segment", "[processes][signals]") {
  signalCoordinator(SIGINT);
}

TEST_CASE("SIGTERM to a solver process ends it cleanly and the coordinator is told at its next job", "[processes][signals]") {
  const runtime::Run run = runtime::loadRun(test::runConfig("quadruped", "quadruped_front_hind", kNodes));
  runtime::RuntimeOptions opt;
  opt.run_id = test::uniqueRunId("solver_sigterm");
  runtime::ProcessRuntime rt(run, opt);
  admm::AdmmDriver d(run.robot, run.partition, run.ocp, run.admm, rt.transportFactory());
  const model::Model& md = d.problem(0).model;
  const Eigen::VectorXd q = run.robot.nominalConfiguration(), v = Eigen::VectorXd::Zero(md.nv);
  const ocp::Reference ref = ocp::standingReference(run.robot, md, kNodes);
  REQUIRE(d.initialize(q, v, ref));
  const pid_t hind = rt.processes().pids()[1];
  ::kill(hind, SIGTERM);
  // It leaves its wait within the poll period (100 ms) and detaches: slot released, exit code 0.
  for (int attempt = 0; attempt < 300 && rt.link().slot(1).solverPid() != 0; ++attempt) ::usleep(10000);
  CHECK(rt.link().slot(1).solverPid() == 0);
  std::string what;
  try {
    d.iterate(q, v, ref);
  } catch (const admm::TransportError& e) {
    what = e.what();
  }
  CHECK_THAT(what, Contains("subsystem hind: its solver detached during its warm job"));
  rt.link().requestExit();
  CHECK(rt.processes().stop(std::chrono::milliseconds(3000)) == 0);  // none had to be signalled again
  CHECK(rt.processes().exitText(1) == "exit code 0");  // the SIGTERMed one
  CHECK(rt.processes().exitText(0) == "exit code 0");  // the other, on the exit request
  rt.shutdown();
  CHECK_FALSE(test::segmentExists(opt.run_id));
}
