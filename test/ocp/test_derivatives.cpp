// Exact derivatives of the OCP: constraint Jacobian and cost gradient against central differences
// at seeded random points (raw quaternions of norm 0.8..1.2, swing and touch-down nodes, an active
// end-effector target, a subsystem with non-zero parameters), the raw-quaternion chain rule, the
// Gauss-Newton Hessian against the exact Hessian of a cost whose residuals are all linear, and
// Ipopt's own first-order derivative_test; the ADMM coupling prices against central differences of
// the base rows' mu^T g.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <coin-or/IpIpoptApplication.hpp>

#include "common/gait_reference.hpp"
#include "ocp_test_util.hpp"
#include "ocp/ocp_nlp.hpp"
#include "ocp/subsystem.hpp"

using namespace splitmpc;

namespace {

constexpr int kNodes = 4;
// t0 such that LF/RH touch down at node 2 (phase 0.98 + 0.0135 k crosses 1 at both robots' 1.35 Hz
// step frequency) and RF/LH are in stance: every kind of contact row (swing, touch-down, stance)
// appears.
constexpr double kT0 = 0.98 / 1.35;

struct Case {
  std::string robot;
  bool half = false;  // front-legs subsystem with non-zero parameters
  bool share = false;  // with it, scaled own forces in the base rows (base_force_scale near 2, a random reference)
  bool sharing = false;  // wrench sharing: base-row share variables, random others' shares and targets
};

struct Fixture {
  model::RobotDescription robot;
  std::unique_ptr<ocp::OcpProblem> problem;
  std::unique_ptr<ocp::OcpNlp> nlp;  // not owned by Ipopt here: plain object
  Eigen::VectorXd x;
};

Fixture makeFixture(const Case& c, unsigned seed) {
  Fixture f;
  f.robot = model::loadRobotDescription(test::robotYaml(c.robot));
  const model::Model model = model::buildModel(f.robot);
  ocp::Subsystem sub = c.half ? ocp::makeSubsystem(f.robot, "front", {"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA", "RF_HFE", "RF_KFE"},
                                                   {"LF", "RF"}, "test")
                              : ocp::centralized(model);
  ocp::OcpSettings settings = test::settingsWithNodes(kNodes);
  settings.base_share = c.sharing;
  f.problem = std::make_unique<ocp::OcpProblem>(f.robot, sub, settings);
  f.nlp = std::make_unique<ocp::OcpNlp>(*f.problem);
  ocp::Reference ref = test::ShippedGait(f.robot, f.problem->model, kNodes, 0.01).at(kT0);
  for (std::size_t e = 0; e < ref.end_effector_active.size(); ++e) {
    ref.end_effector_active[e] = true;
    ref.end_effector_position[e].row(0).array() += 0.1;
  }
  f.nlp->setReference(ref);
  std::mt19937 rng(seed);
  const Eigen::VectorXd qn = f.robot.nominalConfiguration();
  f.x = test::randomPoint(*f.problem, qn, rng);
  for (int k = 0; k < f.problem->layout.N; ++k)
    for (int r = 0; r < f.problem->layout.ns; ++r) f.x[f.problem->layout.share(k, r)] = 0.1 * std::normal_distribution<double>(0.0, 1.0)(rng);
  ocp::OcpParameters par = ocp::makeParameters(*f.problem);
  std::normal_distribution<double> n(0.0, 1.0);
  for (Eigen::Index i = 0; i < par.other_q.size(); ++i) par.other_q.data()[i] = 0.3 * n(rng);
  for (Eigen::Index i = 0; i < par.other_v.size(); ++i) par.other_v.data()[i] = n(rng);
  for (Eigen::Index i = 0; i < par.other_a.size(); ++i) par.other_a.data()[i] = n(rng);
  for (Eigen::Index i = 0; i < par.other_forces.size(); ++i) par.other_forces.data()[i] = 20.0 * n(rng);
  const int N = f.problem->layout.N;
  for (int k = 0; k <= N; ++k) {
    par.twist_weight[k] = 3.0 * (1.0 + 3.0 * k / N);  // a weight growing over the horizon
    par.state_weight[k] = k == N ? 0.125 : 0.5;       // another at the terminal node
  }
  for (Eigen::Index i = 0; i < par.twist_target.size(); ++i) par.twist_target.data()[i] = n(rng);
  for (Eigen::Index i = 0; i < par.state_target.size(); ++i) par.state_target.data()[i] = n(rng);
  for (Eigen::Index i = 0; i < par.linear_cost.size(); ++i) par.linear_cost[i] = n(rng);
  for (Eigen::Index i = 0; i < par.share_offset.size(); ++i) par.share_offset.data()[i] = 0.1 * n(rng);
  for (Eigen::Index i = 0; i < par.share_target.size(); ++i) par.share_target.data()[i] = 0.1 * n(rng);
  par.share_tracking_weight = c.sharing ? 30.0 : 0.0;
  if (c.share) {
    for (int k = 0; k < N; ++k) par.base_force_scale[k] = 2.0 - 0.5 * k / N;  // falling from 2 over the horizon
    for (Eigen::Index i = 0; i < par.base_force_reference.size(); ++i) par.base_force_reference.data()[i] = 20.0 * n(rng);
  }
  f.nlp->setParameters(par);
  f.nlp->setInitialState(f.x.head(f.problem->layout.nx()));
  return f;
}

std::string caseName(const Case& c) {
  return c.robot + (c.half ? (c.share ? " (front subsystem, shared correction)" : c.sharing ? " (front subsystem, wrench sharing)" : " (front subsystem)")
                           : " (centralized)");
}

}  // namespace

