// CoordinatorLink / SolverLink: a two-process exchange over fork(), timeouts, sequence numbers,
// exit requests, slot claims and the signal-handler removal.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <memory>

#include "ipc/link.hpp"
#include "ipc_test_util.hpp"

using namespace splitmpc;
using Catch::Matchers::Contains;
using std::chrono::microseconds;
using std::chrono::milliseconds;

namespace {

ipc::LayoutSpec quadrupedSpec() { return test::specFor("quadruped", test::frontHind(), 50); }

// Streams of fillSeeded, one per array, so that a swapped array fails the content check.
enum Stream : std::uint32_t { kParameters = 1, kPrimal, kDual, kTwist, kConsensus, kDuals, kState, kReferences };

// Generous: the only purpose is not to hang a broken test; a healthy exchange takes microseconds.
constexpr auto kTimeout = std::chrono::seconds(5);

/// The solver side of the exchange test, run in the forked child. Returns the exit code:
/// 0 all content checks passed, 10 + n: first failing check n.
int solverChild(const std::string& run_id, const ipc::LayoutSpec& spec, const std::string& subsystem) {
  ipc::SolverLink link(run_id, spec, subsystem);
  const int me = link.index();
  std::uint64_t served = 0;
  for (;;) {
    const ipc::WaitStatus w = link.waitRequest(kTimeout);
    if (w == ipc::WaitStatus::Exit) break;
    if (w != ipc::WaitStatus::Ok) return 10;
    const ipc::Request& r = link.request();
    const std::uint64_t k = r.iteration;
    if (r.command != ipc::Command::Solve || r.tick != k / 10 || k != served) return 11;
    // What the coordinator wrote for this iteration: parameters and the whole consensus slot.
    const auto& c = link.consensus();
    if (!test::matchesSeeded(link.parameters, k, kParameters)) return 12;
    if (!test::matchesSeeded(c.twist, k, kConsensus)) return 13;
    for (std::size_t i = 0; i < c.scaled_duals.size(); ++i)
      if (!test::matchesSeeded(c.scaled_duals[i], k, kDuals + 100 * static_cast<std::uint32_t>(i))) return 14;
    if (!test::matchesSeeded(c.initial_state, k, kState)) return 15;
    if (!test::matchesSeeded(c.references, k, kReferences)) return 16;
    for (int n = 0; n < spec.horizon; ++n)
      for (int j = 0; j < spec.contacts; ++j)
        if (c.contact_schedule(n, j) != static_cast<std::uint8_t>((n + j + k) % 2)) return 17;
    if (*c.tick != k / 10 || *c.iteration != k) return 18;
    // The answer: seeded by iteration and subsystem.
    const std::uint32_t mine = 1000 * static_cast<std::uint32_t>(me + 1);
    test::fillSeeded(link.primal, k, mine + kPrimal);
    test::fillSeeded(link.dual, k, mine + kDual);
    test::fillSeeded(link.twist, k, mine + kTwist);
    link.status().ipopt_status = 0;
    link.status().iterations = static_cast<std::int32_t>(k % 7);
    link.status().primal_infeasibility = 1e-9 * static_cast<double>(k);
    ipc::setErrorText(link.status().error, k % 2 ? "odd" : "");
    link.postResponse();
    ++served;
  }
  return 0;
}

/// Runs `body` in a forked child and returns its pid; the child exits with body's return value
/// (3 if it throws) without running this process's destructors or Catch's handlers.
template <typename F>
pid_t forkChild(F body) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  int code = 3;
  try {
    code = body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "child: %s\n", e.what());
  }
  ::_exit(code);
}

}  // namespace

