// Tests of model/model: the tree built from the URDF (bodies, joint order, frames) and its mass
// properties against an independent computation from the URDF inertials.

#include <catch2/catch.hpp>

#include <functional>
#include <map>
#include <random>

#include <Eigen/Geometry>

#include "model/configuration.hpp"
#include "model/dynamics.hpp"
#include "test_util.hpp"

using namespace splitmpc;
using namespace splitmpc::model;

namespace {

Eigen::Isometry3d pose(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

/// Total mass and world centre of mass straight from the URDF: every link's pose by walking the
/// URDF tree with Eigen's own transforms (no code of model/ involved).
std::pair<double, Eigen::Vector3d> urdfMassAndCom(const RobotDescription& d, const Eigen::VectorXd& q) {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = q.head<3>();
  base.linear() = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).toRotationMatrix();
  double mass = 0;
  Eigen::Vector3d mc = Eigen::Vector3d::Zero();
  std::function<void(const urdf::Link&, const Eigen::Isometry3d&)> walk = [&](const urdf::Link& link,
                                                                           const Eigen::Isometry3d& T) {
    if (link.inertial) {
      mass += link.inertial->mass;
      mc += link.inertial->mass * (T * pose(link.inertial->origin).translation());
    }
    for (const auto& j : link.child_joints) {
      Eigen::Isometry3d Tc = T * pose(j->parent_to_joint_origin_transform);
      if (j->type != urdf::Joint::FIXED) {
        const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
        Tc.rotate(Eigen::AngleAxisd(q[7 + d.jointIndex(j->name)], axis.normalized()));
      }
      walk(*d.urdf->getLink(j->child_link_name), Tc);
    }
  };
  walk(*d.urdf->getRoot(), base);
  return {mass, mc / mass};
}

}  // namespace

TEST_CASE("the tree has one body per joint, in topological order, with the YAML velocity indices", "[model]") {
  for (const std::string& yaml : test::allRobotYamls()) {
    const RobotDescription d = loadRobotDescription(yaml);
    const Model model = buildModel(d);
    CHECK(model.nq == d.nq());
    CHECK(model.nv == d.nv());
    REQUIRE(model.nbodies == 1 + d.nj());
    CHECK(model.parent[0] == -1);
    for (int b = 1; b < model.nbodies; ++b) {
      const auto bu = static_cast<std::size_t>(b);
      CHECK(model.parent[bu] < b);  // topological order
      const int j = model.joint[bu];
      REQUIRE(j >= 0);
      CHECK(model.joint_names[static_cast<std::size_t>(j)] == d.joints[static_cast<std::size_t>(j)]);
      CHECK(model.idx_v[bu] == 6 + j);
      CHECK(model.idx_q[bu] == 7 + j);
      CHECK(model.body_of_joint[static_cast<std::size_t>(j)] == b);
      CHECK(d.urdf->getJoint(d.joints[static_cast<std::size_t>(j)])->child_link_name == model.body_names[bu]);
      // support = parent's support + own column
      std::vector<int> expected = model.support[static_cast<std::size_t>(model.parent[bu])];
      expected.push_back(6 + j);
      CHECK(model.support[bu] == expected);
    }
    CHECK(model.frames.size() == d.urdf->links_.size());
    for (std::size_t c = 0; c < d.contacts.size(); ++c)
      CHECK(model.frames[static_cast<std::size_t>(model.contact_frames[c])].name == d.contacts[c].frame);
    for (std::size_t e = 0; e < d.end_effectors.size(); ++e)
      CHECK(model.frames[static_cast<std::size_t>(model.end_effector_frames[e])].name == d.end_effectors[e].frame);
    CHECK_THROWS_AS(model.frameIndex("no_such_link"), std::out_of_range);
  }
}

TEST_CASE("toy robot: fixed links are folded into their parent body", "[model]") {
  const Model model = buildModel(loadRobotDescription(test::toyYaml()));
  // trunk (5 kg) + battery (1.2 kg) on a fixed joint; feet and ee are massless frames.
  CHECK(model.inertias[0].mass == Approx(6.2).epsilon(1e-15));
  const Frame& battery = model.frames[static_cast<std::size_t>(model.frameIndex("battery"))];
  CHECK(battery.body == 0);
  CHECK((battery.placement.p - Eigen::Vector3d(-0.05, 0, 0.04)).norm() < 1e-15);
  const Frame& ee = model.frames[static_cast<std::size_t>(model.frameIndex("arm_ee"))];
  CHECK(model.body_names[static_cast<std::size_t>(ee.body)] == "arm_link");
}

TEST_CASE("total mass and centre of mass match the URDF", "[model]") {
  for (const std::string& yaml : test::allRobotYamls()) {
    const RobotDescription d = loadRobotDescription(yaml);
    const Model model = buildModel(d);
    Data data(model);
    std::mt19937 rng(29);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = trial == 0 ? d.nominalConfiguration() : randomConfiguration(model, rng);
      const auto [mass, com] = urdfMassAndCom(d, q);
      // Sums of the same O(1-10) numbers in another order: 1e-12 relative.
      CHECK(model.totalMass() == Approx(mass).epsilon(1e-12));
      CHECK((centerOfMass(model, data, q) - com).norm() < 1e-12);
    }
  }
  // The robot classes: a ~20 kg quadruped, and an arm of 3 to 4 kg on top.
  const double quadruped = buildModel(loadRobotDescription(test::robotYaml("quadruped"))).totalMass();
  const double with_arm = buildModel(loadRobotDescription(test::robotYaml("quadruped_arm"))).totalMass();
  CHECK(quadruped == Approx(20.0).margin(2.0));
  CHECK(with_arm - quadruped == Approx(3.5).margin(0.5));
}
