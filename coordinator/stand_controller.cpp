#include "coordinator/stand_controller.hpp"

#include <algorithm>
#include <cmath>

#include "model/dynamics.hpp"

namespace splitmpc::coordinator {

StateCheck checkState(const model::RobotDescription& robot, const lcmt_robot_state& s, std::string* why) {
  const int nj = robot.nj();
  if (s.num_joints != nj || s.nq != 7 + nj || s.nv != 6 + nj || static_cast<int>(s.q.size()) != s.nq ||
      static_cast<int>(s.v.size()) != s.nv) {
    if (why)
      *why = "state for " + std::to_string(s.num_joints) + " joints (nq " + std::to_string(s.nq) + ", nv " +
             std::to_string(s.nv) + "); robot " + robot.name + " has " + std::to_string(nj) + " (nq " +
             std::to_string(7 + nj) + ", nv " + std::to_string(6 + nj) + ")";
    return StateCheck::kWrongSize;
  }
  if (!std::isfinite(s.sim_time)) {  // the MPC's references and horizon shifts are computed from it
    if (why) *why = "non-finite sim_time";
    return StateCheck::kNonFinite;
  }
  for (double x : s.q)
    if (!std::isfinite(x)) {
      if (why) *why = "non-finite value in q";
      return StateCheck::kNonFinite;
    }
  for (double x : s.v)
    if (!std::isfinite(x)) {
      if (why) *why = "non-finite value in v";
      return StateCheck::kNonFinite;
    }
  const double norm = std::sqrt(s.q[3] * s.q[3] + s.q[4] * s.q[4] + s.q[5] * s.q[5] + s.q[6] * s.q[6]);
  if (std::abs(norm - 1.0) > 1e-3) {
    if (why) *why = "base quaternion norm " + std::to_string(norm) + " (expected 1)";
    return StateCheck::kBadQuaternion;
  }
  return StateCheck::kOk;
}

void jointGains(const model::RobotDescription& robot, double kp, double kd, double dt, std::vector<double>& kp_out,
                std::vector<double>& kd_out) {
  const model::Model md = model::buildModel(robot);
  model::Data data(md);
  model::crba(md, data, robot.nominalConfiguration());
  const auto n = static_cast<std::size_t>(md.nj);
  kp_out.assign(n, kp);
  kd_out.assign(n, kd);
  for (int j = 0; j < md.nj; ++j) {
    const double inertia = data.M(6 + j, 6 + j);
    kd_out[static_cast<std::size_t>(j)] = std::min(kd, 0.2 * inertia / dt);
    kp_out[static_cast<std::size_t>(j)] = std::min(kp, 0.2 * inertia / (dt * dt));
  }
}

StandController::StandController(const model::RobotDescription& robot, StandSettings settings) : robot_(robot) {
  const int nj = robot.nj();
  const auto n = static_cast<std::size_t>(nj);
  command_.utime = 0;
  command_.mpc_tick = -1;
  command_.state_seq = -1;
  command_.num_joints = nj;
  command_.tau_ff.assign(n, 0.0);
  command_.q_des.assign(n, 0.0);
  command_.v_des.assign(n, 0.0);
  jointGains(robot, settings.kp, settings.kd, kDefaultPhysicsDt, command_.kp, command_.kd);
  for (int j = 0; j < nj; ++j) command_.q_des[static_cast<std::size_t>(j)] = robot.nominal_posture[j];
}

StateCheck StandController::answer(const lcmt_robot_state& state, int64_t now_us, std::string* why) {
  const StateCheck check = checkState(robot_, state, why);
  if (check != StateCheck::kOk) return check;
  command_.utime = now_us;
  command_.state_seq = state.seq;
  ++command_.mpc_tick;
  return StateCheck::kOk;
}

}  // namespace splitmpc::coordinator