TEST_CASE("two processes exchange requests and responses through the segment", "[link][fork]") {
  const std::string id = test::uniqueRunId("pingpong");
  test::SegmentGuard guard(id);
  const ipc::LayoutSpec spec = quadrupedSpec();
  {
    ipc::CoordinatorLink coordinator(id, spec);
    std::vector<std::unique_ptr<test::ChildGuard>> children;
    for (const auto& sub : spec.subsystems)
      children.push_back(std::make_unique<test::ChildGuard>(forkChild([&] { return solverChild(id, spec, sub.name); })));
    for (auto& c : children) REQUIRE(c->pid > 0);

    // Wait (bounded) until both solvers have attached and claimed their slots.
    for (int attempt = 0; attempt < 5000; ++attempt) {
      bool all = true;
      for (int i = 0; i < coordinator.numSubsystems(); ++i) all = all && coordinator.slot(i).solverPid() != 0;
      if (all) break;
      ::usleep(1000);
    }
    for (int i = 0; i < coordinator.numSubsystems(); ++i)
      CHECK(coordinator.slot(i).solverPid() == children[static_cast<std::size_t>(i)]->pid);

    constexpr std::uint64_t kIterations = 2000;
    std::uint64_t content_failures = 0, wait_failures = 0;
    auto& c = coordinator.consensus();
    for (std::uint64_t k = 0; k < kIterations; ++k) {
      test::fillSeeded(c.twist, k, kConsensus);
      for (std::size_t i = 0; i < c.scaled_duals.size(); ++i)
        test::fillSeeded(c.scaled_duals[i], k, kDuals + 100 * static_cast<std::uint32_t>(i));
      test::fillSeeded(c.initial_state, k, kState);
      test::fillSeeded(c.references, k, kReferences);
      for (int n = 0; n < spec.horizon; ++n)
        for (int j = 0; j < spec.contacts; ++j) c.contact_schedule(n, j) = static_cast<std::uint8_t>((n + j + k) % 2);
      *c.tick = k / 10;
      *c.iteration = k;
      for (int i = 0; i < coordinator.numSubsystems(); ++i) {
        test::fillSeeded(coordinator.slot(i).parameters, k, kParameters);
        coordinator.slot(i).postRequest(ipc::Command::Solve, k, k / 10);
      }
      for (int i = 0; i < coordinator.numSubsystems(); ++i) {
        ipc::CoordinatorSlot& s = coordinator.slot(i);
        if (s.waitResponse(kTimeout) != ipc::WaitStatus::Ok) {
          ++wait_failures;
          continue;
        }
        const std::uint32_t theirs = 1000 * static_cast<std::uint32_t>(i + 1);
        const bool ok = test::matchesSeeded(s.primal, k, theirs + kPrimal) &&
                        test::matchesSeeded(s.dual, k, theirs + kDual) &&
                        test::matchesSeeded(s.twist, k, theirs + kTwist) && s.status().iteration == k &&
                        s.status().tick == k / 10 && s.status().iterations == static_cast<std::int32_t>(k % 7) &&
                        s.status().primal_infeasibility == 1e-9 * static_cast<double>(k) &&
                        std::string(s.status().error) == (k % 2 ? "odd" : "") && s.responseSeq() == k + 1;
        content_failures += ok ? 0 : 1;
      }
      if (wait_failures > 0) break;
    }
    CHECK(wait_failures == 0);
    CHECK(content_failures == 0);
    for (int i = 0; i < coordinator.numSubsystems(); ++i) {
      CHECK(coordinator.slot(i).requestSeq() == kIterations);
      CHECK(coordinator.slot(i).heartbeat() >= kIterations);  // one beat per wait
    }
    coordinator.requestExit();
    for (auto& child : children) CHECK(child->wait() == 0);
  }
  CHECK_FALSE(test::segmentExists(id));  // the owner removed it; no solver left anything behind
}

