// The operator's side of the scripted session (test/teleop/session.sh): starts splitmpc_teleop on
// a pseudo-terminal (forkpty), types a fixed key sequence at fixed simulated times (the sim time of
// the last ROBOT_STATE, so that the keys land at the same point of the lockstep run whatever the
// machine's speed), records every USER_COMMAND message with that sim time, then quits with q.
//   splitmpc_test_teleop_session_driver OUT_DIR END_S TELEOP [TELEOP-ARGS...] -- T=KEYS...
// T: simulated seconds; KEYS: the bytes typed at once. Writes OUT_DIR/user_commands.csv (sim_time,
// vx, vy, yaw_rate, base_height, gait, has_ee_target, wall_time: steady-clock seconds since the
// driver started), OUT_DIR/keys.csv (sim_time, keys as typed),
// OUT_DIR/teleop_screen.txt (the last screen drawn) and OUT_DIR/teleop_transcript.bin (every byte
// the teleop wrote). Exit 0 when the session ran, the teleop left on q with exit code 0 and the
// terminal restored (canonical mode and echo back, the alternate screen left); 1 otherwise, saying
// why.
#include <lcm/lcm-cpp.hpp>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "lcmtypes/decode_checked.hpp"
#include "lcmtypes/lcm_network.hpp"

namespace {

struct Step {
  double t;          // s, simulated
  std::string keys;  // typed at once
};

struct Recorder {
  double sim_time = -1.0;  // s, of the last ROBOT_STATE; -1 before the first
  std::chrono::steady_clock::time_point last_state = std::chrono::steady_clock::now();
  const std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  std::ofstream commands;
  splitmpc::lcmt_robot_state state;
  splitmpc::lcmt_user_command command;
  long received = 0;
  void onState(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (splitmpc::lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), state) < 0) return;
    sim_time = state.sim_time;
    last_state = std::chrono::steady_clock::now();
  }
  void onCommand(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (splitmpc::lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), command) < 0) return;
    ++received;
    commands << sim_time << ',' << command.base_velocity[0] << ',' << command.base_velocity[1] << ','
             << command.yaw_rate << ',' << command.base_height << ',' << command.gait << ','
             << int(command.has_ee_target) << ','
             << std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() << '\n';
  }
};

