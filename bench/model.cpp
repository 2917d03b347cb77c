// Suite `model`: per-call cost of the dynamics core (model/) and, for scale, of MuJoCo's own
// inverse dynamics and mass matrix, on the same seeded random states, in the same run, pinned to
// one core. Figures per robot (quadruped, quadruped_arm), median over many batches:
//   <robot>.rnea_us               rnea(q, v, a) (includes forward kinematics)
//   <robot>.crba_us               crba(q) (includes forward kinematics)
//   <robot>.rnea_derivatives_us   computeRNEADerivatives(q, v, a): dtau/dq, dtau/dv, M, tau
//   <robot>.foot_kinematics_us    forwardKinematics(q, v) + per foot: LWA Jacobian and velocity
//   <robot>.mujoco_rne_us         mj_kinematics + mj_comPos + mj_comVel + mj_rne(flg_acc = 1)
//   <robot>.mujoco_fullm_us       mj_kinematics + mj_comPos + mj_crb + mj_fullM
// (the MuJoCo figures include the prerequisites mj_rne / mj_fullM need from q, v, so that both
// sides start from the same inputs).
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "bench/report.hpp"
#include "model/configuration.hpp"
#include "model/dynamics.hpp"
#include "model/kinematics.hpp"
#include "simulator/mjcf.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace splitmpc;
using namespace splitmpc::model;

constexpr int kStates = 64;    // distinct random states, cycled within a batch
constexpr int kBatches = 400;  // timed batches; the figure is the median per-call time
constexpr int kCallsPerBatch = kStates;

struct States {
  std::vector<Eigen::VectorXd> q, v, a;
};

States randomStates(const Model& model, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  States s;
  for (int i = 0; i < kStates; ++i) {
    s.q.push_back(randomConfiguration(model, rng));
    Eigen::VectorXd v(model.nv), a(model.nv);
    for (int k = 0; k < model.nv; ++k) v[k] = n(rng);
    for (int k = 0; k < model.nv; ++k) a[k] = n(rng);
    s.v.push_back(v);
    s.a.push_back(a);
  }
  return s;
}

volatile double g_sink = 0.0;  // keeps results observable

/// Median per-call time (us) of call(i) over kBatches batches of kCallsPerBatch calls.
template <typename F>
double medianMicroseconds(F&& call) {
  for (int i = 0; i < kCallsPerBatch; ++i) call(i);  // warm-up: caches, branch predictors
  std::vector<double> per_call;
  per_call.reserve(kBatches);
  for (int b = 0; b < kBatches; ++b) {
    const auto t0 = Clock::now();
    for (int i = 0; i < kCallsPerBatch; ++i) call(i);
    const auto t1 = Clock::now();
    per_call.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / kCallsPerBatch);
  }
  return bench::summarize(per_call).p50;
}

