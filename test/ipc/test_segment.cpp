// Segment: creation, attach with layout checks (other robot, partition, sizes, version), stale
// segments of killed runs, live owners, process liveness.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>

#include "ipc/segment.hpp"
#include "ipc_test_util.hpp"

using namespace splitmpc;
using Catch::Matchers::Contains;
using Catch::Matchers::EndsWith;
using Catch::Matchers::Equals;
using Catch::Matchers::StartsWith;

namespace {

ipc::LayoutSpec quadrupedSpec(int N = 50) { return test::specFor("quadruped", test::frontHind(), N); }

/// Writes `value` at byte `offset` of an existing segment, as a process of another build would.
template <typename T>
void poke(const std::string& run_id, std::size_t offset, T value) {
  const int fd = ::shm_open(("/" + ipc::segmentName(run_id)).c_str(), O_RDWR, 0);
  REQUIRE(fd >= 0);
  void* p = ::mmap(nullptr, offset + sizeof(T), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ::close(fd);
  REQUIRE(p != MAP_FAILED);
  std::memcpy(static_cast<char*>(p) + offset, &value, sizeof(T));
  ::munmap(p, offset + sizeof(T));
}

/// Forks a child that creates the segment of `run_id`, reports on a pipe, then waits for its
/// stdin pipe to close (and exits normally, removing the segment) or to be killed.
struct OwnerChild {
  OwnerChild(const std::string& run_id, const ipc::LayoutSpec& spec) : child(-1) {
    int ready[2], hold[2];
    REQUIRE(::pipe(ready) == 0);
    REQUIRE(::pipe(hold) == 0);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      ::close(ready[0]);
      ::close(hold[1]);
      int code = 0;
      try {
        ipc::Segment s = ipc::Segment::create(run_id, spec);
        const char ok = 'k';
        if (::write(ready[1], &ok, 1) != 1) code = 3;
        char c;
        while (::read(hold[0], &c, 1) > 0) {
        }
      } catch (...) {
        code = 2;
      }
      ::_exit(code);  // after the Segment's destructor: the segment is gone
    }
    child.pid = pid;
    ::close(ready[1]);
    ::close(hold[0]);
    release_fd = hold[1];
    char c = 0;
    REQUIRE(::read(ready[0], &c, 1) == 1);
    ::close(ready[0]);
  }
  /// Lets the child finish normally; returns its exit code.
  int finish() {
    ::close(release_fd);
    release_fd = -1;
    return child.wait();
  }
  ~OwnerChild() {
    if (release_fd >= 0) ::close(release_fd);
  }
  test::ChildGuard child;
  int release_fd = -1;
};

}  // namespace

TEST_CASE("segment names come from the run id", "[segment]") {
  CHECK(ipc::segmentName("run7") == "splitmpc_run7");
  CHECK_THROWS_WITH(ipc::segmentName("a/b"), "run id 'a/b' contains '/' (expected only [A-Za-z0-9_.-])");
  CHECK_THROWS_WITH(ipc::segmentName(""), Contains("run id is empty"));
  CHECK_THROWS_WITH(ipc::segmentName(std::string(64, 'r')), Contains("(expected at most 63)"));
}

TEST_CASE("a created segment can be attached and is removed by its owner", "[segment]") {
  const std::string id = test::uniqueRunId("create");
  test::SegmentGuard guard(id);
  const ipc::LayoutSpec spec = quadrupedSpec();
  {
    const ipc::Segment owner = ipc::Segment::create(id, spec);
    CHECK(owner.isOwner());
    CHECK(owner.replacedStaleSegment().empty());
    CHECK(test::segmentExists(id));
    const ipc::detail::SegmentHeader& h = owner.header();
    CHECK(h.preamble.magic.load() == ipc::kSegmentMagic);
    CHECK(h.preamble.layout_version == ipc::kLayoutVersion);
    CHECK(h.preamble.coordinator_pid == ::getpid());
    CHECK(h.preamble.total_size == ipc::computeLayout(spec).total_size);
    CHECK(h.mode.load() == static_cast<std::uint32_t>(ipc::Mode::Run));
    CHECK(std::string(h.run_id) == id);
    {
      const ipc::Segment attached = ipc::Segment::attach(id, spec);
      CHECK_FALSE(attached.isOwner());
      CHECK(attached.header().spec_hash == ipc::specHash(spec));
      CHECK(&attached.header() != &owner.header());  // a second mapping of the same memory
    }
    CHECK(test::segmentExists(id));  // an attacher leaving does not remove it
  }
  CHECK_FALSE(test::segmentExists(id));
  CHECK_THROWS_WITH(ipc::Segment::attach(id, spec),
                    "segment splitmpc_" + id + " does not exist (expected the coordinator of run '" + id +
                        "' to have created it)");
}

