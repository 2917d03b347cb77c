#include "simulator/mjcf.hpp"

#include <algorithm>
#include <climits>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "model/config_error.hpp"

namespace splitmpc::simulator {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

// Full double precision: the model tests compare MuJoCo with the URDF model to 1e-8 relative.
std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string vec(const Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

std::string quat(const Matrix3d& R) {
  Quaterniond q(R);
  q.normalize();
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}

std::string posQuat(const Isometry3d& T) {
  return "pos=\"" + vec(T.translation()) + "\" quat=\"" + quat(T.linear()) + "\"";
}

Isometry3d toIsometry(const urdf::Pose& p) {
  Isometry3d T = Isometry3d::Identity();
  T.linear() = Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  T.translation() = Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

// One MuJoCo body: a link reached through a revolute or continuous joint (or the base), with the links hanging
// from it through fixed joints folded in.
struct Body {
  urdf::LinkConstSharedPtr link;
  const urdf::Joint* joint = nullptr;        // moving joint to the parent body (null for the base)
  Isometry3d pose_in_parent = Isometry3d::Identity();
  std::vector<std::pair<urdf::LinkConstSharedPtr, Isometry3d>> links;  // folded links, pose in body
  std::vector<int> children;
};

class TreeBuilder {
 public:
  explicit TreeBuilder(const model::RobotDescription& robot) : robot_(robot) {}

  std::vector<Body> build() {
    auto root = robot_.urdf->getLink(robot_.base_link);
    if (!root)
      throw configError(robot_.urdf_path, "base_link", "'" + robot_.base_link + "' is not a link of the URDF");
    bodies_.push_back(Body{});
    bodies_[0].link = root;
    visit(root, 0, Isometry3d::Identity());
    return std::move(bodies_);
  }

 private:
  // Smallest YAML index of a moving joint below `link`: children are emitted in this order so that
  // MuJoCo's tree order follows the YAML order wherever the tree allows it.
  int firstYamlIndex(const urdf::Link& link) const {
    int best = INT_MAX;
    for (const auto& j : link.child_joints) {
      int idx = robot_.jointIndex(j->name);
      if (j->type != urdf::Joint::FIXED && idx >= 0) best = std::min(best, idx);
      auto child = robot_.urdf->getLink(j->child_link_name);
      if (child) best = std::min(best, firstYamlIndex(*child));
    }
    return best;
  }

  void visit(const urdf::LinkConstSharedPtr& link, int body, const Isometry3d& T_body_link) {
    bodies_[body].links.emplace_back(link, T_body_link);
    std::vector<urdf::JointSharedPtr> joints = link->child_joints;
    std::vector<std::pair<int, std::string>> keys;
    for (const auto& j : joints) {
      auto child = robot_.urdf->getLink(j->child_link_name);
      int k = firstYamlIndex(*child);
      if (j->type != urdf::Joint::FIXED) k = std::min(k, robot_.jointIndex(j->name));
      keys.emplace_back(k < 0 ? INT_MAX : k, j->name);
    }
    std::vector<std::size_t> order(joints.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });

    for (std::size_t i : order) {
      const auto& j = joints[i];
      auto child = robot_.urdf->getLink(j->child_link_name);
      const Isometry3d T = T_body_link * toIsometry(j->parent_to_joint_origin_transform);
      if (j->type == urdf::Joint::FIXED) {
        visit(child, body, T);
      } else if ((j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS) &&
                 robot_.jointIndex(j->name) >= 0) {
        Body b;
        b.link = child;
        b.joint = j.get();
        b.pose_in_parent = T;
        bodies_.push_back(b);
        const int id = static_cast<int>(bodies_.size()) - 1;
        bodies_[body].children.push_back(id);
        visit(child, id, Isometry3d::Identity());
      } else {
        throw configError(robot_.urdf_path, "joint '" + j->name + "'",
                          "moving joint not supported by the MJCF generator (expected a revolute or "
                          "continuous joint listed in `joints`, or a fixed joint)");
      }
    }
  }

  const model::RobotDescription& robot_;
  std::vector<Body> bodies_;
};

struct Inertia {
  double mass = 0.0;
  Vector3d com = Vector3d::Zero();   // m, body frame
  Matrix3d I = Matrix3d::Zero();     // kg m^2, about com, body axes
};

Inertia bodyInertia(const Body& body) {
  Inertia out;
  std::vector<std::pair<double, std::pair<Vector3d, Matrix3d>>> parts;
  for (const auto& [link, T] : body.links) {
    if (!link->inertial) continue;
    const auto& in = *link->inertial;
    const Isometry3d Ti = T * toIsometry(in.origin);
    Matrix3d Il;
    Il << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Matrix3d R = Ti.linear();
    parts.push_back({in.mass, {Ti.translation(), R * Il * R.transpose()}});
    out.mass += in.mass;
    out.com += in.mass * Ti.translation();
  }
  if (out.mass <= 0.0) return out;
  out.com /= out.mass;
  for (const auto& [m, cI] : parts) {
    const Vector3d d = cI.first - out.com;
    out.I += cI.second + m * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
  }
  return out;
}

std::string primitive(const urdf::Geometry& g) {
  switch (g.type) {
    case urdf::Geometry::SPHERE:
      return "type=\"sphere\" size=\"" + num(static_cast<const urdf::Sphere&>(g).radius) + "\"";
    case urdf::Geometry::BOX: {
      const auto& d = static_cast<const urdf::Box&>(g).dim;
      return "type=\"box\" size=\"" + num(d.x / 2) + " " + num(d.y / 2) + " " + num(d.z / 2) + "\"";
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      return "type=\"cylinder\" size=\"" + num(c.radius) + " " + num(c.length / 2) + "\"";
    }
    default:
      return "";
  }
}

/// The STL file that draws the mesh at `path`: the file itself if it is an STL, else the copy
/// FILE.stl beside it (scripts/lib/collada_to_stl.py), else "" (not drawn).
std::string drawableMesh(const std::string& path) {
  if (path.empty()) return "";
  std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::error_code ec;
  if (ext == ".stl") return std::filesystem::is_regular_file(path, ec) ? path : "";
  return std::filesystem::is_regular_file(path + ".stl", ec) ? path + ".stl" : "";
}

void requirePositive(const model::RobotDescription& robot, const char* field, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw configError(robot.yaml_path, std::string("MjcfOptions.") + field,
                      formatNumber(value) + " is not a positive finite number");
}

void requireNonNegative(const model::RobotDescription& robot, const char* field, double value) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw configError(robot.yaml_path, std::string("MjcfOptions.") + field,
                      formatNumber(value) + " is not a finite number >= 0");
}

class Writer {
 public:
  /// `skipped`: mesh files not to draw (MuJoCo refused them).
  Writer(const model::RobotDescription& robot, const MjcfOptions& opt, const std::vector<std::string>& skipped)
      : robot_(robot), opt_(opt), skipped_(skipped) {}

