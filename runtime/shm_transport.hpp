#pragma once
// The coordinator's side of the multi-process runtime: an admm::SubsystemTransport whose jobs run
// in solver processes (splitmpc_subsystem_solver, runtime/solver_service.hpp) through the run's
// segment. start() packs the parameters into the subsystem's slot and posts the request; finish()
// waits (bounded) for the answer and takes the plan and status. Every call after construction is
// allocation-free except the error paths.

#include <chrono>
#include <vector>

#include <Eigen/Core>

#include "admm/transport.hpp"
#include "ipc/link.hpp"
#include "ocp/problem.hpp"

namespace splitmpc::runtime {

class ShmTransport : public admm::SubsystemTransport {
 public:
  /// `problems` (partition order, the layout of `link` made from them by layoutSpec) and `link`
  /// must outlive the transport. `timeout`: longest wait for one answer before TransportError.
  ShmTransport(const std::vector<const ocp::OcpProblem*>& problems, ipc::CoordinatorLink& link,
               std::chrono::microseconds timeout);

  int size() const override { return static_cast<int>(problems_.size()); }
  void setTick(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const ocp::Reference& reference,
               std::uint64_t tick) override;
  void publishConsensus(const Eigen::Matrix<double, 6, Eigen::Dynamic>& z,
                        const std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>>& y) override;
  void start(int i, admm::Job job, const ocp::OcpParameters& parameters, int max_iter, std::uint64_t iteration) override;
  const ocp::SolveResult& finish(int i) override;
  const Eigen::VectorXd& plan(int i) const override { return plans_[static_cast<std::size_t>(i)]; }
  const ocp::BaseRowPrices& prices(int i) const override { return prices_[static_cast<std::size_t>(i)]; }

  void abandonPending() override;
  /// Longest wait for the answer to a warm or shift job from now on (shorter once the cold
  /// start-up is done, so that a hung solver is noticed within an MPC cycle or two). Cold jobs
  /// (start-up, the re-solve after a solver was replaced) keep the construction's timeout.
  void setTimeout(std::chrono::microseconds timeout) { timeout_ = timeout; }

 private:
  std::vector<const ocp::OcpProblem*> problems_;
  ipc::CoordinatorLink& link_;
  std::chrono::microseconds timeout_, cold_timeout_;
  std::uint64_t tick_ = 0;
  std::vector<Eigen::VectorXd> plans_;
  // Coupling prices of each subsystem's last accepted plan, as its solver published them.
  std::vector<ocp::BaseRowPrices> prices_;
  std::vector<ocp::SolveResult> results_;
  std::vector<admm::Job> jobs_;
  std::vector<bool> pending_;
  std::vector<std::chrono::steady_clock::time_point> started_;
};

/// "cold", "warm", "shift".
const char* toString(admm::Job job);

}  // namespace splitmpc::runtime
