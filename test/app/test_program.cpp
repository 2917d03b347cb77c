// app/program: the option pairs of a command line in order, --help, a missing value, a refused
// option passed through, and the stop flag set by SIGINT and SIGTERM.
#include <catch2/catch.hpp>

#include <csignal>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "app/program.hpp"
#include "model/config_error.hpp"

using namespace splitmpc;

namespace {

/// forEachOption over `args` (argv[0] added), collecting the pairs; stdout captured in `out`.
bool run(std::vector<std::string> args, std::vector<std::pair<std::string, std::string>>& pairs, std::string& out) {
  args.insert(args.begin(), "program");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  std::ostringstream captured;
  std::streambuf* old = std::cout.rdbuf(captured.rdbuf());
  struct Restore {
    std::streambuf* old;
    ~Restore() { std::cout.rdbuf(old); }
  } restore{old};
  const bool go = app::forEachOption(static_cast<int>(argv.size()), argv.data(), "usage text\n",
                                     [&pairs](const std::string& o, const std::string& v) {
                                       if (o == "--bad") throw ConfigError(o + ": '" + v + "' refused");
                                       pairs.emplace_back(o, v);
                                     });
  out = captured.str();
  return go;
}

}  // namespace

TEST_CASE("forEachOption hands the option pairs in order, and --help prints the usage and stops", "[app]") {
  std::vector<std::pair<std::string, std::string>> pairs;
  std::string out;
  CHECK(run({"--robot", "quadruped", "--nodes", "20"}, pairs, out));
  REQUIRE(pairs.size() == 2);
  CHECK(pairs[0] == std::make_pair(std::string("--robot"), std::string("quadruped")));
  CHECK(pairs[1] == std::make_pair(std::string("--nodes"), std::string("20")));
  CHECK(out.empty());
  for (const char* help : {"-h", "--help"}) {
    pairs.clear();
    CHECK_FALSE(run({"--robot", "quadruped", help, "--nodes"}, pairs, out));
    CHECK(pairs.size() == 1);  // the pairs before it were handed on, nothing after
    CHECK(out == "usage text\n");
  }
}

TEST_CASE("forEachOption refuses an option without its value and passes the handler's refusal on", "[app]") {
  std::vector<std::pair<std::string, std::string>> pairs;
  std::string out;
  CHECK_THROWS_WITH(run({"--robot", "quadruped", "--nodes"}, pairs, out), "--nodes: missing value");
  CHECK_THROWS_WITH(run({"--bad", "x"}, pairs, out), "--bad: 'x' refused");
}

TEST_CASE("stopOnSignals: SIGINT, SIGTERM and SIGHUP set the flag and call the hook", "[app]") {
  static volatile std::sig_atomic_t hook_calls = 0;
  hook_calls = 0;
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    volatile std::sig_atomic_t& stop = *app::stopOnSignals([] { hook_calls = hook_calls + 1; });
    stop = 0;
    CHECK_FALSE(app::stopRequested());
    std::raise(sig);  // handled: the test process goes on
    CHECK(stop == 1);
    CHECK(app::stopRequested());
    CHECK(app::stopOnSignals() == &stop);
  }
  CHECK(hook_calls == 3);
}
