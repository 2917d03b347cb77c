#pragma once
// Paths of the model tests' data files (set by test/model/CMakeLists.txt).
#include <string>

namespace splitmpc::test {
inline std::string modelDataDir() { return SPLITMPC_TEST_MODEL_DATA; }
inline std::string toyYaml() { return modelDataDir() + "/toy.yaml"; }
inline std::string toyUrdf() { return modelDataDir() + "/toy.urdf"; }
inline std::string vendorYaml() { return modelDataDir() + "/vendor.yaml"; }
inline std::string vendorUrdf() { return modelDataDir() + "/vendor.urdf"; }
inline std::string robotYaml(const std::string& name) {
  return std::string(SPLITMPC_CONFIG_DIR) + "/robots/" + name + ".yaml";
}
}  // namespace splitmpc::test
