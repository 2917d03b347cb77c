// The exact Lagrangian Hessian option (hessian: exact): eval_h against central differences of the
// analytical gradient of the Lagrangian (obj_factor grad f + J^T lambda, through eval_grad_f and
// denseJacobian) at seeded random points and multipliers, its declared structure (lower triangle,
// no duplicates, every non-zero of the differences inside it), Ipopt's second-order
// derivative_test, and a standing solve reaching the same plan as the Gauss-Newton default.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

#include <coin-or/IpIpoptApplication.hpp>

#include "common/gait_reference.hpp"
#include "ocp_test_util.hpp"
#include "ocp/ocp_nlp.hpp"
#include "ocp/partition.hpp"
#include "ocp/solver.hpp"
#include "ocp/subsystem.hpp"

using namespace splitmpc;

namespace {

constexpr int kNodes = 4;
// As in test_derivatives: LF/RH touch down at node 2, RF/LH in stance, so swing, touch-down and
// stance contact rows and swing-foot residuals all appear.
constexpr double kT0 = 0.98 / 1.35;

struct Case {
  std::string robot;
  bool half = false;  // the "front" subsystem of config/partitions/quadruped_front_hind.yaml
  bool sharing = false;  // with base-row share variables (ADMM wrench_sharing)
};

std::string caseName(const Case& c) {
  return c.robot + (c.half ? (c.sharing ? " (front of quadruped_front_hind, wrench sharing)" : " (front of quadruped_front_hind)")
                           : " (centralized)");
}

struct Fixture {
  model::RobotDescription robot;
  std::unique_ptr<ocp::OcpProblem> problem;
  Ipopt::SmartPtr<ocp::OcpNlp> nlp;
  Eigen::VectorXd x, lambda;  // n, m
};

/// An exact-Hessian NLP with a trot schedule (and an active, displaced end-effector target for
/// the arm robot) at a seeded random point; for the half subsystem, random parameters and ADMM
/// terms as well. Multipliers N(0, 1) per row.
Fixture makeFixture(const Case& c, int nodes, unsigned seed) {
  Fixture f;
  f.robot = model::loadRobotDescription(test::robotYaml(c.robot));
  const model::Model model = model::buildModel(f.robot);
  ocp::Subsystem sub = ocp::centralized(model);
  if (c.half) {
    const std::vector<ocp::Subsystem> parts = ocp::loadPartition(ocp::partitionPath("quadruped_front_hind"), f.robot);
    sub = parts.at(0);
  }
  ocp::OcpSettings settings = test::settingsWithNodes(nodes);
  settings.hessian = ocp::HessianMode::Exact;
  settings.linear_solver = ocp::LinearSolver::Mumps;  // the Riccati path takes the Gauss-Newton Hessian only
  settings.base_share = c.sharing;
  f.problem = std::make_unique<ocp::OcpProblem>(f.robot, sub, settings);
  f.nlp = new ocp::OcpNlp(*f.problem);
  ocp::Reference ref = test::ShippedGait(f.robot, f.problem->model, nodes, 0.01).at(kT0);
  for (std::size_t e = 0; e < ref.end_effector_active.size(); ++e) {
    ref.end_effector_active[e] = true;
    ref.end_effector_position[e].row(0).array() += 0.1;
  }
  f.nlp->setReference(ref);
  std::mt19937 rng(seed);
  f.x = test::randomPoint(*f.problem, f.robot.nominalConfiguration(), rng);
  std::normal_distribution<double> n(0.0, 1.0);
  if (c.half) {
    ocp::OcpParameters par = ocp::makeParameters(*f.problem);
    for (Eigen::Index i = 0; i < par.other_q.size(); ++i) par.other_q.data()[i] = 0.3 * n(rng);
    for (Eigen::Index i = 0; i < par.other_v.size(); ++i) par.other_v.data()[i] = n(rng);
    for (Eigen::Index i = 0; i < par.other_a.size(); ++i) par.other_a.data()[i] = n(rng);
    for (Eigen::Index i = 0; i < par.other_forces.size(); ++i) par.other_forces.data()[i] = 20.0 * n(rng);
    const int N = f.problem->layout.N;
    for (int k = 0; k <= N; ++k) {
      par.twist_weight[k] = 3.0 * (1.0 + 3.0 * k / N);    // a weight growing over the horizon
      par.state_weight[k] = k == N ? 0.125 : 0.5;         // another at the terminal node
    }
    for (Eigen::Index i = 0; i < par.twist_target.size(); ++i) par.twist_target.data()[i] = n(rng);
    for (Eigen::Index i = 0; i < par.state_target.size(); ++i) par.state_target.data()[i] = n(rng);
    // Scaled own forces in the base rows, falling from 2 over the horizon.
    for (int k = 0; k < N; ++k) par.base_force_scale[k] = 2.0 - 0.5 * k / N;
    for (Eigen::Index i = 0; i < par.base_force_reference.size(); ++i) par.base_force_reference.data()[i] = 20.0 * n(rng);
    for (Eigen::Index i = 0; i < par.share_offset.size(); ++i) par.share_offset.data()[i] = 0.1 * n(rng);
    for (Eigen::Index i = 0; i < par.share_target.size(); ++i) par.share_target.data()[i] = 0.1 * n(rng);
    par.share_tracking_weight = c.sharing ? 30.0 : 0.0;
    for (int k = 0; k < f.problem->layout.N; ++k)
      for (int r = 0; r < f.problem->layout.ns; ++r) f.x[f.problem->layout.share(k, r)] = 0.1 * n(rng);
    f.nlp->setParameters(par);
  }
  f.nlp->setInitialState(f.x.head(f.problem->layout.nx()));
  f.lambda.resize(f.problem->layout.numConstraints());
  for (Eigen::Index i = 0; i < f.lambda.size(); ++i) f.lambda[i] = n(rng);
  return f;
}

/// grad_x (obj_factor f + lambda^T g) from the analytical gradient and Jacobian.
Eigen::VectorXd lagrangianGradient(ocp::OcpNlp& nlp, const Eigen::VectorXd& x, double obj_factor,
                                   const Eigen::VectorXd& lambda) {
  Eigen::VectorXd grad(x.size());
  nlp.eval_grad_f(static_cast<int>(x.size()), x.data(), true, grad.data());
  return obj_factor * grad + nlp.denseJacobian(x).transpose() * lambda;
}

}  // namespace