  std::string write() {
    bodies_ = TreeBuilder(robot_).build();
    std::ostringstream& o = out_;
    o << "<mujoco model=\"" << robot_.name << "\">\n";
    o << "  <!-- Generated by splitmpc from " << robot_.yaml_path << "; do not edit. -->\n";
    o << "  <compiler angle=\"radian\" inertiafromgeom=\"false\" fusestatic=\"false\" "
         "boundmass=\"0\" boundinertia=\"0\" balanceinertia=\"false\"/>\n";
    o << "  <option timestep=\"" << num(opt_.timestep) << "\" gravity=\"0 0 " << num(opt_.gravity_z)
      << "\" integrator=\"" << opt_.integrator << "\" cone=\"" << (opt_.elliptic_cone ? "elliptic" : "pyramidal")
      << "\"/>\n";
    o << "  <size njmax=\"600\" nconmax=\"150\"/>\n";
    o << "  <visual>\n"
         "    <global offwidth=\"" << opt_.offscreen_width << "\" offheight=\"" << opt_.offscreen_height << "\"/>\n"
         "    <quality shadowsize=\"4096\"/>\n"
         "    <map znear=\"0.01\"/>\n"
         "  </visual>\n";
    writeBody(0, 2);  // into body_, collecting the mesh assets
    o << "  <asset>\n"
         "    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.4 0.6 0.8\" rgb2=\"0 0 0\" "
         "width=\"256\" height=\"256\"/>\n"
         "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.25 0.3 0.35\" rgb2=\"0.15 0.2 0.25\" "
         "width=\"512\" height=\"512\"/>\n"
         "    <material name=\"grid\" texture=\"grid\" texrepeat=\"20 20\" reflectance=\"0.1\"/>\n";
    for (std::size_t i = 0; i < meshes_.size(); ++i)
      o << "    <mesh name=\"mesh" << i << "\" file=\"" << meshes_[i].first << "\" scale=\"" << vec(meshes_[i].second) << "\"/>\n";
    o << "  </asset>\n";
    o << "  <worldbody>\n";
    o << "    <light name=\"sun\" directional=\"true\" pos=\"0 0 4\" dir=\"-0.3 0.3 -1\" diffuse=\"0.8 0.8 0.8\" "
         "castshadow=\"true\"/>\n";
    o << "    <geom name=\"floor\" type=\"plane\" size=\"20 20 0.1\" material=\"grid\" contype=\"1\" "
         "conaffinity=\"2\" condim=\"3\" "
      << contactParams() << "/>\n";
    o << body_.str();
    o << "  </worldbody>\n";
    writeActuators();
    writeSensors();
    writeKeyframe();
    o << "</mujoco>\n";
    return o.str();
  }

