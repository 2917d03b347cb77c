// Benchmark suite "paper" (issue 9): the paper's protocol, centralized against distributed, both
// robots, in one run. Every run is the demo's process set (scripts/lib/demo-inside.sh: simulator,
// coordinator, solver processes) in its own private network namespace, on a snapshot of the
// executables (build/bench/paper/bin), trot at 0.3 m/s with random pushes up to 30 N, N = 50,
// dt = 0.01 s, one MPC cycle (distributed: one ADMM iteration of config/admm.yaml's
// ipopt_iterations per subsystem, or the robot YAML's tuning.ipopt_iterations, shipped 1 for both
// robots; centralized: ocp.yaml's solver.max_iter, shipped 3) per 20 ms control period; the arm robot
// follows its end-effector spiral. The coordinator writes one CSV row
// per cycle (--cycle-csv: wall-clock cycle, residual, mode, per-subsystem solve time) and the
// measured joints (--joint-csv); build/bench/paper/runs.csv indexes the runs for scripts/figures.
//
// Runs, per robot:
//   lockstep   centralized and distributed (default partition), seeds 1..--seeds: cycle p50, p90,
//              p99, max (pooled over the seeds), fell, fallback and safe-stand cycles, per-subsystem
//              solve time p50, coordination overhead (cycle minus the longest solve of the cycle);
//              and centralized at the distributed budget (solver.max_iter = a subsystem's Ipopt
//              iterations per cycle, the rest of ocp.yaml as shipped), seed 1: the speed-up at equal
//              Ipopt iterations;
//   realtime   centralized and distributed, seed 1, the simulator's shipped state rate (the
//              coordinator answers the first state of each 20 ms period):
//              cycle p99 and the share of cycles over the 20 ms period;
//   consensus  distributed with 2 to 4 ADMM iterations per cycle (--admm-iterations), seed 1: the
//              closed-loop ADMM residual (mean and worst over the cycles) against the cycle time,
//              the curve of the residual's trade-off with the budget (the shipped 1 from the
//              lockstep runs above);
//   stand_up   the quadruped only, centralized and distributed: the maneuver stand_up
//              (config/maneuvers/stand_up.yaml; rearing onto the hind feet and walking on them,
//              the paper's Fig. 1 top)
//              for its length and 1 s, no pushes, as scripts/demo --maneuver runs it;
//   scaling    distributed with every process pinned to core 0 (taskset -c 0, --cores 0) against
//              the 2-core run of the same seed; the per-leg partition (one subsystem per leg, plus
//              the arm) on 2 cores; a projection to more cores from the measured solve times.
// Projection (labelled as such): per cycle, the solve times of the subsystems that shared a core
// are turned into uncontended ones assuming fair time sharing (k solves started together on one
// core: the shortest finishes at k w_1, the next at w_1 + (k - 1) w_2 ..., solved for the w), the
// overhead (cycle - longest solve) is kept as measured, and the subsystems are placed on P cores
// longest first; p50 over the cycles. Checked against measurement: the 2-core cycle projected
// from the 1-core run, and the 1-core projection against the 1-core run (a solve that runs slower
// while the other core is busy, e.g. in a virtual machine, breaks the assumption).
// Figures: <robot>.<mode>.cycle_{p50,p90,p99,max}_ms, <robot>.speedup_p50 (centralized p50 over
// distributed p50), <robot>.speedup_equal_budget_p50 (the same with the centralized run at the
// distributed budget, seed 1), <robot>.distributed.realtime_cycle_p99_ms, <robot>.distributed.deadline_miss_share,
// arm_cycle_ratio (distributed cycle p50 with the arm over without), <robot>.closed_loop.residual_mean
// and residual_worst (the shipped budget, pooled over the seeds), <robot>.closed_loop.admm_<n>.{
// residual_mean, residual_worst, cycle_p50_ms, fell} (n = 1 from seed 1 of the lockstep runs),
// quadruped.stand_up.{hold_s, max_pitch_rad, walk_m} (centralized; .distributed.* the same
// distributed: the longest time at least the file's hold_pitch nose-up, the largest nose-up pitch,
// the base's travel from the walk's start to the end), scaling.* and projection.*;
// the goals of the issue are in the notes ("met" / "not met", with the core count).
//
//   splitmpc_bench_paper [--out DIR] [--quick] [--duration S (5; --quick 2)] [--seeds N (3; --quick 1)]
//                        [--robots quadruped,quadruped_arm] [--no-scaling] [--no-realtime]
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "admm/settings.hpp"
#include "bench/report.hpp"
#include "gait/maneuver.hpp"
#include "model/robot_description.hpp"
#include "ocp/settings.hpp"

namespace fs = std::filesystem;
using splitmpc::bench::readFile;
using splitmpc::bench::summaryValue;

