#pragma once
// The MuJoCo simulator of the robot, talking to the controller over LCM only: publishes
// lcmt_robot_state, applies the latest valid lcmt_joint_command at every physics step as
//   tau = tau_ff + kp (q_des - q) + kd (v_des - v)   (clipped to the effort limits),
// pushes the base at random, and stops with a clear message when MuJoCo reports a problem.
//
// Clocks: lockstep (publish state k, wait for the command answering k, simulate one control
// period: deterministic) or realtime (physics paced by the wall clock; commands arriving more than
// one control period after their state are counted as late).
//
// Everything is allocated in the constructor; run() does not allocate in its loop (LCM's own
// receive path aside).

#include <atomic>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <lcm/lcm-cpp.hpp>

#include "model/robot_description.hpp"
#include "simulator/mjcf.hpp"
#include "simulator/simulator_config.hpp"
#include "splitmpc/lcmt_joint_command.hpp"
#include "splitmpc/lcmt_robot_state.hpp"

namespace splitmpc::simulator {

/// One push on the base: start time (s, sim time) and force (N, world frame, at the base's centre
/// of mass), applied for PushSettings::duration.
struct PushRecord {
  double time = 0.0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
};

struct SimulatorStats {
  std::int64_t physics_steps = 0;
  std::int64_t states_published = 0;
  std::int64_t states_republished = 0;  // lockstep: repeats of an unanswered state (same seq)
  std::int64_t commands_received = 0;   // every message on the command channel
  std::int64_t commands_accepted = 0;
  std::int64_t commands_refused = 0;    // NaN/Inf, wrong joint count, negative gain, undecodable
  std::int64_t commands_late = 0;       // realtime: answered state published > control_period ago
  std::int64_t torque_clips = 0;        // joint torques clipped to the effort limit (per joint-step)
  std::string last_refusal;             // why the latest refused command was refused
  // Falls (checked after every physics step): base height range, largest |roll| and |pitch|, and
  // the first time the trunk touched the floor (trunk_contact) or |roll| or |pitch| passed
  // config fall_tilt; fall_time < 0 while the robot has not fallen.
  double min_base_height = 0.0, max_base_height = 0.0;  // m, world z of the base origin
  double max_tilt = 0.0;                                 // rad, max(|roll|, |pitch|)
  double max_pitch_up = 0.0;                             // rad, largest nose-up pitch
  // With config hold_pitch > 0: the longest stretch of sim time with the trunk at least hold_pitch
  // nose-up, and the current stretch's start (< 0: not in one).
  double pitch_hold = 0.0, pitch_hold_start = -1.0;     // s
  double fall_time = -1.0;                               // s, sim time of the first fall
  double start_x = 0.0, start_y = 0.0;                  // m, base position after the first step
  double end_x = 0.0, end_y = 0.0;                      // m, base position after the last step
  const char* fall_cause = "";                           // "trunk touched the floor", "roll beyond ..."
};

enum class StopReason { Completed, Interrupted, CommandTimeout, Unstable, HookStopped };
/// "completed", "interrupted", "command timeout", "unstable simulation", "viewer closed".
const char* toString(StopReason reason);

struct RunResult {
  StopReason reason = StopReason::Completed;
  std::string message;  // human-readable cause (empty when completed)
  /// Process exit code: 0 completed/interrupted/hook, 2 command timeout, 3 unstable simulation.
  int exitCode() const;
};

class Simulator {
 public:
  /// `lcm` must outlive the simulator; `log` (may be null) receives push and refusal lines.
  Simulator(const model::RobotDescription& robot, const SimulatorConfig& config, lcm::LCM& lcm,
            std::ostream* log = nullptr);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Simulates `duration` s of sim time (0: until requestStop()). Returns why it stopped.
  RunResult run(double duration);
  /// Safe to call from a signal handler or another thread: the run ends at the next step.
  void requestStop() { stop_.store(true); }

  /// Called every `period` s of sim time from run() (viewer, recorder); return false to stop.
  void setFrameHook(std::function<bool(const mjModel&, mjData&)> hook, double period);

  /// Puts the robot back in the nominal standing state (config initial height), t = 0.
  void reset();

  /// One-paragraph summary of the run (sim time, steps, states, commands, pushes).
  std::string summary() const;
  /// The same as a JSON object, one "key": value per line (robot, sim_time_s, fell, fall_time_s,
  /// fall_cause, displacement_m [x, y], mean_velocity (x, world, m/s), min/max_base_height_m,
  /// max_tilt_rad, max_pitch_up_rad, pitch_hold_s (null unless hold_pitch > 0), states_published, commands_accepted, commands_refused, commands_late,
  /// torque_clips, pushes, ended).
  std::string summaryJson() const;

  const mjModel& mujocoModel() const { return *model_; }
  const mjData& mujocoData() const { return *data_; }
  const MujocoMap& map() const { return map_; }
  const SimulatorStats& stats() const { return stats_; }
  const std::vector<PushRecord>& pushes() const { return pushes_; }
  /// Upper bound of a push's magnitude, N: the robot YAML's tuning.push_max_force, else
  /// push.max_force_per_mass times the robot's total mass.
  double maxPushForce() const;
  /// The command being applied (the latest valid one; zero gains and torques before the first).
  const lcmt_joint_command& activeCommand() const { return active_cmd_; }
  /// The message last published on the state channel.
  const lcmt_robot_state& lastState() const { return state_msg_; }
  double simTime() const;

 private:
  void onCommand(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  bool refuse(const char* reason);
  void publishState();
  void fillState();
  bool stepPhysics(RunResult& result);  // false: stop (result filled)
  void updatePush();
  void updateFallStats();  // SimulatorStats' fall fields, after each physics step (allocation-free)
  bool waitAndHandle(double seconds);   // true if a message was handled
  void logLine(const char* text);
  double wallNow() const;

  const model::RobotDescription& robot_;
  SimulatorConfig config_;
  lcm::LCM& lcm_;
  std::ostream* log_;
  lcm::Subscription* subscription_ = nullptr;
  MjModelPtr model_;
  MjDataPtr data_;
  MujocoMap map_;
  int nj_ = 0;
  std::vector<int> geom_to_contact_;  // per MuJoCo geom: YAML contact index or -1

  // latest valid command (YAML joint order)
  bool have_command_ = false;
  std::int64_t answered_seq_ = -1;
  lcmt_joint_command active_cmd_;  // the command applied (arrays sized nj)
  lcmt_joint_command cmd_msg_;     // decode buffer
  Eigen::VectorXd tau_applied_, effort_;

  lcmt_robot_state state_msg_;
  std::vector<std::uint8_t> state_buffer_;
  std::int64_t next_seq_ = 0;
  std::vector<double> publish_wall_;     // ring: wall time each seq was published (realtime)
  std::vector<std::int64_t> publish_seq_;

  std::mt19937_64 rng_;
  std::vector<PushRecord> pushes_;
  double next_push_time_ = 0.0;
  int push_steps_left_ = 0;
  Eigen::Vector3d push_force_ = Eigen::Vector3d::Zero();

  std::function<bool(const mjModel&, mjData&)> hook_;
  double hook_period_ = 0.0;
  double next_hook_time_ = 0.0;

  std::vector<int> warnings_seen_;
  SimulatorStats stats_;
  RunResult last_result_;
  std::atomic<bool> stop_{false};
  double wall_start_ = 0.0;
};

/// Roll, pitch, yaw (rad, Z-Y-X Euler angles) of a unit quaternion (w, x, y, z).
Eigen::Vector3d quaternionToRpy(double w, double x, double y, double z);

}  // namespace splitmpc::simulator
