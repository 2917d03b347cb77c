#include "ipc/segment.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <new>
#include <utility>

#include <boost/interprocess/shared_memory_object.hpp>

namespace splitmpc::ipc {

namespace bip = boost::interprocess;

namespace {

void copyText(char* dst, std::size_t capacity, const std::string& src) {
  const std::size_t n = std::min(src.size(), capacity - 1);
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

std::string textOf(const char* src, std::size_t capacity) { return std::string(src, strnlen(src, capacity)); }

std::string hex(std::uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%016" PRIx64, v);
  return buf;
}

std::string wallTime(std::int64_t ns) {
  const std::time_t t = static_cast<std::time_t>(ns / 1000000000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

std::int64_t realtimeNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// --- the table of segments this process owns, for removeOwnedSegmentsFromSignal -----------------

constexpr int kSignalEntries = 16;     // segments owned at once by one process (tests create several)
constexpr int kSignalSlots = 32;       // slots posted per segment (a partition has far fewer)
constexpr int kFree = 0, kClaimed = 1, kActive = 2;

struct SignalEntry {
  std::atomic<int> state{kFree};
  char shm_name[kMaxRunIdLength + 16];  // "/splitmpc_<run_id>"
  detail::SegmentHeader* header;
  detail::SlotHeader* slots[kSignalSlots];
  int num_slots;
};
SignalEntry g_signal_entries[kSignalEntries];

int registerForSignal(const Segment& s) {
  for (int e = 0; e < kSignalEntries; ++e) {
    int expected = kFree;
    SignalEntry& entry = g_signal_entries[e];
    if (!entry.state.compare_exchange_strong(expected, kClaimed)) continue;
    copyText(entry.shm_name, sizeof entry.shm_name, "/" + s.name());
    entry.header = &s.header();
    entry.num_slots = std::min<int>(kSignalSlots, static_cast<int>(s.spec().subsystems.size()));
    for (int i = 0; i < entry.num_slots; ++i) entry.slots[i] = &s.slotHeader(i);
    entry.state.store(kActive, std::memory_order_release);
    return e;
  }
  return -1;  // table full: the segment is still removed by its destructor
}

void unregisterForSignal(int e) {
  if (e >= 0) g_signal_entries[e].state.store(kFree, std::memory_order_release);
}

// --- reading an existing segment ------------------------------------------------------------------

/// The spec stored in a segment of the current layout version (header and records).
LayoutSpec storedSpec(const detail::SegmentHeader& h, const detail::SubsystemRecord* records) {
  LayoutSpec s;
  s.robot = textOf(h.robot, sizeof h.robot);
  s.nq = h.nq;
  s.nv = h.nv;
  s.horizon = h.horizon;
  s.contacts = h.contacts;
  s.reference_size = h.reference_size;
  for (int i = 0; i < h.num_subsystems; ++i) {
    const detail::SubsystemRecord& r = records[i];
    s.subsystems.push_back({textOf(r.name, sizeof r.name), r.primal_size, r.dual_size, r.parameter_size,
                             r.price_size});
  }
  return s;
}

/// "" if equal, else "; "-separated "field: segment A, this process B" for every differing size.
std::string sizeDifferences(const LayoutSpec& have, const LayoutSpec& want) {
  std::string out;
  const auto compare = [&out](const std::string& field, std::int64_t a, std::int64_t b) {
    if (a == b) return;
    if (!out.empty()) out += "; ";
    out += field + ": segment " + std::to_string(a) + ", this process " + std::to_string(b);
  };
  compare("nq", have.nq, want.nq);
  compare("nv", have.nv, want.nv);
  compare("horizon", have.horizon, want.horizon);
  compare("contacts", have.contacts, want.contacts);
  compare("reference_size", have.reference_size, want.reference_size);
  for (std::size_t i = 0; i < have.subsystems.size() && i < want.subsystems.size(); ++i) {
    const SubsystemSpec& a = have.subsystems[i];
    const SubsystemSpec& b = want.subsystems[i];
    compare("subsystem '" + a.name + "' primal_size", a.primal_size, b.primal_size);
    compare("subsystem '" + a.name + "' dual_size", a.dual_size, b.dual_size);
    compare("subsystem '" + a.name + "' parameter_size", a.parameter_size, b.parameter_size);
    compare("subsystem '" + a.name + "' price_size", a.price_size, b.price_size);
  }
  return out;
}

/// Opens `name` read-only and maps it; returns false if it cannot be opened.
bool mapExisting(const std::string& name, bip::mapped_region& region, bip::offset_t& size) {
  try {
    bip::shared_memory_object shm(bip::open_only, name.c_str(), bip::read_only);
    size = 0;
    shm.get_size(size);
    if (size <= 0) return true;
    region = bip::mapped_region(shm, bip::read_only);
    return true;
  } catch (const bip::interprocess_exception&) {
    return false;
  }
}

}  // namespace

std::string segmentName(const std::string& run_id) {
  if (run_id.empty()) throw std::invalid_argument("run id is empty (expected [A-Za-z0-9_.-]+)");
  if (run_id.size() > kMaxRunIdLength)
    throw std::invalid_argument("run id '" + run_id + "' has " + std::to_string(run_id.size()) +
                                " characters (expected at most " + std::to_string(kMaxRunIdLength) + ")");
  for (char c : run_id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '.' || c == '-';
    if (!ok)
      throw std::invalid_argument("run id '" + run_id + "' contains '" + std::string(1, c) +
                                  "' (expected only [A-Za-z0-9_.-])");
  }
  return "splitmpc_" + run_id;
}

std::uint64_t processStartTicks(pid_t pid) {
  if (pid <= 0) return 0;
  char path[64];
  std::snprintf(path, sizeof path, "/proc/%d/stat", static_cast<int>(pid));
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  char buf[1024];
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  if (n <= 0) return 0;
  buf[n] = '\0';
  // "pid (comm) state ..." where comm may hold spaces and parentheses: fields restart after the last ')'.
  const char* p = std::strrchr(buf, ')');
  if (p == nullptr) return 0;
  ++p;
  // Field 3 is the state; a zombie (Z) or dead (X) process is not alive: report it as absent.
  while (*p == ' ') ++p;
  if (*p == 'Z' || *p == 'X' || *p == '\0') return 0;
  int field = 3;
  while (*p != '\0' && field < 22) {
    if (*p == ' ') ++field;
    ++p;
  }
  if (field != 22) return 0;
  return std::strtoull(p, nullptr, 10);
}

bool processAlive(pid_t pid, std::uint64_t start_ticks) {
  if (pid <= 0) return false;
  if (::kill(pid, 0) != 0 && errno == ESRCH) return false;
  const std::uint64_t ticks = processStartTicks(pid);
  if (ticks == 0) return false;  // vanished meanwhile, or a zombie
  return start_ticks == 0 || ticks == start_ticks;
}

Segment Segment::create(const std::string& run_id, const LayoutSpec& spec) {
  Segment s;
  s.run_id_ = run_id;
  s.name_ = segmentName(run_id);
  s.spec_ = spec;
  s.layout_ = computeLayout(spec);

  bip::shared_memory_object shm;
  for (int attempt = 0;; ++attempt) {
    try {
      shm = bip::shared_memory_object(bip::create_only, s.name_.c_str(), bip::read_write);
      break;
    } catch (const bip::interprocess_exception& e) {
      if (e.get_error_code() != bip::already_exists_error || attempt > 0)
        throw IpcError("cannot create shared-memory segment " + s.name_ + ": " + e.what());
    }
    // A segment of that name exists: replace it only if nobody is running it.
    bip::mapped_region old;
    bip::offset_t old_size = 0;
    std::string why;
    if (mapExisting(s.name_, old, old_size)) {
      if (old_size < static_cast<bip::offset_t>(sizeof(detail::Preamble))) {
        why = "was never completed (" + std::to_string(old_size) + " bytes)";
      } else {
        const auto* pre = static_cast<const detail::Preamble*>(old.get_address());
        const pid_t pid = pre->coordinator_pid;
        if (processAlive(pid, pre->coordinator_start_ticks)) {
          std::string created;
          if (pre->magic.load(std::memory_order_acquire) == kSegmentMagic && pre->layout_version == kLayoutVersion &&
              old_size >= static_cast<bip::offset_t>(sizeof(detail::SegmentHeader)))
            created = ", created " +
                      wallTime(static_cast<const detail::SegmentHeader*>(old.get_address())->creation_time_ns);
          throw IpcError("shared-memory segment " + s.name_ + " is in use: its coordinator pid " + std::to_string(pid) +
                         " is running" + created + " (expected no other run with id '" + run_id +
                         "'; stop that run or choose another run id)");
        }
        why = pid == 0 ? std::string("was never completed")
                       : "was left by coordinator pid " + std::to_string(pid) + ", which is no longer running";
      }
    }
    bip::shared_memory_object::remove(s.name_.c_str());
    s.replaced_ = "ipc: removed stale shared-memory segment /dev/shm/" + s.name_ + " (it " + why + ")";
    std::fprintf(stderr, "%s\n", s.replaced_.c_str());
  }
  s.owner_ = true;  // from here on, the destructor removes the name (also if set-up throws below)
  try {
    shm.truncate(static_cast<bip::offset_t>(s.layout_.total_size));
    s.region_ = bip::mapped_region(shm, bip::read_write);
  } catch (const bip::interprocess_exception& e) {
    throw IpcError("cannot size or map shared-memory segment " + s.name_ + " (" +
                   std::to_string(s.layout_.total_size) + " bytes): " + e.what());
  }
  // Zero every byte (also touches every page once, so the hot path takes no page faults).
  std::memset(s.region_.get_address(), 0, s.layout_.total_size);

  auto* h = new (s.at<void>(s.layout_.header)) detail::SegmentHeader();
  h->preamble.layout_version = kLayoutVersion;
  h->preamble.coordinator_pid = ::getpid();
  h->preamble.coordinator_start_ticks = processStartTicks(::getpid());
  h->preamble.total_size = s.layout_.total_size;
  h->spec_hash = specHash(spec);
  h->creation_time_ns = realtimeNs();
  copyText(h->run_id, sizeof h->run_id, run_id);
  copyText(h->robot, sizeof h->robot, spec.robot);
  h->nq = spec.nq;
  h->nv = spec.nv;
  h->horizon = spec.horizon;
  h->contacts = spec.contacts;
  h->reference_size = spec.reference_size;
  h->num_subsystems = static_cast<std::int32_t>(spec.subsystems.size());
  auto* records = s.at<detail::SubsystemRecord>(s.layout_.records);
  for (std::size_t i = 0; i < spec.subsystems.size(); ++i) {
    const SubsystemSpec& sub = spec.subsystems[i];
    detail::SubsystemRecord& r = records[i];
    copyText(r.name, sizeof r.name, sub.name);
    r.primal_size = sub.primal_size;
    r.dual_size = sub.dual_size;
    r.parameter_size = sub.parameter_size;
    r.price_size = sub.price_size;
  }
  new (s.at<void>(s.layout_.consensus_header)) detail::ConsensusHeader();
  for (const SegmentLayout::Slot& slot : s.layout_.slots) new (s.at<void>(slot.header)) detail::SlotHeader();
  h->mode.store(static_cast<std::uint32_t>(Mode::Run), std::memory_order_relaxed);
  // Last: attachers treat a segment without the magic as not yet (or never) completed.
  h->preamble.magic.store(kSegmentMagic, std::memory_order_release);
  s.signal_entry_ = registerForSignal(s);
  return s;
}

Segment Segment::attach(const std::string& run_id, const LayoutSpec& spec) {
  Segment s;
  s.run_id_ = run_id;
  s.name_ = segmentName(run_id);
  s.spec_ = spec;
  s.layout_ = computeLayout(spec);
  const std::string seg = "segment " + s.name_;

  bip::offset_t size = 0;
  try {
    bip::shared_memory_object shm(bip::open_only, s.name_.c_str(), bip::read_write);
    shm.get_size(size);
    if (size < static_cast<bip::offset_t>(sizeof(detail::Preamble)))
      throw IpcError(seg + " is not initialised (" + std::to_string(size) +
                     " bytes; expected a coordinator to have created it)");
    s.region_ = bip::mapped_region(shm, bip::read_write);
  } catch (const bip::interprocess_exception& e) {
    if (e.get_error_code() == bip::not_found_error)
      throw IpcError(seg + " does not exist (expected the coordinator of run '" + run_id + "' to have created it)");
    throw IpcError("cannot attach to " + seg + ": " + e.what());
  }

  const auto& pre = *s.at<const detail::Preamble>(0);
  const std::uint64_t magic = pre.magic.load(std::memory_order_acquire);
  if (magic == 0) throw IpcError(seg + " is not complete (its creation is in progress or was interrupted)");
  if (magic != kSegmentMagic)
    throw LayoutMismatch(seg + " is not a splitmpc segment (magic " + hex(magic) + ", expected " +
                         hex(kSegmentMagic) + ")");
  if (pre.layout_version != kLayoutVersion)
    throw LayoutMismatch(seg + " has layout version " + std::to_string(pre.layout_version) +
                         "; this build expects layout version " + std::to_string(kLayoutVersion));
  if (size < static_cast<bip::offset_t>(sizeof(detail::SegmentHeader)) ||
      pre.total_size != static_cast<std::uint64_t>(size))
    throw LayoutMismatch(seg + " is " + std::to_string(size) + " bytes but its header says " +
                         std::to_string(pre.total_size) + " bytes (expected equal)");

  const detail::SegmentHeader& h = s.header();
  const std::size_t records_end = s.layout_.records + static_cast<std::size_t>(std::max(0, h.num_subsystems)) *
                                                          sizeof(detail::SubsystemRecord);
  if (h.num_subsystems < 0 || records_end > static_cast<std::size_t>(size))
    throw LayoutMismatch(seg + " has a corrupt header (" + std::to_string(h.num_subsystems) + " subsystems in " +
                         std::to_string(size) + " bytes)");
  const LayoutSpec have = storedSpec(h, s.at<const detail::SubsystemRecord>(s.layout_.records));

  bool same_partition = have.robot == spec.robot && have.subsystems.size() == spec.subsystems.size();
  for (std::size_t i = 0; same_partition && i < have.subsystems.size(); ++i)
    same_partition = have.subsystems[i].name == spec.subsystems[i].name;
  if (!same_partition)
    throw LayoutMismatch(seg + " was created for " + have.describe() + "; this process expects " + spec.describe());
  const std::string differences = sizeDifferences(have, spec);
  if (!differences.empty())
    throw LayoutMismatch(seg + " (" + have.describe() + ") has other sizes: " + differences);
  const std::uint64_t want_hash = specHash(spec);
  if (h.spec_hash != want_hash)
    throw LayoutMismatch(seg + " has spec hash " + hex(h.spec_hash) + "; this process expects " + hex(want_hash));
  if (pre.total_size != s.layout_.total_size)
    throw LayoutMismatch(seg + " is " + std::to_string(pre.total_size) + " bytes; the layout of this build needs " +
                         std::to_string(s.layout_.total_size) + " bytes");
  return s;
}

Segment::Segment(Segment&& other) noexcept { *this = std::move(other); }

Segment& Segment::operator=(Segment&& other) noexcept {
  if (this != &other) {
    release();
    run_id_ = std::move(other.run_id_);
    name_ = std::move(other.name_);
    owner_ = std::exchange(other.owner_, false);
    spec_ = std::move(other.spec_);
    layout_ = std::move(other.layout_);
    region_.swap(other.region_);  // the mapping keeps its address: signal entries stay valid
    replaced_ = std::move(other.replaced_);
    signal_entry_ = std::exchange(other.signal_entry_, -1);
  }
  return *this;
}

Segment::~Segment() { release(); }

void Segment::release() noexcept {
  unregisterForSignal(signal_entry_);
  signal_entry_ = -1;
  if (owner_) bip::shared_memory_object::remove(name_.c_str());
  owner_ = false;
  bip::mapped_region().swap(region_);  // unmaps
}

void removeOwnedSegmentsFromSignal() noexcept {
  for (SignalEntry& entry : g_signal_entries) {
    if (entry.state.load(std::memory_order_acquire) != kActive) continue;
    entry.header->mode.store(static_cast<std::uint32_t>(Mode::Exit), std::memory_order_release);
    for (int i = 0; i < entry.num_slots; ++i) entry.slots[i]->request_posted.post();
    ::shm_unlink(entry.shm_name);
  }
}

}  // namespace splitmpc::ipc