namespace {

const double kPeriod = 0.02;  // s, the MPC period (50 Hz)

struct Run {
  std::string robot, mode, partition, clock;  // partition empty: the coordinator's default
  int seed = 1;
  bool one_core = false;
  int max_iter = 0;  // > 0: centralized with solver.max_iter replaced (a copy of config/ocp.yaml in dir)
  int admm_iterations = 0;  // > 0: distributed with this many ADMM iterations per cycle (else the shipped 1)
  std::string maneuver;     // non-empty: config/maneuvers/<maneuver>.yaml instead of the trot, no pushes
  double fall_tilt = 0.0, hold_pitch = 0.0, maneuver_s = 0.0;  // from its file: rad, rad, s
  double walk_from = -1.0;  // s, start of its first phase with a velocity (< 0: none)
  std::string tag, dir;
  // Results
  bool ok = false;
  double fell = NAN, velocity = NAN, ee = NAN, late = NAN;
  double other_cpu = NAN;  // share of the machine's CPU used by other processes during the run
  double steal = NAN;      // share of the machine's CPU time the host took from this VM during the run
  double fallback = NAN, safe_stand = NAN, rejected = NAN, misses = NAN;
  double max_pitch_up = NAN, pitch_hold = NAN;  // rad, s (the simulator's summary)
  double walk_m = NAN;  // m, base x at the end minus at walk_from (the coordinator's --joint-csv)
  std::vector<std::string> subsystems;
  std::vector<int> cores;                    // per subsystem, from the coordinator's log
  std::vector<double> cycle_s, residual;     // per cycle
  std::vector<std::vector<double>> solve_s;  // [subsystem][cycle]
  int cores_used(long online) const { return one_core ? 1 : static_cast<int>(online); }
};

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, sep);) out.push_back(cell);
  return out;
}

/// The machine's busy, stolen and total CPU time so far, s (from /proc/stat: user nice system idle
/// iowait irq softirq steal). Steal is time a virtual CPU was ready to run but the host ran
/// something else.
void machineCpu(double& busy, double& total, double& steal) {
  std::ifstream f("/proc/stat");
  std::string cpu;
  f >> cpu;
  double v[8] = {0};
  for (double& x : v) f >> x;
  total = 0;
  for (double x : v) total += x;
  busy = total - v[3] - v[4] - v[7];  // not idle, iowait or steal
  const double hz = static_cast<double>(sysconf(_SC_CLK_TCK));
  busy /= hz, total /= hz, steal = v[7] / hz;
}

