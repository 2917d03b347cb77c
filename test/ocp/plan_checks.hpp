#pragma once
// Independent checks of a plan with the model (not with the NLP's rows): dynamics, integration,
// contact, friction and limit violations, each the worst over the horizon, in physical units.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "model/configuration.hpp"
#include "model/dynamics.hpp"
#include "model/kinematics.hpp"
#include "ocp/solver.hpp"

namespace splitmpc::test {

struct PlanReport {
  double dynamics = 0, integration = 0, friction = 0, stance_velocity = 0, touchdown_height = 0;
  double swing_height = 0, torque_limits = 0, joint_limits = 0, stance_height = 0;
  std::string summary() const {
    std::ostringstream os;
    os << "worst violations: dynamics " << dynamics << " N s, integration " << integration << ", friction " << friction
       << " N, stance foot velocity " << stance_velocity << " m/s, touch-down height " << touchdown_height
       << " m, swing height " << swing_height << " m, torque limits " << torque_limits << " Nm, joint limits "
       << joint_limits << "; stance height drift " << stance_height << " m";
    return os.str();
  }
};

/// Checks the current plan of a centralized solver.
inline PlanReport checkPlan(const ocp::SubsystemSolver& solver, const ocp::Reference& ref) {
  const ocp::OcpProblem& p = solver.problem();
  const model::Model& md = p.model;
  const ocp::Layout& L = p.layout;
  const ocp::OcpSettings& s = p.settings;
  const Eigen::VectorXd& x = solver.solution();
  model::Data data(md);
  PlanReport rep;
  Eigen::VectorXd q, v, q1, v1, qi(md.nq);
  Eigen::MatrixXd J(6, md.nv);
  auto lam = [&](int k, int c) { return Eigen::Vector3d(x.segment<3>(L.lambda(k, c))); };
  for (int k = 0; k <= L.N; ++k) {
    solver.planState(k, q, v);
    // Limits (k >= 1: x_0 is the measured state).
    for (int j = 0; j < md.nj && k >= 1; ++j) {
      const auto& l = md.limits[static_cast<std::size_t>(j)];
      rep.joint_limits = std::max({rep.joint_limits, l.lower - q[7 + j], q[7 + j] - l.upper, std::abs(v[6 + j]) - l.velocity});
    }
    // Contacts at k >= 1.
    if (k >= 1) {
      model::forwardKinematics(md, data, q, v);
      for (int c = 0; c < L.nc; ++c) {
        const int f = md.contact_frames[static_cast<std::size_t>(c)];
        const Eigen::Vector3d vel = model::frameVelocity(md, data, f, model::ReferenceFrame::LOCAL_WORLD_ALIGNED).head<3>();
        const double h = data.oMf[static_cast<std::size_t>(f)].p[2] - md.contact_radius[static_cast<std::size_t>(c)];
        if (ref.stance(c, k)) {
          rep.stance_velocity = std::max({rep.stance_velocity, std::abs(vel[0]), std::abs(vel[1]),
                                          std::abs(vel[2] + s.baumgarte_gain * h)});
          if (!ref.stance(c, k - 1)) rep.touchdown_height = std::max(rep.touchdown_height, std::abs(h));
          else rep.stance_height = std::max(rep.stance_height, std::abs(h));
        } else {
          rep.swing_height = std::max(rep.swing_height, -h);
        }
      }
    }
    if (k == L.N) break;
    // Dynamics and integration of interval k.
    solver.planState(k + 1, q1, v1);
    const Eigen::VectorXd a = (v1 - v) / s.dt;
    Eigen::VectorXd tau = model::rnea(md, data, q, v, a);
    for (int c = 0; c < L.nc; ++c) {
      model::frameJacobian(md, data, md.contact_frames[static_cast<std::size_t>(c)], model::ReferenceFrame::LOCAL_WORLD_ALIGNED, J);
      tau -= J.topRows<3>().transpose() * lam(k, c);
      const Eigen::Vector3d f = lam(k, c);
      if (ref.stance(c, k))
        rep.friction = std::max({rep.friction, std::abs(f[0]) - s.friction_coefficient * f[2],
                                 std::abs(f[1]) - s.friction_coefficient * f[2], -f[2], f[2] - s.max_normal_force});
      else
        rep.friction = std::max(rep.friction, f.cwiseAbs().maxCoeff());
    }
    for (int j = 0; j < md.nj; ++j) {
      tau[6 + j] -= x[L.tau(k, j)];
      rep.torque_limits = std::max(rep.torque_limits, std::abs(x[L.tau(k, j)]) - md.limits[static_cast<std::size_t>(j)].effort);
    }
    rep.dynamics = std::max(rep.dynamics, s.dt * tau.cwiseAbs().maxCoeff());
    model::integrate(md, q, Eigen::VectorXd(v1 * s.dt), qi);
    // Positions and joint angles directly; the orientation through the rotation vector between
    // the two (the raw quaternion of the plan is normalized by planState).
    Eigen::VectorXd d(md.nv);
    model::difference(md, qi, q1, d);
    rep.integration = std::max(rep.integration, d.cwiseAbs().maxCoeff());
  }
  return rep;
}

}  // namespace splitmpc::test
