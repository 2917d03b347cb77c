// splitmpc_simulator: the MuJoCo simulator process (see simulator/simulator.hpp). Thin main:
// command line, config, LCM, signals; the logic lives in the splitmpc_simulator library.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "lcmtypes/lcm_network.hpp"
#include "model/config_error.hpp"
#include "lcmtypes/decode_checked.hpp"
#include "simulator/render.hpp"
#include "splitmpc/lcmt_mpc_telemetry.hpp"
#include "splitmpc/lcmt_user_command.hpp"
#include "simulator/simulator.hpp"

namespace {

splitmpc::simulator::Simulator* g_simulator = nullptr;

void onSignal(int) {
  if (g_simulator) g_simulator->requestStop();
}

void onMujocoError(const char* msg) {
  std::fprintf(stderr, "splitmpc_simulator: MuJoCo error: %s\n", msg);
  std::_Exit(3);
}

/// The viewer's caption: the robot, the controller's mode (MPC_TELEMETRY) and the command in force
/// (USER_COMMAND, else the --caption text), formatted into fixed buffers as messages arrive.
struct Caption {
  splitmpc::simulator::Renderer* renderer = nullptr;
  char robot[64] = "", mode[48] = "no MPC telemetry (stand mode, or not yet)", command[160] = "", text[384] = "";
  splitmpc::lcmt_mpc_telemetry telemetry;  // decoded in place
  splitmpc::lcmt_user_command user;
  void show() {
    std::snprintf(text, sizeof text, "%s, %s\ncommand: %s", robot, mode, command);
    renderer->setCaption(text);
  }
  void onTelemetry(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (splitmpc::lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), telemetry) < 0) return;
    char next[48];
    std::snprintf(next, sizeof next, "mode %s", telemetry.mode.c_str());
    if (std::strcmp(next, mode) == 0) return;
    std::snprintf(mode, sizeof mode, "%s", next);
    show();
  }
  void onUserCommand(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (splitmpc::lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), user) < 0) return;
    std::snprintf(command, sizeof command, "%s, forward %.2f m/s, lateral %.2f m/s, yaw rate %.2f rad/s%s",
                  user.gait.c_str(), user.base_velocity[0], user.base_velocity[1], user.yaw_rate,
                  user.has_ee_target ? ", end-effector target (green)" : "");
    show();
    renderer->setTarget(user.has_ee_target, user.ee_target);
  }
};

const char* kUsage =
    "usage: splitmpc_simulator [options]\n"
    "  --robot NAME        robot config/robots/NAME.yaml (default quadruped)\n"
    "  --robot-yaml FILE   robot YAML file (instead of --robot)\n"
    "  --config FILE       simulator settings (default config/simulator.yaml)\n"
    "  --duration S        simulated seconds (default: the config's duration; 0 = until Ctrl-C)\n"
    "  --seed N            push generator seed (default: the config's seed)\n"
    "  --no-push           no disturbance pushes\n"
    "  --clock MODE        lockstep | realtime (default: the config's clock)\n"
    "  --state-rate HZ     realtime clock: states published per second (default: the config's\n"
    "                      state_publish_rate; 50 = one state per MPC period)\n"
    "  --viewer            open a MuJoCo window (GLFW; needs a display); paces the run to real time\n"
    "  --record DIR        write rendered frames DIR/frame_NNNNNN.png (headless: xvfb-run -a ...)\n"
    "  --fps F             frames per simulated second for --viewer/--record (default 30)\n"
    "  --caption TEXT      --viewer/--record: the command shown until a USER_COMMAND arrives (the\n"
    "                      caption also shows the robot and the MPC_TELEMETRY mode)\n"
    "  --fall-tilt RAD     a |roll| or |pitch| beyond it counts as a fall (default: the config's, 0.5)\n"
    "  --hold-pitch RAD    the summary's pitch_hold_s: the longest time at least this nose-up (default:\n"
    "                      the config's, 0 = not counted); scripts/demo --maneuver passes both from the\n"
    "                      maneuver's file\n"
    "  --summary FILE      also write the closing summary as JSON (fell, mean_velocity, ...)\n"
    "  --lcm-url URL       LCM URL (default: the config's lcm_url, udpm://239.255.76.67:7667?ttl=0;\n"
    "                      udpm:// only inside a private network namespace, see scripts/netns-run)\n";

}  // namespace

