// Tests of simulator/simulator: closed loop over LCM memq:// inside the test process. LCM's memq
// provider delivers only within one lcm::LCM instance, so the "controller" is a subscriber on the
// simulator's own instance: it is called from the simulator's wait loop with each state and
// publishes its answer, which the simulator then receives (the same messages as across processes).
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <new>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include "simulator/simulator.hpp"

using splitmpc::lcmt_joint_command;
using splitmpc::lcmt_robot_state;
using splitmpc::model::RobotDescription;
using splitmpc::simulator::ClockMode;
using splitmpc::simulator::Simulator;
using splitmpc::simulator::SimulatorConfig;

// Counts operator new calls while g_count_allocations is set (the no-allocation test below).
namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// AddressSanitizer owns operator new/delete (and reports a malloc'd block freed by its delete as a
// mismatch): no counting under ASan; the no-allocation test is skipped there.
#define SPLITMPC_COUNT_ALLOCATIONS 0
#else
#define SPLITMPC_COUNT_ALLOCATIONS 1
void* operator new(std::size_t size) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace {

std::string robotYaml(const std::string& name) {
  return std::string(SPLITMPC_CONFIG_DIR) + "/robots/" + name + ".yaml";
}

SimulatorConfig testConfig() {
  SimulatorConfig c;
  c.lcm_url = "memq://";
  c.clock = ClockMode::Lockstep;
  c.lockstep_timeout = 2.0;
  c.push.enabled = false;
  return c;
}

// Plays the controller: answers every state with the command `make` builds (sizes from the robot).
class TestController {
 public:
  TestController(lcm::LCM& lcm, const RobotDescription& robot) : lcm_(lcm), robot_(robot) {
    cmd.num_joints = robot.nj();
    for (auto* v : {&cmd.tau_ff, &cmd.q_des, &cmd.v_des, &cmd.kp, &cmd.kd})
      v->assign(static_cast<std::size_t>(robot.nj()), 0.0);
    buffer_.resize(4096);
    sub_ = lcm_.subscribe("ROBOT_STATE", &TestController::onState, this);
  }
  ~TestController() { lcm_.unsubscribe(sub_); }

  void send(const lcmt_joint_command& c) {
    const int n = c.getEncodedSize();
    if (static_cast<std::size_t>(n) > buffer_.size()) buffer_.resize(static_cast<std::size_t>(n));
    c.encode(buffer_.data(), 0, n);
    lcm_.publish("JOINT_COMMAND", buffer_.data(), static_cast<unsigned int>(n));
  }

  std::function<void(const lcmt_robot_state&)> on_state;  // inspect / modify `cmd` before it is sent
  bool answer = true;
  lcmt_joint_command cmd;
  int states = 0;

 private:
  void onState(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    state_.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size));
    ++states;
    cmd.state_seq = state_.seq;
    if (on_state) on_state(state_);
    if (answer) send(cmd);
  }
  lcm::LCM& lcm_;
  const RobotDescription& robot_;
  lcm::Subscription* sub_ = nullptr;
  lcmt_robot_state state_;
  std::vector<std::uint8_t> buffer_;
};

void standingPd(TestController& ctl, const RobotDescription& robot, double kp, double kd) {
  for (int i = 0; i < robot.nj(); ++i) {
    const auto u = static_cast<std::size_t>(i);
    ctl.cmd.q_des[u] = robot.nominal_posture[i];
    ctl.cmd.kp[u] = kp;
    ctl.cmd.kd[u] = kd;
  }
}

}  // namespace

