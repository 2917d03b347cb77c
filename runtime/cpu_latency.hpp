#pragma once
// A request to the kernel's power-management QoS that idle CPUs wake up within a bound, held for
// the object's lifetime: the real-time practice of writing the bound (here 0 us) to
// /dev/cpu_dma_latency and keeping the file open. With a bound of 0 an idle CPU polls instead of
// halting, so that a solver process or the simulator waiting for its next period resumes at once;
// in a virtual machine a halted virtual CPU also gives its physical one back to the host, and
// getting it back costs a wake-up of the host's scheduler on every wait.
//
// Needs write access to the device (root); without it the request is not held and error() says
// why. The kernel drops the request when the file is closed, also when the process dies.

#include <cstdint>
#include <string>

namespace splitmpc::runtime {

class CpuLatencyRequest {
 public:
  /// Requests that idle CPUs resume within `microseconds` (>= 0), through `device`.
  explicit CpuLatencyRequest(std::int32_t microseconds = 0, const std::string& device = kDevice);
  ~CpuLatencyRequest();
  CpuLatencyRequest(const CpuLatencyRequest&) = delete;
  CpuLatencyRequest& operator=(const CpuLatencyRequest&) = delete;

  bool held() const { return fd_ >= 0; }
  /// Why the request is not held (empty when it is).
  const std::string& error() const { return error_; }

  /// The bound the kernel applies now (the smallest request of every process), read from
  /// `device`; -1 if it cannot be read.
  static std::int64_t currentBound(const std::string& device = kDevice);

  static constexpr const char* kDevice = "/dev/cpu_dma_latency";

 private:
  int fd_ = -1;
  std::string error_;
};

}  // namespace splitmpc::runtime
