#include "teleop/command.hpp"

#include <algorithm>
#include <cmath>

#include <yaml-cpp/yaml.h>

#include "model/config_error.hpp"
#include "model/model.hpp"
#include "model/yaml_util.hpp"
#include "ocp/reference.hpp"

namespace splitmpc::teleop {

void validateTeleopSettings(const TeleopSettings& s) {
  auto positive = [&](const char* key, double v, const char* unit) {
    if (!(v > 0.0 && std::isfinite(v)))
      throw ConfigError(s.source + ": " + key + ": " + formatNumber(v) + " (expected " + unit + " > 0)");
  };
  positive("velocity_step", s.velocity_step, "m/s");
  positive("yaw_rate_step", s.yaw_rate_step, "rad/s");
  positive("height_step", s.height_step, "m");
  positive("ee_step", s.ee_step, "m");
  positive("publish_rate", s.publish_rate, "Hz");
  positive("refresh_rate", s.refresh_rate, "Hz");
  if (!(s.ee_reach >= 0.0 && std::isfinite(s.ee_reach)))
    throw ConfigError(s.source + ": ee_reach: " + formatNumber(s.ee_reach) + " (expected m >= 0)");
}

TeleopSettings loadTeleopSettings(const std::string& path) {
  const YAML::Node root = model::yaml::loadSettingsFile(
      path, "a teleop settings YAML",
      {"velocity_step", "yaw_rate_step", "height_step", "ee_step", "ee_reach", "publish_rate", "refresh_rate"});
  TeleopSettings s;
  s.source = path;
  if (root.IsNull()) return s;
  using namespace model::yaml;
  auto read = [&](const char* key, double& v) {
    if (root[key]) v = number(path, root[key], key);
  };
  read("velocity_step", s.velocity_step);
  read("yaw_rate_step", s.yaw_rate_step);
  read("height_step", s.height_step);
  read("ee_step", s.ee_step);
  read("ee_reach", s.ee_reach);
  read("publish_rate", s.publish_rate);
  read("refresh_rate", s.refresh_rate);
  validateTeleopSettings(s);
  return s;
}

std::string defaultTeleopSettingsPath() { return std::string(SPLITMPC_TELEOP_CONFIG_DIR) + "/teleop.yaml"; }

RobotNominal robotNominal(const model::RobotDescription& robot) {
  const ocp::Reference r = ocp::standingReference(robot, model::buildModel(robot), 1);
  RobotNominal n;
  n.base_height = r.base_position(2, 0);
  if (!r.end_effector_position.empty()) n.ee_offset = r.end_effector_position[0].col(0) - r.base_position.col(0);
  return n;
}

OperatorCommand::OperatorCommand(const gait::GaitSettings& gait, const TeleopSettings& settings,
                                 double nominal_height, const Eigen::Vector3d& ee_offset)
    : limits_(gait),
      settings_(settings),
      nominal_height_(nominal_height),
      ee_nominal_(ee_offset),
      ee_offset_(ee_offset),
      velocity_(gait.velocity),
      yaw_rate_(gait.yaw_rate),
      height_(gait.base_height > 0.0 ? gait.base_height : nominal_height),
      gait_(gait.gait) {
  gait::validateGaitSettings(limits_);
  validateTeleopSettings(settings_);
}

double OperatorCommand::step(double value, double direction, double size, double lo, double hi, const char* what) {
  // On the grid of the step (so that steps up and down return to 0 exactly), then within the limits.
  const double next = std::round(value / size + direction) * size;
  const double out = std::clamp(next, lo, hi);
  if (out != next) note_ = std::string(what) + " at its limit " + formatNumber(out);
  return out;
}

bool OperatorCommand::apply(Key key) {
  note_.clear();
  const Eigen::Vector2d v0 = velocity_;
  const double w0 = yaw_rate_, h0 = height_;
  const std::string g0 = gait_;
  const bool a0 = ee_active_;
  const Eigen::Vector3d e0 = ee_offset_;
  const TeleopSettings& s = settings_;
  const double vx = limits_.max_velocity[0], vy = limits_.max_velocity[1], wz = limits_.max_yaw_rate;
  // A height of 0 in the message means nominal: the lowest height the keys reach is one step.
  const double h_lo = std::max(limits_.min_base_height, s.height_step), h_hi = limits_.max_base_height;
  auto arm = [&](int axis, double direction) {
    if (!hasEndEffector()) {
      note_ = "this robot has no end-effector";
    } else if (!ee_active_) {
      note_ = "the end-effector target is off (e turns it on)";
    } else {
      const double c = ee_nominal_[axis];
      ee_offset_[axis] = c + step(ee_offset_[axis] - c, direction, s.ee_step, -s.ee_reach, s.ee_reach,
                                  "end-effector offset");
    }
  };
  switch (key) {
    case Key::kForward: velocity_[0] = step(velocity_[0], 1, s.velocity_step, -vx, vx, "forward velocity"); break;
    case Key::kBackward: velocity_[0] = step(velocity_[0], -1, s.velocity_step, -vx, vx, "forward velocity"); break;
    case Key::kLeft: velocity_[1] = step(velocity_[1], 1, s.velocity_step, -vy, vy, "lateral velocity"); break;
    case Key::kRight: velocity_[1] = step(velocity_[1], -1, s.velocity_step, -vy, vy, "lateral velocity"); break;
    case Key::kTurnLeft: yaw_rate_ = step(yaw_rate_, 1, s.yaw_rate_step, -wz, wz, "yaw rate"); break;
    case Key::kTurnRight: yaw_rate_ = step(yaw_rate_, -1, s.yaw_rate_step, -wz, wz, "yaw rate"); break;
    case Key::kStop:
      velocity_.setZero();
      yaw_rate_ = 0.0;
      break;
    case Key::kTrot: gait_ = "trot"; break;
    case Key::kPace: gait_ = "pace"; break;
    case Key::kCrawl: gait_ = "crawl"; break;
    case Key::kStand: gait_ = "stand"; break;
    case Key::kHigher: height_ = step(height_, 1, s.height_step, h_lo, h_hi, "base height"); break;
    case Key::kLower: height_ = step(height_, -1, s.height_step, h_lo, h_hi, "base height"); break;
    case Key::kArmToggle:
      if (hasEndEffector()) ee_active_ = !ee_active_;
      else note_ = "this robot has no end-effector";
      break;
    case Key::kArmForward: arm(0, 1); break;
    case Key::kArmBack: arm(0, -1); break;
    case Key::kArmLeft: arm(1, 1); break;
    case Key::kArmRight: arm(1, -1); break;
    case Key::kArmUp: arm(2, 1); break;
    case Key::kArmDown: arm(2, -1); break;
    case Key::kQuit:
    case Key::kNone: break;
  }
  return velocity_ != v0 || yaw_rate_ != w0 || height_ != h0 || gait_ != g0 || ee_active_ != a0 ||
         (ee_active_ && ee_offset_ != e0);
}

double OperatorCommand::baseHeight() const {
  // The nominal height travels as 0 (within a tenth of a step: the grid's rounding).
  return std::abs(height_ - nominal_height_) < 0.1 * settings_.height_step ? 0.0 : height_;
}

lcmt_user_command OperatorCommand::message(int64_t utime, const BasePose* base) const {
  lcmt_user_command m;
  m.utime = utime;
  m.base_velocity[0] = velocity_[0];
  m.base_velocity[1] = velocity_[1];
  m.yaw_rate = yaw_rate_;
  m.base_height = baseHeight();
  m.gait = gait_;
  m.has_ee_target = ee_active_ && base != nullptr;
  m.ee_target[0] = m.ee_target[1] = m.ee_target[2] = 0.0;
  if (m.has_ee_target) {
    const double c = std::cos(base->yaw), s = std::sin(base->yaw);
    m.ee_target[0] = base->position[0] + c * ee_offset_[0] - s * ee_offset_[1];
    m.ee_target[1] = base->position[1] + s * ee_offset_[0] + c * ee_offset_[1];
    m.ee_target[2] = base->position[2] + ee_offset_[2];
    if (!(std::isfinite(m.ee_target[0]) && std::isfinite(m.ee_target[1]) && std::isfinite(m.ee_target[2]))) {
      m.has_ee_target = false;  // a measured pose that is not finite places no target
      m.ee_target[0] = m.ee_target[1] = m.ee_target[2] = 0.0;
    }
  }
  return m;
}

}  // namespace splitmpc::teleop
