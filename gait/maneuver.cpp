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
    onlyKeys(path, p, key, {"name", "duration", "stance", "pitch", "posture", "velocity", "stepping"});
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
    if (p["velocity"]) ph.velocity = number(path, p["velocity"], where + ".velocity");
    if (!(std::abs(ph.velocity) <= 2.0))
      throw configError(path, at(p["velocity"], where + ".velocity"), formatNumber(ph.velocity) + " (expected m/s in [-2, 2])");
    if (const YAML::Node st = p["stepping"]) {
      const std::string sk = where + ".stepping";
      onlyKeys(path, st, sk, {"contacts", "period", "duty", "height"});
      if (!st["contacts"] || !st["period"] || !st["duty"] || !st["height"])
        throw configError(path, at(st, sk), "is incomplete (expected {contacts, period, duty, height})");
      ph.stepping = names(path, st["contacts"], sk + ".contacts");
      ph.step_period = number(path, st["period"], sk + ".period");
      ph.step_duty = number(path, st["duty"], sk + ".duty");
      ph.step_height = number(path, st["height"], sk + ".height");
      if (ph.stepping.empty()) throw configError(path, at(st["contacts"], sk + ".contacts"), "is empty (expected contact names)");
      if (!(ph.step_period > 0.0 && ph.step_period <= 10.0))
        throw configError(path, at(st["period"], sk + ".period"), formatNumber(ph.step_period) + " (expected s in (0, 10])");
      if (!(ph.step_duty > 0.0 && ph.step_duty < 1.0))
        throw configError(path, at(st["duty"], sk + ".duty"), formatNumber(ph.step_duty) + " (expected a stance share in (0, 1))");
      if (!(ph.step_height >= 0.0 && ph.step_height <= 0.5))
        throw configError(path, at(st["height"], sk + ".height"), formatNumber(ph.step_height) + " (expected m in [0, 0.5])");
      const double periods = ph.duration / ph.step_period;
      if (std::abs(periods - std::round(periods)) > 1e-9 || std::round(periods) < 1)
        throw configError(path, at(p["duration"], where + ".duration"),
                          formatNumber(ph.duration) + " (expected a whole number of stepping periods of " + formatNumber(ph.step_period) + " s)");
    }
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
    std::vector<int> stepping;
    for (const auto& c : ph.stepping) {
      const int index = contactIndex(where + ".stepping.contacts", c);
      if (stance[static_cast<std::size_t>(index)])
        throw configError(src, where + ".stepping.contacts", "'" + c + "' is also in stance (expected a contact either on the ground or stepping)");
      stepping.push_back(index);
    }
    for (std::size_t j = 0; j < pivot_.size(); ++j)
      if (!stance[static_cast<std::size_t>(pivot_[j])] && std::find(stepping.begin(), stepping.end(), pivot_[j]) == stepping.end())
        throw configError(src, where + ".stance",
                          "does not have the pivot contact '" + settings_.pivot[j] + "' (expected the pivot on the ground or stepping in every phase)");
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
    // Travel over the phase: the velocity moves along a smoothstep S from the previous phase's,
    // and the integral of S over [0, 1] is 1/2.
    const double v0 = i == 0 ? 0.0 : settings_.phases[i - 1].velocity;
    key_distance_.push_back((i == 0 ? 0.0 : key_distance_.back()) + ph.duration * 0.5 * (v0 + ph.velocity));
    key_posture_.push_back(posture);
    key_stance_.push_back(stance);
    key_stepping_.push_back(stepping);
    key_end_.push_back(t);
  }
  duration_ = t;
  start(Eigen::Vector2d::Zero(), 0.0);
}

int ManeuverReference::phaseAt(double s) const {
  for (std::size_t i = 0; i < key_end_.size(); ++i)
    if (s < key_end_[i]) return static_cast<int>(i);
  return static_cast<int>(key_end_.size()) - 1;
}

std::size_t ManeuverReference::progressAt(double s, double& u) const {
  const auto i = static_cast<std::size_t>(phaseAt(s));
  const double T = settings_.phases[i].duration;
  u = std::clamp((s - (key_end_[i] - T)) / T, 0.0, 1.0);
  return i;
}

double ManeuverReference::pitchAt(double s) const {
  double u = 0.0;
  const std::size_t i = progressAt(s, u);
  const double from = i == 0 ? 0.0 : settings_.phases[i - 1].pitch;
  return from + smoothstep(u) * (settings_.phases[i].pitch - from);
}

double ManeuverReference::distanceAt(double s) const {
  double u = 0.0;
  const std::size_t iu = progressAt(s, u);
  const double T = settings_.phases[iu].duration;
  const double v0 = iu == 0 ? 0.0 : settings_.phases[iu - 1].velocity, v1 = settings_.phases[iu].velocity;
  const double before = iu == 0 ? 0.0 : key_distance_[iu - 1];
  // The integral of v0 + (v1 - v0) S over [0, u T], S(u) = 3 u^2 - 2 u^3: v0 u + (v1 - v0)(u^3 - u^4 / 2).
  const double d = before + T * (v0 * u + (v1 - v0) * (u * u * u - 0.5 * u * u * u * u));
  // Beyond the end the last velocity goes on.
  return s > key_end_.back() ? d + (s - key_end_.back()) * settings_.phases.back().velocity : d;
}

Eigen::Vector3d ManeuverReference::footAt(double s, int c) {
  configurationAt(s);
  return model::updateFramePlacement(model_, data_, model_.contact_frames[static_cast<std::size_t>(c)]).p + q_.head<3>();
}

