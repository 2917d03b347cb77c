#include "coordinator/mpc_controller.hpp"

#include <chrono>
#include <cmath>
#include <ostream>

#include "model/kinematics.hpp"

namespace splitmpc::coordinator {

MpcController::MpcController(admm::AdmmDriver& driver, const model::RobotDescription& robot, MpcSettings settings)
    : driver_(driver),
      robot_(robot),
      settings_(std::move(settings)),
      generator_(robot_, driver_.problem(0).model, driver_.problem(0).layout.N, driver_.problem(0).settings.dt,
                 settings_.gait),
      fk_(driver_.problem(0).model) {
  if (settings_.maneuver) generator_.setManeuver(*settings_.maneuver);
  const model::Model& md = driver_.problem(0).model;
  const auto nj = static_cast<std::size_t>(md.nj);
  q_ = Eigen::VectorXd::Zero(md.nq);
  v_ = Eigen::VectorXd::Zero(md.nv);
  command_.utime = 0;
  command_.mpc_tick = -1;
  command_.state_seq = -1;
  command_.num_joints = md.nj;
  command_.tau_ff.assign(nj, 0.0);
  command_.q_des.assign(nj, 0.0);
  command_.v_des.assign(nj, 0.0);
  jointGains(robot_, settings_.kp, settings_.kd, settings_.physics_dt, mpc_kp_, mpc_kd_);
  jointGains(robot_, settings_.stand_kp, settings_.stand_kd, settings_.physics_dt, stand_kp_, stand_kd_);
  command_.kp = mpc_kp_;
  command_.kd = mpc_kd_;
  fresh_.assign(static_cast<std::size_t>(driver_.size()), true);
  age_.assign(static_cast<std::size_t>(driver_.size()), 0);
  const auto S = static_cast<std::size_t>(driver_.size());
  telemetry_.mode = settings_.mode;
  telemetry_.num_subsystems = driver_.size();
  telemetry_.subsystem_name.resize(S);
  for (int i = 0; i < driver_.size(); ++i) telemetry_.subsystem_name[static_cast<std::size_t>(i)] = driver_.problem(i).subsystem.name;
  telemetry_.solve_time_ms.assign(S, 0.0);
  telemetry_.ipopt_status.assign(S, 0);
  telemetry_.ipopt_iterations.assign(S, 0);
  telemetry_.admm_iterations = 0;
  telemetry_.deadline_misses = 0;
  telemetry_.cycle_wall_ms = 0.0;
  cycle_s_.reserve(1 << 17);  // 43 min at 50 Hz before the records reallocate
  residual_.reserve(1 << 17);
}

const ocp::Reference& MpcController::referenceAt(double t, const Eigen::VectorXd& q) {
  generator_.fill(t, q, ref_);
  return ref_;
}

void MpcController::start(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t) {
  const ocp::Reference& ref = referenceAt(t, q);
  driver_.initialize(q, v, ref);
  std::vector<admm::IterationRecord> run = driver_.run(q, v, ref);
  auto anyRejected = [](const admm::IterationRecord& r) {
    for (const auto& s : r.solves)
      if (!s.accepted) return true;
    return false;
  };
  auto countRejected = [this](const std::vector<admm::IterationRecord>& records) {
    for (const auto& r : records)
      for (const auto& s : r.solves) rejected_ += s.accepted ? 0 : 1;
  };
  // The first ADMM iteration adds the consensus to the cold solves; from a fast command's cold
  // plans the capped local solves may stay above their acceptance bound, and a rejected solve
  // leaves its iterate (and so the next iteration's problem) as it was. Then the start-up runs
  // again with local solves to convergence (settings.cold_max_iter): slower, once.
  startup_converged_ = run.empty() || anyRejected(run.back());
  if (startup_converged_) {
    countRejected(run);
    driver_.initialize(q, v, ref);
    run = driver_.run(q, v, ref, driver_.problem(0).settings.cold_max_iter);
  }
  countRejected(run);
  startup_iterations_ = static_cast<int>(run.size());
  startup_residual_ = run.empty() ? 0.0 : run.back().residuals.primal;
  started_ = true;
  t_last_ = t;
}

StateCheck MpcController::answer(const lcmt_robot_state& state, int64_t now_us, std::string* why) {
  const StateCheck check = checkState(robot_, state, why);
  if (check != StateCheck::kOk) return check;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < q_.size(); ++i) q_[i] = state.q[static_cast<std::size_t>(i)];
  for (int i = 0; i < v_.size(); ++i) v_[i] = state.v[static_cast<std::size_t>(i)];
  const double dt = driver_.problem(0).settings.dt;
  const int S = driver_.size();
  for (int i = 0; i < S; ++i) {
    telemetry_.solve_time_ms[static_cast<std::size_t>(i)] = 0.0;
    telemetry_.ipopt_iterations[static_cast<std::size_t>(i)] = 0;
  }
  telemetry_.residual_norm.clear();
  for (auto&& f : fresh_) f = false;
  auto account = [this, S](const admm::IterationRecord& r) {
    for (int i = 0; i < S; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (r.solves[ui].accepted) fresh_[ui] = true;
      telemetry_.solve_time_ms[ui] += 1e3 * r.solves[ui].solve_seconds;
      telemetry_.ipopt_iterations[ui] += r.solves[ui].iterations;
      telemetry_.ipopt_status[ui] = static_cast<int32_t>(r.solves[ui].status);
      rejected_ += r.solves[ui].accepted ? 0 : 1;
    }
    telemetry_.residual_norm.push_back(r.residuals.primal);
  };
  if (!started_) start(q_, v_, state.sim_time);
  const int shifts = std::max(0, static_cast<int>(std::lround((state.sim_time - t_last_) / dt)));
  const int N = driver_.problem(0).layout.N;
  try {
    // The references of the nodes that enter the horizon follow the gait from the measured base.
    const double t_from = t_last_;
    t_last_ += shifts * dt;
    for (int s = 1; s <= std::min(shifts, N); ++s) driver_.shift(referenceAt(t_from + s * dt, q_));
    const ocp::Reference& ref = referenceAt(state.sim_time, q_);
    for (int n = 0; n < settings_.admm_iterations; ++n) account(driver_.iterate(q_, v_, ref));
  } catch (const admm::TransportError& e) {
    // A solver process failed (died, hung, detached): replace it, solve its subsystem cold from
    // this state, and command this cycle from the plans there are (fallback below).
    if (e.subsystem < 0 || !recover_) throw;
    last_failure_ = e.what();
    for (std::size_t i = 0; i < driver_.lastSolves().size() && i < fresh_.size(); ++i)
      if (driver_.lastSolves()[i].accepted) fresh_[i] = true;  // the others' solves of that iteration
    recover_(e.subsystem);
    ++restarts_;
    const ocp::SolveResult r = driver_.restartSubsystem(e.subsystem, q_, v_, referenceAt(state.sim_time, q_));
    rejected_ += r.accepted ? 0 : 1;
    fresh_[static_cast<std::size_t>(e.subsystem)] = r.accepted;  // a cold plan from this very state
  }
  // End-effector tracking error of the measured state against the world target.
  if (generator_.endEffectorTaskActive()) {
    const model::Model& mdl = driver_.problem(0).model;
    model::forwardKinematics(mdl, fk_, q_);
    for (std::size_t e = 0; e < mdl.end_effector_frames.size(); ++e) {
      const Eigen::Vector3d p = model::updateFramePlacement(mdl, fk_, mdl.end_effector_frames[e]).p;
      ee_sq_sum_ += (p - generator_.endEffectorTarget(static_cast<int>(e), state.sim_time)).squaredNorm();
      ++ee_samples_;
    }
  }
  // Command: node-0 torques and a PD around node 1 of each subsystem's plan. A subsystem whose
  // solves were all rejected this cycle keeps its last accepted plan, read `age` nodes later (the
  // time elapsed since that plan's node 0): the shifted previous plan. Too old a plan, or too many
  // failed cycles in a row, and the robot goes to the safe stand (PD on the nominal posture) until
  // every subsystem has a fresh plan again.
  bool all_fresh = true;
  int oldest = 0;
  for (int i = 0; i < S; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    age_[ui] = fresh_[ui] ? 0 : age_[ui] + shifts;
    all_fresh = all_fresh && fresh_[ui];
    oldest = std::max(oldest, age_[ui]);
  }
  failed_cycles_ = all_fresh ? 0 : failed_cycles_ + 1;
  const bool safe = failed_cycles_ > settings_.max_failed_cycles || oldest + 1 > std::min(N, settings_.max_plan_age);
  if (!all_fresh) ++fallback_cycles_;
  if (safe) {
    ++safe_stand_cycles_;
    telemetry_.mode = "safe_stand";
    for (int j = 0; j < robot_.nj(); ++j) {
      const auto uj = static_cast<std::size_t>(j);
      command_.tau_ff[uj] = 0.0;
      command_.q_des[uj] = robot_.nominal_posture[j];
      command_.v_des[uj] = 0.0;
      command_.kp[uj] = stand_kp_[uj];
      command_.kd[uj] = stand_kd_[uj];
    }
  } else {
    telemetry_.mode = all_fresh ? settings_.mode : "fallback";
    for (int i = 0; i < S; ++i) {
      const ocp::OcpProblem& p = driver_.problem(i);
      const ocp::Layout& L = p.layout;
      const Eigen::VectorXd& x = driver_.plan(i);
      const int a = age_[static_cast<std::size_t>(i)];
      for (int k = 0; k < L.nj; ++k) {
        const auto uj = static_cast<std::size_t>(p.subsystem.joints[static_cast<std::size_t>(k)]);
        command_.tau_ff[uj] = x[L.tau(a, k)];
        command_.q_des[uj] = x[L.jointPosition(a + 1, k)];
        command_.v_des[uj] = x[L.jointVelocity(a + 1, k)];
        command_.kp[uj] = mpc_kp_[uj];
        command_.kd[uj] = mpc_kd_[uj];
      }
    }
  }
  ++tick_;
  command_.utime = now_us;
  command_.state_seq = state.seq;
  command_.mpc_tick = tick_;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  telemetry_.utime = now_us + static_cast<int64_t>(wall * 1e6);
  telemetry_.mpc_tick = tick_;
  telemetry_.state_seq = state.seq;
  telemetry_.admm_iterations = static_cast<int32_t>(telemetry_.residual_norm.size());
  telemetry_.cycle_wall_ms = 1e3 * wall;
  if (wall > settings_.period) ++telemetry_.deadline_misses;
  cycle_s_.push_back(wall);
  residual_.push_back(telemetry_.residual_norm.empty() ? 0.0 : telemetry_.residual_norm.back());
  if (rec_sim_time_.size() < rec_capacity_) {  // within the reserved capacity: no allocation
    rec_sim_time_.push_back(state.sim_time);
    rec_mode_.push_back(safe ? 2 : all_fresh ? 0 : 1);
    for (int i = 0; i < S; ++i) {
      rec_solve_s_.push_back(1e-3 * telemetry_.solve_time_ms[static_cast<std::size_t>(i)]);
      rec_iterations_.push_back(telemetry_.ipopt_iterations[static_cast<std::size_t>(i)]);
    }
    for (int j = 0; j < robot_.nj(); ++j) {
      rec_q_.push_back(q_[7 + j]);
      rec_v_.push_back(v_[6 + j]);
    }
    for (int d = 0; d < 7; ++d) rec_base_.push_back(q_[d]);
    for (int d = 0; d < 6; ++d) rec_base_.push_back(v_[d]);
  } else if (rec_capacity_ > 0) {
    ++unrecorded_;
  }
  return StateCheck::kOk;
}

