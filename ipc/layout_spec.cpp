#include "ipc/layout_spec.hpp"

#include <set>

#include "ipc/segment_format.hpp"

namespace splitmpc::ipc {

namespace {

constexpr std::size_t kAlignment = 64;  // cache line: arrays never share a line with other data

std::size_t alignUp(std::size_t n) { return (n + kAlignment - 1) / kAlignment * kAlignment; }

void fail(const std::string& field, const std::string& problem) {
  throw std::invalid_argument("LayoutSpec: " + field + ": " + problem);
}

void requireName(const std::string& field, const std::string& name, std::size_t max_length) {
  if (name.empty()) fail(field, "is empty (expected a name)");
  if (name.size() > max_length)
    fail(field, "'" + name + "' has " + std::to_string(name.size()) + " characters (expected at most " +
                    std::to_string(max_length) + ")");
}

void requirePositive(const std::string& field, std::int64_t value) {
  if (value <= 0) fail(field, std::to_string(value) + " (expected > 0)");
}

void requireNonNegative(const std::string& field, std::int64_t value) {
  if (value < 0) fail(field, std::to_string(value) + " (expected >= 0)");
}

struct Fnv1a {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= c[i];
      h *= 0x100000001b3ull;
    }
  }
  void integer(std::int64_t v) { bytes(&v, sizeof v); }
  void text(const std::string& s) {
    integer(static_cast<std::int64_t>(s.size()));  // length first: "ab"+"c" differs from "a"+"bc"
    bytes(s.data(), s.size());
  }
};

}  // namespace

std::string LayoutSpec::partitionName() const {
  std::string out;
  for (std::size_t i = 0; i < subsystems.size(); ++i) {
    if (i > 0) out += '/';
    out += subsystems[i].name;
  }
  return out;
}

std::string LayoutSpec::describe() const {
  return "robot " + robot + ", partition " + partitionName() + " (" + std::to_string(subsystems.size()) +
         (subsystems.size() == 1 ? " subsystem)" : " subsystems)");
}

void LayoutSpec::validate() const {
  requireName("robot", robot, kMaxRobotNameLength);
  requirePositive("nq", nq);
  requirePositive("nv", nv);
  requirePositive("horizon", horizon);
  requireNonNegative("contacts", contacts);
  requireNonNegative("reference_size", reference_size);
  if (subsystems.empty()) fail("subsystems", "is empty (expected at least one subsystem)");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < subsystems.size(); ++i) {
    const SubsystemSpec& s = subsystems[i];
    const std::string at = "subsystems[" + std::to_string(i) + "]";
    requireName(at + ".name", s.name, kMaxSubsystemNameLength);
    if (!seen.insert(s.name).second) fail(at + ".name", "'" + s.name + "' appears twice (expected unique names)");
    requirePositive(at + ".primal_size", s.primal_size);
    requireNonNegative(at + ".dual_size", s.dual_size);
    requireNonNegative(at + ".parameter_size", s.parameter_size);
    requireNonNegative(at + ".price_size", s.price_size);
  }
}

std::uint64_t specHash(const LayoutSpec& spec) {
  Fnv1a f;
  f.integer(kLayoutVersion);
  f.text(spec.robot);
  for (std::int64_t v : {std::int64_t{spec.nq}, std::int64_t{spec.nv}, std::int64_t{spec.horizon},
                         std::int64_t{spec.contacts}, spec.reference_size,
                         static_cast<std::int64_t>(spec.subsystems.size())})
    f.integer(v);
  for (const SubsystemSpec& s : spec.subsystems) {
    f.text(s.name);
    f.integer(s.primal_size);
    f.integer(s.dual_size);
    f.integer(s.parameter_size);
    f.integer(s.price_size);
  }
  return f.h;
}

SegmentLayout computeLayout(const LayoutSpec& spec) {
  spec.validate();
  const std::size_t n = spec.subsystems.size();
  const auto doubles = [](std::int64_t count) { return static_cast<std::size_t>(count) * sizeof(double); };
  SegmentLayout L;
  std::size_t at = 0;
  const auto take = [&at](std::size_t bytes) {
    const std::size_t offset = at;
    at = alignUp(at + bytes);
    return offset;
  };
  L.header = take(sizeof(detail::SegmentHeader));
  L.records = take(n * sizeof(detail::SubsystemRecord));
  L.consensus_header = take(sizeof(detail::ConsensusHeader));
  L.consensus_twist = take(doubles(spec.baseTwistSize()));
  for (std::size_t i = 0; i < n; ++i) L.scaled_duals.push_back(take(doubles(spec.baseTwistSize())));
  L.initial_state = take(doubles(spec.initialStateSize()));
  L.references = take(doubles(spec.reference_size));
  L.contact_schedule = take(static_cast<std::size_t>(spec.contactScheduleSize()));
  for (const SubsystemSpec& s : spec.subsystems) {
    SegmentLayout::Slot slot;
    slot.header = take(sizeof(detail::SlotHeader));
    slot.parameters = take(doubles(s.parameter_size));
    slot.primal = take(doubles(s.primal_size));
    slot.dual = take(doubles(s.dual_size));
    slot.twist = take(doubles(spec.baseTwistSize()));
    slot.prices = take(doubles(s.price_size));
    L.slots.push_back(slot);
  }
  L.total_size = at;
  return L;
}

}  // namespace splitmpc::ipc
