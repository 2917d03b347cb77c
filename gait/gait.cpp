#include "gait/gait.hpp"

#include <cmath>
#include <stdexcept>

#include "model/config_error.hpp"
#include "model/yaml_util.hpp"

namespace splitmpc::gait {

namespace {

const double kPi = std::acos(-1.0);

Eigen::Matrix2d yawRotation(double yaw) {
  Eigen::Matrix2d R;
  R << std::cos(yaw), -std::sin(yaw), std::sin(yaw), std::cos(yaw);
  return R;
}

double wrap01(double x) { return x - std::floor(x); }

/// Displacement (world xy, m) after tau seconds of a constant command: heading-frame velocity v,
/// yaw rate w, starting at yaw yaw0; the exact integral of R(yaw0 + w u) v du over [0, tau].
Eigen::Vector2d arcDisplacement(double yaw0, double w, const Eigen::Vector2d& v, double tau) {
  if (std::abs(w) < 1e-9) return yawRotation(yaw0) * v * tau;
  const double a = yaw0, b = yaw0 + w * tau;
  Eigen::Matrix2d I;
  I << std::sin(b) - std::sin(a), std::cos(b) - std::cos(a), -(std::cos(b) - std::cos(a)), std::sin(b) - std::sin(a);
  return I * v / w;
}

}  // namespace

double yawOf(const Eigen::Vector4d& q) {
  return std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
}

double phaseOffset(const std::string& gait, const std::string& c) {
  auto fail = [&] {
    throw std::invalid_argument("gait '" + gait + "': contact '" + c + "' is not one of LF, RF, LH, RH");
  };
  if (gait == "stand") return 0.0;
  if (c != "LF" && c != "RF" && c != "LH" && c != "RH") fail();
  if (gait == "trot") return (c == "LF" || c == "RH") ? 0.0 : 0.5;
  if (gait == "pace") return (c == "LF" || c == "LH") ? 0.0 : 0.5;
  if (gait == "crawl") return c == "LF" ? 0.0 : c == "RH" ? 0.25 : c == "RF" ? 0.5 : 0.75;
  throw std::invalid_argument("gait '" + gait + "' (expected trot, pace, crawl or stand)");
}

void validateGaitSettings(const GaitSettings& s) {
  auto bad = [&](const std::string& key, double v, const std::string& expected) {
    throw ConfigError(s.source + ": " + key + ": " + formatNumber(v) + " (expected " + expected + ")");
  };
  if (s.gait != "trot" && s.gait != "pace" && s.gait != "crawl" && s.gait != "stand")
    throw ConfigError(s.source + ": gait: '" + s.gait + "' (expected trot, pace, crawl or stand)");
  if (!(s.duty_factor > 0.0 && s.duty_factor < 1.0)) bad("duty_factor", s.duty_factor, "a number in (0, 1)");
  if (!(s.crawl_duty_factor > 0.75 && s.crawl_duty_factor < 1.0))
    bad("crawl_duty_factor", s.crawl_duty_factor, "a number in (0.75, 1): three feet on the ground");
  if (!(s.step_frequency_froude > 0.0 && s.step_frequency_froude <= 2.0))
    bad("step_frequency_froude", s.step_frequency_froude, "a step frequency x sqrt(h / g) in (0, 2]");
  if (!(s.step_height_ratio >= 0.0 && s.step_height_ratio <= 1.0))
    bad("step_height_ratio", s.step_height_ratio, "a fraction of the nominal base height in [0, 1]");
  for (int i = 0; i < 2; ++i)
    if (!(s.max_velocity[i] >= 0.0 && std::isfinite(s.max_velocity[i])))
      bad(i == 0 ? "max_velocity[0]" : "max_velocity[1]", s.max_velocity[i], "a finite number of m/s >= 0");
  if (!(s.max_yaw_rate >= 0.0 && std::isfinite(s.max_yaw_rate))) bad("max_yaw_rate", s.max_yaw_rate, "a finite number of rad/s >= 0");
  if (!(s.min_base_height >= 0.0 && std::isfinite(s.max_base_height) && s.min_base_height <= s.max_base_height))
    throw ConfigError(s.source + ": base_height_limits: [" + formatNumber(s.min_base_height) + ", " +
                      formatNumber(s.max_base_height) + "] (expected [min, max] in m with 0 <= min <= max)");
  const auto range = [](double lo, double hi) { return "[" + formatNumber(lo) + ", " + formatNumber(hi) + "]"; };
  for (int i = 0; i < 2; ++i)
    if (!(std::abs(s.velocity[i]) <= s.max_velocity[i]))
      bad(i == 0 ? "velocity[0]" : "velocity[1]", s.velocity[i],
          "m/s in " + range(-s.max_velocity[i], s.max_velocity[i]) + ", max_velocity");
  if (!(std::abs(s.yaw_rate) <= s.max_yaw_rate))
    bad("yaw_rate", s.yaw_rate, "rad/s in " + range(-s.max_yaw_rate, s.max_yaw_rate) + ", max_yaw_rate");
  if (!(s.base_height == 0.0 || (s.base_height >= s.min_base_height && s.base_height <= s.max_base_height)))
    bad("base_height", s.base_height,
        "0 (nominal) or m in " + range(s.min_base_height, s.max_base_height) + ", base_height_limits");
  if (s.ee_task != "none" && s.ee_task != "spiral")
    throw ConfigError(s.source + ": ee_task: '" + s.ee_task + "' (expected none or spiral)");
  if (!(s.spiral_radius >= 0.0 && s.spiral_radius <= 0.5)) bad("spiral_radius", s.spiral_radius, "m in [0, 0.5]");
  if (!(s.spiral_period > 0.1 && s.spiral_period <= 100.0)) bad("spiral_period", s.spiral_period, "s in (0.1, 100]");
}

GaitSettings loadGaitSettings(const std::string& path) {
  const YAML::Node root = model::yaml::loadSettingsFile(
      path, "a gait settings YAML",
      {"gait", "duty_factor", "crawl_duty_factor", "step_frequency_froude", "step_height_ratio", "velocity", "yaw_rate", "base_height", "ee_task",
       "spiral_radius", "spiral_period", "max_velocity", "max_yaw_rate", "base_height_limits"});
  GaitSettings s;
  s.source = path;
  if (root.IsNull()) return s;
  using namespace model::yaml;
  auto text = [&](const char* key) {
    const YAML::Node n = root[key];
    if (!n.IsScalar()) throw configError(path, at(n, key), "is not a scalar (expected a name)");
    return n.Scalar();
  };
  if (root["gait"]) s.gait = text("gait");
  if (root["ee_task"]) s.ee_task = text("ee_task");
  if (root["duty_factor"]) s.duty_factor = number(path, root["duty_factor"], "duty_factor");
  if (root["crawl_duty_factor"]) s.crawl_duty_factor = number(path, root["crawl_duty_factor"], "crawl_duty_factor");
  if (root["step_frequency_froude"]) s.step_frequency_froude = number(path, root["step_frequency_froude"], "step_frequency_froude");
  if (root["step_height_ratio"]) s.step_height_ratio = number(path, root["step_height_ratio"], "step_height_ratio");
  if (root["yaw_rate"]) s.yaw_rate = number(path, root["yaw_rate"], "yaw_rate");
  if (root["base_height"]) s.base_height = number(path, root["base_height"], "base_height");
  if (root["spiral_radius"]) s.spiral_radius = number(path, root["spiral_radius"], "spiral_radius");
  if (root["spiral_period"]) s.spiral_period = number(path, root["spiral_period"], "spiral_period");
  if (root["max_yaw_rate"]) s.max_yaw_rate = number(path, root["max_yaw_rate"], "max_yaw_rate");
  auto pair = [&](const char* key, const char* expected, double& a, double& b) {
    const YAML::Node v = root[key];
    if (!v) return;
    if (!v.IsSequence() || v.size() != 2)
      throw configError(path, at(v, key), std::string("is not a list of 2 numbers (expected ") + expected + ")");
    a = number(path, v[0], std::string(key) + "[0]");
    b = number(path, v[1], std::string(key) + "[1]");
  };
  pair("velocity", "[forward, lateral] in m/s", s.velocity[0], s.velocity[1]);
  pair("max_velocity", "[forward, lateral] in m/s", s.max_velocity[0], s.max_velocity[1]);
  pair("base_height_limits", "[min, max] in m", s.min_base_height, s.max_base_height);
  validateGaitSettings(s);
  return s;
}

std::string defaultGaitSettingsPath() { return std::string(SPLITMPC_GAIT_CONFIG_DIR) + "/gait.yaml"; }

ReferenceGenerator::ReferenceGenerator(const model::RobotDescription& robot, const model::Model& model, int N, double dt,
                                       GaitSettings settings)
    : robot_(robot), model_(model), N_(N), dt_(dt), settings_(std::move(settings)) {
  validateGaitSettings(settings_);
  base_ = ocp::standingReference(robot_, model_, N_);
  nominal_height_ = base_.base_position(2, 0);
  const Eigen::Matrix3Xd feet = ocp::nominalFootPositions(robot_, model_);
  foot_offset_ = feet;
  foot_offset_.row(0).array() -= base_.base_position(0, 0);
  foot_offset_.row(1).array() -= base_.base_position(1, 0);
  for (const auto& c : robot_.contacts) offsets_.push_back(phaseOffset(settings_.gait, c.name));
  ee_offset_ = Eigen::Matrix3Xd::Zero(3, static_cast<Eigen::Index>(base_.end_effector_position.size()));
  for (std::size_t e = 0; e < base_.end_effector_position.size(); ++e)
    ee_offset_.col(static_cast<Eigen::Index>(e)) = base_.end_effector_position[e].col(0) - base_.base_position.col(0);
}

double ReferenceGenerator::stepFrequency() const {
  if (robot_.step_frequency) return *robot_.step_frequency;
  return settings_.step_frequency_froude * std::sqrt(model_.gravity.norm() / nominal_height_);
}

double ReferenceGenerator::stepHeight() const {
  return robot_.step_height ? *robot_.step_height : settings_.step_height_ratio * nominal_height_;
}

Eigen::Vector3d ReferenceGenerator::endEffectorTarget(int e, double t) const {
  if (user_target_) return user_target_position_;
  if (!anchored_ || settings_.ee_task != "spiral") return Eigen::Vector3d::Constant(std::nan(""));
  const GaitSettings& s = settings_;
  // The commanded base path from the anchor (constant command: straight line or arc).
  const double tau = t - anchor_t_, w = s.yaw_rate;
  const double yaw = anchor_yaw_ + w * tau;
  const Eigen::Vector2d base = anchor_p_ + arcDisplacement(anchor_yaw_, w, s.velocity, tau);
  const double height = s.base_height > 0.0 ? s.base_height : nominal_height_;
  // Triangle corners at 90, 210, 330 degrees in the (lateral, vertical) plane, visited in that
  // order at constant speed along the edges, one lap per spiral_period.
  const double r = s.spiral_radius;
  double u = wrap01(t / s.spiral_period) * 3.0;
  const int edge = std::min(2, static_cast<int>(u));
  u -= edge;
  auto corner = [&](int i) {
    const double ang = kPi / 2 + i * 2 * kPi / 3;
    return Eigen::Vector2d(r * std::cos(ang), r * std::sin(ang));
  };
  const Eigen::Vector2d p = corner(edge) + u * (corner((edge + 1) % 3) - corner(edge));
  const Eigen::Vector3d off = ee_offset_.col(e);
  Eigen::Vector3d out;
  out.head<2>() = base + yawRotation(yaw) * (off.head<2>() + Eigen::Vector2d(0.0, p[0]));
  out[2] = height + off[2] + p[1];
  return out;
}

void ReferenceGenerator::setEndEffectorTarget(bool active, const Eigen::Vector3d& target) {
  if (active && !target.allFinite()) throw std::invalid_argument("end-effector target is not finite");
  user_target_ = active;
  user_target_position_ = target;
}

void ReferenceGenerator::setCommand(const Eigen::Vector2d& velocity, double yaw_rate, double base_height,
                                    const std::string& gait) {
  GaitSettings next = settings_;
  next.velocity = velocity;
  next.yaw_rate = yaw_rate;
  next.base_height = base_height;
  if (!gait.empty()) next.gait = gait;
  next.source = "user command";
  try {
    validateGaitSettings(next);
  } catch (const ConfigError& e) {
    throw std::invalid_argument(e.what());
  }
  std::vector<double> offsets;
  for (const auto& c : robot_.contacts) offsets.push_back(phaseOffset(next.gait, c.name));
  settings_ = next;
  offsets_ = offsets;
}

void ReferenceGenerator::setManeuver(ManeuverSettings maneuver) {
  maneuver_.emplace(robot_, model_, std::move(maneuver));
  if (anchored_) maneuver_->start(anchor_p_, anchor_yaw_);
}

void ReferenceGenerator::fill(double t, const Eigen::VectorXd& q, ocp::Reference& ref) {
  if (ref.nodes != N_ || ref.base_position.cols() != N_ + 1) ref = base_;
  if (!anchored_) {
    anchored_ = true;
    anchor_t_ = t;
    anchor_p_ = q.head<2>();
    anchor_yaw_ = yawOf(q.segment<4>(3));
    if (maneuver_) maneuver_->start(anchor_p_, anchor_yaw_);
  }
  if (maneuver_) {
    maneuver_->fill(t - anchor_t_, dt_, q.head<2>(), ref);
    return;
  }
  const GaitSettings& s = settings_;
  const double yaw0 = yawOf(q.segment<4>(3));
  const Eigen::Vector2d p0 = q.head<2>();
  const double height = s.base_height > 0.0 ? s.base_height : nominal_height_;
  const double w = s.yaw_rate;
  // Base pose tau seconds from now (constant command): yaw0 + w tau, and the position integrated
  // exactly along the arc.
  auto yawAt = [&](double tau) { return yaw0 + w * tau; };
  auto positionAt = [&](double tau) -> Eigen::Vector2d { return p0 + arcDisplacement(yaw0, w, s.velocity, tau); };
  const double frequency = stepFrequency(), period = 1.0 / frequency, step_height = stepHeight();
  const double duty = s.duty();
  const double t_stance = duty * period, t_swing = (1.0 - duty) * period;
  for (int k = 0; k <= N_; ++k) {
    const double tau = k * dt_;
    const double yaw = yawAt(tau);
    ref.base_position.col(k).head<2>() = positionAt(tau);
    ref.base_position(2, k) = height;
    ref.base_orientation.col(k) = Eigen::Vector4d(std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2));
    ref.base_twist.col(k) << s.velocity[0], s.velocity[1], 0.0, 0.0, 0.0, w;
    for (std::size_t e = 0; e < ref.end_effector_position.size(); ++e) {
      ref.end_effector_active[e] = endEffectorTaskActive();
      if (endEffectorTaskActive()) ref.end_effector_position[e].col(k) = endEffectorTarget(static_cast<int>(e), t + tau);
    }
    for (std::size_t c = 0; c < offsets_.size(); ++c) {
      const auto ci = static_cast<Eigen::Index>(c);
      Eigen::Matrix3Xd& foot = ref.foot_position[c];
      const double phase = wrap01((t + tau) * frequency + offsets_[c]);
      const bool stance = s.gait == "stand" || phase < duty;
      ref.stance(ci, k) = stance;
      // Where the foot sits under the hip at time u from now, shifted by d of the stride.
      auto footAt = [&](double u, double d) -> Eigen::Vector2d {
        const Eigen::Matrix2d R = yawRotation(yawAt(u));
        return positionAt(u) + R * (foot_offset_.col(ci).head<2>() + d * s.velocity * t_stance);
      };
      if (stance) {
        foot.col(k).head<2>() = footAt(tau, 0.0);
        foot(2, k) = foot_offset_(2, ci);
        continue;
      }
      const double sw = (phase - duty) / (1.0 - duty);  // swing progress in [0, 1)
      const double lift = tau - sw * t_swing, land = lift + t_swing;
      const Eigen::Vector2d from = footAt(lift, -0.5), to = footAt(land, 0.5);
      const double smooth = sw * sw * (3.0 - 2.0 * sw);
      foot.col(k).head<2>() = from + smooth * (to - from);
      const double bump = std::sin(kPi * sw);
      foot(2, k) = foot_offset_(2, ci) + step_height * bump * bump;
    }
  }
}

}  // namespace splitmpc::gait