/// CPU time (user + system, s) of this process's waited-for descendants so far.
double childrenCpu() {
  rusage u {};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// Runs `r` (demo-inside.sh in its own namespace) and reads its summaries and CSV files.
void execute(Run& r, const std::string& source, double duration) {
  fs::remove_all(r.dir);
  fs::create_directories(r.dir);
  std::string coordinator = "--mode " + r.mode + (r.maneuver.empty() ? " --gait trot --velocity 0.3,0" : " --maneuver " + r.maneuver);
  if (r.robot == "quadruped_arm") coordinator += " --ee-task spiral";
  if (!r.partition.empty()) coordinator += " --partition " + r.partition;
  if (r.one_core) coordinator += " --cores 0";
  if (r.admm_iterations > 0) coordinator += " --admm-iterations " + std::to_string(r.admm_iterations);
  if (r.max_iter > 0) {
    // config/ocp.yaml with its one `max_iter:` line replaced (the loader validates the copy).
    std::stringstream in(readFile(source + "/config/ocp.yaml")), out;
    int replaced = 0;
    for (std::string line; std::getline(in, line);) {
      const auto key = line.find("max_iter:");
      if (key != std::string::npos && line.find_first_not_of(' ') == key) {
        line = line.substr(0, key) + "max_iter: " + std::to_string(r.max_iter);
        ++replaced;
      }
      out << line << '\n';
    }
    if (replaced != 1) {
      std::fprintf(stderr, "paper: config/ocp.yaml has %d `max_iter:` lines (expected 1)\n", replaced);
      return;
    }
    std::ofstream(r.dir + "/ocp.yaml") << out.str();
    coordinator += " --ocp '" + r.dir + "/ocp.yaml'";
  }
  coordinator += " --cycle-csv '" + r.dir + "/cycles.csv' --joint-csv '" + r.dir + "/joints.csv' --run-id paper" +
                 std::to_string(::getpid()) + "_" + r.tag;
  char sim[224];
  if (r.maneuver.empty())
    std::snprintf(sim, sizeof sim, "--duration %g --seed %d --clock %s", duration, r.seed, r.clock.c_str());
  else  // the maneuver and 1 s, as scripts/demo --maneuver runs it
    std::snprintf(sim, sizeof sim, "--duration %g --no-push --clock %s --fall-tilt %g --hold-pitch %g", r.maneuver_s + 1.0,
                  r.clock.c_str(), r.fall_tilt, r.hold_pitch);
  const std::string cmd = "cd '" + source + "' && OPENBLAS_NUM_THREADS=1 " +
                          (r.one_core ? "taskset -c 0 " : "") + "scripts/netns-run bash scripts/lib/demo-inside.sh '" +
                          r.dir + "' " + r.robot + " '' " + coordinator + " -- " + sim + " > '" + r.dir +
                          "/out.txt' 2>&1";
  double busy0, total0, busy1, total1, steal0, steal1;
  const double ours0 = childrenCpu();
  machineCpu(busy0, total0, steal0);
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = std::system(cmd.c_str());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  machineCpu(busy1, total1, steal1);
  // Busy CPU time of the machine minus that of the run's own processes (every one of them is a
  // waited-for descendant), over the CPU time there was.
  if (total1 > total0) {
    r.other_cpu = std::max(0.0, (busy1 - busy0) - (childrenCpu() - ours0)) / (total1 - total0);
    r.steal = (steal1 - steal0) / (total1 - total0);
  }

  const std::string sim_json = readFile(r.dir + "/simulator.json"), coord_json = readFile(r.dir + "/coordinator.json");
  r.fell = summaryValue(sim_json, "fell");
  r.velocity = summaryValue(sim_json, "mean_velocity");
  r.max_pitch_up = summaryValue(sim_json, "max_pitch_up_rad");
  r.pitch_hold = summaryValue(sim_json, "pitch_hold_s");
  r.late = summaryValue(sim_json, "commands_late");
  r.ee = summaryValue(coord_json, "ee_rms_error_m");
  r.fallback = summaryValue(coord_json, "fallback_cycles");
  r.safe_stand = summaryValue(coord_json, "safe_stand_cycles");
  r.rejected = summaryValue(coord_json, "rejected_solves");
  r.misses = summaryValue(coord_json, "deadline_misses");
  // "  solver front: pid 123, core 0" lines of the coordinator's log: the core of each subsystem.
  std::map<std::string, int> core_of;
  {
    std::stringstream log(readFile(r.dir + "/coordinator.log"));
    for (std::string line; std::getline(log, line);) {
      const auto colon = line.find(": pid "), core = line.find(", core ");
      if (line.rfind("  solver ", 0) == 0 && colon != std::string::npos && core != std::string::npos)
        core_of[line.substr(9, colon - 9)] = std::atoi(line.c_str() + core + 7);
    }
  }
  std::stringstream csv(readFile(r.dir + "/cycles.csv"));
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = split(line, ',');
  std::vector<std::size_t> solve_col;
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c].rfind("solve_s_", 0) == 0) {
      solve_col.push_back(c);
      r.subsystems.push_back(header[c].substr(8));
      r.cores.push_back(core_of.count(r.subsystems.back()) ? core_of[r.subsystems.back()] : -1);
    }
  r.solve_s.assign(solve_col.size(), {});
  while (std::getline(csv, line)) {
    const std::vector<std::string> cells = split(line, ',');
    if (cells.size() != header.size()) continue;
    r.cycle_s.push_back(std::atof(cells[2].c_str()));
    r.residual.push_back(std::atof(cells[3].c_str()));
    for (std::size_t i = 0; i < solve_col.size(); ++i) r.solve_s[i].push_back(std::atof(cells[solve_col[i]].c_str()));
  }
  if (r.walk_from >= 0.0) {
    std::stringstream joints(readFile(r.dir + "/joints.csv"));
    std::getline(joints, line);
    const std::vector<std::string> jh = split(line, ',');
    std::size_t t_col = jh.size(), x_col = jh.size();
    for (std::size_t c = 0; c < jh.size(); ++c) {
      if (jh[c] == "sim_time_s") t_col = c;
      if (jh[c] == "base_x") x_col = c;
    }
    double x0 = NAN, x1 = NAN;
    while (t_col < jh.size() && x_col < jh.size() && std::getline(joints, line)) {
      const std::vector<std::string> cells = split(line, ',');
      if (cells.size() != jh.size()) continue;
      x1 = std::atof(cells[x_col].c_str());
      if (std::isnan(x0) && std::atof(cells[t_col].c_str()) >= r.walk_from - 1e-9) x0 = x1;
    }
    r.walk_m = x1 - x0;
  }
  r.ok = rc == 0 && std::isfinite(r.fell) && !r.cycle_s.empty();
  const auto st = splitmpc::bench::summarize(r.cycle_s);
  std::printf("paper: %-32s %s in %.0f s wall: %zu cycles, p50 %.1f ms, p99 %.1f ms; fell %s; fallback %g, "
              "safe stand %g cycles; other processes used %.0f %% of the CPU meanwhile, the host %.0f %%\n",
              r.tag.c_str(), r.ok ? "done" : "FAILED", wall, st.count, 1e3 * st.p50, 1e3 * st.p99,
              r.fell > 0.5 ? "yes" : "no", r.fallback, r.safe_stand, 100 * r.other_cpu, 100 * r.steal);
  if (!r.ok) std::fprintf(stderr, "paper: run %s failed (exit %d); see %s/out.txt\n", r.tag.c_str(), rc, r.dir.c_str());
  std::fflush(stdout);
}

