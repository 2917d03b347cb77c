#include "lcmtypes/sample_messages.hpp"

#include <string>
#include <vector>

namespace splitmpc::lcmtypes {

namespace {

double uniform(std::mt19937_64& rng, double lo = -1.0, double hi = 1.0) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

int count(std::mt19937_64& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }

std::vector<double> vec(std::mt19937_64& rng, int n, double lo = -1.0, double hi = 1.0) {
  std::vector<double> out(static_cast<std::size_t>(n));
  for (auto& x : out) x = uniform(rng, lo, hi);
  return out;
}

template <std::size_t N>
void fill(double (&a)[N], std::mt19937_64& rng) {
  for (auto& x : a) x = uniform(rng);
}

int64_t utime(std::mt19937_64& rng) { return std::uniform_int_distribution<int64_t>(0, int64_t{1} << 50)(rng); }

}  // namespace

lcmt_robot_state sampleRobotState(std::mt19937_64& rng) {
  lcmt_robot_state m;
  m.utime = utime(rng);
  m.seq = count(rng, 0, 1 << 20);
  m.sim_time = uniform(rng, 0, 100);
  m.num_joints = count(rng, 0, 24);
  m.nq = 7 + m.num_joints;
  m.nv = 6 + m.num_joints;
  m.q = vec(rng, m.nq);
  m.v = vec(rng, m.nv);
  fill(m.base_position, rng);
  fill(m.base_quaternion, rng);
  fill(m.base_rpy, rng);
  fill(m.base_linear_velocity, rng);
  fill(m.base_angular_velocity, rng);
  m.joint_torque = vec(rng, m.num_joints, -50, 50);
  m.num_contacts = count(rng, 0, 6);
  m.contact.resize(static_cast<std::size_t>(m.num_contacts));
  for (int i = 0; i < m.num_contacts; ++i) m.contact[static_cast<std::size_t>(i)] = static_cast<int8_t>(count(rng, 0, 1));
  m.contact_force_z = vec(rng, m.num_contacts, 0, 200);
  return m;
}

lcmt_joint_command sampleJointCommand(std::mt19937_64& rng) {
  lcmt_joint_command m;
  m.utime = utime(rng);
  m.mpc_tick = count(rng, 0, 1 << 20);
  m.state_seq = count(rng, 0, 1 << 20);
  m.num_joints = count(rng, 0, 24);
  m.tau_ff = vec(rng, m.num_joints, -50, 50);
  m.q_des = vec(rng, m.num_joints, -3, 3);
  m.v_des = vec(rng, m.num_joints, -20, 20);
  m.kp = vec(rng, m.num_joints, 0, 100);
  m.kd = vec(rng, m.num_joints, 0, 10);
  return m;
}

lcmt_user_command sampleUserCommand(std::mt19937_64& rng) {
  static const char* gaits[] = {"trot", "crawl", "pace", "stand"};
  lcmt_user_command m;
  m.utime = utime(rng);
  m.base_velocity[0] = uniform(rng);
  m.base_velocity[1] = uniform(rng);
  m.yaw_rate = uniform(rng);
  m.base_height = uniform(rng, 0.2, 0.5);
  m.gait = gaits[count(rng, 0, 3)];
  m.has_ee_target = count(rng, 0, 1) == 1;
  fill(m.ee_target, rng);
  return m;
}

lcmt_mpc_telemetry sampleTelemetry(std::mt19937_64& rng) {
  static const char* modes[] = {"distributed", "centralized", "fallback", "safe_stand"};
  lcmt_mpc_telemetry m;
  m.utime = utime(rng);
  m.mpc_tick = count(rng, 0, 1 << 20);
  m.state_seq = count(rng, 0, 1 << 20);
  m.mode = modes[count(rng, 0, 3)];
  m.admm_iterations = count(rng, 0, 20);
  m.residual_norm = vec(rng, m.admm_iterations, 0, 1);
  m.num_subsystems = count(rng, 1, 5);
  for (int i = 0; i < m.num_subsystems; ++i) {
    m.subsystem_name.push_back("subsystem_" + std::to_string(i));
    m.solve_time_ms.push_back(uniform(rng, 0, 20));
    m.ipopt_status.push_back(count(rng, -10, 6));
    m.ipopt_iterations.push_back(count(rng, 0, 30));
  }
  m.cycle_wall_ms = uniform(rng, 0, 40);
  m.deadline_misses = count(rng, 0, 100);
  return m;
}

}  // namespace splitmpc::lcmtypes
