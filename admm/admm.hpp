#pragma once
// Consensus ADMM over the subsystems of a partition (paper sec. III-B, eq. 11-14, Algorithm 1).
//
// Every subsystem i solves its local OCP (ocp/) for its own joints and contacts with
// the full rigid-body model; the joints and contacts it does not own enter as parameters from
// their owners' last iterate (eq. 10). The shared variable is the base twist at every node
// (6 x (N+1), base frame): z is the consensus, y_i the scaled dual of subsystem i.
//
// One ADMM iteration n (AdmmCore, transport-free; the order of operations is fixed):
//   1. for i = 0..S-1 (independent, may run in parallel): parameters(i) built from the iterate of
//      n-1 only: the others' q, v, a and forces; the consensus term (twist_target = z - y_i,
//      twist_weight_k = rho_k); the proximal term (state_target = own x, state_weight = sigma,
//      sigma * sigma_terminal_scale at node N); the shared correction (base_force_scale,
//      base_force_reference = own forces); the share block (wrench_sharing); the linear cost of
//      the prices (below). The subsystem solves warm-started with settings.ipopt_iterations Ipopt
//      iterations.
// Coupling prices (settings.coupling_prices): every subsystem replicates the base dynamics rows
// with the others' quantities fixed, so without them the fixed point is a Nash equilibrium: each
// local problem ignores how its joints and forces enter the others' copies of the base rows. Each
// accepted solve reports pi_j = mu_j^T d(base rows_j)/d(every joint, force and base coordinate)
// (ocp::BaseRowPrices); the core keeps M <- (1 - g) M + g sum_j pi_j over the S_b subsystems with
// base rows, g = 4 S_b / (1 + S_b)^2, and charges subsystem i the linear cost (M - pi_i) on its
// joints and forces (M for one without base rows), plus (M / S_b - pi_i) on its base coordinates
// (these add up to zero over the subsystems and balance the consensus duals). At a fixed point the
// local optimality conditions add up to the centralized ones (test_centralized.cpp).
//   2. update(iterates): z^n = (1/S) sum_i (v_i + y_i) (summed in subsystem order);
//      y_i += theta (v_i - z^n) (theta = dual_step, 1 in the paper); with wrench_sharing
//      u += mean_i s_i; residuals: primal ||r||_2 = sqrt(sum_i sum_k |v_i,k - z^n_k|^2), dual
//      s = sqrt(S sum_k rho_k^2 |z^n_k - z^{n-1}_k|^2), pairwise (eq. 11)
//      sqrt(sum_{i<j} sum_k |v_i,k - v_j,k|^2).
//   3. stop when ||r||_2 < epsilon or at settings.max_iterations.
// A process that runs subsystem i (issue 6) needs, to reproduce the iterates: its robot, subsystem,
// OCP settings (subsystemSettings) and solver history; the initial state and reference of the tick;
// and from the coordinator, before each solve, parameters(i) (or the global joint/force trajectories,
// z, y_i and rho from which parameters() builds it). It publishes its SubsystemIterate.
// Receding horizon: shift() moves z and the stored iterates one node earlier (last node repeated)
// and y up to node N - 2 (rescaled to keep rho_k y_k; nodes N - 1 and N keep their duals), in step
// with SubsystemSolver::shift().

#include <exception>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "admm/settings.hpp"
#include "admm/transport.hpp"
#include "model/robot_description.hpp"
#include "ocp/problem.hpp"
#include "ocp/reference.hpp"
#include "ocp/settings.hpp"
#include "ocp/solver.hpp"
#include "ocp/subsystem.hpp"