int main(int argc, char** argv) {
  std::string robot_yaml = std::string(SPLITMPC_CONFIG_DIR) + "/robots/quadruped.yaml";
  std::string config_path = std::string(SPLITMPC_CONFIG_DIR) + "/simulator.yaml";
  double duration = -1.0;
  long long seed = -1;
  bool no_push = false;
  std::string lcm_url, clock, record_dir, summary_path, caption_text = "as the coordinator was started";
  bool viewer = false;
  double fps = 30.0;
  std::optional<double> state_rate, fall_tilt, hold_pitch;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "splitmpc_simulator: " << a << " needs a value\n" << kUsage;
        std::exit(1);
      }
      return argv[++i];
    };
    try {
      if (a == "--robot") robot_yaml = std::string(SPLITMPC_CONFIG_DIR) + "/robots/" + value() + ".yaml";
      else if (a == "--robot-yaml") robot_yaml = value();
      else if (a == "--config") config_path = value();
      else if (a == "--duration") duration = std::stod(value());
      else if (a == "--seed") seed = std::stoll(value());
      else if (a == "--no-push") no_push = true;
      else if (a == "--clock") clock = value();
      else if (a == "--state-rate") state_rate = std::stod(value());
      else if (a == "--lcm-url") lcm_url = value();
      else if (a == "--viewer") viewer = true;
      else if (a == "--record") record_dir = value();
      else if (a == "--fps") fps = std::stod(value());
      else if (a == "--caption") caption_text = value();
      else if (a == "--summary") summary_path = value();
      else if (a == "--fall-tilt") fall_tilt = std::stod(value());
      else if (a == "--hold-pitch") hold_pitch = std::stod(value());
      else if (a == "--help" || a == "-h") {
        std::cout << kUsage;
        return 0;
      } else {
        std::cerr << "splitmpc_simulator: unknown option '" << a << "'\n" << kUsage;
        return 1;
      }
    } catch (const std::logic_error&) {
      std::cerr << "splitmpc_simulator: " << a << ": '" << argv[i] << "' is not a number\n";
      return 1;
    }
  }
  mju_user_error = onMujocoError;
  try {
    const auto robot = splitmpc::model::loadRobotDescription(robot_yaml);
    auto config = splitmpc::simulator::loadSimulatorConfig(config_path);
    // Values given on the command line replace the file's; an error then names both.
    std::string given;
    auto take = [&given](const char* option) { given += std::string(given.empty() ? "" : ", ") + option; };
    if (duration >= 0.0) {
      config.duration = duration;
      take("--duration");
    }
    if (seed >= 0) {
      config.seed = static_cast<std::uint64_t>(seed);
      take("--seed");
    }
    if (no_push) config.push.enabled = false;
    if (!lcm_url.empty()) {
      config.lcm_url = lcm_url;
      take("--lcm-url");
    }
    if (state_rate) {
      config.state_publish_rate = *state_rate;
      take("--state-rate");
    }
    if (fall_tilt) {
      config.fall_tilt = *fall_tilt;
      take("--fall-tilt");
    }
    if (hold_pitch) {
      config.hold_pitch = *hold_pitch;
      take("--hold-pitch");
    }
    if (clock == "lockstep") config.clock = splitmpc::simulator::ClockMode::Lockstep;
    else if (clock == "realtime") config.clock = splitmpc::simulator::ClockMode::Realtime;
    else if (!clock.empty()) throw splitmpc::ConfigError("--clock: '" + clock + "' (expected lockstep or realtime)");
    splitmpc::simulator::validateSimulatorConfig(config, given.empty() ? config_path : config_path + " with the command line's " + given);
    splitmpc::lcmtypes::requireSafeLcmUrl(config.lcm_url);

    lcm::LCM lcm(config.lcm_url);
    splitmpc::simulator::Simulator sim(robot, config, lcm, &std::cout);
    g_simulator = &sim;
    std::unique_ptr<splitmpc::simulator::Renderer> renderer;
    Caption caption;  // subscribed below; LCM is handled only inside sim.run()
    if (viewer || !record_dir.empty()) {
      if (!(fps > 0.0)) throw splitmpc::ConfigError("--fps: " + std::to_string(fps) + " (expected > 0)");
      splitmpc::simulator::RenderOptions ro;
      ro.window = viewer;
      ro.record_dir = record_dir;
      ro.fps = fps;
      ro.trail_sites = sim.map().end_effector_site;
      renderer = std::make_unique<splitmpc::simulator::Renderer>(sim.mujocoModel(), ro);
      caption.renderer = renderer.get();
      std::snprintf(caption.robot, sizeof caption.robot, "%s", robot.name.c_str());
      std::snprintf(caption.command, sizeof caption.command, "%s", caption_text.c_str());
      caption.show();
      lcm.subscribe(splitmpc::lcmtypes::kTelemetryChannel, &Caption::onTelemetry, &caption);
      lcm.subscribe(splitmpc::lcmtypes::kUserCommandChannel, &Caption::onUserCommand, &caption);
      const auto wall0 = std::chrono::steady_clock::now();
      const double sim0 = sim.simTime();
      sim.setFrameHook(
          [&, viewer, wall0, sim0](const mjModel& m, mjData& d) {
            if (viewer)  // a window shows the motion at real speed, whatever the clock
              std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(d.time - sim0));
            return renderer->frame(m, d);
          },
          1.0 / fps);
    }
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::cout << "splitmpc_simulator: robot " << robot.name << " (" << robot_yaml << "), "
              << (config.clock == splitmpc::simulator::ClockMode::Lockstep ? "lockstep" : "realtime") << " clock, "
              << config.physics_rate << " Hz physics, control period " << config.control_period << " s, LCM "
              << config.lcm_url << " (state " << config.state_channel << ", command " << config.command_channel
              << ")" << std::endl;
    const auto result = sim.run(config.duration);
    g_simulator = nullptr;
    if (result.exitCode() != 0) std::cerr << "splitmpc_simulator: " << result.message << "\n";
    std::cout << sim.summary();
    if (renderer && !record_dir.empty())
      std::cout << " Recorded " << renderer->framesWritten() << " frames (" << fps << " per simulated second) in "
                << record_dir << ".";
    std::cout << std::endl;
    if (!summary_path.empty()) {
      std::ofstream f(summary_path);
      f << sim.summaryJson();
      if (!f) std::cerr << "splitmpc_simulator: cannot write the summary to " << summary_path << "\n";
    }
    return result.exitCode();
  } catch (const std::exception& e) {
    std::cerr << "splitmpc_simulator: " << e.what() << "\n";
    return 1;
  }
}
