// Settings loader (config/ocp.yaml), subsystem construction and the per-node variable counts.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>

#include "model/config_error.hpp"
#include "ocp_test_util.hpp"
#include "ocp/layout.hpp"
#include "ocp/subsystem.hpp"

using namespace splitmpc;

namespace {

/// Writes `text` to a temporary YAML file and returns its path.
std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string("/tmp/splitmpc_test_ocp_") + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

std::string loadError(const std::string& name, const std::string& text) {
  const std::string path = writeTemp(name, text);
  try {
    ocp::loadOcpSettings(path);
  } catch (const ConfigError& e) {
    std::remove(path.c_str());
    return e.what();
  }
  std::remove(path.c_str());
  return "";
}

}  // namespace

TEST_CASE("config/ocp.yaml loads and matches the documented defaults", "[settings]") {
  const ocp::OcpSettings s = ocp::loadOcpSettings(ocp::defaultOcpSettingsPath());
  const ocp::OcpSettings d;
  CHECK(s.nodes == 50);
  CHECK(s.dt == 0.01);
  CHECK(s.friction_coefficient == d.friction_coefficient);
  CHECK(s.baumgarte_gain == d.baumgarte_gain);
  CHECK(s.weights.base_position == d.weights.base_position);
  CHECK(s.weights.swing_foot == d.weights.swing_foot);
  CHECK(s.hessian == ocp::HessianMode::GaussNewton);
  CHECK(s.linear_solver == ocp::LinearSolver::Riccati);
  CHECK(s.linear_solver == d.linear_solver);
  CHECK(s.max_iter == 3);
  CHECK(s.source == ocp::defaultOcpSettingsPath());
}

TEST_CASE("a robot YAML's tuning.joint_velocity_weight replaces the file's joint velocity weight, and only it", "[settings]") {
  const ocp::OcpSettings file = ocp::loadOcpSettings(ocp::defaultOcpSettingsPath());
  // The shipped robots: anymal_kinova sets the weight (1.0 in its YAML), the paper's quadruped does not.
  const model::RobotDescription kinova = model::loadRobotDescription(test::robotYaml("anymal_kinova"));
  REQUIRE(kinova.joint_velocity_weight.has_value());
  const ocp::OcpSettings tuned = ocp::forRobot(file, kinova);
  CHECK(tuned.weights.joint_velocity == *kinova.joint_velocity_weight);
  CHECK(tuned.weights.joint_velocity != file.weights.joint_velocity);
  CHECK(tuned.weights.joint_torque == file.weights.joint_torque);
  CHECK(tuned.weights.swing_foot == file.weights.swing_foot);
  CHECK(tuned.max_iter == file.max_iter);
  CHECK_THAT(tuned.source, Catch::Matchers::Contains(file.source) && Catch::Matchers::Contains("anymal_kinova.yaml") &&
                               Catch::Matchers::Contains("tuning.joint_velocity_weight"));
  const model::RobotDescription quadruped = model::loadRobotDescription(test::robotYaml("quadruped"));
  CHECK_FALSE(quadruped.joint_velocity_weight.has_value());
  const ocp::OcpSettings plain = ocp::forRobot(file, quadruped);
  CHECK(plain.weights.joint_velocity == file.weights.joint_velocity);
  CHECK(plain.source == file.source);
}

TEST_CASE("every documented Hessian option is accepted", "[settings]") {
  const std::pair<const char*, ocp::HessianMode> options[] = {{"gauss_newton", ocp::HessianMode::GaussNewton},
                                                              {"limited_memory", ocp::HessianMode::LimitedMemory},
                                                              {"exact", ocp::HessianMode::Exact}};
  for (const auto& [name, mode] : options) {
    // The Riccati path takes the Gauss-Newton Hessian only; the others run on MUMPS.
    const std::string ls = mode == ocp::HessianMode::GaussNewton ? "riccati" : "mumps";
    const std::string path = writeTemp(std::string("hessian_") + name,
                                       std::string("solver: {hessian: ") + name + ", linear_solver: " + ls + "}\n");
    ocp::OcpSettings s;
    CHECK_NOTHROW(s = ocp::loadOcpSettings(path));
    std::remove(path.c_str());
    INFO(name);
    CHECK(s.hessian == mode);
  }
}

