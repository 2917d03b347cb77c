// The TNLP callbacks allocate nothing after set-up: this executable replaces malloc & co. by
// counting wrappers around glibc's allocator (operator new goes through malloc), counting only
// while a flag is set around the calls under test.
#include <catch2/catch.hpp>

#include <cstddef>
#include <random>
#include <vector>

#include "ocp_test_util.hpp"
#include "ocp/ocp_nlp.hpp"

#include "common/alloc_counter.hpp"
#include "common/gait_reference.hpp"

using splitmpc::test::allocationsDuring;

using namespace splitmpc;

TEST_CASE("the TNLP callbacks allocate nothing after set-up", "[no_alloc]") {
#if !SPLITMPC_COUNT_ALLOCATIONS
  WARN("allocation counting is unavailable under AddressSanitizer; test skipped");
#else
  // Positive control: the counter sees an allocation.
  CHECK(allocationsDuring([] {
          Eigen::VectorXd x(50);
          x.setOnes();
          asm volatile("" : : "g"(x.data()) : "memory");
        }) > 0);
  for (const std::string name : {"quadruped", "quadruped_arm"}) {
    const model::RobotDescription robot = model::loadRobotDescription(test::robotYaml(name));
    const model::Model model = model::buildModel(robot);
    const ocp::OcpProblem problem(robot, ocp::centralized(model), test::settingsWithNodes(10));
    ocp::OcpNlp nlp(problem);
    ocp::Reference ref = test::ShippedGait(robot, problem.model, 10, 0.01).at(0.98 / 1.35);  // swing + touch-down
    for (std::size_t e = 0; e < ref.end_effector_active.size(); ++e) ref.end_effector_active[e] = true;
    nlp.setReference(ref);
    std::mt19937 rng(5);
    const Eigen::VectorXd x = test::randomPoint(problem, robot.nominalConfiguration(), rng);
    nlp.setInitialState(x.head(problem.layout.nx()));
    const int n = problem.layout.numVariables(), m = problem.layout.numConstraints();
    Eigen::VectorXd grad(n), g(m), jac(nlp.jacobianNonZeros()), hess(nlp.hessianNonZeros()), lambda = Eigen::VectorXd::Zero(m);
    double f = 0.0;
    const long count = allocationsDuring([&] {
      nlp.eval_f(n, x.data(), true, f);
      nlp.eval_grad_f(n, x.data(), false, grad.data());
      nlp.eval_g(n, x.data(), false, m, g.data());
      nlp.eval_jac_g(n, x.data(), false, m, nlp.jacobianNonZeros(), nullptr, nullptr, jac.data());
      nlp.eval_h(n, x.data(), false, 1.0, m, lambda.data(), true, nlp.hessianNonZeros(), nullptr, nullptr, hess.data());
      nlp.eval_h(n, x.data(), true, 1.0, m, lambda.data(), true, nlp.hessianNonZeros(), nullptr, nullptr, hess.data());
    });
    INFO(name);
    CHECK(count == 0);
    CHECK(std::isfinite(f + grad.sum() + g.sum() + jac.sum() + hess.sum()));
  }
#endif
}
