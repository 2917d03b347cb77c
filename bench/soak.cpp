// Benchmark suite "soak" (issue 10, not in CI): one long closed-loop run of the demo's processes
// (simulator, coordinator, its solver processes) in lockstep, by default the demo's own run:
// centralized MPC, quadruped, trot at 0.3 m/s, random pushes up to 30 N every 2 s, for 600 s
// simulated. The run is scripts/lib/demo-inside.sh in its own private network namespace, on a
// snapshot of the executables (build/bench/soak/bin, so that a rebuild of build/ during the run
// changes nothing, not even a restarted solver). Every --sample seconds of wall time it reads, for
// every process of the run (the coordinator and the simulator from the run's pids file, the solver
// processes as the coordinator's children): VmRSS, open file descriptors (/proc/PID/fd), threads;
// and the run's shared-memory segments in /dev/shm (splitmpc_<run id>; other runs' segments are
// counted apart). The samples go to <out>/soak.csv, one row per process and sample plus a "total"
// row. Growth = last sample with every process alive minus the first one after the warm-up
// (--warmup S simulated; default 60 s, at most half the run: the solver's heap fills in over its
// first tens of seconds, MUMPS's factorization workspace being touched page by page).
// Figures: soak.falls, soak.warnings (MuJoCo warnings in the simulator's log; any of them ends the
// run as unstable), soak.rss_growth_mb (total and per process), soak.fd_growth,
// soak.segment_growth, soak.segments_left_after, soak.mean_velocity, soak.cycle_p50_ms,
// soak.cycle_p99_ms, soak.sim_time_s, soak.solver_restarts, soak.rejected_solves, soak.fallback_cycles,
// soak.safe_stand_cycles; the closing table says which goal is met.
// Exit code 0 if every goal is met, 1 otherwise.
//
//   splitmpc_bench_soak [--out DIR] [--duration S (default 600)] [--robot quadruped|quadruped_arm]
//                       [--seed N (default 1)] [--sample S (wall seconds, default 5)]
//                       [--warmup S (simulated, default min(60, duration / 2))] [--rss-bound MB (default 5)]
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/report.hpp"

namespace fs = std::filesystem;

using splitmpc::bench::readFile;

namespace {

volatile sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

/// The string value of top-level "key" ("" if absent or not a string).
std::string jsonString(const std::string& text, const std::string& key) {
  const std::string s = "\n" + text, needle = "\n  \"" + key + "\": \"";
  const auto at = s.find(needle);
  if (at == std::string::npos) return "";
  const auto begin = at + needle.size(), end = s.find('"', begin);
  return end == std::string::npos ? "" : s.substr(begin, end - begin);
}

/// One process of the run at one sample.
struct ProcSample {
  int pid = 0;
  long rss_kb = 0, fds = 0, threads = 0;
};

struct Sample {
  double wall_s = 0, sim_s = -1;  ///< sim_s: -1 before the simulator started
  std::map<std::string, ProcSample> procs;  ///< by role: coordinator, solver_<subsystem>, simulator
  int segments_ours = 0, segments_all = 0;

  long totalRss() const {
    long s = 0;
    for (const auto& [role, p] : procs) s += p.rss_kb;
    return s;
  }
  long totalFds() const {
    long s = 0;
    for (const auto& [role, p] : procs) s += p.fds;
    return s;
  }
  long totalThreads() const {
    long s = 0;
    for (const auto& [role, p] : procs) s += p.threads;
    return s;
  }
  /// Coordinator, simulator and at least one solver alive.
  bool complete() const {
    if (!procs.count("coordinator") || !procs.count("simulator")) return false;
    return std::any_of(procs.begin(), procs.end(), [](const auto& kv) { return kv.first.rfind("solver_", 0) == 0; });
  }
};

/// VmRSS and Threads of /proc/PID/status and the entries of /proc/PID/fd; false if the process is gone.
bool readProc(int pid, ProcSample& out) {
  const std::string base = "/proc/" + std::to_string(pid);
  std::ifstream status(base + "/status");
  if (!status) return false;
  std::string line;
  bool zombie = false;
  out.pid = pid;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) out.rss_kb = std::atol(line.c_str() + 6);
    else if (line.rfind("Threads:", 0) == 0) out.threads = std::atol(line.c_str() + 8);
    else if (line.rfind("State:", 0) == 0) zombie = line.find('Z') != std::string::npos;
  }
  if (zombie) return false;
  std::error_code ec;
  long n = 0;
  for (fs::directory_iterator it(base + "/fd", ec), end; !ec && it != end; it.increment(ec)) ++n;
  if (ec) return false;
  out.fds = n;
  return true;
}

