#include "simulator/simulator.hpp"

#include <sys/select.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>

#include <Eigen/Geometry>

#include "lcmtypes/decode_checked.hpp"
#include "model/config_error.hpp"

namespace splitmpc::simulator {
namespace {

constexpr std::size_t kPublishRing = 4096;  // states remembered for late-command accounting
constexpr double kRepublishPeriod = 0.5;    // s of wall time between repeats of an unanswered lockstep state

// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the working directory; route the
// text to stderr instead (the warning counters in mjData are checked after every step).
void warningToStderr(const char* msg) { std::fprintf(stderr, "MuJoCo warning: %s\n", msg); }

MjcfOptions mjcfOptionsFrom(const SimulatorConfig& c) {
  MjcfOptions o;
  o.timestep = c.timestep();
  o.gravity_z = c.gravity_z;
  o.friction = c.friction;
  o.joint_damping = c.joint_damping;
  o.joint_armature = c.joint_armature;
  o.ctrl_limited = c.torque_clipping;
  o.trunk_contact = c.trunk_contact;
  o.contact_timeconst = std::max(0.005, 2.0 * c.timestep());
  return o;
}

bool allFinite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

}  // namespace

int RunResult::exitCode() const {
  switch (reason) {
    case StopReason::CommandTimeout: return 2;
    case StopReason::Unstable: return 3;
    default: return 0;
  }
}

Eigen::Vector3d quaternionToRpy(double w, double x, double y, double z) {
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return {roll, pitch, yaw};
}

double Simulator::maxPushForce() const {
  if (robot_.push_max_force) return *robot_.push_max_force;
  return config_.push.max_force_per_mass * mj_getTotalmass(model_.get());
}

Simulator::Simulator(const model::RobotDescription& robot, const SimulatorConfig& config, lcm::LCM& lcm,
                     std::ostream* log)
    : robot_(robot), config_(config), lcm_(lcm), log_(log), rng_(config.seed) {
  validateSimulatorConfig(config_, "simulator config");
  if (!lcm_.good()) throw ConfigError("lcm_url: '" + config_.lcm_url + "': LCM could not be initialised");
  mju_user_warning = warningToStderr;
  model_ = loadMujocoModel(robot_, mjcfOptionsFrom(config_));
  data_ = MjDataPtr(mj_makeData(model_.get()));
  map_ = mapMujocoModel(*model_, robot_);
  nj_ = robot_.nj();
  geom_to_contact_.assign(static_cast<std::size_t>(model_->ngeom), -1);
  for (std::size_t c = 0; c < map_.contact_geom.size(); ++c)
    geom_to_contact_[static_cast<std::size_t>(map_.contact_geom[c])] = static_cast<int>(c);

  tau_applied_.setZero(nj_);
  effort_.setZero(nj_);
  for (int i = 0; i < nj_; ++i) effort_[i] = robot_.limits[static_cast<std::size_t>(i)].effort;

  // Decode buffer sized for a well-formed command, so that decoding one does not allocate.
  for (lcmt_joint_command* c : {&cmd_msg_, &active_cmd_}) {
    c->num_joints = nj_;
    c->state_seq = -1;
    for (auto* v : {&c->tau_ff, &c->q_des, &c->v_des, &c->kp, &c->kd}) v->assign(static_cast<std::size_t>(nj_), 0.0);
  }

  state_msg_.nq = robot_.nq();
  state_msg_.nv = robot_.nv();
  state_msg_.q.assign(static_cast<std::size_t>(robot_.nq()), 0.0);
  state_msg_.v.assign(static_cast<std::size_t>(robot_.nv()), 0.0);
  state_msg_.num_joints = nj_;
  state_msg_.joint_torque.assign(static_cast<std::size_t>(nj_), 0.0);
  state_msg_.num_contacts = static_cast<int>(robot_.contacts.size());
  state_msg_.contact.assign(robot_.contacts.size(), false);
  state_msg_.contact_force_z.assign(robot_.contacts.size(), 0.0);
  state_buffer_.resize(static_cast<std::size_t>(state_msg_.getEncodedSize()));

  publish_wall_.assign(kPublishRing, 0.0);
  publish_seq_.assign(kPublishRing, -1);
  pushes_.reserve(1024);
  warnings_seen_.assign(mjNWARNING, 0);

  subscription_ = lcm_.subscribe(config_.command_channel, &Simulator::onCommand, this);
  reset();
}

Simulator::~Simulator() {
  if (subscription_) lcm_.unsubscribe(subscription_);
}

void Simulator::reset() {
  const int key = mj_name2id(model_.get(), mjOBJ_KEY, "nominal");
  mj_resetDataKeyframe(model_.get(), data_.get(), key);
  if (config_.initial_base_height >= 0.0) data_->qpos[map_.base_qpos_adr + 2] = config_.initial_base_height;
  mj_forward(model_.get(), data_.get());
  for (int i = 0; i < mjNWARNING; ++i) warnings_seen_[static_cast<std::size_t>(i)] = data_->warning[i].number;
  next_push_time_ = config_.push.start;
  push_steps_left_ = 0;
  push_force_.setZero();
  next_hook_time_ = 0.0;
}

double Simulator::simTime() const { return data_->time; }

void Simulator::setFrameHook(std::function<bool(const mjModel&, mjData&)> hook, double period) {
  hook_ = std::move(hook);
  hook_period_ = period;
  next_hook_time_ = data_->time;
}

double Simulator::wallNow() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void Simulator::logLine(const char* text) {
  if (log_) *log_ << text << '\n' << std::flush;
}

bool Simulator::refuse(const char* reason) {
  ++stats_.commands_refused;
  stats_.last_refusal = reason;
  if (stats_.commands_refused <= 10 || stats_.commands_refused % 1000 == 0) {
    char line[256];
    std::snprintf(line, sizeof line, "refused command #%lld at t=%.3f s: %s (previous command kept)",
                  static_cast<long long>(stats_.commands_refused), data_->time, reason);
    logLine(line);
  }
  return false;
}

void Simulator::onCommand(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  ++stats_.commands_received;
  if (lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), cmd_msg_) < 0) {
    refuse("undecodable lcmt_joint_command");
    return;
  }
  const lcmt_joint_command& c = cmd_msg_;
  if (c.num_joints != nj_) {
    refuse("wrong joint count (num_joints differs from the robot's joints)");
    return;
  }
  if (!allFinite(c.tau_ff) || !allFinite(c.q_des) || !allFinite(c.v_des) || !allFinite(c.kp) || !allFinite(c.kd)) {
    refuse("NaN or Inf in tau_ff/q_des/v_des/kp/kd");
    return;
  }
  for (int i = 0; i < nj_; ++i) {
    if (c.kp[static_cast<std::size_t>(i)] < 0.0 || c.kd[static_cast<std::size_t>(i)] < 0.0) {
      refuse("negative kp or kd");
      return;
    }
  }
  // Element-wise copies into the preallocated active command (no allocation).
  active_cmd_.utime = c.utime;
  active_cmd_.mpc_tick = c.mpc_tick;
  active_cmd_.state_seq = c.state_seq;
  std::copy(c.tau_ff.begin(), c.tau_ff.end(), active_cmd_.tau_ff.begin());
  std::copy(c.q_des.begin(), c.q_des.end(), active_cmd_.q_des.begin());
  std::copy(c.v_des.begin(), c.v_des.end(), active_cmd_.v_des.begin());
  std::copy(c.kp.begin(), c.kp.end(), active_cmd_.kp.begin());
  std::copy(c.kd.begin(), c.kd.end(), active_cmd_.kd.begin());
  have_command_ = true;
  answered_seq_ = c.state_seq;
  ++stats_.commands_accepted;
  if (config_.clock == ClockMode::Realtime && c.state_seq >= 0) {
    const std::size_t slot = static_cast<std::size_t>(c.state_seq) % kPublishRing;
    if (publish_seq_[slot] == c.state_seq && wallNow() - publish_wall_[slot] > config_.control_period)
      ++stats_.commands_late;
  }
}