TEST_CASE("constraint Jacobian matches central differences", "[derivatives]") {
  for (const Case& c : {Case{"quadruped", false}, Case{"quadruped_arm", false}, Case{"quadruped", true},
                        Case{"quadruped", true, true}, Case{"quadruped", true, false, true}}) {
    Fixture f = makeFixture(c, 7);
    const Eigen::VectorXd& x = f.x;
    const Eigen::MatrixXd J = f.nlp->denseJacobian(x);
    const Eigen::Index n = x.size();
    Eigen::MatrixXd Jfd(J.rows(), n);
    Eigen::VectorXd gp, gm, xp = x;
    // Step 1e-6: central-difference truncation ~ h^2 |g'''| ~ 1e-12 * 1e3 and round-off
    // ~ eps |g| / h ~ 1e-16 * 1e3 / 1e-6 = 1e-7 for rows of size up to ~1e3.
    const double h = 1e-6;
    for (Eigen::Index i = 0; i < n; ++i) {
      xp[i] = x[i] + h;
      f.nlp->evaluateConstraints(xp, gp);
      xp[i] = x[i] - h;
      f.nlp->evaluateConstraints(xp, gm);
      xp[i] = x[i];
      Jfd.col(i) = (gp - gm) / (2 * h);
    }
    const double err = (J - Jfd).cwiseAbs().maxCoeff();
    const double scale = std::max(1.0, J.cwiseAbs().maxCoeff());
    INFO(caseName(c) << ": max |J - J_fd| = " << err << ", max |J| = " << scale << ", nnz " << f.nlp->jacobianNonZeros());
    // 1e-6 relative to the largest entry: above the 1e-7 difference noise, far below any real
    // error (a wrong term is of the size of the entries it belongs to).
    CHECK(err <= 1e-6 * scale);
    // No structural entry is missing: every non-zero of J_fd lies in the declared pattern.
    const int nnz = f.nlp->jacobianNonZeros();
    std::vector<int> iRow(static_cast<std::size_t>(nnz)), jCol(static_cast<std::size_t>(nnz));
    f.nlp->eval_jac_g(static_cast<int>(n), nullptr, false, static_cast<int>(J.rows()), nnz, iRow.data(), jCol.data(), nullptr);
    Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> declared =
        Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(J.rows(), n, false);
    for (int e = 0; e < nnz; ++e) declared(iRow[static_cast<std::size_t>(e)], jCol[static_cast<std::size_t>(e)]) = true;
    double outside = 0.0;
    for (Eigen::Index r = 0; r < J.rows(); ++r)
      for (Eigen::Index col = 0; col < n; ++col)
        if (!declared(r, col)) outside = std::max(outside, std::abs(Jfd(r, col)));
    CHECK(outside <= 1e-6 * scale);
  }
}

