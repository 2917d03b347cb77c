#pragma once
// Helpers of the ipc tests: layout specs derived from the project's robots and a partition given
// by name prefixes, unique run ids, seeded data, and RAII guards that remove segments and reap
// forked children even when a test fails.
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ipc/layout_spec.hpp"
#include "ipc/segment.hpp"
#include "model/robot_description.hpp"

namespace splitmpc::test {

/// A subsystem given by the prefixes of the joint and contact names it owns (e.g. {"LF", "RF"}).
struct PartSpec {
  std::string name;
  std::vector<std::string> prefixes;
};

inline bool hasPrefix(const std::string& s, const std::vector<std::string>& prefixes) {
  for (const std::string& p : prefixes)
    if (s.rfind(p, 0) == 0) return true;
  return false;
}

/// The spec of `robot` split into `parts` with horizon N. Sizes follow the subsystem OCP's layout
/// (ocp/layout.hpp): per node x = [q_base 7, q_own n, v_base 6, v_own n], per interval
/// u = [tau_own n, lambda 3c]; rows per interval (6 + n) + (7 + n) + 4c + 4c. Parameters: the other
/// subsystems' primal trajectories plus the consensus target and the own scaled dual ((N+1) x 6
/// each). References: base pose and twist per node ((N+1) x 13).
inline ipc::LayoutSpec specFor(const std::string& robot_name, const std::vector<PartSpec>& parts, int N) {
  const model::RobotDescription robot = model::loadRobotDescription(model::robotYamlPath(robot_name));
  ipc::LayoutSpec spec;
  spec.robot = robot.name;
  spec.nq = robot.nq();
  spec.nv = robot.nv();
  spec.horizon = N;
  spec.contacts = static_cast<int>(robot.contacts.size());
  spec.reference_size = (static_cast<std::int64_t>(N) + 1) * 13;
  for (const PartSpec& part : parts) {
    std::int64_t n = 0, c = 0;
    for (const std::string& j : robot.joints) n += hasPrefix(j, part.prefixes) ? 1 : 0;
    for (const auto& contact : robot.contacts) c += hasPrefix(contact.name, part.prefixes) ? 1 : 0;
    ipc::SubsystemSpec s;
    s.name = part.name;
    s.primal_size = (N + 1) * (13 + 2 * n) + N * (n + 3 * c);
    s.dual_size = N * ((6 + n) + (7 + n) + 8 * c);
    s.price_size = (N + 1) * (2 * robot.nj() + 13) + N * (robot.nj() + 6 + 3 * static_cast<std::int64_t>(robot.contacts.size()));
    spec.subsystems.push_back(s);
  }
  std::int64_t total_primal = 0;
  for (const auto& s : spec.subsystems) total_primal += s.primal_size;
  for (auto& s : spec.subsystems) s.parameter_size = total_primal - s.primal_size + 2 * spec.baseTwistSize();
  return spec;
}

inline std::vector<PartSpec> frontHind() { return {{"front", {"LF", "RF"}}, {"hind", {"LH", "RH"}}}; }
inline std::vector<PartSpec> leftRight() { return {{"left", {"LF", "LH"}}, {"right", {"RF", "RH"}}}; }
inline std::vector<PartSpec> frontHindArm() {
  return {{"front", {"LF", "RF"}}, {"hind", {"LH", "RH"}}, {"arm", {"arm"}}};
}

/// A run id unique to this process and call ("t<pid>_<tag>_<k>"), so parallel tests never collide.
inline std::string uniqueRunId(const std::string& tag) {
  static int counter = 0;
  return "t" + std::to_string(::getpid()) + "_" + tag + "_" + std::to_string(counter++);
}

/// True if /dev/shm holds the segment of `run_id`.
inline bool segmentExists(const std::string& run_id) {
  struct stat st {};
  return ::stat(("/dev/shm/" + ipc::segmentName(run_id)).c_str(), &st) == 0;
}

/// Removes the segment of a run id when the test leaves its scope (also on failure).
struct SegmentGuard {
  explicit SegmentGuard(std::string id) : run_id(std::move(id)) {}
  ~SegmentGuard() { ::shm_unlink(("/" + ipc::segmentName(run_id)).c_str()); }
  SegmentGuard(const SegmentGuard&) = delete;
  SegmentGuard& operator=(const SegmentGuard&) = delete;
  std::string run_id;
};

/// Kills (SIGKILL) and reaps a forked child still running when the test leaves its scope.
struct ChildGuard {
  explicit ChildGuard(pid_t p) : pid(p) {}
  ~ChildGuard() {
    if (pid > 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
  }
  /// Waits for the child and returns its exit code (-signal if killed by a signal).
  int wait() {
    int status = 0;
    ::waitpid(pid, &status, 0);
    pid = -1;
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    if (WIFSIGNALED(status)) return -WTERMSIG(status);
    return -1000;
  }
  ChildGuard(const ChildGuard&) = delete;
  ChildGuard& operator=(const ChildGuard&) = delete;
  pid_t pid;
};

/// Deterministic content for exchange k of array `stream` (uniform in [-1, 1]).
/// `out` is any contiguous Eigen object (vector or twist view).
template <typename V>
void fillSeeded(V&& out, std::uint64_t k, std::uint32_t stream) {
  std::mt19937_64 rng(k * 1000003ull + stream);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Eigen::Index i = 0; i < out.size(); ++i) out.data()[i] = u(rng);
}

/// True if `v` holds exactly what fillSeeded(., k, stream) writes (bytes copied: exact equality).
template <typename V>
bool matchesSeeded(const V& v, std::uint64_t k, std::uint32_t stream) {
  std::mt19937_64 rng(k * 1000003ull + stream);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (v.data()[i] != u(rng)) return false;
  return true;
}

}  // namespace splitmpc::test
