// The coordinator's side of the runtime allocates nothing per exchange after set-up: ShmTransport's
// setTick, start and finish (packing the tick's state, reference and every subsystem's
// parameters, posting, waiting for the real solver processes, taking their plans and status).
// The solver processes are other processes, so only this process's allocations are counted
// (test/common/alloc_counter.hpp).
#include <catch2/catch.hpp>

#include "common/alloc_counter.hpp"
#include "runtime/process_runtime.hpp"
#include "runtime_test_util.hpp"

using namespace splitmpc;

TEST_CASE("the shared-memory transport allocates nothing per job", "[processes][no_alloc]") {
#if !SPLITMPC_COUNT_ALLOCATIONS
  WARN("allocation counting is unavailable under AddressSanitizer; test skipped");
#else
  CHECK(splitmpc::test::counterSeesAllocations());
  const runtime::Run run = runtime::loadRun(test::runConfig("quadruped", "quadruped_front_hind", 5));
  runtime::RuntimeOptions opt;
  opt.run_id = test::uniqueRunId("noalloc");
  runtime::ProcessRuntime rt(run, opt);
  std::vector<ocp::OcpProblem> problems = runtime::buildProblems(run);
  std::vector<const ocp::OcpProblem*> ptrs;
  for (const auto& p : problems) ptrs.push_back(&p);
  std::unique_ptr<admm::SubsystemTransport> t = rt.transportFactory()(ptrs);
  const model::Model& md = problems[0].model;
  const Eigen::VectorXd q = run.robot.nominalConfiguration(), v = Eigen::VectorXd::Zero(md.nv);
  const ocp::Reference ref = ocp::standingReference(run.robot, md, 5);
  std::vector<ocp::OcpParameters> par;
  for (const auto& p : problems) par.push_back(ocp::makeParameters(p));
  // Warm-up (allowed to allocate): a cold solve each, so that the Warm jobs below are real solves.
  t->setTick(q, v, ref, 0);
  for (int i = 0; i < 2; ++i) t->start(i, admm::Job::Cold, par[static_cast<std::size_t>(i)], -1, 0);
  for (int i = 0; i < 2; ++i) REQUIRE(t->finish(i).accepted);
  int accepted = 0;
  const long n = splitmpc::test::allocationsDuring([&] {
    for (std::uint64_t k = 1; k <= 20; ++k) {
      t->setTick(q, v, ref, k);
      for (int i = 0; i < 2; ++i) t->start(i, admm::Job::Warm, par[static_cast<std::size_t>(i)], 3, k);
      for (int i = 0; i < 2; ++i) accepted += t->finish(i).accepted ? 1 : 0;
      for (int i = 0; i < 2; ++i) t->start(i, admm::Job::Shift, par[static_cast<std::size_t>(i)], -1, k);
      for (int i = 0; i < 2; ++i) t->finish(i);
    }
  });
  CHECK(n == 0);
  CHECK(accepted == 40);  // the jobs were real solves that succeeded
  t.reset();
  rt.shutdown();
#endif
}
