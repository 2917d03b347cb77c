#pragma once
// Errors in input files (robot YAML/URDF, settings) are reported as splitmpc::ConfigError whose
// message reads "<file>: <element>: <problem>", the problem naming the offending value and what was
// expected, so that a user can fix the file without reading code.

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace splitmpc {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Builds "<file>: <element>: <problem>"; file is the path as given by the user, element names the
/// key or XML element (e.g. "joints[3]", "link 'LF_calf' <inertial>"), problem states value and
/// expectation (e.g. "'LF_KNEE' is not a joint of quadruped.urdf (expected one of: LF_HAA, ...)").
inline ConfigError configError(const std::string& file, const std::string& element,
                               const std::string& problem) {
  return ConfigError(file + ": " + element + ": " + problem);
}

/// Joins names as "a, b, c" for "expected one of: ..." messages.
inline std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += ", ";
    out += names[i];
  }
  return out;
}

/// Formats a number with enough digits to recognise it in the file.
inline std::string formatNumber(double value) {
  std::ostringstream os;
  os.precision(10);
  os << value;
  return os.str();
}

}  // namespace splitmpc
