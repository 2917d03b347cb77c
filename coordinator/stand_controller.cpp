#include "coordinator/stand_controller.hpp"

#include <cmath>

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
  command_.kp.assign(n, settings.kp);
  command_.kd.assign(n, settings.kd);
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
