// splitmpc_coordinator: receives lcmt_robot_state, answers every state with an lcmt_joint_command.
// Thin main: command line, LCM, signals. Modes: `stand` (joint PD on the nominal posture,
// coordinator/stand_controller.hpp). The MPC modes (distributed, centralized) come with the
// closed-loop issue and are refused until then.
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <string>

#include "coordinator/stand_controller.hpp"
#include "lcmtypes/lcm_network.hpp"
#include "model/config_error.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

const char* kUsage =
    "usage: splitmpc_coordinator [options]\n"
    "  --robot NAME       robot config/robots/NAME.yaml (default quadruped)\n"
    "  --mode MODE        stand (joint PD on the nominal posture); distributed and centralized are\n"
    "                     not there yet\n"
    "  --kp X --kd X      stand gains, Nm/rad and Nm s/rad (default 80, 2)\n"
    "  --duration S       wall-clock seconds to run (default 0 = until SIGINT/SIGTERM)\n"
    "  --lcm-url URL      default udpm://239.255.76.67:7667?ttl=0 (only inside scripts/netns-run)\n";

int64_t nowUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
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

struct Loop {
  splitmpc::coordinator::StandController& controller;
  lcm::LCM& lcm;
  long received = 0, answered = 0, refused = 0;
  void onState(const lcm::ReceiveBuffer*, const std::string&, const splitmpc::lcmt_robot_state* state) {
    ++received;
    std::string why;
    if (controller.answer(*state, nowUs(), &why) != splitmpc::coordinator::StateCheck::kOk) {
      ++refused;
      if (refused <= 10) std::cerr << "splitmpc_coordinator: state seq " << state->seq << " refused: " << why << "\n";
      return;
    }
    lcm.publish(splitmpc::lcm_net::kJointCommandChannel, &controller.command());
    ++answered;
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::string robot_name = "quadruped", mode = "stand", url = splitmpc::lcm_net::kDefaultUdpmUrl;
  splitmpc::coordinator::StandSettings stand;
  double duration = 0.0;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "-h" || a == "--help") {
        std::cout << kUsage;
        return 0;
      }
      if (i + 1 >= argc) throw splitmpc::ConfigError(a + ": missing value");
      const std::string v = argv[++i];
      if (a == "--robot") robot_name = v;
      else if (a == "--mode") mode = v;
      else if (a == "--kp") stand.kp = number(a, v, 0, 1e4);
      else if (a == "--kd") stand.kd = number(a, v, 0, 1e3);
      else if (a == "--duration") duration = number(a, v, 0, 1e7);
      else if (a == "--lcm-url") url = v;
      else throw splitmpc::ConfigError(a + ": unknown option");
    }
    if (mode == "distributed" || mode == "centralized")
      throw splitmpc::ConfigError("--mode: '" + mode +
                                  "': the MPC modes are not there yet (closed-loop issue); available: stand");
    if (mode != "stand") throw splitmpc::ConfigError("--mode: '" + mode + "' (expected stand)");
    splitmpc::lcm_net::requireSafeLcmUrl(url);
  } catch (const std::exception& e) {
    std::cerr << "splitmpc_coordinator: " << e.what() << "\n" << kUsage;
    return 2;
  }

  try {
    const auto robot = splitmpc::model::loadRobotDescription(splitmpc::model::robotYamlPath(robot_name));
    splitmpc::coordinator::StandController controller(robot, stand);
    lcm::LCM lcm(url);
    if (!lcm.good()) {
      std::cerr << "splitmpc_coordinator: cannot open LCM at " << url << "\n";
      return 1;
    }
    Loop loop{controller, lcm};
    lcm.subscribe(splitmpc::lcm_net::kRobotStateChannel, &Loop::onState, &loop);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::cout << "splitmpc_coordinator: robot " << robot.name << ", mode " << mode << " (kp " << stand.kp
              << ", kd " << stand.kd << "), listening on " << splitmpc::lcm_net::kRobotStateChannel << "\n"
              << std::flush;
    const auto start = std::chrono::steady_clock::now();
    while (!g_stop) {
      lcm.handleTimeout(100);
      if (duration > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(duration)) break;
    }
    std::cout << "splitmpc_coordinator: " << loop.received << " states received, " << loop.answered
              << " commands sent, " << loop.refused << " states refused\n";
    return 0;
  } catch (const splitmpc::ConfigError& e) {
    std::cerr << "splitmpc_coordinator: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "splitmpc_coordinator: " << e.what() << "\n";
    return 1;
  }
}
