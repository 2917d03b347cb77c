#pragma once
// The MPC controller of the coordinator: one MPC cycle per robot state. The ADMM driver (any
// transport: solver processes in the coordinator, in-process in tests) plans over the horizon;
// the command is the plan's node-0 torques with a joint PD around the plan's node-1 position and
// velocity (lcmt_joint_command), and every cycle is reported in an lcmt_mpc_telemetry.
//
// Cycle for a state at time t (lcmt_robot_state.sim_time):
//   first state: references at t, every subsystem solved cold, then ADMM to convergence
//                (admm.max_iterations, epsilon) — the start-up, not counted as a cycle;
//   later:       for every node period dt elapsed since the last cycle, shift (the references of
//                the new last node from the gait at that time), then `admm_iterations` ADMM
//                iterations from the measured state.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "admm/admm.hpp"
#include "gait/gait.hpp"
#include "coordinator/stand_controller.hpp"
#include "model/robot_description.hpp"
#include "splitmpc/lcmt_joint_command.hpp"
#include "splitmpc/lcmt_mpc_telemetry.hpp"
#include "splitmpc/lcmt_robot_state.hpp"
#include "splitmpc/lcmt_user_command.hpp"
#include "ocp/reference.hpp"

namespace splitmpc::coordinator {

struct MpcSettings {
  gait::GaitSettings gait;     ///< gait, its timing and the initial command (gait/gait.hpp)
  /// A maneuver whose references replace the gait's from the start (gait/maneuver.hpp).
  std::optional<gait::ManeuverSettings> maneuver;
  int admm_iterations = 1;     ///< ADMM iterations per MPC cycle (the paper: 1), >= 1
  double kp = 30.0;            ///< Nm/rad, joint PD around the plan's node 1
  double kd = 3.0;             ///< Nm s/rad (both capped per joint: jointGains); damps, between MPC
                               ///< cycles, the distributed MPC's trunk roll mode of period two cycles
                               ///< (why 3: docs/log.md, "The 25 Hz roll chatter, and what ships now")
  double physics_dt = kDefaultPhysicsDt;  ///< s, the step at which the PD is applied
  std::string mode = "distributed";  ///< telemetry's mode ("distributed" or "centralized")
  double period = 0.02;        ///< s, the MPC period: a cycle (answer()) longer is a deadline miss
                               ///< (telemetry's deadline_misses), > 0
  // Fallbacks (issue 10): a subsystem without an accepted solve in a cycle is commanded from its
  // previous plan shifted by the time elapsed ("fallback"); more than max_failed_cycles such cycles
  // in a row, or a plan older than max_plan_age nodes, switch to the safe stand ("safe_stand": PD
  // on the nominal posture with the stand gains) until every subsystem has a fresh plan again.
  int max_failed_cycles = 5;
  int max_plan_age = 10;   ///< nodes (0.1 s at dt = 0.01)
  double stand_kp = 80.0;  ///< Nm/rad (capped per joint)
  double stand_kd = 2.0;   ///< Nm s/rad (capped per joint)
};

class MpcController {
 public:
  /// `driver` and `robot` must outlive the controller.
  MpcController(admm::AdmmDriver& driver, const model::RobotDescription& robot, MpcSettings settings);

  /// Start-up from (q: nq, v: nv) at time t (s): references at t, every subsystem solved cold, then
  /// ADMM to convergence (admm.max_iterations, epsilon). Called by the first answer() if not before
  /// (the coordinator calls it at the nominal standing state before it listens for states).
  void start(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t);

  /// One MPC cycle for `state` (checked first: a bad state is not answered and returns its check).
  /// Throws admm::TransportError if a solver fails to answer. now_us: controller clock.
  StateCheck answer(const lcmt_robot_state& state, int64_t now_us, std::string* why = nullptr);

  const lcmt_joint_command& command() const { return command_; }
  const lcmt_mpc_telemetry& telemetry() const { return telemetry_; }
  /// How a failed solver process is replaced (e.g. runtime::ProcessRuntime::restartSolver). With
  /// it, a TransportError naming subsystem i in a cycle calls recover(i), re-solves subsystem i cold
  /// (AdmmDriver::restartSubsystem) and the cycle is commanded by the fallback; without it, or if
  /// recover throws, the error propagates.
  void setRecovery(std::function<void(int subsystem)> recover) { recover_ = std::move(recover); }
  long solverRestarts() const { return restarts_; }
  const std::string& lastSolverFailure() const { return last_failure_; }

  /// An operator's command (USER_COMMAND): velocity, yaw rate, height, gait (empty: unchanged),
  /// end-effector target. Returns false and leaves the previous command in force if a value is
  /// not finite or out of range or the gait unknown; `why` says which.
  bool applyUserCommand(const lcmt_user_command& command, std::string* why = nullptr);