void Simulator::fillState() {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  // Contacts and their forces for the current state (the last mj_step computed them before
  // integrating); mj_forward is idempotent on the state.
  mj_forward(m, d);
  lcmt_robot_state& s = state_msg_;
  s.seq = next_seq_;
  s.sim_time = d->time;
  s.utime = static_cast<std::int64_t>(std::llround(d->time * 1e6));
  Eigen::Map<Eigen::VectorXd> q(s.q.data(), s.nq), v(s.v.data(), s.nv);
  map_.fromMujoco(d->qpos, d->qvel, q, v);
  const Eigen::Quaterniond quat(q[3], q[4], q[5], q[6]);
  const Eigen::Matrix3d R = quat.normalized().toRotationMatrix();
  const Eigen::Vector3d omega_world = R * v.segment<3>(3);
  const Eigen::Vector3d rpy = quaternionToRpy(q[3], q[4], q[5], q[6]);
  for (int k = 0; k < 3; ++k) {
    s.base_position[k] = q[k];
    s.base_rpy[k] = rpy[k];
    s.base_linear_velocity[k] = d->qvel[map_.base_dof_adr + k];
    s.base_angular_velocity[k] = omega_world[k];
  }
  for (int k = 0; k < 4; ++k) s.base_quaternion[k] = q[3 + k];
  for (int i = 0; i < nj_; ++i) s.joint_torque[static_cast<std::size_t>(i)] = tau_applied_[i];
  std::fill(s.contact.begin(), s.contact.end(), false);
  std::fill(s.contact_force_z.begin(), s.contact_force_z.end(), 0.0);
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& con = d->contact[i];
    const int c1 = geom_to_contact_[static_cast<std::size_t>(con.geom1)];
    const int c2 = geom_to_contact_[static_cast<std::size_t>(con.geom2)];
    if (c1 < 0 && c2 < 0) continue;
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    // World force on geom2 (the contact normal points from geom1 to geom2); rows of frame are axes.
    const double fz = f[0] * con.frame[2] + f[1] * con.frame[5] + f[2] * con.frame[8];
    if (c2 >= 0) {
      s.contact[static_cast<std::size_t>(c2)] = true;
      s.contact_force_z[static_cast<std::size_t>(c2)] += fz;
    }
    if (c1 >= 0) {
      s.contact[static_cast<std::size_t>(c1)] = true;
      s.contact_force_z[static_cast<std::size_t>(c1)] -= fz;
    }
  }
}

