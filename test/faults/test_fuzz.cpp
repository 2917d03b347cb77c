// Bounded, seeded fuzzing of what the processes read from outside (issue 10, item 5):
//   fuzz.yaml_*   mutants of every shipped YAML file (config/*.yaml, config/partitions/*.yaml,
//                 config/robots/*.yaml) through its loader;
//   fuzz.urdf     mutants of every shipped URDF through loadRobotDescription (a copy of the robot
//                 YAML pointing to the mutant), and each robot it accepts through the simulator's
//                 MJCF generator;
//   fuzz.cores    random --cores lists through runtime::parseCores;
//   fuzz.lcm_*    random, truncated and corrupted packets of every LCM type through
//                 lcmtypes::decodeChecked, then robot states through checkState and user
//                 commands through MpcController::applyUserCommand.
// A loader either returns a result that passes its module's validator (and, for a robot, the
// sanity checks below) or throws splitmpc::ConfigError whose message names the file; any other
// exception is a failure, a crash or a hang fails the ctest (TIMEOUT). Mutants go to a fresh
// mkdtemp directory under /tmp, removed at the end. Every generator has a fixed seed, so a reported
// mutant (printed with the failure) reproduces. No timing assertions: the counts below keep the
// whole executable to a few seconds in Release. For a deeper run by hand, SPLITMPC_FUZZ_SCALE=K
// multiplies every count and SPLITMPC_FUZZ_SEED=S shifts every seed (both unset in CI).
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include <cxxabi.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <yaml-cpp/yaml.h>

#include "admm/admm.hpp"
#include "gait/gait.hpp"
#include "lcmtypes/decode_checked.hpp"
#include "coordinator/mpc_controller.hpp"
#include "coordinator/stand_controller.hpp"
#include "lcmtypes/sample_messages.hpp"
#include "model/config_error.hpp"
#include "model/dynamics.hpp"
#include "model/kinematics.hpp"
#include "model/model.hpp"
#include "model/robot_description.hpp"
#include "runtime/solver_processes.hpp"
#include "simulator/mjcf.hpp"
#include "simulator/simulator_config.hpp"
#include "ocp/partition.hpp"
#include "ocp/settings.hpp"

using namespace splitmpc;
namespace fs = std::filesystem;

namespace {

// Mutants per shipped file and target. Loading a settings file takes ~0.1 ms, a robot (YAML and
// a 10-20 kB URDF) ~1-2 ms.
constexpr int kSettingsMutants = 3000;
constexpr int kPartitionMutants = 1000;
constexpr int kRobotMutants = 1200;
constexpr int kUrdfMutants = 1500;
constexpr int kCoreLists = 3000;
// Packets per LCM type: random buffers, random bodies behind the right hash, corrupted encodings.
constexpr int kRandomPackets = 1000;
constexpr int kRandomBodies = 2000;
constexpr int kCorruptPackets = 5000;
constexpr int kTruncatedSamples = 20;  // each cut at every length
// Failures printed per target (all are counted).
constexpr int kPrintedFailures = 5;

int envInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}
/// `n` times SPLITMPC_FUZZ_SCALE (default 1).
int scaled(int n) { return n * std::max(1, envInt("SPLITMPC_FUZZ_SCALE", 1)); }
/// `seed` shifted by SPLITMPC_FUZZ_SEED (default 0).
std::uint32_t seeded(std::uint32_t seed) { return seed + static_cast<std::uint32_t>(envInt("SPLITMPC_FUZZ_SEED", 0)); }

const std::string kConfigDir = SPLITMPC_TEST_CONFIG_DIR;

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeFile(const std::string& path, const std::string& text) {
  // A new file rather than a truncated one: ext4 (auto_da_alloc) flushes a file truncated and
  // rewritten at close, which made every mutant wait for the disk.
  std::error_code ec;
  fs::remove(path, ec);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  REQUIRE(out.good());
}

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

std::vector<std::string> filesIn(const std::string& dir, const std::string& extension) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == extension) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());  // directory order is not deterministic
  return out;
}

std::string typeName(const std::exception& e) {
  int status = 0;
  char* name = abi::__cxa_demangle(typeid(e).name(), nullptr, nullptr, &status);
  const std::string out = status == 0 && name ? name : typeid(e).name();
  ::free(name);
  return out;
}

/// A fresh directory under /tmp, removed with everything in it at the end of the test case.
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/splitmpc_fuzz_XXXXXX";
    REQUIRE(::mkdtemp(tmpl) != nullptr);
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// ---------------------------------------------------------------------------------------------
// Mutations of a text file (YAML or URDF), 1 to 3 per mutant.
// ---------------------------------------------------------------------------------------------

// What a scalar is replaced with: non-numbers, non-finite and out-of-range numbers, YAML syntax.
const std::vector<std::string>& scalarTokens() {
  static const std::vector<std::string> tokens = {
      "nan", ".nan", "NaN", "inf", ".inf", "-.inf", "-inf", "1e400", "-1e400", "1e308", "-1e308", "1e-320", "",
      "[]", "{}", "abc", "-0", "0", "-1", "1", "0.5", "2", "99999999999999999999999999", "2147483648",
      "-2147483649", "4294967296", "1e9", "true", "false", "null", "~", "\"\"", "''", "'", "\"", "[1, 2, 3]",
      "{a: 1}", "&x", "*x", "!!str", "!!binary", "0x1F", "1_000", ":", "- x", "#", "%", "@", "`", "|", ">", "?",
      "<", "/>", "&amp;", std::string(5000, 'x')};
  return tokens;
}

// What a numeric XML attribute (or one number in it) is replaced with.
const std::vector<std::string>& numericTokens() {
  static const std::vector<std::string> tokens = {"nan", "inf", "-inf", "-1", "-0.001", "0", "-0", "1e308", "-1e308",
                                                  "1e400", "1e-320", "1e30", "99999999999999999999", "abc", "",
                                                  "1 2", "0x10", "1e", "."};
  return tokens;
}

class Mutator {
 public:
  explicit Mutator(std::uint32_t seed) : rng_(seeded(seed)) {}

  /// A mutant of `text`; `what` lists the mutations applied (for the failure message).
  std::string mutate(std::string text, bool xml, std::string& what) {
    what.clear();
    const int count = chance(0.6) ? 1 : static_cast<int>(uniform(2, 3));
    for (int i = 0; i < count; ++i) {
      const int kinds = xml ? 9 : 7;
      switch (uniform(0, kinds - 1)) {
        case 0: text = flipBytes(text, what); break;
        case 1: text = truncate(text, what); break;
        case 2: text = deleteLine(text, what); break;
        case 3: text = duplicateLine(text, what); break;
        case 4:
        case 5: text = replaceScalar(text, what); break;
        case 6: text = swapKeys(text, xml, what); break;
        case 7: text = deleteElement(text, what); break;
        default: text = numericAttribute(text, what); break;
      }
    }
    return text;
  }

  std::size_t uniform(std::size_t lo, std::size_t hi) { return std::uniform_int_distribution<std::size_t>(lo, hi)(rng_); }
  bool chance(double p) { return std::bernoulli_distribution(p)(rng_); }
  template <class T>
  const T& pick(const std::vector<T>& v) { return v[uniform(0, v.size() - 1)]; }

 private:
  struct Span {
    std::size_t begin, end;
  };

