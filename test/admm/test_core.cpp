// ADMM core without solvers: settings errors, the reduced decision variables per node (paper:
// 61 / 37 / 31), consensus and dual arithmetic, residuals, shift;
// and determinism of the in-process driver (two runs give bitwise equal iterates).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <unistd.h>

#include "admm/in_process_transport.hpp"
#include "admm_test_util.hpp"
#include "common/gait_reference.hpp"
#include "model/config_error.hpp"
#include "ocp/ocp_nlp.hpp"

using namespace splitmpc;

namespace {

std::string settingsError(const std::string& text) {
  const std::string path = "/tmp/splitmpc_admm_settings_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << text;
  std::string m;
  try {
    admm::loadAdmmSettings(path);
  } catch (const ConfigError& e) {
    m = e.what();
  }
  std::remove(path.c_str());
  REQUIRE(m.rfind(path + ": ", 0) == 0);
  return m.substr(path.size() + 2);
}

struct Problems {
  model::RobotDescription robot;
  std::vector<std::unique_ptr<ocp::OcpProblem>> owned;
  std::vector<const ocp::OcpProblem*> ptrs;
  Problems(const std::string& name, const std::string& partition, int nodes) : robot(test::loadRobot(name)) {
    for (const auto& s : ocp::loadPartition(ocp::partitionPath(partition), robot)) {
      owned.push_back(std::make_unique<ocp::OcpProblem>(robot, s, test::ocpSettings(nodes)));
      ptrs.push_back(owned.back().get());
    }
  }
};

/// Random iterates of the right sizes (seeded).
std::vector<admm::SubsystemIterate> randomIterates(const std::vector<const ocp::OcpProblem*>& problems, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<admm::SubsystemIterate> out;
  for (const auto* pr : problems) {
    Eigen::VectorXd x(pr->layout.numVariables());
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = n(rng);
    admm::SubsystemIterate it;
    admm::extractIterate(*pr, x, it);
    out.push_back(it);
  }
  return out;
}
std::vector<admm::SubsystemIterate> randomIterates(const Problems& p, std::mt19937& rng) { return randomIterates(p.ptrs, rng); }

}  // namespace

TEST_CASE("core: the settings' defaults are config/admm.yaml's values, and the paper's file differs", "[core]") {
  const admm::AdmmSettings d, shipped = test::admmSettings(), paper = test::paperSettings();
  auto same = [](const admm::AdmmSettings& a, const admm::AdmmSettings& b) {
    return a.rho == b.rho && a.rho_tail_scale == b.rho_tail_scale && a.sigma == b.sigma &&
           a.sigma_terminal_scale == b.sigma_terminal_scale && a.epsilon == b.epsilon &&
           a.max_iterations == b.max_iterations && a.ipopt_iterations == b.ipopt_iterations &&
           a.dual_step == b.dual_step &&
           a.accept_infeasibility == b.accept_infeasibility && a.coupling_relaxation == b.coupling_relaxation &&
           a.split_base_cost == b.split_base_cost && a.free_contactless_base == b.free_contactless_base &&
           a.coupling_prices == b.coupling_prices && a.share_base_correction == b.share_base_correction &&
           a.wrench_sharing == b.wrench_sharing &&
           a.share_weight == b.share_weight;
  };
  CHECK(same(d, shipped));
  CHECK_FALSE(same(d, paper));
  // The paper's Algorithm 1: replicated base rows with split base weights, one rho and one Newton step.
  CHECK_FALSE(paper.wrench_sharing);
  CHECK(paper.split_base_cost);
  CHECK(paper.rho_tail_scale == 1.0);
  CHECK(paper.dual_step == 1.0);
  CHECK(paper.ipopt_iterations == 1);
}