/// The parent pid of `pid` (field 4 of /proc/PID/stat), 0 if unknown.
int parentOf(int pid) {
  const std::string stat = readFile("/proc/" + std::to_string(pid) + "/stat");
  const auto paren = stat.rfind(')');
  if (paren == std::string::npos) return 0;
  std::istringstream rest(stat.substr(paren + 1));
  std::string state;
  int ppid = 0;
  rest >> state >> ppid;
  return ppid;
}

/// argv of `pid` from /proc/PID/cmdline.
std::vector<std::string> commandLine(int pid) {
  const std::string raw = readFile("/proc/" + std::to_string(pid) + "/cmdline");
  std::vector<std::string> args;
  std::string cur;
  for (char c : raw) {
    if (c == '\0') {
      args.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) args.push_back(cur);
  return args;
}

/// The solver processes among the children of `coordinator`, by role "solver_<subsystem>".
std::map<std::string, int> solverProcesses(int coordinator) {
  std::map<std::string, int> out;
  std::error_code ec;
  for (fs::directory_iterator it("/proc", ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const int pid = std::atoi(name.c_str());
    if (parentOf(pid) != coordinator) continue;
    const auto args = commandLine(pid);
    if (args.empty() || args[0].find("splitmpc_subsystem_solver") == std::string::npos) continue;
    std::string subsystem = "unknown";
    for (std::size_t i = 1; i + 1 < args.size(); ++i)
      if (args[i] == "--subsystem") subsystem = args[i + 1];
    out["solver_" + subsystem] = pid;
  }
  return out;
}

/// Counts the entries of /dev/shm that are the run's segment (name starts with `ours`) and all
/// splitmpc segments.
void countSegments(const std::string& ours, int& mine, int& all) {
  mine = all = 0;
  std::error_code ec;
  for (fs::directory_iterator it("/dev/shm", ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.find("splitmpc_") != std::string::npos) ++all;
    if (name == ours || name.rfind(ours + ".", 0) == 0 || name.find("." + ours) != std::string::npos) ++mine;
  }
}

/// Simulated time from the simulator's log: the start of the last push (every 2 s), 0 if none yet.
double simulatedTime(const std::string& log) {
  const std::string text = readFile(log);
  double t = 0;
  std::size_t at = 0;
  while ((at = text.find("push ", at)) != std::string::npos) {
    const auto eq = text.find(": t=", at);
    const auto nl = text.find('\n', at);
    if (eq != std::string::npos && (nl == std::string::npos || eq < nl)) t = std::max(t, std::atof(text.c_str() + eq + 4));
    at += 5;
  }
  return t;
}

/// MuJoCo warnings the simulator reported: its handler's lines ("MuJoCo warning: ...", first of
/// each kind) or the stop message ("MuJoCo warning at t=..."), whichever says more.
int countWarnings(const std::string& log) {
  std::ifstream f(log);
  std::string line;
  int handler = 0, stops = 0;
  while (std::getline(f, line)) {
    if (line.find("MuJoCo warning: ") != std::string::npos) ++handler;
    if (line.find("MuJoCo warning at t=") != std::string::npos) ++stops;
  }
  return std::max(handler, stops);
}

bool robotHasArm(const std::string& yaml) {
  std::ifstream f(yaml);
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("end_effectors:", 0) != 0) continue;
    const std::string rest = line.substr(14);
    const auto open = rest.find('['), close = rest.find(']');
    return !(open != std::string::npos && close != std::string::npos && rest.find_first_not_of(" ", open + 1) == close);
  }
  return false;
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  using splitmpc::bench::argValue;
  const std::string source = SPLITMPC_SOURCE_DIR, build = SPLITMPC_BUILD_DIR;
  if (const int rc = splitmpc::bench::checkArguments(
          argc, argv, "soak",
          "One long centralized trot with random pushes through the demo's processes; samples memory, open files\n"
          "and shared-memory segments of every process.",
          {{"--duration", "S", "simulated seconds (default 600)"},
           {"--robot", "NAME", "robot of config/robots (default quadruped)"},
           {"--seed", "N", "push seed (default 1)"},
           {"--sample", "S", "wall seconds between samples (default 5, at least 0.5)"},
           {"--rss-bound", "MB", "allowed RSS growth per process after the warm-up (default 5)"},
           {"--warmup", "S", "simulated seconds before the RSS reference (default min(60, duration / 2))"}});
      rc >= 0)
    return rc;
  double duration = 0.0, sample_s = 0.0, rss_bound_mb = 0.0;
  int seed = 0;
  try {
    duration = splitmpc::bench::numberArgument(argc, argv, "--duration", 600.0, 1e-3, 1e7);
    seed = static_cast<int>(splitmpc::bench::numberArgument(argc, argv, "--seed", 1, 0, 2147483647, true));
    sample_s = splitmpc::bench::numberArgument(argc, argv, "--sample", 5.0, 0.5, 3600.0);
    rss_bound_mb = splitmpc::bench::numberArgument(argc, argv, "--rss-bound", 5.0, 0.0, 1e6);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "splitmpc_bench_soak: %s\n", e.what());
    return 2;
  }
  const std::string robot = argValue(argc, argv, "--robot", "quadruped");
  const double progress_s = 30.0;
  if (!fs::exists(source + "/config/robots/" + robot + ".yaml")) {
    std::fprintf(stderr, "soak: no config/robots/%s.yaml\n", robot.c_str());
    return 2;
  }
  double warmup_s = 0.0;
  try {
    warmup_s = splitmpc::bench::numberArgument(argc, argv, "--warmup", std::min(60.0, 0.5 * duration), 0.0, duration);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "splitmpc_bench_soak: %s\n", e.what());
    return 2;
  }
  const std::string out_dir = splitmpc::bench::outputDir(argc, argv);
  const std::string dir = build + "/bench/soak", bin = dir + "/bin";
  const std::string run_id = "soak_" + std::to_string(::getpid()), segment = "splitmpc_" + run_id;
  fs::create_directories(out_dir);
  fs::create_directories(dir);

  // A snapshot of the executables: the run does not see a rebuild of build/ (others may build).
  const std::string copied = splitmpc::bench::snapshotDemoExecutables(build, bin);
  if (!copied.empty()) {
    std::fprintf(stderr, "soak: %s; build the demo's executables first\n", copied.c_str());
    return 2;
  }
  for (const char* f : {"pids", "simulator.json", "coordinator.json", "summary.json", "simulator.log", "coordinator.log"})
    fs::remove(dir + "/" + f);

  const std::string run_id_flag = "--run-id";
  std::vector<std::string> args = {"scripts/netns-run", "bash", "scripts/lib/demo-inside.sh", dir, robot, "",
                                   "--mode", "centralized", "--gait", "trot", "--velocity", "0.3,0"};
  if (robotHasArm(source + "/config/robots/" + robot + ".yaml")) {
    args.push_back("--ee-task");
    args.push_back("spiral");
  }
  for (const std::string& a : {run_id_flag, run_id, std::string("--"), std::string("--duration"), fmt("%g", duration),
                               std::string("--seed"), std::to_string(seed), std::string("--clock"), std::string("lockstep")})
    args.push_back(a);

  std::printf("soak: %s, centralized MPC, trot at 0.3 m/s, random pushes up to 30 N (seed %d), %g s simulated, "
              "lockstep; sampling every %g s wall; warm-up %g s simulated; run id %s; logs %s\n",
              robot.c_str(), seed, duration, sample_s, warmup_s, run_id.c_str(), dir.c_str());
  std::fflush(stdout);

  int before_ours = 0, before_all = 0;
  countSegments(segment, before_ours, before_all);

  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  const auto t0 = std::chrono::steady_clock::now();
  const pid_t child = ::fork();
  if (child < 0) {
    std::perror("soak: fork");
    return 2;
  }
  if (child == 0) {
    if (::chdir(source.c_str()) != 0) _exit(127);
    splitmpc::bench::useDemoExecutables(bin);
    ::setenv("OPENBLAS_NUM_THREADS", "1", 0);
    const std::string out_txt = dir + "/out.txt";
    FILE* out = std::fopen(out_txt.c_str(), "w");
    if (!out) _exit(127);
    ::dup2(fileno(out), 1);
    ::dup2(fileno(out), 2);
    std::vector<char*> cargv;
    for (auto& a : args) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    ::execv(cargv[0], cargv.data());
    _exit(127);
  }

  std::ofstream csv(out_dir + "/soak.csv");
  csv << "wall_s,sim_s,process,pid,rss_kb,fds,threads,segments_ours,segments_all\n";
  std::vector<Sample> samples;
  int status = 0;
  bool ended = false, forwarded = false;
  double next_sample = 0, next_progress = progress_s;
  while (!ended) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (g_stop && !forwarded) {
      std::printf("soak: interrupted; ending the run\n");
      ::kill(child, SIGTERM);
      forwarded = true;
    }
    if (wall >= next_sample) {
      next_sample += sample_s;
      Sample s;
      s.wall_s = wall;
      std::vector<int> pids;
      {
        std::ifstream f(dir + "/pids");
        int p;
        while (f >> p) pids.push_back(p);
      }
      // pids: the coordinator, then the simulator once the coordinator is ready.
      if (!pids.empty()) {
        ProcSample p;
        if (readProc(pids[0], p)) s.procs["coordinator"] = p;
        for (const auto& [role, pid] : solverProcesses(pids[0]))
          if (readProc(pid, p)) s.procs[role] = p;
      }
      if (pids.size() >= 2) {
        ProcSample p;
        if (readProc(pids[1], p)) s.procs["simulator"] = p;
        s.sim_s = simulatedTime(dir + "/simulator.log");
      }
      countSegments(segment, s.segments_ours, s.segments_all);
      for (const auto& [role, p] : s.procs)
        csv << fmt("%.1f", s.wall_s) << "," << s.sim_s << "," << role << "," << p.pid << "," << p.rss_kb << ","
            << p.fds << "," << p.threads << "," << s.segments_ours << "," << s.segments_all << "\n";
      csv << fmt("%.1f", s.wall_s) << "," << s.sim_s << ",total,0," << s.totalRss() << "," << s.totalFds() << ","
          << s.totalThreads() << "," << s.segments_ours << "," << s.segments_all << "\n";
      csv.flush();
      samples.push_back(s);
      if (wall >= next_progress) {
        next_progress += progress_s;
        std::string per;
        for (const auto& [role, p] : s.procs)
          per += (per.empty() ? "" : ", ") + role + " " + fmt("%.1f", static_cast<double>(p.rss_kb) / 1024.0);
        std::printf("soak: wall %4.0f s, sim %5.0f s, RSS %.1f MB (%s), fds %ld, threads %ld, segments %d\n", wall,
                    std::max(0.0, s.sim_s), static_cast<double>(s.totalRss()) / 1024.0, per.c_str(), s.totalFds(),
                    s.totalThreads(), s.segments_ours);
        std::fflush(stdout);
      }
    }
    const pid_t r = ::waitpid(child, &status, WNOHANG);
    if (r == child) ended = true;
    else std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  const double wall_total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  int left_ours = 0, left_all = 0;
  countSegments(segment, left_ours, left_all);

  const std::string summary = readFile(dir + "/summary.json");
  const std::string sim_json = readFile(dir + "/simulator.json"), coord_json = readFile(dir + "/coordinator.json");
  const double fell = splitmpc::bench::summaryValue(summary, "fell"), velocity = splitmpc::bench::summaryValue(summary, "mean_velocity");
  const double p50 = splitmpc::bench::summaryValue(summary, "cycle_p50_ms"), p99 = splitmpc::bench::summaryValue(summary, "cycle_p99_ms");
  const double sim_time = splitmpc::bench::summaryValue(sim_json, "sim_time_s"), restarts = splitmpc::bench::summaryValue(coord_json, "solver_restarts");
  const double misses = splitmpc::bench::summaryValue(coord_json, "deadline_misses"), cycles = splitmpc::bench::summaryValue(coord_json, "cycles");
  const std::string sim_ended = jsonString(sim_json, "ended");
  int warnings = countWarnings(dir + "/simulator.log");
  if (warnings == 0 && sim_ended == "unstable simulation") warnings = 1;  // e.g. a non-finite state
  const bool completed = rc == 0 && std::isfinite(fell) && sim_ended == "completed";

  // Baseline: first complete sample after the warm-up; last: the last complete sample.
  int base = -1, last = -1;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!samples[i].complete()) continue;
    if (base < 0 && samples[i].sim_s >= warmup_s) base = static_cast<int>(i);
    last = static_cast<int>(i);
  }
  const bool have_growth = base >= 0 && last > base;
  const double nan = std::nan("");
  double rss_growth = nan, fd_growth = nan, seg_growth = nan;
  std::string base_text = "no sample after the warm-up";
  if (have_growth) {
    const Sample &b = samples[static_cast<std::size_t>(base)], &l = samples[static_cast<std::size_t>(last)];
    rss_growth = static_cast<double>(l.totalRss() - b.totalRss()) / 1024.0;
    fd_growth = static_cast<double>(l.totalFds() - b.totalFds());
    seg_growth = l.segments_ours - b.segments_ours;
    // The bound: 5 MB over the 27,000 MPC cycles after a 60 s warm-up is ~190 B per cycle, a few
    // allocations a cycle never freed; below that are the allocator's high-water marks.
    const double cycles_measured = (l.sim_s - b.sim_s) / 0.02;
    base_text = "sim " + fmt("%.0f", b.sim_s) + " s -> " + fmt("%.0f", l.sim_s) + " s, " +
                fmt("%.0f", cycles_measured) + " cycles, " + fmt("%.1f", rss_growth * 1048576.0 / cycles_measured) +
                " B per cycle";
  }

  splitmpc::bench::Report report("soak", 2);
  const std::string what = robot + ", centralized, trot 0.3 m/s, pushes up to 30 N, " + fmt("%g", duration) +
                           " s simulated in " + fmt("%.0f", wall_total) + " s wall";
  report.add("soak.sim_time_s", sim_time, "s", what + (completed ? "" : "; run did not complete (exit " + std::to_string(rc) + ", ended '" + sim_ended + "')"));
  report.add("soak.falls", fell, "falls", "goal 0");
  report.add("soak.warnings", warnings, "warnings", "MuJoCo warnings in the simulator log; goal 0");
  report.add("soak.rss_growth_mb", rss_growth, "MB",
             "total RSS of the run's processes, " + base_text + "; goal < " + fmt("%g", rss_bound_mb) + " MB");
  if (have_growth) {
    const Sample &b = samples[static_cast<std::size_t>(base)], &l = samples[static_cast<std::size_t>(last)];
    for (const auto& [role, p] : l.procs) {
      const auto bp = b.procs.find(role);
      if (bp == b.procs.end()) continue;
      std::string note = fmt("%.1f", static_cast<double>(bp->second.rss_kb) / 1024.0) + " -> " +
                         fmt("%.1f", static_cast<double>(p.rss_kb) / 1024.0) + " MB, fds " +
                         std::to_string(bp->second.fds) + " -> " + std::to_string(p.fds) + ", threads " +
                         std::to_string(bp->second.threads) + " -> " + std::to_string(p.threads);
      if (bp->second.pid != p.pid) note += "; restarted (pid " + std::to_string(bp->second.pid) + " -> " + std::to_string(p.pid) + ")";
      report.add("soak." + role + ".rss_growth_mb", static_cast<double>(p.rss_kb - bp->second.rss_kb) / 1024.0, "MB", note);
    }
  }
  report.add("soak.fd_growth", fd_growth, "fds", "open file descriptors of the run's processes; goal 0");
  report.add("soak.segment_growth", seg_growth, "segments", "the run's segments in /dev/shm; goal 0");
  report.add("soak.segments_left_after", left_ours, "segments",
             "the run's segments in /dev/shm after it ended; goal 0 (other splitmpc segments: " + std::to_string(left_all - left_ours) + ")");
  report.add("soak.mean_velocity", velocity, "m/s", "commanded 0.3");
  report.add("soak.cycle_p50_ms", p50, "ms", "MPC cycle");
  report.add("soak.cycle_p99_ms", p99, "ms",
             "MPC cycle; " + fmt("%.0f", misses) + " of " + fmt("%.0f", cycles) + " cycles over the 20 ms period");
  report.add("soak.solver_restarts", restarts, "restarts", "solver processes replaced by the coordinator");
  report.add("soak.rejected_solves", splitmpc::bench::summaryValue(coord_json, "rejected_solves"), "solves", "local solves the MPC rejected");
  report.add("soak.fallback_cycles", splitmpc::bench::summaryValue(coord_json, "fallback_cycles"), "cycles",
             "cycles commanded from the shifted previous plan");
  report.add("soak.safe_stand_cycles", splitmpc::bench::summaryValue(coord_json, "safe_stand_cycles"), "cycles", "cycles in the safe stand");
  report.write(out_dir);
  std::printf("wrote %s/soak.csv (%zu samples)\n", out_dir.c_str(), samples.size());

  struct Goal {
    std::string what;
    bool met;
    std::string value;
  };
  const std::vector<Goal> goals = {
      {"run completed (" + fmt("%g", duration) + " s simulated)", completed, fmt("%g s", sim_time)},
      {"no fall", fell == 0.0, std::isfinite(fell) ? (fell > 0.5 ? "fell" : "no fall") : "unknown"},
      {"0 MuJoCo warnings", warnings == 0, std::to_string(warnings)},
      {"RSS growth < " + fmt("%g", rss_bound_mb) + " MB", have_growth && rss_growth < rss_bound_mb, fmt("%.2f MB", rss_growth)},
      {"fd growth 0", have_growth && fd_growth == 0.0, fmt("%.0f", fd_growth)},
      {"segment growth 0", have_growth && seg_growth == 0.0, fmt("%.0f", seg_growth)},
      {"0 segments left after the run", left_ours == 0, std::to_string(left_ours)},
  };
  int unmet = 0;
  std::printf("\nsoak goals (%s):\n", what.c_str());
  for (const auto& g : goals) {
    std::printf("  %-40s %-12s %s\n", g.what.c_str(), g.value.c_str(), g.met ? "met" : "NOT MET");
    unmet += g.met ? 0 : 1;
  }
  if (!completed) std::printf("soak: the run did not complete; see %s/out.txt and the logs there\n", dir.c_str());
  std::printf("soak: %s\n", unmet == 0 ? "every goal met" : (std::to_string(unmet) + " goal(s) not met").c_str());
  return unmet == 0 ? 0 : 1;
}