void benchRobot(const std::string& name, bench::Report& report) {
  const RobotDescription robot = loadRobotDescription(robotYamlPath(name));
  const Model model = buildModel(robot);
  Data data(model);
  const States s = randomStates(model, 2024);
  Eigen::MatrixXd J(6, model.nv);

  const double rnea_us = medianMicroseconds([&](int i) { g_sink = rnea(model, data, s.q[i], s.v[i], s.a[i])[0]; });
  const double crba_us = medianMicroseconds([&](int i) { g_sink = crba(model, data, s.q[i])(0, 0); });
  const double drnea_us = medianMicroseconds([&](int i) {
    computeRNEADerivatives(model, data, s.q[i], s.v[i], s.a[i]);
    g_sink = data.dtau_dq(6, 0);
  });
  const double feet_us = medianMicroseconds([&](int i) {
    forwardKinematics(model, data, s.q[i], s.v[i]);
    double acc = 0.0;
    for (int f : model.contact_frames) {
      frameJacobian(model, data, f, ReferenceFrame::LOCAL_WORLD_ALIGNED, J);
      acc += frameVelocity(model, data, f, ReferenceFrame::LOCAL_WORLD_ALIGNED)[2] + J(2, 0) +
             data.oMf[static_cast<std::size_t>(f)].p[2];
    }
    g_sink = acc;
  });

  // MuJoCo on the same states (converted once, outside the timing).
  simulator::MjModelPtr m = simulator::loadMujocoModel(robot);
  simulator::MjDataPtr d(mj_makeData(m.get()));
  const simulator::MujocoMap map = simulator::mapMujocoModel(*m, robot);
  std::vector<std::vector<mjtNum>> qpos(kStates, std::vector<mjtNum>(static_cast<std::size_t>(m->nq)));
  std::vector<std::vector<mjtNum>> qvel(kStates, std::vector<mjtNum>(static_cast<std::size_t>(m->nv)));
  std::vector<std::vector<mjtNum>> qacc(kStates, std::vector<mjtNum>(static_cast<std::size_t>(m->nv)));
  for (int i = 0; i < kStates; ++i) {
    map.toMujoco(s.q[i], s.v[i], qpos[i].data(), qvel[i].data());
    std::vector<mjtNum> dummy(static_cast<std::size_t>(m->nq));
    map.toMujoco(s.q[i], s.a[i], dummy.data(), qacc[i].data());  // same index map for accelerations
  }
  std::vector<mjtNum> result(static_cast<std::size_t>(m->nv)), full(static_cast<std::size_t>(m->nv * m->nv));
  const std::size_t nq_bytes = sizeof(mjtNum) * static_cast<std::size_t>(m->nq);
  const std::size_t nv_bytes = sizeof(mjtNum) * static_cast<std::size_t>(m->nv);
  const double mj_rne_us = medianMicroseconds([&](int i) {
    std::memcpy(d->qpos, qpos[i].data(), nq_bytes);
    std::memcpy(d->qvel, qvel[i].data(), nv_bytes);
    std::memcpy(d->qacc, qacc[i].data(), nv_bytes);
    mj_kinematics(m.get(), d.get());
    mj_comPos(m.get(), d.get());
    mj_comVel(m.get(), d.get());
    mj_rne(m.get(), d.get(), 1, result.data());
    g_sink = result[0];
  });
  const double mj_fullm_us = medianMicroseconds([&](int i) {
    std::memcpy(d->qpos, qpos[i].data(), nq_bytes);
    mj_kinematics(m.get(), d.get());
    mj_comPos(m.get(), d.get());
    mj_crb(m.get(), d.get());
    mj_fullM(m.get(), full.data(), d->qM);
    g_sink = full[0];
  });

  const std::string dof = std::to_string(model.nv) + " DoF";
  report.add(name + ".rnea_us", rnea_us, "us", dof + "; includes forward kinematics");
  report.add(name + ".crba_us", crba_us, "us", dof + "; includes forward kinematics");
  report.add(name + ".rnea_derivatives_us", drnea_us, "us",
             dof + "; dtau/dq, dtau/dv, M, tau; goal <= 10 us: " + (drnea_us <= 10.0 ? "met" : "not met"));
  report.add(name + ".foot_kinematics_us", feet_us, "us",
             std::to_string(model.contact_frames.size()) + " feet: FK(q, v) + LWA Jacobian + velocity + position");
  report.add(name + ".mujoco_rne_us", mj_rne_us, "us", "mj_kinematics + mj_comPos + mj_comVel + mj_rne(flg_acc=1)");
  report.add(name + ".mujoco_fullm_us", mj_fullm_us, "us", "mj_kinematics + mj_comPos + mj_crb + mj_fullM");
}

}  // namespace

int main(int argc, char** argv) {
  if (const int rc = splitmpc::bench::checkArguments(argc, argv, "model", "Per-call cost of the dynamics core (RNEA, CRBA, RNEA derivatives) and of MuJoCo for scale, both robots.", {}); rc >= 0) return rc;
  const bool pinned = bench::pinToCore(1) || bench::pinToCore(0);
  if (!pinned) std::cerr << "warning: could not pin to a core\n";
  bench::Report report("model", 1);
  for (const std::string name : {"quadruped", "quadruped_arm"}) benchRobot(name, report);
  std::cout << "machine: " << bench::machineDescription() << "\n";
  report.write(bench::outputDir(argc, argv));
  return 0;
}
