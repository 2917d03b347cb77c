#pragma once
// An lcmt_robot_state message for a robot at configuration q (nq), at rest, for the coordinator's
// tests (the fields the controllers read: seq, sim_time, sizes, q, v).
#include <cstdint>

#include <Eigen/Core>

#include "model/robot_description.hpp"
#include "splitmpc/lcmt_robot_state.hpp"

namespace splitmpc::test {

inline lcmt_robot_state robotStateMessage(const model::RobotDescription& robot, const Eigen::VectorXd& q, int64_t seq,
                                          double sim_time) {
  lcmt_robot_state s{};
  s.seq = seq;
  s.sim_time = sim_time;
  s.num_joints = robot.nj();
  s.nq = robot.nq();
  s.nv = robot.nv();
  s.q.assign(q.data(), q.data() + q.size());
  s.v.assign(static_cast<std::size_t>(s.nv), 0.0);
  return s;
}

}  // namespace splitmpc::test
