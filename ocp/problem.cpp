#include "ocp/problem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/config_error.hpp"

namespace splitmpc::ocp {

OcpProblem::OcpProblem(const model::RobotDescription& robot, Subsystem sub, OcpSettings s)
    : robot_name(robot.name), model(model::buildModel(robot)), subsystem(std::move(sub)), settings(std::move(s)) {
  validateOcpSettings(settings);
  base_rows = !(settings.free_base_dynamics && subsystem.nc() == 0);
  if (!base_rows) {
    // A copy of the base without dynamics rows is no physical trajectory: a tracking cost on it
    // would pull the base toward the reference with nothing to back it (the subsystems with
    // contacts carry the base cost). It has no tracking cost of its own (the twist and state
    // terms of OcpParameters, and its end-effector cost, still act on it).
    settings.weights.base_position.setZero();
    settings.weights.base_orientation.setZero();
    settings.weights.base_linear_velocity.setZero();
    settings.weights.base_angular_velocity.setZero();
  }
  layout = Layout(settings.nodes, subsystem.nj(), subsystem.nc(), settings.base_share && base_rows ? 6 : 0);
  local_joint.assign(static_cast<std::size_t>(model.nj), -1);
  for (int a = 0; a < subsystem.nj(); ++a) local_joint[static_cast<std::size_t>(subsystem.joints[static_cast<std::size_t>(a)])] = a;
  for (int j = 0; j < model.nj; ++j)
    if (local_joint[static_cast<std::size_t>(j)] < 0) other_joints.push_back(j);
  for (int c = 0; c < static_cast<int>(model.contact_frames.size()); ++c)
    if (std::find(subsystem.contacts.begin(), subsystem.contacts.end(), c) == subsystem.contacts.end())
      other_contacts.push_back(c);

  posture_weight = Eigen::VectorXd::Constant(subsystem.nj(), settings.weights.joint_position);
  for (const auto& [name, w] : settings.weights.joint_position_overrides) {
    const int j = robot.jointIndex(name);
    if (j < 0)
      throw configError(settings.source, "weights.joint_position_overrides." + name,
                        "'" + name + "' is not a joint of " + robot.name + " (expected one of: " + joinNames(robot.joints) + ")");
    const int a = local_joint[static_cast<std::size_t>(j)];
    if (a >= 0) posture_weight[a] = w;
  }

  total_mass = model.totalMass();
  gravity = model.gravity.norm();

  const int nv = model.nv;
  related = Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(nv, nv, false);
  for (int i = 0; i < nv; ++i) {
    const auto& sup = model.support[static_cast<std::size_t>(model.body_of_v[static_cast<std::size_t>(i)])];
    for (int k : sup) {
      related(i, k) = true;
      related(k, i) = true;
    }
  }
  for (int f : model.contact_frames) {
    std::vector<bool> in(static_cast<std::size_t>(nv), false);
    for (int k : model.support[static_cast<std::size_t>(model.frames[static_cast<std::size_t>(f)].body)])
      in[static_cast<std::size_t>(k)] = true;
    contact_support.push_back(in);
  }
  for (std::size_t e = 0; e < model.end_effector_frames.size(); ++e) {
    const int body = model.frames[static_cast<std::size_t>(model.end_effector_frames[e])].body;
    for (int k : model.support[static_cast<std::size_t>(body)])
      if (k >= 6 && local_joint[static_cast<std::size_t>(k - 6)] >= 0) {
        tracked_end_effectors.push_back(static_cast<int>(e));
        break;
      }
  }
}

OcpParameters makeParameters(const OcpProblem& p) {
  const int N = p.layout.N;
  const auto no = static_cast<Eigen::Index>(p.other_joints.size());
  OcpParameters r;
  r.other_q = Eigen::MatrixXd::Zero(no, N + 1);
  r.other_v = Eigen::MatrixXd::Zero(no, N + 1);
  r.other_a = Eigen::MatrixXd::Zero(no, N);
  r.other_forces = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(p.other_contacts.size()), N);
  r.twist_target = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, N + 1);
  r.twist_weight = Eigen::VectorXd::Zero(N + 1);
  r.state_target = Eigen::MatrixXd::Zero(p.layout.nx(), N + 1);
  r.state_weight = Eigen::VectorXd::Zero(N + 1);
  r.base_force_scale = Eigen::VectorXd::Ones(N);
  r.base_force_reference = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(p.layout.nc), N);
  r.linear_cost = Eigen::VectorXd::Zero(p.layout.numVariables());
  r.share_offset = Eigen::MatrixXd::Zero(p.layout.ns, N);
  r.share_target = Eigen::MatrixXd::Zero(p.layout.ns, N);
  return r;
}