TEST_CASE("a layout mismatch is refused with a message naming what differs", "[segment]") {
  const std::string id = test::uniqueRunId("mismatch");
  test::SegmentGuard guard(id);
  const ipc::Segment owner = ipc::Segment::create(id, quadrupedSpec());
  const std::string seg = "segment splitmpc_" + id;

  SECTION("other robot") {
    CHECK_THROWS_AS(ipc::Segment::attach(id, test::specFor("quadruped_arm", test::frontHindArm(), 50)),
                    ipc::LayoutMismatch);
    CHECK_THROWS_WITH(ipc::Segment::attach(id, test::specFor("quadruped_arm", test::frontHindArm(), 50)),
                      seg + " was created for robot quadruped, partition front/hind (2 subsystems); this process "
                            "expects robot quadruped_arm, partition front/hind/arm (3 subsystems)");
  }
  SECTION("other partition") {
    CHECK_THROWS_WITH(ipc::Segment::attach(id, test::specFor("quadruped", test::leftRight(), 50)),
                      seg + " was created for robot quadruped, partition front/hind (2 subsystems); this process "
                            "expects robot quadruped, partition left/right (2 subsystems)");
  }
  SECTION("other sizes") {
    const ipc::LayoutSpec shorter = quadrupedSpec(40);
    CHECK_THROWS_AS(ipc::Segment::attach(id, shorter), ipc::LayoutMismatch);
    const ipc::LayoutSpec longer = quadrupedSpec();
    CHECK_THROWS_WITH(ipc::Segment::attach(id, shorter),
                      StartsWith(seg + " (robot quadruped, partition front/hind (2 subsystems)) has other sizes: "
                                       "horizon: segment 50, this process 40; reference_size: segment " +
                                 std::to_string(longer.reference_size) + ", this process " +
                                 std::to_string(shorter.reference_size) + "; subsystem 'front' primal_size: segment " +
                                 std::to_string(longer.subsystems[0].primal_size) + ", this process " +
                                 std::to_string(shorter.subsystems[0].primal_size)));
    ipc::LayoutSpec refs = quadrupedSpec();
    refs.reference_size = 7;
    CHECK_THROWS_WITH(ipc::Segment::attach(id, refs),
                      Contains("has other sizes: reference_size: segment " +
                               std::to_string(quadrupedSpec().reference_size) + ", this process 7"));
    ipc::LayoutSpec no_prices = quadrupedSpec();
    no_prices.subsystems[1].price_size = 0;
    CHECK_THROWS_WITH(ipc::Segment::attach(id, no_prices),
                      Contains("subsystem 'hind' price_size: segment " +
                               std::to_string(quadrupedSpec().subsystems[1].price_size) + ", this process 0"));
  }
  SECTION("other layout version") {
    poke<std::uint32_t>(id, offsetof(ipc::detail::Preamble, layout_version), ipc::kLayoutVersion + 1);
    CHECK_THROWS_AS(ipc::Segment::attach(id, quadrupedSpec()), ipc::LayoutMismatch);
    CHECK_THROWS_WITH(ipc::Segment::attach(id, quadrupedSpec()),
                      seg + " has layout version " + std::to_string(ipc::kLayoutVersion + 1) +
                          "; this build expects layout version " + std::to_string(ipc::kLayoutVersion));
  }
  SECTION("other hash (same sizes, e.g. a different hash function)") {
    poke<std::uint64_t>(id, offsetof(ipc::detail::SegmentHeader, spec_hash), 0x1234u);
    CHECK_THROWS_WITH(ipc::Segment::attach(id, quadrupedSpec()),
                      StartsWith(seg + " has spec hash 0x0000000000001234; this process expects 0x"));
  }
  SECTION("not a splitmpc segment") {
    poke<std::uint64_t>(id, 0, 0x0102030405060708u);
    CHECK_THROWS_WITH(ipc::Segment::attach(id, quadrupedSpec()),
                      StartsWith(seg + " is not a splitmpc segment (magic 0x0102030405060708"));
  }
  SECTION("other byte size") {
    const int fd = ::shm_open(("/" + ipc::segmentName(id)).c_str(), O_RDWR, 0);
    REQUIRE(fd >= 0);
    const auto size = static_cast<off_t>(ipc::computeLayout(quadrupedSpec()).total_size);
    REQUIRE(::ftruncate(fd, size + 4096) == 0);
    ::close(fd);
    CHECK_THROWS_WITH(ipc::Segment::attach(id, quadrupedSpec()),
                      seg + " is " + std::to_string(size + 4096) + " bytes but its header says " +
                          std::to_string(size) + " bytes (expected equal)");
  }
}