TEST_CASE("exact Hessian matches central differences of the Lagrangian gradient", "[hessian]") {
  for (const Case& c : {Case{"quadruped", false}, Case{"quadruped", true}, Case{"quadruped", true, true},
                        Case{"quadruped_arm", false}}) {
    Fixture f = makeFixture(c, kNodes, 23);
    const Eigen::VectorXd& x = f.x;
    const int n = static_cast<int>(x.size()), m = static_cast<int>(f.lambda.size());
    const double obj_factor = 0.7;

    // Structure: as reported to Ipopt, lower triangle, no duplicates.
    Ipopt::Index n_info, m_info, nnz_jac, nnz_h;
    Ipopt::TNLP::IndexStyleEnum style;
    REQUIRE(f.nlp->get_nlp_info(n_info, m_info, nnz_jac, nnz_h, style));
    const int nnz = f.nlp->hessianNonZeros();
    CHECK(nnz_h == nnz);
    std::vector<int> iRow(static_cast<std::size_t>(nnz)), jCol(static_cast<std::size_t>(nnz));
    std::vector<double> val(static_cast<std::size_t>(nnz));
    REQUIRE(f.nlp->eval_h(n, nullptr, false, obj_factor, m, f.lambda.data(), true, nnz, iRow.data(), jCol.data(), nullptr));
    REQUIRE(f.nlp->eval_h(n, x.data(), true, obj_factor, m, f.lambda.data(), true, nnz, nullptr, nullptr, val.data()));
    std::set<std::pair<int, int>> entries;
    bool lower = true;
    for (int e = 0; e < nnz; ++e) {
      const auto eu = static_cast<std::size_t>(e);
      lower = lower && iRow[eu] >= jCol[eu] && jCol[eu] >= 0 && iRow[eu] < n;
      entries.insert({iRow[eu], jCol[eu]});
    }
    CHECK(lower);
    CHECK(entries.size() == static_cast<std::size_t>(nnz));

    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
    Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> declared =
        Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(n, n, false);
    for (int e = 0; e < nnz; ++e) {
      const int r = iRow[static_cast<std::size_t>(e)], col = jCol[static_cast<std::size_t>(e)];
      H(r, col) = H(col, r) = val[static_cast<std::size_t>(e)];
      declared(r, col) = declared(col, r) = true;
    }
    Eigen::MatrixXd Hfd(n, n);
    Eigen::VectorXd xp = x;
    // Step 1e-6 on an analytical gradient: truncation ~ h^2 |d3 L| (~1e-12 * 1e4) and round-off
    // ~ eps |grad L| / h (~2e-16 * 1e4 / 1e-6 = 2e-6) against Hessian entries up to ~1e4..1e5.
    const double h = 1e-6;
    for (int i = 0; i < n; ++i) {
      xp[i] = x[i] + h;
      const Eigen::VectorXd gp = lagrangianGradient(*f.nlp, xp, obj_factor, f.lambda);
      xp[i] = x[i] - h;
      const Eigen::VectorXd gm = lagrangianGradient(*f.nlp, xp, obj_factor, f.lambda);
      xp[i] = x[i];
      Hfd.col(i) = (gp - gm) / (2 * h);
    }
    const double scale = std::max(1.0, H.cwiseAbs().maxCoeff());
    const double err = (H - Hfd).cwiseAbs().maxCoeff();
    double outside = 0.0;
    for (int r = 0; r < n; ++r)
      for (int col = 0; col < n; ++col)
        if (!declared(r, col)) outside = std::max(outside, std::abs(Hfd(r, col)));
    // The curvature the default leaves out is really there (the test can tell GN from exact).
    const double asym = (Hfd - Hfd.transpose()).cwiseAbs().maxCoeff();
    WARN(caseName(c) << ": n " << n << ", nnz " << nnz << ", max |H| " << scale << ", max |H - H_fd| " << err
                     << ", largest difference outside the structure " << outside << ", asymmetry of H_fd " << asym);
    // 1e-8 relative to the largest entry (3e-4 absolute for entries of 3e4): a hundred times the
    // measured difference noise (~3e-6 absolute, as estimated above) and far below a wrong or
    // missing term: terms that were dropped while this was written showed up at 0.3..1.8 (1e-5
    // relative), which a looser 1e-5 would have let through.
    CHECK(err <= 1e-8 * scale);
    CHECK(outside <= 1e-8 * scale);
  }
}

