#pragma once
// Shared helpers of the OCP tests: robots, settings, random NLP points and perturbed standing
// states (all seeded).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/configuration.hpp"
#include "model/kinematics.hpp"
#include "model/robot_description.hpp"
#include "ocp/problem.hpp"
#include "ocp/reference.hpp"
#include "ocp/settings.hpp"

namespace splitmpc::test {

inline std::string robotYaml(const std::string& name) {
  return std::string(SPLITMPC_CONFIG_DIR) + "/robots/" + name + ".yaml";
}

/// The project's config/ocp.yaml with a different horizon length.
inline ocp::OcpSettings settingsWithNodes(int nodes) {
  ocp::OcpSettings s = ocp::loadOcpSettings(std::string(SPLITMPC_CONFIG_DIR) + "/ocp.yaml");
  s.nodes = nodes;
  return s;
}

/// The entries of Ipopt's derivative checker output (file_print_level 4: the flagged lines, "* "
/// first) that are errors by Ipopt 3.11's criterion |approx - exact| / max(|approx|, 1) >= tol.
/// Ipopt 3.14 divides by max(|approx|, derivative_test_tol) instead (its ChangeLog, 3.14.0, #487):
/// entries below 1 are then judged relative to themselves, and one whose exact value is 0 is
/// flagged as soon as the forward difference's round-off (about 2e-16 |g| / 1e-8) exceeds 1e-8.
/// 3.14 flags every entry 3.11's criterion does, so none is missed here.
inline std::vector<std::string> derivativeCheckerErrors(const std::string& output, double tol = 1e-4) {
  std::vector<std::string> errors;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("* ", 0) != 0) continue;
    const std::size_t eq = line.find("] = "), tilde = line.find('~');
    if (eq == std::string::npos || tilde == std::string::npos) {
      errors.push_back(line);  // not a line of the known format: count it
      continue;
    }
    const double exact = std::strtod(line.c_str() + eq + 4, nullptr);
    const double approx = std::strtod(line.c_str() + tilde + 1, nullptr);
    if (!(std::abs(approx - exact) / std::max(std::abs(approx), 1.0) < tol)) errors.push_back(line);
  }
  return errors;
}

/// A random NLP point: per node a random configuration near the nominal one (base within 0.1 m,
/// orientation within about 0.3 rad, joints within 0.3 rad) whose raw quaternion norm is in
/// [0.8, 1.2] (to exercise the raw-quaternion chain rule), velocities N(0, 0.5), torques
/// N(0, 5) Nm, forces N(0, 20) N plus 50 N normal.
inline Eigen::VectorXd randomPoint(const ocp::OcpProblem& p, const Eigen::VectorXd& q_nominal, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0), scale(0.8, 1.2);
  const ocp::Layout& L = p.layout;
  Eigen::VectorXd x(L.numVariables());
  for (int k = 0; k <= L.N; ++k) {
    for (int i = 0; i < 3; ++i) x[L.basePosition(k) + i] = q_nominal[i] + 0.1 * u(rng);
    Eigen::Vector4d quat(1.0, 0.15 * u(rng), 0.15 * u(rng), 0.15 * u(rng));
    x.segment<4>(L.quaternion(k)) = quat.normalized() * scale(rng);
    for (int a = 0; a < L.nj; ++a)
      x[L.jointPosition(k, a)] = q_nominal[7 + p.subsystem.joints[static_cast<std::size_t>(a)]] + 0.3 * u(rng);
    for (int i = 0; i < L.nv(); ++i) x[L.v(k) + i] = 0.5 * n(rng);
    if (k == L.N) break;
    for (int a = 0; a < L.nj; ++a) x[L.tau(k, a)] = 5.0 * n(rng);
    for (int c = 0; c < L.nc; ++c)
      for (int d = 0; d < 3; ++d) x[L.lambda(k, c) + d] = 20.0 * n(rng) + (d == 2 ? 50.0 : 0.0);
  }
  return x;
}

/// A perturbed standing state: base lowered by `dz` (m), rolled by `roll` (rad), with a random
/// base twist of about `twist` (m/s, rad/s); the legs re-solved (Newton on the foot positions) so
/// that every foot stays at its nominal position on the ground.
inline void perturbedStanding(const model::RobotDescription& robot, const model::Model& model, double dz, double roll,
                              double twist, std::mt19937& rng, Eigen::VectorXd& q, Eigen::VectorXd& v) {
  const Eigen::Matrix3Xd feet = ocp::nominalFootPositions(robot, model);
  q = robot.nominalConfiguration();
  q[2] -= dz;
  q.segment<4>(3) << std::cos(roll / 2), std::sin(roll / 2), 0.0, 0.0;
  model::Data data(model);
  Eigen::MatrixXd J(6, model.nv);
  for (int it = 0; it < 20; ++it) {
    model::forwardKinematics(model, data, q);
    for (std::size_t c = 0; c < model.contact_frames.size(); ++c) {
      const int f = model.contact_frames[c];
      model::frameJacobian(model, data, f, model::ReferenceFrame::LOCAL_WORLD_ALIGNED, J);
      const Eigen::Vector3d e = feet.col(static_cast<Eigen::Index>(c)) - data.oMf[static_cast<std::size_t>(f)].p;
      // Joints moving this foot (its leg): columns 6.. of the support.
      std::vector<int> cols;
      for (int k : model.support[static_cast<std::size_t>(model.frames[static_cast<std::size_t>(f)].body)])
        if (k >= 6) cols.push_back(k);
      Eigen::MatrixXd Jl(3, static_cast<Eigen::Index>(cols.size()));
      for (std::size_t i = 0; i < cols.size(); ++i) Jl.col(static_cast<Eigen::Index>(i)) = J.block<3, 1>(0, cols[i]);
      const Eigen::VectorXd dq = Jl.completeOrthogonalDecomposition().solve(e);
      for (std::size_t i = 0; i < cols.size(); ++i) q[1 + cols[i]] += dq[static_cast<Eigen::Index>(i)];
    }
  }
  std::normal_distribution<double> n(0.0, 1.0);
  v = Eigen::VectorXd::Zero(model.nv);
  for (int i = 0; i < 6; ++i) v[i] = twist * n(rng);
}

}  // namespace splitmpc::test
