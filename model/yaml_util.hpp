#pragma once
// Reading settings YAML files (config/admm.yaml, config/gait.yaml, config/teleop.yaml): typed
// scalars and key checks whose errors name the file, the key (with its line) and the expectation.

#include <cmath>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "model/config_error.hpp"

namespace splitmpc::model::yaml {

inline std::string at(const YAML::Node& node, const std::string& key) {
  if (node.IsDefined() && node.Mark().line >= 0) return key + " (line " + std::to_string(node.Mark().line + 1) + ")";
  return key;
}

/// The YAML document of `path`; ConfigError naming the file when it cannot be read ("expected
/// `expected`", e.g. "a gait settings YAML") or the line where it is not valid YAML.
inline YAML::Node loadFile(const std::string& path, const std::string& expected) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw configError(path, "file", "cannot be read (expected " + expected + ")");
  } catch (const YAML::Exception& e) {
    throw configError(path, "line " + std::to_string(e.mark.line + 1), "is not valid YAML: " + e.msg);
  }
}

inline void onlyKeys(const std::string& file, const YAML::Node& map, const std::string& prefix, const std::vector<std::string>& known) {
  if (!map.IsMap())
    throw configError(file, prefix.empty() ? "document" : at(map, prefix), "is not a mapping (expected keys " + joinNames(known) + ")");
  for (const auto& kv : map) {
    if (!kv.first.IsScalar())  // e.g. `[]: 1` or `{a: 1}: 1`; as<std::string>() would throw YAML::BadConversion
      throw configError(file, at(kv.first, prefix.empty() ? "key" : prefix + ".<key>"),
                        "is not a name (expected one of: " + joinNames(known) + ")");
    const std::string k = kv.first.Scalar();
    bool ok = false;
    for (const auto& n : known) ok = ok || n == k;
    if (!ok) throw configError(file, at(kv.first, prefix.empty() ? k : prefix + "." + k), "unknown key (expected one of: " + joinNames(known) + ")");
  }
}

/// A settings file whose every key is optional: its root mapping, every key checked against
/// `known` (a null node for an empty file, which keeps every default). ConfigError as loadFile and
/// onlyKeys give.
inline YAML::Node loadSettingsFile(const std::string& path, const std::string& expected,
                                   const std::vector<std::string>& known) {
  YAML::Node root = loadFile(path, expected);
  if (!root.IsNull()) onlyKeys(path, root, "", known);
  return root;
}

inline double number(const std::string& file, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) throw configError(file, at(node, key), "is not a scalar (expected a number)");
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    throw configError(file, at(node, key), "'" + node.Scalar() + "' is not a number (expected a number)");
  }
  if (!std::isfinite(v)) throw configError(file, at(node, key), "'" + node.Scalar() + "' is not finite (expected a finite number)");
  return v;
}

inline int integer(const std::string& file, const YAML::Node& node, const std::string& key) {
  const double v = number(file, node, key);
  if (v != std::floor(v) || std::fabs(v) > 1e9)
    throw configError(file, at(node, key), formatNumber(v) + " is not an integer (expected an integer)");
  return static_cast<int>(v);
}

inline bool boolean(const std::string& file, const YAML::Node& node, const std::string& key) {
  if (node.IsScalar()) {
    if (node.Scalar() == "true") return true;
    if (node.Scalar() == "false") return false;
  }
  throw configError(file, at(node, key), "'" + (node.IsScalar() ? node.Scalar() : std::string("?")) + "' is not a boolean (expected true or false)");
}


}  // namespace splitmpc::model::yaml