TEST_CASE("core: settings are validated with file, key, value and expectation", "[core]") {
  const admm::AdmmSettings s = test::admmSettings();
  CHECK(s.rho > 0.0);
  CHECK(s.ipopt_iterations == 3);  // config/admm.yaml: three per ADMM iteration
  // The paper's two robots take 1 (their YAML's tuning.ipopt_iterations); a robot without the key
  // keeps the file's.
  model::RobotDescription quadruped = test::loadRobot("quadruped");
  CHECK(admm::forRobot(s, quadruped).ipopt_iterations == 1);
  CHECK(admm::forRobot(s, test::loadRobot("quadruped_arm")).ipopt_iterations == 1);
  quadruped.ipopt_iterations.reset();
  CHECK(admm::forRobot(s, quadruped).ipopt_iterations == 3);
  // anymal_c's YAML sets its share weight (tuning.share_weight); the others keep the file's.
  const model::RobotDescription anymal_c = test::loadRobot("anymal_c");
  REQUIRE(anymal_c.share_weight.has_value());
  CHECK(admm::forRobot(s, anymal_c).share_weight == *anymal_c.share_weight);
  CHECK(*anymal_c.share_weight != s.share_weight);
  CHECK(admm::forRobot(s, anymal_c).rho == s.rho);
  CHECK(admm::forRobot(s, quadruped).share_weight == s.share_weight);
  CHECK(s.sigma_terminal_scale == 0.0);  // config/admm.yaml: no proximal term at the terminal node (the paper: 1)
  CHECK(s.dual_step == 1.6);             // config/admm.yaml: Glowinski's longer dual step (the paper: 1)
  CHECK(settingsError("rho: -1\n") == "rho: -1 is not positive (expected rho > 0)");
  CHECK(settingsError("max_iterations: 2.5\n") == "max_iterations (line 1): 2.5 is not an integer (expected an integer)");
  CHECK(settingsError("rhoo: 1\n") ==
        "rhoo (line 1): unknown key (expected one of: rho, rho_tail_scale, sigma, sigma_terminal_scale, epsilon, max_iterations, ipopt_iterations, "
        "dual_step, accept_infeasibility, coupling_relaxation, split_base_cost, free_contactless_base, coupling_prices, share_base_correction, wrench_sharing, share_weight)");
  // The retired options are unknown keys now.
  CHECK(settingsError("over_relaxation: 1.0\n").find("over_relaxation (line 1): unknown key") == 0);
  CHECK(settingsError("adaptive_rho: {enabled: false}\n").find("adaptive_rho (line 1): unknown key") == 0);
  CHECK(settingsError("share_correction_fade: 1.0\n").find("share_correction_fade (line 1): unknown key") == 0);
  CHECK(settingsError("wrench_sharing: yes\n") == "wrench_sharing (line 1): 'yes' is not a boolean (expected true or false)");
  CHECK(settingsError("coupling_relaxation: 0\n") == "coupling_relaxation: 0 is outside (0, 1] (expected beta in (0, 1])");
  CHECK(settingsError("rho_tail_scale: 0.5\n") ==
        "rho_tail_scale: 0.5 is below 1 (expected the factor of rho at the last node, >= 1)");
  CHECK(settingsError("sigma: .inf\n") == "sigma (line 1): '.inf' is not finite (expected a finite number)");
  CHECK(settingsError("dual_step: 1.62\n") ==
        "dual_step: 1.62 is outside (0, 1.6180...) (expected theta in (0, (1 + sqrt 5) / 2))");
  CHECK(settingsError("dual_step: 0\n") == "dual_step: 0 is outside (0, 1.6180...) (expected theta in (0, (1 + sqrt 5) / 2))");
  CHECK(settingsError("sigma_terminal_scale: -0.5\n") ==
        "sigma_terminal_scale: -0.5 is not a finite number >= 0 (expected the factor of sigma at the terminal node, >= 0)");
}

TEST_CASE("core: rho_tail_scale: consensus weight per node, dual residual, shift keeps rho_k y_k", "[core]") {
  const int N = 6;
  const Problems p("quadruped", "quadruped_front_hind", N);
  std::mt19937 rng(11);
  const std::vector<admm::SubsystemIterate> it0 = randomIterates(p, rng), it1 = randomIterates(p, rng);
  admm::AdmmSettings s = test::paperSettings();
  s.rho = 10.0;
  s.rho_tail_scale = 4.0;
  s.sigma_terminal_scale = 0.25;
  s.coupling_relaxation = 1.0;
  admm::AdmmCore core(p.ptrs, s);
  core.initialize(it0);
  const Eigen::MatrixXd z0 = core.consensus();
  const admm::Residuals r = core.update(it1);
  // rho_k = 10 (1 + 3 k / 6): 10 at node 0, 25 at node 3, 40 at node 6.
  CHECK(admm::consensusScale(4.0, 0, N) == 1.0);
  CHECK(admm::consensusScale(4.0, 3, N) == 2.5);
  CHECK(admm::consensusScale(4.0, N, N) == 4.0);
  double dual2 = 0.0;
  for (int k = 0; k <= N; ++k) dual2 += std::pow(10.0 * (1.0 + 0.5 * k), 2) * (core.consensus().col(k) - z0.col(k)).squaredNorm();
  CHECK(r.dual == Approx(std::sqrt(2.0 * dual2)).epsilon(1e-12));
  ocp::OcpParameters par;
  core.parameters(0, par);
  // Handed on to the local solve as per-node weights: rho_k, and sigma except sigma * 0.25 at node N.
  for (int k = 0; k <= N; ++k) CHECK(par.twist_weight[k] == 10.0 * (1.0 + 0.5 * k));
  for (int k = 0; k < N; ++k) CHECK(par.state_weight[k] == s.sigma);
  CHECK(par.state_weight[N] == s.sigma * 0.25);
  // Shift: node k < N - 1 takes node k + 1's scaled dual times rho_{k+1} / rho_k (the unscaled dual
  // kept); the last interior node and the terminal node keep theirs.
  const Eigen::MatrixXd y_before = core.dual(1);
  REQUIRE(y_before.norm() > 0.1);  // random iterates: the duals are not zero after one update
  REQUIRE((y_before.col(N - 1) - y_before.col(N)).norm() > 0.01);  // so that keeping node N - 1 shows
  core.shift();
  for (int k = 0; k + 1 < N; ++k)
    CHECK((admm::consensusScale(4.0, k, N) * core.dual(1).col(k) - admm::consensusScale(4.0, k + 1, N) * y_before.col(k + 1)).norm() <=
          1e-12 * y_before.norm());
  CHECK((core.dual(1).col(N - 1) - y_before.col(N - 1)).norm() == 0.0);
  CHECK((core.dual(1).col(N) - y_before.col(N)).norm() == 0.0);
}

