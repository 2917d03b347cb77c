#pragma once
// Forward kinematics, frame placements, frame velocities and Jacobians, and the derivatives of
// frame position and velocity with respect to q (tangent, see configuration.hpp) and v.
// All functions are templated on the scalar type of the Data (double, AutoDiffScalar) and do not
// allocate. Inputs: q (nq), v (nv) as in the shared conventions (base twist in the base frame).

#include <Eigen/Core>

#include "model/model.hpp"
#include "model/spatial.hpp"

namespace splitmpc::model {

/// Frame in which a frame velocity or Jacobian is expressed.
enum class ReferenceFrame {
  WORLD,                // world Pluecker coordinates (linear part: velocity of the point at the world origin)
  LOCAL,                // the frame's own axes, at the frame origin
  LOCAL_WORLD_ALIGNED,  // world axes, at the frame origin: [velocity of the frame origin; angular], world
};

namespace detail {

/// Placement and world motion-subspace columns of body i from its parent (both in data).
template <typename S, typename Dq>
inline void kinematicsStep(const Model& model, DataTpl<S>& data, int i, const Eigen::MatrixBase<Dq>& q) {
  const auto iu = static_cast<std::size_t>(i);
  if (i == 0) {
    const Mat3<S> R = quaternionToRotation<S>(q[3], q[4], q[5], q[6]);
    data.oMi[0] = SE3Tpl<S>(R, q.template head<3>());
    const Vec3<S>& p = data.oMi[0].p;
    for (int c = 0; c < 3; ++c) {
      const Vec3<S> r = R.col(c);
      data.J.col(c) << r, Vec3<S>::Zero();
      data.J.col(3 + c) << p.cross(r), r;
    }
    return;
  }
  const SE3Tpl<S>& jp = data.joint_placement[iu];
  const Mat3<S> Rq = axisAngleRotation<S>(data.axis[iu], q[model.idx_q[iu]]);
  const SE3Tpl<S>& oMp = data.oMi[static_cast<std::size_t>(model.parent[iu])];
  SE3Tpl<S>& oMi = data.oMi[iu];
  const Mat3<S> oRj = oMp.R * jp.R;
  oMi.R.noalias() = oRj * Rq;
  oMi.p = oMp.R * jp.p + oMp.p;
  const Vec3<S> z = oRj * data.axis[iu];
  data.J.col(model.idx_v[iu]) << oMi.p.cross(z), z;
}

}  // namespace detail

/// Body placements data.oMi (body -> world) and world motion-subspace columns data.J (6 x nv) at
/// q (nq).
template <typename S, typename Dq>
void forwardKinematics(const Model& model, DataTpl<S>& data, const Eigen::MatrixBase<Dq>& q) {
  for (int i = 0; i < model.nbodies; ++i) detail::kinematicsStep(model, data, i, q);
}

/// As forwardKinematics(q) plus the world twists data.v of every body for v (nv).
template <typename S, typename Dq, typename Dv>
void forwardKinematics(const Model& model, DataTpl<S>& data, const Eigen::MatrixBase<Dq>& q,
                       const Eigen::MatrixBase<Dv>& v) {
  for (int i = 0; i < model.nbodies; ++i) {
    detail::kinematicsStep(model, data, i, q);
    const auto iu = static_cast<std::size_t>(i);
    if (i == 0) {
      data.v[0] = data.oMi[0].actMotion(v.template head<6>());
    } else {
      const int k = model.idx_v[iu];
      data.v[iu] = data.v[static_cast<std::size_t>(model.parent[iu])] + data.J.col(k) * v[k];
    }
  }
}

/// data.oMf (frame -> world) for every frame; needs forwardKinematics.
template <typename S>
void updateFramePlacements(const Model& model, DataTpl<S>& data) {
  for (std::size_t f = 0; f < model.frames.size(); ++f)
    data.oMf[f] = data.oMi[static_cast<std::size_t>(model.frames[f].body)] * data.frame_placement[f];
}

/// Placement of frame `frame` (frame -> world, m), stored in data.oMf[frame]; needs forwardKinematics.
template <typename S>
const SE3Tpl<S>& updateFramePlacement(const Model& model, DataTpl<S>& data, int frame) {
  const auto fu = static_cast<std::size_t>(frame);
  data.oMf[fu] = data.oMi[static_cast<std::size_t>(model.frames[fu].body)] * data.frame_placement[fu];
  return data.oMf[fu];
}

/// Jacobian (6 x nv) of the velocity of frame `frame` in `rf` coordinates ([linear; angular],
/// m/s and rad/s per unit of v). Columns that do not move the frame are set to zero. The top three
/// rows for LOCAL_WORLD_ALIGNED are also the derivative of the frame position (world, m) with
/// respect to the tangent of q. Needs forwardKinematics (updates data.oMf[frame]).
template <typename S, typename DJ>
void frameJacobian(const Model& model, DataTpl<S>& data, int frame, ReferenceFrame rf,
                   const Eigen::MatrixBase<DJ>& J_out) {
  auto& Jf = const_cast<Eigen::MatrixBase<DJ>&>(J_out);
  const SE3Tpl<S>& oMf = updateFramePlacement(model, data, frame);
  const int body = model.frames[static_cast<std::size_t>(frame)].body;
  Jf.setZero();
  for (int k : model.support[static_cast<std::size_t>(body)]) {
    const Vec6<S> s = data.J.col(k);
    switch (rf) {
      case ReferenceFrame::WORLD:
        Jf.col(k) = s;
        break;
      case ReferenceFrame::LOCAL_WORLD_ALIGNED:
        Jf.col(k).template head<3>() = s.template head<3>() + s.template tail<3>().cross(oMf.p);
        Jf.col(k).template tail<3>() = s.template tail<3>();
        break;
      case ReferenceFrame::LOCAL:
        Jf.col(k) = oMf.actInvMotion(s);
        break;
    }
  }
}

/// Velocity of frame `frame` in `rf` coordinates ([linear m/s; angular rad/s]); needs
/// forwardKinematics(q, v) (updates data.oMf[frame]).
template <typename S>
Vec6<S> frameVelocity(const Model& model, DataTpl<S>& data, int frame, ReferenceFrame rf) {
  const SE3Tpl<S>& oMf = updateFramePlacement(model, data, frame);
  const Vec6<S>& vb = data.v[static_cast<std::size_t>(model.frames[static_cast<std::size_t>(frame)].body)];
  switch (rf) {
    case ReferenceFrame::WORLD:
      return vb;
    case ReferenceFrame::LOCAL:
      return oMf.actInvMotion(vb);
    case ReferenceFrame::LOCAL_WORLD_ALIGNED:
    default: {
      Vec6<S> r;
      r.template head<3>() = vb.template head<3>() + vb.template tail<3>().cross(oMf.p);
      r.template tail<3>() = vb.template tail<3>();
      return r;
    }
  }
}

/// Derivatives of the LOCAL_WORLD_ALIGNED frame velocity [linear; angular] (world axes, at the
/// frame origin) with respect to the tangent of q (dv_dq, 6 x nv) and v (dv_dv, 6 x nv, equal to
/// the LOCAL_WORLD_ALIGNED Jacobian). Needs forwardKinematics(q, v).
template <typename S, typename Dq, typename Dv>
void frameVelocityDerivatives(const Model& model, DataTpl<S>& data, int frame,
                              const Eigen::MatrixBase<Dq>& dv_dq_out, const Eigen::MatrixBase<Dv>& dv_dv_out) {
  auto& dq = const_cast<Eigen::MatrixBase<Dq>&>(dv_dq_out);
  auto& dv = const_cast<Eigen::MatrixBase<Dv>&>(dv_dv_out);
  const SE3Tpl<S>& oMf = updateFramePlacement(model, data, frame);
  const auto body = static_cast<std::size_t>(model.frames[static_cast<std::size_t>(frame)].body);
  const Vec6<S>& vi = data.v[body];
  const Vec3<S> wi = vi.template tail<3>();
  const Vec3<S>& p = oMf.p;
  dq.setZero();
  dv.setZero();
  for (int k : model.support[body]) {
    const Vec6<S> s = data.J.col(k);
    const Vec3<S> jl = s.template head<3>() + s.template tail<3>().cross(p);
    dv.col(k).template head<3>() = jl;
    dv.col(k).template tail<3>() = s.template tail<3>();
    // d v_body / d q_k = s_k x (v_body - v_parent(k)) (world twists); v_parent = 0 for the base.
    Vec6<S> rel = vi;
    const int bk = model.body_of_v[static_cast<std::size_t>(k)];
    if (bk > 0) rel -= data.v[static_cast<std::size_t>(model.parent[static_cast<std::size_t>(bk)])];
    const Vec6<S> u = crossMotion<S>(s, rel);
    dq.col(k).template head<3>() = u.template head<3>() + u.template tail<3>().cross(p) + wi.cross(jl);
    dq.col(k).template tail<3>() = u.template tail<3>();
  }
}

}  // namespace splitmpc::model
