#include "model/robot_description.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include "model/config_error.hpp"
#include "model/model.hpp"

namespace splitmpc::model {

int RobotDescription::jointIndex(const std::string& joint) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i] == joint) return static_cast<int>(i);
  return -1;
}

std::string robotYamlPath(const std::string& name) {
  return std::string(SPLITMPC_MODEL_CONFIG_DIR) + "/robots/" + name + ".yaml";
}

std::string packageShareDir() { return SPLITMPC_PACKAGE_SHARE_DIR; }

std::string resolveResourcePath(const std::string& urdf_path, const std::string& uri) {
  const std::string package = "package://", file = "file://";
  if (uri.compare(0, package.size(), package) == 0) {
    const std::string rest = uri.substr(package.size());
    const std::size_t slash = rest.find('/');
    if (slash == 0 || slash == std::string::npos || slash + 1 == rest.size()) return "";
    return (std::filesystem::path(packageShareDir()) / rest).lexically_normal().string();
  }
  std::string path = uri.compare(0, file.size(), file) == 0 ? uri.substr(file.size()) : uri;
  if (path.empty() || path.find("://") != std::string::npos) return "";
  const std::filesystem::path p(path);
  return (p.is_absolute() ? p : std::filesystem::path(urdf_path).parent_path() / p).lexically_normal().string();
}

Eigen::VectorXd RobotDescription::nominalConfiguration() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq());
  q[2] = nominal_base_height;
  q[3] = 1.0;  // quaternion w: identity orientation
  q.tail(nj()) = nominal_posture;
  return q;
}

namespace {

// ---------------------------------------------------------------------------------------------
// YAML access with messages that name the file, the key path and the line.
// ---------------------------------------------------------------------------------------------
class YamlFile {
 public:
  explicit YamlFile(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }

  /// "path (line N)" when the node carries a position.
  std::string where(const YAML::Node& node, const std::string& path) const {
    if (node.IsDefined() && node.Mark().line >= 0)
      return path + " (line " + std::to_string(node.Mark().line + 1) + ")";
    return path;
  }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path,
                         const std::string& problem) const {
    throw configError(file_, where(node, path), problem);
  }

  YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& parent,
                     const std::string& expected) const {
    const std::string path = parent.empty() ? key : parent + "." + key;
    if (!map.IsMap()) fail(map, parent.empty() ? "<document>" : parent, "is not a mapping (expected a mapping with key '" + key + "')");
    YAML::Node node = map[key];
    if (!node.IsDefined() || node.IsNull())
      fail(YAML::Node(), path, "missing key (expected " + expected + ")");
    return node;
  }

  std::string string(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "is not a scalar (expected a name)");
    const std::string s = node.Scalar();
    if (s.empty()) fail(node, path, "is empty (expected a name)");
    return s;
  }

  double number(const YAML::Node& node, const std::string& path, const std::string& unit) const {
    if (!node.IsScalar()) fail(node, path, "is not a scalar (expected a number in " + unit + ")");
    double value = 0.0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, path, "'" + node.Scalar() + "' is not a number (expected a number in " + unit + ")");
    }
    if (!std::isfinite(value))
      fail(node, path, "'" + node.Scalar() + "' is not finite (expected a finite number in " + unit + ")");
    return value;
  }

 private:
  std::string file_;
};

// ---------------------------------------------------------------------------------------------
// urdfdom reports parse errors through console_bridge; collect them for the exception message.
// ---------------------------------------------------------------------------------------------
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!text_.empty()) text_ += "; ";
      text_ += text;
    }
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

struct ScopedHandler {
  explicit ScopedHandler(console_bridge::OutputHandler* h) { console_bridge::useOutputHandler(h); }
  ~ScopedHandler() { console_bridge::restorePreviousOutputHandler(); }
  ScopedHandler(const ScopedHandler&) = delete;
  ScopedHandler& operator=(const ScopedHandler&) = delete;
};

const char* jointTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

bool finitePose(const urdf::Pose& p) {
  return std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.position.z) &&
         std::isfinite(p.rotation.x) && std::isfinite(p.rotation.y) && std::isfinite(p.rotation.z) &&
         std::isfinite(p.rotation.w);
}

// Bounds far beyond any robot that keep the model's arithmetic finite: with finite but huge values
// (an origin at 1e308 m, a mass of 1e308 kg) folding fixed links and the mass matrix overflow to
// inf. Within them the largest mass-matrix entry is below ~1e6 kg * (bodies * 1e3 m)^2.
constexpr double kMaxOffset = 1e3;   // m, |x|, |y|, |z| of an <origin>
constexpr double kMaxMass = 1e6;     // kg
constexpr double kMaxInertia = 1e6;  // kg m^2, |entry| of an <inertia>