/// Per cycle: the uncontended solve time of every subsystem (fair time sharing of the solves that
/// shared a core, inverted) and the overhead (cycle - longest solve).
struct Work {
  std::vector<std::vector<double>> w;  // [cycle][subsystem], s
  std::vector<double> overhead;        // [cycle], s
};

Work uncontended(const Run& r) {
  Work out;
  const std::size_t S = r.subsystems.size();
  for (std::size_t c = 0; c < r.cycle_s.size(); ++c) {
    std::vector<double> w(S, 0.0);
    double longest = 0.0;
    std::map<int, std::vector<std::size_t>> by_core;
    for (std::size_t i = 0; i < S; ++i) {
      by_core[r.cores[i]].push_back(i);
      longest = std::max(longest, r.solve_s[i][c]);
    }
    for (auto& [core, members] : by_core) {
      std::sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) { return r.solve_s[a][c] < r.solve_s[b][c]; });
      const std::size_t k = members.size();
      double prev_finish = 0.0, prev_w = 0.0;
      for (std::size_t j = 0; j < k; ++j) {
        const double finish = r.solve_s[members[j]][c];
        prev_w += (finish - prev_finish) / static_cast<double>(k - j);
        prev_finish = finish;
        w[members[j]] = prev_w;
      }
    }
    out.w.push_back(w);
    out.overhead.push_back(std::max(0.0, r.cycle_s[c] - longest));
  }
  return out;
}

/// Cycle p50 (s) with the uncontended solves on `cores` cores: longest first onto the least loaded
/// core, or onto the cores given per subsystem (`placement`, if not empty).
double projectedP50(const Work& work, int cores, const std::vector<int>& placement = {}) {
  std::vector<double> cycles;
  for (std::size_t c = 0; c < work.w.size(); ++c) {
    std::vector<double> load(static_cast<std::size_t>(cores), 0.0);
    if (!placement.empty()) {
      for (std::size_t i = 0; i < work.w[c].size(); ++i) load[static_cast<std::size_t>(placement[i] % cores)] += work.w[c][i];
    } else {
      std::vector<double> w = work.w[c];
      std::sort(w.rbegin(), w.rend());
      for (double x : w) *std::min_element(load.begin(), load.end()) += x;
    }
    cycles.push_back(work.overhead[c] + *std::max_element(load.begin(), load.end()));
  }
  return splitmpc::bench::summarize(cycles).p50;
}

std::string goal(bool met, const std::string& what) { return std::string(met ? "met" : "not met") + " (goal " + what + ")"; }

}  // namespace

