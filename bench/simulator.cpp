// Benchmark suite "simulator": cost of the simulator's physics and of one lockstep control period
// (state published, command received over LCM memq://, 20 physics steps), both robots, one core.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/report.hpp"
#include "simulator/simulator.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// Answers every state with a standing PD command (the controller of the lockstep tests).
struct Controller {
  Controller(lcm::LCM& lcm, const splitmpc::model::RobotDescription& robot) : lcm(lcm) {
    cmd.num_joints = robot.nj();
    for (auto* v : {&cmd.tau_ff, &cmd.q_des, &cmd.v_des, &cmd.kp, &cmd.kd})
      v->assign(static_cast<std::size_t>(robot.nj()), 0.0);
    for (int i = 0; i < robot.nj(); ++i) {
      cmd.q_des[static_cast<std::size_t>(i)] = robot.nominal_posture[i];
      cmd.kp[static_cast<std::size_t>(i)] = 80.0;
      cmd.kd[static_cast<std::size_t>(i)] = 2.0;
    }
    buffer.resize(static_cast<std::size_t>(cmd.getEncodedSize()));
    lcm.subscribe("ROBOT_STATE", &Controller::onState, this);
  }
  void onState(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    state.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size));
    const auto now = Clock::now();
    if (have_last) periods_us.push_back(1e6 * seconds(last, now));
    last = now;
    have_last = true;
    cmd.state_seq = state.seq;
    cmd.encode(buffer.data(), 0, static_cast<int>(buffer.size()));
    lcm.publish("JOINT_COMMAND", buffer.data(), static_cast<unsigned int>(buffer.size()));
  }
  lcm::LCM& lcm;
  splitmpc::lcmt_joint_command cmd;
  splitmpc::lcmt_robot_state state;
  std::vector<std::uint8_t> buffer;
  std::vector<double> periods_us;
  Clock::time_point last;
  bool have_last = false;
};

}  // namespace

int main(int argc, char** argv) {
  if (const int rc = splitmpc::bench::checkArguments(argc, argv, "simulator", "The simulator: physics step and one lockstep control period over LCM memq://, both robots.", {}); rc >= 0) return rc;
  splitmpc::bench::pinToCore(0);
  splitmpc::bench::Report report("simulator", 1);
  for (const std::string name : {"quadruped", "quadruped_arm"}) {
    const auto robot = splitmpc::model::loadRobotDescription(splitmpc::model::robotYamlPath(name));
    splitmpc::simulator::SimulatorConfig cfg;
    cfg.lcm_url = "memq://";
    cfg.push.enabled = true;  // the paper's disturbances: the robot moves, contacts change
    lcm::LCM lcm(cfg.lcm_url);
    splitmpc::simulator::Simulator sim(robot, cfg, lcm);
    Controller ctl(lcm, robot);
    sim.run(0.5);  // settle; warm caches
    ctl.periods_us.clear();
    ctl.have_last = false;
    const double sim_seconds = 10.0;
    const auto t0 = Clock::now();
    const auto result = sim.run(sim_seconds);
    const double wall = seconds(t0, Clock::now());
    if (result.reason != splitmpc::simulator::StopReason::Completed) {
      std::fprintf(stderr, "bench simulator: %s: %s\n", name.c_str(), result.message.c_str());
      return 1;
    }
    const auto periods = splitmpc::bench::summarize(ctl.periods_us);
    const int steps = cfg.stepsPerControl();
    report.add(name + ".control_period_us", periods.p50, "us",
               "lockstep: state out, command in (memq), " + std::to_string(steps) + " physics steps; p90 " +
                   std::to_string(static_cast<int>(periods.p90)) + " us");
    report.add(name + ".physics_step_us", periods.p50 / steps, "us", "control_period_us / steps, PD + mj_step");
    report.add(name + ".lockstep_realtime_factor", sim_seconds / wall, "x",
               "simulated / wall seconds with an instant controller");
  }
  report.write(splitmpc::bench::outputDir(argc, argv));
  return 0;
}