/// "" if the origin's offsets are within kMaxOffset, else "xyz=(...) m (expected ...)".
std::string offsetProblem(const urdf::Pose& p) {
  const urdf::Vector3& x = p.position;
  if (std::abs(x.x) <= kMaxOffset && std::abs(x.y) <= kMaxOffset && std::abs(x.z) <= kMaxOffset) return "";
  return "xyz=(" + formatNumber(x.x) + ", " + formatNumber(x.y) + ", " + formatNumber(x.z) +
         ") m (expected |x|, |y|, |z| <= " + formatNumber(kMaxOffset) + " m)";
}

std::string fileName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

urdf::ModelInterfaceSharedPtr parseUrdf(const YamlFile& yaml, const YAML::Node& urdf_node,
                                        const std::string& urdf_path) {
  // A folder opens as a stream that reads nothing (found by fuzz.yaml_robots: a package:// path cut
  // after a '/'): only a regular file is a URDF.
  std::ifstream in(urdf_path);
  std::error_code ec;
  if (!in || !std::filesystem::is_regular_file(urdf_path, ec))
    yaml.fail(urdf_node, "urdf",
              "'" + urdf_node.Scalar() + "' cannot be read (resolved to '" + urdf_path +
                  "'; expected a URDF file relative to the YAML's folder, or package://PACKAGE/PATH)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  CollectingHandler handler;
  urdf::ModelInterfaceSharedPtr model;
  {
    ScopedHandler scoped(&handler);
    model = urdf::parseURDF(buffer.str());
  }
  if (!model)
    throw configError(urdf_path, "<robot>",
                      "urdfdom could not parse the file (" +
                          (handler.text().empty() ? std::string("no detail") : handler.text()) +
                          "; expected a valid URDF)");
  // Joints that form a loop (refused below) make urdfdom's links own each other through
  // child_links; the returned pointer's deleter breaks those cycles so the model is freed.
  urdf::ModelInterface* raw = model.get();
  return urdf::ModelInterfaceSharedPtr(raw, [model](urdf::ModelInterface* m) mutable {
    for (auto& kv : m->links_) {
      kv.second->child_links.clear();
      kv.second->child_joints.clear();
    }
    model.reset();
  });
}

/// Per-link rule (the bodies are checked after merging, in loadRobotDescription): a link without
/// <inertial> is a massless frame; with one, finite origin, 0 <= mass <= kMaxMass kg (mass 0 only
/// with all inertia entries 0), finite entries of magnitude <= kMaxInertia, inertia positive
/// semi-definite.
void checkInertial(const std::string& urdf_path, const urdf::Link& link) {
  if (!link.inertial) return;
  const std::string element = "link '" + link.name + "' <inertial>";
  const urdf::Inertial& in = *link.inertial;
  if (!finitePose(in.origin))
    throw configError(urdf_path, element + "<origin>", "is not finite (expected finite xyz/rpy)");
  if (const std::string problem = offsetProblem(in.origin); !problem.empty())
    throw configError(urdf_path, element + "<origin>", problem);
  if (!std::isfinite(in.mass) || in.mass < 0.0)
    throw configError(urdf_path, element + "<mass>",
                      "value " + formatNumber(in.mass) +
                          " (expected a finite mass > 0 kg, or 0 kg with a zero inertia for a massless frame)");
  if (in.mass > kMaxMass)
    throw configError(urdf_path, element + "<mass>",
                      "value " + formatNumber(in.mass) + " (expected a mass <= " + formatNumber(kMaxMass) + " kg)");
  const double c[6] = {in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz};
  std::ostringstream values;
  values.precision(10);
  values << "ixx=" << in.ixx << " ixy=" << in.ixy << " ixz=" << in.ixz << " iyy=" << in.iyy
         << " iyz=" << in.iyz << " izz=" << in.izz;
  for (double v : c)
    if (!std::isfinite(v))
      throw configError(urdf_path, element + "<inertia>",
                        values.str() + " (expected finite values in kg m^2)");
  for (double v : c)
    if (std::abs(v) > kMaxInertia)
      throw configError(urdf_path, element + "<inertia>",
                        values.str() + " (expected values of magnitude <= " + formatNumber(kMaxInertia) + " kg m^2)");
  if (in.mass == 0.0) {
    for (double v : c)
      if (v != 0.0)
        throw configError(urdf_path, element + "<mass>",
                          "value 0 with a non-zero inertia " + values.str() +
                              " (expected a mass > 0 kg, or all inertia entries 0 for a massless frame)");
    return;
  }
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
  std::ostringstream moments;
  moments.precision(6);
  moments << e[0] << ", " << e[1] << ", " << e[2];
  // 1e-9 relative slack (here and below) accepts exactly degenerate bodies (point masses, thin
  // rods, flat plates) written with rounded numbers.
  if (!(e[0] >= -1e-9 * e[2]))
    throw configError(urdf_path, element + "<inertia>",
                      values.str() + " has principal moments " + moments.str() +
                          " kg m^2 (expected a positive semi-definite inertia)");
  // The triangle inequality I1 + I2 >= I3 is checked on the bodies, after merging: vendors publish
  // sensor links on fixed joints whose own inertia violates it (ANYmal C's depth cameras).
}

/// Turns `j` (revolute, continuous or prismatic) into a fixed joint at `position` (rad or m): the
/// child frame at that position, origin * motion(position), becomes the joint's <origin>.
void lockJoint(urdf::Joint& j, double position) {
  const Eigen::Vector3d axis = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z).normalized();
  urdf::Pose& o = j.parent_to_joint_origin_transform;
  const Eigen::Quaterniond r =
      Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z).normalized();
  if (j.type == urdf::Joint::PRISMATIC) {
    const Eigen::Vector3d p = Eigen::Vector3d(o.position.x, o.position.y, o.position.z) + r * (position * axis);
    o.position = urdf::Vector3(p.x(), p.y(), p.z());
  } else {
    const Eigen::Quaterniond q = (r * Eigen::Quaterniond(Eigen::AngleAxisd(position, axis))).normalized();
    o.rotation = urdf::Rotation(q.x(), q.y(), q.z(), q.w());
  }
  j.type = urdf::Joint::FIXED;
}

}  // namespace

