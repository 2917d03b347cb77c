// CpuLatencyRequest (runtime/cpu_latency.hpp): while held, the kernel's CPU latency bound is the
// requested 0 us; a device that cannot be opened or a negative bound is reported, not thrown. (The
// bound after the release is not checked: it is the smallest request of every process, and tests
// running beside this one start coordinators that hold their own.)
#include <catch2/catch.hpp>

#include "runtime/cpu_latency.hpp"

using splitmpc::runtime::CpuLatencyRequest;

TEST_CASE("cpu latency: the request holds the kernel's bound at 0 us while it lives", "[cpu_latency]") {
  if (CpuLatencyRequest::currentBound() < 0) {
    WARN(CpuLatencyRequest::kDevice << " cannot be read here (not Linux, or no permission); test skipped");
    return;
  }
  CpuLatencyRequest request(0);
  if (!request.held()) {
    WARN("the request is not held: " << request.error() << "; test skipped");
    return;
  }
  CHECK(request.error().empty());
  CHECK(CpuLatencyRequest::currentBound() == 0);
}

TEST_CASE("cpu latency: a missing device or a negative bound is reported", "[cpu_latency]") {
  const CpuLatencyRequest missing(0, "/nonexistent/cpu_dma_latency");
  CHECK_FALSE(missing.held());
  CHECK(missing.error().find("/nonexistent/cpu_dma_latency") != std::string::npos);
  CHECK(CpuLatencyRequest::currentBound("/nonexistent/cpu_dma_latency") == -1);
  const CpuLatencyRequest negative(-5);
  CHECK_FALSE(negative.held());
  CHECK(negative.error().find("-5") != std::string::npos);
}
