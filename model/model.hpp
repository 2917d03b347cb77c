#pragma once
// The kinematic tree of a floating-base robot built from a RobotDescription (Model, immutable) and
// the per-thread workspace of the algorithms (DataTpl<Scalar>, created once from the model, every
// buffer pre-sized so that the algorithms do not allocate).
//
// Tree: body 0 is the floating base (the URDF root link and every link fixed to it); each revolute
// or continuous joint of `joints` adds one body (locked joints are fixed joints, see
// RobotDescription::urdf). Bodies are numbered in topological order (parent < child); the
// velocity index of joint j (YAML order) is 6 + j regardless of its place in the tree. Links
// attached by fixed joints are folded into the body they hang from (mass, com and inertia merged)
// and each URDF link is a Frame of its body.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/robot_description.hpp"
#include "model/spatial.hpp"

namespace splitmpc::model {

/// A frame rigidly attached to a body: `placement` maps frame coordinates to body coordinates.
struct Frame {
  std::string name;  // URDF link name
  int body = 0;      // body it moves with
  SE3 placement;     // frame in the body frame (m)
};

template <typename S> struct DataTpl;

struct Model {
  std::string name;
  int nq = 0;       // 7 + nj
  int nv = 0;       // 6 + nj
  int nj = 0;       // revolute and continuous joints of `joints`
  int nbodies = 0;  // 1 + nj

  // Per body (size nbodies, topological order, body 0 = floating base).
  std::vector<std::string> body_names;  // URDF link that moves with the body
  std::vector<int> parent;              // parent body, -1 for the base
  std::vector<int> joint;               // YAML joint index of the body's joint, -1 for the base
  std::vector<int> idx_v;               // first velocity index (base 0, joint j: 6 + j)
  std::vector<int> idx_q;               // first configuration index (base 0, joint j: 7 + j)
  std::vector<int> nv_body;             // velocity dimension of the body's joint (6 or 1)
  std::vector<SE3> joint_placement;     // joint frame in the parent body frame at angle 0
  std::vector<Eigen::Vector3d> axis;    // unit joint axis in the body (= joint) frame
  std::vector<BodyInertia> inertias;    // body inertia in the body frame (fixed links folded)
  std::vector<std::vector<int>> support;  // velocity indices moving the body (ancestors + own)
  std::vector<std::vector<int>> children;  // child bodies

  std::vector<int> body_of_joint;       // per YAML joint: its body
  std::vector<int> body_of_v;           // per velocity index: the body whose joint it moves

  std::vector<Frame> frames;            // every URDF link
  std::vector<int> contact_frames;      // per contact (YAML order): frame index
  std::vector<int> end_effector_frames; // per end-effector (YAML order): frame index
  std::vector<double> contact_radius;   // per contact, m

  std::vector<std::string> joint_names; // YAML order
  std::vector<JointLimits> limits;      // YAML order
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  // m/s^2, world frame

  /// Index of the frame named `name` (a URDF link); throws std::out_of_range if unknown.
  int frameIndex(const std::string& name) const;
  /// Total mass (kg).
  double totalMass() const;

  /// Workspace for the algorithms with scalar type S (double, AutoDiffScalar, ...).
  template <typename S = double>
  DataTpl<S> createData() const {
    return DataTpl<S>(*this);
  }
};

/// Builds the tree from a validated description (see loadRobotDescription).
Model buildModel(const RobotDescription& description);

/// Workspace of the algorithms. All spatial quantities are in world Pluecker coordinates unless
/// stated otherwise; sizes come from the model. Outputs of the algorithms live here (tau, M, ...).
template <typename S>
struct DataTpl {
  using Scalar = S;

