#include "model/model.hpp"

#include <functional>
#include <stdexcept>

#include <Eigen/Geometry>
#include <urdf_model/model.h>

namespace splitmpc::model {

namespace {

SE3 toSE3(const urdf::Pose& pose) {
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return SE3(q.normalized().toRotationMatrix(),
             Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z));
}

/// Adds the inertial of `link` (placed at bMl in the body frame) to `body` (parallel axis theorem).
/// Massless links (no <inertial>, or mass 0, whose inertia loadRobotDescription checked to be 0)
/// add nothing.
void foldInertia(BodyInertia& body, const urdf::Link& link, const SE3& bMl) {
  if (!link.inertial || link.inertial->mass == 0.0) return;
  const urdf::Inertial& in = *link.inertial;
  const SE3 bMc = bMl * toSE3(in.origin);
  Eigen::Matrix3d Il;
  Il << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const double m1 = body.mass, m2 = in.mass, m = m1 + m2;
  const Eigen::Vector3d c1 = body.com, c2 = bMc.p;
  const Eigen::Vector3d c = (m1 * c1 + m2 * c2) / m;
  const Eigen::Vector3d d1 = c1 - c, d2 = c2 - c;
  // Each part's inertia moved from its own com to the common com: I + m (|d|^2 E - d d^T).
  auto shift = [](double mass, const Eigen::Vector3d& d) {
    return (mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose())).eval();
  };
  body.inertia_com = body.inertia_com + shift(m1, d1) + bMc.R * Il * bMc.R.transpose() + shift(m2, d2);
  body.mass = m;
  body.com = c;
}

}  // namespace

int Model::frameIndex(const std::string& frame_name) const {
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (frames[i].name == frame_name) return static_cast<int>(i);
  throw std::out_of_range("model '" + name + "': no frame named '" + frame_name + "'");
}

double Model::totalMass() const {
  double m = 0.0;
  for (const BodyInertia& b : inertias) m += b.mass;
  return m;
}

Model buildModel(const RobotDescription& d) {
  Model model;
  model.name = d.name;
  model.nj = d.nj();
  model.nq = d.nq();
  model.nv = d.nv();
  model.joint_names = d.joints;
  model.limits = d.limits;
  model.body_of_joint.assign(d.joints.size(), -1);

  const urdf::ModelInterface& urdf = *d.urdf;

  auto addBody = [&](const std::string& link, int parent, int joint, const SE3& placement,
                     const Eigen::Vector3d& axis) {
    model.body_names.push_back(link);
    model.parent.push_back(parent);
    model.joint.push_back(joint);
    model.idx_v.push_back(joint < 0 ? 0 : 6 + joint);
    model.idx_q.push_back(joint < 0 ? 0 : 7 + joint);
    model.nv_body.push_back(joint < 0 ? 6 : 1);
    model.joint_placement.push_back(placement);
    model.axis.push_back(axis);
    model.inertias.emplace_back();
    model.children.emplace_back();
    std::vector<int> support;
    if (parent >= 0) support = model.support[static_cast<std::size_t>(parent)];
    for (int k = 0; k < model.nv_body.back(); ++k) support.push_back(model.idx_v.back() + k);
    model.support.push_back(support);
    const int index = static_cast<int>(model.body_names.size()) - 1;
    if (parent >= 0) model.children[static_cast<std::size_t>(parent)].push_back(index);
    if (joint >= 0) model.body_of_joint[static_cast<std::size_t>(joint)] = index;
    return index;
  };

  // Depth-first over the URDF tree; `bMl` is the link frame in the frame of body `body`.
  std::function<void(const urdf::Link&, int, const SE3&)> visit = [&](const urdf::Link& link, int body,
                                                                       const SE3& bMl) {
    foldInertia(model.inertias[static_cast<std::size_t>(body)], link, bMl);
    model.frames.push_back({link.name, body, bMl});
    for (const auto& jp : link.child_joints) {
      const urdf::Joint& j = *jp;
      const urdf::Link& child = *urdf.getLink(j.child_link_name);
      const SE3 bMj = bMl * toSE3(j.parent_to_joint_origin_transform);
      if (j.type == urdf::Joint::FIXED) {
        visit(child, body, bMj);
      } else {  // revolute or continuous, in `joints` (validated by loadRobotDescription)
        const Eigen::Vector3d axis = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z).normalized();
        const int nb = addBody(child.name, body, d.jointIndex(j.name), bMj, axis);
        visit(child, nb, SE3::Identity());
      }
    }
  };
  addBody(d.base_link, -1, -1, SE3::Identity(), Eigen::Vector3d::Zero());
  visit(*urdf.getRoot(), 0, SE3::Identity());
  model.nbodies = static_cast<int>(model.body_names.size());
  model.body_of_v.assign(static_cast<std::size_t>(model.nv), 0);
  for (int b = 1; b < model.nbodies; ++b)
    model.body_of_v[static_cast<std::size_t>(model.idx_v[static_cast<std::size_t>(b)])] = b;

  for (const ContactSpec& c : d.contacts) {
    model.contact_frames.push_back(model.frameIndex(c.frame));
    model.contact_radius.push_back(c.radius);
  }
  for (const EndEffectorSpec& e : d.end_effectors) model.end_effector_frames.push_back(model.frameIndex(e.frame));
  return model;
}

}  // namespace splitmpc::model