TEST_CASE("exact Hessian: the constraint and point-residual curvature is present", "[hessian]") {
  // The same point through the Gauss-Newton default: the two Hessians must differ by far more
  // than round-off (otherwise the comparison above could not tell them apart).
  Fixture f = makeFixture({"quadruped_arm", false}, kNodes, 29);
  const int n = static_cast<int>(f.x.size()), m = static_cast<int>(f.lambda.size());
  const Eigen::VectorXd gp = lagrangianGradient(*f.nlp, f.x, 1.0, f.lambda);
  ocp::OcpSettings gn_settings = f.problem->settings;
  gn_settings.hessian = ocp::HessianMode::GaussNewton;
  const ocp::OcpProblem gn_problem(f.robot, f.problem->subsystem, gn_settings);
  ocp::OcpNlp gn(gn_problem);
  gn.setReference(test::ShippedGait(f.robot, gn_problem.model, kNodes, 0.01).at(kT0));
  auto dense = [n, m](ocp::OcpNlp& nlp, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda) {
    const int nnz = nlp.hessianNonZeros();
    std::vector<int> iRow(static_cast<std::size_t>(nnz)), jCol(static_cast<std::size_t>(nnz));
    std::vector<double> val(static_cast<std::size_t>(nnz));
    nlp.eval_h(n, nullptr, false, 1.0, m, lambda.data(), true, nnz, iRow.data(), jCol.data(), nullptr);
    nlp.eval_h(n, x.data(), true, 1.0, m, lambda.data(), true, nnz, nullptr, nullptr, val.data());
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t e = 0; e < val.size(); ++e) H(iRow[e], jCol[e]) = H(jCol[e], iRow[e]) = val[e];
    return H;
  };
  // Zero multipliers and a standing reference: no constraint or point curvature, both agree.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m);
  const ocp::Reference stand = ocp::standingReference(f.robot, f.problem->model, kNodes);
  f.nlp->setReference(stand);
  gn.setReference(stand);
  const Eigen::MatrixXd He0 = dense(*f.nlp, f.x, zero), Hg0 = dense(gn, f.x, zero);
  const double scale = std::max(1.0, Hg0.cwiseAbs().maxCoeff());
  INFO("standing, lambda = 0: max |H_exact - H_GN| = " << (He0 - Hg0).cwiseAbs().maxCoeff() << ", max |H| " << scale);
  // Same Gauss-Newton terms summed in the same order: equal to round-off.
  CHECK((He0 - Hg0).cwiseAbs().maxCoeff() <= 1e-12 * scale);
  // Random multipliers: the constraint curvature is of the order of the entries.
  const Eigen::MatrixXd He1 = dense(*f.nlp, f.x, f.lambda);
  INFO("random lambda: max |H_exact - H_GN| = " << (He1 - Hg0).cwiseAbs().maxCoeff());
  CHECK((He1 - Hg0).cwiseAbs().maxCoeff() >= 1e-2 * scale);
}

