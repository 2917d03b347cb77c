#include "ocp/reference.hpp"

#include "model/kinematics.hpp"

namespace splitmpc::ocp {

Eigen::Matrix3Xd nominalFootPositions(const model::RobotDescription& robot, const model::Model& model) {
  model::Data data(model);
  const Eigen::VectorXd q = robot.nominalConfiguration();
  model::forwardKinematics(model, data, q);
  Eigen::Matrix3Xd p(3, static_cast<Eigen::Index>(model.contact_frames.size()));
  for (std::size_t c = 0; c < model.contact_frames.size(); ++c)
    p.col(static_cast<Eigen::Index>(c)) = model::updateFramePlacement(model, data, model.contact_frames[c]).p;
  return p;
}

Reference standingReference(const model::RobotDescription& robot, const model::Model& model, int nodes) {
  Reference r;
  r.nodes = nodes;
  const int cols = nodes + 1;
  const Eigen::VectorXd q = robot.nominalConfiguration();
  r.base_position = q.head<3>().replicate(1, cols);
  r.base_orientation = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0).replicate(1, cols);
  r.base_twist = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, cols);
  r.posture = robot.nominal_posture.replicate(1, cols);
  const auto nc = static_cast<Eigen::Index>(model.contact_frames.size());
  r.stance = Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(nc, cols, true);
  const Eigen::Matrix3Xd feet = nominalFootPositions(robot, model);
  for (Eigen::Index c = 0; c < nc; ++c) r.foot_position.push_back(feet.col(c).replicate(1, cols));
  model::Data data(model);
  model::forwardKinematics(model, data, q);
  for (int f : model.end_effector_frames) {
    r.end_effector_position.push_back(model::updateFramePlacement(model, data, f).p.replicate(1, cols));
    r.end_effector_active.push_back(false);
  }
  return r;
}

}  // namespace splitmpc::ocp