TEST_CASE("core: reduced decision variables per node beside the paper's", "[core]") {
  const Problems q("quadruped", "quadruped_front_hind", 10), qa("quadruped_arm", "quadruped_arm_front_hind_arm", 10);
  const ocp::OcpProblem central(q.robot, ocp::centralized(q.owned[0]->model), test::ocpSettings(10));
  std::vector<const ocp::OcpProblem*> all = {&central};
  all.insert(all.end(), q.ptrs.begin(), q.ptrs.end());
  all.insert(all.end(), qa.ptrs.begin(), qa.ptrs.end());
  std::ostringstream os;
  admm::printVariables(os, all);
  WARN(os.str());
  CHECK(central.layout.nodeStride() == 61);  // the paper: 61 centralized
  CHECK(q.ptrs[0]->layout.nodeStride() == 37);  // 37 per half quadruped
  CHECK(q.ptrs[1]->layout.nodeStride() == 37);
  CHECK(qa.ptrs[0]->layout.nodeStride() == 37);
  CHECK(qa.ptrs[2]->layout.nodeStride() == 31);  // 31 for the arm
  CHECK(os.str().find("quadruped_arm / arm: per node: q 13 + v 12 + tau 6 + lambda 0 = 31 variables; paper: 31 (arm)") !=
        std::string::npos);
}

TEST_CASE("core: consensus, scaled duals, dual step, residuals and shift", "[core]") {
  const Problems p("quadruped_arm", "quadruped_arm_front_hind_arm", 6);
  std::mt19937 rng(3);
  const std::vector<admm::SubsystemIterate> it0 = randomIterates(p, rng), it1 = randomIterates(p, rng);
  admm::AdmmSettings s = test::paperSettings();
  s.rho = 10.0;
  s.coupling_relaxation = 1.0;
  admm::AdmmCore core(p.ptrs, s);
  core.initialize(it0);
  const Eigen::MatrixXd z0 = (it0[0].twist + it0[1].twist + it0[2].twist) / 3.0;
  // Exact arithmetic on the same operations in the same order: 1e-12 covers reassociation only.
  CHECK((core.consensus() - z0).norm() <= 1e-12);
  const admm::Residuals r = core.update(it1);
  Eigen::MatrixXd w[3], z = Eigen::MatrixXd::Zero(6, 7);
  for (int i = 0; i < 3; ++i) {
    w[i] = it1[static_cast<std::size_t>(i)].twist;
    z += w[i] / 3.0;
  }
  CHECK((core.consensus() - z).norm() <= 1e-12);
  double primal2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    CHECK((core.dual(i) - (w[i] - z)).norm() <= 1e-12);
    primal2 += (it1[static_cast<std::size_t>(i)].twist - z).squaredNorm();
  }
  CHECK(r.primal == Approx(std::sqrt(primal2)).epsilon(1e-12));
  CHECK(r.dual == Approx(10.0 * std::sqrt(3.0) * (z - z0).norm()).epsilon(1e-12));
  const double pair = std::sqrt((it1[0].twist - it1[1].twist).squaredNorm() + (it1[0].twist - it1[2].twist).squaredNorm() +
                                (it1[1].twist - it1[2].twist).squaredNorm());
  CHECK(r.pairwise == Approx(pair).epsilon(1e-12));
  // Dual step theta 1.3: y1_i = theta (v1_i - z1); a second update from these non-zero
  // duals: z2 = mean(v2_i + y1_i), y2_i = y1_i + theta (v2_i - z2).
  {
    admm::AdmmSettings st = s;
    st.dual_step = 1.3;
    admm::AdmmCore c4(p.ptrs, st);
    c4.initialize(it0);
    c4.update(it1);
    Eigen::MatrixXd z1 = Eigen::MatrixXd::Zero(6, 7), z2 = Eigen::MatrixXd::Zero(6, 7), y1[3];
    for (int i = 0; i < 3; ++i) z1 += it1[static_cast<std::size_t>(i)].twist / 3.0;
    for (int i = 0; i < 3; ++i) {
      y1[i] = 1.3 * (it1[static_cast<std::size_t>(i)].twist - z1);
      CHECK((c4.dual(i) - y1[i]).norm() <= 1e-12);
    }
    c4.update(it0);
    for (int i = 0; i < 3; ++i) z2 += (it0[static_cast<std::size_t>(i)].twist + y1[i]) / 3.0;
    CHECK((c4.consensus() - z2).norm() <= 1e-12);
    for (int i = 0; i < 3; ++i)
      CHECK((c4.dual(i) - y1[i] - 1.3 * (it0[static_cast<std::size_t>(i)].twist - z2)).norm() <= 1e-12);
  }
  // Parameters: the others' joints from their owners, twist target z - y_i with rho at every node
  // (the paper's rho_tail_scale 1), the own x as the proximal target with sigma at every node.
  ocp::OcpParameters par;
  core.parameters(2, par);  // the arm: every leg joint and all four contacts are "others"
  CHECK(par.other_q.rows() == 12);
  CHECK((par.other_q.topRows(6) - it1[0].q).norm() == 0.0);
  CHECK((par.other_forces.bottomRows(6) - it1[1].forces).norm() == 0.0);
  CHECK((par.twist_target - (core.consensus() - core.dual(2))).norm() == 0.0);
  CHECK((par.twist_weight.array() == 10.0).all());
  CHECK((par.state_target - it1[2].x).norm() == 0.0);
  CHECK((par.state_weight.array() == s.sigma).all());
  // Shift: node k <- k + 1, the last node kept; the duals of nodes 5 and 6 (N - 1, N) stay.
  const Eigen::MatrixXd z_before = core.consensus(), y_before = core.dual(1);
  core.shift();
  CHECK((core.consensus().leftCols(6) - z_before.rightCols(6)).norm() == 0.0);
  CHECK((core.consensus().col(6) - z_before.col(6)).norm() == 0.0);
  CHECK((core.dual(1).leftCols(5) - y_before.middleCols(1, 5)).norm() == 0.0);
  CHECK((core.dual(1).rightCols(2) - y_before.rightCols(2)).norm() == 0.0);

}

