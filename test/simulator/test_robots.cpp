// Tests of config/robots: the two robots share the quadruped part exactly, and their physical
// figures are those of the Aliengo class (about 20 kg, 0.25 m thigh and calf) and a 3-4 kg arm
// with about 0.6 m reach.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "simulator/mjcf.hpp"

using splitmpc::model::RobotDescription;

namespace {

RobotDescription load(const std::string& name) {
  return splitmpc::model::loadRobotDescription(std::string(SPLITMPC_CONFIG_DIR) + "/robots/" + name + ".yaml");
}

bool samePose(const urdf::Pose& a, const urdf::Pose& b) {
  return a.position.x == b.position.x && a.position.y == b.position.y && a.position.z == b.position.z &&
         a.rotation.x == b.rotation.x && a.rotation.y == b.rotation.y && a.rotation.z == b.rotation.z &&
         a.rotation.w == b.rotation.w;
}

}  // namespace

TEST_CASE("quadruped_arm contains the quadruped unchanged", "[robots]") {
  const RobotDescription quad = load("quadruped"), arm = load("quadruped_arm");
  for (const auto& [name, link] : quad.urdf->links_) {
    INFO("link " << name);
    const auto other = arm.urdf->getLink(name);
    REQUIRE(other);
    REQUIRE(bool(link->inertial) == bool(other->inertial));
    if (link->inertial) {
      const auto &a = *link->inertial, &b = *other->inertial;
      CHECK(a.mass == b.mass);
      CHECK(samePose(a.origin, b.origin));
      CHECK((a.ixx == b.ixx && a.ixy == b.ixy && a.ixz == b.ixz && a.iyy == b.iyy && a.iyz == b.iyz && a.izz == b.izz));
    }
  }
  for (const auto& [name, joint] : quad.urdf->joints_) {
    INFO("joint " << name);
    const auto other = arm.urdf->getJoint(name);
    REQUIRE(other);
    CHECK(joint->type == other->type);
    CHECK(joint->parent_link_name == other->parent_link_name);
    CHECK(joint->child_link_name == other->child_link_name);
    CHECK(samePose(joint->parent_to_joint_origin_transform, other->parent_to_joint_origin_transform));
    CHECK((joint->axis.x == other->axis.x && joint->axis.y == other->axis.y && joint->axis.z == other->axis.z));
  }
  for (int i = 0; i < quad.nj(); ++i) {
    const auto u = static_cast<std::size_t>(i);
    CHECK(arm.joints[u] == quad.joints[u]);
    CHECK(arm.limits[u].effort == quad.limits[u].effort);
    CHECK(arm.limits[u].velocity == quad.limits[u].velocity);
    CHECK(arm.nominal_posture[i] == quad.nominal_posture[i]);
  }
  CHECK(arm.nominal_base_height == quad.nominal_base_height);
}

TEST_CASE("robot figures are those of the Aliengo class and a small arm", "[robots]") {
  const RobotDescription quad = load("quadruped"), arm = load("quadruped_arm");
  auto m_quad = splitmpc::simulator::loadMujocoModel(quad);
  auto m_arm = splitmpc::simulator::loadMujocoModel(arm);
  const double quad_mass = mj_getTotalmass(m_quad.get());
  const double arm_mass = mj_getTotalmass(m_arm.get()) - quad_mass;
  CHECK(quad_mass > 19.0);
  CHECK(quad_mass < 22.0);
  CHECK(arm_mass > 3.0);
  CHECK(arm_mass < 4.0);
  // Torque limits: HAA/HFE 44 Nm, KFE 55 Nm; arm shoulder/elbow 20-30 Nm, wrist less.
  for (int i = 0; i < arm.nj(); ++i) {
    const std::string& j = arm.joints[static_cast<std::size_t>(i)];
    const double e = arm.limits[static_cast<std::size_t>(i)].effort;
    if (j.find("KFE") != std::string::npos) CHECK(e == 55.0);
    else if (j.find("HAA") != std::string::npos || j.find("HFE") != std::string::npos) CHECK(e == 44.0);
    else if (j == "arm_j1" || j == "arm_j2" || j == "arm_j3") CHECK((e >= 20.0 && e <= 30.0));
    else CHECK(e < 20.0);
  }
  // Reach: shoulder pitch axis to the end-effector with the arm stretched (q = 0), 0.55-0.65 m.
  auto d = splitmpc::simulator::MjDataPtr(mj_makeData(m_arm.get()));
  mj_kinematics(m_arm.get(), d.get());
  const int shoulder = mj_name2id(m_arm.get(), mjOBJ_SITE, "arm_link2");
  const int ee = mj_name2id(m_arm.get(), mjOBJ_SITE, "arm_ee");
  double reach = 0.0;
  for (int k = 0; k < 3; ++k) reach += std::pow(d->site_xpos[3 * ee + k] - d->site_xpos[3 * shoulder + k], 2);
  reach = std::sqrt(reach);
  CHECK(reach > 0.55);
  CHECK(reach < 0.65);
  // Thigh and calf 0.25 m: hip-to-knee and knee-to-foot distances at any posture.
  const int hfe = mj_name2id(m_quad.get(), mjOBJ_SITE, "LF_thigh");
  const int kfe = mj_name2id(m_quad.get(), mjOBJ_SITE, "LF_calf");
  const int foot = mj_name2id(m_quad.get(), mjOBJ_SITE, "LF_foot");
  auto dq = splitmpc::simulator::MjDataPtr(mj_makeData(m_quad.get()));
  mj_kinematics(m_quad.get(), dq.get());
  auto dist = [&](int a, int b) {
    double s = 0.0;
    for (int k = 0; k < 3; ++k) s += std::pow(dq->site_xpos[3 * a + k] - dq->site_xpos[3 * b + k], 2);
    return std::sqrt(s);
  };
  CHECK(dist(hfe, kfe) == Approx(0.25).margin(1e-12));
  CHECK(dist(kfe, foot) == Approx(0.25).margin(1e-12));
}