TEST_CASE("a segment left by a killed run is replaced at start-up", "[segment]") {
  const std::string id = test::uniqueRunId("stale");
  test::SegmentGuard guard(id);
  const ipc::LayoutSpec spec = quadrupedSpec();

  SECTION("killed and reaped") {
    pid_t dead = -1;
    {
      OwnerChild owner(id, spec);
      dead = owner.child.pid;
      ::kill(dead, SIGKILL);
      CHECK(owner.child.wait() == -SIGKILL);
    }
    REQUIRE(test::segmentExists(id));  // the killed child's segment survived it...
    const ipc::Segment fresh = ipc::Segment::create(id, spec);  // ...and is replaced by a fresh one
    CHECK_THAT(fresh.replacedStaleSegment(),
               Equals("ipc: removed stale shared-memory segment /dev/shm/splitmpc_" + id +
                      " (it was left by coordinator pid " + std::to_string(dead) + ", which is no longer running)"));
    CHECK(ipc::Segment::attach(id, spec).header().preamble.coordinator_pid == ::getpid());
  }
  SECTION("killed, not yet reaped (a zombie still holds the pid)") {
    OwnerChild owner(id, spec);
    const pid_t dead = owner.child.pid;
    ::kill(dead, SIGKILL);
    siginfo_t info{};
    REQUIRE(::waitid(P_PID, static_cast<id_t>(dead), &info, WEXITED | WNOWAIT) == 0);
    REQUIRE(test::segmentExists(id));
    CHECK_FALSE(ipc::processAlive(dead, 0));
    const ipc::Segment fresh = ipc::Segment::create(id, spec);
    CHECK_THAT(fresh.replacedStaleSegment(), Contains("was left by coordinator pid " + std::to_string(dead)));
  }  // the guard reaps the zombie here
  SECTION("never completed (size 0)") {
    const int fd = ::shm_open(("/" + ipc::segmentName(id)).c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
    REQUIRE(fd >= 0);
    ::close(fd);
    const ipc::Segment fresh = ipc::Segment::create(id, spec);
    CHECK_THAT(fresh.replacedStaleSegment(),
               Equals("ipc: removed stale shared-memory segment /dev/shm/splitmpc_" + id +
                      " (it was never completed (0 bytes))"));
    CHECK(ipc::Segment::attach(id, spec).header().preamble.coordinator_pid == ::getpid());
  }
  CHECK_FALSE(test::segmentExists(id));
}

TEST_CASE("a segment whose coordinator is alive is refused, then removed by it", "[segment]") {
  const std::string id = test::uniqueRunId("alive");
  test::SegmentGuard guard(id);
  const ipc::LayoutSpec spec = quadrupedSpec();
  OwnerChild owner(id, spec);
  CHECK(ipc::processAlive(owner.child.pid, ipc::processStartTicks(owner.child.pid)));
  CHECK_THROWS_AS(ipc::Segment::create(id, spec), ipc::IpcError);
  CHECK_THROWS_WITH(ipc::Segment::create(id, spec),
                    StartsWith("shared-memory segment splitmpc_" + id + " is in use: its coordinator pid " +
                               std::to_string(owner.child.pid) + " is running, created ") &&
                        EndsWith("(expected no other run with id '" + id +
                                 "'; stop that run or choose another run id)"));
  CHECK_NOTHROW(ipc::Segment::attach(id, spec));  // still intact for its solvers
  CHECK(owner.finish() == 0);
  CHECK_FALSE(test::segmentExists(id));
}

TEST_CASE("process liveness checks pid and start time", "[segment]") {
  const pid_t me = ::getpid();
  const std::uint64_t ticks = ipc::processStartTicks(me);
  CHECK(ticks > 0);
  CHECK(ipc::processAlive(me, ticks));
  CHECK(ipc::processAlive(me, 0));
  CHECK_FALSE(ipc::processAlive(me, ticks + 1));  // same pid, other start time: a reused pid
  CHECK_FALSE(ipc::processAlive(0, 0));
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  CHECK_FALSE(ipc::processAlive(child, 0));
  CHECK(ipc::processStartTicks(child) == 0);
}