  static std::vector<Span> lines(const std::string& t) {
    std::vector<Span> out;
    std::size_t b = 0;
    while (b < t.size()) {
      std::size_t e = t.find('\n', b);
      e = e == std::string::npos ? t.size() : e + 1;
      out.push_back({b, e});
      b = e;
    }
    return out;
  }

  std::string flipBytes(std::string t, std::string& what) {
    if (t.empty()) return t;
    const std::size_t n = uniform(1, 4);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t at = uniform(0, t.size() - 1);
      if (chance(0.5))
        t[at] = static_cast<char>(t[at] ^ (1 << uniform(0, 7)));
      else
        t[at] = static_cast<char>(uniform(0, 255));
      what += "flip@" + std::to_string(at) + " ";
    }
    return t;
  }

  std::string truncate(const std::string& t, std::string& what) {
    const std::size_t at = uniform(0, t.size());
    what += "truncate@" + std::to_string(at) + " ";
    return t.substr(0, at);
  }

  std::string deleteLine(const std::string& t, std::string& what) {
    const std::vector<Span> ls = lines(t);
    if (ls.empty()) return t;
    const std::size_t i = uniform(0, ls.size() - 1);
    what += "delete-line-" + std::to_string(i + 1) + " ";
    return t.substr(0, ls[i].begin) + t.substr(ls[i].end);
  }

  std::string duplicateLine(const std::string& t, std::string& what) {
    const std::vector<Span> ls = lines(t);
    if (ls.empty()) return t;
    const std::size_t i = uniform(0, ls.size() - 1), at = ls[uniform(0, ls.size() - 1)].begin;
    std::string line = t.substr(ls[i].begin, ls[i].end - ls[i].begin);
    if (line.back() != '\n') line += '\n';
    what += "duplicate-line-" + std::to_string(i + 1) + "@" + std::to_string(at) + " ";
    return t.substr(0, at) + line + t.substr(at);
  }

  /// Runs of name/number characters: keys, values, attribute contents, tag names.
  static std::vector<Span> scalars(const std::string& t) {
    std::vector<Span> out;
    auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-' || c == '+'; };
    for (std::size_t i = 0; i < t.size();) {
      if (!word(t[i])) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < t.size() && word(t[j])) ++j;
      out.push_back({i, j});
      i = j;
    }
    return out;
  }

  std::string replaceScalar(const std::string& t, std::string& what) {
    const std::vector<Span> s = scalars(t);
    if (s.empty()) return t;
    const Span sp = pick(s);
    const std::string& token = pick(scalarTokens());
    what += "replace '" + t.substr(sp.begin, sp.end - sp.begin) + "'@" + std::to_string(sp.begin) + " with '" +
            token.substr(0, 20) + (token.size() > 20 ? "...'" : "'") + " ";
    return t.substr(0, sp.begin) + token + t.substr(sp.end);
  }

  /// Swaps the names of two keys (YAML `key:`) or attributes (XML `name="`).
  std::string swapKeys(const std::string& t, bool xml, std::string& what) {
    auto name = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; };
    std::vector<Span> keys;
    for (std::size_t i = 0; i < t.size();) {
      if (!name(t[i])) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < t.size() && name(t[j])) ++j;
      std::size_t k = j;
      if (!xml)
        while (k < t.size() && (t[k] == ' ' || t[k] == '\t')) ++k;
      const bool key = xml ? t.compare(j, 2, "=\"") == 0 : k < t.size() && t[k] == ':';
      if (key) keys.push_back({i, j});
      i = j;
    }
    if (keys.size() < 2) return t;
    std::size_t a = uniform(0, keys.size() - 1), b = uniform(0, keys.size() - 1);
    if (a == b) return t;
    if (a > b) std::swap(a, b);
    const std::string ka = t.substr(keys[a].begin, keys[a].end - keys[a].begin);
    const std::string kb = t.substr(keys[b].begin, keys[b].end - keys[b].begin);
    what += "swap-keys '" + ka + "'@" + std::to_string(keys[a].begin) + " '" + kb + "'@" + std::to_string(keys[b].begin) + " ";
    return t.substr(0, keys[a].begin) + kb + t.substr(keys[a].end, keys[b].begin - keys[a].end) + ka + t.substr(keys[b].end);
  }

  /// Deletes one XML element: a self-closing tag, or an opening tag through its closing tag.
  std::string deleteElement(const std::string& t, std::string& what) {
    std::vector<std::size_t> starts;
    for (std::size_t i = 0; i + 1 < t.size(); ++i)
      if (t[i] == '<' && (std::isalpha(static_cast<unsigned char>(t[i + 1])) != 0)) starts.push_back(i);
    if (starts.empty()) return t;
    const std::size_t b = pick(starts);
    std::size_t name_end = b + 1;
    while (name_end < t.size() && (std::isalnum(static_cast<unsigned char>(t[name_end])) != 0 || t[name_end] == '_')) ++name_end;
    const std::string name = t.substr(b + 1, name_end - b - 1);
    const std::size_t close = t.find('>', b);
    if (close == std::string::npos) return t;
    std::size_t e = close + 1;
    if (t[close - 1] != '/') {
      const std::size_t end_tag = t.find("</" + name + ">", close);
      if (end_tag == std::string::npos) return t;
      e = end_tag + name.size() + 3;
    }
    what += "delete-element <" + name + ">@" + std::to_string(b) + " ";
    return t.substr(0, b) + t.substr(e);
  }

  /// Replaces a numeric attribute value (all of it, or one of its numbers) with a numeric token.
  std::string numericAttribute(const std::string& t, std::string& what) {
    std::vector<Span> values;
    for (std::size_t b = t.find("=\""); b != std::string::npos; b = t.find("=\"", b + 1)) {
      const std::size_t e = t.find('"', b + 2);
      if (e == std::string::npos) break;
      const bool numeric = e > b + 2 && t.find_first_not_of("-+0123456789.eE ", b + 2) >= e;
      if (numeric) values.push_back({b + 2, e});
    }
    if (values.empty()) return t;
    Span sp = pick(values);
    if (chance(0.5)) {  // one number of a list such as xyz="0 0.1 0"
      std::vector<Span> numbers;
      for (std::size_t i = sp.begin; i < sp.end;) {
        if (t[i] == ' ') {
          ++i;
          continue;
        }
        std::size_t j = i;
        while (j < sp.end && t[j] != ' ') ++j;
        numbers.push_back({i, j});
        i = j;
      }
      if (!numbers.empty()) sp = pick(numbers);
    }
    const std::string& token = pick(numericTokens());
    what += "attribute '" + t.substr(sp.begin, sp.end - sp.begin) + "'@" + std::to_string(sp.begin) + " = '" + token + "' ";
    return t.substr(0, sp.begin) + token + t.substr(sp.end);
  }

  std::mt19937 rng_;
};

// ---------------------------------------------------------------------------------------------
// The property of a loader, counted per target.
// ---------------------------------------------------------------------------------------------

struct Tally {
  std::string target;
  int cases = 0, loaded = 0, refused = 0, failures = 0;

  void fail(const std::string& what, const std::string& problem, const std::string& input) {
    ++failures;
    if (failures <= kPrintedFailures)
      FAIL_CHECK(target << ": mutant [" << what << "]: " << problem << "\n--- input (first 2000 bytes) ---\n"
                        << input.substr(0, 2000));
  }