void Simulator::publishState() {
  fillState();
  state_msg_.encode(state_buffer_.data(), 0, static_cast<int>(state_buffer_.size()));
  const std::size_t slot = static_cast<std::size_t>(next_seq_) % kPublishRing;
  publish_seq_[slot] = next_seq_;
  publish_wall_[slot] = wallNow();
  lcm_.publish(config_.state_channel, state_buffer_.data(), static_cast<unsigned int>(state_buffer_.size()));
  ++next_seq_;
  ++stats_.states_published;
}

void Simulator::updatePush() {
  mjtNum* xfrc = data_->xfrc_applied + 6 * map_.base_body;
  if (push_steps_left_ > 0) {
    if (--push_steps_left_ == 0) {
      for (int k = 0; k < 3; ++k) xfrc[k] = 0.0;
    }
  }
  if (!config_.push.enabled || push_steps_left_ > 0 || data_->time + 0.5 * config_.timestep() < next_push_time_)
    return;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double magnitude = maxPushForce() * unit(rng_);
  Eigen::Vector3d dir;
  if (config_.push.horizontal) {
    const double angle = 2.0 * M_PI * unit(rng_);
    dir = Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
  } else {
    std::normal_distribution<double> normal(0.0, 1.0);
    do {
      dir = Eigen::Vector3d(normal(rng_), normal(rng_), normal(rng_));
    } while (dir.norm() < 1e-9);
    dir.normalize();
  }
  push_force_ = magnitude * dir;
  push_steps_left_ = config_.stepsPerPush();
  for (int k = 0; k < 3; ++k) xfrc[k] = push_force_[k];
  pushes_.push_back(PushRecord{data_->time, push_force_});
  next_push_time_ += config_.push.interval;
  char line[200];
  std::snprintf(line, sizeof line, "push %zu: t=%.3f s, F=(%.2f, %.2f, %.2f) N (|F|=%.2f N) for %.3f s",
                pushes_.size(), data_->time, push_force_.x(), push_force_.y(), push_force_.z(), magnitude,
                config_.push.duration);
  logLine(line);
}