TEST_CASE("core: the centralized problem (one subsystem) carries neither the consensus nor the proximal term", "[core]") {
  const model::RobotDescription robot = test::loadRobot("quadruped");
  const ocp::OcpSettings os = test::ocpSettings(10);
  const admm::AdmmSettings as = test::admmSettings();
  REQUIRE(as.rho > 0.0);
  REQUIRE(as.sigma > 0.0);
  admm::AdmmDriver d(robot, {ocp::centralized(model::buildModel(robot))}, os, as);
  const model::Model& md = d.problem(0).model;
  const ocp::Reference ref = test::ShippedGait(robot, md, 10, os.dt).at(0.2);
  Eigen::VectorXd q = robot.nominalConfiguration(), v = Eigen::VectorXd::Zero(md.nv);
  REQUIRE(d.initialize(q, v, ref));
  d.iterate(q, v, ref);
  ocp::OcpParameters p = ocp::makeParameters(d.problem(0));
  d.core().parameters(0, p);
  CHECK(p.twist_weight.isZero(0.0));
  CHECK(p.state_weight.isZero(0.0));
  // The same core with two subsystems hands both terms on.
  admm::AdmmDriver d2(robot, ocp::loadPartition(ocp::partitionPath("quadruped_front_hind"), robot), os, as);
  REQUIRE(d2.initialize(q, v, ref));
  ocp::OcpParameters p2 = ocp::makeParameters(d2.problem(0));
  d2.core().parameters(0, p2);
  CHECK(p2.twist_weight[0] == as.rho);
  CHECK(p2.state_weight[0] == as.sigma);
}

TEST_CASE("core: the in-process driver is deterministic (bitwise equal iterates)", "[core]") {
  const model::RobotDescription robot = test::loadRobot("quadruped");
  const auto parts = ocp::loadPartition(ocp::partitionPath("quadruped_front_hind"), robot);
  const ocp::OcpSettings os = test::ocpSettings(10);
  std::vector<Eigen::MatrixXd> twists[2];
  std::vector<double> residuals[2];
  for (int run = 0; run < 2; ++run) {
    admm::AdmmDriver d(robot, parts, os, test::admmSettings());
    const model::Model& md = d.problem(0).model;
    const ocp::Reference ref = ocp::standingReference(robot, md, 10);
    Eigen::VectorXd q = robot.nominalConfiguration(), v = Eigen::VectorXd::Zero(md.nv);
    v[0] = 0.1;
    v[4] = -0.1;
    REQUIRE(d.initialize(q, v, ref));
    for (int n = 0; n < 4; ++n) residuals[run].push_back(d.iterate(q, v, ref).residuals.primal);
    for (int i = 0; i < d.size(); ++i) twists[run].push_back(d.core().iterate(i).twist);
  }
  for (int n = 0; n < 4; ++n) CHECK(residuals[0][static_cast<std::size_t>(n)] == residuals[1][static_cast<std::size_t>(n)]);
  for (std::size_t i = 0; i < twists[0].size(); ++i) CHECK((twists[0][i] - twists[1][i]).norm() == 0.0);
}