TEST_CASE("a wait with no post returns with the timeout status", "[link]") {
  const std::string id = test::uniqueRunId("timeout");
  test::SegmentGuard guard(id);
  const ipc::LayoutSpec spec = quadrupedSpec();
  ipc::CoordinatorLink coordinator(id, spec);
  ipc::SolverLink solver(id, spec, "hind");
  CHECK(solver.index() == 1);
  // 20 ms: long enough to be a real blocking wait, short enough to keep the test quick.
  CHECK(solver.waitRequest(milliseconds(20)) == ipc::WaitStatus::Timeout);
  CHECK(coordinator.slot(1).waitResponse(milliseconds(20)) == ipc::WaitStatus::Timeout);
  CHECK(coordinator.slot(0).waitResponse(microseconds(0)) == ipc::WaitStatus::Timeout);
  CHECK(solver.waitRequest(microseconds(-5)) == ipc::WaitStatus::Timeout);  // negative: as zero
  // A request for the other slot does not wake this solver.
  coordinator.slot(0).postRequest(ipc::Command::Solve, 1, 0);
  CHECK(solver.waitRequest(milliseconds(5)) == ipc::WaitStatus::Timeout);
  coordinator.slot(1).postRequest(ipc::Command::Shift, 4, 9);
  REQUIRE(solver.waitRequest(milliseconds(20)) == ipc::WaitStatus::Ok);
  CHECK(solver.request().command == ipc::Command::Shift);
  CHECK(solver.request().iteration == 4);
  CHECK(solver.request().tick == 9);
  CHECK(ipc::toString(ipc::WaitStatus::Timeout) == std::string("timeout"));
}

TEST_CASE("a late response to a timed-out request is not taken for the next one", "[link]") {
  const std::string id = test::uniqueRunId("seq");
  test::SegmentGuard guard(id);
  const ipc::LayoutSpec spec = quadrupedSpec();
  ipc::CoordinatorLink coordinator(id, spec);
  ipc::SolverLink solver(id, spec, "front");
  ipc::CoordinatorSlot& slot = coordinator.slot(0);

  slot.postRequest(ipc::Command::Solve, 1, 0);
  REQUIRE(solver.waitRequest(milliseconds(20)) == ipc::WaitStatus::Ok);
  CHECK(slot.waitResponse(milliseconds(1)) == ipc::WaitStatus::Timeout);  // the solver is "slow"
  slot.postRequest(ipc::Command::Solve, 2, 0);                             // the coordinator moves on
  solver.postResponse();                                                   // late answer to iteration 1
  CHECK(slot.waitResponse(milliseconds(5)) == ipc::WaitStatus::Timeout);   // dropped, not taken for 2
  CHECK(slot.responseSeq() == 1);
  REQUIRE(solver.waitRequest(milliseconds(20)) == ipc::WaitStatus::Ok);
  CHECK(solver.request().iteration == 2);
  solver.postResponse();
  REQUIRE(slot.waitResponse(milliseconds(20)) == ipc::WaitStatus::Ok);
  CHECK(slot.status().iteration == 2);
  CHECK(slot.responseSeq() == 2);
}

TEST_CASE("an exit request ends the solver's wait", "[link]") {
  const std::string id = test::uniqueRunId("exit");
  test::SegmentGuard guard(id);
  const ipc::LayoutSpec spec = quadrupedSpec();
  ipc::CoordinatorLink coordinator(id, spec);
  ipc::SolverLink front(id, spec, "front");
  ipc::SolverLink hind(id, spec, "hind");
  CHECK(front.mode() == ipc::Mode::Run);
  CHECK(front.coordinatorAlive());
  coordinator.setError("coordinator: stopping on request");
  coordinator.requestExit();
  CHECK(coordinator.mode() == ipc::Mode::Exit);
  CHECK(front.waitRequest(milliseconds(20)) == ipc::WaitStatus::Exit);
  CHECK(hind.waitRequest(milliseconds(20)) == ipc::WaitStatus::Exit);
  CHECK(std::string(hind.coordinatorError()) == "coordinator: stopping on request");
}

TEST_CASE("the signal-handler removal sets EXIT, wakes solvers and unlinks the segment", "[link]") {
  const std::string id = test::uniqueRunId("signal");
  test::SegmentGuard guard(id);
  const ipc::LayoutSpec spec = quadrupedSpec();
  ipc::CoordinatorLink coordinator(id, spec);
  // The solver waits in another process, as in a run; it reports how its wait ended.
  const pid_t pid = forkChild([&] {
    ipc::SolverLink solver(id, spec, "front");
    return solver.waitRequest(kTimeout) == ipc::WaitStatus::Exit ? 0 : 1;
  });
  test::ChildGuard child(pid);
  for (int attempt = 0; attempt < 5000 && coordinator.slot(0).solverPid() == 0; ++attempt) ::usleep(1000);
  REQUIRE(coordinator.slot(0).solverPid() == pid);
  REQUIRE(test::segmentExists(id));
  ipc::removeOwnedSegmentsFromSignal();
  CHECK_FALSE(test::segmentExists(id));
  CHECK(coordinator.mode() == ipc::Mode::Exit);
  CHECK(child.wait() == 0);
}

