#pragma once
// The ADMM's subsystem solvers in the calling process (the default transport of AdmmDriver, and the
// reference the process transport is tested against).

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "admm/transport.hpp"
#include "ocp/problem.hpp"
#include "ocp/reference.hpp"
#include "ocp/solver.hpp"

namespace splitmpc::admm {

/// One SubsystemSolver per subsystem in this process; start() runs the job at once.
class InProcessTransport : public SubsystemTransport {
 public:
  /// `problems` must outlive the transport.
  explicit InProcessTransport(const std::vector<const ocp::OcpProblem*>& problems);
  int size() const override { return static_cast<int>(solvers_.size()); }
  void setTick(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const ocp::Reference& reference,
               std::uint64_t tick) override;
  void start(int i, Job job, const ocp::OcpParameters& parameters, int max_iter, std::uint64_t iteration) override;
  const ocp::SolveResult& finish(int i) override;
  const Eigen::VectorXd& plan(int i) const override { return solvers_[static_cast<std::size_t>(i)]->solution(); }
  const ocp::BaseRowPrices& prices(int i) const override { return solvers_[static_cast<std::size_t>(i)]->prices(); }
  ocp::SubsystemSolver& solver(int i) { return *solvers_[static_cast<std::size_t>(i)]; }

 private:
  std::vector<std::unique_ptr<ocp::SubsystemSolver>> solvers_;
  std::vector<ocp::SolveResult> results_;
  std::vector<bool> pending_;
  Eigen::VectorXd q0_, v0_;
  ocp::Reference reference_;
};

}  // namespace splitmpc::admm