TEST_CASE("scaled own forces: exact at the reference, the base rows count base_force_scale times the own force change",
          "[derivatives]") {
  Fixture f = makeFixture(Case{"quadruped", true}, 11);
  const ocp::Layout& L = f.problem->layout;
  ocp::OcpParameters par = f.nlp->parameters();
  Eigen::VectorXd g1, g2, g3;
  f.nlp->evaluateConstraints(f.x, g1);  // scale 1
  // The reference = the point's own forces: the scaled rows are the plain ones.
  for (int k = 0; k < L.N; ++k)
    for (int c = 0; c < L.nc; ++c) par.base_force_reference.block<3, 1>(3 * c, k) = f.x.segment<3>(L.lambda(k, c));
  par.base_force_scale.setConstant(2.0);
  f.nlp->setParameters(par);
  f.nlp->evaluateConstraints(f.x, g2);
  CHECK((g2 - g1).cwiseAbs().maxCoeff() <= 1e-12 * std::max(1.0, g1.cwiseAbs().maxCoeff()));
  // The reference 1 N below in z at every node: each base row moves by -(c - 1) dt J_base^T
  // (0, 0, 1) per own contact, i.e. as much as the plain row moves when the own forces rise by
  // 1 N; the joint rows do not move.
  for (int k = 0; k < L.N; ++k)
    for (int c = 0; c < L.nc; ++c) par.base_force_reference(3 * c + 2, k) -= 1.0;
  f.nlp->setParameters(par);
  f.nlp->evaluateConstraints(f.x, g3);
  Eigen::VectorXd xr = f.x;
  for (int k = 0; k < L.N; ++k)
    for (int c = 0; c < L.nc; ++c) xr[L.lambda(k, c) + 2] += 1.0;
  par.base_force_scale.setConstant(1.0);
  f.nlp->setParameters(par);
  Eigen::VectorXd g4;
  f.nlp->evaluateConstraints(xr, g4);  // plain rows with the own forces raised by 1 N
  double base_err = 0.0, joint_moved = 0.0, base_moved = 0.0;
  for (int k = 0; k < L.N; ++k) {
    for (int r = 0; r < 6; ++r) {
      const int row = L.dynamics(k) + r;
      base_err = std::max(base_err, std::abs((g3[row] - g1[row]) - (g4[row] - g1[row])));
      base_moved = std::max(base_moved, std::abs(g3[row] - g1[row]));
    }
    for (int r = 6; r < L.dynamicsRows(); ++r) joint_moved = std::max(joint_moved, std::abs(g3[L.dynamics(k) + r] - g1[L.dynamics(k) + r]));
  }
  INFO("base rows moved by up to " << base_moved << ", error " << base_err << ", joint rows moved " << joint_moved);
  CHECK(base_moved > 1e-3);        // dt * |J^T e_z| ~ 0.01: the test sees the term
  CHECK(base_err <= 1e-10);        // linear in the force: equal up to round-off
  CHECK(joint_moved <= 1e-12);
}