TEST_CASE("core: free_contactless_base frees the base rows of the arm only, and sets the prices flag", "[core]") {
  const model::RobotDescription robot = test::loadRobot("quadruped_arm");
  const auto parts = ocp::loadPartition(ocp::partitionPath("quadruped_arm_front_hind_arm"), robot);
  for (const bool free_base : {true, false}) {
    admm::AdmmSettings as = test::admmSettings();
    as.free_contactless_base = free_base;
    const ocp::OcpSettings local = admm::subsystemSettings(test::ocpSettings(4), parts, as);
    CHECK(local.base_row_prices == (as.coupling_prices || as.wrench_sharing));  // sharing uses the base prices
    for (const auto& s : parts) {
      const ocp::OcpProblem p(robot, s, local);
      ocp::OcpNlp nlp(p);
      nlp.setReference(ocp::standingReference(robot, p.model, 4));
      Eigen::VectorXd xl, xu, gl, gu;
      nlp.bounds(xl, xu, gl, gu);
      const bool expect_free = free_base && s.nc() == 0;
      for (int k = 0; k < 4; ++k)
        for (int r = 0; r < 6; ++r) {
          const int row = p.layout.dynamics(k) + r;
          INFO(s.name << " free_contactless_base " << free_base << " row " << row);
          CHECK((gl[row] < -1e18 && gu[row] > 1e18) == expect_free);
          CHECK((gl[row] == 0.0 && gu[row] == 0.0) == !expect_free);
        }
      // The joint rows are always imposed.
      CHECK(gl[p.layout.dynamics(0) + 6] == 0.0);
      CHECK(gu[p.layout.dynamics(0) + 6] == 0.0);
      // A free copy of the base carries no base cost; the others keep config/ocp.yaml's weights.
      const ocp::CostWeights& w = p.settings.weights;
      const ocp::CostWeights& w0 = local.weights;
      CHECK((w.base_position.norm() == 0.0 && w.base_orientation.norm() == 0.0 && w.base_linear_velocity.norm() == 0.0 &&
             w.base_angular_velocity.norm() == 0.0) == expect_free);
      if (!expect_free) CHECK((w.base_position - w0.base_position).norm() == 0.0);
    }
    // split_base_cost divides the base weights over the subsystems that carry them: 2 with a free
    // arm, 3 without (the local base costs add up to the centralized one either way).
    as.split_base_cost = true;
    const ocp::OcpSettings split = admm::subsystemSettings(test::ocpSettings(4), parts, as);
    const double carriers = free_base ? 2.0 : 3.0;
    CHECK((split.weights.base_position - test::ocpSettings(4).weights.base_position / carriers).norm() <= 1e-12);
    CHECK((split.weights.base_angular_velocity - test::ocpSettings(4).weights.base_angular_velocity / carriers).norm() <=
          1e-12);
  }
}

TEST_CASE("core: shift(next) gives the new last interval the next stance set, the old load, and one value per force",
          "[core]") {
  const Problems p("quadruped", "quadruped_front_hind", 6);
  const int N = 6, k = N - 1;
  std::mt19937 rng(11);
  std::vector<admm::SubsystemIterate> its = randomIterates(p, rng);
  // Last-interval forces: front LF 120 N, RF 0 (swing); hind LH 0 (swing), RH 100 N (z; x, y random).
  for (auto& it : its) it.forces.row(2).setConstant(0.0), it.forces.row(5).setConstant(0.0);
  its[0].forces(2, k) = 120.0;
  its[1].forces(5, k) = 100.0;
  admm::AdmmCore core(p.ptrs, test::paperSettings());
  core.initialize(its);
  const Eigen::VectorXd before = core.contactForces().col(k);
  const double load = before[2] + before[5] + before[8] + before[11];
  REQUIRE(load == Approx(220.0));
  // Next schedule at the last interval: LF lifts off, RF and LH land, RH stays.
  ocp::Reference next = ocp::standingReference(p.robot, p.owned[0]->model, N);
  next.stance(0, k) = false;
  core.shift(next);
  const Eigen::VectorXd f = core.contactForces().col(k);
  CHECK(f.segment<3>(0).norm() == 0.0);  // LF in swing
  // The feet in stance carry the repeated interval's 220 N; 1e-9 N: rounding of the sum.
  CHECK(f[5] + f[8] + f[11] == Approx(load).margin(1e-9));
  // Landing feet start from the weight share, scaled with the foot that stays (RH).
  CHECK(f[5] == Approx(f[8]).margin(1e-12));
  CHECK(f.segment<3>(9).cwiseQuotient(before.segment<3>(9)).minCoeff() ==
        Approx(f.segment<3>(9).cwiseQuotient(before.segment<3>(9)).maxCoeff()));
  // The owners' iterates hold the values the others are handed (their last iterate for
  // share_base_correction): front owns LF, RF; hind LH, RH.
  CHECK((core.iterate(0).forces.col(k) - f.head<6>()).norm() == 0.0);
  CHECK((core.iterate(1).forces.col(k) - f.tail<6>()).norm() == 0.0);
  ocp::OcpParameters par;
  core.parameters(1, par);
  CHECK((par.base_force_reference.col(k) - f.tail<6>()).norm() == 0.0);
  CHECK((par.other_forces.col(k) - f.head<6>()).norm() == 0.0);
  // No foot in stance: every force of the interval zero (nothing to scale).
  for (int c = 0; c < 4; ++c) next.stance(c, k) = false;
  core.shift(next);
  CHECK(core.contactForces().col(k).norm() == 0.0);
  CHECK(core.iterate(0).forces.col(k).norm() == 0.0);
}

