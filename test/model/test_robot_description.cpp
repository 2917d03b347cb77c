// Tests of model/robot_description: the toy robot loads as written, and every malformed variant
// (written to a temporary folder from the good files with one edit) fails with a ConfigError whose
// message names the file, the element and the offending value.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "model/config_error.hpp"
#include "model/robot_description.hpp"
#include "test_data.hpp"

using splitmpc::ConfigError;
using splitmpc::model::loadRobotDescription;
using Catch::Matchers::Contains;

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Replaces exactly one occurrence of `from` (the test fails if the template does not contain it,
/// so an edit cannot silently become a no-op).
std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  text.replace(pos, from.size(), to);
  return text;
}

/// Writes a robot variant into its own temporary folder and returns the YAML path.
std::string writeVariant(const std::string& tag, const std::string& yaml, const std::string& urdf) {
  const auto dir = std::filesystem::temp_directory_path() / ("splitmpc_test_model_" + std::to_string(::getpid()) + "_" + tag);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "toy.urdf") << urdf;
  std::ofstream(dir / "toy.yaml") << yaml;
  return (dir / "toy.yaml").string();
}

const std::string kYaml = readFile(splitmpc::test::toyYaml());
const std::string kUrdf = readFile(splitmpc::test::toyUrdf());

/// Loads `yaml_path`, requires a ConfigError, returns its message.
std::string loadError(const std::string& yaml_path) {
  try {
    loadRobotDescription(yaml_path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  FAIL("expected a ConfigError for " << yaml_path);
  return {};
}

/// loadError on a variant written by writeVariant, removing the variant's folder afterwards.
std::string variantError(const std::string& yaml_path) {
  std::string message;
  try {
    message = loadError(yaml_path);
  } catch (...) {
    std::filesystem::remove_all(std::filesystem::path(yaml_path).parent_path());
    throw;
  }
  std::filesystem::remove_all(std::filesystem::path(yaml_path).parent_path());
  return message;
}

std::string yamlError(const std::string& tag, const std::string& from, const std::string& to) {
  return variantError(writeVariant(tag, replaceOnce(kYaml, from, to), kUrdf));
}
std::string urdfError(const std::string& tag, const std::string& from, const std::string& to) {
  return variantError(writeVariant(tag, kYaml, replaceOnce(kUrdf, from, to)));
}

}  // namespace

TEST_CASE("toy robot loads with YAML joint order, merged limits and nominal posture", "[robot_description]") {
  const auto d = loadRobotDescription(splitmpc::test::toyYaml());
  CHECK(d.name == "toy");
  CHECK(d.base_link == "trunk");
  REQUIRE(d.joints == std::vector<std::string>{"L_hip", "L_knee", "arm_yaw", "R_hip", "R_knee"});
  CHECK(d.nj() == 5);
  CHECK(d.nq() == 12);
  CHECK(d.nv() == 11);
  CHECK(d.jointIndex("arm_yaw") == 2);
  CHECK(d.jointIndex("nope") == -1);
  CHECK(std::filesystem::equivalent(d.urdf_path, splitmpc::test::toyUrdf()));
  REQUIRE(d.urdf);
  // Limits are copied exactly from the file, hence exact comparisons.
  CHECK(d.limits[1].lower == -2.5);
  CHECK(d.limits[1].upper == -0.1);
  CHECK(d.limits[1].velocity == 20.0);
  CHECK(d.limits[1].effort == 30.0);
  CHECK(d.limits[2].effort == 12.0);  // YAML override
  CHECK(d.limits[2].lower == -3.0);   // not overridden: URDF value kept
  REQUIRE(d.contacts.size() == 2);
  CHECK(d.contacts[1].name == "R");
  CHECK(d.contacts[1].frame == "R_foot");
  CHECK(d.contacts[1].radius == 0.02);
  REQUIRE(d.end_effectors.size() == 1);
  CHECK(d.end_effectors[0].frame == "arm_ee");
  const Eigen::VectorXd q = d.nominalConfiguration();
  REQUIRE(q.size() == 12);
  CHECK(q.head<7>() == (Eigen::VectorXd(7) << 0, 0, 0.35, 1, 0, 0, 0).finished());
  CHECK(q.tail(5) == (Eigen::VectorXd(5) << 0.3, -0.8, 0.0, 0.3, -0.8).finished());
}

TEST_CASE("unreadable or unparsable files are reported with their path", "[robot_description]") {
  const std::string missing = (std::filesystem::temp_directory_path() / "splitmpc_no_such_robot.yaml").string();
  const std::string e1 = loadError(missing);
  CHECK_THAT(e1, Contains(missing) && Contains("cannot be opened"));

  const std::string e2 = variantError(writeVariant("bad_yaml", "name: toy\njoints: [a, b\n", kUrdf));
  CHECK_THAT(e2, Contains("toy.yaml") && Contains("line") && Contains("YAML parse error"));

  const std::string e3 = yamlError("missing_urdf", "urdf: toy.urdf", "urdf: nothere.urdf");
  CHECK_THAT(e3, Contains("toy.yaml: urdf (line 3)") && Contains("'nothere.urdf' cannot be read"));

  const std::string e4 = urdfError("bad_urdf", "</robot>", "");
  CHECK_THAT(e4, Contains("toy.urdf: <robot>: urdfdom could not parse"));

  const std::string e5 = yamlError("missing_key", "base_link: trunk\n", "");
  CHECK_THAT(e5, Contains("toy.yaml: base_link") && Contains("missing key"));

  const std::string e6 = yamlError("missing_nominal_key", "  base_height: 0.35\n", "");
  CHECK_THAT(e6, Contains("nominal.base_height") && Contains("missing key"));
}

TEST_CASE("joint list errors name the YAML entry and the URDF", "[robot_description]") {
  const std::string e1 = yamlError("joint_missing", "L_hip, L_knee,", "L_hip, L_KNEE,");
  CHECK_THAT(e1, Contains("toy.yaml: joints[1] (line 5): 'L_KNEE' is not a joint of toy.urdf") &&
                     Contains("expected one of: L_hip, L_knee, R_hip, R_knee, arm_yaw"));

  const std::string e2 = yamlError("joint_fixed", "arm_yaw, R_hip", "arm_yaw, L_foot_fixed, R_hip");
  CHECK_THAT(e2, Contains("joints[3]") && Contains("'L_foot_fixed' is a fixed joint") &&
                     Contains("expected a revolute joint"));

  const std::string e3 = yamlError("joint_unlisted", ", R_knee]", "]");
  CHECK_THAT(e3, Contains("toy.yaml: joints") && Contains("revolute joint 'R_knee' of toy.urdf is not listed"));

  const std::string e4 = yamlError("joint_twice", "R_hip, R_knee]", "R_hip, R_knee, L_hip]");
  CHECK_THAT(e4, Contains("joints[5]") && Contains("'L_hip' is listed twice"));

  const std::string e5 = urdfError("joint_prismatic", "name=\"arm_yaw\" type=\"revolute\"", "name=\"arm_yaw\" type=\"prismatic\"");
  CHECK_THAT(e5, Contains("toy.urdf: joint 'arm_yaw': type 'prismatic' is not supported"));

  const std::string e6 = yamlError("base_unknown", "base_link: trunk", "base_link: torso");
  CHECK_THAT(e6, Contains("toy.yaml: base_link (line 4): 'torso' is not a link of toy.urdf"));

  const std::string e7 = yamlError("base_not_root", "base_link: trunk", "base_link: L_thigh");
  CHECK_THAT(e7, Contains("'L_thigh' is not the root link") && Contains("expected the root link 'trunk'"));
}

TEST_CASE("mass and inertia errors name the link and the values", "[robot_description]") {
  const std::string e1 = urdfError("mass_zero", "<mass value=\"0.4\"/>", "<mass value=\"0\"/>");
  CHECK_THAT(e1, Contains("toy.urdf: link 'L_shank' <inertial><mass>: value 0 (expected a finite mass > 0 kg)"));

  const std::string e2 = urdfError("mass_negative", "<mass value=\"5.0\"/>", "<mass value=\"-5\"/>");
  CHECK_THAT(e2, Contains("link 'trunk' <inertial><mass>: value -5"));

  const std::string e3 = urdfError("inertia_not_pd", "ixx=\"0.05\"", "ixx=\"-0.05\"");
  CHECK_THAT(e3, Contains("link 'trunk' <inertial><inertia>: ixx=-0.05") &&
                     Contains("expected a positive definite inertia"));

  // Positive definite but not a physical body: 0.01 + 0.01 < 0.1.
  const std::string e4 = urdfError("inertia_triangle",
                                   "ixx=\"0.0003\" ixy=\"0.0001\" ixz=\"0\" iyy=\"0.002\" iyz=\"0\" izz=\"0.002\"",
                                   "ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.1\"");
  CHECK_THAT(e4, Contains("link 'arm_link' <inertial><inertia>") && Contains("triangle inequality"));

  const std::string e5 = urdfError("no_inertial_moving",
                                   "<link name=\"R_shank\">\n    <inertial>\n      <origin xyz=\"0 0 -0.1\"/>\n"
                                   "      <mass value=\"0.4\"/>\n      <inertia ixx=\"0.002\" ixy=\"0\" ixz=\"0\" "
                                   "iyy=\"0.002\" iyz=\"0\" izz=\"0.0002\"/>\n    </inertial>\n  </link>",
                                   "<link name=\"R_shank\"/>");
  CHECK_THAT(e5, Contains("link 'R_shank': has no <inertial> but is moved by revolute joint 'R_knee'"));
}

TEST_CASE("contact and end-effector errors name the entry and the frame", "[robot_description]") {
  const std::string e1 = yamlError("contact_frame", "frame: R_foot", "frame: R_toe");
  CHECK_THAT(e1, Contains("toy.yaml: contacts[1].frame (line 8): 'R_toe' is not a link of toy.urdf"));

  const std::string e2 = yamlError("ee_frame", "frame: arm_ee", "frame: gripper");
  CHECK_THAT(e2, Contains("end_effectors[0].frame") && Contains("'gripper' is not a link"));

  const std::string e3 = yamlError("radius_zero", "frame: L_foot, radius: 0.02", "frame: L_foot, radius: 0");
  CHECK_THAT(e3, Contains("contacts[0].radius") && Contains("value 0 (expected a radius > 0 m)"));

  const std::string e4 = yamlError("radius_inf", "frame: L_foot, radius: 0.02", "frame: L_foot, radius: .inf");
  CHECK_THAT(e4, Contains("contacts[0].radius") && Contains("'.inf' is not finite"));

  const std::string e5 = yamlError("contact_twice", "{name: R, frame: R_foot", "{name: L, frame: R_foot");
  CHECK_THAT(e5, Contains("contacts[1].name") && Contains("'L' is used twice"));

  const std::string e6 = yamlError("radius_text", "frame: L_foot, radius: 0.02", "frame: L_foot, radius: big");
  CHECK_THAT(e6, Contains("'big' is not a number"));
}

TEST_CASE("limit and posture errors name the joint and the values", "[robot_description]") {
  const std::string e1 = urdfError("limit_order", "lower=\"-2.5\" upper=\"-0.1\" effort=\"30\" velocity=\"20\"/>\n  </joint>\n  <link name=\"L_foot\"/>",
                                   "lower=\"0.5\" upper=\"0.5\" effort=\"30\" velocity=\"20\"/>\n  </joint>\n  <link name=\"L_foot\"/>");
  CHECK_THAT(e1, Contains("toy.urdf: joint 'L_knee' <limit>: lower=0.5 upper=0.5 rad (expected finite lower < upper)"));

  const std::string e2 = yamlError("limit_velocity", "{arm_yaw: {effort: 12.0}}", "{arm_yaw: {velocity: 0}}");
  CHECK_THAT(e2, Contains("toy.yaml: limits.arm_yaw") && Contains("velocity=0 (expected a finite velocity > 0 rad/s)"));

  const std::string e3 = yamlError("limit_key", "{arm_yaw: {effort: 12.0}}", "{arm_yaw: {torque: 12.0}}");
  CHECK_THAT(e3, Contains("limits.arm_yaw.torque") && Contains("unknown key 'torque'"));

  const std::string e4 = yamlError("limit_joint", "{arm_yaw: {effort: 12.0}}", "{arm_roll: {effort: 12.0}}");
  CHECK_THAT(e4, Contains("limits.arm_roll") && Contains("'arm_roll' is not in `joints`"));

  const std::string e5 = yamlError("posture_missing", "arm_yaw: 0.0, ", "");
  CHECK_THAT(e5, Contains("nominal.posture") && Contains("joint 'arm_yaw' is missing"));

  const std::string e6 = yamlError("posture_range", "L_knee: -0.8", "L_knee: 0.2");
  CHECK_THAT(e6, Contains("nominal.posture.L_knee") && Contains("value 0.2 rad is outside the limits (expected within [-2.5, -0.1])"));

  const std::string e7 = yamlError("posture_nan", "L_knee: -0.8", "L_knee: .nan");
  CHECK_THAT(e7, Contains("nominal.posture.L_knee") && Contains("is not finite"));

  const std::string e8 = yamlError("height_negative", "base_height: 0.35", "base_height: -0.35");
  CHECK_THAT(e8, Contains("nominal.base_height") && Contains("value -0.35 (expected a height > 0 m)"));

  const std::string e9 = yamlError("posture_unknown", "L_hip: 0.3,", "L_hip: 0.3, L_toe: 0.1,");
  CHECK_THAT(e9, Contains("nominal.posture.L_toe") && Contains("'L_toe' is not in `joints`"));
}
