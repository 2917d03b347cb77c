#include "bench/report.hpp"

#include <sched.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace splitmpc::bench {

namespace {

double quantile(const std::vector<double>& sorted, double p) {
  // Nearest-rank quantile: the smallest sample with at least p of the sample at or below it.
  const auto n = sorted.size();
  std::size_t rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(n)));
  rank = std::clamp<std::size_t>(rank, 1, n);
  return sorted[rank - 1];
}

std::string jsonEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream os;
  os << std::setprecision(6) << v;
  return os.str();
}

}  // namespace

Stats summarize(std::vector<double> samples) {
  Stats s;
  s.count = samples.size();
  if (samples.empty()) return s;
  std::sort(samples.begin(), samples.end());
  s.mean = std::accumulate(samples.begin(), samples.end(), 0.0) / static_cast<double>(samples.size());
  s.p50 = quantile(samples, 0.50);
  s.p90 = quantile(samples, 0.90);
  s.p99 = quantile(samples, 0.99);
  s.max = samples.back();
  return s;
}

std::string machineDescription() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(colon + 2);
      break;
    }
  }
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  return model + " (" + std::to_string(cores) + " cores online)";
}

bool pinToCore(int core) {
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  if (core < 0 || core >= cores) return false;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(core, &set);
  return sched_setaffinity(0, sizeof set, &set) == 0;
}

Report::Report(std::string suite, int cores) : suite_(std::move(suite)), cores_(cores) {}

void Report::add(const std::string& name, double value, const std::string& unit, const std::string& note) {
  figures_.push_back({name, value, unit, note});
}

std::string Report::write(const std::string& dir) const {
  std::size_t width = 6;
  for (const auto& f : figures_) width = std::max(width, f.name.size());
  std::cout << "\n" << suite_ << " on " << machineDescription() << ", figures used " << cores_ << " core(s)\n";
  std::cout << std::left << std::setw(static_cast<int>(width)) << "figure" << "  " << std::right << std::setw(12)
            << "value" << "  unit\n";
  for (const auto& f : figures_) {
    std::cout << std::left << std::setw(static_cast<int>(width)) << f.name << "  " << std::right << std::setw(12)
              << jsonNumber(f.value) << "  " << f.unit;
    if (!f.note.empty()) std::cout << "  (" << f.note << ")";
    std::cout << "\n";
  }

  const std::string path = dir + "/" + suite_ + ".json";
  std::error_code made;
  std::filesystem::create_directories(dir, made);  // a new --out folder (a failure shows at the open below)
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write benchmark report " + path + ": " + std::strerror(errno));
  out << "{\n  \"suite\": \"" << jsonEscape(suite_) << "\",\n  \"machine\": \"" << jsonEscape(machineDescription())
      << "\",\n  \"cores\": " << cores_ << ",\n  \"figures\": [";
  for (std::size_t i = 0; i < figures_.size(); ++i) {
    const auto& f = figures_[i];
    out << (i ? ",\n" : "\n") << "    {\"name\": \"" << jsonEscape(f.name) << "\", \"value\": " << jsonNumber(f.value)
        << ", \"unit\": \"" << jsonEscape(f.unit) << "\"";
    if (!f.note.empty()) out << ", \"note\": \"" << jsonEscape(f.note) << "\"";
    out << "}";
  }
  out << "\n  ]\n}\n";
  if (!out) throw std::runtime_error("failed writing benchmark report " + path);
  std::cout << "wrote " << path << "\n";
  return path;
}

std::string outputDir(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--out") == 0) return argv[i + 1];
  return SPLITMPC_BENCH_OUT_DIR;
}

double summaryValue(const std::string& text, const std::string& key, int indent) {
  const std::string s = "\n" + text, needle = "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "\"" + key + "\": ";
  const auto at = s.find(needle);
  if (at == std::string::npos) return std::nan("");
  const std::string rest = s.substr(at + needle.size(), 32);
  if (rest.rfind("true", 0) == 0) return 1.0;
  if (rest.rfind("false", 0) == 0) return 0.0;
  char* end = nullptr;
  const double v = std::strtod(rest.c_str(), &end);
  return end == rest.c_str() ? std::nan("") : v;
}

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream text;
  text << f.rdbuf();
  return text.str();
}