bool Simulator::stepPhysics(RunResult& result) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  updatePush();
  for (int i = 0; i < nj_; ++i) {
    const auto u = static_cast<std::size_t>(i);
    double tau = 0.0;
    if (have_command_) {
      const double q = d->qpos[map_.joint_qpos_adr[u]];
      const double v = d->qvel[map_.joint_dof_adr[u]];
      const lcmt_joint_command& c = active_cmd_;
      tau = c.tau_ff[u] + c.kp[u] * (c.q_des[u] - q) + c.kd[u] * (c.v_des[u] - v);
    }
    if (config_.torque_clipping && std::abs(tau) > effort_[i]) {
      tau = std::copysign(effort_[i], tau);
      ++stats_.torque_clips;
    }
    tau_applied_[i] = tau;
    d->ctrl[map_.actuator_id[u]] = tau;
  }
  mj_step(m, d);
  ++stats_.physics_steps;
  updateFallStats();

  bool bad = false;
  for (int i = 0; i < mjNWARNING; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (d->warning[i].number > warnings_seen_[u]) {
      warnings_seen_[u] = d->warning[i].number;
      if (i == mjWARN_VGEOMFULL) continue;  // rendering only
      result.message = std::string("MuJoCo warning at t=") + formatNumber(d->time) + " s: " +
                       mju_warningText(i, d->warning[i].lastinfo);
      bad = true;
      break;
    }
  }
  if (!bad) {
    for (int k = 0; k < m->nq && !bad; ++k) bad = !std::isfinite(d->qpos[k]);
    for (int k = 0; k < m->nv && !bad; ++k) bad = !std::isfinite(d->qvel[k]);
    if (bad) result.message = "non-finite state at t=" + formatNumber(d->time) + " s";
  }
  if (bad) {
    result.reason = StopReason::Unstable;
    result.message += " (simulation unstable; the run ends here)";
    return false;
  }
  return true;
}

bool Simulator::waitAndHandle(double seconds) {
  const int fd = lcm_.getFileno();
  if (fd < 0) return lcm_.handleTimeout(static_cast<int>(std::ceil(std::max(0.0, seconds) * 1e3))) > 0;
  fd_set fds;
  FD_ZERO(&fds);
  FD_SET(fd, &fds);
  const double s = std::max(0.0, seconds);
  timeval tv;
  tv.tv_sec = static_cast<time_t>(s);
  tv.tv_usec = static_cast<suseconds_t>((s - static_cast<double>(tv.tv_sec)) * 1e6);
  const int r = select(fd + 1, &fds, nullptr, nullptr, &tv);
  if (r > 0 && FD_ISSET(fd, &fds)) {
    lcm_.handle();
    return true;
  }
  return false;
}

RunResult Simulator::run(double duration) {
  RunResult result;
  const double h = config_.timestep();
  const std::int64_t end_step =
      duration > 0.0 ? stats_.physics_steps + static_cast<std::int64_t>(std::llround(duration / h)) : -1;
  const int per_control = config_.stepsPerControl();
  const int per_publish = config_.stepsPerPublish();
  wall_start_ = wallNow();
  const double sim_start = data_->time;
  std::int64_t step_in_run = 0;

  auto finished = [&]() { return end_step >= 0 && stats_.physics_steps >= end_step; };
  auto hook = [&]() {
    if (!hook_ || data_->time + 0.5 * h < next_hook_time_) return true;
    next_hook_time_ += hook_period_;
    return hook_(*model_, *data_);
  };

  while (!finished()) {
    if (stop_.load()) {
      result.reason = StopReason::Interrupted;
      result.message = "interrupted";
      break;
    }
    if (config_.clock == ClockMode::Lockstep) {
      const std::int64_t seq = next_seq_;
      publishState();
      const double deadline = wallNow() + config_.lockstep_timeout;
      double republish = wallNow() + kRepublishPeriod;
      while (answered_seq_ != seq && !stop_.load()) {
        const double now = wallNow();
        const double left = deadline - now;
        if (left <= 0.0) break;
        // LCM does not queue for late subscribers: repeat the same state (same seq) while waiting,
        // so a controller started after the simulator still gets it.
        if (now >= republish) {
          lcm_.publish(config_.state_channel, state_buffer_.data(), static_cast<unsigned int>(state_buffer_.size()));
          ++stats_.states_republished;
          republish = now + kRepublishPeriod;
        }
        waitAndHandle(std::min({left, republish - now, 0.1}));
      }
      if (stop_.load()) continue;
      if (answered_seq_ != seq) {
        result.reason = StopReason::CommandTimeout;
        result.message = "no command answering state seq " + std::to_string(seq) + " within " +
                         formatNumber(config_.lockstep_timeout) + " s (lockstep_timeout) at t=" +
                         formatNumber(data_->time) + " s (is the controller running on the same LCM URL?)";
        break;
      }
      bool ok = true;
      for (int k = 0; k < per_control && !finished(); ++k) {
        if (!stepPhysics(result)) {
          ok = false;
          break;
        }
        if (!hook()) {
          result.reason = StopReason::HookStopped;
          result.message = "viewer closed";
          ok = false;
          break;
        }
      }
      if (!ok) break;
    } else {
      if (step_in_run % per_publish == 0) publishState();
      // Pace: sim time since the start of the run must not run ahead of the wall clock.
      const double target = wall_start_ + (data_->time + h - sim_start);
      while (waitAndHandle(0.0)) {
      }
      for (double now = wallNow(); now < target; now = wallNow()) waitAndHandle(target - now);
      if (!stepPhysics(result)) break;
      if (!hook()) {
        result.reason = StopReason::HookStopped;
        result.message = "viewer closed";
        break;
      }
      ++step_in_run;
    }
  }
  last_result_ = result;
  return result;
}