RobotDescription loadRobotDescription(const std::string& yaml_path) {
  RobotDescription d;
  d.yaml_path = yaml_path;
  const YamlFile yaml(yaml_path);

  YAML::Node root;
  {
    std::ifstream probe(yaml_path);
    if (!probe) throw configError(yaml_path, "<file>", "cannot be opened (expected a robot YAML file)");
  }
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::ParserException& e) {
    throw configError(yaml_path, "line " + std::to_string(e.mark.line + 1),
                      "YAML parse error: " + e.msg + " (expected valid YAML)");
  } catch (const YAML::Exception& e) {
    throw configError(yaml_path, "<file>", std::string("cannot be read: ") + e.what());
  }
  if (!root.IsMap()) throw configError(yaml_path, "<document>", "is not a mapping (expected keys name, urdf, base_link, joints, contacts, nominal)");
  // A misspelt key would otherwise be a setting silently not taken.
  const std::vector<std::string> keys = {"name",     "urdf",          "base_link", "joints",  "locked_joints",
                                         "contacts", "end_effectors", "limits",    "nominal", "tuning"};
  for (const auto& kv : root) {
    const std::string key = yaml.string(kv.first, "<document>");
    if (std::find(keys.begin(), keys.end(), key) == keys.end())
      yaml.fail(kv.first, key, "unknown key '" + key + "' (expected one of: " + joinNames(keys) + ")");
  }

  d.name = yaml.string(yaml.require(root, "name", "", "the robot name"), "name");

  // ---- URDF ----------------------------------------------------------------------------------
  const YAML::Node urdf_node = yaml.require(root, "urdf", "", "a URDF path relative to this file");
  const std::string urdf_rel = yaml.string(urdf_node, "urdf");
  // Resolved as a URDF resolves its meshes, relative to this YAML's folder.
  d.urdf_path = resolveResourcePath(yaml_path, urdf_rel);
  if (const std::string scheme = "package://"; urdf_rel.compare(0, scheme.size(), scheme) == 0) {
    const std::string rest = urdf_rel.substr(scheme.size());
    const std::string package = rest.substr(0, rest.find('/'));
    const std::filesystem::path dir = std::filesystem::path(packageShareDir()) / package;
    if (d.urdf_path.empty())
      yaml.fail(urdf_node, "urdf", "'" + urdf_rel + "' names no file in a package (expected package://PACKAGE/PATH)");
    if (!std::filesystem::is_directory(dir))
      yaml.fail(urdf_node, "urdf",
                "'" + urdf_rel + "': the package '" + package + "' is not installed (no folder " + dir.string() +
                    "; expected scripts/install-deps to have installed it, or a URDF path relative to this file)");
  } else if (d.urdf_path.empty()) {
    yaml.fail(urdf_node, "urdf", "'" + urdf_rel + "' names no file (expected a URDF path relative to this file, an "
                                 "absolute path, or package://PACKAGE/PATH)");
  }
  d.urdf = parseUrdf(yaml, urdf_node, d.urdf_path);
  const urdf::ModelInterface& urdf = *d.urdf;
  const std::string urdf_name = fileName(d.urdf_path);

  std::vector<std::string> link_names, moving_joint_names;
  for (const auto& kv : urdf.links_) link_names.push_back(kv.first);
  for (const auto& kv : urdf.joints_)
    if (kv.second->type != urdf::Joint::FIXED) moving_joint_names.push_back(kv.first);

  // ---- base link -----------------------------------------------------------------------------
  const YAML::Node base_node = yaml.require(root, "base_link", "", "the floating base link of the URDF");
  d.base_link = yaml.string(base_node, "base_link");
  if (!urdf.links_.count(d.base_link))
    yaml.fail(base_node, "base_link",
              "'" + d.base_link + "' is not a link of " + urdf_name + " (expected one of: " + joinNames(link_names) + ")");
  const std::string root_name = urdf.getRoot() ? urdf.getRoot()->name : std::string();
  if (d.base_link != root_name)
    yaml.fail(base_node, "base_link",
              "'" + d.base_link + "' is not the root link of " + urdf_name + " (expected the root link '" +
                  root_name + "', which becomes the floating base)");
  // urdfdom keeps only the last of several joints naming the same <child> as its parent joint, but
  // lists the link under every parent: the link would be visited once per parent.
  {
    std::map<std::string, std::string> parent_joint;  // child link -> first joint naming it
    for (const auto& kv : urdf.joints_) {
      const auto [it, inserted] = parent_joint.emplace(kv.second->child_link_name, kv.first);
      if (!inserted)
        throw configError(d.urdf_path, "link '" + it->first + "'",
                          "is the child of joints '" + it->second + "' and '" + kv.first +
                              "' (expected one parent joint per link: kinematic loops are not supported)");
    }
  }
  // urdfdom takes the link without a parent joint as the root but does not check that every other
  // link hangs below it: joints that form a loop (e.g. a joint whose <parent> is its own child's
  // descendant) leave links that no walk from the root reaches, and the model would lack them.
  {
    std::set<std::string> reached;
    std::vector<const urdf::Link*> stack = {urdf.getRoot().get()};
    while (!stack.empty()) {
      const urdf::Link* link = stack.back();
      stack.pop_back();
      if (!reached.insert(link->name).second) continue;
      for (const auto& child : link->child_links) stack.push_back(child.get());
    }
    for (const auto& kv : urdf.links_)
      if (!reached.count(kv.first))
        throw configError(d.urdf_path, "link '" + kv.first + "'",
                          "is not below the root link '" + root_name +
                              "' (its joints form a loop; expected a tree of joints from the root)");
  }

  // ---- URDF joints and links -----------------------------------------------------------------
  // Joints named in `locked_joints` (validated below) may be prismatic.
  std::set<std::string> locked_names;
  const YAML::Node locked_node = root["locked_joints"];
  const bool has_locked = locked_node.IsDefined() && !locked_node.IsNull();
  if (has_locked && locked_node.IsMap())
    for (const auto& kv : locked_node)
      if (kv.first.IsScalar()) locked_names.insert(kv.first.Scalar());
  for (const auto& kv : urdf.joints_) {
    const urdf::Joint& j = *kv.second;
    if (!finitePose(j.parent_to_joint_origin_transform))
      throw configError(d.urdf_path, "joint '" + j.name + "' <origin>", "is not finite (expected finite xyz/rpy)");
    if (const std::string problem = offsetProblem(j.parent_to_joint_origin_transform); !problem.empty())
      throw configError(d.urdf_path, "joint '" + j.name + "' <origin>", problem);
    if (j.type == urdf::Joint::FIXED) continue;
    const bool supported = j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS ||
                           (j.type == urdf::Joint::PRISMATIC && locked_names.count(j.name));
    if (!supported)
      throw configError(d.urdf_path, "joint '" + j.name + "'",
                        "type '" + std::string(jointTypeName(j.type)) +
                            "' is not supported (expected revolute, continuous or fixed; a prismatic "
                            "joint only if locked with locked_joints in the robot YAML)");
    const double n = std::sqrt(j.axis.x * j.axis.x + j.axis.y * j.axis.y + j.axis.z * j.axis.z);
    if (!std::isfinite(n) || n < 1e-9)
      throw configError(d.urdf_path, "joint '" + j.name + "' <axis>",
                        "xyz=(" + formatNumber(j.axis.x) + ", " + formatNumber(j.axis.y) + ", " +
                            formatNumber(j.axis.z) + ") (expected a finite non-zero axis)");
    if (j.type != urdf::Joint::CONTINUOUS && !j.limits)
      throw configError(d.urdf_path, "joint '" + j.name + "'", "has no <limit> (expected lower, upper, effort, velocity)");
  }
  for (const auto& kv : urdf.links_) checkInertial(d.urdf_path, *kv.second);

  // ---- joints (YAML order) -------------------------------------------------------------------
  const YAML::Node joints_node = yaml.require(root, "joints", "", "the list of actuated joints");
  if (!joints_node.IsSequence()) yaml.fail(joints_node, "joints", "is not a list (expected a list of joint names)");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < joints_node.size(); ++i) {
    const std::string path = "joints[" + std::to_string(i) + "]";
    const std::string j = yaml.string(joints_node[i], path);
    if (!seen.insert(j).second)
      yaml.fail(joints_node[i], path, "'" + j + "' is listed twice (expected each joint once)");
    const auto it = urdf.joints_.find(j);
    if (it == urdf.joints_.end())
      yaml.fail(joints_node[i], path,
                "'" + j + "' is not a joint of " + urdf_name + " (expected one of: " + joinNames(moving_joint_names) + ")");
    if (it->second->type != urdf::Joint::REVOLUTE && it->second->type != urdf::Joint::CONTINUOUS)
      yaml.fail(joints_node[i], path,
                "'" + j + "' is a " + jointTypeName(it->second->type) + " joint in " + urdf_name +
                    " (expected a revolute or continuous joint)");
    d.joints.push_back(j);
  }

  // ---- locked joints: held at a position, then fixed -----------------------------------------
  std::vector<std::pair<urdf::Joint*, double>> locks;
  if (has_locked) {
    if (!locked_node.IsMap())
      yaml.fail(locked_node, "locked_joints", "is not a mapping (expected {JOINT: position in rad or m})");
    for (const auto& kv : locked_node) {
      const std::string j = yaml.string(kv.first, "locked_joints");
      const std::string path = "locked_joints." + j;
      const auto it = urdf.joints_.find(j);
      if (it == urdf.joints_.end())
        yaml.fail(kv.first, path,
                  "'" + j + "' is not a joint of " + urdf_name + " (expected one of: " + joinNames(moving_joint_names) + ")");
      urdf::Joint& joint = *it->second;
      if (joint.type == urdf::Joint::FIXED)
        yaml.fail(kv.first, path,
                  "'" + j + "' is a fixed joint in " + urdf_name + " (expected a revolute, continuous or prismatic joint)");
      if (seen.count(j))
        yaml.fail(kv.first, path,
                  "'" + j + "' is also in `joints` (expected each moving joint either in `joints` or in `locked_joints`)");
      const bool prismatic = joint.type == urdf::Joint::PRISMATIC;
      const std::string unit = prismatic ? "m" : "rad";
      const double position = yaml.number(kv.second, path, unit);
      if (joint.type != urdf::Joint::CONTINUOUS && (position < joint.limits->lower || position > joint.limits->upper))
        yaml.fail(kv.second, path,
                  "value " + formatNumber(position) + " " + unit + " is outside the <limit> of joint '" + j + "' in " +
                      urdf_name + " (expected within [" + formatNumber(joint.limits->lower) + ", " +
                      formatNumber(joint.limits->upper) + "])");
      d.locked_joints.push_back({j, jointTypeName(joint.type), position});
      locks.emplace_back(&joint, position);
    }
  }
  for (const std::string& mj : moving_joint_names)
    if (!seen.count(mj) && !locked_names.count(mj)) {
      const bool prismatic = urdf.joints_.at(mj)->type == urdf::Joint::PRISMATIC;
      yaml.fail(joints_node, "joints",
                "the " + std::string(jointTypeName(urdf.joints_.at(mj)->type)) + " joint '" + mj + "' of " +
                    urdf_name + " is not listed (expected every moving joint of the URDF in `joints`, or locked "
                    "at a position in `locked_joints: {" + mj + ": " + (prismatic ? "m" : "rad") + "}`)");
    }
  for (const auto& [joint, position] : locks) {
    lockJoint(*joint, position);
    if (const std::string problem = offsetProblem(joint->parent_to_joint_origin_transform); !problem.empty())
      throw configError(yaml_path, "locked_joints." + joint->name, "the locked joint's origin is at " + problem);
  }

  // ---- bodies: each link reached through a joint of `joints` (and the base), with the links
  // fixed to it merged in, must have a mass and a positive definite inertia -----------------------
  {
    const Model model = buildModel(d);  // contacts and end-effectors are not needed here
    for (int b = 0; b < model.nbodies; ++b) {
      const auto bu = static_cast<std::size_t>(b);
      const BodyInertia& in = model.inertias[bu];
      std::vector<std::string> links;
      for (const Frame& f : model.frames)
        if (f.body == b) links.push_back(f.name);
      const std::string& link = model.body_names[bu];
      std::string element = "link '" + link + "'", remedy;
      if (b == 0) {
        element += " (the floating base)";
        remedy = "an <inertial> with mass > 0 on the base link or on a link fixed to it";
      } else {
        const urdf::Joint& pj = *urdf.getLink(link)->parent_joint;
        element += " (moved by " + std::string(jointTypeName(pj.type)) + " joint '" + pj.name + "')";
        remedy = "an <inertial> with mass > 0 on the link or on a link fixed to it, or the joint locked "
                 "with `locked_joints: {" + pj.name + ": rad}` in " + fileName(yaml_path);
      }
      const std::string merged =
          links.size() > 1 ? " (merged from links " + joinNames(links) + " joined by fixed joints)" : "";
      if (!(in.mass > 0.0))
        throw configError(d.urdf_path, element,
                          "body mass " + formatNumber(in.mass) + " kg" + merged +
                              " (expected a moving body with a mass > 0 kg: " + remedy + ")");
      const Eigen::Vector3d e =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(in.inertia_com, Eigen::EigenvaluesOnly).eigenvalues();
      std::ostringstream moments;
      moments.precision(6);
      moments << e[0] << ", " << e[1] << ", " << e[2];
      if (!(e[0] > 0.0))
        throw configError(d.urdf_path, element,
                          "body inertia about its centre of mass has principal moments " + moments.str() +
                              " kg m^2" + merged + " (expected a positive definite inertia)");
      // A physical rigid body has I1 + I2 >= I3 for its principal moments (sorted ascending); 1e-9
      // relative slack as for the links.
      if (e[0] + e[1] < e[2] * (1.0 - 1e-9))
        throw configError(d.urdf_path, element,
                          "body inertia about its centre of mass has principal moments " + moments.str() +
                              " kg m^2" + merged + " that violate the triangle inequality (expected I1 + I2 >= I3)");
    }
  }

  // ---- limits: URDF <limit>, optionally overridden ------------------------------------------
  // Continuous joints: no position limits (-inf, +inf), velocity/effort from a <limit> if any
  // (NaN until the YAML gives them).
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<bool> overridden(d.joints.size(), false), continuous(d.joints.size(), false);
  std::vector<int> position_keys(d.joints.size(), 0);  // lower/upper given in the YAML
  for (std::size_t i = 0; i < d.joints.size(); ++i) {
    const urdf::Joint& j = *urdf.joints_.at(d.joints[i]);
    continuous[i] = j.type == urdf::Joint::CONTINUOUS;
    if (continuous[i])
      d.limits.push_back({-kInf, kInf, j.limits ? j.limits->velocity : kNaN, j.limits ? j.limits->effort : kNaN});
    else
      d.limits.push_back({j.limits->lower, j.limits->upper, j.limits->velocity, j.limits->effort});
  }
  const YAML::Node limits_node = root["limits"];
  if (limits_node.IsDefined() && !limits_node.IsNull()) {
    if (!limits_node.IsMap()) yaml.fail(limits_node, "limits", "is not a mapping (expected {JOINT: {lower, upper, velocity, effort}})");
    for (const auto& kv : limits_node) {
      const std::string j = yaml.string(kv.first, "limits");
      const std::string path = "limits." + j;
      const int idx = d.jointIndex(j);
      if (idx < 0) yaml.fail(kv.first, path, "'" + j + "' is not in `joints` (expected one of: " + joinNames(d.joints) + ")");
      if (!kv.second.IsMap()) yaml.fail(kv.second, path, "is not a mapping (expected keys lower, upper, velocity, effort)");
      const auto iu = static_cast<std::size_t>(idx);
      JointLimits& lim = d.limits[iu];
      for (const auto& f : kv.second) {
        const std::string key = yaml.string(f.first, path);
        const std::string fpath = path + "." + key;
        if (key == "lower") {
          lim.lower = yaml.number(f.second, fpath, "rad");
          ++position_keys[iu];
        } else if (key == "upper") {
          lim.upper = yaml.number(f.second, fpath, "rad");
          ++position_keys[iu];
        } else if (key == "velocity") lim.velocity = yaml.number(f.second, fpath, "rad/s");
        else if (key == "effort") lim.effort = yaml.number(f.second, fpath, "Nm");
        else yaml.fail(f.first, fpath, "unknown key '" + key + "' (expected one of: lower, upper, velocity, effort)");
      }
      if (continuous[iu] && position_keys[iu] == 1)
        yaml.fail(kv.second, path,
                  "gives only one of lower/upper for the continuous joint '" + j +
                      "' (expected both, to limit its position, or neither, for no position limits)");
      overridden[iu] = true;
    }
  }
  for (std::size_t i = 0; i < d.joints.size(); ++i) {
    const JointLimits& l = d.limits[i];
    const std::string file = overridden[i] ? yaml_path : d.urdf_path;
    const std::string element = overridden[i] ? "limits." + d.joints[i] + " (merged with the URDF <limit>)"
                                              : "joint '" + d.joints[i] + "' <limit>";
    if (continuous[i] && (std::isnan(l.velocity) || std::isnan(l.effort)))
      throw configError(file, overridden[i] ? "limits." + d.joints[i] : "joint '" + d.joints[i] + "'",
                        "the continuous joint has no " +
                            std::string(std::isnan(l.velocity) ? "velocity" : "effort") + " limit (expected a <limit "
                            "effort=\"Nm\" velocity=\"rad/s\"/> in " + urdf_name + " or limits." + d.joints[i] +
                            ": {velocity: rad/s, effort: Nm} in " + fileName(yaml_path) + ")");
    const bool unlimited = continuous[i] && position_keys[i] == 0;
    if (!unlimited && (!std::isfinite(l.lower) || !std::isfinite(l.upper) || !(l.lower < l.upper)))
      throw configError(file, element,
                        "lower=" + formatNumber(l.lower) + " upper=" + formatNumber(l.upper) +
                            " rad (expected finite lower < upper)");
    if (!std::isfinite(l.velocity) || !(l.velocity > 0.0))
      throw configError(file, element, "velocity=" + formatNumber(l.velocity) + " (expected a finite velocity > 0 rad/s)");
    if (!std::isfinite(l.effort) || !(l.effort > 0.0))
      throw configError(file, element, "effort=" + formatNumber(l.effort) + " (expected a finite effort > 0 Nm)");
  }

  // ---- contacts and end-effectors ------------------------------------------------------------
  std::set<std::string> frame_names_used;  // contact and end-effector names share one namespace
  const YAML::Node contacts_node = yaml.require(root, "contacts", "", "a list of {name, frame, radius} (may be [])");
  if (!contacts_node.IsSequence()) yaml.fail(contacts_node, "contacts", "is not a list (expected a list of {name, frame, radius})");
  for (std::size_t i = 0; i < contacts_node.size(); ++i) {
    const std::string path = "contacts[" + std::to_string(i) + "]";
    const YAML::Node c = contacts_node[i];
    ContactSpec spec;
    spec.name = yaml.string(yaml.require(c, "name", path, "the contact name"), path + ".name");
    const YAML::Node frame = yaml.require(c, "frame", path, "a URDF link at the centre of the foot sphere");
    spec.frame = yaml.string(frame, path + ".frame");
    const YAML::Node radius = yaml.require(c, "radius", path, "the foot radius in m");
    spec.radius = yaml.number(radius, path + ".radius", "m");
    if (!frame_names_used.insert(spec.name).second)
      yaml.fail(c["name"], path + ".name", "'" + spec.name + "' is used twice (expected unique contact/end-effector names)");
    if (!urdf.links_.count(spec.frame))
      yaml.fail(frame, path + ".frame",
                "'" + spec.frame + "' is not a link of " + urdf_name + " (expected one of: " + joinNames(link_names) + ")");
    if (!(spec.radius > 0.0))
      yaml.fail(radius, path + ".radius", "value " + formatNumber(spec.radius) + " (expected a radius > 0 m)");
    d.contacts.push_back(spec);
  }
  const YAML::Node ee_node = root["end_effectors"];
  if (ee_node.IsDefined() && !ee_node.IsNull()) {
    if (!ee_node.IsSequence()) yaml.fail(ee_node, "end_effectors", "is not a list (expected a list of {name, frame})");
    for (std::size_t i = 0; i < ee_node.size(); ++i) {
      const std::string path = "end_effectors[" + std::to_string(i) + "]";
      const YAML::Node e = ee_node[i];
      EndEffectorSpec spec;
      spec.name = yaml.string(yaml.require(e, "name", path, "the end-effector name"), path + ".name");
      const YAML::Node frame = yaml.require(e, "frame", path, "a URDF link");
      spec.frame = yaml.string(frame, path + ".frame");
      if (!frame_names_used.insert(spec.name).second)
        yaml.fail(e["name"], path + ".name", "'" + spec.name + "' is used twice (expected unique contact/end-effector names)");
      if (!urdf.links_.count(spec.frame))
        yaml.fail(frame, path + ".frame",
                  "'" + spec.frame + "' is not a link of " + urdf_name + " (expected one of: " + joinNames(link_names) + ")");
      d.end_effectors.push_back(spec);
    }
  }

  // ---- nominal -------------------------------------------------------------------------------
  const YAML::Node nominal = yaml.require(root, "nominal", "", "{base_height, posture}");
  const YAML::Node height = yaml.require(nominal, "base_height", "nominal", "the standing base height in m");
  d.nominal_base_height = yaml.number(height, "nominal.base_height", "m");
  if (!(d.nominal_base_height > 0.0))
    yaml.fail(height, "nominal.base_height", "value " + formatNumber(d.nominal_base_height) + " (expected a height > 0 m)");
  const YAML::Node posture = yaml.require(nominal, "posture", "nominal", "{JOINT: rad} for every joint");
  if (!posture.IsMap()) yaml.fail(posture, "nominal.posture", "is not a mapping (expected {JOINT: rad} for every joint)");
  d.nominal_posture = Eigen::VectorXd::Constant(d.nj(), std::numeric_limits<double>::quiet_NaN());
  for (const auto& kv : posture) {
    const std::string j = yaml.string(kv.first, "nominal.posture");
    const std::string path = "nominal.posture." + j;
    const int idx = d.jointIndex(j);
    if (idx < 0) yaml.fail(kv.first, path, "'" + j + "' is not in `joints` (expected one of: " + joinNames(d.joints) + ")");
    const double value = yaml.number(kv.second, path, "rad");
    const JointLimits& l = d.limits[static_cast<std::size_t>(idx)];
    if (value < l.lower || value > l.upper)
      yaml.fail(kv.second, path,
                "value " + formatNumber(value) + " rad is outside the limits (expected within [" +
                    formatNumber(l.lower) + ", " + formatNumber(l.upper) + "])");
    d.nominal_posture[idx] = value;
  }
  for (int i = 0; i < d.nj(); ++i)
    if (std::isnan(d.nominal_posture[i]))
      yaml.fail(posture, "nominal.posture", "joint '" + d.joints[static_cast<std::size_t>(i)] +
                                                "' is missing (expected an angle in rad for every joint of `joints`)");

  // ---- tuning (optional) ---------------------------------------------------------------------
  constexpr const char* kTuningKeys =
      "step_frequency, step_height, push_max_force, ipopt_iterations, share_weight, joint_velocity_weight";
  const YAML::Node tuning = root["tuning"];
  if (tuning.IsDefined() && !tuning.IsNull()) {
    if (!tuning.IsMap())
      yaml.fail(tuning, "tuning", std::string("is not a mapping (expected keys ") + kTuningKeys + ")");
    for (const auto& kv : tuning) {
      const std::string key = yaml.string(kv.first, "tuning");
      const std::string path = "tuning." + key;
      auto value = [&](const char* unit, bool zero_allowed, const char* expected) {
        const double v = yaml.number(kv.second, path, unit);
        if (!(zero_allowed ? v >= 0.0 : v > 0.0) || !std::isfinite(v))
          yaml.fail(kv.second, path, "value " + formatNumber(v) + " (expected " + expected + ")");
        return v;
      };
      if (key == "step_frequency") d.step_frequency = value("Hz", false, "a frequency > 0 Hz");
      else if (key == "step_height") d.step_height = value("m", true, "a height >= 0 m");
      else if (key == "push_max_force") d.push_max_force = value("N", true, "a force >= 0 N");
      else if (key == "share_weight") d.share_weight = value("1/(dt N)^2", false, "a weight > 0");
      else if (key == "joint_velocity_weight") d.joint_velocity_weight = value("s^2/rad^2", true, "a weight >= 0 s^2/rad^2");
      else if (key == "ipopt_iterations") {
        const double v = yaml.number(kv.second, path, "iterations");
        if (!(v >= 1.0 && v <= 100.0) || v != std::floor(v))
          yaml.fail(kv.second, path, "value " + formatNumber(v) + " (expected an integer in 1..100)");
        d.ipopt_iterations = static_cast<int>(v);
      } else
        yaml.fail(kv.first, path, "unknown key '" + key + "' (expected one of: " + kTuningKeys + ")");
    }
  }
  return d;
}

}  // namespace splitmpc::model