  /// Summary for the log; every target must have had mutants on both sides.
  void finish() const {
    WARN(target << ": " << cases << " cases, " << loaded << " loaded and valid, " << refused
                << " refused with ConfigError, " << failures << " failures");
    CHECK(failures == 0);
    CHECK(loaded > 0);
    CHECK(refused > 0);
  }
};

/// Runs `load` (returns "" if the loaded result is sane, else what is wrong with it): a normal
/// return must be sane; a ConfigError must name one of `files`; anything else fails.
template <class Load>
void expectLoadOrConfigError(Tally& t, const std::string& what, const std::string& input,
                             const std::vector<std::string>& files, Load&& load) {
  ++t.cases;
  try {
    const std::string problem = load();
    if (problem.empty())
      ++t.loaded;
    else
      t.fail(what, "loaded, but " + problem, input);
  } catch (const ConfigError& e) {
    ++t.refused;
    const std::string msg = e.what();
    const bool named = std::any_of(files.begin(), files.end(), [&](const std::string& f) { return msg.find(f) != std::string::npos; });
    if (!named) t.fail(what, "ConfigError that does not name the file: " + msg, input);
  } catch (const std::exception& e) {
    t.fail(what, typeName(e) + " (not a ConfigError): " + e.what(), input);
  } catch (...) {
    t.fail(what, "an exception not derived from std::exception", input);
  }
}

/// "" if `validate` accepts, else its message (a loader returned something its validator refuses).
template <class Validate>
std::string validatorProblem(Validate&& validate) {
  try {
    validate();
  } catch (const std::exception& e) {
    return std::string("its validator refuses it: ") + e.what();
  }
  return "";
}

/// Fuzzes one settings file: the shipped file must load and pass; every mutant is written to `dir`
/// under the same name and loaded.
template <class Load>
void fuzzFile(const std::string& target, const std::string& original, const TempDir& dir, int mutants, std::uint32_t seed,
              Load&& load) {
  const std::string text = readFile(original);
  REQUIRE(load(original).empty());
  const std::string path = dir.file(fs::path(original).filename().string());
  Tally t{target + " " + fs::path(original).filename().string()};
  Mutator m(seed);
  for (int i = 0; i < scaled(mutants); ++i) {
    std::string what;
    const std::string mutant = m.mutate(text, false, what);
    writeFile(path, mutant);
    expectLoadOrConfigError(t, what, mutant, {path}, [&] { return load(path); });
  }
  t.finish();
}

// ---------------------------------------------------------------------------------------------
// What a loaded robot must satisfy to be usable downstream.
// ---------------------------------------------------------------------------------------------

bool finite(double x) { return std::isfinite(x); }

std::string robotProblem(const model::RobotDescription& d) {
  std::ostringstream p;
  if (!d.urdf) return "no URDF model";
  if (d.limits.size() != d.joints.size() || d.nominal_posture.size() != d.nj()) p << "sizes differ; ";
  for (std::size_t i = 0; i < d.limits.size() && i < d.joints.size(); ++i) {
    const model::JointLimits& l = d.limits[i];
    // Finite lower < upper, or none at all for a continuous joint (-inf, +inf).
    const bool unlimited = !l.positionLimited() && l.lower == -std::numeric_limits<double>::infinity() &&
                           l.upper == std::numeric_limits<double>::infinity() &&
                           d.urdf->getJoint(d.joints[i]) && d.urdf->getJoint(d.joints[i])->type == urdf::Joint::CONTINUOUS;
    if (!unlimited && !(finite(l.lower) && finite(l.upper) && l.lower < l.upper)) p << d.joints[i] << " position limits; ";
    if (!(finite(l.velocity) && l.velocity > 0.0 && finite(l.effort) && l.effort > 0.0)) p << d.joints[i] << " velocity/effort; ";
    if (static_cast<Eigen::Index>(i) < d.nominal_posture.size()) {
      const double q = d.nominal_posture[static_cast<Eigen::Index>(i)];
      if (!(finite(q) && q >= l.lower && q <= l.upper)) p << d.joints[i] << " nominal posture " << q << "; ";
    }
  }
  if (!(finite(d.nominal_base_height) && d.nominal_base_height > 0.0)) p << "nominal base height; ";
  for (const auto& c : d.contacts)
    if (!(finite(c.radius) && c.radius > 0.0)) p << "contact " << c.name << " radius; ";
  for (const auto& kv : d.urdf->links_) {
    const auto& in = kv.second->inertial;
    if (!in) continue;
    // Negative or non-finite masses and inertias, and mass 0 with an inertia, must have been
    // refused by the loader (massless frames: mass 0, inertia 0).
    if (!(finite(in->mass) && in->mass >= 0.0)) p << "link " << kv.first << " mass " << in->mass << "; ";
    for (double v : {in->ixx, in->ixy, in->ixz, in->iyy, in->iyz, in->izz}) {
      if (!finite(v)) p << "link " << kv.first << " inertia " << v << "; ";
      if (in->mass == 0.0 && v != 0.0) p << "link " << kv.first << " mass 0 with inertia " << v << "; ";
    }
    if (!(in->ixx >= 0.0 && in->iyy >= 0.0 && in->izz >= 0.0)) p << "link " << kv.first << " diagonal inertia negative; ";
  }
  if (!p.str().empty()) return p.str();
  try {
    const model::Model md = model::buildModel(d);
    double mass = 0.0;
    for (const auto& b : md.inertias) {
      mass += b.mass;
      if (!(finite(b.mass) && b.com.allFinite() && b.inertia_com.allFinite())) p << "non-finite body inertia; ";
      // Every body (links merged through fixed joints) has a mass and a positive definite inertia.
      else if (!(b.mass > 0.0 && Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(b.inertia_com).eigenvalues()[0] > 0.0))
        p << "body mass " << b.mass << " or inertia not positive definite; ";
    }
    if (!(finite(mass) && mass > 0.0)) p << "total mass " << mass << "; ";
    model::Data data(md);
    const Eigen::VectorXd q = d.nominalConfiguration();
    model::forwardKinematics(md, data, q);
    model::updateFramePlacements(md, data);
    for (const auto& f : data.oMf)
      if (!(f.p.allFinite() && f.R.allFinite())) p << "non-finite frame placement at the nominal posture; ";
    if (!model::crba(md, data, q).allFinite()) p << "non-finite mass matrix at the nominal posture; ";
  } catch (const std::exception& e) {
    p << "building the model throws " << typeName(e) << ": " << e.what() << "; ";
  }
  // The simulator's MJCF (mesh URIs resolved, STL files looked up, not read) for every robot the
  // loader accepts.
  try {
    (void)simulator::generateMjcf(d);
  } catch (const std::exception& e) {
    p << "generating the MJCF throws " << typeName(e) << ": " << e.what();
  }
  return p.str();
}

std::string robotName(const std::string& yaml) { return fs::path(yaml).stem().string(); }

/// The robot YAML text with its urdf: key pointing to `urdf`.
std::string withUrdf(const std::string& yaml_text, const std::string& urdf) {
  static const std::regex key(R"((^|\n)urdf:[^\n]*)");
  return std::regex_replace(yaml_text, key, "$1urdf: " + urdf);
}

