#pragma once
// The closed loop's gait for the tests: gait::ReferenceGenerator with the shipped settings
// (config/gait.yaml: a trot at zero commanded velocity), so that the OCP and ADMM tests solve the
// references the coordinator hands its MPC.
#include <Eigen/Core>

#include "gait/gait.hpp"
#include "model/model.hpp"
#include "model/robot_description.hpp"
#include "ocp/reference.hpp"

namespace splitmpc::test {

/// The shipped gait's references over nodes k = 0..nodes at dt (s) for a robot measured at its
/// nominal standing configuration (the tests' initial state): base at the nominal position, yaw 0.
/// `robot` and `model` must outlive it.
class ShippedGait {
 public:
  ShippedGait(const model::RobotDescription& robot, const model::Model& model, int nodes, double dt)
      : generator_(robot, model, nodes, dt, gait::loadGaitSettings(gait::defaultGaitSettingsPath())),
        q_(robot.nominalConfiguration()) {}

  /// References at times t + k dt (s), k = 0..nodes.
  ocp::Reference at(double t) {
    ocp::Reference ref;
    generator_.fill(t, q_, ref);
    return ref;
  }
  const gait::ReferenceGenerator& generator() const { return generator_; }

 private:
  gait::ReferenceGenerator generator_;
  Eigen::VectorXd q_;
};

}  // namespace splitmpc::test