 private:
  std::string contactParams() const {
    return "friction=\"" + num(opt_.friction) + " " + num(opt_.torsional_friction) + " " +
           num(opt_.rolling_friction) + "\" solref=\"" + num(opt_.contact_timeconst) + " " +
           num(opt_.contact_dampratio) + "\"";
  }

  void writeBody(int id, int depth) {
    const Body& b = bodies_[id];
    const std::string ind(2 * depth, ' ');
    std::ostringstream& o = body_;
    Isometry3d pose = b.pose_in_parent;
    if (id == 0) pose.translation() = Vector3d(0, 0, robot_.nominal_base_height);
    o << ind << "<body name=\"" << b.link->name << "\" " << posQuat(pose) << ">\n";

    const Inertia in = bodyInertia(b);
    if (!(in.mass > 0.0))
      throw configError(robot_.urdf_path, "link '" + b.link->name + "' <inertial>",
                        "a moving body needs a mass > 0 (its links and the fixed links folded into it "
                        "have none)");
    // Principal axes computed here to double precision: MuJoCo 2.2 diagonalizes a `fullinertia`
    // with an iterative solver that keeps only ~1e-6 relative accuracy on non-diagonal inertias,
    // which would move M(q) and b(q, v) by ~1e-8 relative from the URDF's.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(in.I);
    Eigen::Matrix3d axes = eig.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
    const Eigen::Quaterniond iquat(axes);
    o << ind << "  <inertial pos=\"" << vec(in.com) << "\" mass=\"" << num(in.mass) << "\" quat=\""
      << num(iquat.w()) << " " << num(iquat.x()) << " " << num(iquat.y()) << " " << num(iquat.z())
      << "\" diaginertia=\"" << vec(eig.eigenvalues()) << "\"/>\n";

    if (id == 0) {
      o << ind << "  <freejoint name=\"root\"/>\n";
      // Chase camera for the viewer and the recorder: fixed offset from the robot's centre of mass.
      o << ind << "  <camera name=\"track\" mode=\"trackcom\" pos=\"1.2 -1.2 0.6\" "
                  "xyaxes=\"0.70710678 0.70710678 0 -0.23570226 0.23570226 0.94280904\"/>\n";
    } else {
      const int j = robot_.jointIndex(b.joint->name);
      const auto& lim = robot_.limits[static_cast<std::size_t>(j)];
      const Vector3d axis(b.joint->axis.x, b.joint->axis.y, b.joint->axis.z);
      // A joint without position limits (continuous) is an unlimited hinge.
      const std::string range = lim.positionLimited()
                                    ? "limited=\"true\" range=\"" + num(lim.lower) + " " + num(lim.upper) + "\""
                                    : std::string("limited=\"false\"");
      o << ind << "  <joint name=\"" << b.joint->name << "\" type=\"hinge\" pos=\"0 0 0\" axis=\""
        << vec(axis.normalized()) << "\" " << range << " damping=\"" << num(opt_.joint_damping) << "\" armature=\"" << num(opt_.joint_armature) << "\"/>\n";
      hinge_order_.push_back(j);
    }

    for (const auto& [link, T] : b.links) {
      o << ind << "  <site name=\"" << link->name << "\" " << posQuat(T) << " size=\"0.008\" group=\"5\"/>\n";
      // Drawn shapes: the link's <visual> primitives and meshes, or its <collision> primitives if
      // none of its visuals can be drawn.
      int drawn = 0;
      for (const auto& shape : link->visual_array) {
        if (!shape->geometry) continue;
        const std::string g = visualGeometry(*shape->geometry);
        if (g.empty()) continue;
        o << ind << "  <geom " << g << " " << posQuat(T * toIsometry(shape->origin)) << " contype=\"0\" conaffinity=\"0\" group=\"1\" rgba=\""
          << color(shape->material) << "\"/>\n";
        ++drawn;
      }
      if (drawn == 0)
        for (const auto& shape : link->collision_array) {
          if (!shape->geometry) continue;
          const std::string g = primitive(*shape->geometry);
          if (g.empty()) continue;
          o << ind << "  <geom " << g << " " << posQuat(T * toIsometry(shape->origin))
            << " contype=\"0\" conaffinity=\"0\" group=\"1\" rgba=\"" << color(nullptr) << "\"/>\n";
        }
      if (opt_.trunk_contact && id == 0) {
        int shapes = 0;  // a link's first primitive is LINK_collision, the next LINK_collision1, ...
        for (const auto& col : link->collision_array) {
          if (!col->geometry) continue;
          const std::string g = primitive(*col->geometry);
          if (g.empty()) continue;
          o << ind << "  <geom name=\"" << link->name << "_collision" << (shapes > 0 ? std::to_string(shapes) : "") << "\" " << g << " "
            << posQuat(T * toIsometry(col->origin)) << " contype=\"2\" conaffinity=\"1\" condim=\"3\" group=\"3\" "
            << contactParams() << "/>\n";
          ++shapes;
        }
      }
      for (const auto& c : robot_.contacts) {
        if (c.frame != link->name) continue;
        o << ind << "  <geom name=\"" << contactGeomName(c) << "\" type=\"sphere\" size=\"" << num(c.radius)
          << "\" pos=\"" << vec(T.translation()) << "\" contype=\"2\" conaffinity=\"1\" condim=\"3\" "
          << contactParams() << " group=\"0\" rgba=\"0.9 0.5 0.1 1\"/>\n";
      }
    }
    for (int c : b.children) writeBody(c, depth + 1);
    o << ind << "</body>\n";
  }

