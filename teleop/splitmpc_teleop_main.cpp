// splitmpc_teleop: the keyboard controller. Reads keys from its terminal (raw mode), sends the
// operator's command (lcmt_user_command on USER_COMMAND) on every change and publish_rate times a
// second, and shows on one refreshed screen the command, the robot's measured motion
// (ROBOT_STATE) and the coordinator's telemetry (MPC_TELEMETRY). Thin main: command line,
// terminal, LCM, signals; keys, command and screen live in the splitmpc_teleop_core library.
// q, Ctrl-C (a byte in raw mode), SIGINT, SIGTERM or SIGHUP: sends a stop command (velocity and yaw
// rate 0, the rest unchanged), restores the terminal and exits 0.
#include <lcm/lcm-cpp.hpp>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>

#include "app/program.hpp"
#include "gait/gait.hpp"
#include "lcmtypes/decode_checked.hpp"
#include "lcmtypes/lcm_network.hpp"
#include "model/config_error.hpp"
#include "model/robot_description.hpp"
#include "teleop/command.hpp"
#include "teleop/keys.hpp"
#include "teleop/screen.hpp"

namespace {


const char* kUsage =
    "usage: splitmpc_teleop [options]   (in a terminal; scripts/teleop starts it beside scripts/demo)\n"
    "  --robot NAME|PATH     robot config/robots/NAME.yaml or a robot YAML path (default quadruped):\n"
    "                        its nominal height and end-effector\n"
    "  --gait-config FILE    the coordinator's gait settings: limits and initial command (default\n"
    "                        config/gait.yaml; give the coordinator's --gait-config if it has one)\n"
    "  --gait GAIT           initial gait: trot, pace, crawl or stand (default: the gait config's)\n"
    "  --config FILE         key steps and rates (default config/teleop.yaml)\n"
    "  --lcm-url URL         default udpm://239.255.76.67:7667?ttl=0 (only inside scripts/netns-run)\n"
    "Exit codes: 0 left by q, Ctrl-C or a signal; 1 failure (no terminal, LCM); 2 bad command line\n"
    "or config.\n";

/// Raw mode on the terminal while alive (no echo, no line buffering, no signals from keys; output
/// processing kept), the alternate screen with the cursor hidden; restores both when destroyed.
class RawTerminal {
 public:
  explicit RawTerminal(int fd) : fd_(fd) {
    if (::tcgetattr(fd_, &saved_) != 0) throw std::runtime_error("stdin is not a terminal (run splitmpc_teleop in one)");
    termios raw = saved_;
    raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO | ISIG | IEXTEN));
    raw.c_iflag &= static_cast<tcflag_t>(~(IXON | ICRNL | BRKINT | INPCK | ISTRIP));
    raw.c_cc[VMIN] = 1;
    raw.c_cc[VTIME] = 0;
    if (::tcsetattr(fd_, TCSANOW, &raw) != 0) throw std::runtime_error("cannot set the terminal to raw mode");
    write("\x1b[?1049h\x1b[?25l");
  }
  ~RawTerminal() {
    write("\x1b[?25h\x1b[?1049l");
    ::tcsetattr(fd_, TCSANOW, &saved_);
  }
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;
  /// Clears the screen and writes `text` from its top left.
  void draw(const std::string& text) { write("\x1b[H\x1b[2J" + text); }

 private:
  static void write(const std::string& s) {
    std::fwrite(s.data(), 1, s.size(), stdout);
    std::fflush(stdout);
  }
  int fd_;
  termios saved_{};
};

