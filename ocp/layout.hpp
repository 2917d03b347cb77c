#pragma once
// Where everything lives in the NLP vectors of one subsystem OCP: the ONLY place with index
// arithmetic for variables and constraint rows (everything else asks this class).
//
// Variables, node k = 0..N (N = nodes), n = owned joints, c = owned contacts:
//   x_k = [q_base (7: position m, world; quaternion w x y z, raw, base->world), q_own (n, rad),
//          v_base (6: linear m/s, angular rad/s, base frame), v_own (n, rad/s)]
//   u_k = [tau_own (n, Nm), lambda_c (3 per owned contact, N, world frame),
//          s_k (ns = 0 or 6: this subsystem's share of the base dynamics rows, row units; the
//          share block of OcpParameters)]   (k < N only)
// stored node after node: [x_0 u_0 x_1 u_1 ... x_{N-1} u_{N-1} x_N].
//
// Constraint rows, one block per interval k = 0..N-1:
//   [dynamics_k (6 + n, N s: dt * inverse dynamics residual),
//    integration_k (7 + n: position m, quaternion -, joints rad),
//    friction_k (4 per owned contact, N),
//    contact_{k+1} (4 per owned contact: foot velocity (3, m/s, world), foot height (1, m))]
// so a shift by one node is a shift by one block of variables and of rows.

#include <ostream>

namespace splitmpc::ocp {

class Layout {
 public:
  Layout() = default;
  Layout(int nodes, int owned_joints, int owned_contacts, int base_share = 0)
      : N(nodes), nj(owned_joints), nc(owned_contacts), ns(base_share) {}

  int N = 0;   // intervals; states 0..N
  int nj = 0;  // owned joints
  int nc = 0;  // owned contacts
  int ns = 0;  // base-row share variables per interval (0 or 6)

  // Per-node sizes.
  int nq() const { return 7 + nj; }
  int nv() const { return 6 + nj; }
  int nx() const { return nq() + nv(); }
  int nu() const { return nj + 3 * nc + ns; }
  int nodeStride() const { return nx() + nu(); }
  int nodeSize(int k) const { return k < N ? nodeStride() : nx(); }

  // Variable offsets (node k).
  int x(int k) const { return k * nodeStride(); }
  int q(int k) const { return x(k); }
  int basePosition(int k) const { return x(k); }
  int quaternion(int k) const { return x(k) + 3; }
  int jointPosition(int k, int i) const { return x(k) + 7 + i; }
  int v(int k) const { return x(k) + nq(); }
  int jointVelocity(int k, int i) const { return v(k) + 6 + i; }
  int u(int k) const { return x(k) + nx(); }
  int tau(int k, int i = 0) const { return u(k) + i; }
  int lambda(int k, int c) const { return u(k) + nj + 3 * c; }
  /// Share of base row r (0..5) of interval k (ns = 6 only).
  int share(int k, int r = 0) const { return u(k) + nj + 3 * nc + r; }
  int numVariables() const { return N * nodeStride() + nx(); }

  // Constraint rows.
  int dynamicsRows() const { return nv(); }
  int integrationRows() const { return nq(); }
  int frictionRows() const { return 4 * nc; }
  int contactRows() const { return 4 * nc; }
  int rowStride() const { return dynamicsRows() + integrationRows() + frictionRows() + contactRows(); }
  int rowBlock(int k) const { return k * rowStride(); }
  int dynamics(int k) const { return rowBlock(k); }
  int integration(int k) const { return dynamics(k) + dynamicsRows(); }
  int friction(int k, int c) const { return integration(k) + integrationRows() + 4 * c; }
  /// Rows of contact c at node k = 1..N (velocity x y z, then height).
  int contact(int k, int c) const { return rowBlock(k - 1) + dynamicsRows() + integrationRows() + frictionRows() + 4 * c; }
  int numConstraints() const { return N * rowStride(); }

  /// "per node: q 19 + v 18 + tau 12 + lambda 12 = 61 variables" (the paper's per-node count).
  void printPerNode(std::ostream& os) const {
    os << "per node: q " << nq() << " + v " << nv() << " + tau " << nj << " + lambda " << 3 * nc;
    if (ns > 0) os << " + base share " << ns;
    os << " = " << nodeStride() << " variables";
  }
};

}  // namespace splitmpc::ocp