// ---------------------------------------------------------------------------------------------
// LCM packets.
// ---------------------------------------------------------------------------------------------

using Bytes = std::vector<std::uint8_t>;

template <class Message>
Bytes encode(const Message& m) {
  Bytes b(static_cast<std::size_t>(m.getEncodedSize()));
  REQUIRE(m.encode(b.data(), 0, static_cast<int>(b.size())) == static_cast<int>(b.size()));
  return b;
}

void putInt32(Bytes& b, std::size_t at, std::int32_t value) {
  const auto v = static_cast<std::uint32_t>(value);
  for (int i = 0; i < 4 && at + static_cast<std::size_t>(i) < b.size(); ++i)
    b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}

void putDouble(Bytes& b, std::size_t at, double value) {
  std::uint64_t v = 0;
  std::memcpy(&v, &value, sizeof v);
  for (int i = 0; i < 8 && at + static_cast<std::size_t>(i) < b.size(); ++i)
    b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (56 - 8 * i));
}

/// Doubles written into the fields the checks read: non-finite, huge, and just out of range
/// (velocity 2 m/s, yaw rate 3 rad/s, height 1 m, quaternion norm 1 +- 1e-3 are the limits).
const std::vector<double>& badDoubles() {
  static const std::vector<double> values = {std::numeric_limits<double>::quiet_NaN(),
                                             -std::numeric_limits<double>::quiet_NaN(),
                                             std::numeric_limits<double>::infinity(),
                                             -std::numeric_limits<double>::infinity(),
                                             1e308,
                                             -1e308,
                                             std::numeric_limits<double>::denorm_min(),
                                             0.0,
                                             -0.0,
                                             1.0,
                                             2.0,
                                             2.0000001,
                                             -2.0000001,
                                             3.0000001,
                                             -3.5,
                                             1.0000001,
                                             1.002,
                                             -1e-9};
  return values;
}

/// Corrupts a valid encoding: random bytes, a bit, an int32 count, or a double at one of
/// `double_fields` (byte offsets of fields the checks read; may be empty).
Bytes corrupt(const Bytes& valid, Mutator& m, const std::vector<std::size_t>& double_fields) {
  Bytes b = valid;
  if (b.empty()) return b;
  switch (m.uniform(0, 4)) {
    case 0: {
      const std::size_t n = m.uniform(1, 4);
      for (std::size_t i = 0; i < n; ++i) b[m.uniform(0, b.size() - 1)] = static_cast<std::uint8_t>(m.uniform(0, 255));
      break;
    }
    case 1: {
      const std::size_t at = m.uniform(0, b.size() - 1);
      b[at] = static_cast<std::uint8_t>(b[at] ^ (1u << m.uniform(0, 7)));
      break;
    }
    case 2: {
      const auto size = static_cast<std::int32_t>(b.size());
      const std::vector<std::int32_t> counts = {-1, -2, std::numeric_limits<std::int32_t>::min(),
                                                std::numeric_limits<std::int32_t>::max(), 0, 1, 2, 7, 1 << 20, 1 << 30,
                                                size, size / 8, -size};
      putInt32(b, m.uniform(0, b.size() - 1), m.pick(counts));
      break;
    }
    default: {
      const std::size_t at = double_fields.empty() || m.chance(0.2) ? m.uniform(0, b.size() - 1) : m.pick(double_fields);
      putDouble(b, at, m.pick(badDoubles()));
      break;
    }
  }
  return b;
}

/// Counts of one LCM type.
struct PacketTally {
  std::string target;
  long cases = 0, decoded = 0, refused = 0, failures = 0;

  void fail(const std::string& problem, const Bytes& packet) {
    ++failures;
    if (failures <= kPrintedFailures) {
      std::ostringstream hex;
      for (std::size_t i = 0; i < packet.size() && i < 256; ++i) hex << std::hex << int(packet[i]) << ' ';
      FAIL_CHECK(target << ": " << problem << " (packet of " << packet.size() << " bytes: " << hex.str() << ")");
    }
  }
};

/// Decodes `packet` with decodeChecked into `msg` (in place, as the coordinator does): it must
/// return < 0 or the bytes used (<= size) without throwing; with `exact_round_trip` (types without
/// strings: a decoded string may hold a 0 byte, which the generated encoder cuts) the decoded
/// message must encode to the bytes used. `check` sees every decoded message.
template <class Message, class Check>
void decodeCase(PacketTally& t, const Bytes& packet, Message& msg, bool exact_round_trip, Check&& check) {
  ++t.cases;
  int used = -1;
  try {
    used = lcmtypes::decodeChecked(packet.data(), static_cast<int>(packet.size()), msg);
  } catch (const std::exception& e) {
    t.fail("decodeChecked threw " + typeName(e) + ": " + e.what(), packet);
    return;
  }
  if (used < 0) {
    ++t.refused;
    return;
  }
  if (used > static_cast<int>(packet.size())) {
    t.fail("decodeChecked used " + std::to_string(used) + " bytes", packet);
    return;
  }
  ++t.decoded;
  if (exact_round_trip) {
    const Bytes again = encode(msg);
    if (!std::equal(again.begin(), again.end(), packet.begin(), packet.begin() + used))
      t.fail("the decoded message does not encode back to the packet", packet);
  }
  check(msg, packet);
}

/// The four kinds of packets for one type: random buffers, random bodies behind the type's hash,
/// every truncation of valid encodings (all refused), corrupted valid encodings. `valid(rng)` makes
/// a valid message, `double_fields(encoding)` the offsets corrupt() aims at.
template <class Message, class Valid, class Fields, class Check>
PacketTally fuzzType(const std::string& name, std::uint32_t seed, bool exact_round_trip, Valid&& valid, Fields&& double_fields,
                     Check&& check) {
  PacketTally t{name};
  Mutator m(seed);
  std::mt19937_64 rng(seeded(seed));
  Message msg;
  // Valid encodings decode to their full size (a decodeChecked that refuses them is wrong).
  for (int i = 0; i < 200; ++i) {
    const Bytes b = encode(valid(rng));
    Message out;
    REQUIRE(lcmtypes::decodeChecked(b.data(), static_cast<int>(b.size()), out) == static_cast<int>(b.size()));
    REQUIRE(encode(out) == b);
  }
  // (a) random buffers of 0..4096 bytes (almost all fail the hash).
  for (int i = 0; i < scaled(kRandomPackets); ++i) {
    Bytes b(m.uniform(0, 4096));
    for (auto& x : b) x = static_cast<std::uint8_t>(m.uniform(0, 255));
    decodeCase(t, b, msg, exact_round_trip, check);
  }
  // (a') random bodies of 0..4096 bytes behind the right hash, so the decoder reads the counts.
  const Bytes hash = [] {
    Bytes h(8);
    const auto v = static_cast<std::uint64_t>(Message::getHash());
    for (int i = 0; i < 8; ++i) h[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (56 - 8 * i));
    return h;
  }();
  for (int i = 0; i < scaled(kRandomBodies); ++i) {
    Bytes b = hash;
    b.resize(8 + m.uniform(0, 4096));
    for (std::size_t k = 8; k < b.size(); ++k) b[k] = static_cast<std::uint8_t>(m.uniform(0, 255));
    decodeCase(t, b, msg, exact_round_trip, check);
  }
  // (b) valid encodings cut at every length: all refused (a prefix never holds every field).
  for (int i = 0; i < scaled(kTruncatedSamples); ++i) {
    const Bytes full = encode(valid(rng));
    for (std::size_t n = 0; n < full.size(); ++n) {
      const Bytes cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
      const long before = t.refused;
      decodeCase(t, cut, msg, exact_round_trip, check);
      if (t.refused == before) t.fail("a truncated encoding (" + std::to_string(n) + " of " + std::to_string(full.size()) + " bytes) decoded", cut);
    }
  }
  // (c) valid encodings with corrupted bytes, counts or doubles.
  for (int i = 0; i < scaled(kCorruptPackets); ++i) {
    const Bytes full = encode(valid(rng));
    decodeCase(t, corrupt(full, m, double_fields(full)), msg, exact_round_trip, check);
  }
  return t;
}

