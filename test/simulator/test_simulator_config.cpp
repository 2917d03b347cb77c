// Tests of simulator/simulator_config: the shipped config loads; bad values name file, key, value.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "model/config_error.hpp"
#include "simulator/simulator_config.hpp"

using splitmpc::simulator::loadSimulatorConfig;

namespace {

// Writes `text` to a file in the system temp folder (never the source tree) and returns its path.
std::string writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("splitmpc_test_simulator_" + name + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

TEST_CASE("config/simulator.yaml loads with the documented values", "[simulator_config]") {
  const auto c = loadSimulatorConfig(std::string(SPLITMPC_CONFIG_DIR) + "/simulator.yaml");
  CHECK(c.physics_rate == 1000.0);
  CHECK(c.control_period == 0.02);
  CHECK(c.stepsPerControl() == 20);
  CHECK(c.stepsPerPublish() == 2);
  CHECK(c.stepsPerPush() == 100);
  CHECK(c.clock == splitmpc::simulator::ClockMode::Lockstep);
  CHECK(c.push.enabled);
  CHECK(c.push.max_force_per_mass == 1.47);
  CHECK(c.push.horizontal);
  CHECK(c.torque_clipping);
  CHECK(c.trunk_contact);
  CHECK(c.fall_tilt == 0.5);
  CHECK(c.hold_pitch == 0.0);
  CHECK(c.lcm_url == "udpm://239.255.76.67:7667?ttl=0");
}

TEST_CASE("bad simulator settings fail with file, key, value and expectation", "[simulator_config]") {
  struct Case {
    const char* yaml;
    const char* key;
    const char* value;
  };
  const Case cases[] = {
      {"physics_rate: -5\n", "physics_rate", "-5"},
      {"control_period: 0.0125\n", "control_period", "0.0125"},     // 12.5 steps of 1 ms
      {"state_publish_rate: 300\n", "state_publish_rate", "300"},   // does not divide 1000 Hz
      {"clock: fast\n", "clock", "'fast'"},
      {"push: {interval: 0.05}\n", "push.interval", "0.05"},        // shorter than the push itself
      {"push: {direction: up}\n", "push.direction", "'up'"},
      {"push: {max_force_per_mass: abc}\n", "push.max_force_per_mass", "'abc'"},
      {"seed: -3\n", "seed", "'-3'"},
      {"physics_rte: 1000\n", "physics_rte", "unknown key"},
      {"push: {strength: 3}\n", "push.strength", "unknown key"},
      {"friction: -0.1\n", "friction", "-0.1"},
      {"lockstep_timeout: 0\n", "lockstep_timeout", "0"},
      {"fall_tilt: 4\n", "fall_tilt", "4 (expected rad in (0, pi))"},
      {"fall_tilt: 1.0\nhold_pitch: 1.2\n", "hold_pitch", "1.2 (expected rad in [0, fall_tilt 1))"},
  };
  for (const auto& c : cases) {
    INFO(c.yaml);
    const std::string path = writeTemp("bad", c.yaml);
    CHECK_THROWS_AS(loadSimulatorConfig(path), splitmpc::ConfigError);
    CHECK_THROWS_WITH(loadSimulatorConfig(path),
                      Catch::Contains(path + ": " + c.key) && Catch::Contains(c.value));
  }
  CHECK_THROWS_WITH(loadSimulatorConfig("/nonexistent/simulator.yaml"),
                    Catch::Contains("/nonexistent/simulator.yaml") && Catch::Contains("cannot be read"));
}
