#include "runtime/solver_processes.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "model/config_error.hpp"

namespace splitmpc::runtime {

std::string defaultSolverExecutable() {
  if (const char* env = std::getenv("SPLITMPC_SOLVER_EXE"); env && *env) return env;
  return SPLITMPC_SOLVER_EXE;
}

std::vector<int> parseCores(const std::string& text, const std::string& what) {
  const long online = ::sysconf(_SC_NPROCESSORS_ONLN);
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const long c = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || c < 0 || c >= online)
      throw ConfigError(what + ": '" + text + "' (expected core numbers 0.." + std::to_string(online - 1) +
                        " separated by commas; " + std::to_string(online) + " cores online)");
    out.push_back(static_cast<int>(c));
  }
  if (out.empty()) throw ConfigError(what + ": empty core list");
  return out;
}

SolverProcesses::SolverProcesses(const SolverLaunch& launch, const std::vector<std::string>& subsystems)
    : names_(subsystems) {
  if (::access(launch.executable.c_str(), X_OK) != 0)
    throw std::runtime_error("solver executable " + launch.executable + " is missing or not executable (" +
                             std::strerror(errno) + "); build it or set SPLITMPC_SOLVER_EXE");
  const long online = ::sysconf(_SC_NPROCESSORS_ONLN);
  for (std::size_t i = 0; i < subsystems.size(); ++i) {
    const int core = launch.cores.empty() ? static_cast<int>(static_cast<long>(i) % online)
                                          : launch.cores[i % launch.cores.size()];
    cores_.push_back(core);
    logs_.push_back(launch.log_dir.empty() ? "" : launch.log_dir + "/solver_" + subsystems[i] + ".log");
    std::vector<std::string> args = solverArguments(launch.config, launch.run_id, subsystems[i], core);
    args.insert(args.begin(), launch.executable);
    args_.push_back(args);
    pids_.push_back(0);
    status_.push_back(0);
    done_.push_back(false);
    const pid_t pid = spawn(static_cast<int>(i), false);
    if (pid < 0) {
      const std::string why = std::strerror(errno);
      pids_.pop_back();
      status_.pop_back();
      done_.pop_back();
      stop(std::chrono::milliseconds(500));
      throw std::runtime_error("cannot start the solver of " + subsystems[i] + ": fork failed (" + why + ")");
    }
  }
}

pid_t SolverProcesses::spawn(int i, bool append) {
  const auto ui = static_cast<std::size_t>(i);
  // Everything the child needs is built before fork (no allocation between fork and exec).
  std::vector<char*> argv;
  for (std::string& a : args_[ui]) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string& log = logs_[ui];
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) return pid;
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
    if (!log.empty()) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC), 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        ::close(fd);
      }
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  pids_[ui] = pid;
  done_[ui] = false;
  status_[ui] = 0;
  return pid;
}

void SolverProcesses::restart(int i, const ipc::CoordinatorLink& link, std::chrono::milliseconds timeout) {
  const auto ui = static_cast<std::size_t>(i);
  if (!done_[ui]) {
    ::kill(pids_[ui], SIGKILL);  // also ends a stopped (SIGSTOP) or hung solver
    reap(i, true);
  }
  if (spawn(i, true) < 0)  // the log continues after the predecessor's
    throw std::runtime_error("cannot restart the solver of " + names_[ui] + ": fork failed (" + std::strerror(errno) + ")");
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!claimed(i, link, "the restarted solver of ")) {
    if (std::chrono::steady_clock::now() > deadline)
      throw std::runtime_error("the restarted solver of " + names_[ui] + " did not attach within " +
                               std::to_string(timeout.count()) + " ms");
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

bool SolverProcesses::claimed(int i, const ipc::CoordinatorLink& link, const char* who) {
  const auto ui = static_cast<std::size_t>(i);
  if (reap(i, false))
    throw std::runtime_error(who + names_[ui] + " (pid " + std::to_string(pids_[ui]) + ") ended before attaching: " +
                             exitText(i) + (logs_[ui].empty() ? "" : "; see " + logs_[ui]));
  return link.slot(i).solverPid() == pids_[ui];
}

SolverProcesses::~SolverProcesses() { stop(std::chrono::milliseconds(2000)); }

bool SolverProcesses::reap(int i, bool block) {
  const auto ui = static_cast<std::size_t>(i);
  if (done_[ui]) return true;
  int st = 0;
  pid_t r;
  do r = ::waitpid(pids_[ui], &st, block ? 0 : WNOHANG);
  while (r < 0 && errno == EINTR);
  if (r == pids_[ui] || (r < 0 && errno == ECHILD)) {
    done_[ui] = true;
    status_[ui] = st;
  }
  return done_[ui];
}

std::string SolverProcesses::exitText(int i) const {
  const auto ui = static_cast<std::size_t>(i);
  if (!done_[ui]) return "running";
  const int st = status_[ui];
  if (WIFEXITED(st)) return "exit code " + std::to_string(WEXITSTATUS(st));
  if (WIFSIGNALED(st)) return std::string("killed by signal ") + ::strsignal(WTERMSIG(st));
  return "ended";
}

void SolverProcesses::waitAttached(const ipc::CoordinatorLink& link, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    bool all = true;
    for (int i = 0; i < static_cast<int>(pids_.size()); ++i) all = claimed(i, link, "the solver of ") && all;
    if (all) return;
    if (std::chrono::steady_clock::now() > deadline)
      throw std::runtime_error("the solver processes did not attach within " + std::to_string(timeout.count()) + " ms");
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

int SolverProcesses::stop(std::chrono::milliseconds grace) {
  const int n = static_cast<int>(pids_.size());
  auto waitAll = [&](std::chrono::milliseconds limit) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    for (;;) {
      bool all = true;
      for (int i = 0; i < n; ++i) all = reap(i, false) && all;
      if (all || std::chrono::steady_clock::now() > deadline) return all;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  };
  if (waitAll(grace)) return 0;
  int signalled = 0;
  for (int i = 0; i < n; ++i)
    if (!done_[static_cast<std::size_t>(i)]) {
      ::kill(pids_[static_cast<std::size_t>(i)], SIGTERM);
      ++signalled;
    }
  if (waitAll(grace)) return signalled;
  for (int i = 0; i < n; ++i)
    if (!done_[static_cast<std::size_t>(i)]) ::kill(pids_[static_cast<std::size_t>(i)], SIGKILL);
  for (int i = 0; i < n; ++i) reap(i, true);
  return signalled;
}

}  // namespace splitmpc::runtime
