#include "simulator/simulator_config.hpp"

#include <cmath>
#include <limits>
#include <set>

#include <yaml-cpp/yaml.h>

#include "model/config_error.hpp"

namespace splitmpc::simulator {
namespace {

// Whole number of physics steps in `seconds` (to 1e-9 of a step), or -1 (also above INT_MAX steps,
// e.g. physics_rate 1e308, which static_cast<int> could not represent).
int wholeSteps(double seconds, double rate) {
  const double n = seconds * rate;
  const double r = std::round(n);
  const bool representable = r >= 1.0 && r <= static_cast<double>(std::numeric_limits<int>::max());
  return (representable && std::abs(n - r) < 1e-9 * std::max(1.0, r)) ? static_cast<int>(r) : -1;
}

class Reader {
 public:
  Reader(std::string file, YAML::Node root) : file_(std::move(file)), root_(std::move(root)) {}

  void checkKeys(const YAML::Node& node, const std::string& where, const std::set<std::string>& allowed) {
    if (!node.IsMap()) throw configError(file_, where.empty() ? "(top level)" : where, "expected a mapping");
    for (const auto& kv : node) {
      if (!kv.first.IsScalar())  // e.g. `[]: 1`; as<std::string>() would throw YAML::BadConversion
        throw configError(file_, where.empty() ? "key" : where + ".<key>",
                          "is not a name (expected one of: " + joinNames(std::vector<std::string>(allowed.begin(), allowed.end())) + ")");
      const std::string key = kv.first.Scalar();
      if (!allowed.count(key)) {
        std::vector<std::string> names(allowed.begin(), allowed.end());
        throw configError(file_, where.empty() ? key : where + "." + key,
                          "unknown key (expected one of: " + joinNames(names) + ")");
      }
    }
  }

  template <class T>
  void get(const YAML::Node& node, const std::string& where, const char* key, T& out) {
    const YAML::Node v = node[key];
    if (!v) return;
    const std::string path = where.empty() ? key : where + "." + key;
    try {
      out = v.as<T>();
    } catch (const YAML::Exception&) {
      throw configError(file_, path, "'" + (v.IsScalar() ? v.Scalar() : std::string("<non-scalar>")) +
                                         "' is not a " + typeName<T>());
    }
  }