BaseRowPrices makeBaseRowPrices(const OcpProblem& p) {
  const int N = p.layout.N;
  BaseRowPrices r;
  r.q = Eigen::MatrixXd::Zero(p.model.nj, N + 1);
  r.v = Eigen::MatrixXd::Zero(p.model.nj, N + 1);
  r.a = Eigen::MatrixXd::Zero(p.model.nj, N);
  r.forces = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(p.model.contact_frames.size()), N);
  r.base_q = Eigen::MatrixXd::Zero(7, N + 1);
  r.base_v = Eigen::MatrixXd::Zero(6, N + 1);
  r.base_a = Eigen::MatrixXd::Zero(6, N);
  return r;
}

void checkParameters(const OcpProblem& p, const OcpParameters& r) {
  // The sizes of makeParameters, without building it (this runs before every solve: no allocation).
  const Eigen::Index N = p.layout.N, no = static_cast<Eigen::Index>(p.other_joints.size());
  const Eigen::Index nf = 3 * static_cast<Eigen::Index>(p.other_contacts.size());
  auto same = [](const auto& a, Eigen::Index rows, Eigen::Index cols, const char* name) {
    if (a.rows() != rows || a.cols() != cols)
      throw std::invalid_argument(std::string("OcpParameters.") + name + " is " + std::to_string(a.rows()) + " x " +
                                  std::to_string(a.cols()) + " (expected " + std::to_string(rows) + " x " +
                                  std::to_string(cols) + ")");
  };
  same(r.other_q, no, N + 1, "other_q");
  same(r.other_v, no, N + 1, "other_v");
  same(r.other_a, no, N, "other_a");
  same(r.other_forces, nf, N, "other_forces");
  same(r.twist_target, 6, N + 1, "twist_target");
  same(r.twist_weight, N + 1, 1, "twist_weight");
  same(r.state_target, p.layout.nx(), N + 1, "state_target");
  same(r.state_weight, N + 1, 1, "state_weight");
  same(r.base_force_scale, N, 1, "base_force_scale");
  same(r.base_force_reference, 3 * static_cast<Eigen::Index>(p.layout.nc), N, "base_force_reference");
  same(r.linear_cost, p.layout.numVariables(), 1, "linear_cost");
  same(r.share_offset, p.layout.ns, N, "share_offset");
  same(r.share_target, p.layout.ns, N, "share_target");
  auto weights = [](const Eigen::VectorXd& w, const char* name) {
    for (Eigen::Index k = 0; k < w.size(); ++k)
      if (!(w[k] >= 0.0) || !std::isfinite(w[k]))
        throw std::invalid_argument(std::string("OcpParameters.") + name + "[" + std::to_string(k) + "] is " +
                                    std::to_string(w[k]) + " (expected a finite weight >= 0)");
  };
  weights(r.twist_weight, "twist_weight");
  weights(r.state_weight, "state_weight");
  if (!(r.share_tracking_weight >= 0.0) || !std::isfinite(r.share_tracking_weight))
    throw std::invalid_argument("OcpParameters.share_tracking_weight is " + std::to_string(r.share_tracking_weight) +
                                " (expected a finite weight >= 0)");
  if (!r.base_force_scale.allFinite())
    throw std::invalid_argument("OcpParameters.base_force_scale has a value that is not finite");
}

}  // namespace splitmpc::ocp