TEST_CASE("lockstep: a standing PD controller keeps each robot up for 2 s", "[simulator]") {
  for (const std::string name : {"quadruped", "quadruped_arm"}) {
    SECTION(name) {
      const RobotDescription robot = splitmpc::model::loadRobotDescription(robotYaml(name));
      lcm::LCM lcm("memq://");
      REQUIRE(lcm.good());
      Simulator sim(robot, testConfig(), lcm);
      TestController ctl(lcm, robot);
      standingPd(ctl, robot, 80.0, 2.0);
      double min_h = 1e9, max_h = -1e9, max_tilt = 0.0;
      ctl.on_state = [&](const lcmt_robot_state& s) {
        if (s.sim_time < 0.5) return;  // settling onto the PD equilibrium
        min_h = std::min(min_h, s.base_position[2]);
        max_h = std::max(max_h, s.base_position[2]);
        max_tilt = std::max({max_tilt, std::abs(s.base_rpy[0]), std::abs(s.base_rpy[1])});
      };
      const auto result = sim.run(2.0);
      INFO(result.message << "\n" << sim.summary());
      REQUIRE(result.reason == splitmpc::simulator::StopReason::Completed);
      CHECK(sim.simTime() == Approx(2.0).margin(1e-9));
      CHECK(sim.stats().physics_steps == 2000);
      CHECK(sim.stats().states_published == 100);  // one per 0.02 s control period
      CHECK(sim.stats().commands_accepted == 100);
      CHECK(sim.stats().commands_refused == 0);
      // Band: the PD sag of a 20-24 kg robot on 80 Nm/rad joints is a few cm below the nominal
      // 0.382 m; a fall would put the base below 0.2 m.
      CHECK(min_h > 0.30);
      CHECK(max_h < 0.40);
      // Roll/pitch 0.05 rad (3 deg): symmetric stance, only the arm's weight tilts the base.
      CHECK(max_tilt < 0.05);
      CHECK(sim.stats().fall_time < 0.0);  // no fall reported
      CHECK(sim.stats().min_base_height > 0.30);
      CHECK_THAT(sim.summary(), Catch::Matchers::Contains("fell: no."));
      // All four feet carry the robot: the contact normal forces add up to its weight within 5 %
      // (the base still oscillates slightly, accelerations of a few % of g).
      const auto& s = sim.lastState();
      double fz = 0.0;
      for (int c = 0; c < s.num_contacts; ++c) {
        CHECK(s.contact[static_cast<std::size_t>(c)]);
        fz += s.contact_force_z[static_cast<std::size_t>(c)];
      }
      const double weight = 9.81 * mj_getTotalmass(&sim.mujocoModel());
      CHECK(fz == Approx(weight).epsilon(0.05));
    }
  }
}

TEST_CASE("the state message matches mjData in the controller convention", "[simulator]") {
  const RobotDescription robot = splitmpc::model::loadRobotDescription(robotYaml("quadruped_arm"));
  lcm::LCM lcm("memq://");
  auto cfg = testConfig();
  cfg.push.enabled = true;  // some base motion so the velocity mapping is exercised
  cfg.push.start = 0.1;
  Simulator sim(robot, cfg, lcm);
  TestController ctl(lcm, robot);
  standingPd(ctl, robot, 80.0, 2.0);
  int checked = 0;
  double worst = 0.0;
  std::int64_t last_seq = -1;
  ctl.on_state = [&](const lcmt_robot_state& s) {
    // Called while the simulator waits for the answer: mjData is still the published state.
    const mjModel& m = sim.mujocoModel();
    const mjData& d = sim.mujocoData();
    CHECK(s.seq == last_seq + 1);
    last_seq = s.seq;
    CHECK(s.nq == robot.nq());
    CHECK(s.nv == robot.nv());
    CHECK(s.sim_time == d.time);
    CHECK(s.utime == std::llround(d.time * 1e6));
    const Eigen::Quaterniond quat(d.qpos[3], d.qpos[4], d.qpos[5], d.qpos[6]);
    const Eigen::Vector3d lin_world(d.qvel[0], d.qvel[1], d.qvel[2]);
    const Eigen::Vector3d lin_base = quat.conjugate() * lin_world;
    const Eigen::Vector3d omega_body(d.qvel[3], d.qvel[4], d.qvel[5]);
    const Eigen::Vector3d omega_world = quat * omega_body;
    auto err = [&](double a, double b) { worst = std::max(worst, std::abs(a - b)); };
    for (int k = 0; k < 7; ++k) err(s.q[static_cast<std::size_t>(k)], d.qpos[k]);
    for (int k = 0; k < 3; ++k) {
      err(s.v[static_cast<std::size_t>(k)], lin_base[k]);
      err(s.v[static_cast<std::size_t>(3 + k)], omega_body[k]);
      err(s.base_position[k], d.qpos[k]);
      err(s.base_linear_velocity[k], lin_world[k]);
      err(s.base_angular_velocity[k], omega_world[k]);
    }
    for (int k = 0; k < 4; ++k) err(s.base_quaternion[k], d.qpos[3 + k]);
    for (int i = 0; i < robot.nj(); ++i) {
      const auto u = static_cast<std::size_t>(i);
      const int j = mj_name2id(&m, mjOBJ_JOINT, robot.joints[u].c_str());
      err(s.q[7 + u], d.qpos[m.jnt_qposadr[j]]);
      err(s.v[6 + u], d.qvel[m.jnt_dofadr[j]]);
      // Torque applied in the last step = what MuJoCo's motor delivered.
      const int a = mj_name2id(&m, mjOBJ_ACTUATOR, robot.joints[u].c_str());
      err(s.joint_torque[u], d.actuator_force[a]);
    }
    // rpy: rebuild the quaternion from Z-Y-X angles.
    const Eigen::Quaterniond from_rpy = Eigen::AngleAxisd(s.base_rpy[2], Eigen::Vector3d::UnitZ()) *
                                        Eigen::AngleAxisd(s.base_rpy[1], Eigen::Vector3d::UnitY()) *
                                        Eigen::AngleAxisd(s.base_rpy[0], Eigen::Vector3d::UnitX());
    worst = std::max(worst, 1.0 - std::abs(from_rpy.dot(quat.normalized())));
    ++checked;
  };
  const auto result = sim.run(1.0);
  REQUIRE(result.reason == splitmpc::simulator::StopReason::Completed);
  CHECK(checked == 50);
  CHECK(sim.pushes().size() == 1);
  // 1e-12: the same doubles through one rotation (round-off only).
  CHECK(worst < 1e-12);
}

