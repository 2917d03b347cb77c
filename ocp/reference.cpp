#include "ocp/reference.hpp"

#include <cmath>
#include <stdexcept>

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

Reference trotReference(const model::RobotDescription& robot, const model::Model& model, int nodes, double dt,
                        double t0, const TrotParams& params) {
  Reference r = standingReference(robot, model, nodes);
  const double pi = std::acos(-1.0);
  for (std::size_t c = 0; c < robot.contacts.size(); ++c) {
    const std::string& name = robot.contacts[c].name;
    double offset = 0.0;
    if (name == "LF" || name == "RH") offset = 0.0;
    else if (name == "RF" || name == "LH") offset = 0.5;
    else throw std::invalid_argument("trotReference: contact '" + name + "' is not one of LF, RF, LH, RH");
    const auto ci = static_cast<Eigen::Index>(c);
    for (int k = 0; k <= nodes; ++k) {
      const double t = t0 + k * dt;
      double phase = t * params.step_frequency + offset;
      phase -= std::floor(phase);
      const bool stance = phase < params.duty_factor;
      r.stance(ci, k) = stance;
      if (!stance) {
        const double s = (phase - params.duty_factor) / (1.0 - params.duty_factor);
        const double bump = std::sin(pi * s);
        r.foot_position[c](2, k) += params.step_height * bump * bump;
      }
    }
  }
  return r;
}

}  // namespace splitmpc::ocp