 private:
  template <class T>
  static const char* typeName() {
    if constexpr (std::is_same_v<T, bool>) return "boolean (true/false)";
    else if constexpr (std::is_same_v<T, std::string>) return "string";
    else if constexpr (std::is_integral_v<T>) return "non-negative integer";
    else return "number";
  }
  std::string file_;
  YAML::Node root_;
};

}  // namespace

int SimulatorConfig::stepsPerControl() const { return wholeSteps(control_period, physics_rate); }
int SimulatorConfig::stepsPerPublish() const { return wholeSteps(1.0 / state_publish_rate, physics_rate); }
int SimulatorConfig::stepsPerPush() const { return wholeSteps(push.duration, physics_rate); }

void validateSimulatorConfig(const SimulatorConfig& c, const std::string& src) {
  auto finite = [&](const char* key, double v) {
    if (!std::isfinite(v)) throw configError(src, key, formatNumber(v) + " is not a finite number");
  };
  auto positive = [&](const char* key, double v) {
    finite(key, v);
    if (!(v > 0.0)) throw configError(src, key, formatNumber(v) + " is not > 0");
  };
  auto nonNegative = [&](const char* key, double v) {
    finite(key, v);
    if (!(v >= 0.0)) throw configError(src, key, formatNumber(v) + " is not >= 0");
  };
  positive("physics_rate", c.physics_rate);
  positive("control_period", c.control_period);
  if (c.stepsPerControl() < 1)
    throw configError(src, "control_period", formatNumber(c.control_period) +
                                                 " s is not a whole number of physics steps of " +
                                                 formatNumber(c.timestep()) + " s");
  positive("state_publish_rate", c.state_publish_rate);
  if (c.stepsPerPublish() < 1)
    throw configError(src, "state_publish_rate", formatNumber(c.state_publish_rate) +
                                                     " Hz does not divide physics_rate " +
                                                     formatNumber(c.physics_rate) + " Hz");
  positive("lockstep_timeout", c.lockstep_timeout);
  if (!(c.fall_tilt > 0.0 && c.fall_tilt < std::acos(-1.0)))
    throw configError(src, "fall_tilt", formatNumber(c.fall_tilt) + " (expected rad in (0, pi))");
  if (!(c.hold_pitch >= 0.0 && c.hold_pitch < c.fall_tilt))
    throw configError(src, "hold_pitch", formatNumber(c.hold_pitch) + " (expected rad in [0, fall_tilt " + formatNumber(c.fall_tilt) + "))");
  nonNegative("push.max_force_per_mass", c.push.max_force_per_mass);
  positive("push.duration", c.push.duration);
  if (c.stepsPerPush() < 1)
    throw configError(src, "push.duration", formatNumber(c.push.duration) +
                                                " s is not a whole number of physics steps of " +
                                                formatNumber(c.timestep()) + " s");
  positive("push.interval", c.push.interval);
  if (c.push.interval <= c.push.duration)
    throw configError(src, "push.interval", formatNumber(c.push.interval) + " s is not longer than push.duration " +
                                                formatNumber(c.push.duration) + " s");
  nonNegative("push.start", c.push.start);
  if (c.lcm_url.empty()) throw configError(src, "lcm_url", "'' is empty (expected an LCM URL such as memq://)");
  if (c.state_channel.empty() || c.command_channel.empty() || c.state_channel == c.command_channel)
    throw configError(src, "channels", "'" + c.state_channel + "', '" + c.command_channel +
                                           "' (expected two different non-empty channel names)");
  finite("initial_base_height", c.initial_base_height);
  finite("gravity_z", c.gravity_z);
  nonNegative("friction", c.friction);
  nonNegative("joint_damping", c.joint_damping);
  nonNegative("joint_armature", c.joint_armature);
  nonNegative("duration", c.duration);
}

SimulatorConfig loadSimulatorConfig(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw configError(path, "(file)", "cannot be read (expected a simulator YAML file)");
  } catch (const YAML::Exception& e) {
    throw configError(path, "(file)", std::string("is not valid YAML: ") + e.what());
  }
  SimulatorConfig c;
  Reader r(path, root);
  if (!root || root.IsNull()) return c;
  r.checkKeys(root, "", {"physics_rate", "control_period", "state_publish_rate", "clock", "lockstep_timeout", "push",
                         "seed", "lcm_url", "channels", "torque_clipping", "trunk_contact", "fall_tilt", "hold_pitch", "initial_base_height", "gravity_z",
                         "friction", "joint_damping", "joint_armature", "duration"});
  r.get(root, "", "physics_rate", c.physics_rate);
  r.get(root, "", "control_period", c.control_period);
  r.get(root, "", "state_publish_rate", c.state_publish_rate);
  std::string clock = "lockstep";
  r.get(root, "", "clock", clock);
  if (clock == "lockstep")
    c.clock = ClockMode::Lockstep;
  else if (clock == "realtime")
    c.clock = ClockMode::Realtime;
  else
    throw configError(path, "clock", "'" + clock + "' is not a clock mode (expected lockstep or realtime)");
  r.get(root, "", "lockstep_timeout", c.lockstep_timeout);
  if (const YAML::Node push = root["push"]) {
    r.checkKeys(push, "push", {"enabled", "max_force_per_mass", "duration", "interval", "start", "direction"});
    r.get(push, "push", "enabled", c.push.enabled);
    r.get(push, "push", "max_force_per_mass", c.push.max_force_per_mass);
    r.get(push, "push", "duration", c.push.duration);
    r.get(push, "push", "interval", c.push.interval);
    r.get(push, "push", "start", c.push.start);
    std::string dir = "horizontal";
    r.get(push, "push", "direction", dir);
    if (dir != "horizontal" && dir != "3d")
      throw configError(path, "push.direction", "'" + dir + "' is not a push direction (expected horizontal or 3d)");
    c.push.horizontal = dir == "horizontal";
  }
  if (const YAML::Node seed = root["seed"]) {
    long long s = -1;
    r.get(root, "", "seed", s);
    if (s < 0) throw configError(path, "seed", "'" + seed.Scalar() + "' is not a non-negative integer");
    c.seed = static_cast<std::uint64_t>(s);
  }
  r.get(root, "", "lcm_url", c.lcm_url);
  if (const YAML::Node ch = root["channels"]) {
    r.checkKeys(ch, "channels", {"state", "command"});
    r.get(ch, "channels", "state", c.state_channel);
    r.get(ch, "channels", "command", c.command_channel);
  }
  r.get(root, "", "torque_clipping", c.torque_clipping);
  r.get(root, "", "trunk_contact", c.trunk_contact);
  r.get(root, "", "fall_tilt", c.fall_tilt);
  r.get(root, "", "hold_pitch", c.hold_pitch);
  r.get(root, "", "initial_base_height", c.initial_base_height);
  r.get(root, "", "gravity_z", c.gravity_z);
  r.get(root, "", "friction", c.friction);
  r.get(root, "", "joint_damping", c.joint_damping);
  r.get(root, "", "joint_armature", c.joint_armature);
  r.get(root, "", "duration", c.duration);
  validateSimulatorConfig(c, path);
  return c;
}

}  // namespace splitmpc::simulator
