#include "runtime/shm_transport.hpp"

#include <algorithm>
#include <string>

#include "ipc/segment.hpp"

#include "ocp/packing.hpp"

namespace splitmpc::runtime {

const char* toString(admm::Job job) {
  switch (job) {
    case admm::Job::Cold: return "cold";
    case admm::Job::Warm: return "warm";
    case admm::Job::Shift: return "shift";
  }
  return "?";
}

namespace {
constexpr std::chrono::microseconds kSlice{20000};  // liveness and EXIT checks while waiting

ipc::Command commandOf(admm::Job job) {
  switch (job) {
    case admm::Job::Cold: return ipc::Command::Cold;
    case admm::Job::Warm: return ipc::Command::Solve;
    case admm::Job::Shift: return ipc::Command::Shift;
  }
  return ipc::Command::None;
}
}  // namespace

ShmTransport::ShmTransport(const std::vector<const ocp::OcpProblem*>& problems, ipc::CoordinatorLink& link,
                           std::chrono::microseconds timeout)
    : problems_(problems), link_(link), timeout_(timeout), cold_timeout_(timeout) {
  if (link_.numSubsystems() != size())
    throw std::invalid_argument("ShmTransport: the segment has " + std::to_string(link_.numSubsystems()) +
                                " subsystem slots for " + std::to_string(size()) + " problems");
  for (int i = 0; i < size(); ++i) {
    const ocp::OcpProblem& p = *problems_[static_cast<std::size_t>(i)];
    if (link_.slot(i).name() != p.subsystem.name || link_.slot(i).primal.size() != p.layout.numVariables() ||
        link_.slot(i).parameters.size() != ocp::packedParameterSize(p) ||
        link_.slot(i).prices.size() != ocp::packedPriceSize(p))
      throw std::invalid_argument("ShmTransport: slot " + std::to_string(i) + " (" + link_.slot(i).name() +
                                  ") was not made for subsystem " + p.subsystem.name);
    plans_.push_back(Eigen::VectorXd::Zero(p.layout.numVariables()));
    prices_.push_back(ocp::makeBaseRowPrices(p));
  }
  results_.resize(problems_.size());
  jobs_.assign(problems_.size(), admm::Job::Warm);
  pending_.assign(problems_.size(), false);
  started_.resize(problems_.size());
}

void ShmTransport::setTick(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const ocp::Reference& reference,
                           std::uint64_t tick) {
  const ocp::OcpProblem& p0 = *problems_.front();
  const model::Model& md = p0.model;
  if (q0.size() != md.nq || v0.size() != md.nv)
    throw std::invalid_argument("ShmTransport::setTick: state sizes " + std::to_string(q0.size()) + ", " +
                                std::to_string(v0.size()) + " (expected nq " + std::to_string(md.nq) + ", nv " +
                                std::to_string(md.nv) + ")");
  for (bool pending : pending_)
    if (pending) throw std::logic_error("ShmTransport::setTick while a job is pending");
  auto& c = link_.consensus();
  c.initial_state.head(md.nq) = q0;
  c.initial_state.tail(md.nv) = v0;
  ocp::packReference(md, p0.layout.N, reference, c.references.data());
  for (Eigen::Index k = 0; k < c.contact_schedule.rows(); ++k)
    for (Eigen::Index j = 0; j < c.contact_schedule.cols(); ++j) c.contact_schedule(k, j) = reference.stance(j, k) ? 1 : 0;
  *c.tick = tick;
  tick_ = tick;
}

void ShmTransport::publishConsensus(const Eigen::Matrix<double, 6, Eigen::Dynamic>& z,
                                    const std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>>& y) {
  auto& c = link_.consensus();
  c.twist = z;
  for (std::size_t i = 0; i < y.size() && i < c.scaled_duals.size(); ++i) c.scaled_duals[i] = y[i];
}

void ShmTransport::start(int i, admm::Job job, const ocp::OcpParameters& parameters, int max_iter,
                         std::uint64_t iteration) {
  const auto ui = static_cast<std::size_t>(i);
  if (pending_[ui]) throw std::logic_error("ShmTransport: a job of subsystem " + link_.slot(i).name() + " is pending");
  ipc::CoordinatorSlot& slot = link_.slot(i);
  if (job != admm::Job::Shift) ocp::packParameters(*problems_[ui], parameters, slot.parameters.data());
  *link_.consensus().iteration = iteration;
  jobs_[ui] = job;
  pending_[ui] = true;
  started_[ui] = std::chrono::steady_clock::now();
  slot.postRequest(commandOf(job), iteration, tick_, max_iter);
}

const ocp::SolveResult& ShmTransport::finish(int i) {
  const auto ui = static_cast<std::size_t>(i);
  ipc::CoordinatorSlot& slot = link_.slot(i);
  if (!pending_[ui]) throw std::logic_error("ShmTransport: no job of subsystem " + slot.name() + " started");
  pending_[ui] = false;
  // Waits in slices so that an ending run (mode EXIT, set by a signal handler) or a solver that
  // died is noticed at once rather than after the whole timeout.
  // Cold jobs (start-up, the re-solve after a restart) take as long as the first solves may;
  // the hung-solver timeout applies to warm and shift jobs.
  const std::chrono::microseconds limit = jobs_[ui] == admm::Job::Cold ? cold_timeout_ : timeout_;
  const auto deadline = started_[ui] + limit;
  for (;;) {
    const auto now = std::chrono::steady_clock::now();
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
    const ipc::WaitStatus w = slot.waitResponse(std::max(std::chrono::microseconds(0), std::min(left, kSlice)));
    if (w == ipc::WaitStatus::Ok) break;
    if (w == ipc::WaitStatus::Exit || link_.mode() == ipc::Mode::Exit)
      throw admm::TransportError("subsystem " + slot.name() + ": the run is ending (mode EXIT) during its " +
                                 toString(jobs_[ui]) + " job");  // no subsystem at fault
    const pid_t pid = slot.solverPid();
    if (pid == 0 || !ipc::processAlive(pid, 0))
      throw admm::TransportError("subsystem " + slot.name() + ": its solver " +
                                     (pid == 0 ? std::string("detached") : "(pid " + std::to_string(pid) + ") died") +
                                     " during its " + toString(jobs_[ui]) + " job",
                                 i);
    if (std::chrono::steady_clock::now() >= deadline)
      throw admm::TransportError("subsystem " + slot.name() + ": no answer to its " + toString(jobs_[ui]) +
                                     " job within " + std::to_string(limit.count() / 1000) + " ms (solver pid " +
                                     std::to_string(pid) + ")",
                                 i);
  }
  const ipc::Status& st = slot.status();
  if (st.error[0] != '\0')
    throw admm::TransportError("subsystem " + slot.name() + ": the solver failed its " + toString(jobs_[ui]) +
                                   " job: " + st.error,
                               i);
  ocp::SolveResult& r = results_[ui];
  r.status = static_cast<Ipopt::ApplicationReturnStatus>(st.ipopt_status);
  r.iterations = st.iterations;
  r.primal_infeasibility = st.primal_infeasibility;
  r.objective = st.objective;
  r.accepted = st.accepted != 0;
  r.warm = st.warm != 0;
  r.solve_seconds = st.solve_time_s;
  r.eval_seconds = st.eval_time_s;
  plans_[ui] = slot.primal;
  if (slot.prices.size() > 0 && r.accepted && jobs_[ui] != admm::Job::Shift)
    ocp::unpackPrices(*problems_[ui], slot.prices.data(), prices_[ui]);
  return r;
}

void ShmTransport::abandonPending() {
  for (int i = 0; i < size(); ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (!pending_[ui]) continue;
    pending_[ui] = false;
    // A live solver answers within its solve; a late answer is dropped by the sequence numbers.
    link_.slot(i).waitResponse(std::min(timeout_, std::chrono::microseconds(200000)));
  }
}

}  // namespace splitmpc::runtime
