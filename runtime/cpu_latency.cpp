#include "runtime/cpu_latency.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace splitmpc::runtime {

CpuLatencyRequest::CpuLatencyRequest(std::int32_t microseconds, const std::string& device) {
  if (microseconds < 0) {
    error_ = "a latency bound of " + std::to_string(microseconds) + " us (expected >= 0)";
    return;
  }
  const int fd = ::open(device.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    error_ = "cannot open " + device + " for writing: " + std::strerror(errno);
    return;
  }
  // The device takes the bound as a binary 32-bit integer.
  if (::write(fd, &microseconds, sizeof microseconds) != static_cast<ssize_t>(sizeof microseconds)) {
    error_ = "cannot write to " + device + ": " + std::strerror(errno);
    ::close(fd);
    return;
  }
  fd_ = fd;
}

CpuLatencyRequest::~CpuLatencyRequest() {
  if (fd_ >= 0) ::close(fd_);
}

std::int64_t CpuLatencyRequest::currentBound(const std::string& device) {
  const int fd = ::open(device.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return -1;
  std::int32_t value = 0;
  const ssize_t got = ::read(fd, &value, sizeof value);
  ::close(fd);
  return got == static_cast<ssize_t>(sizeof value) ? value : -1;
}

}  // namespace splitmpc::runtime