bool MpcController::applyUserCommand(const lcmt_user_command& c, std::string* why) {
  if (settings_.maneuver) {  // the maneuver's references replace the command's for the whole run
    if (why) *why = "the maneuver '" + settings_.maneuver->name + "' is running (its references replace the command's)";
    return false;
  }
  try {
    const Eigen::Vector3d target(c.ee_target[0], c.ee_target[1], c.ee_target[2]);
    if (c.has_ee_target && !target.allFinite()) throw std::invalid_argument("ee_target is not finite");
    generator_.setCommand(Eigen::Vector2d(c.base_velocity[0], c.base_velocity[1]), c.yaw_rate, c.base_height, c.gait);
    generator_.setEndEffectorTarget(c.has_ee_target, target);
  } catch (const std::invalid_argument& e) {
    if (why) *why = e.what();
    return false;
  }
  return true;
}

void MpcController::recordCycles(std::size_t max_cycles) {
  const auto S = static_cast<std::size_t>(driver_.size()), nj = static_cast<std::size_t>(robot_.nj());
  rec_capacity_ = rec_sim_time_.size() + max_cycles;
  if (rec_sim_time_.empty()) rec_first_ = cycle_s_.size();
  rec_sim_time_.reserve(rec_capacity_);
  rec_mode_.reserve(rec_capacity_);
  rec_solve_s_.reserve(rec_capacity_ * S);
  rec_iterations_.reserve(rec_capacity_ * S);
  rec_q_.reserve(rec_capacity_ * nj);
  rec_v_.reserve(rec_capacity_ * nj);
  rec_base_.reserve(rec_capacity_ * kBaseColumns);
}