TEST_CASE("bad OCP settings are refused naming file and key and value and expectation", "[settings]") {
  std::string e = loadError("dt", "horizon: {dt: -0.01}\n");
  CHECK_THAT(e, Catch::Contains("splitmpc_test_ocp_dt.yaml") && Catch::Contains("horizon.dt") &&
                    Catch::Contains("-0.01") && Catch::Contains("expected"));
  e = loadError("unknown", "solver: {max_iterations: 3}\n");
  CHECK_THAT(e, Catch::Contains("solver.max_iterations") && Catch::Contains("unknown key") && Catch::Contains("max_iter"));
  e = loadError("hessian", "solver: {hessian: newton}\n");
  CHECK_THAT(e, Catch::Contains("solver.hessian") && Catch::Contains("'newton'") && Catch::Contains("gauss_newton") &&
                    Catch::Contains("exact"));
  e = loadError("linear_solver", "solver: {linear_solver: ma57}\n");
  CHECK_THAT(e, Catch::Contains("solver.linear_solver") && Catch::Contains("'ma57'") && Catch::Contains("riccati") &&
                    Catch::Contains("mumps"));
  e = loadError("riccati_exact", "solver: {hessian: exact, linear_solver: riccati}\n");
  CHECK_THAT(e, Catch::Contains("solver.linear_solver") && Catch::Contains("gauss_newton") && Catch::Contains("mumps"));
  e = loadError("weights", "weights: {swing_foot: [1, 2]}\n");
  CHECK_THAT(e, Catch::Contains("weights.swing_foot") && Catch::Contains("list of 3"));
  e = loadError("negative", "weights: {joint_torque: -1}\n");
  CHECK_THAT(e, Catch::Contains("weights.joint_torque") && Catch::Contains("-1") && Catch::Contains(">= 0"));
  e = loadError("nodes", "horizon: {nodes: 2.5}\n");
  CHECK_THAT(e, Catch::Contains("horizon.nodes") && Catch::Contains("integer"));
  e = loadError("mu", "contact: {friction_coefficient: abc}\n");
  CHECK_THAT(e, Catch::Contains("contact.friction_coefficient") && Catch::Contains("'abc'") && Catch::Contains("not a number"));
  CHECK_THROWS_AS(ocp::loadOcpSettings("/nonexistent/ocp.yaml"), ConfigError);

  // A posture override naming a joint the robot does not have is refused by the problem.
  ocp::OcpSettings s;
  s.source = "config/ocp.yaml";
  s.weights.joint_position_overrides["LF_KNEE"] = 1.0;
  const model::RobotDescription robot = model::loadRobotDescription(test::robotYaml("quadruped"));
  const model::Model model = model::buildModel(robot);
  try {
    ocp::OcpProblem p(robot, ocp::centralized(model), s);
    FAIL("expected a ConfigError");
  } catch (const ConfigError& err) {
    CHECK_THAT(err.what(), Catch::Contains("config/ocp.yaml") && Catch::Contains("joint_position_overrides.LF_KNEE") &&
                               Catch::Contains("LF_HAA"));
  }
}

TEST_CASE("subsystems: per-node decision variables match the paper", "[settings]") {
  const model::RobotDescription quad = model::loadRobotDescription(test::robotYaml("quadruped"));
  const model::RobotDescription arm = model::loadRobotDescription(test::robotYaml("quadruped_arm"));
  const model::Model mq = model::buildModel(quad), ma = model::buildModel(arm);

  const ocp::Subsystem all = ocp::centralized(mq);
  const ocp::Subsystem front = ocp::makeSubsystem(quad, "front", {"RF_HAA", "RF_HFE", "RF_KFE", "LF_HAA", "LF_HFE", "LF_KFE"},
                                                  {"RF", "LF"}, "test");
  const ocp::Subsystem arm_only = ocp::makeSubsystem(arm, "arm", {"arm_j1", "arm_j2", "arm_j3", "arm_j4", "arm_j5", "arm_j6"},
                                                     {}, "test");
  const ocp::Layout lc(50, all.nj(), all.nc()), lf(50, front.nj(), front.nc()), la(50, arm_only.nj(), arm_only.nc());
  std::ostringstream os;
  lc.printPerNode(os);
  os << " (centralized quadruped, paper 61)\n";
  lf.printPerNode(os);
  os << " (half quadruped, paper 37)\n";
  la.printPerNode(os);
  os << " (arm, paper 31)";
  WARN(os.str());
  CHECK(lc.nodeStride() == 61);
  CHECK(lf.nodeStride() == 37);
  CHECK(la.nodeStride() == 31);
  CHECK(front.joints == std::vector<int>{0, 1, 2, 3, 4, 5});  // sorted into YAML order
  CHECK(front.contacts == std::vector<int>{0, 1});

  auto error = [&](const std::vector<std::string>& j, const std::vector<std::string>& c) -> std::string {
    try {
      ocp::makeSubsystem(quad, "s", j, c, "partition.yaml: subsystems[0]");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  CHECK_THAT(error({"LF_KNEE"}, {}), Catch::Contains("partition.yaml") && Catch::Contains("joints[0]") &&
                                         Catch::Contains("'LF_KNEE'") && Catch::Contains("LF_HAA"));
  CHECK_THAT(error({"LF_HAA", "LF_HAA"}, {}), Catch::Contains("joints[1]") && Catch::Contains("twice"));
  CHECK_THAT(error({"LF_HAA"}, {"XX"}), Catch::Contains("contacts[0]") && Catch::Contains("'XX'") && Catch::Contains("LF, RF"));
  CHECK_THAT(error({}, {}), Catch::Contains("empty"));
}
