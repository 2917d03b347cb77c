#include "ipc/link.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>

#include <boost/date_time/posix_time/posix_time_types.hpp>

namespace splitmpc::ipc {

namespace bip = boost::interprocess;

namespace {

boost::posix_time::ptime deadlineAfter(std::chrono::microseconds timeout) {
  // interprocess_semaphore::timed_wait takes an absolute time on CLOCK_REALTIME (as a ptime since
  // the epoch). Built from clock_gettime: boost's microsec_clock goes through gmtime_r, whose first
  // call loads the time-zone file (allocating).
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  static const boost::posix_time::ptime epoch(boost::gregorian::date(1970, 1, 1));
  const std::int64_t now_us = static_cast<std::int64_t>(now.tv_sec) * 1000000 + now.tv_nsec / 1000;
  return epoch + boost::posix_time::microseconds(now_us + std::max<std::int64_t>(0, timeout.count()));
}

Mode modeOf(const detail::SegmentHeader& h) { return static_cast<Mode>(h.mode.load(std::memory_order_acquire)); }

/// Acquires `sem` before `deadline` (true) or times out (false). A wait interrupted by a signal is
/// resumed unless the run's mode turned EXIT meanwhile (false then too; the caller checks the mode).
/// `what` names the semaphore in the error of a failed wait (EINVAL: a corrupt segment).
bool timedWait(bip::interprocess_semaphore& sem, const boost::posix_time::ptime& deadline,
               const detail::SegmentHeader& header, const char* what) {
  if (sem.try_wait()) return true;  // already posted: skip reading the clock
  for (;;) {
    try {
      return sem.timed_wait(deadline);
    } catch (const bip::interprocess_exception& e) {
      if (e.get_native_error() != EINTR) throw IpcError(std::string("wait on the semaphore of slot '") + what + "' failed: " + e.what());
      if (modeOf(header) == Mode::Exit) return false;
    }
  }
}

template <bool W>
ConsensusViews<W> makeConsensusViews(const Segment& s) {
  const LayoutSpec& spec = s.spec();
  const SegmentLayout& L = s.layout();
  using D = std::conditional_t<W, double, const double>;
  using U = std::conditional_t<W, std::uint8_t, const std::uint8_t>;
  using Twist = std::conditional_t<W, TwistView, ConstTwistView>;
  using Vec = std::conditional_t<W, VectorView, ConstVectorView>;
  const Eigen::Index nodes = spec.horizon + 1;
  auto* header = s.at<detail::ConsensusHeader>(L.consensus_header);
  ConsensusViews<W> v{Twist(s.at<D>(L.consensus_twist), 6, nodes),
                      {},
                      Vec(s.at<D>(L.initial_state), spec.initialStateSize()),
                      Vec(s.at<D>(L.references), spec.reference_size),
                      {s.at<U>(L.contact_schedule), spec.horizon + 1, spec.contacts},
                      &header->tick,
                      &header->iteration};
  v.scaled_duals.reserve(L.scaled_duals.size());
  for (std::size_t offset : L.scaled_duals) v.scaled_duals.emplace_back(s.at<D>(offset), 6, nodes);
  return v;
}

}  // namespace

const char* toString(WaitStatus s) {
  switch (s) {
    case WaitStatus::Ok: return "ok";
    case WaitStatus::Timeout: return "timeout";
    case WaitStatus::Exit: return "exit";
  }
  return "?";
}

void setErrorText(char (&field)[kErrorTextSize], const char* text) {
  const std::size_t n = text == nullptr ? 0 : strnlen(text, kErrorTextSize - 1);
  if (n > 0) std::memcpy(field, text, n);
  field[n] = '\0';
}

// --- coordinator ---------------------------------------------------------------------------------

CoordinatorSlot::CoordinatorSlot(const Segment& s, int index)
    : parameters(s.at<double>(s.layout().slots[static_cast<std::size_t>(index)].parameters),
                 s.spec().subsystems[static_cast<std::size_t>(index)].parameter_size),
      primal(s.at<const double>(s.layout().slots[static_cast<std::size_t>(index)].primal),
             s.spec().subsystems[static_cast<std::size_t>(index)].primal_size),
      dual(s.at<const double>(s.layout().slots[static_cast<std::size_t>(index)].dual),
           s.spec().subsystems[static_cast<std::size_t>(index)].dual_size),
      twist(s.at<const double>(s.layout().slots[static_cast<std::size_t>(index)].twist), 6, s.spec().horizon + 1),
      prices(s.at<const double>(s.layout().slots[static_cast<std::size_t>(index)].prices),
             s.spec().subsystems[static_cast<std::size_t>(index)].price_size),
      name_(s.spec().subsystems[static_cast<std::size_t>(index)].name),
      slot_(&s.slotHeader(index)),
      header_(&s.header()) {}

void CoordinatorSlot::postRequest(Command command, std::uint64_t iteration, std::uint64_t tick, int max_iterations) {
  slot_->request.command = command;
  slot_->request.max_iterations = max_iterations;
  slot_->request.iteration = iteration;
  slot_->request.tick = tick;
  slot_->request_seq.store(slot_->request_seq.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  slot_->request_posted.post();
}

WaitStatus CoordinatorSlot::waitResponse(std::chrono::microseconds timeout) {
  const std::uint64_t expected = slot_->request_seq.load(std::memory_order_relaxed);
  const auto deadline = deadlineAfter(timeout);
  for (;;) {
    if (!timedWait(slot_->response_posted, deadline, *header_, name_.c_str()))
      return modeOf(*header_) == Mode::Exit ? WaitStatus::Exit : WaitStatus::Timeout;
    if (slot_->response_seq.load(std::memory_order_acquire) == expected) return WaitStatus::Ok;
    // A late answer to an earlier request that timed out: drop it and keep waiting.
  }
}

std::uint64_t CoordinatorSlot::requestSeq() const { return slot_->request_seq.load(std::memory_order_relaxed); }
std::uint64_t CoordinatorSlot::responseSeq() const { return slot_->response_seq.load(std::memory_order_acquire); }
pid_t CoordinatorSlot::solverPid() const { return slot_->solver_pid.load(std::memory_order_relaxed); }
std::uint64_t CoordinatorSlot::heartbeat() const { return slot_->heartbeat.load(std::memory_order_relaxed); }

CoordinatorLink::CoordinatorLink(const std::string& run_id, const LayoutSpec& spec)
    : segment_(Segment::create(run_id, spec)), consensus_(makeConsensusViews<true>(segment_)) {
  slots_.reserve(spec.subsystems.size());
  for (int i = 0; i < static_cast<int>(spec.subsystems.size()); ++i) slots_.push_back(CoordinatorSlot(segment_, i));
}

int CoordinatorLink::indexOf(const std::string& name) const {
  for (std::size_t i = 0; i < slots_.size(); ++i)
    if (slots_[i].name() == name) return static_cast<int>(i);
  return -1;
}

Mode CoordinatorLink::mode() const { return modeOf(segment_.header()); }

void CoordinatorLink::requestExit() {
  segment_.header().mode.store(static_cast<std::uint32_t>(Mode::Exit), std::memory_order_release);
  for (CoordinatorSlot& s : slots_) s.postRequest(Command::Exit, 0, 0);
}

void CoordinatorLink::setError(const char* text) { setErrorText(segment_.header().coordinator_error, text); }

// --- solver --------------------------------------------------------------------------------------

namespace {
int subsystemIndex(const LayoutSpec& spec, const std::string& name, const std::string& segment) {
  for (std::size_t i = 0; i < spec.subsystems.size(); ++i)
    if (spec.subsystems[i].name == name) return static_cast<int>(i);
  throw IpcError(segment + ": subsystem '" + name + "' is not in partition " + spec.partitionName() +
                 " (expected one of its names)");
}
}  // namespace

const SegmentLayout::Slot& slotLayout(const Segment& s, int i) { return s.layout().slots[static_cast<std::size_t>(i)]; }
const SubsystemSpec& subsystemOf(const Segment& s, int i) { return s.spec().subsystems[static_cast<std::size_t>(i)]; }

SolverLink::SolverLink(const std::string& run_id, const LayoutSpec& spec, const std::string& subsystem)
    : segment_(Segment::attach(run_id, spec)),
      index_(subsystemIndex(spec, subsystem, "segment " + segment_.name())),
      slot_(&segment_.slotHeader(index_)),
      parameters(segment_.at<const double>(slotLayout(segment_, index_).parameters),
                 subsystemOf(segment_, index_).parameter_size),
      primal(segment_.at<double>(slotLayout(segment_, index_).primal), subsystemOf(segment_, index_).primal_size),
      dual(segment_.at<double>(slotLayout(segment_, index_).dual), subsystemOf(segment_, index_).dual_size),
      twist(segment_.at<double>(slotLayout(segment_, index_).twist), 6, spec.horizon + 1),
      prices(segment_.at<double>(slotLayout(segment_, index_).prices), subsystemOf(segment_, index_).price_size),
      consensus_(makeConsensusViews<false>(segment_)) {
  // Claim the slot: free (0), or left by a solver that died.
  const pid_t me = ::getpid();
  std::int32_t holder = slot_->solver_pid.load(std::memory_order_acquire);
  for (;;) {
    if (holder != 0 && processAlive(holder, 0))
      throw IpcError("segment " + segment_.name() + ": slot '" + subsystem + "' is claimed by solver pid " +
                     std::to_string(holder) + ", which is running (expected one solver per subsystem)");
    if (slot_->solver_pid.compare_exchange_weak(holder, me, std::memory_order_acq_rel)) break;
  }
  // Requests posted before this solver attached were meant for a predecessor: serve only new ones.
  answered_seq_ = slot_->response_seq.load(std::memory_order_acquire);
}

SolverLink::~SolverLink() {
  std::int32_t me = ::getpid();
  slot_->solver_pid.compare_exchange_strong(me, 0, std::memory_order_acq_rel);
}

WaitStatus SolverLink::waitRequest(std::chrono::microseconds timeout) {
  slot_->heartbeat.fetch_add(1, std::memory_order_relaxed);
  const auto deadline = deadlineAfter(timeout);
  for (;;) {
    if (mode() == Mode::Exit) return WaitStatus::Exit;
    if (!timedWait(slot_->request_posted, deadline, segment_.header(), subsystemOf(segment_, index_).name.c_str()))
      return mode() == Mode::Exit ? WaitStatus::Exit : WaitStatus::Timeout;
    const std::uint64_t seq = slot_->request_seq.load(std::memory_order_acquire);
    if (seq == answered_seq_) continue;  // an extra post (e.g. the EXIT wake-up) for nothing new
    request_ = slot_->request;
    request_seq_ = seq;
    if (request_.command == Command::Exit) return WaitStatus::Exit;
    return WaitStatus::Ok;
  }
}

void SolverLink::postResponse() {
  slot_->status.iteration = request_.iteration;
  slot_->status.tick = request_.tick;
  answered_seq_ = request_seq_;
  slot_->response_seq.store(request_seq_, std::memory_order_release);
  slot_->response_posted.post();
}

Mode SolverLink::mode() const { return modeOf(segment_.header()); }

bool SolverLink::coordinatorAlive() const {
  const detail::Preamble& p = segment_.header().preamble;
  return processAlive(p.coordinator_pid, p.coordinator_start_ticks);
}

const char* SolverLink::coordinatorError() const { return segment_.header().coordinator_error; }

}  // namespace splitmpc::ipc