void MpcController::writeCycleCsv(std::ostream& os) const {
  const auto S = static_cast<std::size_t>(driver_.size());
  os << "cycle,sim_time_s,cycle_s,residual,mode";
  for (std::size_t i = 0; i < S; ++i) os << ",solve_s_" << driver_.problem(static_cast<int>(i)).subsystem.name;
  for (std::size_t i = 0; i < S; ++i) os << ",ipopt_iterations_" << driver_.problem(static_cast<int>(i)).subsystem.name;
  os << '\n';
  const char* modes[] = {settings_.mode.c_str(), "fallback", "safe_stand"};
  const auto precision = os.precision(9);
  for (std::size_t c = 0; c < rec_sim_time_.size(); ++c) {
    os << rec_first_ + c << ',' << rec_sim_time_[c] << ',' << cycle_s_[rec_first_ + c] << ','
       << residual_[rec_first_ + c] << ',' << modes[rec_mode_[c]];
    for (std::size_t i = 0; i < S; ++i) os << ',' << rec_solve_s_[c * S + i];
    for (std::size_t i = 0; i < S; ++i) os << ',' << rec_iterations_[c * S + i];
    os << '\n';
  }
  os.precision(precision);
}

void MpcController::writeJointCsv(std::ostream& os) const {
  const auto nj = static_cast<std::size_t>(robot_.nj());
  os << "cycle,sim_time_s";
  for (const std::string& j : robot_.joints) os << ",q_" << j;
  for (const std::string& j : robot_.joints) os << ",v_" << j;
  os << ",base_x,base_y,base_z,base_qw,base_qx,base_qy,base_qz,base_vx,base_vy,base_vz,base_wx,base_wy,base_wz";
  os << '\n';
  const auto precision = os.precision(9);
  for (std::size_t c = 0; c < rec_sim_time_.size(); ++c) {
    os << rec_first_ + c << ',' << rec_sim_time_[c];
    for (std::size_t j = 0; j < nj; ++j) os << ',' << rec_q_[c * nj + j];
    for (std::size_t j = 0; j < nj; ++j) os << ',' << rec_v_[c * nj + j];
    for (std::size_t d = 0; d < kBaseColumns; ++d) os << ',' << rec_base_[c * kBaseColumns + d];
    os << '\n';
  }
  os.precision(precision);
}

double MpcController::endEffectorRmsError() const {
  return ee_samples_ > 0 ? std::sqrt(ee_sq_sum_ / static_cast<double>(ee_samples_)) : -1.0;
}

}  // namespace splitmpc::coordinator