namespace {
/// In-process transport that records the parameters of every Cold job.
class RecordingTransport : public admm::InProcessTransport {
 public:
  using InProcessTransport::InProcessTransport;
  void start(int i, admm::Job job, const ocp::OcpParameters& parameters, int max_iter, std::uint64_t iteration) override {
    if (job == admm::Job::Cold) cold[i] = parameters;
    InProcessTransport::start(i, job, parameters, max_iter, iteration);
  }
  std::map<int, ocp::OcpParameters> cold;
};
}  // namespace

TEST_CASE("core: the cold start gives a free copy of the base the reference twist with rho, the others no target",
          "[core]") {
  const model::RobotDescription robot = test::loadRobot("quadruped_arm");
  const auto parts = ocp::loadPartition(ocp::partitionPath("quadruped_arm_front_hind_arm"), robot);
  admm::AdmmSettings as = test::admmSettings();
  as.free_contactless_base = true;
  RecordingTransport* rec = nullptr;
  const admm::TransportFactory factory = [&rec](const std::vector<const ocp::OcpProblem*>& problems) {
    auto t = std::make_unique<RecordingTransport>(problems);
    rec = t.get();
    return std::unique_ptr<admm::SubsystemTransport>(std::move(t));
  };
  const int N = 4;
  admm::AdmmDriver driver(robot, parts, test::ocpSettings(N), as, factory);
  const model::Model& md = driver.problem(0).model;
  ocp::Reference ref = ocp::standingReference(robot, md, N);
  ref.base_twist.row(0).setConstant(0.2);  // a forward twist, so that the target is not zero
  REQUIRE(driver.initialize(robot.nominalConfiguration(), Eigen::VectorXd::Zero(md.nv), ref));
  REQUIRE(rec != nullptr);
  REQUIRE(rec->cold.size() == 3);
  for (int i = 0; i < 3; ++i) {
    INFO(parts[static_cast<std::size_t>(i)].name);
    const ocp::OcpParameters& par = rec->cold.at(i);
    const bool free_copy = !driver.problem(i).base_rows;
    CHECK(free_copy == (parts[static_cast<std::size_t>(i)].nc() == 0));
    CHECK((par.twist_weight.array() == (free_copy ? as.rho : 0.0)).all());
    if (free_copy) CHECK((par.twist_target - ref.base_twist).norm() == 0.0);
    CHECK(par.state_weight.isZero(0.0));
  }
}

TEST_CASE("core: share_base_correction scales each subsystem's own forces by 1 + (S_b - 1)(1 - k / N) against its last forces",
          "[core]") {
  const model::RobotDescription robot = test::loadRobot("quadruped_arm");
  const auto parts = ocp::loadPartition(ocp::partitionPath("quadruped_arm_front_hind_arm"), robot);
  for (const bool share : {true, false}) {
    admm::AdmmSettings as = test::admmSettings();
    as.share_base_correction = share;
    as.free_contactless_base = true;  // the arm has no base rows: S_b = 2 of the 3 subsystems
    const ocp::OcpSettings local = admm::subsystemSettings(test::ocpSettings(4), parts, as);
    std::vector<std::unique_ptr<ocp::OcpProblem>> owned;
    std::vector<const ocp::OcpProblem*> ptrs;
    for (const auto& s : parts) {
      owned.push_back(std::make_unique<ocp::OcpProblem>(robot, s, local));
      ptrs.push_back(owned.back().get());
    }
    std::mt19937 rng(5);
    const std::vector<admm::SubsystemIterate> its = randomIterates(ptrs, rng);
    admm::AdmmCore core(ptrs, as);
    core.initialize(its);
    for (int i = 0; i < core.size(); ++i) {
      ocp::OcpParameters par;
      core.parameters(i, par);
      INFO(parts[static_cast<std::size_t>(i)].name << " share " << share);
      const bool corrected = share && parts[static_cast<std::size_t>(i)].nc() > 0;
      const int N = 4;
      for (int k = 0; k < N; ++k) CHECK(par.base_force_scale[k] == (corrected ? 1.0 + (1.0 - 1.0 * k / N) : 1.0));
      CHECK(par.base_force_reference.rows() == 3 * parts[static_cast<std::size_t>(i)].nc());
      CHECK((par.base_force_reference - its[static_cast<std::size_t>(i)].forces).norm() == 0.0);
    }
  }
}