  // Model constants cast to S once (so the algorithms never mix scalar types).
  std::vector<SE3Tpl<S>> joint_placement;
  std::vector<Vec3<S>> axis;
  std::vector<S> mass;
  std::vector<Vec3<S>> com;
  std::vector<Mat3<S>> inertia_com;
  std::vector<SE3Tpl<S>> frame_placement;
  Vec6<S> a_root;  // -gravity as a spatial acceleration of the world, [0 0 9.81 0 0 0] m/s^2

  // Kinematics (per body): placements, world twists and accelerations.
  std::vector<SE3Tpl<S>> oMi;            // body frame -> world
  std::vector<Vec6<S>> v, a;             // world twist / spatial acceleration of each body
  Matrix6X<S> J;                          // 6 x nv: world-frame motion subspace columns
  std::vector<SE3Tpl<S>> oMf;            // per frame: frame -> world (updateFramePlacements)

  // Dynamics (per body).
  std::vector<WorldInertiaTpl<S>> oI;    // body inertia in world coordinates
  std::vector<WorldInertiaTpl<S>> Ic;    // composite inertia of the subtree
  std::vector<Vec6<S>> f;                // per-body wrench, then subtree wrench (world)
  VectorX<S> tau;                         // nv: RNEA output [base wrench in base frame; joint Nm]
  MatrixX<S> M;                           // nv x nv: mass matrix (CRBA / RNEA derivatives)
  VectorX<S> nle;                         // nv: b(q, v) = C(q, v) v + g(q)
  VectorX<S> g;                           // nv: gravity term g(q)

  // RNEA derivatives (computeRNEADerivatives).
  Matrix6X<S> dVdq, dAdq, dAdv;           // 6 x nv, per column (Carpentier-Mansard notation)
  std::vector<Vec3<S>> Bh;                // per body: linear momentum part of the Coriolis map
  std::vector<Mat3<S>> B22;               // per body: angular block of the Coriolis map
  MatrixX<S> dtau_dq, dtau_dv;            // nv x nv

  explicit DataTpl(const Model& model);
};

template <typename S>
DataTpl<S>::DataTpl(const Model& model) {
  const auto nb = static_cast<std::size_t>(model.nbodies);
  for (std::size_t i = 0; i < nb; ++i) {
    joint_placement.push_back(model.joint_placement[i].template cast<S>());
    axis.push_back(model.axis[i].template cast<S>());
    mass.push_back(S(model.inertias[i].mass));
    com.push_back(model.inertias[i].com.template cast<S>());
    inertia_com.push_back(model.inertias[i].inertia_com.template cast<S>());
  }
  for (const Frame& fr : model.frames) frame_placement.push_back(fr.placement.template cast<S>());
  a_root << S(-model.gravity[0]), S(-model.gravity[1]), S(-model.gravity[2]), S(0), S(0), S(0);

  oMi.assign(nb, SE3Tpl<S>());
  v.assign(nb, Vec6<S>::Zero());
  a.assign(nb, Vec6<S>::Zero());
  J = Matrix6X<S>::Zero(6, model.nv);
  oMf.assign(model.frames.size(), SE3Tpl<S>());
  oI.assign(nb, WorldInertiaTpl<S>());
  Ic.assign(nb, WorldInertiaTpl<S>());
  f.assign(nb, Vec6<S>::Zero());
  tau = VectorX<S>::Zero(model.nv);
  M = MatrixX<S>::Zero(model.nv, model.nv);
  nle = VectorX<S>::Zero(model.nv);
  g = VectorX<S>::Zero(model.nv);
  dVdq = Matrix6X<S>::Zero(6, model.nv);
  dAdq = Matrix6X<S>::Zero(6, model.nv);
  dAdv = Matrix6X<S>::Zero(6, model.nv);
  Bh.assign(nb, Vec3<S>::Zero());
  B22.assign(nb, Mat3<S>::Zero());
  dtau_dq = MatrixX<S>::Zero(model.nv, model.nv);
  dtau_dv = MatrixX<S>::Zero(model.nv, model.nv);
}

using Data = DataTpl<double>;

}  // namespace splitmpc::model