namespace splitmpc::admm {

/// A whole-body guess of the joint and contact trajectories (Algorithm 1's x^guess, u^guess), from
/// which every subsystem takes the others' parameters when it is initialized.
struct WholeBodyGuess {
  Eigen::MatrixXd q;       // nj x (N+1), rad, YAML joint order
  Eigen::MatrixXd v;       // nj x (N+1), rad/s
  Eigen::MatrixXd a;       // nj x N, rad/s^2
  Eigen::MatrixXd forces;  // 3 ncontacts x N, N, world
};
/// Constant guess: joints held at (q0, v0), a = 0, the weight shared by the stance feet (z).
WholeBodyGuess staticGuess(const ocp::OcpProblem& problem, const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                           const ocp::Reference& reference);
/// The guess from a plan (NLP vector) of the centralized problem `problem`.
WholeBodyGuess planGuess(const ocp::OcpProblem& problem, const Eigen::VectorXd& solution);

/// What subsystem i publishes after a solve (its current plan), sizes from its problem.
struct SubsystemIterate {
  Eigen::MatrixXd q;       // own joints, nj_i x (N+1), rad
  Eigen::MatrixXd v;       // own joints, nj_i x (N+1), rad/s
  Eigen::MatrixXd a;       // own joints, nj_i x N, rad/s^2, (v_{k+1} - v_k) / dt
  Eigen::MatrixXd forces;  // own contacts, 3 nc_i x N, N, world
  Eigen::Matrix<double, 6, Eigen::Dynamic> twist;  // base twist, 6 x (N+1), base frame
  Eigen::MatrixXd x;       // states x_k, nx_i x (N+1), layout order (proximal target)
  Eigen::MatrixXd share;   // wrench_sharing: its share of the base rows, 6 x N (else 0 x N), row units
  ocp::BaseRowPrices prices;  // what its base rows charge the others' joints and forces
};

/// Fills `out` from an NLP vector of `problem` (layout.numVariables()).
void extractIterate(const ocp::OcpProblem& problem, const Eigen::VectorXd& solution, SubsystemIterate& out);

/// Residuals of one ADMM iteration.
struct Residuals {
  double primal = 0.0;    // ||r||_2 = sqrt(sum_i,k |v_i,k - z_k|^2)
  double dual = 0.0;      // sqrt(S sum_k rho_k^2 |z^n_k - z^{n-1}_k|^2)
  double pairwise = 0.0;  // eq. 11: sqrt(sum_{i<j} sum_k |v_i,k - v_j,k|^2)
  double base_rows = 0.0; // wrench_sharing: ||sum_i s_i||_F, the whole robot's base rows (row units)
};

/// The transport-free ADMM state and updates (see the file comment for the order of operations).
class AdmmCore {
 public:
  /// `problems` (one per subsystem, same robot and horizon) must outlive the core.
  AdmmCore(std::vector<const ocp::OcpProblem*> problems, AdmmSettings settings);

  /// Sets the iterates, z = mean of the base twists (subsystem order), y = 0.
  void initialize(const std::vector<SubsystemIterate>& iterates);
  /// Parameters of subsystem i for its next solve, from the current iterates, z and y_i.
  void parameters(int i, ocp::OcpParameters& out) const;
  /// Takes the new iterates of every subsystem, updates z and y (and u); returns the residuals.
  Residuals update(const std::vector<SubsystemIterate>& iterates);
  /// Moves z and the iterates one node earlier (last node repeated; a and forces: last kept);
  /// y_k = y_{k+1} rho_{k+1} / rho_k for k < N - 1 (each node keeps its unscaled dual), while the
  /// last interior node N - 1 and the terminal node N keep the duals they held.
  void shift();
  /// shift(), then the forces of the last interval handed to the others follow the contact
  /// schedule of `next` (the reference of the coming solve): zero for a swing foot, and for a foot
  /// entering stance the weight shared by the stance feet (z) instead of the stale zero; then the
  /// stance feet's forces of that interval are scaled together to the vertical load the repeated
  /// interval carried, and every subsystem's own iterate takes the same values (they are the
  /// "last iterate" its base rows count with share_base_correction).
  void shift(const ocp::Reference& next);

  int size() const { return static_cast<int>(problems_.size()); }
  const AdmmSettings& settings() const { return settings_; }
  const Eigen::Matrix<double, 6, Eigen::Dynamic>& consensus() const { return z_; }
  const Eigen::Matrix<double, 6, Eigen::Dynamic>& dual(int i) const { return y_[static_cast<std::size_t>(i)]; }
  const std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>>& duals() const { return y_; }
  const SubsystemIterate& iterate(int i) const { return iterates_[static_cast<std::size_t>(i)]; }
  /// Global joint trajectories assembled from the owners (nj x (N+1), nj x N) and forces (3 nc x N).
  const Eigen::MatrixXd& jointPositions() const { return joint_q_; }
  const Eigen::MatrixXd& jointVelocities() const { return joint_v_; }
  const Eigen::MatrixXd& jointAccelerations() const { return joint_a_; }
  const Eigen::MatrixXd& contactForces() const { return forces_; }
  /// wrench_sharing: the scaled dual u of sum_i s_i = 0 (6 x N, row units; else zero).
  const Eigen::MatrixXd& shareDual() const { return share_dual_; }

 private:
  void assemble(double beta);
  /// False for a subsystem without contacts whose base rows are free (free_base_dynamics).
  bool hasBaseRows(int i) const;
  /// parameters() with wrench_sharing: the shares and the linear cost of the base copies.
  void sharingParameters(int i, ocp::OcpParameters& out) const;
  void sumShares();  // share_sum_ from the iterates

