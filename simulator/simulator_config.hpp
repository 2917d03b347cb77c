#pragma once
// Settings of the simulator process (config/simulator.yaml), validated once at load time.

#include <cstdint>
#include <string>

namespace splitmpc::simulator {

enum class ClockMode { Lockstep, Realtime };

/// Disturbance pushes on the base: force applied at the base body's centre of mass for `duration`,
/// every `interval` starting at `start`; magnitude uniform in [0, max_force_per_mass * robot mass]
/// (or [0, the robot YAML's tuning.push_max_force]),
/// direction uniform on the horizontal circle (horizontal = true) or on the unit sphere (3-D). The
/// bound scales with the robot: the same bound on the velocity change a push causes.
struct PushSettings {
  bool enabled = true;
  double max_force_per_mass = 1.47;  // N/kg (the paper's 30 N on a 20.4 kg quadruped)
  double duration = 0.1;     // s, a whole number of physics steps
  double interval = 2.0;     // s between push starts (> duration)
  double start = 1.0;        // s, sim time of the first push
  bool horizontal = true;    // false: 3-D direction
};

struct SimulatorConfig {
  double physics_rate = 1000.0;        // Hz, MuJoCo steps per simulated second
  double control_period = 0.02;        // s, MPC period; lockstep advances one period per command
  double state_publish_rate = 500.0;   // Hz, realtime mode (lockstep publishes once per period)
  ClockMode clock = ClockMode::Lockstep;
  double lockstep_timeout = 5.0;       // s of wall time to wait for the command of a state
  PushSettings push;
  std::uint64_t seed = 1;              // seeds the push generator (std::mt19937_64)
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  std::string state_channel = "ROBOT_STATE";
  std::string command_channel = "JOINT_COMMAND";
  bool torque_clipping = true;         // clip tau to the joint effort limits
  bool trunk_contact = true;           // the base link's collision box touches the floor (falls)
  double fall_tilt = 0.5;              // rad, a |roll| or |pitch| beyond it counts as a fall, in (0, pi)
  double hold_pitch = 0.0;             // rad, > 0: the summary's pitch_hold_s counts the longest time
                                       //   the trunk stays at least this much nose-up; in [0, fall_tilt)
  double initial_base_height = -1.0;   // m; < 0: the robot YAML's nominal base height
  double gravity_z = -9.81;            // m/s^2 (tests switch it off)
  double friction = 0.9;               // foot-floor sliding friction (-)
  double joint_damping = 0.0;          // Nm s/rad
  double joint_armature = 0.0;         // kg m^2
  double duration = 0.0;               // s of sim time; 0: until interrupted

  /// Physics steps per control period / per published state (validated to be whole numbers).
  int stepsPerControl() const;
  int stepsPerPublish() const;
  int stepsPerPush() const;
  double timestep() const { return 1.0 / physics_rate; }
};

/// Reads and validates a simulator YAML; every key is optional (defaults above), unknown keys are
/// refused. Throws splitmpc::ConfigError naming the file, the key, the value and what was expected.
SimulatorConfig loadSimulatorConfig(const std::string& path);

/// Validates a config built in code (same checks as loadSimulatorConfig; `source` names it).
void validateSimulatorConfig(const SimulatorConfig& config, const std::string& source);

}  // namespace splitmpc::simulator