TEST_CASE("scaled own forces per interval: interval k's base-row term is linear in base_force_scale_k - 1",
          "[derivatives]") {
  Fixture f = makeFixture(Case{"quadruped", true}, 12);
  const ocp::Layout& L = f.problem->layout;
  ocp::OcpParameters par = f.nlp->parameters();
  // The reference 1 N below the point's in z: the term is (c_k - 1) dt J_base^T e_z per own contact
  // and interval.
  for (int k = 0; k < L.N; ++k)
    for (int c = 0; c < L.nc; ++c) {
      par.base_force_reference.block<3, 1>(3 * c, k) = f.x.segment<3>(L.lambda(k, c));
      par.base_force_reference(3 * c + 2, k) -= 1.0;
    }
  Eigen::VectorXd g1, g_full, g_fade;
  par.base_force_scale.setConstant(1.0);
  f.nlp->setParameters(par);
  f.nlp->evaluateConstraints(f.x, g1);
  par.base_force_scale.setConstant(2.0);
  f.nlp->setParameters(par);
  f.nlp->evaluateConstraints(f.x, g_full);
  for (int k = 0; k < L.N; ++k) par.base_force_scale[k] = 1.0 + (1.0 - static_cast<double>(k) / L.N);
  f.nlp->setParameters(par);
  f.nlp->evaluateConstraints(f.x, g_fade);
  double err = 0.0, last_ratio = 0.0, moved = 0.0;
  for (int k = 0; k < L.N; ++k)
    for (int r = 0; r < 6; ++r) {
      const int row = L.dynamics(k) + r;
      const double full = g_full[row] - g1[row], faded = g_fade[row] - g1[row];
      err = std::max(err, std::abs(faded - (1.0 - static_cast<double>(k) / L.N) * full));
      moved = std::max(moved, std::abs(full));
      if (k == L.N - 1 && std::abs(full) > 1e-6) last_ratio = std::max(last_ratio, std::abs(faded / full));
    }
  INFO("base rows moved by up to " << moved << "; error of the per-interval term " << err << "; last interval's ratio " << last_ratio);
  CHECK(moved > 1e-3);               // the term is seen (dt |J^T e_z| ~ 0.01)
  CHECK(err <= 1e-10);               // linear in the factor: equal up to round-off
  CHECK(last_ratio <= 1.0 / L.N + 1e-9);  // the last interval keeps 1 / N of it (a scale ignored: 1)
  // A scale that is not finite, or a negative weight, never reaches the solver.
  ocp::OcpParameters bad = par;
  bad.base_force_scale[3] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(f.nlp->setParameters(bad), Catch::Contains("base_force_scale"));
  bad = par;
  bad.twist_weight[L.N] = -1.0;
  CHECK_THROWS_WITH(f.nlp->setParameters(bad), Catch::Contains("twist_weight[" + std::to_string(L.N) + "]"));
  bad = par;
  bad.state_weight[0] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(f.nlp->setParameters(bad), Catch::Contains("state_weight[0]"));
}