TEST_CASE("Ipopt derivative_test (second order) detects no error with the exact Hessian", "[hessian]") {
  // Two intervals: Ipopt's checker compares, for the objective and each of the m rows, n
  // perturbed gradients against a linear search of the whole Hessian structure (O(m n^2 nnz)),
  // minutes at N = 5; N = 2 still has swing, touch-down and stance rows (kT0).
  constexpr int nodes = 2;
  Fixture f = makeFixture({"quadruped", false}, nodes, 31);
  f.nlp->setStartingPoint(f.x, f.x, f.x, f.lambda, false);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  const std::string out = "/tmp/splitmpc_test_ocp_hessian_derivative_test.txt";
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("output_file", out);
  app->Options()->SetIntegerValue("file_print_level", 4);
  app->Options()->SetStringValue("hessian_approximation", "exact");
  app->Options()->SetStringValue("derivative_test", "second-order");
  app->Options()->SetStringValue("derivative_test_print_all", "no");
  app->Options()->SetNumericValue("point_perturbation_radius", 0.0);
  app->Options()->SetStringValue("fixed_variable_treatment", "make_parameter");
  app->Options()->SetIntegerValue("max_iter", 0);
  REQUIRE(app->Initialize() == Ipopt::Solve_Succeeded);
  app->OptimizeTNLP(f.nlp);
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  std::remove(out.c_str());
  const std::string s = text.str();
  INFO(s.substr(0, 4000));
  // The second-order part ran (its header is printed) and found nothing: forward differences of
  // the gradients with relative step 1e-8, an error is a relative deviation above
  // derivative_test_tol = 1e-4 (relative to max(|approx|, 1), as Ipopt 3.11 counted:
  // test::derivativeCheckerErrors).
  CHECK(s.find("second derivatives") != std::string::npos);
  const std::vector<std::string> errors = test::derivativeCheckerErrors(s);
  INFO(errors.size() << " errors, the first: " << (errors.empty() ? "" : errors.front()));
  CHECK(errors.empty());
}

TEST_CASE("standing: the exact Hessian reaches the Gauss-Newton plan", "[hessian][standing]") {
  constexpr int nodes = 10;
  const model::RobotDescription robot = model::loadRobotDescription(test::robotYaml("quadruped"));
  const model::Model model = model::buildModel(robot);
  std::mt19937 rng(8);
  Eigen::VectorXd q0, v0;
  test::perturbedStanding(robot, model, 0.02, 0.03, 0.05, rng, q0, v0);
  const ocp::Reference ref = ocp::standingReference(robot, model, nodes);
  auto solve = [&](ocp::HessianMode mode, ocp::SolveResult& r) {
    ocp::OcpSettings s = test::settingsWithNodes(nodes);
    s.hessian = mode;
    if (mode != ocp::HessianMode::GaussNewton) s.linear_solver = ocp::LinearSolver::Mumps;
    s.tol = 1e-9;  // tight, so that both plans sit on the same optimum to well below the tolerance below
    const ocp::OcpProblem problem(robot, ocp::centralized(model), s);
    ocp::SubsystemSolver solver(problem);
    r = solver.solve(q0, v0, ref, ocp::makeParameters(problem), ocp::StartMode::Cold);
    return Eigen::VectorXd(solver.solution());
  };
  ocp::SolveResult rg, re;
  const Eigen::VectorXd xg = solve(ocp::HessianMode::GaussNewton, rg);
  const Eigen::VectorXd xe = solve(ocp::HessianMode::Exact, re);
  const ocp::Layout L(nodes, model.nj, static_cast<int>(model.contact_frames.size()));
  double state = 0.0, input = 0.0;
  for (int k = 0; k <= nodes; ++k) {
    state = std::max(state, (xe.segment(L.x(k), L.nx()) - xg.segment(L.x(k), L.nx())).cwiseAbs().maxCoeff());
    if (k < nodes) input = std::max(input, (xe.segment(L.u(k), L.nu()) - xg.segment(L.u(k), L.nu())).cwiseAbs().maxCoeff());
  }
  WARN("Gauss-Newton: status " << rg.status << ", " << rg.iterations << " iterations, " << rg.solve_seconds
                               << " s; exact: status " << re.status << ", " << re.iterations << " iterations, "
                               << re.solve_seconds << " s; max |x_exact - x_GN|: states " << state
                               << ", torques and forces " << input << "; objectives " << rg.objective << " vs "
                               << re.objective);
  CHECK(rg.status == Ipopt::Solve_Succeeded);
  CHECK(re.status == Ipopt::Solve_Succeeded);
  CHECK(re.primal_infeasibility <= 1e-6);
  // Same NLP, same optimum: states (m, rad, m/s, rad/s) within 1e-5 and torques/forces (Nm, N)
  // within 1e-3, well above what a 1e-9 stopping tolerance leaves and well below the distance of
  // a different plan (the perturbation is 2 cm / 0.03 rad).
  CHECK(state <= 1e-5);
  CHECK(input <= 1e-3);
  CHECK(re.objective == Approx(rg.objective).epsilon(1e-8));
}