int main(int argc, char** argv) {
  using splitmpc::bench::argValue;
  const std::string source = SPLITMPC_SOURCE_DIR, build = SPLITMPC_BUILD_DIR;
  if (const int rc = splitmpc::bench::checkArguments(
          argc, argv, "paper",
          "The paper's protocol (trot at 0.3 m/s with pushes, N = 50, dt = 0.01 s, MPC at 50 Hz), centralized against\n"
          "distributed, both robots, lockstep and real time; core scaling and its projection.",
          {{"--quick", "", "2 s runs, one seed (about 1 minute)"},
           {"--duration", "S", "simulated seconds per run (default 5, --quick 2)"},
           {"--seeds", "N", "push seeds per configuration (default 3, --quick 1)"},
           {"--robots", "LIST", "comma-separated robots (default quadruped,quadruped_arm)"},
           {"--no-scaling", "", "skip the core-scaling runs"},
           {"--no-realtime", "", "skip the real-time runs"}});
      rc >= 0)
    return rc;
  bool quick = false, scaling = true, realtime = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    quick = quick || a == "--quick";
    scaling = scaling && a != "--no-scaling";
    realtime = realtime && a != "--no-realtime";
  }
  double duration = 0.0;
  int seeds = 0;
  try {
    duration = splitmpc::bench::numberArgument(argc, argv, "--duration", quick ? 2.0 : 5.0, 0.1, 3600.0);
    seeds = static_cast<int>(splitmpc::bench::numberArgument(argc, argv, "--seeds", quick ? 1 : 3, 1, 1000, true));
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "splitmpc_bench_paper: %s\n", e.what());
    return 2;
  }
  const std::vector<std::string> robots = split(argValue(argc, argv, "--robots", "quadruped,quadruped_arm"), ',');
  for (const std::string& r : robots)
    if (!fs::exists(source + "/config/robots/" + r + ".yaml")) {
      std::fprintf(stderr, "splitmpc_bench_paper: --robots: no robot '%s' (expected names of config/robots/*.yaml)\n",
                   r.c_str());
      return 2;
    }
  const std::string dir = build + "/bench/paper", bin = dir + "/bin", out_dir = splitmpc::bench::outputDir(argc, argv);
  fs::create_directories(dir);
  fs::create_directories(out_dir);
  const std::string copied = splitmpc::bench::snapshotDemoExecutables(build, bin);
  if (!copied.empty()) {
    std::fprintf(stderr, "paper: %s; build the demo's executables first\n", copied.c_str());
    return 2;
  }
  splitmpc::bench::useDemoExecutables(bin);
  const long online = sysconf(_SC_NPROCESSORS_ONLN);
  std::printf("paper: %s; %g s trot at 0.3 m/s with pushes, N = 50, dt = 0.01 s, MPC at 50 Hz; %d seed(s)%s\n",
              splitmpc::bench::machineDescription().c_str(), duration, seeds, quick ? " (--quick)" : "");
  std::fflush(stdout);

  // A subsystem's Ipopt iterations per cycle in the distributed MPC, per robot; the centralized MPC's.
  std::map<std::string, int> budget;
  int ocp_max_iter = 0;
  splitmpc::gait::ManeuverSettings stand_up;
  try {
    stand_up = splitmpc::gait::loadManeuverSettings(splitmpc::gait::maneuverPath("stand_up"));
    ocp_max_iter = splitmpc::ocp::loadOcpSettings(splitmpc::ocp::defaultOcpSettingsPath()).max_iter;
    const splitmpc::admm::AdmmSettings admm = splitmpc::admm::loadAdmmSettings(splitmpc::admm::defaultAdmmSettingsPath());
    for (const std::string& r : robots)
      budget[r] = splitmpc::admm::forRobot(admm, splitmpc::model::loadRobotDescription(source + "/config/robots/" + r + ".yaml"))
                      .ipopt_iterations;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "splitmpc_bench_paper: %s\n", e.what());
    return 2;
  }
  std::vector<Run> runs;
  auto plan = [&](const std::string& robot, const std::string& mode, const std::string& clock, int seed,
                  const std::string& partition, bool one_core, const std::string& what, int max_iter = 0,
                  int admm_iterations = 0) {
    Run r;
    r.robot = robot, r.mode = mode, r.clock = clock, r.seed = seed, r.partition = partition, r.one_core = one_core;
    r.max_iter = max_iter;
    r.admm_iterations = admm_iterations;
    r.tag = robot + "_" + what + "_s" + std::to_string(seed);
    r.dir = dir + "/" + r.tag;
    runs.push_back(r);
  };
  for (const std::string& robot : robots) {
    for (const char* mode : {"centralized", "distributed"}) {
      for (int s = 1; s <= seeds; ++s) plan(robot, mode, "lockstep", s, "", false, mode);
      if (realtime) plan(robot, mode, "realtime", 1, "", false, std::string(mode) + "_realtime");
    }
    plan(robot, "centralized", "lockstep", 1, "", false, "centralized_equal_budget", budget.at(robot));
    for (int n = 2; n <= 4; ++n)
      plan(robot, "distributed", "lockstep", 1, "", false, "distributed_admm" + std::to_string(n), 0, n);
    if (robot == "quadruped")  // the paper's rearing (Fig. 1, top), both modes
      for (const char* mode : {"centralized", "distributed"}) {
        plan(robot, mode, "lockstep", 1, "", false, std::string(mode) + "_stand_up");
        runs.back().maneuver = "stand_up";
        runs.back().fall_tilt = stand_up.fall_tilt, runs.back().hold_pitch = stand_up.hold_pitch;
        for (const auto& p : stand_up.phases) {
          if (runs.back().walk_from < 0.0 && p.velocity != 0.0) runs.back().walk_from = runs.back().maneuver_s;
          runs.back().maneuver_s += p.duration;
        }
      }
    if (scaling) {
      plan(robot, "distributed", "lockstep", 1, "", true, "distributed_1core");
      plan(robot, "distributed", "lockstep", 1, robot == "quadruped" ? "quadruped_per_leg" : "quadruped_arm_per_leg_arm",
           false, "distributed_per_leg");
    }
  }
  bool all_ok = true;
  for (Run& r : runs) {
    execute(r, source, duration);
    all_ok = all_ok && r.ok;
  }
  {
    std::ofstream index(dir + "/runs.csv");
    index << "tag,robot,mode,partition,clock,cores,seed,ok,fell,cycles,fallback_cycles,safe_stand_cycles,dir\n";
    for (const Run& r : runs)
      index << r.tag << ',' << r.robot << ',' << r.mode << ',' << (r.partition.empty() ? "default" : r.partition) << ','
            << r.clock << ',' << r.cores_used(online) << ',' << r.seed << ',' << r.ok << ',' << r.fell << ','
            << r.cycle_s.size() << ',' << r.fallback << ',' << r.safe_stand << ',' << r.dir << '\n';
  }

  splitmpc::bench::Report report("paper", static_cast<int>(online));
  const std::string cores_text = std::to_string(online) + " cores";
  // The trot's runs (the maneuver's are reported on their own below).
  auto select = [&](const std::function<bool(const Run&)>& keep) {
    std::vector<const Run*> out;
    for (const Run& r : runs)
      if (r.ok && r.maneuver.empty() && keep(r)) out.push_back(&r);
    return out;
  };
  auto lockstepRuns = [&](const std::string& robot, const std::string& mode) {
    return select([&](const Run& r) {
      return r.robot == robot && r.mode == mode && r.clock == "lockstep" && r.partition.empty() && !r.one_core &&
             r.max_iter == 0 && r.admm_iterations == 0;
    });
  };
  std::map<std::string, double> p50;  // "<robot>.<mode>": pooled lockstep cycle p50, ms
  for (const std::string& robot : robots) {
    std::map<std::string, std::string> honesty;  // mode -> what the cycles include
    for (const std::string mode : {"centralized", "distributed"}) {
      const auto rs = lockstepRuns(robot, mode);
      if (rs.empty()) continue;
      std::vector<double> cycles, overhead;
      double fell = 0, fallback = 0, safe = 0, velocity = 0, worst_ee = 0;
      std::vector<std::vector<double>> solves(rs.front()->subsystems.size());
      for (const Run* r : rs) {
        cycles.insert(cycles.end(), r->cycle_s.begin(), r->cycle_s.end());
        const Work w = uncontended(*r);
        overhead.insert(overhead.end(), w.overhead.begin(), w.overhead.end());
        for (std::size_t i = 0; i < solves.size() && i < r->solve_s.size(); ++i)
          solves[i].insert(solves[i].end(), r->solve_s[i].begin(), r->solve_s[i].end());
        fell += r->fell > 0.5 ? 1 : 0;
        fallback += r->fallback, safe += r->safe_stand, velocity += r->velocity / static_cast<double>(rs.size());
        if (std::isfinite(r->ee)) worst_ee = std::max(worst_ee, r->ee);
      }
      const auto st = splitmpc::bench::summarize(cycles);
      const std::string key = robot + "." + mode;
      p50[key] = 1e3 * st.p50;
      char what[320];
      std::snprintf(what, sizeof what, "lockstep, %zu run(s) x %g s, %zu cycles, of which %g fallback and %g safe stand; fell in %g",
                    rs.size(), duration, st.count, fallback, safe, fell);
      honesty[mode] = what;
      report.add(key + ".cycle_p50_ms", 1e3 * st.p50, "ms", what);
      report.add(key + ".cycle_p90_ms", 1e3 * st.p90, "ms");
      report.add(key + ".cycle_p99_ms", 1e3 * st.p99, "ms");
      report.add(key + ".cycle_max_ms", 1e3 * st.max, "ms");
      report.add(key + ".fell", fell, "runs", "of " + std::to_string(rs.size()) + " lockstep runs");
      report.add(key + ".fallback_share", st.count ? fallback / static_cast<double>(st.count) : NAN, "-",
                 "cycles commanded from the shifted previous plan (safe stand included)");
      report.add(key + ".safe_stand_share", st.count ? safe / static_cast<double>(st.count) : NAN, "-");
      report.add(key + ".mean_velocity", velocity, "m/s", "commanded 0.3");
      if (robot == "quadruped_arm") report.add(key + ".ee_rms_error_max_m", worst_ee, "m", "worst run");
      for (std::size_t i = 0; i < solves.size(); ++i)
        report.add(key + ".solve_" + rs.front()->subsystems[i] + "_p50_ms", 1e3 * splitmpc::bench::summarize(solves[i]).p50,
                   "ms", "wall time of the subsystem's Ipopt call, core " + std::to_string(rs.front()->cores[i]));
      report.add(key + ".overhead_p50_ms", 1e3 * splitmpc::bench::summarize(overhead).p50, "ms",
                 "coordination overhead: cycle minus the longest solve of the cycle");
      // Real time: the simulator paced by the wall clock, one MPC cycle per period.
      for (const Run* r : select([&](const Run& x) { return x.robot == robot && x.mode == mode && x.clock == "realtime"; })) {
        const auto rt = splitmpc::bench::summarize(r->cycle_s);
        const double share = rt.count ? r->misses / static_cast<double>(rt.count) : NAN;
        const bool target = robot == "quadruped" && mode == "distributed";
        char rt_what[320];
        std::snprintf(rt_what, sizeof rt_what,
                      "real time, one cycle per 20 ms period, %zu cycles, fell %s, %g fallback and %g safe-stand cycles, "
                      "host steal %.1f %% of the machine",
                      rt.count, r->fell > 0.5 ? "yes" : "no", r->fallback, r->safe_stand, 100 * r->steal);
        report.add(key + ".realtime_cycle_p99_ms", 1e3 * rt.p99, "ms",
                   std::string(rt_what) + (target ? "; " + goal(1e3 * rt.p99 <= 20.0, "<= 20 ms on " + cores_text) : ""));
        report.add(key + ".deadline_miss_share", share, "-",
                   "cycles over 20 ms in real time" +
                       (target ? "; " + goal(share <= 0.01, "<= 0.01, i.e. p99 within the period, on " + cores_text) : ""));
        report.add(key + ".realtime_late_commands", r->late, "commands", "answered more than 20 ms after their state (simulator)");
      }
    }
    if (p50.count(robot + ".centralized") && p50.count(robot + ".distributed")) {
      const double speedup = p50[robot + ".centralized"] / p50[robot + ".distributed"];
      const double target = robot == "quadruped_arm" ? 3.0 : 2.0;  // issue 25's goals on 2 cores
      char t[16];
      std::snprintf(t, sizeof t, "%g", target);
      report.add(robot + ".speedup_p50", speedup, "x",
                 goal(speedup >= target, std::string(">= ") + t + "x on " + cores_text) + "; distributed " +
                     honesty["distributed"] + "; centralized " + std::to_string(ocp_max_iter) +
                     " Ipopt iterations per cycle, distributed 1 ADMM iteration of " + std::to_string(budget.at(robot)) +
                     " per subsystem");
      for (const Run* r : select([&](const Run& x) { return x.robot == robot && x.max_iter > 0; })) {
        const double equal = 1e3 * splitmpc::bench::summarize(r->cycle_s).p50;
        char what[240];
        std::snprintf(what, sizeof what,
                      "centralized at the distributed budget (%d Ipopt iteration(s) per cycle), seed 1: cycle p50 %.1f ms, "
                      "fell %s, %g fallback cycles; over the distributed p50",
                      r->max_iter, equal, r->fell > 0.5 ? "yes" : "no", r->fallback);
        report.add(robot + ".speedup_equal_budget_p50", equal / p50[robot + ".distributed"], "x", what);
      }
    }
  }
  // Closed-loop consensus: the ADMM residual over the cycles at the shipped budget (pooled over the
  // seeds), and its curve against the ADMM iterations per cycle (seed 1).
  for (const std::string& robot : robots) {
    std::vector<double> pooled;
    for (const Run* r : lockstepRuns(robot, "distributed")) pooled.insert(pooled.end(), r->residual.begin(), r->residual.end());
    if (pooled.empty()) continue;
    auto mean = [](const std::vector<double>& v) {
      double m = 0.0;
      for (double x : v) m += x / static_cast<double>(v.size());
      return m;
    };
    const std::string goal_mean = robot == "quadruped" ? "<= 2e-3" : "<= 5e-3";  // issue 29's goals
    const double pooled_mean = mean(pooled);
    report.add(robot + ".closed_loop.residual_mean", pooled_mean, "m/s",
               "ADMM residual ||r||_2 per cycle, mean over the distributed lockstep runs, shipped budget; " +
                   goal(pooled_mean <= (robot == "quadruped" ? 2e-3 : 5e-3), goal_mean));
    const double pooled_worst = *std::max_element(pooled.begin(), pooled.end());
    report.add(robot + ".closed_loop.residual_worst", pooled_worst, "m/s",
               "worst cycle" + (robot == "quadruped" ? "; " + goal(pooled_worst <= 1e-2, "<= 1e-2") : std::string()));
    for (int n = 1; n <= 4; ++n) {
      const auto rs = select([&](const Run& r) {
        return r.robot == robot && r.mode == "distributed" && r.clock == "lockstep" && r.partition.empty() && !r.one_core &&
               r.seed == 1 && (n == 1 ? r.admm_iterations == 0 : r.admm_iterations == n);
      });
      if (rs.empty() || rs.front()->residual.empty()) continue;
      const Run& r = *rs.front();
      const std::string key = robot + ".closed_loop.admm_" + std::to_string(n);
      report.add(key + ".residual_mean", mean(r.residual), "m/s",
                 std::to_string(n) + " ADMM iteration(s) per cycle, seed 1, the last iteration's residual per cycle");
      report.add(key + ".residual_worst", *std::max_element(r.residual.begin(), r.residual.end()), "m/s");
      report.add(key + ".cycle_p50_ms", 1e3 * splitmpc::bench::summarize(r.cycle_s).p50, "ms", "on " + cores_text);
      report.add(key + ".fell", r.fell > 0.5 ? 1.0 : 0.0, "runs", "of 1");
    }
  }
  // The rearing onto the hind feet (issue 29): the longest stretch at least the file's hold_pitch
  // nose-up, and the largest nose-up pitch, per mode.
  for (const Run& r : runs) {
    if (r.maneuver.empty() || !r.ok) continue;
    const std::string key = r.robot + "." + r.maneuver + (r.mode == "centralized" ? "" : "." + r.mode);
    char what[256];
    std::snprintf(what, sizeof what,
                  "%s MPC, lockstep, %g s (the maneuver and 1 s), no pushes; time at least %g rad nose-up; fell %s; cycle p50 %.1f ms on %s",
                  r.mode.c_str(), r.maneuver_s + 1.0, r.hold_pitch, r.fell > 0.5 ? "yes" : "no",
                  1e3 * splitmpc::bench::summarize(r.cycle_s).p50, cores_text.c_str());
    report.add(key + ".hold_s", r.pitch_hold, "s", std::string(what) + "; " + goal(r.pitch_hold >= 3.0 && r.fell < 0.5, ">= 3 s, no fall"));
    report.add(key + ".max_pitch_rad", r.max_pitch_up, "rad", goal(r.max_pitch_up >= 1.2, ">= 1.2 rad nose-up"));
    if (r.walk_from >= 0.0)
      report.add(key + ".walk_m", r.walk_m, "m",
                 "base x at the end minus at the walk's start (" + std::to_string(r.walk_from).substr(0, 4) + " s); " +
                     goal(r.walk_m >= 0.5 && r.fell < 0.5, ">= 0.5 m on the hind feet"));
  }
  if (p50.count("quadruped.distributed") && p50.count("quadruped_arm.distributed")) {
    const double ratio = p50["quadruped_arm.distributed"] / p50["quadruped.distributed"];
    report.add("arm_cycle_ratio", ratio, "-",
               goal(ratio <= 1.2, "<= 1.2, the arm adds <= 20 % to the distributed cycle, on " + cores_text) +
                   "; lockstep cycle p50, front/hind/arm (3 subsystems) over front/hind (2)");
  }

  // Core scaling and the projection.
  for (const std::string& robot : robots) {
    const auto two = select([&](const Run& r) { return r.robot == robot && r.mode == "distributed" && r.clock == "lockstep" && r.partition.empty() && !r.one_core && r.admm_iterations == 0 && r.seed == 1; });
    const auto one = select([&](const Run& r) { return r.robot == robot && r.one_core; });
    const auto leg = select([&](const Run& r) { return r.robot == robot && !r.partition.empty(); });
    const std::string k = "scaling." + robot;
    if (!two.empty() && !one.empty()) {
      const double p1 = 1e3 * splitmpc::bench::summarize(one.front()->cycle_s).p50;
      const double p2 = 1e3 * splitmpc::bench::summarize(two.front()->cycle_s).p50;
      const std::string parts = std::to_string(two.front()->subsystems.size()) + " subsystems";
      report.add(k + ".distributed_1core_cycle_p50_ms", p1, "ms", "every process on core 0, " + parts + ", seed 1");
      report.add(k + ".distributed_2core_cycle_p50_ms", p2, "ms", "solver i on core i mod 2, " + parts + ", seed 1");
      report.add(k + ".speedup_2_over_1_core", p1 / p2, "x");
      const Work w1 = uncontended(*one.front());
      char check[160];
      std::snprintf(check, sizeof check, "projection of the 2-core p50 from the 1-core run, against %.1f ms measured", p2);
      report.add("projection." + robot + ".check_2core_from_1core_p50_ms", 1e3 * projectedP50(w1, 2, two.front()->cores),
                 "ms", check);
    }
    for (const auto* set : {&two, &leg}) {
      if (set->empty()) continue;
      const Run& r = *set->front();
      const std::string name = r.partition.empty() ? (robot == "quadruped" ? "front_hind" : "front_hind_arm")
                                                   : r.partition.substr(robot.size() + 1);
      const int S = static_cast<int>(r.subsystems.size());
      if (!r.partition.empty())
        report.add(k + "." + name + "_cycle_p50_ms", 1e3 * splitmpc::bench::summarize(r.cycle_s).p50, "ms",
                   std::to_string(S) + " subsystems on 2 cores, seed 1; fallback " + std::to_string(static_cast<long>(r.fallback)) +
                       " and safe stand " + std::to_string(static_cast<long>(r.safe_stand)) + " of " +
                       std::to_string(r.cycle_s.size()) + " cycles");
      const Work w = uncontended(r);
      for (int P = 1; P <= S; ++P)
        report.add("projection." + robot + "." + name + ".cores_" + std::to_string(P) + "_cycle_p50_ms",
                   1e3 * projectedP50(w, P), "ms",
                   P == 1 ? "projection, not measured: the 2-core run's solve times (fair time sharing inverted) and "
                            "overhead, longest solve first onto the least loaded core; assumes every solve as fast as "
                            "with 2 cores busy (the check figures show how far that holds on this machine)"
                          : "projection");
    }
  }
  double other_max = 0;
  for (const Run& r : runs)
    if (std::isfinite(r.other_cpu)) other_max = std::max(other_max, r.other_cpu);
  report.add("machine.other_cpu_share_max", other_max, "-",
             "largest share of the machine's CPU that processes outside a run used during it (others' work on the same cores)");
  double steal_max = 0;
  for (const Run& r : runs)
    if (std::isfinite(r.steal)) steal_max = std::max(steal_max, r.steal);
  report.add("machine.steal_share_max", steal_max, "-",
             "largest share of the machine's CPU time the host took from this VM during a run (steal; ~0 on a quiet host)");
  report.write(out_dir);
  std::printf("paper: per-run CSV files in %s/<run>/, index %s/runs.csv (plots: scripts/figures)\n", dir.c_str(), dir.c_str());
  return all_ok ? 0 : 1;
}
