#include "gait/maneuver.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "model/config_error.hpp"
#include "model/kinematics.hpp"
#include "model/yaml_util.hpp"

namespace splitmpc::gait {

namespace {

const double kPi = std::acos(-1.0);

double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

/// Unit quaternion (w x y z) of yaw `yaw` about world z after pitch `pitch` nose-up (a rotation by
/// -pitch about the base y axis, x forward and z up): Rz(yaw) Ry(-pitch).
Eigen::Vector4d yawPitchQuaternion(double yaw, double pitch) {
  const double cz = std::cos(yaw / 2), sz = std::sin(yaw / 2), cy = std::cos(-pitch / 2), sy = std::sin(-pitch / 2);
  return Eigen::Vector4d(cz * cy, -sz * sy, cz * sy, sz * cy);
}

std::vector<std::string> names(const std::string& path, const YAML::Node& node, const std::string& key) {
  using namespace model::yaml;
  if (!node.IsSequence()) throw configError(path, at(node, key), "is not a list (expected contact names, e.g. [LH, RH])");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    if (!node[i].IsScalar()) throw configError(path, at(node[i], key + "[" + std::to_string(i) + "]"), "is not a name");
    out.push_back(node[i].Scalar());
  }
  return out;
}

}  // namespace

std::string maneuverPath(const std::string& name) { return std::string(SPLITMPC_GAIT_CONFIG_DIR) + "/maneuvers/" + name + ".yaml"; }

ManeuverSettings loadManeuverSettings(const std::string& path) {
  using namespace model::yaml;
  const YAML::Node root = loadFile(path, "a maneuver YAML (gait/maneuver.hpp)");
  onlyKeys(path, root, "", {"pivot", "fall_tilt", "hold_pitch", "phases"});
  ManeuverSettings s;
  s.source = path;
  {
    const std::string file = path.substr(path.find_last_of('/') + 1);
    s.name = file.substr(0, file.rfind(".yaml"));
  }
  if (!root["pivot"]) throw configError(path, "pivot", "missing (expected the contacts that stay on the ground, e.g. [LH, RH])");
  s.pivot = names(path, root["pivot"], "pivot");
  if (s.pivot.empty()) throw configError(path, at(root["pivot"], "pivot"), "is empty (expected at least one contact)");
  if (root["fall_tilt"]) s.fall_tilt = number(path, root["fall_tilt"], "fall_tilt");
  if (!(s.fall_tilt > 0.0 && s.fall_tilt < kPi))
    throw configError(path, at(root["fall_tilt"], "fall_tilt"), formatNumber(s.fall_tilt) + " (expected rad in (0, pi))");
  if (root["hold_pitch"]) s.hold_pitch = number(path, root["hold_pitch"], "hold_pitch");
  if (!(s.hold_pitch >= 0.0 && s.hold_pitch < s.fall_tilt))
    throw configError(path, at(root["hold_pitch"], "hold_pitch"),
                      formatNumber(s.hold_pitch) + " (expected rad in [0, fall_tilt " + formatNumber(s.fall_tilt) + "))");
  const YAML::Node phases = root["phases"];
  if (!phases || !phases.IsSequence() || phases.size() == 0)
    throw configError(path, at(phases, "phases"), "missing or not a non-empty list (expected phases {name, duration, stance, pitch, posture})");
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const std::string key = "phases[" + std::to_string(i) + "]";
    const YAML::Node p = phases[i];
    onlyKeys(path, p, key, {"name", "duration", "stance", "pitch", "posture"});
    ManeuverPhase ph;
    if (!p["name"] || !p["name"].IsScalar()) throw configError(path, at(p, key + ".name"), "missing (expected a name)");
    ph.name = p["name"].Scalar();
    const std::string where = key + " (" + ph.name + ")";
    if (!p["duration"]) throw configError(path, at(p, where + ".duration"), "missing (expected s > 0)");
    ph.duration = number(path, p["duration"], where + ".duration");
    if (!(ph.duration > 0.0 && ph.duration <= 600.0))
      throw configError(path, at(p["duration"], where + ".duration"), formatNumber(ph.duration) + " (expected s in (0, 600])");
    if (!p["stance"]) throw configError(path, at(p, where + ".stance"), "missing (expected the contacts on the ground)");
    ph.stance = names(path, p["stance"], where + ".stance");
    if (p["pitch"]) ph.pitch = number(path, p["pitch"], where + ".pitch");
    if (!(std::abs(ph.pitch) < 1.5))
      throw configError(path, at(p["pitch"], where + ".pitch"), formatNumber(ph.pitch) + " (expected rad in (-1.5, 1.5))");
    if (const YAML::Node posture = p["posture"]) {
      if (!posture.IsMap()) throw configError(path, at(posture, where + ".posture"), "is not a mapping (expected {JOINT: rad})");
      for (const auto& kv : posture) {
        if (!kv.first.IsScalar()) throw configError(path, at(kv.first, where + ".posture"), "has a key that is not a joint name");
        ph.joints.push_back(kv.first.Scalar());
        ph.angles.push_back(number(path, kv.second, where + ".posture." + ph.joints.back()));
      }
    }
    s.phases.push_back(std::move(ph));
  }
  return s;
}