std::vector<std::size_t> noFields(const Bytes&) { return {}; }

std::int32_t getInt32(const Bytes& b, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | b[at + i];
  return static_cast<std::int32_t>(v);
}

/// A valid state of `robot` near its nominal posture, with a random unit quaternion.
lcmt_robot_state robotState(const model::RobotDescription& robot, std::mt19937_64& rng, int64_t seq) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd q = robot.nominalConfiguration();
  Eigen::Vector4d quat(n(rng), n(rng), n(rng), n(rng));
  q.segment<4>(3) = quat.normalized();
  for (int j = 0; j < robot.nj(); ++j) q[7 + j] += 0.1 * n(rng);
  lcmt_robot_state s{};
  s.utime = seq * 20000;
  s.seq = seq;
  s.sim_time = 0.02 * static_cast<double>(seq);
  s.nq = robot.nq();
  s.nv = robot.nv();
  s.num_joints = robot.nj();
  s.q.assign(q.data(), q.data() + q.size());
  for (int i = 0; i < s.nv; ++i) s.v.push_back(n(rng));
  s.base_quaternion[0] = 1.0;
  s.joint_torque.assign(static_cast<std::size_t>(s.num_joints), 0.0);
  s.num_contacts = static_cast<int32_t>(robot.contacts.size());
  s.contact.assign(robot.contacts.size(), 1);
  s.contact_force_z.assign(robot.contacts.size(), 50.0);
  return s;
}

/// Offsets of sim_time, q and v in an lcmt_robot_state encoding (hash first).
std::vector<std::size_t> stateFields(const Bytes& b) {
  std::vector<std::size_t> out = {8 + 16};  // sim_time
  const std::int32_t nq = getInt32(b, 32);
  for (std::int32_t i = 0; i < nq; ++i) out.push_back(36 + 8 * static_cast<std::size_t>(i));
  const std::size_t v0 = 36 + 8 * static_cast<std::size_t>(nq) + 4;
  const std::int32_t nv = getInt32(b, v0 - 4);
  for (std::int32_t i = 0; i < nv; ++i) out.push_back(v0 + 8 * static_cast<std::size_t>(i));
  return out;
}

/// Offsets of base_velocity, yaw_rate, base_height and ee_target in an lcmt_user_command encoding.
std::vector<std::size_t> userCommandFields(const Bytes& b) {
  return {16, 24, 32, 40, b.size() - 24, b.size() - 16, b.size() - 8};
}

void report(const PacketTally& t, const std::string& extra = "") {
  WARN(t.target << ": " << t.cases << " packets, " << t.decoded << " decoded, " << t.refused << " refused" << extra << ", "
                << t.failures << " failures");
  CHECK(t.failures == 0);
  CHECK(t.decoded > 0);
  CHECK(t.refused > 0);
}

}  // namespace

// =============================================================================================
// YAML loaders
// =============================================================================================

TEST_CASE("fuzz.yaml_ocp_settings: mutants of config/ocp.yaml load valid or throw ConfigError naming the file", "[fuzz]") {
  TempDir dir;
  // Sanity: the property can fail either way.
  const std::string bad = dir.file("bad_ocp.yaml");
  writeFile(bad, "horizon: {dt: .nan}\n");
  CHECK_THROWS_AS(ocp::loadOcpSettings(bad), ConfigError);
  CHECK_THROWS_WITH(ocp::loadOcpSettings(bad), Catch::Contains(bad) && Catch::Contains("horizon.dt"));
  fuzzFile("ocp settings", kConfigDir + "/ocp.yaml", dir, kSettingsMutants, 101, [](const std::string& path) {
    const ocp::OcpSettings s = ocp::loadOcpSettings(path);
    return validatorProblem([&] { ocp::validateOcpSettings(s); });
  });
}

TEST_CASE("fuzz.yaml_admm_settings: mutants of config/admm.yaml load valid or throw ConfigError naming the file", "[fuzz]") {
  TempDir dir;
  const std::string bad = dir.file("bad_admm.yaml");
  writeFile(bad, "rho: -1\n");
  CHECK_THROWS_WITH(admm::loadAdmmSettings(bad), Catch::Contains(bad) && Catch::Contains("rho"));
  fuzzFile("admm settings", kConfigDir + "/admm.yaml", dir, kSettingsMutants, 102, [](const std::string& path) {
    const admm::AdmmSettings s = admm::loadAdmmSettings(path);
    return validatorProblem([&] { admm::validateAdmmSettings(s); });
  });
}

TEST_CASE("fuzz.yaml_gait_settings: mutants of config/gait.yaml load valid or throw ConfigError naming the file", "[fuzz]") {
  TempDir dir;
  const std::string bad = dir.file("bad_gait.yaml");
  writeFile(bad, "velocity: [.inf, 0]\n");
  CHECK_THROWS_WITH(gait::loadGaitSettings(bad), Catch::Contains(bad) && Catch::Contains("velocity[0]"));
  fuzzFile("gait settings", kConfigDir + "/gait.yaml", dir, kSettingsMutants, 103, [](const std::string& path) {
    const gait::GaitSettings s = gait::loadGaitSettings(path);
    return validatorProblem([&] { gait::validateGaitSettings(s); });
  });
}

TEST_CASE("fuzz.yaml_simulator_config: mutants of config/simulator.yaml load valid or throw ConfigError naming the file", "[fuzz]") {
  TempDir dir;
  const std::string bad = dir.file("bad_simulator.yaml");
  writeFile(bad, "physics_rate: 1e308\n");
  CHECK_THROWS_WITH(simulator::loadSimulatorConfig(bad), Catch::Contains(bad) && Catch::Contains("control_period"));
  fuzzFile("simulator config", kConfigDir + "/simulator.yaml", dir, kSettingsMutants, 104, [](const std::string& path) {
    const simulator::SimulatorConfig c = simulator::loadSimulatorConfig(path);
    return validatorProblem([&] {
      simulator::validateSimulatorConfig(c, path);
      if (c.stepsPerControl() < 1 || c.stepsPerPublish() < 1 || c.stepsPerPush() < 1)
        throw std::runtime_error("step counts " + std::to_string(c.stepsPerControl()) + ", " +
                                 std::to_string(c.stepsPerPublish()) + ", " + std::to_string(c.stepsPerPush()));
    });
  });
}