TEST_CASE("a push delivers the configured impulse", "[simulator]") {
  const RobotDescription robot = splitmpc::model::loadRobotDescription(robotYaml("quadruped"));
  lcm::LCM lcm("memq://");
  auto cfg = testConfig();
  cfg.gravity_z = 0.0;            // robot floating in the air: the push is the only external force
  cfg.initial_base_height = 2.0;  // m, far from the floor
  cfg.push.enabled = true;
  cfg.push.start = 0.1;
  cfg.push.interval = 10.0;
  cfg.push.horizontal = false;    // a 3-D push
  cfg.seed = 42;
  Simulator sim(robot, cfg, lcm);
  TestController ctl(lcm, robot);  // zero gains and torques: joints are limp
  const mjModel& m = sim.mujocoModel();
  auto momentum = [&]() {
    splitmpc::simulator::MjDataPtr copy(mj_copyData(nullptr, &m, &sim.mujocoData()));
    mj_subtreeVel(&m, copy.get());
    const int b = sim.map().base_body;
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = copy->subtree_linvel[3 * b + k] * m.body_subtreemass[b];
    return p;
  };
  Eigen::Vector3d p_before = Eigen::Vector3d::Constant(std::nan("")), p_after = p_before;
  ctl.on_state = [&](const lcmt_robot_state& s) {
    if (std::abs(s.sim_time - 0.1) < 1e-9) p_before = momentum();  // the push starts in the next step
    if (std::abs(s.sim_time - 0.3) < 1e-9) p_after = momentum();   // 0.1 s after it ended
  };
  const auto result = sim.run(0.4);
  REQUIRE(result.reason == splitmpc::simulator::StopReason::Completed);
  REQUIRE(sim.pushes().size() == 1);
  const auto& push = sim.pushes()[0];
  CHECK(push.time == Approx(0.1).margin(1e-9));
  CHECK(push.force.norm() <= sim.maxPushForce());
  CHECK(push.force.norm() > 1.0);  // seed 42 draws a push that is not negligible
  CHECK(std::abs(push.force.z()) > 0.0);
  const Eigen::Vector3d impulse = push.force * cfg.push.duration;  // N s, 100 steps of 1 ms
  INFO("impulse " << impulse.transpose() << ", momentum change " << (p_after - p_before).transpose());
  // 1e-3 relative: each Euler step adds exactly F h to M_lin(q_k) v, but the momentum is read at
  // q_{k+1}, and the base rotates while pushed off its centre of mass: an O(h) discretisation
  // error, measured 7e-5 relative for this push (a wrong duration or a lost step would be >= 1e-2).
  CHECK((p_after - p_before - impulse).norm() < 1e-3 * impulse.norm());
  CHECK(p_before.norm() < 1e-9);
  // The summary reports the push count and the bound the pushes were drawn under.
  const std::string json = sim.summaryJson();
  CHECK_THAT(json, Catch::Contains("\"pushes\": 1,"));
  char bound[64];
  std::snprintf(bound, sizeof bound, "\"push_max_force_n\": %.6g,", sim.maxPushForce());
  CHECK_THAT(json, Catch::Contains(bound));
  CHECK(sim.maxPushForce() == 30.0);  // config/robots/quadruped.yaml's tuning.push_max_force
}