  std::vector<const ocp::OcpProblem*> problems_;
  AdmmSettings settings_;
  int N_ = 0;
  std::vector<SubsystemIterate> iterates_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> z_, z_prev_, w_sum_;
  std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>> y_;
  Eigen::MatrixXd joint_q_, joint_v_, joint_a_, forces_;
  Eigen::MatrixXd share_dual_, share_sum_;  // wrench_sharing: u and sum_i s_i (6 x N)
  std::vector<Eigen::MatrixXd> shares_;     // the shares handed on (coupling_relaxation like the joints)
  // Coupling prices: M, averaged over the iterations (see assemble), and the scratch sum.
  ocp::BaseRowPrices prices_, price_sum_;
  int base_row_subsystems_ = 0;  // S_b
  bool prices_started_ = false;
};

/// Per node reduced decision variables of each subsystem beside the paper's figures (61
/// centralized quadruped, 37 half quadruped, 31 arm), one line each.
void printVariables(std::ostream& os, const std::vector<const ocp::OcpProblem*>& problems);

/// One ADMM iteration's record.
struct IterationRecord {
  Residuals residuals;
  std::vector<ocp::SolveResult> solves;  // per subsystem
};

/// The driver of Algorithm 1: the ADMM core plus one local solver per subsystem reached through a
/// SubsystemTransport (in this process, sequential, by default; solver processes over shared
/// memory with runtime::ShmTransport), every local solver warm-started at every ADMM iteration.
class AdmmDriver {
 public:
  /// One local problem per subsystem with subsystemSettings(ocp_settings, partition, settings); the transport from
  /// `transport` (empty: InProcessTransport).
  AdmmDriver(const model::RobotDescription& robot, const std::vector<ocp::Subsystem>& partition,
             const ocp::OcpSettings& ocp_settings, AdmmSettings settings, const TransportFactory& transport = {});

  /// Warm start: every subsystem solved cold (cold_max_iter) from (q0, v0) with rho = sigma = 0
  /// (a subsystem without base rows: rho toward reference.base_twist) and the others' parameters
  /// from `guess`; then AdmmCore::initialize. Returns false if a cold solve was not accepted.
  bool initialize(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const ocp::Reference& reference,
                  const WholeBodyGuess& guess);
  /// Same with staticGuess(q0, v0, reference).
  bool initialize(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const ocp::Reference& reference);
  /// Ipopt iterations of each warm local solve: settings.ipopt_iterations; with one subsystem (the
  /// centralized MPC, the plain OCP) its OCP settings' max_iter.
  int ipoptIterations() const;
  /// One ADMM iteration from the robot state (q0 nq, v0 nv) (requires initialize()).
  /// ipopt_cap > 0: each local solve's Ipopt iteration cap instead of ipoptIterations().
  IterationRecord iterate(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const ocp::Reference& reference,
                          int ipopt_cap = 0);
  /// Iterates until ||r||_2 < epsilon or max_iterations; returns every iteration's record.
  std::vector<IterationRecord> run(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const ocp::Reference& reference,
                                   int ipopt_cap = 0);
  /// After subsystem i's solver was replaced (its warm start lost): forgets every pending job, then
  /// solves subsystem i cold from (q0, v0) with its current ADMM parameters and takes its plan as
  /// its iterate. Returns that solve's result. The other subsystems and the core are unchanged.
  ocp::SolveResult restartSubsystem(int i, const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                                    const ocp::Reference& reference);
  /// Receding horizon: shifts every solver's primal/dual warm start and the core (z, y, iterates);
  /// the next iterate() belongs to the next tick.
  void shift();
  /// Same, with AdmmCore::shift(next) (tail forces following the next contact schedule).
  void shift(const ocp::Reference& next);

  /// Merged plan at node k: base position, twist = mean over subsystems (subsystem order),
  /// orientation = normalized mean quaternion; joints from their owners. q (nq), v (nv).
  void mergedState(int k, Eigen::VectorXd& q, Eigen::VectorXd& v) const;
  /// First-node torques of the merged plan (nj, YAML order), Nm.
  Eigen::VectorXd mergedTorques(int k) const;

  int size() const { return static_cast<int>(problems_.size()); }
  const ocp::OcpProblem& problem(int i) const { return *problems_[static_cast<std::size_t>(i)]; }
  /// The current plan of subsystem i (NLP vector of its problem).
  const Eigen::VectorXd& plan(int i) const { return transport_->plan(i); }
  SubsystemTransport& transport() { return *transport_; }
  const AdmmCore& core() const { return *core_; }
  AdmmCore& core() { return *core_; }
  /// The local solves of the last iterate() (also when it threw: default results for the failed).
  const std::vector<ocp::SolveResult>& lastSolves() const { return last_solves_; }
  /// MPC tick of the next iterate (0 after construction, +1 per shift()).
  std::uint64_t tick() const { return tick_; }

 private:
  std::exception_ptr shiftSolvers();  // every Shift job finished; the first failure returned
  void takeIterate(int i);            // subsystem i's plan and prices into iterates_[i]

  std::vector<std::unique_ptr<ocp::OcpProblem>> problems_;
  std::unique_ptr<SubsystemTransport> transport_;
  std::unique_ptr<AdmmCore> core_;
  std::uint64_t tick_ = 0, iteration_ = 0;
  std::vector<ocp::SolveResult> last_solves_;
  std::vector<SubsystemIterate> iterates_;
  std::vector<ocp::OcpParameters> parameters_;
};

}  // namespace splitmpc::admm
