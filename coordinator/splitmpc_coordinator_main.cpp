// splitmpc_coordinator: receives lcmt_robot_state, answers every state with an lcmt_joint_command.
// Thin main: command line, LCM, signals, the solver processes. Modes:
//   distributed  the MPC over a partition: one splitmpc_subsystem_solver process per subsystem,
//                consensus ADMM through the run's shared-memory segment (coordinator/mpc_controller);
//   centralized  the same path with one solver process owning the whole body;
//   stand        joint PD on the nominal posture (coordinator/stand_controller).
// SIGINT/SIGTERM: the handler sets the segment's mode EXIT, wakes the solvers and removes the
// segment's name; the main loop then reaps every solver and prints its summary.
#include <lcm/lcm-cpp.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "app/program.hpp"
#include "coordinator/mpc_controller.hpp"
#include "splitmpc/lcmt_user_command.hpp"
#include "coordinator/stand_controller.hpp"
#include "ipc/segment.hpp"
#include "lcmtypes/decode_checked.hpp"
#include "lcmtypes/latest_message.hpp"
#include "lcmtypes/lcm_network.hpp"
#include "model/config_error.hpp"
#include "runtime/cpu_latency.hpp"
#include "runtime/process_runtime.hpp"
#include "ocp/partition.hpp"
#include "ocp/settings.hpp"

namespace {


const char* kUsage =
    "usage: splitmpc_coordinator [options]\n"
    "  --robot NAME|PATH     robot config/robots/NAME.yaml, or a robot YAML path (default quadruped)\n"
    "  --mode MODE           distributed (default), centralized or stand\n"
    "  --partition NAME      config/partitions/NAME.yaml or a YAML path (distributed; default\n"
    "                        <robot>_front_hind_arm or <robot>_front_hind if one exists, else auto), or\n"
    "                        auto[:RULE]: derived from the kinematic tree and the contacts, RULE\n"
    "                        front_hind (default), left_right, per_leg or front_hind_arm (model/limbs.hpp)\n"
    "  --gait-config FILE    gait, timing and initial command (default config/gait.yaml)\n"
    "  --gait GAIT           trot, pace, crawl or stand (default: the gait config's, trot)\n"
    "  --velocity VX,VY      commanded base velocity, heading frame, m/s (default 0,0)\n"
    "  --yaw-rate W          commanded yaw rate, rad/s (default 0)\n"
"  --maneuver NAME|PATH  config/maneuvers/NAME.yaml or a maneuver YAML path: its planned references\n"
    "                        replace the gait's from the start (gait/maneuver.hpp; e.g. stand_up)\n"
    "  --ee-task TASK        none (default) or spiral: the end-effector follows a triangular spiral\n"
    "                        in the world frame along the commanded walk (robots with an arm)\n"
    "  --ocp FILE            OCP settings (default config/ocp.yaml)\n"
    "  --admm FILE           ADMM settings (default config/admm.yaml)\n"
    "  --nodes N             override the OCP horizon\n"
    "  --admm-iterations N   ADMM iterations per MPC cycle (default 1, the paper's; more lower the\n"
    "                        consensus residual and lengthen the cycle: bench paper's closed-loop curve)\n"
    "  --cores LIST          cores of the solver processes, e.g. 0,1 (default: subsystem i on core\n"
    "                        i mod cores online)\n"
    "  --run-id ID           shared-memory segment /dev/shm/splitmpc_ID (default coord_<pid>)\n"
    "  --log-dir DIR         solver logs DIR/solver_<subsystem>.log (default: this process's stderr)\n"
    "  --kp X --kd X         joint gains, Nm/rad and Nm s/rad (MPC default 30, 3; stand 80, 2)\n"
    "  --duration S          wall-clock seconds to run (default 0 = until SIGINT/SIGTERM)\n"
    "  --summary FILE        also write the closing summary as JSON (cycle times, residuals, ...)\n"
    "  --cycle-csv FILE      at the end, one CSV row per MPC cycle: sim time, wall-clock cycle,\n"
    "                        ADMM residual, mode, per subsystem solve time and Ipopt iterations\n"
    "  --joint-csv FILE      at the end, one CSV row per MPC cycle: measured q and v of every joint\n"
    "                        and the base pose and twist\n"
    "  --record-cycles N     cycles the CSV records are preallocated for (default 30000 = 10 min\n"
    "                        at 50 Hz; later cycles are not recorded)\n"
    "  --period S            control period, s (default 0.02: 50 Hz): one state answered per period\n"
    "                        (the first of each; a real-time simulator publishes faster), and the\n"
    "                        deadline of a cycle\n"
    "  --solver-timeout MS   a solver silent this long after start-up is hung: it is replaced (500)\n"
    "  --lcm-url URL         default udpm://239.255.76.67:7667?ttl=0 (only inside scripts/netns-run)\n"
    "Prints 'splitmpc_coordinator: ready' once it listens. Exit codes: 0 ended by signal or\n"
    "duration, 1 failure (a solver failed or did not answer), 2 bad command line or config.\n";

int64_t nowUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double number(const std::string& flag, const std::string& text, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v >= lo && v <= hi))
    throw splitmpc::ConfigError(flag + ": '" + text + "' (expected a number in [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "])");
  return v;
}