ManeuverReference::ManeuverReference(const model::RobotDescription& robot, const model::Model& model, ManeuverSettings settings)
    : robot_(robot), model_(model), settings_(std::move(settings)), data_(model) {
  const std::string& src = settings_.source;
  std::vector<std::string> contacts;
  for (const auto& c : robot_.contacts) contacts.push_back(c.name);
  auto contactIndex = [&](const std::string& where, const std::string& name) {
    for (std::size_t c = 0; c < contacts.size(); ++c)
      if (contacts[c] == name) return static_cast<int>(c);
    throw configError(src, where, "'" + name + "' is not a contact of " + robot_.name + " (expected one of: " + joinNames(contacts) + ")");
  };
  for (const auto& p : settings_.pivot) pivot_.push_back(contactIndex("pivot", p));
  if (settings_.phases.empty()) throw configError(src, "phases", "is empty (expected at least one phase)");
  double t = 0.0;
  for (std::size_t i = 0; i < settings_.phases.size(); ++i) {
    const ManeuverPhase& ph = settings_.phases[i];
    const std::string where = "phases[" + std::to_string(i) + "] (" + ph.name + ")";
    std::vector<bool> stance(contacts.size(), false);
    for (const auto& c : ph.stance) stance[static_cast<std::size_t>(contactIndex(where + ".stance", c))] = true;
    for (std::size_t j = 0; j < pivot_.size(); ++j)
      if (!stance[static_cast<std::size_t>(pivot_[j])])
        throw configError(src, where + ".stance",
                          "does not have the pivot contact '" + settings_.pivot[j] + "' (expected the pivot in stance in every phase)");
    Eigen::VectorXd posture = robot_.nominal_posture;
    for (std::size_t j = 0; j < ph.joints.size(); ++j) {
      const int index = robot_.jointIndex(ph.joints[j]);
      if (index < 0)
        throw configError(src, where + ".posture", "'" + ph.joints[j] + "' is not a joint of " + robot_.name + " (expected one of: " +
                                                       joinNames(robot_.joints) + ")");
      const model::JointLimits& lim = robot_.limits[static_cast<std::size_t>(index)];
      const double a = ph.angles[j];
      if (!(a >= lim.lower && a <= lim.upper))
        throw configError(src, where + ".posture." + ph.joints[j],
                          formatNumber(a) + " (expected rad within the joint's limits [" + formatNumber(lim.lower) + ", " +
                              formatNumber(lim.upper) + "])");
      posture[index] = a;
    }
    if (!(ph.duration > 0.0)) throw configError(src, where + ".duration", formatNumber(ph.duration) + " (expected s > 0)");
    t += ph.duration;
    key_posture_.push_back(posture);
    key_stance_.push_back(stance);
    key_end_.push_back(t);
  }
  duration_ = t;
  q_ = robot_.nominalConfiguration();
  q_ahead_ = q_;
  q_behind_ = q_;
  start(Eigen::Vector2d::Zero(), 0.0);
}