TEST_CASE("core: with coupling prices, the shared correction takes back base_force_scale_k times the own force prices", "[core]") {
  // Without wrench sharing the forces of a subsystem with base rows pay M - c_k pi_i (M the
  // averaged prices, pi_i its own, c_k = 1 + (S_b - 1)(1 - k / N)): with the correction against
  // without it, the force entry of interval k moves by exactly -(c_k - 1) pi_i = -(1 - k / N) pi_i
  // (S_b = 2), whatever M is.
  const int N = 4;
  const Problems p("quadruped", "quadruped_front_hind", N);
  admm::AdmmSettings as = test::admmSettings();
  as.wrench_sharing = false;
  as.coupling_prices = true;
  std::mt19937 rng(13);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<admm::SubsystemIterate> its = randomIterates(p, rng);
  for (std::size_t i = 0; i < its.size(); ++i) {
    ocp::BaseRowPrices& pr = its[i].prices;
    pr = ocp::makeBaseRowPrices(*p.ptrs[i]);
    for (Eigen::MatrixXd* m : {&pr.q, &pr.v, &pr.a, &pr.forces, &pr.base_q, &pr.base_v, &pr.base_a})
      for (Eigen::Index e = 0; e < m->size(); ++e) m->data()[e] = n(rng);
  }
  as.share_base_correction = false;
  admm::AdmmCore plain(p.ptrs, as);
  as.share_base_correction = true;
  admm::AdmmCore corrected(p.ptrs, as);
  plain.initialize(its);
  corrected.initialize(its);
  for (int i = 0; i < 2; ++i) {
    ocp::OcpParameters a, b;
    plain.parameters(i, a);
    corrected.parameters(i, b);
    CHECK((a.base_force_scale.array() == 1.0).all());
    const ocp::Layout& L = p.ptrs[static_cast<std::size_t>(i)]->layout;
    const auto& contacts = p.ptrs[static_cast<std::size_t>(i)]->subsystem.contacts;
    double err = 0.0, moved = 0.0;
    for (int k = 0; k < N; ++k)
      for (int c = 0; c < L.nc; ++c)
        for (int d = 0; d < 3; ++d) {
          const int e = L.lambda(k, c) + d;
          const double pi = its[static_cast<std::size_t>(i)].prices.forces(3 * contacts[static_cast<std::size_t>(c)] + d, k);
          err = std::max(err, std::abs((b.linear_cost[e] - a.linear_cost[e]) + (1.0 - 1.0 * k / N) * pi));
          moved = std::max(moved, std::abs(b.linear_cost[e] - a.linear_cost[e]));
        }
    INFO("subsystem " << i << ": force prices moved by up to " << moved << ", error " << err);
    CHECK(moved > 0.1);     // random prices of order 1: the correction is seen
    CHECK(err <= 1e-12);    // the same arithmetic in another order
  }
}