/// s: a state this much before the next control period counts as in it (simulated time is a sum of
/// physics steps of at least 1e-4 s).
constexpr double kPeriodSlack = 1e-5;

/// Bounds of number() for a value whose range another check owns.
constexpr double kAny = std::numeric_limits<double>::max();

bool fileExists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1), p * static_cast<double>(v.size())))];
}

/// Answers states with the stand controller or the MPC (exactly one of them set).
struct Loop {
  Loop(splitmpc::coordinator::StandController* s, splitmpc::coordinator::MpcController* m, lcm::LCM& l, double p)
      : stand(s), mpc(m), lcm(l), period(p) {}
  splitmpc::coordinator::StandController* stand = nullptr;
  splitmpc::coordinator::MpcController* mpc = nullptr;
  lcm::LCM& lcm;
  double period;  // s: one state answered per control period (its simulated time at least this after the last)
  long answered = 0, refused = 0, repeated = 0, early = 0, user_commands = 0, user_refused = 0, garbage = 0;
  int64_t last_seq = -1;
  std::string failure;
  splitmpc::lcmtypes::LatestMessage<splitmpc::lcmt_robot_state> states;  // the newest state not yet answered
  splitmpc::lcmt_user_command user_msg, last_taken;
  double last_sim_time = 0.0;  // s, of the last state answered
  static bool sameCommand(const splitmpc::lcmt_user_command& a, const splitmpc::lcmt_user_command& b) {
    return a.base_velocity[0] == b.base_velocity[0] && a.base_velocity[1] == b.base_velocity[1] &&
           a.yaw_rate == b.yaw_rate && a.base_height == b.base_height && a.gait == b.gait &&
           a.has_ee_target == b.has_ee_target &&
           (!a.has_ee_target || (a.ee_target[0] == b.ee_target[0] && a.ee_target[1] == b.ee_target[1] &&
                                 a.ee_target[2] == b.ee_target[2]));
  }
  /// Raw handlers: a packet that does not decode is counted and dropped, never handed on. A state
  /// is only kept (the newest of those queued); answerPending() answers it, so that a cycle longer
  /// than the simulator's publishing interval never answers a stale state.
  void onStateRaw(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    if (!states.offer(rbuf->data, static_cast<int>(rbuf->data_size)) && ++garbage <= 10)
      std::cerr << "splitmpc_coordinator: undecodable packet on " << channel << " dropped\n";
  }
  void answerPending() {
    if (const splitmpc::lcmt_robot_state* s = states.take()) onState(*s);
  }
  void onUserCommandRaw(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    if (splitmpc::lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), user_msg) < 0) {
      if (++garbage <= 10) std::cerr << "splitmpc_coordinator: undecodable packet on " << channel << " dropped\n";
      return;
    }
    onUserCommand(rbuf, channel, &user_msg);
  }
  void onUserCommand(const lcm::ReceiveBuffer*, const std::string&, const splitmpc::lcmt_user_command* c) {
    if (!mpc) return;
    std::string why;
    if (mpc->applyUserCommand(*c, &why)) {
      ++user_commands;
      // One line per change of the command in force (a sender repeats its command), with the
      // simulated time of the last state answered.
      if (user_commands == 1 || !sameCommand(*c, last_taken)) {
        std::cout << "splitmpc_coordinator: user command taken after state seq " << last_seq << " (sim time "
                  << last_sim_time << " s): velocity " << c->base_velocity[0] << ", " << c->base_velocity[1]
                  << " m/s, yaw rate " << c->yaw_rate << " rad/s, base height " << c->base_height << " m, gait '"
                  << c->gait << "'";
        if (c->has_ee_target)
          std::cout << ", end-effector target " << c->ee_target[0] << ", " << c->ee_target[1] << ", " << c->ee_target[2] << " m";
        std::cout << std::endl;
      }
      last_taken = *c;
    } else if (++user_refused <= 10) {
      std::cerr << "splitmpc_coordinator: user command refused: " << why << "\n";
    }
  }
  void onState(const splitmpc::lcmt_robot_state& state) {
    if (!failure.empty() || splitmpc::app::stopRequested()) return;
    if (state.seq <= last_seq) {  // the lockstep simulator repeats an unanswered state
      ++repeated;
      return;
    }
    // A real-time simulator publishes faster than the control period: the controller runs once per
    // period, on the first state of the next one (the slack covers the rounding of simulated time).
    if (last_seq >= 0 && state.sim_time < last_sim_time + period - kPeriodSlack) {
      ++early;
      return;
    }
    std::string why;
    splitmpc::coordinator::StateCheck check;
    try {
      check = mpc ? mpc->answer(state, nowUs(), &why) : stand->answer(state, nowUs(), &why);
    } catch (const std::exception& e) {
      failure = e.what();
      return;
    }
    if (check != splitmpc::coordinator::StateCheck::kOk) {
      ++refused;
      if (refused <= 10) std::cerr << "splitmpc_coordinator: state seq " << state.seq << " refused: " << why << "\n";
      return;
    }
    last_seq = state.seq;
    last_sim_time = state.sim_time;
    lcm.publish(splitmpc::lcmtypes::kJointCommandChannel, mpc ? &mpc->command() : &stand->command());
    if (mpc) lcm.publish(splitmpc::lcmtypes::kTelemetryChannel, &mpc->telemetry());
    ++answered;
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::string robot_name = "quadruped", mode = "distributed", url = splitmpc::lcmtypes::kDefaultUdpmUrl;
  std::string partition, gait, gait_config = splitmpc::gait::defaultGaitSettingsPath(), cores_text, run_id = "coord_" + std::to_string(::getpid()), log_dir;
  splitmpc::runtime::RunConfig config;
  config.ocp_yaml = splitmpc::ocp::defaultOcpSettingsPath();
  config.admm_yaml = splitmpc::admm::defaultAdmmSettingsPath();
  splitmpc::coordinator::StandSettings stand;
  splitmpc::coordinator::MpcSettings mpc_settings;
  bool kp_set = false, kd_set = false;
  std::optional<Eigen::Vector2d> velocity;
  std::optional<double> yaw_rate;
  std::string ee_task, maneuver;
  double kp = 0, kd = 0, duration = 0.0, period = 0.02;
  double solver_timeout_ms = static_cast<double>(splitmpc::runtime::RuntimeOptions{}.hung_timeout.count());
  std::string summary_path, cycle_csv, joint_csv;
  std::size_t record_cycles = 30000;
  try {
    const bool go = splitmpc::app::forEachOption(argc, argv, kUsage, [&](const std::string& a, const std::string& v) {
      if (a == "--robot") robot_name = v;
      else if (a == "--mode") mode = v;
      else if (a == "--partition") partition = v;
      else if (a == "--gait") gait = v;
      else if (a == "--gait-config") gait_config = v;
      else if (a == "--velocity") {
        const auto comma = v.find(',');
        if (comma == std::string::npos) throw splitmpc::ConfigError("--velocity: '" + v + "' (expected VX,VY in m/s)");
        // Range: the gait settings' limits (validateGaitSettings below).
        velocity = {number(a, v.substr(0, comma), -kAny, kAny), number(a, v.substr(comma + 1), -kAny, kAny)};
      } else if (a == "--yaw-rate") yaw_rate = number(a, v, -kAny, kAny);
      else if (a == "--ee-task") ee_task = v;
      else if (a == "--maneuver") maneuver = v;
      else if (a == "--ocp") config.ocp_yaml = v;
      else if (a == "--admm") config.admm_yaml = v;
      else if (a == "--nodes") config.nodes = static_cast<int>(number(a, v, 1, 1000));
      else if (a == "--admm-iterations") {
        const double n = number(a, v, 1, 20);
        if (n != std::floor(n)) throw splitmpc::ConfigError(a + ": '" + v + "' (expected an integer in [1, 20])");
        mpc_settings.admm_iterations = static_cast<int>(n);
      }
      else if (a == "--cores") cores_text = v;
      else if (a == "--run-id") run_id = v;
      else if (a == "--log-dir") log_dir = v;
      else if (a == "--kp") kp = number(a, v, 0, 1e4), kp_set = true;
      else if (a == "--kd") kd = number(a, v, 0, 1e3), kd_set = true;
      else if (a == "--duration") duration = number(a, v, 0, 1e7);
      else if (a == "--summary") summary_path = v;
      else if (a == "--cycle-csv") cycle_csv = v;
      else if (a == "--joint-csv") joint_csv = v;
      else if (a == "--record-cycles") record_cycles = static_cast<std::size_t>(number(a, v, 1, 1e7));
      else if (a == "--period") period = number(a, v, 1e-3, 10);
      else if (a == "--solver-timeout") solver_timeout_ms = number(a, v, 10, 1e6);
      else if (a == "--lcm-url") url = v;
      else throw splitmpc::ConfigError(a + ": unknown option");
    });
    if (!go) return 0;
    if (mode != "stand" && mode != "distributed" && mode != "centralized")
      throw splitmpc::ConfigError("--mode: '" + mode + "' (expected distributed, centralized or stand)");
    if (mode != "stand") {
      mpc_settings.gait = splitmpc::gait::loadGaitSettings(gait_config);
      if (!gait.empty()) mpc_settings.gait.gait = gait;
      if (velocity) mpc_settings.gait.velocity = *velocity;
      if (yaw_rate) mpc_settings.gait.yaw_rate = *yaw_rate;
      if (!ee_task.empty()) mpc_settings.gait.ee_task = ee_task;
      mpc_settings.gait.source = gait_config + " with the command line";
      splitmpc::gait::validateGaitSettings(mpc_settings.gait);
      // A name from config/maneuvers/, or a path to a maneuver YAML (anything with a '/').
      if (!maneuver.empty())
        mpc_settings.maneuver = splitmpc::gait::loadManeuverSettings(
            maneuver.find('/') == std::string::npos ? splitmpc::gait::maneuverPath(maneuver) : maneuver);
    }
    mpc_settings.mode = mode;
    mpc_settings.period = period;
    if (kp_set) stand.kp = mpc_settings.kp = kp;
    if (kd_set) stand.kd = mpc_settings.kd = kd;
    splitmpc::lcmtypes::requireSafeLcmUrl(url);
    splitmpc::ipc::segmentName(run_id);  // validates the run id
  } catch (const std::exception& e) {
    std::cerr << "splitmpc_coordinator: " << e.what() << "\n" << kUsage;
    return 2;
  }

  // SIGINT, SIGTERM and SIGHUP end the run; the segment is removed in the handler already.
  splitmpc::app::stopOnSignals(&splitmpc::ipc::removeOwnedSegmentsFromSignal);

  std::unique_ptr<splitmpc::runtime::ProcessRuntime> rt;
  std::unique_ptr<splitmpc::runtime::CpuLatencyRequest> latency;
  int code = 0;
  try {
    // A name from config/robots/, or a path to a robot YAML (anything with a '/').
    config.robot_yaml = robot_name.find('/') == std::string::npos ? splitmpc::model::robotYamlPath(robot_name) : robot_name;
    const auto robot = splitmpc::model::loadRobotDescription(config.robot_yaml);
    std::unique_ptr<splitmpc::coordinator::StandController> stand_controller;
    std::unique_ptr<splitmpc::admm::AdmmDriver> driver;
    std::unique_ptr<splitmpc::coordinator::MpcController> mpc;
    if (mode == "stand") {
      stand_controller = std::make_unique<splitmpc::coordinator::StandController>(robot, stand);
    } else {
      if (mode == "distributed") {
        if (partition.empty()) {
          partition = splitmpc::ocp::partitionPath(robot_name + "_front_hind_arm");
          if (!fileExists(partition)) partition = splitmpc::ocp::partitionPath(robot_name + "_front_hind");
          if (!fileExists(partition)) partition = "auto";
        }
        splitmpc::runtime::setPartition(config, partition);
        partition = splitmpc::runtime::partitionArgument(config);
      }
      const splitmpc::runtime::Run run = splitmpc::runtime::loadRun(config);
      splitmpc::runtime::RuntimeOptions opt;
      opt.run_id = run_id;
      opt.log_dir = log_dir;
      if (!cores_text.empty()) opt.cores = splitmpc::runtime::parseCores(cores_text, "--cores");
      // Idle CPUs poll instead of halting while the MPC runs: a solver waiting for its next
      // request, or the simulator for its next step, resumes at once (runtime/cpu_latency.hpp).
      latency = std::make_unique<splitmpc::runtime::CpuLatencyRequest>(0);
      if (latency->held())
        std::cout << "splitmpc_coordinator: CPU wake-up latency bound 0 us while the MPC runs ("
                  << splitmpc::runtime::CpuLatencyRequest::kDevice << ")\n";
      else
        std::cout << "splitmpc_coordinator: no CPU wake-up latency bound (" << latency->error()
                  << "): idle CPUs may halt between cycles, which lengthens real-time cycles\n";
      rt = std::make_unique<splitmpc::runtime::ProcessRuntime>(run, opt);
      driver = std::make_unique<splitmpc::admm::AdmmDriver>(run.robot, run.partition, run.ocp, run.admm,
                                                            rt->transportFactory());
      std::cout << "splitmpc_coordinator: robot " << robot.name << ", mode " << mode << ", "
                << (mode == "centralized" ? std::string("one solver process") : "partition " + partition) << ", N "
                << run.ocp.nodes << ", " << mpc_settings.admm_iterations << " ADMM iteration(s) x "
                << driver->ipoptIterations() << " Ipopt iterations per cycle, segment /dev/shm/" << rt->link().segment().name() << "\n";
      if (mpc_settings.maneuver) {
        double length = 0.0;
        for (const auto& ph : mpc_settings.maneuver->phases) length += ph.duration;
        std::cout << "splitmpc_coordinator: maneuver " << mpc_settings.maneuver->name << " (" << mpc_settings.maneuver->source
                  << ", " << mpc_settings.maneuver->phases.size() << " phases, " << length
                  << " s) replaces the gait's references; a USER_COMMAND is refused while it runs\n";
      }
      if (mode == "distributed")
        std::cout << "splitmpc_coordinator: partition "
                  << (config.partition_rule.empty() ? config.partition_yaml
                                                    : "derived from the kinematic tree by rule " + config.partition_rule)
                  << ":\n" << splitmpc::ocp::describePartition(run.robot, run.partition);
      for (int i = 0; i < driver->size(); ++i)
        std::cout << "  solver " << driver->problem(i).subsystem.name << ": pid " << rt->processes().pids()[static_cast<std::size_t>(i)]
                  << ", core " << rt->processes().cores()[static_cast<std::size_t>(i)] << "\n";
      mpc = std::make_unique<splitmpc::coordinator::MpcController>(*driver, robot, mpc_settings);
      if (!cycle_csv.empty() || !joint_csv.empty()) mpc->recordCycles(record_cycles);
      const auto t0 = std::chrono::steady_clock::now();
      mpc->start(robot.nominalConfiguration(), Eigen::VectorXd::Zero(robot.nv()), 0.0);
      // From now on a solver that does not answer within solver_timeout is taken for hung; a dead
      // or hung solver is replaced and its subsystem re-solved (MpcController::setRecovery).
      rt->transport().setTimeout(std::chrono::milliseconds(static_cast<long>(solver_timeout_ms)));
      splitmpc::runtime::ProcessRuntime* runtime = rt.get();
      splitmpc::coordinator::MpcController* controller = mpc.get();
      splitmpc::admm::AdmmDriver* drv = driver.get();
      mpc->setRecovery([runtime, controller, drv](int i) {
        std::cerr << "splitmpc_coordinator: " << controller->lastSolverFailure() << "; restarting it\n";
        const double took = runtime->restartSolver(i);
        std::cerr << "splitmpc_coordinator: solver of " << drv->problem(i).subsystem.name << " restarted (pid "
                  << runtime->processes().pids()[static_cast<std::size_t>(i)] << ") in " << took << " s\n";
      });
      std::cout << "splitmpc_coordinator: start-up (cold solves + " << mpc->startupIterations()
                << " ADMM iterations" << (mpc->startupConverged() ? " with local solves to convergence" : "")
                << ", ||r|| " << mpc->startupResidual() << ") took "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
    }
    lcm::LCM lcm(url);
    if (!lcm.good()) throw std::runtime_error("cannot open LCM at " + url);
    Loop loop{stand_controller.get(), mpc.get(), lcm, period};
    lcm.subscribe(splitmpc::lcmtypes::kRobotStateChannel, &Loop::onStateRaw, &loop);
    lcm.subscribe(splitmpc::lcmtypes::kUserCommandChannel, &Loop::onUserCommandRaw, &loop);
    std::cout << "splitmpc_coordinator: ready, robot " << robot.name << ", mode " << mode << ", listening on "
              << splitmpc::lcmtypes::kRobotStateChannel << std::endl;
    const auto start = std::chrono::steady_clock::now();
    while (!splitmpc::app::stopRequested() && loop.failure.empty()) {
      // Wait for a message, take every one that is queued, then answer the newest state.
      splitmpc::lcmtypes::handleQueued(lcm, 100);
      loop.answerPending();
      if (duration > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(duration)) break;
    }
    if (!loop.failure.empty() && !splitmpc::app::stopRequested()) {
      std::cerr << "splitmpc_coordinator: " << loop.failure << "\n";
      code = 1;
    }
    std::cout << "splitmpc_coordinator: " << loop.states.received() << " states received, " << loop.answered
              << " commands sent, " << loop.refused << " states refused, " << loop.repeated << " repeats ignored, "
              << loop.states.superseded() << " superseded by a newer one before their turn, " << loop.early
              << " before their control period, "
              << loop.user_commands << " user commands taken, " << loop.user_refused << " refused, " << loop.garbage
              << " undecodable packets dropped\n";
    if (mpc && !mpc->cycleSeconds().empty()) {
      double mean = 0.0;
      for (double r : mpc->residuals()) mean += r / static_cast<double>(mpc->residuals().size());
      const long misses = static_cast<long>(mpc->telemetry().deadline_misses);
      if (!summary_path.empty()) {
        std::ofstream f(summary_path);
        f << std::setprecision(6) << "{\n  \"robot\": \"" << robot.name << "\",\n  \"mode\": \"" << mode << "\",\n"
          << "  \"partition\": \"" << (splitmpc::runtime::partitionArgument(config).empty() ? std::string("centralized") : splitmpc::runtime::partitionArgument(config))
          << "\",\n";
        // A maneuver's references replace the gait's from the start: no gait or velocity command.
        if (mpc_settings.maneuver)
          f << "  \"maneuver\": \"" << mpc_settings.maneuver->name << "\",\n  \"gait\": null,\n  \"commanded_velocity\": null,\n"
            << "  \"commanded_lateral_velocity\": null";
        else
          f << "  \"maneuver\": null,\n  \"gait\": \"" << mpc_settings.gait.gait << "\",\n  \"commanded_velocity\": "
            << mpc_settings.gait.velocity[0] << ",\n  \"commanded_lateral_velocity\": " << mpc_settings.gait.velocity[1];
        f << ",\n  \"cycles\": " << mpc->cycleSeconds().size() << ",\n  \"cycle_p50_ms\": "
          << 1e3 * percentile(mpc->cycleSeconds(), 0.5) << ",\n  \"cycle_p90_ms\": "
          << 1e3 * percentile(mpc->cycleSeconds(), 0.9) << ",\n  \"cycle_p99_ms\": "
          << 1e3 * percentile(mpc->cycleSeconds(), 0.99) << ",\n  \"cycle_max_ms\": "
          << 1e3 * percentile(mpc->cycleSeconds(), 1.0) << ",\n  \"deadline_misses\": " << misses
          << ",\n  \"period_s\": " << period << ",\n  \"admm_iterations_per_cycle\": " << mpc_settings.admm_iterations
          << ",\n  \"residual_mean\": " << mean << ",\n  \"residual_worst\": "
          << *std::max_element(mpc->residuals().begin(), mpc->residuals().end()) << ",\n  \"rejected_solves\": "
          << mpc->rejectedSolves() << ",\n  \"fallback_cycles\": " << mpc->fallbackCycles()
          << ",\n  \"safe_stand_cycles\": " << mpc->safeStandCycles()
          << ",\n  \"solver_restarts\": " << mpc->solverRestarts()
          << ",\n  \"startup_admm_iterations\": " << mpc->startupIterations()
          << ",\n  \"ee_rms_error_m\": "
          << (mpc->endEffectorRmsError() >= 0.0 ? std::to_string(mpc->endEffectorRmsError()) : std::string("null"))
          << "\n}\n";
        if (!f) std::cerr << "splitmpc_coordinator: cannot write the summary to " << summary_path << "\n";
      }
      const auto writeCsv = [&](const std::string& path, bool cycles) {
        if (path.empty()) return;
        std::ofstream f(path);
        if (cycles) mpc->writeCycleCsv(f);
        else mpc->writeJointCsv(f);
        if (!f) std::cerr << "splitmpc_coordinator: cannot write " << path << "\n";
        else if (mpc->unrecordedCycles() > 0)
          std::cerr << "splitmpc_coordinator: " << path << ": the last " << mpc->unrecordedCycles()
                    << " cycles are not recorded (--record-cycles " << record_cycles << ")\n";
      };
      writeCsv(cycle_csv, true);
      writeCsv(joint_csv, false);
      std::cout << std::setprecision(3) << "splitmpc_coordinator: " << mpc->cycleSeconds().size()
                << " MPC cycles, cycle p50 " << 1e3 * percentile(mpc->cycleSeconds(), 0.5) << " ms, p99 "
                << 1e3 * percentile(mpc->cycleSeconds(), 0.99) << " ms, mean ||r|| " << mean << ", worst "
                << *std::max_element(mpc->residuals().begin(), mpc->residuals().end()) << ", rejected local solves "
                << mpc->rejectedSolves() << ", fallback cycles " << mpc->fallbackCycles() << ", safe-stand cycles "
                << mpc->safeStandCycles() << ", solver restarts " << mpc->solverRestarts() << ", " << misses
                << " cycles over the " << 1e3 * period << " ms period";
      if (mpc->endEffectorRmsError() >= 0.0) std::cout << ", end-effector RMS error " << mpc->endEffectorRmsError() << " m";
      std::cout << "\n";
    }
  } catch (const splitmpc::ConfigError& e) {
    std::cerr << "splitmpc_coordinator: " << e.what() << "\n";
    code = 2;
  } catch (const std::exception& e) {
    if (!splitmpc::app::stopRequested()) {
      std::cerr << "splitmpc_coordinator: " << e.what() << "\n";
      code = 1;
    }
  }
  if (rt) {
    const int signalled = rt->shutdown();
    std::cout << "splitmpc_coordinator: solver processes ended" << (signalled ? " (" + std::to_string(signalled) + " had to be signalled)" : "")
              << ", segment removed\n";
  }
  return code;
}