int ManeuverReference::phaseAt(double s) const {
  for (std::size_t i = 0; i < key_end_.size(); ++i)
    if (s < key_end_[i]) return static_cast<int>(i);
  return static_cast<int>(key_end_.size()) - 1;
}

double ManeuverReference::pitchAt(double s) const {
  const int i = phaseAt(s);
  const auto iu = static_cast<std::size_t>(i);
  const double begin = key_end_[iu] - settings_.phases[iu].duration;
  const double u = smoothstep((s - begin) / settings_.phases[iu].duration);
  const double from = i == 0 ? 0.0 : settings_.phases[iu - 1].pitch;
  return from + u * (settings_.phases[iu].pitch - from);
}

Eigen::Vector3d ManeuverReference::pivotMean() {
  model::forwardKinematics(model_, data_, q_);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int c : pivot_) mean += model::updateFramePlacement(model_, data_, model_.contact_frames[static_cast<std::size_t>(c)]).p;
  return mean / static_cast<double>(pivot_.size());
}

void ManeuverReference::configurationAt(double s) {
  const int i = phaseAt(s);
  const auto iu = static_cast<std::size_t>(i);
  const double begin = key_end_[iu] - settings_.phases[iu].duration;
  const double u = smoothstep((s - begin) / settings_.phases[iu].duration);
  const Eigen::VectorXd& from = i == 0 ? robot_.nominal_posture : key_posture_[iu - 1];
  q_.tail(robot_.nj()) = from + u * (key_posture_[iu] - from);
  q_.head<3>().setZero();
  q_.segment<4>(3) = yawPitchQuaternion(yaw_, pitchAt(s));
  // The base where the pivot's mean is at its start.
  q_.head<3>() = pivot_start_ - pivotMean();
}

void ManeuverReference::start(const Eigen::Vector2d& position, double yaw) {
  yaw_ = yaw;
  q_ = robot_.nominalConfiguration();
  q_.segment<4>(3) = yawPitchQuaternion(yaw, 0.0);
  pivot_start_ = pivotMean();
  pivot_start_.head<2>() += position;
}

void ManeuverReference::fill(double s, double dt, ocp::Reference& ref) {
  const double h = 1e-3;  // s, central differences of the base pose
  for (int k = 0; k <= ref.nodes; ++k) {
    const double t = s + k * dt;
    configurationAt(t + h);
    q_ahead_ = q_;
    configurationAt(t - h);
    q_behind_ = q_;
    configurationAt(t);  // leaves data_ at the node's configuration
    ref.base_position.col(k) = q_.head<3>();
    ref.base_orientation.col(k) = q_.segment<4>(3);
    ref.posture.col(k) = q_.tail(robot_.nj());
    const Eigen::Vector4d& quat = q_.segment<4>(3);
    const Eigen::Matrix3d R = Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).toRotationMatrix();
    ref.base_twist.col(k).head<3>() = R.transpose() * (q_ahead_.head<3>() - q_behind_.head<3>()) / (2 * h);
    ref.base_twist.col(k).tail<3>() << 0.0, -(pitchAt(t + h) - pitchAt(t - h)) / (2 * h), 0.0;
    const std::vector<bool>& stance = key_stance_[static_cast<std::size_t>(phaseAt(t))];
    for (std::size_t c = 0; c < stance.size(); ++c) {
      ref.stance(static_cast<Eigen::Index>(c), k) = stance[c];
      ref.foot_position[c].col(k) = model::updateFramePlacement(model_, data_, model_.contact_frames[c]).p + q_.head<3>();
    }
  }
}

}  // namespace splitmpc::gait
