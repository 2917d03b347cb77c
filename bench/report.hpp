// Benchmark reporting shared by every suite: a table on stdout and
// build/bench/<suite>.json as {"machine", "cores", "figures": [{name, value, unit}]}.
#pragma once

#include <string>
#include <vector>

namespace splitmpc::bench {

/// One measured figure, e.g. {"quadruped.rnea_us", 1.8, "us"}.
struct Figure {
  std::string name;
  double value;
  std::string unit;
  std::string note;  ///< optional, e.g. "goal <= 10 us: met"
};

/// Order statistics of a sample, in the sample's unit.
struct Stats {
  double mean = 0, p50 = 0, p90 = 0, p99 = 0, max = 0;
  std::size_t count = 0;
};

/// Order statistics of `samples` (copied and sorted; not for hot paths).
Stats summarize(std::vector<double> samples);

/// CPU model name and online core count of this machine, e.g. "AMD EPYC 7B13 (2 cores online)".
std::string machineDescription();

/// Pins the calling thread to `core` (0-based). Returns false (and leaves the
/// affinity alone) if the core does not exist.
bool pinToCore(int core);

/// Collects a suite's figures; `cores` is how many cores the suite's figures used.
class Report {
 public:
  Report(std::string suite, int cores);

  void add(const std::string& name, double value, const std::string& unit, const std::string& note = "");

  /// Prints the table to stdout and writes `<dir>/<suite>.json`; returns the file's path.
  /// Throws std::runtime_error if the file cannot be written.
  std::string write(const std::string& dir) const;

  const std::vector<Figure>& figures() const { return figures_; }

 private:
  std::string suite_;
  int cores_;
  std::vector<Figure> figures_;
};

/// The output folder for suites: the value of `--out DIR` in argv, else the build tree's bench/
/// (the same as scripts/bench, whatever the working directory).
std::string outputDir(int argc, char** argv);

/// The whole text of a file ("" if it cannot be read).
std::string readFile(const std::string& path);

/// The value after `flag` in argv (e.g. "--trials" "10"), else `fallback`.
std::string argValue(int argc, char** argv, const std::string& flag, const std::string& fallback);

/// One command-line option of a suite: `--name VALUE` (value: a placeholder such as "N") or, with
/// an empty value, a flag `--name`.
struct Option {
  std::string name, value, help;
};

/// Checks argv against a suite's options, plus `--out DIR` (every suite) and `--help`. Returns -1
/// when the suite should run, else the exit code: 0 after printing the usage for --help (stdout),
/// 2 after naming an unknown option, a missing value or a stray argument (stderr, with the usage).
int checkArguments(int argc, char** argv, const std::string& suite, const std::string& description,
                   const std::vector<Option>& options);

/// The number after `flag` (`fallback` when the flag is absent). Throws std::invalid_argument naming
/// the flag, the value and the expected range when it is not a number in [lo, hi] (an integer when
/// `integer`).
double numberArgument(int argc, char** argv, const std::string& flag, double fallback, double lo, double hi,
                      bool integer = false);

/// Copies the demo's executables (coordinator, simulator, subsystem solver) from the build folder
/// `build` to `bin` (same relative paths), so that a run started from `bin` (useDemoExecutables)
/// does not see a rebuild of `build` meanwhile. Returns an empty string, or what could not be copied.
std::string snapshotDemoExecutables(const std::string& build, const std::string& bin);
/// Sets SPLITMPC_BUILD and SPLITMPC_SOLVER_EXE in this process's environment, so that the demo
/// runs it starts take their executables from `bin`. (Not on the command line: demo-inside.sh
/// looks for left-over solvers by the solver's path and run id in command lines.)
void useDemoExecutables(const std::string& bin);

/// The value of "key" at the top level of one of the project's flat JSON summaries (two-space
/// indent, as the simulator, coordinator and demo write them; indent 4: the first such key inside
/// a section of the demo's summary.json, e.g. simulator.max_tilt_rad): a number, true = 1, false =
/// 0; NaN if absent or null.
double summaryValue(const std::string& text, const std::string& key, int indent = 2);

}  // namespace splitmpc::bench
