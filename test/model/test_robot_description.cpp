// Tests of model/robot_description: the toy robot loads as written, and every malformed variant
// (written to a temporary folder from the good files with one edit) fails with a ConfigError whose
// message names the file, the element and the offending value.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include <unistd.h>

#include "model/config_error.hpp"
#include "model/model.hpp"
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

/// Writes a robot variant (files `stem`.yaml and `stem`.urdf) into its own temporary folder and
/// returns the YAML path.
std::string writeVariant(const std::string& tag, const std::string& yaml, const std::string& urdf,
                         const std::string& stem = "toy") {
  const auto dir = std::filesystem::temp_directory_path() / ("splitmpc_test_model_" + std::to_string(::getpid()) + "_" + tag);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / (stem + ".urdf")) << urdf;
  std::ofstream(dir / (stem + ".yaml")) << yaml;
  return (dir / (stem + ".yaml")).string();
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

const std::string kVendorYaml = readFile(splitmpc::test::vendorYaml());
const std::string kVendorUrdf = readFile(splitmpc::test::vendorUrdf());

std::string vendorYamlError(const std::string& tag, const std::string& from, const std::string& to) {
  return variantError(writeVariant(tag, replaceOnce(kVendorYaml, from, to), kVendorUrdf, "vendor"));
}
std::string vendorUrdfError(const std::string& tag, const std::string& from, const std::string& to) {
  return variantError(writeVariant(tag, kVendorYaml, replaceOnce(kVendorUrdf, from, to), "vendor"));
}

/// Loads a variant written by writeVariant and removes its folder.
splitmpc::model::RobotDescription loadVariant(const std::string& yaml_path) {
  struct Remove {
    std::string dir;
    ~Remove() { std::filesystem::remove_all(dir); }
  } remove{std::filesystem::path(yaml_path).parent_path().string()};
  return loadRobotDescription(yaml_path);
}

Eigen::Matrix3d rotZ(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

/// Parallel-axis theorem: inertia of a point mass m at offset d from the reference point.
Eigen::Matrix3d shifted(double m, const Eigen::Vector3d& d) {
  return m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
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
                     Contains("expected a revolute or continuous joint"));

  const std::string e3 = yamlError("joint_unlisted", ", R_knee]", "]");
  CHECK_THAT(e3, Contains("toy.yaml: joints") && Contains("revolute joint 'R_knee' of toy.urdf is not listed") &&
                     Contains("`locked_joints: {R_knee: rad}`"));

  const std::string e4 = yamlError("joint_twice", "R_hip, R_knee]", "R_hip, R_knee, L_hip]");
  CHECK_THAT(e4, Contains("joints[5]") && Contains("'L_hip' is listed twice"));

  const std::string e5 = urdfError("joint_prismatic", "name=\"arm_yaw\" type=\"revolute\"", "name=\"arm_yaw\" type=\"prismatic\"");
  CHECK_THAT(e5, Contains("toy.urdf: joint 'arm_yaw': type 'prismatic' is not supported") &&
                     Contains("a prismatic joint only if locked"));

  const std::string e6 = yamlError("base_unknown", "base_link: trunk", "base_link: torso");
  CHECK_THAT(e6, Contains("toy.yaml: base_link (line 4): 'torso' is not a link of toy.urdf"));

  const std::string e7 = yamlError("base_not_root", "base_link: trunk", "base_link: L_thigh");
  CHECK_THAT(e7, Contains("'L_thigh' is not the root link") && Contains("expected the root link 'trunk'"));
}