TEST_CASE("a slot serves one solver and unknown subsystems are refused", "[link]") {
  const std::string id = test::uniqueRunId("claim");
  test::SegmentGuard guard(id);
  const ipc::LayoutSpec spec = quadrupedSpec();
  ipc::CoordinatorLink coordinator(id, spec);
  CHECK(coordinator.indexOf("hind") == 1);
  CHECK(coordinator.indexOf("arm") == -1);
  CHECK_THROWS_WITH(ipc::SolverLink(id, spec, "arm"),
                    "segment splitmpc_" + id +
                        ": subsystem 'arm' is not in partition front/hind (expected one of its names)");
  {
    ipc::SolverLink first(id, spec, "front");
    CHECK(coordinator.slot(0).solverPid() == ::getpid());
    CHECK_THROWS_WITH(ipc::SolverLink(id, spec, "front"),
                      Contains("slot 'front' is claimed by solver pid " + std::to_string(::getpid()) +
                               ", which is running (expected one solver per subsystem)"));
  }
  CHECK(coordinator.slot(0).solverPid() == 0);  // released by the destructor
  // A slot left claimed by a dead solver is taken over.
  const pid_t pid = forkChild([&] {
    ipc::SolverLink solver(id, spec, "hind");
    ::raise(SIGKILL);
    return 0;
  });
  test::ChildGuard child(pid);
  CHECK(child.wait() == -SIGKILL);
  CHECK(coordinator.slot(1).solverPid() == pid);
  ipc::SolverLink successor(id, spec, "hind");
  CHECK(coordinator.slot(1).solverPid() == ::getpid());
}

namespace {
void onTerm(int) {
  ipc::removeOwnedSegmentsFromSignal();
  ::_exit(0);
}
}  // namespace

TEST_CASE("a SIGTERM handler of the coordinator ends the solver's wait and leaves no segment", "[link][fork]") {
  const std::string id = test::uniqueRunId("sigterm");
  test::SegmentGuard guard(id);
  const ipc::LayoutSpec spec = quadrupedSpec();
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  // The coordinator: creates the segment, installs the handler, reports, sleeps until signalled.
  const pid_t coordinator_pid = forkChild([&] {
    ipc::CoordinatorLink coordinator(id, spec);
    struct sigaction sa {};
    sa.sa_handler = onTerm;
    sigemptyset(&sa.sa_mask);
    if (::sigaction(SIGTERM, &sa, nullptr) != 0) return 4;
    const char ok = 'k';
    if (::write(ready[1], &ok, 1) != 1) return 5;
    for (;;) ::pause();
  });
  test::ChildGuard coordinator(coordinator_pid);
  char c = 0;
  REQUIRE(::read(ready[0], &c, 1) == 1);
  const pid_t solver_pid = forkChild([&] {
    ipc::SolverLink solver(id, spec, "hind");
    return solver.waitRequest(kTimeout) == ipc::WaitStatus::Exit ? 0 : 1;
  });
  test::ChildGuard solver(solver_pid);
  {
    const ipc::Segment view = ipc::Segment::attach(id, spec);
    for (int attempt = 0; attempt < 5000 && view.slotHeader(1).solver_pid.load() == 0; ++attempt) ::usleep(1000);
    REQUIRE(view.slotHeader(1).solver_pid.load() == solver_pid);
  }
  ::kill(coordinator_pid, SIGTERM);
  CHECK(coordinator.wait() == 0);
  CHECK(solver.wait() == 0);  // its wait returned Exit: the handler set mode EXIT and posted the slot
  CHECK_FALSE(test::segmentExists(id));
  ::close(ready[0]);
  ::close(ready[1]);
}