TEST_CASE("core: wrench_sharing hands the others shares, the sharing target and one dual, and the arm pays the mean price",
          "[core]") {
  // Quadruped with arm, front/hind/arm, the arm without base rows (S_b = 2): random iterates with
  // random shares and prices. Checked exactly (the same arithmetic in another order: 1e-12):
  // share_offset_i = sum_{j != i} s_j, share_target_i = s_i - mean_j s_j - u, u = 0 after
  // initialize and u = mean_j s_j after one update (with coupling_relaxation 1: the new shares);
  // the linear cost of a subsystem with base rows is -(S_b - 1) / S_b of its own base prices on
  // its base copy and zero on its joints and forces; the arm's joints pay the mean of the two
  // others' joint prices.
  const model::RobotDescription robot = test::loadRobot("quadruped_arm");
  const auto parts = ocp::loadPartition(ocp::partitionPath("quadruped_arm_front_hind_arm"), robot);
  admm::AdmmSettings as = test::admmSettings();
  as.wrench_sharing = true;
  as.coupling_prices = false;
  as.share_base_correction = false;
  as.free_contactless_base = true;
  as.coupling_relaxation = 1.0;
  const int N = 4;
  const ocp::OcpSettings local = admm::subsystemSettings(test::ocpSettings(N), parts, as);
  REQUIRE(local.base_share);
  REQUIRE(local.base_row_prices);
  std::vector<std::unique_ptr<ocp::OcpProblem>> owned;
  std::vector<const ocp::OcpProblem*> ptrs;
  for (const auto& s : parts) {
    owned.push_back(std::make_unique<ocp::OcpProblem>(robot, s, local));
    ptrs.push_back(owned.back().get());
  }
  CHECK(ptrs[0]->layout.ns == 6);
  CHECK(ptrs[1]->layout.ns == 6);
  CHECK(ptrs[2]->layout.ns == 0);  // the arm: free base rows, no share
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  auto randomIts = [&] {
    std::vector<admm::SubsystemIterate> its = randomIterates(ptrs, rng);
    for (std::size_t i = 0; i < its.size(); ++i) {
      ocp::BaseRowPrices& pr = its[i].prices;
      pr = ocp::makeBaseRowPrices(*ptrs[i]);
      for (Eigen::MatrixXd* m : {&pr.q, &pr.v, &pr.a, &pr.forces, &pr.base_q, &pr.base_v, &pr.base_a})
        for (Eigen::Index e = 0; e < m->size(); ++e) m->data()[e] = n(rng);
    }
    return its;
  };
  std::vector<admm::SubsystemIterate> its = randomIts();
  REQUIRE(its[0].share.rows() == 6);
  REQUIRE(its[2].share.rows() == 0);
  admm::AdmmCore core(ptrs, as);
  core.initialize(its);
  CHECK(core.shareDual().norm() == 0.0);
  auto check = [&](const std::vector<admm::SubsystemIterate>& cur, const Eigen::MatrixXd& u) {
    const Eigen::MatrixXd sum = cur[0].share + cur[1].share;
    for (int i = 0; i < 3; ++i) {
      ocp::OcpParameters par;
      core.parameters(i, par);
      const ocp::Layout& L = ptrs[static_cast<std::size_t>(i)]->layout;
      INFO(parts[static_cast<std::size_t>(i)].name);
      CHECK(par.share_tracking_weight == as.share_weight);
      if (i < 2) {
        CHECK((par.share_offset - (sum - cur[static_cast<std::size_t>(i)].share)).cwiseAbs().maxCoeff() <= 1e-12);
        CHECK((par.share_target - (cur[static_cast<std::size_t>(i)].share - 0.5 * sum - u)).cwiseAbs().maxCoeff() <= 1e-12);
        const ocp::BaseRowPrices& mine = cur[static_cast<std::size_t>(i)].prices;
        // Base position of node 1 and base twist of node 0 (the latter with -pa of interval 0).
        for (int d = 0; d < 7; ++d) CHECK(std::abs(par.linear_cost[L.q(1) + d] + 0.5 * mine.base_q(d, 1)) <= 1e-12);
        for (int d = 0; d < 6; ++d)
          CHECK(std::abs(par.linear_cost[L.v(0) + d] - (-0.5 * mine.base_v(d, 0) + 0.5 * mine.base_a(d, 0) / local.dt)) <= 1e-9);
        for (int a = 0; a < L.nj; ++a) CHECK(par.linear_cost[L.jointPosition(1, a)] == 0.0);
        for (int c = 0; c < L.nc; ++c) CHECK(par.linear_cost[L.lambda(1, c)] == 0.0);  // (no shared correction)
      } else {
        CHECK(par.share_offset.size() == 0);
        for (int a = 0; a < L.nj; ++a) {
          const int j = parts[2].joints[static_cast<std::size_t>(a)];
          const double mean = 0.5 * (cur[0].prices.q(j, 1) + cur[1].prices.q(j, 1));
          CHECK(std::abs(par.linear_cost[L.jointPosition(1, a)] - mean) <= 1e-12);
        }
      }
    }
  };
  check(its, Eigen::MatrixXd::Zero(6, N));
  const std::vector<admm::SubsystemIterate> next = randomIts();
  const admm::Residuals r = core.update(next);
  const Eigen::MatrixXd u = 0.5 * (next[0].share + next[1].share);
  CHECK((core.shareDual() - u).cwiseAbs().maxCoeff() <= 1e-12);
  CHECK(std::abs(r.base_rows - (next[0].share + next[1].share).norm()) <= 1e-12);
  check(next, u);
  // With share_base_correction too, interval k's own forces count 1 + (S_b - 1)(1 - k / N) times
  // in the own rows (S_b = 2), and their conditions take back (1 - k / N) of their own prices.
  admm::AdmmSettings both = as;
  both.share_base_correction = true;
  admm::AdmmCore core2(ptrs, both);
  core2.initialize(its);
  for (int i = 0; i < 2; ++i) {
    ocp::OcpParameters par;
    core2.parameters(i, par);
    const ocp::Layout& L = ptrs[static_cast<std::size_t>(i)]->layout;
    const auto& contacts = parts[static_cast<std::size_t>(i)].contacts;
    for (int k = 0; k < N; ++k) {
      const double back = 1.0 - 1.0 * k / N;
      CHECK(par.base_force_scale[k] == 1.0 + back);
      for (int c = 0; c < L.nc; ++c)
        for (int d = 0; d < 3; ++d)
          CHECK(std::abs(par.linear_cost[L.lambda(k, c) + d] +
                         back * its[static_cast<std::size_t>(i)].prices.forces(3 * contacts[static_cast<std::size_t>(c)] + d, k)) <= 1e-12);
    }
  }
  // Validation: sharing excludes the coupling prices.
  admm::AdmmSettings bad = as;
  bad.coupling_prices = true;
  CHECK_THROWS_AS(admm::validateAdmmSettings(bad), ConfigError);
  bad = as;
  bad.share_weight = 0.0;
  CHECK_THROWS_AS(admm::validateAdmmSettings(bad), ConfigError);
}