int fail(const std::string& why) {
  std::cout << "session driver: FAILED: " << why << std::endl;
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::cerr << "usage: splitmpc_test_teleop_session_driver OUT_DIR END_S TELEOP [ARGS...] -- T=KEYS...\n";
    return 2;
  }
  const std::string out = argv[1];
  const double end_s = std::atof(argv[2]);
  std::vector<char*> teleop_argv;
  std::vector<Step> steps;
  int i = 3;
  for (; i < argc && std::string(argv[i]) != "--"; ++i) teleop_argv.push_back(argv[i]);
  teleop_argv.push_back(nullptr);
  for (++i; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq + 1 == a.size()) {
      std::cerr << "session driver: step '" << a << "' (expected T=KEYS)\n";
      return 2;
    }
    steps.push_back({std::atof(a.substr(0, eq).c_str()), a.substr(eq + 1)});
  }

  lcm::LCM lcm(splitmpc::lcmtypes::kDefaultUdpmUrl);
  if (!lcm.good()) return fail("cannot open LCM");
  Recorder rec;
  rec.commands.open(out + "/user_commands.csv");
  rec.commands << "sim_time,vx,vy,yaw_rate,base_height,gait,has_ee_target,wall_time\n";
  rec.commands.precision(9);
  std::ofstream keys_csv(out + "/keys.csv");
  keys_csv << "sim_time,keys\n";
  lcm.subscribe(splitmpc::lcmtypes::kRobotStateChannel, &Recorder::onState, &rec);
  lcm.subscribe(splitmpc::lcmtypes::kUserCommandChannel, &Recorder::onCommand, &rec);

  winsize ws{};
  ws.ws_row = 40;
  ws.ws_col = 120;
  int master = -1;
  const pid_t child = ::forkpty(&master, nullptr, nullptr, &ws);
  if (child < 0) return fail("forkpty failed");
  if (child == 0) {
    ::execv(teleop_argv[0], teleop_argv.data());
    std::perror("execv");
    std::_Exit(127);
  }
  std::cout << "session driver: teleop pid " << child << std::endl;
  std::string transcript;
  auto pump = [&](int timeout_ms) {  // reads what the teleop wrote and what LCM delivered
    pollfd fds[2] = {{master, POLLIN, 0}, {lcm.getFileno(), POLLIN, 0}};
    if (::poll(fds, 2, timeout_ms) <= 0) return;
    if (fds[0].revents & POLLIN) {
      char buf[4096];
      const ssize_t n = ::read(master, buf, sizeof buf);
      if (n > 0) transcript.append(buf, static_cast<std::size_t>(n));
    }
    if (fds[1].revents & POLLIN) lcm.handleTimeout(0);
  };
  auto exited = [&](int* status) { return ::waitpid(child, status, WNOHANG) == child; };
  int status = 0;
  bool gone = false;
  auto stop_child = [&] {
    if (!gone) {
      ::kill(child, SIGKILL);
      ::waitpid(child, &status, 0);
      gone = true;
    }
  };
  // The first state comes once the coordinator's start-up is over and the simulator runs.
  const auto t0 = std::chrono::steady_clock::now();
  while (rec.sim_time < 0.0) {
    pump(20);
    if ((gone = exited(&status))) return fail("the teleop ended before the session: " + transcript.substr(0, 2000));
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(300)) {
      stop_child();
      return fail("no ROBOT_STATE within 300 s");
    }
  }
  std::size_t next = 0;
  while (rec.sim_time < end_s - 0.05) {
    pump(5);
    if ((gone = exited(&status))) return fail("the teleop ended during the session");
    if (next < steps.size() && rec.sim_time >= steps[next].t) {
      const std::string& k = steps[next].keys;
      if (::write(master, k.data(), k.size()) != static_cast<ssize_t>(k.size())) {
        stop_child();
        return fail("cannot type on the pseudo-terminal");
      }
      keys_csv << rec.sim_time << ",'" << k << "'\n";
      std::cout << "session driver: typed '" << k << "' at sim time " << rec.sim_time << " s" << std::endl;
      ++next;
    }
    if (std::chrono::steady_clock::now() - rec.last_state > std::chrono::seconds(5)) break;  // the simulator ended
  }
  if (next < steps.size()) {
    stop_child();
    return fail("the run ended at sim time " + std::to_string(rec.sim_time) + " s before every key was typed");
  }
  // Let the last screen show the end, then quit.
  const auto t_end = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t_end < std::chrono::milliseconds(300)) pump(10);
  if (::write(master, "q", 1) != 1) {
    stop_child();
    return fail("cannot type q");
  }
  const auto t_quit = std::chrono::steady_clock::now();
  while (!(gone = exited(&status))) {
    pump(10);
    if (std::chrono::steady_clock::now() - t_quit > std::chrono::seconds(5)) {
      stop_child();
      return fail("the teleop did not leave within 5 s of q");
    }
  }
  for (int k = 0; k < 20; ++k) pump(5);  // what it wrote last
  // The pty's settings after the teleop left: what it restored.
  termios after{};
  const bool have_termios = ::tcgetattr(master, &after) == 0;
  ::close(master);
  rec.commands.flush();
  std::ofstream(out + "/teleop_transcript.bin", std::ios::binary) << transcript;
  const std::string clear = "\x1b[H\x1b[2J", leave = "\x1b[?25h\x1b[?1049l";
  const auto last_draw = transcript.rfind(clear), left = transcript.rfind(leave);
  const std::string screen =
      last_draw == std::string::npos ? std::string() : transcript.substr(last_draw + clear.size(), left == std::string::npos || left < last_draw ? std::string::npos : left - last_draw - clear.size());
  std::ofstream(out + "/teleop_screen.txt") << screen;
  std::cout << "session driver: " << rec.received << " USER_COMMAND messages recorded; the teleop's last screen:\n"
            << screen << "\nsession driver: after the screen: " << (left == std::string::npos ? std::string("?") : transcript.substr(left + leave.size())) << std::endl;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return fail("the teleop ended with status " + std::to_string(status) + " (expected exit code 0)");
  if (left == std::string::npos || left < last_draw) return fail("the teleop did not leave the alternate screen after its last draw");
  if (!have_termios) return fail("cannot read the pseudo-terminal's settings after the teleop left");
  if (!(after.c_lflag & ICANON) || !(after.c_lflag & ECHO)) return fail("the teleop left the terminal in raw mode");
  std::cout << "session driver: the teleop left on q with exit code 0, terminal restored (canonical mode, echo)" << std::endl;
  return 0;
}