TEST_CASE("mass and inertia errors name the link and the values", "[robot_description]") {
  const std::string e1 = urdfError("mass_zero", "<mass value=\"0.4\"/>", "<mass value=\"0\"/>");
  CHECK_THAT(e1, Contains("toy.urdf: link 'L_shank' <inertial><mass>: value 0 with a non-zero inertia") &&
                     Contains("(expected a mass > 0 kg, or all inertia entries 0 for a massless frame)"));

  const std::string e2 = urdfError("mass_negative", "<mass value=\"5.0\"/>", "<mass value=\"-5\"/>");
  CHECK_THAT(e2, Contains("link 'trunk' <inertial><mass>: value -5"));

  const std::string e3 = urdfError("inertia_not_pd", "ixx=\"0.05\"", "ixx=\"-0.05\"");
  CHECK_THAT(e3, Contains("link 'trunk' <inertial><inertia>: ixx=-0.05") &&
                     Contains("expected a positive semi-definite inertia"));

  // Positive definite but not a physical body: 0.01 + 0.01 < 0.1.
  const std::string e4 = urdfError("inertia_triangle",
                                   "ixx=\"0.0003\" ixy=\"0.0001\" ixz=\"0\" iyy=\"0.002\" iyz=\"0\" izz=\"0.002\"",
                                   "ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.1\"");
  CHECK_THAT(e4, Contains("toy.urdf: link 'arm_link' (moved by revolute joint 'arm_yaw'): body inertia about its centre "
                          "of mass has principal moments") &&
                     Contains("that violate the triangle inequality (expected I1 + I2 >= I3)"));
  // A link on a fixed joint may violate it alone when the body it is merged into does not (published
  // ANYmal C: depth-camera links): the massless end-effector frame becomes a rod (1e-6 + 1e-6 < 1e-5)
  // merged into the arm's body.
  const std::string rod = writeVariant("inertia_triangle_merged", kYaml,
                                       replaceOnce(kUrdf, "<link name=\"arm_ee\"/>",
                                                   "<link name=\"arm_ee\"><inertial><mass value=\"0.01\"/>"
                                                   "<inertia ixx=\"1e-6\" ixy=\"0\" ixz=\"0\" iyy=\"1e-6\" iyz=\"0\" izz=\"1e-5\"/>"
                                                   "</inertial></link>"));
  CHECK_NOTHROW(loadRobotDescription(rod));

  const std::string e5 = urdfError("no_inertial_moving",
                                   "<link name=\"R_shank\">\n    <inertial>\n      <origin xyz=\"0 0 -0.1\"/>\n"
                                   "      <mass value=\"0.4\"/>\n      <inertia ixx=\"0.002\" ixy=\"0\" ixz=\"0\" "
                                   "iyy=\"0.002\" iyz=\"0\" izz=\"0.0002\"/>\n    </inertial>\n  </link>",
                                   "<link name=\"R_shank\"/>");
  CHECK_THAT(e5, Contains("toy.urdf: link 'R_shank' (moved by revolute joint 'R_knee'): body mass 0 kg "
                              "(merged from links R_shank, R_foot joined by fixed joints)") &&
                     Contains("expected a moving body with a mass > 0 kg") && Contains("locked_joints: {R_knee: rad}"));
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

TEST_CASE("the optional tuning section gives per-robot gait, push, iteration and weight values, each checked",
          "[robot_description]") {
  const splitmpc::model::RobotDescription plain = loadRobotDescription(splitmpc::test::toyYaml());
  CHECK_FALSE(plain.step_frequency.has_value());
  CHECK_FALSE(plain.step_height.has_value());
  CHECK_FALSE(plain.push_max_force.has_value());
  CHECK_FALSE(plain.ipopt_iterations.has_value());
  CHECK_FALSE(plain.joint_velocity_weight.has_value());
  const std::string path = writeVariant(
      "tuning_ok",
      kYaml +
          "\ntuning: {step_frequency: 1.2, push_max_force: 4.5, ipopt_iterations: 2, share_weight: 3, joint_velocity_weight: 0.7}\n",
      kUrdf);
  const splitmpc::model::RobotDescription tuned = loadRobotDescription(path);
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
  CHECK(tuned.step_frequency == 1.2);
  CHECK_FALSE(tuned.step_height.has_value());
  CHECK(tuned.push_max_force == 4.5);
  CHECK(tuned.ipopt_iterations == 2);
  CHECK(tuned.joint_velocity_weight == 0.7);
  CHECK(tuned.share_weight == 3.0);
  CHECK_FALSE(plain.share_weight.has_value());

  const auto tuningError = [](const char* tag, const std::string& tuning) {
    return variantError(writeVariant(tag, kYaml + "\ntuning: " + tuning + "\n", kUrdf));
  };
  CHECK_THAT(tuningError("tuning_zero", "{step_frequency: 0}"),
             Contains("toy.yaml: tuning.step_frequency") && Contains("value 0 (expected a frequency > 0 Hz)"));
  CHECK_THAT(tuningError("tuning_negative", "{step_height: -0.1}"),
             Contains("tuning.step_height") && Contains("value -0.1 (expected a height >= 0 m)"));
  CHECK_THAT(tuningError("tuning_inf", "{push_max_force: .inf}"), Contains("tuning.push_max_force"));
  CHECK_THAT(tuningError("tuning_iterations", "{ipopt_iterations: 1.5}"),
             Contains("tuning.ipopt_iterations") && Contains("value 1.5 (expected an integer in 1..100)"));
  CHECK_THAT(tuningError("tuning_no_iterations", "{ipopt_iterations: 0}"),
             Contains("tuning.ipopt_iterations") && Contains("value 0 (expected an integer in 1..100)"));
  CHECK_THAT(tuningError("tuning_weight", "{joint_velocity_weight: -1}"),
             Contains("tuning.joint_velocity_weight") && Contains("value -1 (expected a weight >= 0 s^2/rad^2)"));
  CHECK_THAT(tuningError("tuning_weight_text", "{joint_velocity_weight: high}"), Contains("tuning.joint_velocity_weight"));
  CHECK_THAT(tuningError("tuning_share", "{share_weight: 0}"),
             Contains("tuning.share_weight") && Contains("value 0 (expected a weight > 0)"));
  CHECK_THAT(tuningError("tuning_key", "{step_length: 0.2}"),
             Contains("tuning.step_length") && Contains("unknown key 'step_length'"));
  CHECK_THAT(tuningError("tuning_list", "[1.35]"), Contains("tuning") && Contains("is not a mapping"));
  // A misspelt top-level key is refused, not ignored.
  CHECK_THAT(variantError(writeVariant("tuning_typo", kYaml + "\ntunning: {step_frequency: 1.2}\n", kUrdf)),
             Contains("toy.yaml: tunning") && Contains("unknown key 'tunning' (expected one of: name, urdf,"));
}

// =============================================================================================
// Vendor-style URDFs (vendor.urdf): massless frames, fixed chains, locked and continuous joints,
// package:// meshes. Composition tolerances: 1e-12 (absolute, in kg m, kg m^2 and m; the values
// are O(1e-3..1), so this is round-off of a handful of operations, far below any modelling error).
// =============================================================================================

TEST_CASE("vendor robot loads: massless frames merged, continuous joint unlimited, gripper locked", "[robot_description]") {
  using splitmpc::model::buildModel;
  const auto d = loadRobotDescription(splitmpc::test::vendorYaml());
  REQUIRE(d.nj() == 10);  // 8 leg joints, arm_yaw, lidar_spin; the two fingers are locked
  CHECK(d.nq() == 17);
  CHECK(d.nv() == 16);
  REQUIRE(d.locked_joints.size() == 2);
  CHECK(d.locked_joints[0].name == "finger_right_joint");  // file order
  CHECK(d.locked_joints[0].type == "revolute");
  CHECK(d.locked_joints[0].position == 0.4);
  CHECK(d.locked_joints[1].name == "finger_left_joint");
  CHECK(d.locked_joints[1].type == "prismatic");
  CHECK(d.locked_joints[1].position == 0.02);
  CHECK(d.urdf->getJoint("finger_right_joint")->type == urdf::Joint::FIXED);
  CHECK(d.urdf->getJoint("finger_left_joint")->type == urdf::Joint::FIXED);

  // Continuous joint: no position limits, velocity/effort from its URDF <limit>, any posture.
  const int lidar = d.jointIndex("lidar_spin");
  REQUIRE(lidar == 9);
  const auto& l = d.limits[static_cast<std::size_t>(lidar)];
  CHECK(l.lower == -std::numeric_limits<double>::infinity());
  CHECK(l.upper == std::numeric_limits<double>::infinity());
  CHECK_FALSE(l.positionLimited());
  CHECK(l.velocity == 30.0);
  CHECK(l.effort == 2.0);
  CHECK(d.nominal_posture[lidar] == 10.0);
  CHECK(d.limits[0].positionLimited());

  const auto model = buildModel(d);
  REQUIRE(model.nbodies == 11);
  CHECK(model.frames.size() == d.urdf->links_.size());  // every link, merged or not, is a frame

  // Body 0 = trunk + imu_link (mass 0) + camera chain (massless) + payload_a + payload_b, composed
  // by hand. payload_mount: Rz(pi/2) at (-0.1, 0, 0.05); payload_stack: Rx(pi/2) at (0, 0, 0.04) in
  // payload_a. payload_a com: (-0.1, 0, 0.05) + Rz (0.02, 0, 0) = (-0.1, 0.02, 0.05), inertia
  // Rz diag(1, 2, 3)e-3 Rz^T = diag(2, 1, 3)e-3. payload_b frame: R = Rz Rx maps its x, y, z to the
  // trunk's y, z, x; com (-0.1, 0, 0.09) + R (0, 0.01, 0) = (-0.1, 0, 0.10), inertia
  // diag(Izz, Ixx, Iyy) = diag(0.6, 0.5, 0.4)e-3.
  {
    const double m0 = 4.0, ma = 1.0, mb = 0.5, m = m0 + ma + mb;
    const Eigen::Vector3d c0(0, 0, 0), ca(-0.1, 0.02, 0.05), cb(-0.1, 0.0, 0.10);
    const Eigen::Vector3d c = (m0 * c0 + ma * ca + mb * cb) / m;
    const Eigen::Matrix3d I = Eigen::Vector3d(0.04, 0.06, 0.08).asDiagonal().toDenseMatrix() + shifted(m0, c0 - c) +
                              Eigen::Vector3d(0.002, 0.001, 0.003).asDiagonal().toDenseMatrix() + shifted(ma, ca - c) +
                              Eigen::Vector3d(0.0006, 0.0005, 0.0004).asDiagonal().toDenseMatrix() + shifted(mb, cb - c);
    const auto& b = model.inertias[0];
    CHECK(std::abs(b.mass - 5.5) <= 1e-12);
    CHECK((b.com - Eigen::Vector3d(-0.15 / 5.5, 0.02 / 5.5, 0.1 / 5.5)).cwiseAbs().maxCoeff() <= 1e-12);
    CHECK((b.com - c).cwiseAbs().maxCoeff() <= 1e-12);
    CHECK((b.inertia_com - I).cwiseAbs().maxCoeff() <= 1e-12);
  }

  // Massless frames stay named frames of the trunk at their fixed placements.
  const auto& imu = model.frames[static_cast<std::size_t>(model.frameIndex("imu_link"))];
  CHECK(imu.body == 0);
  CHECK((imu.placement.p - Eigen::Vector3d(0.05, 0, 0.02)).norm() <= 1e-12);
  CHECK((imu.placement.R - rotZ(0.5)).cwiseAbs().maxCoeff() <= 1e-12);
  const auto& cam = model.frames[static_cast<std::size_t>(model.frameIndex("camera_optical"))];
  CHECK(cam.body == 0);
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  CHECK((cam.placement.p - (Eigen::Vector3d(0.25, 0, 0.05) + Ry * Eigen::Vector3d(0.01, 0, 0))).norm() <= 1e-12);
  REQUIRE(model.end_effector_frames.size() == 2);
  CHECK(model.end_effector_frames[1] == model.frameIndex("camera_optical"));

  // Locked gripper: the fingers are frames of the arm body at the locked placements.
  const int arm = model.body_of_joint[static_cast<std::size_t>(d.jointIndex("arm_yaw"))];
  const auto& fr = model.frames[static_cast<std::size_t>(model.frameIndex("finger_right"))];
  CHECK(fr.body == arm);
  CHECK((fr.placement.p - Eigen::Vector3d(0.2, -0.01, 0)).norm() <= 1e-12);
  CHECK((fr.placement.R - rotZ(0.4)).cwiseAbs().maxCoeff() <= 1e-12);
  const auto& fl = model.frames[static_cast<std::size_t>(model.frameIndex("finger_left"))];
  CHECK(fl.body == arm);
  CHECK((fl.placement.p - Eigen::Vector3d(0.2, 0.03, 0)).norm() <= 1e-12);  // 0.01 + 0.02 m along y
  // Arm body mass and com by hand: arm_link 0.6 kg at (0.1, 0, 0); finger_left 0.04 kg at
  // (0.23, 0.03, 0); finger_right 0.05 kg at (0.2, -0.01, 0) + Rz(0.4) (0.03, 0.005, 0).
  const Eigen::Vector3d cr = Eigen::Vector3d(0.2, -0.01, 0) + rotZ(0.4) * Eigen::Vector3d(0.03, 0.005, 0);
  const Eigen::Vector3d c_arm = (0.6 * Eigen::Vector3d(0.1, 0, 0) + 0.04 * Eigen::Vector3d(0.23, 0.03, 0) + 0.05 * cr) / 0.69;
  CHECK(std::abs(model.inertias[static_cast<std::size_t>(arm)].mass - 0.69) <= 1e-12);
  CHECK((model.inertias[static_cast<std::size_t>(arm)].com - c_arm).cwiseAbs().maxCoeff() <= 1e-12);

  // ... and the whole model equals the one where the fingers are fixed joints at those positions.
  std::string fixed_urdf = replaceOnce(kVendorUrdf,
                                       "<joint name=\"finger_right_joint\" type=\"revolute\">\n    <parent link=\"arm_link\"/>\n"
                                       "    <child link=\"finger_right\"/>\n    <origin xyz=\"0.2 -0.01 0\" rpy=\"0 0 0\"/>",
                                       "<joint name=\"finger_right_joint\" type=\"fixed\">\n    <parent link=\"arm_link\"/>\n"
                                       "    <child link=\"finger_right\"/>\n    <origin xyz=\"0.2 -0.01 0\" rpy=\"0 0 0.4\"/>");
  fixed_urdf = replaceOnce(fixed_urdf,
                           "<joint name=\"finger_left_joint\" type=\"prismatic\">\n    <parent link=\"arm_link\"/>\n"
                           "    <child link=\"finger_left\"/>\n    <origin xyz=\"0.2 0.01 0\" rpy=\"0 0 0\"/>",
                           "<joint name=\"finger_left_joint\" type=\"fixed\">\n    <parent link=\"arm_link\"/>\n"
                           "    <child link=\"finger_left\"/>\n    <origin xyz=\"0.2 0.03 0\" rpy=\"0 0 0\"/>");
  const std::string fixed_yaml = replaceOnce(kVendorYaml, "locked_joints: {finger_right_joint: 0.4, finger_left_joint: 0.02}", "");
  const auto fixed = buildModel(loadVariant(writeVariant("vendor_fixed_fingers", fixed_yaml, fixed_urdf, "vendor")));
  REQUIRE(fixed.nbodies == model.nbodies);
  CHECK(fixed.body_names == model.body_names);
  for (std::size_t b = 0; b < static_cast<std::size_t>(model.nbodies); ++b) {
    INFO("body " << model.body_names[b]);
    CHECK(std::abs(fixed.inertias[b].mass - model.inertias[b].mass) <= 1e-12);
    CHECK((fixed.inertias[b].com - model.inertias[b].com).cwiseAbs().maxCoeff() <= 1e-12);
    CHECK((fixed.inertias[b].inertia_com - model.inertias[b].inertia_com).cwiseAbs().maxCoeff() <= 1e-12);
  }
  // The locked fingers changed the arm body: without them it is arm_link alone.
  CHECK(std::abs(model.inertias[static_cast<std::size_t>(arm)].mass - 0.6) > 0.05);
}

TEST_CASE("continuous joints take velocity/effort from the YAML and optional position limits", "[robot_description]") {
  const std::string no_limit_urdf = replaceOnce(kVendorUrdf, "<limit effort=\"2\" velocity=\"30\"/>", "");
  const std::string e1 = variantError(writeVariant("continuous_no_limit", kVendorYaml, no_limit_urdf, "vendor"));
  CHECK_THAT(e1, Contains("vendor.urdf: joint 'lidar_spin': the continuous joint has no velocity limit") &&
                     Contains("limits.lidar_spin: {velocity: rad/s, effort: Nm} in vendor.yaml"));

  const auto d = loadVariant(writeVariant("continuous_yaml_limit",
                                          replaceOnce(kVendorYaml, "limits: {}", "limits: {lidar_spin: {velocity: 25, effort: 1.5}}"),
                                          no_limit_urdf, "vendor"));
  const auto& l = d.limits[static_cast<std::size_t>(d.jointIndex("lidar_spin"))];
  CHECK(l.velocity == 25.0);
  CHECK(l.effort == 1.5);
  CHECK_FALSE(l.positionLimited());

  const std::string e2 = vendorYamlError("continuous_one_bound", "limits: {}", "limits: {lidar_spin: {lower: -1}}");
  CHECK_THAT(e2, Contains("vendor.yaml: limits.lidar_spin") && Contains("gives only one of lower/upper"));

  // Both bounds given: the joint is limited, and the nominal 10 rad is outside.
  const std::string e3 = vendorYamlError("continuous_two_bounds", "limits: {}", "limits: {lidar_spin: {lower: -1, upper: 1}}");
  CHECK_THAT(e3, Contains("nominal.posture.lidar_spin") && Contains("outside the limits (expected within [-1, 1])"));
}

TEST_CASE("locked joint errors name the YAML entry, the joint and the expectation", "[robot_description]") {
  const std::string e1 = vendorYamlError("lock_missing", "finger_right_joint: 0.4, ", "");
  CHECK_THAT(e1, Contains("vendor.yaml: joints (line 6): the revolute joint 'finger_right_joint' of vendor.urdf is not "
                          "listed (expected every moving joint of the URDF in `joints`, or locked at a position in "
                          "`locked_joints: {finger_right_joint: rad}`)"));

  const std::string e2 = vendorYamlError("lock_missing_prismatic", ", finger_left_joint: 0.02", "");
  CHECK_THAT(e2, Contains("vendor.urdf: joint 'finger_left_joint': type 'prismatic' is not supported"));

  const std::string e3 = vendorYamlError("lock_range", "finger_right_joint: 0.4", "finger_right_joint: 0.9");
  CHECK_THAT(e3, Contains("vendor.yaml: locked_joints.finger_right_joint (line 7): value 0.9 rad is outside the "
                          "<limit> of joint 'finger_right_joint' in vendor.urdf (expected within [-0.1, 0.8])"));

  const std::string e4 = vendorYamlError("lock_listed", "arm_yaw, lidar_spin]", "arm_yaw, lidar_spin, finger_right_joint]");
  CHECK_THAT(e4, Contains("locked_joints.finger_right_joint") && Contains("is also in `joints`"));

  const std::string e5 = vendorYamlError("lock_fixed", "finger_left_joint: 0.02}", "finger_left_joint: 0.02, imu_joint: 0}");
  CHECK_THAT(e5, Contains("locked_joints.imu_joint") && Contains("'imu_joint' is a fixed joint in vendor.urdf") &&
                     Contains("expected a revolute, continuous or prismatic joint"));

  const std::string e6 = vendorYamlError("lock_unknown", "finger_left_joint: 0.02}", "finger_left_joint: 0.02, thumb: 0}");
  CHECK_THAT(e6, Contains("locked_joints.thumb") && Contains("'thumb' is not a joint of vendor.urdf"));

  const std::string e7 = vendorYamlError("lock_text", "finger_left_joint: 0.02", "finger_left_joint: open");
  CHECK_THAT(e7, Contains("locked_joints.finger_left_joint") && Contains("'open' is not a number (expected a number in m)"));
}

TEST_CASE("bodies without mass or positive definite inertia and kinematic loops are refused", "[robot_description]") {
  const std::string e1 = vendorUrdfError(
      "massless_moving",
      "<mass value=\"0.3\"/>\n      <inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.0001\"/>",
      "<mass value=\"0\"/>\n      <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/>");
  CHECK_THAT(e1, Contains("vendor.urdf: link 'LF_shank' (moved by revolute joint 'LF_knee'): body mass 0 kg (merged "
                          "from links LF_shank, LF_foot joined by fixed joints) (expected a moving body with a mass > 0 kg"));

  // A point mass alone on a moving body: mass but no rotational inertia.
  const std::string e2 = vendorUrdfError("point_mass_moving",
                                         "<inertia ixx=\"0.0003\" ixy=\"0\" ixz=\"0\" iyy=\"0.0003\" iyz=\"0\" izz=\"0.0004\"/>",
                                         "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/>");
  CHECK_THAT(e2, Contains("vendor.urdf: link 'lidar' (moved by continuous joint 'lidar_spin'): body inertia about its "
                          "centre of mass has principal moments 0, 0, 0 kg m^2 (expected a positive definite inertia)"));

  // ... whereas a point mass on a fixed joint is merged into a body that has inertia.
  const auto d = loadVariant(writeVariant(
      "point_mass_fixed",
      kVendorYaml,
      replaceOnce(kVendorUrdf, "<inertia ixx=\"0.0005\" ixy=\"0\" ixz=\"0\" iyy=\"0.0004\" iyz=\"0\" izz=\"0.0006\"/>",
                  "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/>"),
      "vendor"));
  CHECK(d.nj() == 10);

  // A link with two parent joints (a loop through the gripper).
  const std::string e3 = vendorUrdfError("two_parents", "<link name=\"arm_ee\"/>",
                                         "<link name=\"arm_ee\"/>\n  <joint name=\"finger_glue\" type=\"fixed\">\n"
                                         "    <parent link=\"arm_ee\"/>\n    <child link=\"finger_left\"/>\n  </joint>");
  CHECK_THAT(e3, Contains("vendor.urdf: link 'finger_left': is the child of joints 'finger_glue' and 'finger_left_joint'") &&
                     Contains("expected one parent joint per link"));

  // Massless trunk: the battery (1.2 kg, fixed to it) keeps the base massive; without it the
  // floating base is refused.
  const std::string trunk_inertial =
      "<mass value=\"5.0\"/>\n      <inertia ixx=\"0.05\" ixy=\"0.001\" ixz=\"-0.002\" iyy=\"0.08\" iyz=\"0.0005\" izz=\"0.1\"/>";
  const std::string massless = "<mass value=\"0\"/>\n      <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/>";
  const std::string massless_trunk = replaceOnce(kUrdf, trunk_inertial, massless);
  const auto toy = loadVariant(writeVariant("massless_trunk", kYaml, massless_trunk));
  CHECK(std::abs(splitmpc::model::buildModel(toy).inertias[0].mass - 1.2) <= 1e-12);
  const std::string e4 = variantError(writeVariant(
      "massless_base", kYaml,
      replaceOnce(massless_trunk, "<mass value=\"1.2\"/>\n      <inertia ixx=\"0.002\" ixy=\"0\" ixz=\"0\" iyy=\"0.003\" iyz=\"0\" izz=\"0.004\"/>",
                  massless)));
  CHECK_THAT(e4, Contains("toy.urdf: link 'trunk' (the floating base): body mass 0 kg (merged from links trunk, ") &&
                     Contains("on the base link or on a link fixed to it"));
}

TEST_CASE("package:// URDF paths name a file of an installed package", "[robot_description]") {
  const std::string e1 = yamlError("package_missing", "urdf: toy.urdf", "urdf: package://no-such-package/robots/x.urdf");
  CHECK_THAT(e1, Contains("toy.yaml: urdf (line 3): 'package://no-such-package/robots/x.urdf': the package "
                          "'no-such-package' is not installed (no folder " +
                          splitmpc::model::packageShareDir() + "/no-such-package; expected scripts/install-deps"));
  const std::string e2 = yamlError("package_no_file", "urdf: toy.urdf", "urdf: package://example-robot-data");
  CHECK_THAT(e2, Contains("urdf (line 3): 'package://example-robot-data' names no file in a package (expected "
                          "package://PACKAGE/PATH)"));
  // A folder of the package is not a URDF: the YAML is named, not the folder.
  const std::string e4 = yamlError("package_folder", "urdf: toy.urdf", "urdf: package://example-robot-data/robots/");
  CHECK_THAT(e4, Contains("toy.yaml: urdf (line 3): 'package://example-robot-data/robots/' cannot be read"));
  // A file the installed package does not have: the resolved path is named.
  const std::string e3 = yamlError("package_wrong_file", "urdf: toy.urdf", "urdf: package://example-robot-data/robots/x.urdf");
  CHECK_THAT(e3, Contains("'package://example-robot-data/robots/x.urdf' cannot be read (resolved to '" +
                          splitmpc::model::packageShareDir() + "/example-robot-data/robots/x.urdf'"));
}

TEST_CASE("resource URIs of a URDF resolve to files without opening them", "[robot_description]") {
  using splitmpc::model::resolveResourcePath;
  const std::string urdf = "/robots/r/urdf/r.urdf", share = splitmpc::model::packageShareDir();
  CHECK(resolveResourcePath(urdf, "package://pkg/meshes/a.dae") == share + "/pkg/meshes/a.dae");
  CHECK(resolveResourcePath(urdf, "package://pkg/meshes/../b.stl") == share + "/pkg/b.stl");
  CHECK(resolveResourcePath(urdf, "file:///abs/c.stl") == "/abs/c.stl");
  CHECK(resolveResourcePath(urdf, "/abs/d.stl") == "/abs/d.stl");
  CHECK(resolveResourcePath(urdf, "../meshes/e.stl") == "/robots/r/meshes/e.stl");
  CHECK(resolveResourcePath(urdf, "f.stl") == "/robots/r/urdf/f.stl");
  // Nothing to resolve: an empty URI, a package without a path, another scheme.
  for (const char* uri : {"", "package://pkg", "package://pkg/", "package:///x.stl", "http://host/x.stl", "file://"}) {
    INFO(uri);
    CHECK(resolveResourcePath(urdf, uri).empty());
  }
}