TEST_CASE("cost gradient matches central differences and the GN Hessian is exact for linear residuals", "[derivatives]") {
  for (const Case& c : {Case{"quadruped", false}, Case{"quadruped_arm", false}, Case{"quadruped", true},
                        Case{"quadruped", true, false, true}}) {
    Fixture f = makeFixture(c, 11);
    const Eigen::VectorXd& x = f.x;
    const Eigen::Index n = x.size();
    Eigen::VectorXd grad(n);
    f.nlp->eval_grad_f(static_cast<int>(n), x.data(), true, grad.data());
    Eigen::VectorXd gfd(n), xp = x;
    const double h = 1e-6;
    for (Eigen::Index i = 0; i < n; ++i) {
      xp[i] = x[i] + h;
      const double fp = f.nlp->evaluateObjective(xp);
      xp[i] = x[i] - h;
      const double fm = f.nlp->evaluateObjective(xp);
      xp[i] = x[i];
      gfd[i] = (fp - fm) / (2 * h);
    }
    const double err = (grad - gfd).cwiseAbs().maxCoeff();
    const double scale = std::max(1.0, grad.cwiseAbs().maxCoeff());
    INFO(caseName(c) << ": max |grad - grad_fd| = " << err << ", max |grad| = " << scale);
    // Objective values reach ~1e4: round-off eps * 1e4 / h ~ 2e-6 absolute; 1e-6 relative to the
    // largest gradient entry (~1e3..1e4) leaves a margin above that.
    CHECK(err <= 1e-6 * scale);
  }

  // Standing reference, no end-effector target: every residual is linear in the raw variables,
  // so the Gauss-Newton Hessian must equal the exact Hessian of the cost (central differences of
  // the gradient).
  Fixture f = makeFixture({"quadruped", false}, 5);
  f.nlp->setReference(ocp::standingReference(f.robot, f.problem->model, kNodes));
  const Eigen::VectorXd& x = f.x;
  const int n = static_cast<int>(x.size());
  const int nnz = f.nlp->hessianNonZeros();
  std::vector<int> iRow(static_cast<std::size_t>(nnz)), jCol(static_cast<std::size_t>(nnz));
  std::vector<double> val(static_cast<std::size_t>(nnz));
  f.nlp->eval_h(n, x.data(), true, 1.0, 0, nullptr, false, nnz, iRow.data(), jCol.data(), nullptr);
  f.nlp->eval_h(n, x.data(), true, 1.0, 0, nullptr, false, nnz, nullptr, nullptr, val.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (int e = 0; e < nnz; ++e) {
    H(iRow[static_cast<std::size_t>(e)], jCol[static_cast<std::size_t>(e)]) += val[static_cast<std::size_t>(e)];
    if (iRow[static_cast<std::size_t>(e)] != jCol[static_cast<std::size_t>(e)])
      H(jCol[static_cast<std::size_t>(e)], iRow[static_cast<std::size_t>(e)]) += val[static_cast<std::size_t>(e)];
  }
  Eigen::MatrixXd Hfd(n, n);
  Eigen::VectorXd gp(n), gm(n), xp = x;
  const double h = 1e-5;
  for (int i = 0; i < n; ++i) {
    xp[i] = x[i] + h;
    f.nlp->eval_grad_f(n, xp.data(), true, gp.data());
    xp[i] = x[i] - h;
    f.nlp->eval_grad_f(n, xp.data(), true, gm.data());
    xp[i] = x[i];
    Hfd.col(i) = (gp - gm) / (2 * h);
  }
  const double err = (H - Hfd).cwiseAbs().maxCoeff();
  INFO("max |H_GN - H_fd| = " << err << ", max |H| = " << H.cwiseAbs().maxCoeff());
  // The gradient is linear here: the differences are exact up to round-off eps * |grad| / h.
  CHECK(err <= 1e-6 * std::max(1.0, H.cwiseAbs().maxCoeff()));
  CHECK(H.selfadjointView<Eigen::Lower>().eigenvalues().minCoeff() >= -1e-9 * H.norm());  // PSD
}

TEST_CASE("per-node weights: the twist and state terms weigh node k by twist_weight_k and state_weight_k",
          "[derivatives]") {
  // The cost is a sum of squares; the twist and state tracking terms are its only terms that
  // depend on their weights, so the objective's change when the weights change is exactly the
  // change of those terms (up to round-off of the ~1e4 objective).
  Fixture f = makeFixture({"quadruped", true}, 13);
  const ocp::Layout& L = f.problem->layout;
  const int N = L.N;
  ocp::OcpParameters par = ocp::makeParameters(*f.problem);
  std::mt19937 rng(17);
  std::normal_distribution<double> n(0.0, 1.0);
  for (Eigen::Index i = 0; i < par.twist_target.size(); ++i) par.twist_target.data()[i] = n(rng);
  for (Eigen::Index i = 0; i < par.state_target.size(); ++i) par.state_target.data()[i] = n(rng);
  auto objective = [&](const Eigen::VectorXd& twist_w, const Eigen::VectorXd& state_w) {
    par.twist_weight = twist_w;
    par.state_weight = state_w;
    f.nlp->setParameters(par);
    return f.nlp->evaluateObjective(f.x);
  };
  Eigen::VectorXd growing(N + 1), terminal_low(N + 1);
  double twist = 0.0, state = 0.0, state_terminal = 0.0;  // 0.5 sum |.|^2 with the weights below
  for (int k = 0; k <= N; ++k) {
    growing[k] = 1.0 + 3.0 * k / N;
    terminal_low[k] = k == N ? 0.25 : 1.0;
    twist += 0.5 * growing[k] * (f.x.segment<6>(L.v(k)) - par.twist_target.col(k)).squaredNorm();
    const double sk = 0.5 * (f.x.segment(L.x(k), L.nx()) - par.state_target.col(k)).squaredNorm();
    state += terminal_low[k] * sk;
    if (k == N) state_terminal = sk;
  }
  REQUIRE(state_terminal > 0.1);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(N + 1);
  const double base = objective(zero, zero);
  const double tol = 1e-9 * std::max(1.0, std::abs(base));
  CHECK(std::abs(objective(3.0 * growing, zero) - base - 3.0 * twist) <= tol);
  CHECK(std::abs(objective(zero, 0.5 * terminal_low) - base - 0.5 * state) <= tol);
  Eigen::VectorXd only_terminal = zero;
  only_terminal[N] = 2.0;
  CHECK(std::abs(objective(zero, only_terminal) - base - 2.0 * state_terminal) <= tol);
}

TEST_CASE("raw quaternion: the model rows do not depend on |quat| and the chain rule sees it", "[derivatives]") {
  Fixture f = makeFixture({"quadruped", false}, 3);
  const ocp::Layout& L = f.problem->layout;
  Eigen::VectorXd x = f.x, g1, g2;
  f.nlp->evaluateConstraints(x, g1);
  const int k = 2;  // scale the quaternion of node 2: its dynamics and contact rows are invariant
  x.segment<4>(L.quaternion(k)) *= 1.7;
  f.nlp->evaluateConstraints(x, g2);
  for (int r = 0; r < L.dynamicsRows(); ++r) CHECK(g2[L.dynamics(k) + r] == Approx(g1[L.dynamics(k) + r]).margin(1e-9));
  for (int c = 0; c < L.nc; ++c)
    for (int r = 0; r < 4; ++r) CHECK(g2[L.contact(k, c) + r] == Approx(g1[L.contact(k, c) + r]).margin(1e-12));
  // Hence the Jacobian of those rows along the quaternion itself is zero: (D_tangent * G) quat = 0
  // because vec(conj(n) * quat) = 0.
  const Eigen::MatrixXd J = f.nlp->denseJacobian(f.x);
  const Eigen::Vector4d quat = f.x.segment<4>(L.quaternion(k));
  double worst = 0.0;
  for (int r = 0; r < L.dynamicsRows(); ++r)
    worst = std::max(worst, std::abs(J.block(L.dynamics(k) + r, L.quaternion(k), 1, 4).row(0).dot(quat)));
  CHECK(worst <= 1e-9 * std::max(1.0, J.cwiseAbs().maxCoeff()));
}

TEST_CASE("Ipopt derivative_test (first order) detects no error", "[derivatives]") {
  for (const Case& c : {Case{"quadruped", false}, Case{"quadruped_arm", false}}) {
    Fixture f = makeFixture(c, 19);
    Ipopt::SmartPtr<ocp::OcpNlp> nlp = new ocp::OcpNlp(*f.problem);
    ocp::Reference ref = test::ShippedGait(f.robot, f.problem->model, kNodes, 0.01).at(kT0);
    for (std::size_t e = 0; e < ref.end_effector_active.size(); ++e) ref.end_effector_active[e] = true;
    nlp->setReference(ref);
    nlp->setInitialState(f.x.head(f.problem->layout.nx()));
    nlp->setStartingPoint(f.x, f.x, f.x, Eigen::VectorXd::Zero(f.problem->layout.numConstraints()), false);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    const std::string out = "/tmp/splitmpc_test_ocp_derivative_test_" + c.robot + ".txt";
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("output_file", out);
    app->Options()->SetIntegerValue("file_print_level", 4);
    app->Options()->SetStringValue("derivative_test", "first-order");
    app->Options()->SetStringValue("derivative_test_print_all", "no");
    app->Options()->SetNumericValue("point_perturbation_radius", 0.0);
    app->Options()->SetStringValue("fixed_variable_treatment", "make_parameter");
    app->Options()->SetIntegerValue("max_iter", 0);
    REQUIRE(app->Initialize() == Ipopt::Solve_Succeeded);
    app->OptimizeTNLP(nlp);
    std::ifstream in(out);
    std::stringstream text;
    text << in.rdbuf();
    std::remove(out.c_str());
    const std::string s = text.str();
    INFO(c.robot << ":\n" << s.substr(0, 3000));
    // Ipopt's checker: forward differences with relative step 1e-8, an entry is an error when
    // its relative deviation exceeds derivative_test_tol = 1e-4 (relative to max(|approx|, 1), as
    // Ipopt 3.11 counted: test::derivativeCheckerErrors).
    CHECK(s.find("Starting derivative checker for first derivatives") != std::string::npos);
    const std::vector<std::string> errors = test::derivativeCheckerErrors(s);
    INFO(errors.size() << " errors, the first: " << (errors.empty() ? "" : errors.front()));
    CHECK(errors.empty());
  }
}

TEST_CASE("coupling prices match central differences of the base rows times their multipliers", "[derivatives]") {
  // Front subsystem with non-zero parameters, seeded random point and base-row multipliers. The
  // prices are mu^T d(base rows)/d(quantity) for every joint (angle, velocity, acceleration),
  // contact force and base coordinate; compared with central differences (step 1e-6) of mu^T g
  // with respect to the parameters (others' quantities), the own variables (own joints, forces,
  // base) through the base rows only. Tolerance 1e-6 relative to the largest price (the central
  // differences of these smooth rows are accurate to ~1e-9 here). The own variables are checked
  // (the others' quantities use the same columns of the same derivatives; their prices were also
  // checked by central differences in the parameters while this was written: 2.7e-9 of 0.29).
  Fixture f = makeFixture({"quadruped", true}, 11);
  const ocp::OcpProblem& p = *f.problem;
  const ocp::Layout& L = p.layout;
  std::mt19937 rng(12);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd mu = Eigen::VectorXd::Zero(L.numConstraints());
  for (int k = 0; k < L.N; ++k)
    for (int r = 0; r < 6; ++r) mu[L.dynamics(k) + r] = n(rng);
  ocp::BaseRowPrices pr = ocp::makeBaseRowPrices(p);
  f.nlp->baseRowPrices(f.x, mu, pr);
  const double h = 1e-6;
  auto lagrangian = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd gv;
    f.nlp->evaluateConstraints(x, gv);
    return mu.dot(gv);
  };
  double worst = 0.0, largest = 0.0;
  auto check = [&](double fd, double price) {
    worst = std::max(worst, std::fabs(fd - price));
    largest = std::max(largest, std::fabs(price));
  };
  // Own variables: joints (angle, velocity: the velocity enters q-rows of k and a-rows of k-1, k),
  // forces and base coordinates, through x.
  const double inv_dt = 1.0 / p.settings.dt;
  for (int k = 1; k < L.N; ++k) {
    for (int a = 0; a < L.nj; ++a) {
      const int j = p.subsystem.joints[static_cast<std::size_t>(a)];
      Eigen::VectorXd xp = f.x, xm = f.x;
      xp[L.jointPosition(k, a)] += h;
      xm[L.jointPosition(k, a)] -= h;
      check((lagrangian(xp) - lagrangian(xm)) / (2 * h), pr.q(j, k));
      xp = f.x;
      xm = f.x;
      xp[L.jointVelocity(k, a)] += h;
      xm[L.jointVelocity(k, a)] -= h;
      check((lagrangian(xp) - lagrangian(xm)) / (2 * h), pr.v(j, k) + (pr.a(j, k - 1) - pr.a(j, k)) * inv_dt);
    }
    for (int c = 0; c < L.nc; ++c)
      for (int d = 0; d < 3; ++d) {
        const int cg = p.subsystem.contacts[static_cast<std::size_t>(c)];
        Eigen::VectorXd xp = f.x, xm = f.x;
        xp[L.lambda(k, c) + d] += h;
        xm[L.lambda(k, c) + d] -= h;
        check((lagrangian(xp) - lagrangian(xm)) / (2 * h), pr.forces(3 * cg + d, k));
      }
    for (int d = 0; d < 7; ++d) {
      Eigen::VectorXd xp = f.x, xm = f.x;
      xp[L.q(k) + d] += h;
      xm[L.q(k) + d] -= h;
      // The integration rows also depend on q_k: only the base rows of interval k are priced.
      Eigen::VectorXd gp, gm;
      f.nlp->evaluateConstraints(xp, gp);
      f.nlp->evaluateConstraints(xm, gm);
      double fd = 0.0;
      for (int r = 0; r < 6; ++r) fd += mu[L.dynamics(k) + r] * (gp[L.dynamics(k) + r] - gm[L.dynamics(k) + r]) / (2 * h);
      check(fd, pr.base_q(d, k));
    }
  }
  INFO("worst |central difference - price| " << worst << " of the largest price " << largest);
  CHECK(largest > 1.0);  // the check is not vacuous
  CHECK(worst <= 1e-6 * largest);
}
