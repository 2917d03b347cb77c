#pragma once
// Adds the wall time of a scope to a counter, in seconds (steady_clock: no allocation).

#include <chrono>

namespace splitmpc::ocp {

class ScopedTimer {
 public:
  explicit ScopedTimer(double& seconds) : acc_(seconds), t0_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { acc_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& acc_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace splitmpc::ocp