  void writeActuators() {
    out_ << "  <actuator>\n";
    for (std::size_t i = 0; i < robot_.joints.size(); ++i) {
      const double e = robot_.limits[i].effort;
      out_ << "    <motor name=\"" << robot_.joints[i] << "\" joint=\"" << robot_.joints[i]
           << "\" gear=\"1\" ctrllimited=\"" << (opt_.ctrl_limited ? "true" : "false") << "\" ctrlrange=\"" << num(-e) << " " << num(e) << "\"/>\n";
    }
    out_ << "  </actuator>\n";
  }

  void writeSensors() {
    out_ << "  <sensor>\n";
    for (const auto& j : robot_.joints) out_ << "    <jointpos name=\"q_" << j << "\" joint=\"" << j << "\"/>\n";
    for (const auto& j : robot_.joints) out_ << "    <jointvel name=\"v_" << j << "\" joint=\"" << j << "\"/>\n";
    const std::string& base = robot_.base_link;
    out_ << "    <framepos name=\"base_pos\" objtype=\"site\" objname=\"" << base << "\"/>\n";
    out_ << "    <framequat name=\"base_quat\" objtype=\"site\" objname=\"" << base << "\"/>\n";
    out_ << "    <velocimeter name=\"base_linvel\" site=\"" << base << "\"/>\n";
    out_ << "    <gyro name=\"base_gyro\" site=\"" << base << "\"/>\n";
    out_ << "    <accelerometer name=\"base_acc\" site=\"" << base << "\"/>\n";
    out_ << "  </sensor>\n";
  }