namespace {

/// "" if `part` puts every joint and contact of `robot` in exactly one subsystem, with unique
/// non-empty names and ascending indices; else what is wrong.
std::string partitionProblem(const model::RobotDescription& robot, const std::vector<ocp::Subsystem>& part) {
  std::vector<int> joints(robot.joints.size(), 0), contacts(robot.contacts.size(), 0);
  std::set<std::string> names;
  for (const auto& s : part) {
    if (s.name.empty() || !names.insert(s.name).second) return "subsystem name '" + s.name + "'";
    if (s.joints.empty()) return "subsystem " + s.name + " owns no joint";
    if (!std::is_sorted(s.joints.begin(), s.joints.end()) || !std::is_sorted(s.contacts.begin(), s.contacts.end()))
      return "subsystem " + s.name + " indices not ascending";
    for (int j : s.joints) {
      if (j < 0 || j >= robot.nj()) return "joint index " + std::to_string(j);
      ++joints[static_cast<std::size_t>(j)];
    }
    for (int c : s.contacts) {
      if (c < 0 || c >= static_cast<int>(robot.contacts.size())) return "contact index " + std::to_string(c);
      ++contacts[static_cast<std::size_t>(c)];
    }
  }
  for (int n : joints)
    if (n != 1) return std::string("a joint in ") + std::to_string(n) + " subsystems";
  for (int n : contacts)
    if (n != 1) return std::string("a contact in ") + std::to_string(n) + " subsystems";
  return std::string();
}

}  // namespace

TEST_CASE("fuzz.yaml_partitions: mutants of every config/partitions file load a partition or throw ConfigError naming the file", "[fuzz]") {
  TempDir dir;
  const std::vector<std::string> files = filesIn(kConfigDir + "/partitions", ".yaml");
  REQUIRE(files.size() >= 2);
  std::map<std::string, model::RobotDescription> robots;
  for (const std::string& y : filesIn(kConfigDir + "/robots", ".yaml")) robots.emplace(robotName(y), model::loadRobotDescription(y));
  std::uint32_t seed = 200;
  for (const std::string& file : files) {
    const std::string robot_name = YAML::LoadFile(file)["robot"].as<std::string>();
    REQUIRE(robots.count(robot_name) == 1);
    const model::RobotDescription& robot = robots.at(robot_name);
    fuzzFile("partition", file, dir, kPartitionMutants, seed++,
             [&](const std::string& path) { return partitionProblem(robot, ocp::loadPartition(path, robot)); });
  }
  // Partitions derived by a rule (`auto:`), for a robot with an arm and for the published solo12.
  {
    const TempDir originals;
    for (const auto& [robot_name, rule] : {std::pair<std::string, std::string>{"quadruped_arm", "front_hind_arm"},
                                           std::pair<std::string, std::string>{"solo12", "left_right"}}) {
      const std::string file = originals.file(robot_name + "_auto.yaml");
      writeFile(file, "robot: " + robot_name + "\nauto: " + rule + "\n");
      const model::RobotDescription& robot = robots.at(robot_name);
      fuzzFile("partition", file, dir, kPartitionMutants, seed++,
               [&](const std::string& path) { return partitionProblem(robot, ocp::loadPartition(path, robot)); });
    }
  }
  // Sanity: a gap is refused with the file named.
  const std::string bad = dir.file("bad_partition.yaml");
  writeFile(bad, "robot: quadruped\nsubsystems:\n  - {name: front, joints: [LF_HAA], contacts: []}\n");
  CHECK_THROWS_WITH(ocp::loadPartition(bad, robots.at("quadruped")), Catch::Contains(bad) && Catch::Contains("no subsystem"));
}

TEST_CASE("fuzz.yaml_robots: mutants of every robot YAML load a sane robot or throw ConfigError naming the file", "[fuzz]") {
  TempDir dir;
  const std::vector<std::string> files = filesIn(kConfigDir + "/robots", ".yaml");
  REQUIRE(files.size() >= 2);
  // The URDFs next to the mutants, as the YAMLs name them.
  for (const std::string& urdf : filesIn(kConfigDir + "/robots", ".urdf"))
    fs::copy_file(urdf, dir.file(fs::path(urdf).filename().string()), fs::copy_options::overwrite_existing);
  std::uint32_t seed = 300;
  for (const std::string& file : files) {
    REQUIRE(robotProblem(model::loadRobotDescription(file)).empty());
    fuzzFile("robot", file, dir, kRobotMutants, seed++,
             [](const std::string& path) { return robotProblem(model::loadRobotDescription(path)); });
  }
  // A robot with a locked joint (quadruped_arm with arm_j6 held at 0.3 rad), fuzzed the same way.
  {
    std::string text = readFile(model::robotYamlPath("quadruped_arm"));
    const std::string joints = "arm_j5, arm_j6]", locks = "locked_joints: {}", posture = "arm_j5: 0.4, arm_j6: 0.0}";
    REQUIRE(text.find(joints) != std::string::npos);
    REQUIRE(text.find(locks) != std::string::npos);
    REQUIRE(text.find(posture) != std::string::npos);
    text = replaceAll(replaceAll(replaceAll(text, joints, "arm_j5]"), locks, "locked_joints: {arm_j6: 0.3}"), posture,
                      "arm_j5: 0.4}");
    const std::string locked = dir.file("quadruped_arm_locked.yaml");
    writeFile(locked, text);
    const model::RobotDescription d = model::loadRobotDescription(locked);
    REQUIRE(d.nj() == 17);
    REQUIRE(robotProblem(d).empty());
    fuzzFile("robot", locked, dir, kRobotMutants, seed++,
             [](const std::string& path) { return robotProblem(model::loadRobotDescription(path)); });
  }
  // Sanity: a posture outside the limits is refused with the file named.
  const std::string yaml = readFile(model::robotYamlPath("quadruped"));
  const std::string bad = dir.file("bad_robot.yaml");
  writeFile(bad, replaceAll(yaml, "LF_KFE: -1.56", "LF_KFE: 7"));
  CHECK_THROWS_WITH(model::loadRobotDescription(bad), Catch::Contains(bad) && Catch::Contains("nominal.posture.LF_KFE"));
}

// =============================================================================================
// URDF through the robot loader
// =============================================================================================

