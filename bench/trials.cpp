// Benchmark suite "trials" (issue 8, not in CI): seeded 5 s push trials per robot, as in the
// paper: the demo's processes (simulator, coordinator, solver processes) in lockstep, trot at
// 0.3 m/s, random pushes every 2 s up to the simulator's bound for the robot (30 N for the paper's
// two, 1.47 N/kg for the published ones: config/simulator.yaml, a robot YAML's tuning), a robot
// with an end-effector (quadruped_arm, anymal_kinova) with its spiral, as in scripts/demo. Each
// trial runs scripts/lib/demo-inside.sh in its own private network namespace and reads the run's
// summary.json. Figures: <robot>.trials_fallen, <robot>.trials_mean_velocity (mean over trials),
// <robot>.trials_velocity_error_max (worst |mean velocity - commanded| / commanded),
// <robot>.trials_ee_rms_error_max_m (robots with an end-effector), <robot>.trials_max_tilt_median_rad and _worst_rad (the
// largest roll or pitch of a trial: median and largest over the trials).
//
//   splitmpc_bench_trials [--out DIR] [--trials N (default 100)] [--mode centralized|distributed]
//                         [--robots quadruped,quadruped_arm]
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/report.hpp"
#include "model/robot_description.hpp"

int main(int argc, char** argv) {
  using splitmpc::bench::argValue;
  const std::string source = SPLITMPC_SOURCE_DIR, build = SPLITMPC_BUILD_DIR;
  if (const int rc = splitmpc::bench::checkArguments(
          argc, argv, "trials", "Seeded 5 s trot trials with random pushes through the demo's processes, per robot.",
          {{"--trials", "N", "seeds 1..N per robot (default 100)"},
           {"--mode", "MODE", "centralized (default) or distributed"},
           {"--robots", "LIST", "comma-separated robots (default quadruped,quadruped_arm)"}});
      rc >= 0)
    return rc;
  int trials = 0;
  try {
    trials = static_cast<int>(splitmpc::bench::numberArgument(argc, argv, "--trials", 100, 1, 100000, true));
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "splitmpc_bench_trials: %s\n", e.what());
    return 2;
  }
  const std::string mode = argValue(argc, argv, "--mode", "centralized");
  std::vector<std::string> robots;
  {
    std::stringstream ss(argValue(argc, argv, "--robots", "quadruped,quadruped_arm"));
    std::string r;
    while (std::getline(ss, r, ',')) robots.push_back(r);
  }
  if (mode != "centralized" && mode != "distributed") {
    std::fprintf(stderr, "splitmpc_bench_trials: --mode %s: expected centralized or distributed\n", mode.c_str());
    return 2;
  }
  for (const std::string& r : robots)
    if (!std::filesystem::exists(source + "/config/robots/" + r + ".yaml")) {
      std::fprintf(stderr, "splitmpc_bench_trials: --robots: no robot '%s' (expected names of config/robots/*.yaml)\n",
                   r.c_str());
      return 2;
    }
  const double commanded = 0.3;
  splitmpc::bench::Report report("trials", 2);
  for (const std::string& robot : robots) {
    int fallen = 0, completed = 0;
    double velocity_sum = 0.0, worst_velocity_error = 0.0, worst_ee = 0.0, push = -1.0;  // N, -1: not read
    std::vector<double> tilts;  // largest roll or pitch of each completed trial, rad
    bool has_arm = false;
    try {
      has_arm = !splitmpc::model::loadRobotDescription(source + "/config/robots/" + robot + ".yaml").end_effectors.empty();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "splitmpc_bench_trials: --robots: %s\n", e.what());
      return 2;
    }
    for (int seed = 1; seed <= trials; ++seed) {
      const std::string dir = build + "/bench/trials/" + robot + "_" + std::to_string(seed);
      const std::string ee = has_arm ? " --ee-task spiral" : "";
      const std::string cmd = "mkdir -p '" + dir + "' && cd '" + source + "' && SPLITMPC_BUILD='" + build +
                              "' scripts/netns-run bash scripts/lib/demo-inside.sh '" + dir + "' " + robot +
                              " '' --mode " + mode + " --gait trot --velocity 0.3,0" + ee +
                              " --run-id trials_" + std::to_string(::getpid()) + " -- --duration 5 --seed " +
                              std::to_string(seed) + " --clock lockstep > '" + dir + "/out.txt' 2>&1";
      const int rc = std::system(cmd.c_str());
      const std::string s = "\n" + splitmpc::bench::readFile(dir + "/summary.json");
      const double fell = splitmpc::bench::summaryValue(s, "fell"), v = splitmpc::bench::summaryValue(s, "mean_velocity"), e = splitmpc::bench::summaryValue(s, "ee_rms_error_m");
      const bool ok = rc == 0 && std::isfinite(fell) && std::isfinite(v);
      if (!ok) {
        std::fprintf(stderr, "trials: %s seed %d did not complete (exit %d); see %s/out.txt\n", robot.c_str(), seed,
                     rc, dir.c_str());
        ++fallen;  // a run that did not complete counts as a failure
        continue;
      }
      ++completed;
      fallen += fell > 0.5 ? 1 : 0;
      velocity_sum += v;
      worst_velocity_error = std::max(worst_velocity_error, std::abs(v - commanded) / commanded);
      if (std::isfinite(e)) worst_ee = std::max(worst_ee, e);
      if (const double t = splitmpc::bench::summaryValue(s, "max_tilt_rad", 4); std::isfinite(t)) tilts.push_back(t);
      if (const double f = splitmpc::bench::summaryValue(s, "push_max_force_n", 4); std::isfinite(f)) push = std::max(push, f);
      std::printf("trials: %s seed %d: fell %s, mean velocity %.3f m/s%s\n", robot.c_str(), seed,
                  fell > 0.5 ? "yes" : "no", v, std::isfinite(e) ? (", ee RMS " + std::to_string(e) + " m").c_str() : "");
      std::fflush(stdout);
    }
    char push_text[32];
    if (push >= 0.0) std::snprintf(push_text, sizeof push_text, "%.3g N", push);  // the simulator's bound for this robot
    else std::snprintf(push_text, sizeof push_text, "an unknown force");          // no summary had it
    const std::string what = std::to_string(trials) + " seeded 5 s trials, " + mode + ", trot at 0.3 m/s, pushes up to " + push_text;
    report.add(robot + ".trials_fallen", fallen, "trials", what + "; goal 0: " + (fallen == 0 ? "met" : "not met"));
    report.add(robot + ".trials_mean_velocity", completed ? velocity_sum / completed : 0.0, "m/s", "commanded 0.3");
    report.add(robot + ".trials_velocity_error_max", worst_velocity_error, "-", "worst |mean - commanded| / commanded");
    if (has_arm) report.add(robot + ".trials_ee_rms_error_max_m", worst_ee, "m", "worst trial; goal <= 0.03");
    std::sort(tilts.begin(), tilts.end());
    report.add(robot + ".trials_max_tilt_median_rad", tilts.empty() ? 0.0 : tilts[tilts.size() / 2], "rad",
               "median over trials of the largest roll or pitch of a trial");
    report.add(robot + ".trials_max_tilt_worst_rad", tilts.empty() ? 0.0 : tilts.back(), "rad", "largest roll or pitch of any trial");
  }
  report.write(splitmpc::bench::outputDir(argc, argv));
  return 0;
}
