// The per-iteration calls of the links allocate nothing after set-up. Every heap allocation of the
// process goes through malloc & co. (libstdc++'s operator new calls malloc), which this test
// executable replaces by counting wrappers around glibc's allocator, counting only while a flag is
// set around the calls under test (test/common/alloc_counter.hpp).
#include <catch2/catch.hpp>

#include <chrono>
#include <cstddef>
#include <vector>

#include "ipc/link.hpp"
#include "ipc_test_util.hpp"

#include "common/alloc_counter.hpp"

using splitmpc::test::allocationsDuring;

using namespace splitmpc;
using std::chrono::microseconds;

TEST_CASE("the per-iteration calls allocate nothing", "[link][no_alloc]") {
#if !SPLITMPC_COUNT_ALLOCATIONS
  WARN("allocation counting is unavailable under AddressSanitizer; test skipped");
#else
  // Positive control: the counter sees an allocation (so a zero below means something).
  CHECK(splitmpc::test::counterSeesAllocations());

  // Set-up (allowed to allocate): both ends in this process, one thread, so that every call below
  // is counted; a wait finds its post already made and does not block.
  const std::string id = test::uniqueRunId("noalloc");
  test::SegmentGuard guard(id);
  const ipc::LayoutSpec spec = test::specFor("quadruped", test::frontHind(), 50);
  ipc::CoordinatorLink coordinator(id, spec);
  ipc::SolverLink solver(id, spec, "hind");
  ipc::CoordinatorSlot& slot = coordinator.slot(1);
  auto& consensus = coordinator.consensus();
  Eigen::VectorXd parameters = Eigen::VectorXd::LinSpaced(slot.parameters.size(), -1.0, 1.0);
  Eigen::VectorXd primal_out(solver.primal.size());
  double sink = 0.0;
  int failures = 0;

  const long n = allocationsDuring([&] {
    for (std::uint64_t k = 0; k < 100; ++k) {
      // Coordinator: consensus and parameters in, request out.
      consensus.twist.setConstant(static_cast<double>(k));
      consensus.initial_state.setConstant(1.0);
      consensus.contact_schedule.setConstant(1);
      *consensus.iteration = k;
      slot.parameters = parameters;
      slot.postRequest(ipc::Command::Solve, k, 0);
      // Solver: request in, arrays read and written, response out.
      failures += solver.waitRequest(microseconds(100000)) == ipc::WaitStatus::Ok ? 0 : 1;
      sink += solver.parameters.sum() + solver.consensus().twist(0, 0) + solver.consensus().contact_schedule(0, 0);
      solver.primal = primal_out.setConstant(static_cast<double>(k));
      solver.dual.setZero();
      solver.twist = solver.consensus().twist;
      solver.status().iterations = 1;
      ipc::setErrorText(solver.status().error, "");
      solver.postResponse();
      // Coordinator: response in.
      failures += slot.waitResponse(microseconds(100000)) == ipc::WaitStatus::Ok ? 0 : 1;
      sink += slot.primal[0] + slot.twist(5, 50) + slot.status().iterations;
      sink += static_cast<double>(slot.heartbeat() + slot.requestSeq() + slot.responseSeq());
    }
    // Timed-out waits and liveness checks (what a solver does while idle).
    failures += solver.waitRequest(microseconds(1000)) == ipc::WaitStatus::Timeout ? 0 : 1;
    failures += slot.waitResponse(microseconds(1000)) == ipc::WaitStatus::Timeout ? 0 : 1;
    failures += solver.coordinatorAlive() ? 0 : 1;
    failures += solver.mode() == ipc::Mode::Run ? 0 : 1;
  });
  CHECK(n == 0);
  CHECK(failures == 0);
  CHECK(sink != 0.0);
#endif
}