int64_t nowUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Receiver {
  splitmpc::teleop::TelemetrySummary telemetry;
  splitmpc::teleop::RobotView robot;
  splitmpc::lcmt_mpc_telemetry telemetry_msg;
  splitmpc::lcmt_robot_state state_msg;
  long undecodable = 0;
  void onTelemetry(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (splitmpc::lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), telemetry_msg) < 0) ++undecodable;
    else telemetry.add(telemetry_msg);
  }
  void onState(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (splitmpc::lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), state_msg) < 0) ++undecodable;
    else robot.set(state_msg);
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::string robot_name = "quadruped", gait_config = splitmpc::gait::defaultGaitSettingsPath();
  std::string teleop_config = splitmpc::teleop::defaultTeleopSettingsPath(), gait, url = splitmpc::lcmtypes::kDefaultUdpmUrl;
  splitmpc::gait::GaitSettings gait_settings;
  splitmpc::teleop::TeleopSettings settings;
  splitmpc::model::RobotDescription robot;
  try {
    const bool go = splitmpc::app::forEachOption(argc, argv, kUsage, [&](const std::string& a, const std::string& v) {
      if (a == "--robot") robot_name = v;
      else if (a == "--gait-config") gait_config = v;
      else if (a == "--gait") gait = v;
      else if (a == "--config") teleop_config = v;
      else if (a == "--lcm-url") url = v;
      else throw splitmpc::ConfigError(a + ": unknown option");
    });
    if (!go) return 0;
    gait_settings = splitmpc::gait::loadGaitSettings(gait_config);
    if (!gait.empty()) {
      gait_settings.gait = gait;
      gait_settings.source = gait_config + " with --gait";
      splitmpc::gait::validateGaitSettings(gait_settings);
    }
    settings = splitmpc::teleop::loadTeleopSettings(teleop_config);
    robot = splitmpc::model::loadRobotDescription(
        robot_name.find('/') == std::string::npos ? splitmpc::model::robotYamlPath(robot_name) : robot_name);
    splitmpc::lcmtypes::requireSafeLcmUrl(url);
  } catch (const std::exception& e) {
    std::cerr << "splitmpc_teleop: " << e.what() << "\n" << kUsage;
    return 2;
  }

  splitmpc::app::stopOnSignals();

  long sent = 0;
  splitmpc::lcmt_user_command last{};
  try {
    const splitmpc::teleop::RobotNominal nominal = splitmpc::teleop::robotNominal(robot);
    splitmpc::teleop::OperatorCommand command(gait_settings, settings, nominal.base_height, nominal.ee_offset);
    lcm::LCM lcm(url);
    if (!lcm.good()) throw std::runtime_error("cannot open LCM at " + url);
    Receiver rx;
    lcm.subscribe(splitmpc::lcmtypes::kTelemetryChannel, &Receiver::onTelemetry, &rx);
    lcm.subscribe(splitmpc::lcmtypes::kRobotStateChannel, &Receiver::onState, &rx);
    auto publish = [&] {
      last = command.message(nowUs(), rx.robot.received ? &rx.robot.base : nullptr);
      lcm.publish(splitmpc::lcmtypes::kUserCommandChannel, &last);
      ++sent;
    };
    const auto publish_period = std::chrono::duration<double>(1.0 / settings.publish_rate);
    const auto refresh_period = std::chrono::duration<double>(1.0 / settings.refresh_rate);
    {
      RawTerminal terminal(STDIN_FILENO);
      splitmpc::teleop::KeyDecoder decoder;
      auto next_publish = std::chrono::steady_clock::now(), next_refresh = next_publish;
      bool quit = false;
      while (!quit && !splitmpc::app::stopRequested()) {
        const auto now = std::chrono::steady_clock::now();
        const auto wait = std::min(next_publish, next_refresh) - now;
        const int timeout_ms = std::max(0, static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(wait).count()));
        pollfd fds[2] = {{STDIN_FILENO, POLLIN, 0}, {lcm.getFileno(), POLLIN, 0}};
        const int n = ::poll(fds, 2, timeout_ms);
        if (n < 0 && errno != EINTR) throw std::runtime_error("poll failed");
        bool changed = false;
        if (n > 0 && (fds[0].revents & (POLLIN | POLLHUP | POLLERR))) {
          unsigned char buf[64];
          const ssize_t got = ::read(STDIN_FILENO, buf, sizeof buf);
          if (got <= 0) quit = true;  // the terminal is gone
          for (ssize_t k = 0; k < got; ++k) {
            const splitmpc::teleop::Key key = decoder.feed(buf[k]);
            if (key == splitmpc::teleop::Key::kQuit) quit = true;
            else changed = command.apply(key) || changed || key != splitmpc::teleop::Key::kNone;
          }
        }
        if (n > 0 && (fds[1].revents & POLLIN)) lcm.handleTimeout(0);
        const auto t = std::chrono::steady_clock::now();
        if (changed || t >= next_publish) {
          publish();
          next_publish = t + std::chrono::duration_cast<std::chrono::steady_clock::duration>(publish_period);
        }
        if (changed || t >= next_refresh) {
          terminal.draw(splitmpc::teleop::renderScreen(robot.name, command, rx.robot, rx.telemetry, sent));
          next_refresh = t + std::chrono::duration_cast<std::chrono::steady_clock::duration>(refresh_period);
        }
      }
      command.apply(splitmpc::teleop::Key::kStop);
      publish();
    }
    std::cout << "splitmpc_teleop: " << sent << " commands sent; the last (a stop): velocity " << last.base_velocity[0]
              << ", " << last.base_velocity[1] << " m/s, yaw rate " << last.yaw_rate << " rad/s, gait " << last.gait
              << "; " << rx.telemetry.cycles << " telemetry messages received (" << rx.telemetry.fallback_cycles
              << " fallback, " << rx.telemetry.safe_stand_cycles << " safe-stand cycles)";
    if (rx.undecodable > 0) std::cout << ", " << rx.undecodable << " undecodable packets dropped";
    std::cout << std::endl;
  } catch (const splitmpc::ConfigError& e) {
    std::cerr << "splitmpc_teleop: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "splitmpc_teleop: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