TEST_CASE("NaN and wrong-size commands are refused, counted and reported, and the previous one is kept",
          "[simulator]") {
  const RobotDescription robot = splitmpc::model::loadRobotDescription(robotYaml("quadruped"));
  lcm::LCM lcm("memq://");
  auto cfg = testConfig();
  cfg.clock = ClockMode::Realtime;  // realtime: the simulator keeps stepping with what it has
  cfg.state_publish_rate = 500.0;
  cfg.gravity_z = 0.0;
  cfg.initial_base_height = 2.0;
  std::ostringstream log;
  Simulator sim(robot, cfg, lcm, &log);
  TestController ctl(lcm, robot);
  ctl.answer = false;
  lcmt_joint_command good = ctl.cmd;
  for (auto& t : good.tau_ff) t = 1.5;  // Nm, a marker visible in the applied torques
  bool kept_after_nan = false, kept_after_size = false;
  double worst_torque_error = 0.0;
  ctl.on_state = [&](const lcmt_robot_state& s) {
    if (s.seq == 5) {
      good.state_seq = s.seq;
      ctl.send(good);
    } else if (s.seq == 10) {
      lcmt_joint_command bad = good;
      bad.state_seq = s.seq;
      bad.tau_ff[3] = std::numeric_limits<double>::quiet_NaN();
      bad.kp[0] = std::numeric_limits<double>::infinity();
      ctl.send(bad);
    } else if (s.seq == 11) {
      kept_after_nan = sim.activeCommand().state_seq == 5 && sim.activeCommand().tau_ff == good.tau_ff;
    } else if (s.seq == 15) {
      lcmt_joint_command bad = good;
      bad.state_seq = s.seq;
      bad.num_joints = robot.nj() - 1;
      for (auto* v : {&bad.tau_ff, &bad.q_des, &bad.v_des, &bad.kp, &bad.kd}) v->pop_back();
      ctl.send(bad);
    } else if (s.seq == 16) {
      kept_after_size = sim.activeCommand().state_seq == 5 && sim.activeCommand().tau_ff == good.tau_ff;
    }
    if (s.seq > 6)
      for (double t : s.joint_torque) worst_torque_error = std::max(worst_torque_error, std::abs(t - 1.5));
  };
  const auto result = sim.run(0.05);
  REQUIRE(result.reason == splitmpc::simulator::StopReason::Completed);
  CHECK(kept_after_nan);
  CHECK(kept_after_size);
  CHECK(worst_torque_error == 0.0);  // zero gains: tau = tau_ff exactly, before and after the refusals
  CHECK(sim.stats().commands_received == 3);
  CHECK(sim.stats().commands_accepted == 1);
  CHECK(sim.stats().commands_refused == 2);
  CHECK_THAT(log.str(), Catch::Contains("NaN or Inf") && Catch::Contains("wrong joint count") &&
                            Catch::Contains("previous command kept"));
  CHECK_THAT(sim.summary(), Catch::Contains("2 refused"));
}

TEST_CASE("lockstep ends with a clear message when no command arrives", "[simulator]") {
  const RobotDescription robot = splitmpc::model::loadRobotDescription(robotYaml("quadruped"));
  lcm::LCM lcm("memq://");
  auto cfg = testConfig();
  cfg.lockstep_timeout = 1.2;
  Simulator sim(robot, cfg, lcm);
  int states_seen = 0;
  TestController ctl(lcm, robot);  // listens but never answers
  ctl.answer = false;
  ctl.on_state = [&](const lcmt_robot_state& s) {
    CHECK(s.seq == 0);  // the unanswered state is repeated with its seq, never advanced
    ++states_seen;
  };
  const auto result = sim.run(1.0);
  CHECK(sim.stats().states_published == 1);
  // Repeats every 0.5 s of a 1.2 s wait: 2, or fewer only on a machine stalled for > 0.2 s.
  CHECK(sim.stats().states_republished >= 1);
  CHECK(sim.stats().states_republished <= 2);
  CHECK(states_seen == 1 + sim.stats().states_republished);
  CHECK(result.reason == splitmpc::simulator::StopReason::CommandTimeout);
  CHECK(result.exitCode() == 2);
  CHECK_THAT(result.message, Catch::Contains("state seq 0") && Catch::Contains("lockstep_timeout"));
}