void Simulator::updateFallStats() {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  const double* q = d->qpos + map_.base_qpos_adr;
  const double h = q[2];
  const Eigen::Vector3d rpy = quaternionToRpy(q[3], q[4], q[5], q[6]);
  const double tilt = std::max(std::abs(rpy[0]), std::abs(rpy[1]));
  if (stats_.physics_steps == 1) {
    stats_.min_base_height = stats_.max_base_height = h;
    stats_.start_x = q[0];
    stats_.start_y = q[1];
  }
  stats_.end_x = q[0];
  stats_.end_y = q[1];
  stats_.min_base_height = std::min(stats_.min_base_height, h);
  stats_.max_base_height = std::max(stats_.max_base_height, h);
  stats_.max_tilt = std::max(stats_.max_tilt, tilt);
  // rpy[1] is the rotation about the base y axis: nose-up is negative.
  stats_.max_pitch_up = std::max(stats_.max_pitch_up, -rpy[1]);
  if (config_.hold_pitch > 0.0) {
    if (-rpy[1] >= config_.hold_pitch && stats_.fall_time < 0.0) {
      if (stats_.pitch_hold_start < 0.0) stats_.pitch_hold_start = d->time;
      stats_.pitch_hold = std::max(stats_.pitch_hold, d->time - stats_.pitch_hold_start);
    } else {
      stats_.pitch_hold_start = -1.0;
    }
  }
  if (stats_.fall_time >= 0.0) return;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& con = d->contact[i];
    if (m->geom_bodyid[con.geom1] == map_.base_body || m->geom_bodyid[con.geom2] == map_.base_body) {
      stats_.fall_time = d->time;
      stats_.fall_cause = "trunk touched the floor";
      return;
    }
  }
  if (tilt > config_.fall_tilt) {
    stats_.fall_time = d->time;
    stats_.fall_cause = std::abs(rpy[0]) > config_.fall_tilt ? "roll beyond fall_tilt" : "pitch beyond fall_tilt";
  }
}

const char* toString(StopReason reason) {
  switch (reason) {
    case StopReason::Completed: return "completed";
    case StopReason::Interrupted: return "interrupted";
    case StopReason::CommandTimeout: return "command timeout";
    case StopReason::Unstable: return "unstable simulation";
    case StopReason::HookStopped: return "viewer closed";
  }
  return "?";
}