  void writeKeyframe() {
    out_ << "  <keyframe>\n    <key name=\"nominal\" qpos=\"0 0 " << num(robot_.nominal_base_height) << " 1 0 0 0";
    for (int j : hinge_order_) out_ << " " << num(robot_.nominal_posture[j]);
    out_ << "\"/>\n  </keyframe>\n";
  }

  /// A <visual>'s geometry attributes: a primitive, or a mesh drawn from an STL (a mesh asset
  /// per file and scale); "" if it cannot be drawn.
  std::string visualGeometry(const urdf::Geometry& g) {
    if (g.type != urdf::Geometry::MESH) return primitive(g);
    if (!opt_.visual_meshes) return "";
    const auto& mesh = static_cast<const urdf::Mesh&>(g);
    const Vector3d scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
    if (!scale.allFinite() || (scale.array() == 0.0).any()) return "";
    const std::string file = drawableMesh(model::resolveResourcePath(robot_.urdf_path, mesh.filename));
    // MuJoCo reads the file attribute verbatim: a quote would end it.
    if (file.empty() || file.find_first_of("\"<>&") != std::string::npos) return "";
    if (std::find(skipped_.begin(), skipped_.end(), file) != skipped_.end()) return "";
    std::size_t i = 0;
    while (i < meshes_.size() && !(meshes_[i].first == file && meshes_[i].second == scale)) ++i;
    if (i == meshes_.size()) meshes_.emplace_back(file, scale);
    return "type=\"mesh\" mesh=\"mesh" + std::to_string(i) + "\"";
  }

  /// rgba of a visual: its URDF material's colour if it has one, else grey.
  static std::string color(const urdf::MaterialSharedPtr& material) {
    if (material) {
      const urdf::Color& c = material->color;
      const Eigen::Vector4d rgba(c.r, c.g, c.b, c.a);
      if (rgba.allFinite() && (rgba.array() >= 0.0).all() && (rgba.array() <= 1.0).all() && c.a > 0.0f)
        return num(c.r) + " " + num(c.g) + " " + num(c.b) + " " + num(c.a);
    }
    return "0.55 0.57 0.6 1";
  }

  const model::RobotDescription& robot_;
  const MjcfOptions& opt_;
  const std::vector<std::string>& skipped_;
  std::vector<Body> bodies_;
  std::vector<std::pair<std::string, Vector3d>> meshes_;  // mesh assets: STL file, scale
  std::ostringstream body_;                               // the <body> tree, written before the assets
  std::vector<int> hinge_order_;  // YAML index of each hinge in MuJoCo order
  std::ostringstream out_;
};

}  // namespace

std::string contactGeomName(const model::ContactSpec& contact) { return contact.name + "_contact"; }

namespace {

std::string generate(const model::RobotDescription& robot, const MjcfOptions& options,
                     const std::vector<std::string>& skipped);

}  // namespace

std::string generateMjcf(const model::RobotDescription& robot, const MjcfOptions& options) {
  return generate(robot, options, {});
}