TEST_CASE("fuzz.urdf: mutants of every shipped URDF load a sane robot or throw ConfigError naming a file", "[fuzz]") {
  TempDir dir;
  std::uint32_t seed = 400;
  for (const std::string& yaml_file : filesIn(kConfigDir + "/robots", ".yaml")) {
    const model::RobotDescription original = model::loadRobotDescription(yaml_file);
    const std::string urdf_text = readFile(original.urdf_path);
    const std::string yaml_path = dir.file(robotName(yaml_file) + ".yaml");
    const std::string urdf_path = dir.file(robotName(yaml_file) + "_mutant.urdf");
    writeFile(yaml_path, withUrdf(readFile(yaml_file), robotName(yaml_file) + "_mutant.urdf"));
    writeFile(urdf_path, urdf_text);
    REQUIRE(robotProblem(model::loadRobotDescription(yaml_path)).empty());  // the copy loads as shipped
    Tally t{"urdf " + fs::path(original.urdf_path).filename().string()};
    Mutator m(seed++);
    for (int i = 0; i < scaled(kUrdfMutants); ++i) {
      std::string what;
      const std::string mutant = m.mutate(urdf_text, true, what);
      writeFile(urdf_path, mutant);
      expectLoadOrConfigError(t, what, mutant, {urdf_path, yaml_path},
                              [&] { return robotProblem(model::loadRobotDescription(yaml_path)); });
    }
    t.finish();
  }
  // Sanity: negative, zero, non-finite and huge masses and inertias of the hips and huge knee
  // offsets are refused, naming the URDF (urdfdom itself refuses numbers it cannot read, such as
  // nan or 1e400).
  const std::string yaml_file = model::robotYamlPath("quadruped");
  const std::string urdf_text = readFile(model::loadRobotDescription(yaml_file).urdf_path);
  const std::string yaml_path = dir.file("sanity.yaml"), urdf_path = dir.file("sanity.urdf");
  writeFile(yaml_path, withUrdf(readFile(yaml_file), "sanity.urdf"));
  const std::string mass = R"(<mass value="1.99"/>)", ixx = R"(ixx="0.00197099837")";
  const std::string knee = R"(<origin xyz="0 0 -0.25" rpy="0 0 0"/>)";
  const struct {
    std::string from, to, element;
  } bad[] = {{mass, R"(<mass value="-1.99"/>)", "<mass>"}, {mass, R"(<mass value="0"/>)", "<mass>"},
             {mass, R"(<mass value="nan"/>)", ""},          {mass, R"(<mass value="inf"/>)", ""},
             {ixx, R"(ixx="-0.00197099837")", "<inertia>"}, {ixx, R"(ixx="1e400")", ""},
             {ixx, R"(ixx="-inf")", ""},                   {mass, R"(<mass value="1e308"/>)", "<mass>"},
             {ixx, R"(ixx="1e300")", "<inertia>"},          {knee, R"(<origin xyz="0 0 -1e308" rpy="0 0 0"/>)", "<origin>"}};
  REQUIRE(urdf_text.find(knee) != std::string::npos);
  REQUIRE(urdf_text.find(mass) != std::string::npos);
  REQUIRE(urdf_text.find(ixx) != std::string::npos);
  for (const auto& b : bad) {
    writeFile(urdf_path, replaceAll(urdf_text, b.from, b.to));
    CHECK_THROWS_WITH(model::loadRobotDescription(yaml_path), Catch::Contains(urdf_path) && Catch::Contains(b.element));
  }
  // A joint loop urdfdom accepts (found by this fuzz: a duplicated <parent> line, tinyxml takes the
  // first): RH_HAA's parent becomes RH_thigh, its own grandchild, and the RH leg hangs below nothing.
  const std::string haa = "<joint name=\"RH_HAA\" type=\"revolute\">\n    <parent link=\"trunk\"/>";
  REQUIRE(urdf_text.find(haa) != std::string::npos);
  writeFile(urdf_path, replaceAll(urdf_text, haa, "<joint name=\"RH_HAA\" type=\"revolute\">\n    <parent link=\"RH_thigh\"/>"));
  CHECK_THROWS_WITH(model::loadRobotDescription(yaml_path), Catch::Contains(urdf_path) && Catch::Contains("is not below the root link"));
}

// =============================================================================================
// --cores
// =============================================================================================

TEST_CASE("fuzz.cores: random --cores lists parse to online cores or throw ConfigError naming the option", "[fuzz]") {
  const long online = ::sysconf(_SC_NPROCESSORS_ONLN);
  REQUIRE(online >= 1);
  Tally t{"--cores"};
  Mutator m(500);
  const std::vector<std::string> pieces = {"0", "1", std::to_string(online - 1), std::to_string(online), "-1", "+0", " 0",
                                           "0 ", "", ",", "x", "1e1", "0x1", "99999999999999999999", "2147483648",
                                           "\t", "00", "-0", std::string(1000, '1')};
  CHECK(runtime::parseCores("0", "--cores") == std::vector<int>{0});
  CHECK_THROWS_WITH(runtime::parseCores("0,,1", "--cores"), Catch::Contains("--cores"));
  for (int i = 0; i < scaled(kCoreLists); ++i) {
    std::string text;
    const std::size_t n = m.uniform(1, 4);
    for (std::size_t k = 0; k < n; ++k) text += (k > 0 ? "," : "") + m.pick(pieces);
    expectLoadOrConfigError(t, text, text, {"--cores"}, [&] {
      const std::vector<int> cores = runtime::parseCores(text, "--cores");
      if (cores.empty()) return std::string("no core");
      for (int c : cores)
        if (c < 0 || c >= online) return "core " + std::to_string(c) + " of " + std::to_string(online);
      return std::string();
    });
  }
  t.finish();
}

// =============================================================================================
// LCM decoders and the checks after them
// =============================================================================================

TEST_CASE("fuzz.lcm_generated_decoders: counts that the lcm-gen decoders do not check are refused by decodeChecked", "[fuzz]") {
  // Why decodeChecked exists (input_check.hpp): the lcm-gen 1.3.1 decoders resize before they
  // check, and throw std::length_error for these packets. That is lcm-gen's behaviour, only
  // reported here; decodeChecked must refuse them either way.
  auto generated = [](auto& message, const Bytes& b) {
    try {
      return std::to_string(message.decode(b.data(), 0, static_cast<int>(b.size())));
    } catch (const std::exception& e) {
      return "threw " + typeName(e);
    }
  };
  lcmt_robot_state s{};
  s.nq = 7;
  s.q.assign(7, 0.0);
  s.q[3] = 1.0;
  s.nv = 6;
  s.v.assign(6, 0.0);
  Bytes b = encode(s);
  putInt32(b, 32, -1);  // nq
  lcmt_robot_state out;
  WARN("generated lcmt_robot_state decoder, nq = -1: " << generated(out, b));
  CHECK(lcmtypes::decodeChecked(b.data(), static_cast<int>(b.size()), out) < 0);
  putInt32(b, 32, std::numeric_limits<std::int32_t>::max());  // 16 GiB of q if resized first
  CHECK(lcmtypes::decodeChecked(b.data(), static_cast<int>(b.size()), out) < 0);
  lcmt_user_command u{};
  u.gait = "trot";
  Bytes c = encode(u);
  putInt32(c, 48, 0);  // gait length (with its terminating 0): at least 1
  lcmt_user_command uout;
  WARN("generated lcmt_user_command decoder, gait length 0: " << generated(uout, c));
  CHECK(lcmtypes::decodeChecked(c.data(), static_cast<int>(c.size()), uout) < 0);
  putInt32(c, 48, -7);
  CHECK(lcmtypes::decodeChecked(c.data(), static_cast<int>(c.size()), uout) < 0);
}