  /// References of the gait at time t (s) from the measured configuration q (nq).
  const ocp::Reference& referenceAt(double t, const Eigen::VectorXd& q);
  gait::ReferenceGenerator& references() { return generator_; }

  /// Per-cycle records since start (start-up excluded).
  const std::vector<double>& cycleSeconds() const { return cycle_s_; }
  const std::vector<double>& residuals() const { return residual_; }  ///< ||r||_2 after each cycle
  int startupIterations() const { return startup_iterations_; }
  double startupResidual() const { return startup_residual_; }
  /// Whether the start-up ran again with converged local solves: its last ADMM iteration with the
  /// cycle's Ipopt cap had a rejected local solve (a command the capped solves could not follow
  /// from the cold solves, e.g. starting at more than 0.3 m/s).
  bool startupConverged() const { return startup_converged_; }
  long rejectedSolves() const { return rejected_; }
  /// Cycles commanded from a shifted previous plan, and cycles in the safe stand, since start.
  long fallbackCycles() const { return fallback_cycles_; }
  long safeStandCycles() const { return safe_stand_cycles_; }
  /// RMS over cycles of the distance (m) between every end-effector's measured position (forward
  /// kinematics of the state) and its world target at that time; negative without a task.
  double endEffectorRmsError() const;

  /// Per-cycle records for the CSV writers below (bench, figures): reserves room for the first
  /// `max_cycles` cycles now, so that answer() does not allocate; later cycles are not recorded
  /// (counted by unrecordedCycles). Off until called.
  void recordCycles(std::size_t max_cycles);
  std::size_t recordedCycles() const { return rec_sim_time_.size(); }
  long unrecordedCycles() const { return unrecorded_; }
  /// One row per recorded cycle: cycle, sim_time_s, cycle_s (wall clock of answer()), residual
  /// (||r||_2 after the cycle), mode (the telemetry's: centralized, distributed, fallback or
  /// safe_stand), then per subsystem solve_s_<name> (wall time of its Ipopt calls in the cycle)
  /// and ipopt_iterations_<name>.
  void writeCycleCsv(std::ostream& os) const;
  /// One row per recorded cycle: cycle, sim_time_s, then q_<joint> (rad) and v_<joint> (rad/s) of
  /// every joint (YAML order) of the measured state the cycle answered, then the base: base_x,
  /// base_y, base_z (m, world), base_qw..base_qz (unit quaternion base->world), base_vx..base_vz
  /// (m/s) and base_wx..base_wz (rad/s), both in the base frame.
  void writeJointCsv(std::ostream& os) const;

 private:
  admm::AdmmDriver& driver_;
  const model::RobotDescription& robot_;
  MpcSettings settings_;
  gait::ReferenceGenerator generator_;
  ocp::Reference ref_;
  bool started_ = false;
  double t_last_ = 0.0;
  int64_t tick_ = -1;
  Eigen::VectorXd q_, v_;
  lcmt_joint_command command_;
  lcmt_mpc_telemetry telemetry_;
  std::vector<double> cycle_s_, residual_;
  int startup_iterations_ = 0;
  double startup_residual_ = 0.0;
  bool startup_converged_ = false;
  long rejected_ = 0;
  std::function<void(int)> recover_;
  long restarts_ = 0;
  std::string last_failure_;
  std::vector<bool> fresh_;          // per subsystem: an accepted solve this cycle
  std::vector<int> age_;             // per subsystem: nodes since its plan's node 0
  int failed_cycles_ = 0;            // consecutive cycles with a subsystem not fresh
  long fallback_cycles_ = 0, safe_stand_cycles_ = 0;
  std::vector<double> mpc_kp_, mpc_kd_, stand_kp_, stand_kd_;
  model::Data fk_;          // forward kinematics of the measured state (end-effector error)
  double ee_sq_sum_ = 0.0;  // sum of squared end-effector errors, m^2
  long ee_samples_ = 0;
  // Per-cycle records (recordCycles): capacity in cycles, sim time, mode (0 settings_.mode,
  // 1 fallback, 2 safe stand), then flat per cycle: S solve times and iterations, nj q and v.
  std::size_t rec_capacity_ = 0, rec_first_ = 0;  // rec_first_: index in cycle_s_ of record 0
  long unrecorded_ = 0;
  std::vector<double> rec_sim_time_, rec_solve_s_, rec_q_, rec_v_;
  static constexpr std::size_t kBaseColumns = 13;  // base position, quaternion (w x y z), twist
  std::vector<double> rec_base_;                    // kBaseColumns per recorded cycle
  std::vector<std::uint8_t> rec_mode_;
  std::vector<int> rec_iterations_;
};

}  // namespace splitmpc::coordinator
