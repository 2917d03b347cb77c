// The hot functions of model/ allocate nothing after set-up (Model and Data built): every heap
// allocation of the process goes through malloc & co. (operator new included, as libstdc++'s
// operator new calls malloc), which this test executable replaces by counting wrappers around
// glibc's allocator, counting only while a flag is set around the calls under test.

#include <catch2/catch.hpp>

#include <cstddef>
#include <random>
#include <vector>

#include "model/configuration.hpp"
#include "model/dynamics.hpp"
#include "model/kinematics.hpp"
#include "test_util.hpp"

#include "common/alloc_counter.hpp"

using splitmpc::test::allocationsDuring;

using namespace splitmpc;
using namespace splitmpc::model;

TEST_CASE("hot functions do not allocate after set-up", "[no_alloc]") {
#if !SPLITMPC_COUNT_ALLOCATIONS
  WARN("allocation counting is unavailable under AddressSanitizer; test skipped");
#else
  // Positive control: the counter sees an allocation (so a zero below means something).
  CHECK(splitmpc::test::counterSeesAllocations());
  CHECK(allocationsDuring([] {
          Eigen::VectorXd x(50);
          x.setOnes();
          asm volatile("" : : "g"(x.data()) : "memory");
        }) > 0);

  for (const std::string& yaml : test::allRobotYamls()) {
    // Set-up (allowed to allocate).
    const Model model = buildModel(loadRobotDescription(yaml));
    Data data = model.createData();
    std::mt19937 rng(31);
    const test::State s = test::randomState(model, rng);
    const test::State s2 = test::randomState(model, rng);
    const int nv = model.nv;
    Eigen::MatrixXd J(6, nv), dq(6, nv), dv(6, nv), DJ = Eigen::MatrixXd::Zero(nv, nv);
    Eigen::MatrixXd Jq(nv, nv), Jd(nv, nv), J0(nv, nv), J1(nv, nv);
    Eigen::VectorXd q1(model.nq), d(nv);
    const Eigen::Vector3d lambda(10.0, -5.0, 80.0);
    double sink = 0.0;

    const long n = allocationsDuring([&] {
      forwardKinematics(model, data, s.q);
      forwardKinematics(model, data, s.q, s.v);
      updateFramePlacements(model, data);
      for (int f : model.contact_frames) {
        for (ReferenceFrame rf : {ReferenceFrame::WORLD, ReferenceFrame::LOCAL, ReferenceFrame::LOCAL_WORLD_ALIGNED}) {
          frameJacobian(model, data, f, rf, J);
          sink += frameVelocity(model, data, f, rf)[0];
        }
        frameVelocityDerivatives(model, data, f, dq, dv);
        addJacobianTransposeForceDerivative(model, data, f, lambda, DJ);
      }
      sink += rnea(model, data, s.q, s.v, s.a)[0];
      sink += crba(model, data, s.q)(0, 0);
      sink += nonLinearEffects(model, data, s.q, s.v)[0];
      sink += computeGravity(model, data, s.q)[0];
      computeRNEADerivatives(model, data, s.q, s.v, s.a);
      sink += centerOfMass(model, data, s.q)[2];
      integrate(model, s.q, s.v, q1);
      difference(model, s.q, s2.q, d);
      integrateJacobians(model, s.q, s.v, Jq, Jd);
      differenceJacobians(model, s.q, s2.q, J0, J1);
    });
    INFO(yaml);
    CHECK(n == 0);
    CHECK(std::isfinite(sink + data.dtau_dq.sum() + DJ.sum() + q1.sum() + d.sum() + J0.sum()));
  }
#endif
}