namespace {

std::string generate(const model::RobotDescription& robot, const MjcfOptions& options,
                     const std::vector<std::string>& skipped) {
  if (!robot.urdf) throw configError(robot.yaml_path, "urdf", "the robot description has no parsed URDF");
  requirePositive(robot, "timestep", options.timestep);
  requirePositive(robot, "contact_timeconst", options.contact_timeconst);
  requirePositive(robot, "contact_dampratio", options.contact_dampratio);
  requireNonNegative(robot, "friction", options.friction);
  requireNonNegative(robot, "torsional_friction", options.torsional_friction);
  requireNonNegative(robot, "rolling_friction", options.rolling_friction);
  requireNonNegative(robot, "joint_damping", options.joint_damping);
  requireNonNegative(robot, "joint_armature", options.joint_armature);
  if (!std::isfinite(options.gravity_z))
    throw configError(robot.yaml_path, "MjcfOptions.gravity_z", formatNumber(options.gravity_z) + " is not finite");
  if (options.integrator != "Euler" && options.integrator != "RK4" && options.integrator != "implicit")
    throw configError(robot.yaml_path, "MjcfOptions.integrator",
                      "'" + options.integrator + "' is not a MuJoCo 2.2 integrator (expected Euler, RK4 or implicit)");
  if (options.offscreen_width <= 0 || options.offscreen_height <= 0)
    throw configError(robot.yaml_path, "MjcfOptions.offscreen_width/height",
                      std::to_string(options.offscreen_width) + "x" + std::to_string(options.offscreen_height) +
                          " is not a positive size in pixels");
  return Writer(robot, options, skipped).write();
}

mjModel* compileMjcf(const std::string& file, const std::string& xml, std::string& error_out) {
  // mjVFS holds fixed arrays of ~2 MB: heap, not stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(xml.size())) != 0) {
    error_out = "could not create the in-memory file '" + file + "'";
    return nullptr;
  }
  const int idx = mj_findFileVFS(vfs.get(), file.c_str());
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = mj_loadXML(file.c_str(), vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) error_out = std::string("MuJoCo rejected it: ") + error;
  return m;
}

/// The file of the mesh asset (meshK) that MuJoCo's `error` names in `xml`, or "".
std::string meshFileNamed(const std::string& error, const std::string& xml) {
  for (std::size_t at = error.find("mesh"); at != std::string::npos; at = error.find("mesh", at + 4)) {
    std::size_t end = at + 4;
    while (end < error.size() && std::isdigit(static_cast<unsigned char>(error[end]))) ++end;
    if (end == at + 4) continue;
    const std::string key = "<mesh name=\"" + error.substr(at, end - at) + "\" file=\"";
    const std::size_t tag = xml.find(key);
    if (tag == std::string::npos) continue;
    const std::size_t from = tag + key.size();
    return xml.substr(from, xml.find('"', from) - from);
  }
  return "";
}

}  // namespace

MjModelPtr loadMujocoModel(const model::RobotDescription& robot, const MjcfOptions& options) {
  const std::string file = robot.name + ".xml";
  std::vector<std::string> skipped;  // visual meshes MuJoCo refused, left out one by one
  std::string xml = generate(robot, options, skipped), error;
  for (;;) {
    if (mjModel* m = compileMjcf(file, xml, error)) return MjModelPtr(m);
    const std::string bad = options.visual_meshes ? meshFileNamed(error, xml) : "";
    if (bad.empty() || std::find(skipped.begin(), skipped.end(), bad) != skipped.end()) break;
    std::cerr << "simulator: " << robot.yaml_path << ": the visual mesh " << bad << " of robot '" << robot.name
              << "' is not drawn (" << error << ")\n";
    skipped.push_back(bad);
    xml = generate(robot, options, skipped);
  }
  if (options.visual_meshes && xml.find("<mesh ") != std::string::npos) {
    MjcfOptions plain = options;
    plain.visual_meshes = false;
    std::string again;
    if (mjModel* m = compileMjcf(file, generate(robot, plain, {}), again)) {
      std::cerr << "simulator: " << robot.yaml_path << ": the visual meshes of robot '" << robot.name
                << "' are not drawn (" << error << ")\n";
      return MjModelPtr(m);
    }
  }
  throw configError(robot.yaml_path, "generated MJCF", error);
}