TEST_CASE("pushes are seeded: the same seed gives the same pushes, another seed others", "[simulator]") {
  const RobotDescription robot = splitmpc::model::loadRobotDescription(robotYaml("quadruped"));
  auto pushesFor = [&](std::uint64_t seed) {
    lcm::LCM lcm("memq://");
    auto cfg = testConfig();
    cfg.seed = seed;
    cfg.push.enabled = true;
    cfg.push.start = 0.0;
    cfg.push.interval = 0.2;
    cfg.gravity_z = 0.0;
    cfg.initial_base_height = 2.0;
    Simulator sim(robot, cfg, lcm);
    TestController ctl(lcm, robot);
    sim.run(1.0);
    return sim.pushes();
  };
  const auto a = pushesFor(3), b = pushesFor(3), c = pushesFor(4);
  REQUIRE(a.size() == 5);
  REQUIRE(b.size() == 5);
  REQUIRE(c.size() == 5);
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].time == b[i].time);
    CHECK(a[i].force == b[i].force);
    CHECK(a[i].force.z() == 0.0);  // horizontal by default
    CHECK(a[i].force.norm() <= 30.0);
  }
  CHECK(a[0].force != c[0].force);
}

TEST_CASE("an unstable simulation ends the run with MuJoCo's warning", "[simulator]") {
  const RobotDescription robot = splitmpc::model::loadRobotDescription(robotYaml("quadruped"));
  lcm::LCM lcm("memq://");
  auto cfg = testConfig();
  cfg.torque_clipping = false;
  Simulator sim(robot, cfg, lcm);
  TestController ctl(lcm, robot);
  // Absurd gains make the explicit PD loop diverge within a few steps.
  standingPd(ctl, robot, 1e12, 1e10);
  const auto result = sim.run(1.0);
  CHECK(result.reason == splitmpc::simulator::StopReason::Unstable);
  CHECK(result.exitCode() == 3);
  CHECK_THAT(result.message, Catch::Contains("unstable"));
  CHECK(sim.simTime() < 1.0);
}

TEST_CASE("the simulation loop does not allocate after start-up", "[simulator]") {
  const RobotDescription robot = splitmpc::model::loadRobotDescription(robotYaml("quadruped_arm"));
  for (const ClockMode clock : {ClockMode::Lockstep, ClockMode::Realtime}) {
    lcm::LCM lcm("memq://");
    auto cfg = testConfig();
    cfg.clock = clock;
    cfg.push.enabled = true;  // the push path (draw, log record) runs too
    cfg.push.start = 0.05;
    cfg.push.interval = 0.15;
    Simulator sim(robot, cfg, lcm);
    TestController ctl(lcm, robot);
    standingPd(ctl, robot, 80.0, 2.0);
    sim.run(0.1);  // warm-up: first messages size the decode buffers
    g_allocations = 0;
    g_count_allocations = true;
    const auto result = sim.run(0.3);
    g_count_allocations = false;
    REQUIRE(result.reason == splitmpc::simulator::StopReason::Completed);
    CHECK(sim.pushes().size() >= 2);
    CHECK(sim.stats().commands_accepted > 10);
    // operator new only: LCM's C core and MuJoCo allocate with malloc, outside this count.
    if (SPLITMPC_COUNT_ALLOCATIONS) CHECK(g_allocations.load() == 0);
    else WARN("allocation counting is off under AddressSanitizer");
  }
}

TEST_CASE("without joint torques the robot collapses and the fall is reported", "[simulator]") {
  const RobotDescription robot = splitmpc::model::loadRobotDescription(robotYaml("quadruped"));
  lcm::LCM lcm("memq://");
  REQUIRE(lcm.good());
  Simulator sim(robot, testConfig(), lcm);
  TestController ctl(lcm, robot);  // answers every state with zero torque and zero gains
  const auto result = sim.run(2.0);
  INFO(sim.summary());
  REQUIRE(result.reason == splitmpc::simulator::StopReason::Completed);
  // Limp legs fold under 20 kg: the trunk reaches the floor well within 2 s (free fall of the
  // 0.38 m base height takes 0.28 s; the folding legs slow it).
  CHECK(sim.stats().fall_time > 0.0);
  CHECK(sim.stats().fall_time < 2.0);
  CHECK(std::string(sim.stats().fall_cause) == "trunk touched the floor");
  CHECK(sim.stats().min_base_height < 0.2);
  CHECK_THAT(sim.summary(), Catch::Matchers::Contains("fell: yes, trunk touched the floor at t="));
}
