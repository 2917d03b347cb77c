#include "runtime/process_runtime.hpp"

#include <stdexcept>

namespace splitmpc::runtime {

ProcessRuntime::ProcessRuntime(const Run& run, RuntimeOptions options) : run_(run), options_(std::move(options)) {}

ProcessRuntime::~ProcessRuntime() { shutdown(); }

admm::TransportFactory ProcessRuntime::transportFactory() {
  return [this](const std::vector<const ocp::OcpProblem*>& problems) -> std::unique_ptr<admm::SubsystemTransport> {
    if (link_) throw std::logic_error("ProcessRuntime: the transport factory was used twice");
    link_ = std::make_unique<ipc::CoordinatorLink>(options_.run_id, layoutSpec(problems));
    SolverLaunch launch;
    launch.executable = options_.executable;
    launch.config = run_.config;
    launch.run_id = options_.run_id;
    launch.cores = options_.cores;
    launch.log_dir = options_.log_dir;
    std::vector<std::string> names;
    for (const ocp::OcpProblem* p : problems) names.push_back(p->subsystem.name);
    processes_ = std::make_unique<SolverProcesses>(launch, names);
    processes_->waitAttached(*link_, options_.attach_timeout);
    auto t = std::make_unique<ShmTransport>(problems, *link_,
                                            std::chrono::duration_cast<std::chrono::microseconds>(options_.answer_timeout));
    transport_ = t.get();
    return t;
  };
}

double ProcessRuntime::restartSolver(int i) {
  if (!link_ || !processes_) throw std::logic_error("ProcessRuntime::restartSolver before the transport was made");
  const auto t0 = std::chrono::steady_clock::now();
  processes_->restart(i, *link_, options_.attach_timeout);
  ++restarts_;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int ProcessRuntime::shutdown(std::chrono::milliseconds grace) {
  int signalled = 0;
  if (link_) link_->requestExit();
  if (processes_) signalled = processes_->stop(grace);
  processes_.reset();
  link_.reset();  // removes the segment
  transport_ = nullptr;
  return signalled;
}

}  // namespace splitmpc::runtime