TEST_CASE("fuzz.lcm_robot_state: random and corrupted ROBOT_STATE packets never throw, and checkState refuses every bad state", "[fuzz]") {
  std::map<std::string, long> verdicts;
  std::uint32_t seed = 600;
  for (const std::string name : {"quadruped", "quadruped_arm"}) {
    const model::RobotDescription robot = model::loadRobotDescription(model::robotYamlPath(name));
    int64_t seq = 0;
    auto valid = [&](std::mt19937_64& rng) {
      // Mostly states of this robot (so that corruptions reach checkState's value checks), some
      // of random sizes.
      if (std::uniform_int_distribution<int>(0, 9)(rng) == 0) return lcmtypes::sampleRobotState(rng);
      return robotState(robot, rng, ++seq);
    };
    auto check = [&](const lcmt_robot_state& s, const Bytes& packet) {
      // What checkState must refuse (stand_controller.hpp): wrong sizes, non-finite q, v or
      // sim_time, a base quaternion whose norm is off 1 by more than 1e-3.
      const int nj = robot.nj();
      const bool sizes = s.num_joints == nj && s.nq == 7 + nj && s.nv == 6 + nj &&
                         static_cast<int>(s.q.size()) == s.nq && static_cast<int>(s.v.size()) == s.nv;
      bool finite_values = std::isfinite(s.sim_time);
      for (double x : s.q) finite_values = finite_values && std::isfinite(x);
      for (double x : s.v) finite_values = finite_values && std::isfinite(x);
      const bool quaternion = sizes && finite_values &&
                              std::abs(std::sqrt(s.q[3] * s.q[3] + s.q[4] * s.q[4] + s.q[5] * s.q[5] + s.q[6] * s.q[6]) - 1.0) <= 1e-3;
      std::string why;
      coordinator::StateCheck got = coordinator::StateCheck::kOk;
      try {
        got = coordinator::checkState(robot, s, &why);
      } catch (const std::exception& e) {
        FAIL_CHECK("checkState threw " << typeName(e) << ": " << e.what());
        return;
      }
      const bool accepted = got == coordinator::StateCheck::kOk;
      ++verdicts[accepted ? "accepted" : !sizes ? "wrong size" : !finite_values ? "non-finite" : "bad quaternion"];
      if (accepted != (sizes && finite_values && quaternion)) {
        std::ostringstream p;
        p << name << ": checkState " << (accepted ? "accepted" : "refused (" + why + ")") << " a state with sizes "
          << (sizes ? "ok" : "wrong") << ", values " << (finite_values ? "finite" : "non-finite") << ", quaternion "
          << (quaternion ? "ok" : "bad") << ", sim_time " << s.sim_time;
        FAIL_CHECK(p.str() << " (" << packet.size() << " bytes)");
      }
      if (!accepted && why.empty()) FAIL_CHECK("checkState refused without saying why");
    };
    const PacketTally t = fuzzType<lcmt_robot_state>("lcmt_robot_state " + name, seed++, true,
                                                     valid, stateFields, check);
    report(t);
  }
  std::ostringstream v;
  for (const auto& [k, n] : verdicts) v << k << " " << n << ", ";
  WARN("checkState verdicts on decoded states: " << v.str());
  CHECK(verdicts["accepted"] > 0);
  CHECK(verdicts["non-finite"] > 0);
  CHECK(verdicts["bad quaternion"] > 0);
  CHECK(verdicts["wrong size"] > 0);
}

TEST_CASE("fuzz.lcm_user_command: random and corrupted USER_COMMAND packets never throw, and applyUserCommand refuses every bad command", "[fuzz]") {
  // The coordinator's MpcController (centralized, in-process solver, N = 10); only applyUserCommand
  // runs, nothing is solved.
  const model::RobotDescription robot = model::loadRobotDescription(model::robotYamlPath("quadruped"));
  ocp::OcpSettings ocp_settings = ocp::loadOcpSettings(ocp::defaultOcpSettingsPath());
  ocp_settings.nodes = 10;
  const model::Model md = model::buildModel(robot);
  admm::AdmmDriver driver(robot, {ocp::centralized(md)}, ocp_settings, admm::loadAdmmSettings(admm::defaultAdmmSettingsPath()));
  coordinator::MpcController mpc(driver, robot, coordinator::MpcSettings{});
  std::map<std::string, long> verdicts;
  auto check = [&](const lcmt_user_command& c, const Bytes& packet) {
    // What applyUserCommand must refuse (gait.cpp validateGaitSettings): velocity, yaw rate or
    // base height outside the gait settings' limits (max_velocity, max_yaw_rate,
    // base_height_limits; 0 is the nominal height), non-finite values, an unknown gait (empty keeps
    // the current one), a non-finite end-effector target when set.
    const gait::GaitSettings& lim = mpc.references().settings();
    const bool velocity = std::abs(c.base_velocity[0]) <= lim.max_velocity[0] && std::abs(c.base_velocity[1]) <= lim.max_velocity[1];
    const bool yaw = std::abs(c.yaw_rate) <= lim.max_yaw_rate;
    const bool height = c.base_height == 0.0 || (c.base_height >= lim.min_base_height && c.base_height <= lim.max_base_height);
    const bool gait = c.gait.empty() || c.gait == "trot" || c.gait == "pace" || c.gait == "crawl" || c.gait == "stand";
    const bool target = !c.has_ee_target || (std::isfinite(c.ee_target[0]) && std::isfinite(c.ee_target[1]) && std::isfinite(c.ee_target[2]));
    const bool good = velocity && yaw && height && gait && target;
    const gait::GaitSettings before = mpc.references().settings();
    std::string why;
    bool accepted = false;
    try {
      accepted = mpc.applyUserCommand(c, &why);
    } catch (const std::exception& e) {
      FAIL_CHECK("applyUserCommand threw " << typeName(e) << ": " << e.what());
      return;
    }
    ++verdicts[accepted ? "accepted" : "refused"];
    const gait::GaitSettings& after = mpc.references().settings();
    if (accepted != good)
      FAIL_CHECK("applyUserCommand " << (accepted ? "accepted" : "refused (" + why + ")") << " velocity (" << c.base_velocity[0]
                                     << ", " << c.base_velocity[1] << "), yaw rate " << c.yaw_rate << ", height "
                                     << c.base_height << ", gait '" << c.gait << "', target " << int(c.has_ee_target) << " ("
                                     << c.ee_target[0] << ", " << c.ee_target[1] << ", " << c.ee_target[2] << ")");
    if (!accepted && (after.velocity != before.velocity || after.yaw_rate != before.yaw_rate ||
                      after.base_height != before.base_height || after.gait != before.gait))
      FAIL_CHECK("a refused user command changed the command in force (" << packet.size() << " bytes)");
    if (accepted && !(after.velocity.allFinite() && std::isfinite(after.yaw_rate) && std::isfinite(after.base_height)))
      FAIL_CHECK("an accepted user command left non-finite values in force");
  };
  const PacketTally t = fuzzType<lcmt_user_command>("lcmt_user_command", 700, false, lcmtypes::sampleUserCommand,
                                                    userCommandFields, check);
  report(t);
  std::ostringstream v;
  for (const auto& [k, n] : verdicts) v << k << " " << n << ", ";
  WARN("applyUserCommand verdicts on decoded commands: " << v.str());
  CHECK(verdicts["accepted"] > 0);
  CHECK(verdicts["refused"] > 0);
}

TEST_CASE("fuzz.lcm_joint_command_and_telemetry: random and corrupted packets never throw and decode back", "[fuzz]") {
  // No C++ check follows these decoders (the simulator checks joint commands inside
  // Simulator::onCommand; telemetry is read by lcm-spy), so the property is the decode itself.
  auto none = [](const auto&, const Bytes&) {};
  report(fuzzType<lcmt_joint_command>("lcmt_joint_command", 800, true, lcmtypes::sampleJointCommand, noFields, none));
  report(fuzzType<lcmt_mpc_telemetry>("lcmt_mpc_telemetry", 900, false, lcmtypes::sampleTelemetry, noFields, none));
}