TEST_CASE("the published robots load from the installed example-robot-data and stand on their feet", "[robots]") {
  struct Case {
    std::string name;
    double mass_lo, mass_hi;  // kg: the published figures (solo12 2.5 kg, ANYmal C 52 kg, ANYmal B + Kinova 36 kg) +-10 %
    int joints;
    int trunk_shapes;  // primitive <collision> shapes of the base and the links fixed to it (solo12: meshes only)
    int visual_meshes;  // <visual> meshes of the URDF
  };
  for (const Case& c : {Case{"solo12", 2.25, 2.75, 12, 0, 17}, Case{"anymal_c", 47.0, 57.0, 12, 13, 45},
                        Case{"anymal_kinova", 32.5, 39.5, 18, 11, 36}}) {
    INFO(c.name);
    const RobotDescription r = load(c.name);
    // Read from the installed package, not from a copy in the repository.
    CHECK(r.urdf_path.rfind(splitmpc::model::packageShareDir() + "/example-robot-data/robots/", 0) == 0);
    CHECK(r.nj() == c.joints);
    auto m = splitmpc::simulator::loadMujocoModel(r);
    const double mass = mj_getTotalmass(m.get());
    CHECK(mass > c.mass_lo);
    CHECK(mass < c.mass_hi);
    // At the nominal configuration every foot sphere touches the floor: its centre is one radius
    // above z = 0 (base_height is written to 1e-6 m), and the trunk is above it.
    auto d = splitmpc::simulator::MjDataPtr(mj_makeData(m.get()));
    mj_resetDataKeyframe(m.get(), d.get(), 0);
    mj_kinematics(m.get(), d.get());
    const splitmpc::simulator::MujocoMap map = splitmpc::simulator::mapMujocoModel(*m, r);
    for (std::size_t k = 0; k < r.contacts.size(); ++k) {
      INFO("contact " << r.contacts[k].name);
      CHECK(d->site_xpos[3 * map.contact_site[k] + 2] - r.contacts[k].radius == Approx(0.0).margin(2e-6));
    }
    // What touches the floor (simulator.yaml trunk_contact): the foot spheres and the trunk's
    // primitive collision shapes, each its own geom.
    splitmpc::simulator::MjcfOptions with_trunk;
    with_trunk.trunk_contact = true;
    auto mt = splitmpc::simulator::loadMujocoModel(r, with_trunk);
    int touching = 0;
    for (int g = 0; g < mt->ngeom; ++g) touching += mt->geom_contype[g] == 2 ? 1 : 0;
    CHECK(touching == static_cast<int>(r.contacts.size()) + c.trunk_shapes);
    // Every <visual> mesh of the URDF is drawn: solo12's are STL, the ANYmals' and the Kinova's
    // Collada, drawn from the STL copies scripts/install-deps writes beside them.
    int visual_meshes = 0, mesh_geoms = 0;
    for (const auto& [name, link] : r.urdf->links_)
      for (const auto& v : link->visual_array) visual_meshes += v->geometry && v->geometry->type == urdf::Geometry::MESH;
    for (int g = 0; g < m->ngeom; ++g) mesh_geoms += m->geom_type[g] == mjGEOM_MESH;
    CHECK(visual_meshes == c.visual_meshes);
    CHECK(mesh_geoms == visual_meshes);
  }
}