std::string Simulator::summary() const {
  char buf[1024];
  const char* ended = toString(last_result_.reason);
  const double wall = wallNow() - wall_start_;
  std::snprintf(buf, sizeof buf,
                "splitmpc_simulator summary: robot %s, %s clock; simulated %.3f s in %lld physics steps of %.4g s "
                "(%.2f s wall, %.2fx real time); published %lld states; received %lld commands "
                "(%lld accepted, %lld refused, %lld late); %lld joint-torque clips; %zu pushes "
                "(up to %.1f N for %.3f s, seed %llu); ended: %s.",
                robot_.name.c_str(), config_.clock == ClockMode::Lockstep ? "lockstep" : "realtime", data_->time,
                static_cast<long long>(stats_.physics_steps), config_.timestep(), wall,
                wall > 0.0 ? data_->time / wall : 0.0, static_cast<long long>(stats_.states_published),
                static_cast<long long>(stats_.commands_received), static_cast<long long>(stats_.commands_accepted),
                static_cast<long long>(stats_.commands_refused), static_cast<long long>(stats_.commands_late),
                static_cast<long long>(stats_.torque_clips), pushes_.size(),
                config_.push.enabled ? maxPushForce() : 0.0, config_.push.duration,
                static_cast<unsigned long long>(config_.seed), ended);
  std::string out = buf;
  if (!last_result_.message.empty() && last_result_.reason != StopReason::Completed)
    out += " " + last_result_.message + ".";
  if (stats_.commands_refused > 0) out += " Last refusal: " + stats_.last_refusal + ".";
  char falls[256];
  const double dx = stats_.end_x - stats_.start_x, dy = stats_.end_y - stats_.start_y;
  std::snprintf(falls, sizeof falls,
                " Base moved (%.3f, %.3f) m, mean velocity %.3f m/s (x, world); height %.3f..%.3f m, max |roll|,|pitch| "
                "%.3f rad, nose-up %.3f rad; ",
                dx, dy, data_->time > 0.0 ? dx / data_->time : 0.0, stats_.min_base_height, stats_.max_base_height,
                stats_.max_tilt, stats_.max_pitch_up);
  out += falls;
  if (config_.hold_pitch > 0.0)
    out += "held at least " + formatNumber(config_.hold_pitch) + " rad nose-up for " + formatNumber(stats_.pitch_hold) + " s; ";
  out += stats_.fall_time < 0.0 ? std::string("fell: no.")
                                 : std::string("fell: yes, ") + stats_.fall_cause + " at t=" + formatNumber(stats_.fall_time) + " s.";
  return out;
}

std::string Simulator::summaryJson() const {
  const double t = data_->time;
  const double dx = stats_.end_x - stats_.start_x, dy = stats_.end_y - stats_.start_y;
  const char* ended = toString(last_result_.reason);
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "{\n  \"robot\": \"%s\",\n  \"sim_time_s\": %.6g,\n  \"fell\": %s,\n  \"fall_time_s\": %s,\n"
                "  \"fall_cause\": %s,\n  \"displacement_m\": [%.6g, %.6g],\n  \"mean_velocity\": %.6g,\n"
                "  \"min_base_height_m\": %.6g,\n  \"max_base_height_m\": %.6g,\n  \"max_tilt_rad\": %.6g,\n"
                "  \"max_pitch_up_rad\": %.6g,\n  \"pitch_hold_s\": %s,\n"
                "  \"states_published\": %lld,\n  \"commands_accepted\": %lld,\n  \"commands_refused\": %lld,\n"
                "  \"commands_late\": %lld,\n  \"torque_clips\": %lld,\n  \"pushes\": %zu,\n  \"push_max_force_n\": %.6g,\n"
                "  \"ended\": \"%s\"\n}\n",
                robot_.name.c_str(), t, stats_.fall_time >= 0.0 ? "true" : "false",
                stats_.fall_time >= 0.0 ? std::to_string(stats_.fall_time).c_str() : "null",
                stats_.fall_time >= 0.0 ? ("\"" + std::string(stats_.fall_cause) + "\"").c_str() : "null", dx, dy,
                t > 0.0 ? dx / t : 0.0, stats_.min_base_height, stats_.max_base_height, stats_.max_tilt,
                stats_.max_pitch_up, config_.hold_pitch > 0.0 ? formatNumber(stats_.pitch_hold).c_str() : "null",
                static_cast<long long>(stats_.states_published), static_cast<long long>(stats_.commands_accepted),
                static_cast<long long>(stats_.commands_refused), static_cast<long long>(stats_.commands_late),
                static_cast<long long>(stats_.torque_clips), pushes_.size(), config_.push.enabled ? maxPushForce() : 0.0,
                ended);
  return buf;
}

}  // namespace splitmpc::simulator