bool ManeuverReference::steppingFoot(int i, int j, double s, Eigen::Vector3d& p) {
  const auto iu = static_cast<std::size_t>(i);
  const ManeuverPhase& ph = settings_.phases[iu];
  const int c = key_stepping_[iu][static_cast<std::size_t>(j)];
  const double begin = key_end_[iu] - ph.duration, T = ph.step_period, duty = ph.step_duty;
  const double offset = static_cast<double>(j) / static_cast<double>(key_stepping_[iu].size());
  const double phi = (s - begin) / T + offset;
  const double cycle = std::floor(phi), f = phi - cycle;
  const double t_stance = duty * T;
  // The touch-down place of the stance that began at cycle n: the reference configuration's foot
  // then, half a stance's travel ahead; a stance begun before the phase stays where it was.
  auto touchdown = [&](double n) -> Eigen::Vector3d {
    const double t_td = begin + (n - offset) * T;
    if (t_td <= begin) return footAt(begin, c);
    Eigen::Vector3d q = footAt(t_td, c);
    const double ahead = 0.5 * (distanceAt(t_td + t_stance) - distanceAt(t_td));
    q.head<2>() += ahead * Eigen::Vector2d(std::cos(yaw_), std::sin(yaw_));
    return q;
  };
  if (f < duty) {
    p = touchdown(cycle);
    return true;
  }
  const double sigma = (f - duty) / (1.0 - duty);
  const Eigen::Vector3d from = touchdown(cycle), to = touchdown(cycle + 1.0);
  p = from + smoothstep(sigma) * (to - from);
  const double bump = std::sin(kPi * sigma);
  p[2] = pivot_start_[2] + ph.step_height * bump * bump;
  return false;
}

Eigen::Vector3d ManeuverReference::pivotMean() {
  model::forwardKinematics(model_, data_, q_);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int c : pivot_) mean += model::updateFramePlacement(model_, data_, model_.contact_frames[static_cast<std::size_t>(c)]).p;
  return mean / static_cast<double>(pivot_.size());
}

void ManeuverReference::configurationAt(double s) {
  double u = 0.0;
  const std::size_t i = progressAt(s, u);
  const Eigen::VectorXd& from = i == 0 ? robot_.nominal_posture : key_posture_[i - 1];
  q_.tail(robot_.nj()) = from + smoothstep(u) * (key_posture_[i] - from);
  q_.head<3>().setZero();
  q_.segment<4>(3) = yawPitchQuaternion(yaw_, pitchAt(s));
  // The base where the pivot's mean is: at its start, moved forward by the travel so far.
  const double d = distanceAt(s);
  const Eigen::Vector3d target = pivot_start_ + d * Eigen::Vector3d(std::cos(yaw_), std::sin(yaw_), 0.0);
  q_.head<3>() = target - pivotMean();
}

void ManeuverReference::start(const Eigen::Vector2d& position, double yaw) {
  yaw_ = yaw;
  q_ = robot_.nominalConfiguration();
  q_.segment<4>(3) = yawPitchQuaternion(yaw, 0.0);
  pivot_start_ = pivotMean();
  pivot_start_.head<2>() += position;
  shift_.setZero();
}

void ManeuverReference::fill(double s, double dt, const Eigen::Vector2d& base_xy, ocp::Reference& ref) {
  const double h = 1e-3;  // s, central differences of the base pose
  if (!key_stepping_[static_cast<std::size_t>(phaseAt(s))].empty()) {
    configurationAt(s);
    shift_ = base_xy - q_.head<2>();
  }
  for (int k = 0; k <= ref.nodes; ++k) {
    const double t = s + k * dt;
    configurationAt(t + h);
    const Eigen::Vector3d ahead = q_.head<3>();
    configurationAt(t - h);
    const Eigen::Vector3d behind = q_.head<3>();
    // The stepping feet first (each evaluates other configurations), then the node's own, which
    // leaves data_ at the node's configuration for the other feet.
    const int phase = phaseAt(t);
    const std::vector<int>& stepping = key_stepping_[static_cast<std::size_t>(phase)];
    for (std::size_t j = 0; j < stepping.size(); ++j) {
      const auto c = static_cast<std::size_t>(stepping[j]);
      Eigen::Vector3d p;
      ref.stance(stepping[j], k) = steppingFoot(phase, static_cast<int>(j), t, p);
      ref.foot_position[c].col(k) = p;
    }
    configurationAt(t);
    ref.base_position.col(k) = q_.head<3>();
    ref.base_orientation.col(k) = q_.segment<4>(3);
    ref.posture.col(k) = q_.tail(robot_.nj());
    const Eigen::Vector4d& quat = q_.segment<4>(3);
    const Eigen::Matrix3d R = Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).toRotationMatrix();
    ref.base_twist.col(k).head<3>() = R.transpose() * (ahead - behind) / (2 * h);
    ref.base_twist.col(k).tail<3>() << 0.0, -(pitchAt(t + h) - pitchAt(t - h)) / (2 * h), 0.0;
    const std::vector<bool>& stance = key_stance_[static_cast<std::size_t>(phase)];
    for (std::size_t c = 0; c < stance.size(); ++c) {
      if (std::find(stepping.begin(), stepping.end(), static_cast<int>(c)) == stepping.end()) {
        ref.stance(static_cast<Eigen::Index>(c), k) = stance[c];
        ref.foot_position[c].col(k) = model::updateFramePlacement(model_, data_, model_.contact_frames[c]).p + q_.head<3>();
      }
      ref.foot_position[c].col(k).head<2>() += shift_;
    }
    ref.base_position.col(k).head<2>() += shift_;
  }
}

}  // namespace splitmpc::gait
