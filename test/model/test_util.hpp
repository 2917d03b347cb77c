#pragma once
// Shared helpers of the model tests: seeded random states and error measures.
#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/configuration.hpp"
#include "model/model.hpp"
#include "test_data.hpp"

namespace splitmpc::test {

/// A random state (q, v, a) of `model`: q from randomConfiguration (base position in [-1, 1]^3 m,
/// uniform orientation, joints within limits), v and a with N(0, 1) entries (m/s, rad/s, m/s^2,
/// rad/s^2): typical magnitudes of a walking robot.
struct State {
  Eigen::VectorXd q, v, a;
};

inline State randomState(const model::Model& model, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  State s;
  s.q = model::randomConfiguration(model, rng);
  s.v.resize(model.nv);
  s.a.resize(model.nv);
  for (int i = 0; i < model.nv; ++i) s.v[i] = n(rng);
  for (int i = 0; i < model.nv; ++i) s.a[i] = n(rng);
  return s;
}

/// ||a - b||_F / max(||b||_F, floor): relative error with a floor for quantities that may vanish.
inline double relativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double floor = 1.0) {
  return (a - b).norm() / std::max(b.norm(), floor);
}

/// The robots of the project plus the toy test robot, as YAML paths.
inline std::vector<std::string> allRobotYamls() {
  return {toyYaml(), vendorYaml(), robotYaml("quadruped"), robotYaml("quadruped_arm")};
}

}  // namespace splitmpc::test