std::string argValue(int argc, char** argv, const std::string& flag, const std::string& fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == flag) return argv[i + 1];
  return fallback;
}

namespace {

void printUsage(std::FILE* to, const std::string& suite, const std::string& description, const std::vector<Option>& options) {
  std::fprintf(to, "usage: splitmpc_bench_%s [OPTION ...]   (or scripts/bench %s -- OPTION ...)\n%s\n", suite.c_str(),
               suite.c_str(), description.c_str());
  std::vector<Option> all = options;
  all.push_back({"--out", "DIR", "folder of " + suite + ".json (default: " SPLITMPC_BENCH_OUT_DIR ", as scripts/bench)"});
  all.push_back({"--help", "", "this text"});
  for (const Option& o : all) {
    const std::string left = o.name + (o.value.empty() ? "" : " " + o.value);
    std::fprintf(to, "  %-22s %s\n", left.c_str(), o.help.c_str());
  }
}

}  // namespace

int checkArguments(int argc, char** argv, const std::string& suite, const std::string& description,
                   const std::vector<Option>& options) {
  auto find = [&](const std::string& a) -> const Option* {
    static const Option out{"--out", "DIR", ""};
    if (a == "--out") return &out;
    for (const Option& o : options)
      if (o.name == a) return &o;
    return nullptr;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      printUsage(stdout, suite, description, options);
      return 0;
    }
    const Option* o = find(a);
    std::string error;
    if (o == nullptr)
      error = a.rfind("-", 0) == 0 ? "unknown option '" + a + "'" : "unexpected argument '" + a + "' (options start with --)";
    else if (!o->value.empty() && (i + 1 >= argc || std::string(argv[i + 1]).rfind("--", 0) == 0))
      error = "option " + a + " needs a value (" + a + " " + o->value + ")";
    if (!error.empty()) {
      std::fprintf(stderr, "splitmpc_bench_%s: %s\n", suite.c_str(), error.c_str());
      printUsage(stderr, suite, description, options);
      return 2;
    }
    if (!o->value.empty()) ++i;
  }
  return -1;
}

double numberArgument(int argc, char** argv, const std::string& flag, double fallback, double lo, double hi,
                      bool integer) {
  const std::string text = argValue(argc, argv, flag, "");
  if (text.empty()) return fallback;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const bool ok = end != text.c_str() && *end == '\0' && std::isfinite(v) && v >= lo && v <= hi &&
                  (!integer || v == std::floor(v));
  if (!ok) {
    std::ostringstream msg;
    msg << flag << " " << text << ": expected " << (integer ? "an integer" : "a number") << " in [" << lo << ", " << hi << "]";
    throw std::invalid_argument(msg.str());
  }
  return v;
}

std::string snapshotDemoExecutables(const std::string& build, const std::string& bin) {
  namespace fs = std::filesystem;
  for (const char* e : {"coordinator/splitmpc_coordinator", "simulator/splitmpc_simulator",
                        "runtime/splitmpc_subsystem_solver"}) {
    std::error_code ec;
    fs::create_directories(fs::path(bin + "/" + e).parent_path(), ec);
    if (!ec) fs::copy_file(build + "/" + e, bin + "/" + e, fs::copy_options::overwrite_existing, ec);
    if (ec) return "cannot copy " + build + "/" + e + " to " + bin + " (" + ec.message() + ")";
  }
  return "";
}

void useDemoExecutables(const std::string& bin) {
  ::setenv("SPLITMPC_BUILD", bin.c_str(), 1);
  ::setenv("SPLITMPC_SOLVER_EXE", (bin + "/runtime/splitmpc_subsystem_solver").c_str(), 1);
}

}  // namespace splitmpc::bench