MujocoMap mapMujocoModel(const mjModel& m, const model::RobotDescription& robot) {
  auto lookup = [&](mjtObj type, const std::string& name, const std::string& what) {
    const int id = mj_name2id(&m, type, name.c_str());
    if (id < 0)
      throw configError(robot.yaml_path, what, "'" + name + "' is not in the MuJoCo model (was it made by "
                                               "loadMujocoModel from this robot?)");
    return id;
  };
  MujocoMap map;
  map.base_body = lookup(mjOBJ_BODY, robot.base_link, "base_link");
  const int free = m.body_jntadr[map.base_body];
  if (free < 0 || m.jnt_type[free] != mjJNT_FREE)
    throw configError(robot.yaml_path, "base_link", "'" + robot.base_link + "' has no free joint in the MuJoCo model");
  map.base_qpos_adr = m.jnt_qposadr[free];
  map.base_dof_adr = m.jnt_dofadr[free];
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    const std::string what = "joints[" + std::to_string(i) + "]";
    const int j = lookup(mjOBJ_JOINT, robot.joints[i], what);
    map.joint_id.push_back(j);
    map.joint_qpos_adr.push_back(m.jnt_qposadr[j]);
    map.joint_dof_adr.push_back(m.jnt_dofadr[j]);
    map.actuator_id.push_back(lookup(mjOBJ_ACTUATOR, robot.joints[i], what));
  }
  for (std::size_t i = 0; i < robot.contacts.size(); ++i) {
    const std::string what = "contacts[" + std::to_string(i) + "]";
    map.contact_site.push_back(lookup(mjOBJ_SITE, robot.contacts[i].frame, what));
    map.contact_geom.push_back(lookup(mjOBJ_GEOM, contactGeomName(robot.contacts[i]), what));
  }
  for (std::size_t i = 0; i < robot.end_effectors.size(); ++i)
    map.end_effector_site.push_back(
        lookup(mjOBJ_SITE, robot.end_effectors[i].frame, "end_effectors[" + std::to_string(i) + "]"));
  return map;
}

void MujocoMap::toMujoco(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                         mjtNum* qpos, mjtNum* qvel) const {
  for (int k = 0; k < 7; ++k) qpos[base_qpos_adr + k] = q[k];
  const Matrix3d R = Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
  const Vector3d lin_world = R * v.head<3>();
  for (int k = 0; k < 3; ++k) {
    qvel[base_dof_adr + k] = lin_world[k];
    qvel[base_dof_adr + 3 + k] = v[3 + k];
  }
  for (int i = 0; i < nj(); ++i) {
    qpos[joint_qpos_adr[static_cast<std::size_t>(i)]] = q[7 + i];
    qvel[joint_dof_adr[static_cast<std::size_t>(i)]] = v[6 + i];
  }
}

void MujocoMap::fromMujoco(const mjtNum* qpos, const mjtNum* qvel, Eigen::Ref<Eigen::VectorXd> q,
                           Eigen::Ref<Eigen::VectorXd> v) const {
  for (int k = 0; k < 7; ++k) q[k] = qpos[base_qpos_adr + k];
  const Matrix3d R = Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
  const Vector3d lin_world(qvel[base_dof_adr], qvel[base_dof_adr + 1], qvel[base_dof_adr + 2]);
  v.head<3>() = R.transpose() * lin_world;
  for (int k = 0; k < 3; ++k) v[3 + k] = qvel[base_dof_adr + 3 + k];
  for (int i = 0; i < nj(); ++i) {
    q[7 + i] = qpos[joint_qpos_adr[static_cast<std::size_t>(i)]];
    v[6 + i] = qvel[joint_dof_adr[static_cast<std::size_t>(i)]];
  }
}

}  // namespace splitmpc::simulator
