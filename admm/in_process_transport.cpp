#include "admm/in_process_transport.hpp"

#include <stdexcept>
#include <string>

namespace splitmpc::admm {

InProcessTransport::InProcessTransport(const std::vector<const ocp::OcpProblem*>& problems) {
  for (const ocp::OcpProblem* p : problems) solvers_.push_back(std::make_unique<ocp::SubsystemSolver>(*p));
  results_.resize(problems.size());
  pending_.assign(problems.size(), false);
}

void InProcessTransport::setTick(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const ocp::Reference& reference,
                                 std::uint64_t) {
  q0_ = q0;
  v0_ = v0;
  reference_ = reference;
}

void InProcessTransport::start(int i, Job job, const ocp::OcpParameters& parameters, int max_iter, std::uint64_t) {
  const auto ui = static_cast<std::size_t>(i);
  if (pending_[ui]) throw std::logic_error("InProcessTransport: a job of subsystem " + std::to_string(i) + " is pending");
  pending_[ui] = true;
  ocp::SubsystemSolver& s = *solvers_[ui];
  switch (job) {
    case Job::Shift:
      s.shift();
      results_[ui] = ocp::SolveResult{};
      results_[ui].accepted = true;
      results_[ui].status = Ipopt::Solve_Succeeded;
      break;
    case Job::Cold:
      s.reset();
      results_[ui] = s.solve(q0_, v0_, reference_, parameters, ocp::StartMode::Cold, max_iter);
      break;
    case Job::Warm:
      results_[ui] = s.solve(q0_, v0_, reference_, parameters, ocp::StartMode::Warm, max_iter);
      break;
  }
}

const ocp::SolveResult& InProcessTransport::finish(int i) {
  const auto ui = static_cast<std::size_t>(i);
  if (!pending_[ui]) throw std::logic_error("InProcessTransport: no job of subsystem " + std::to_string(i) + " started");
  pending_[ui] = false;
  return results_[ui];
}

}  // namespace splitmpc::admm
