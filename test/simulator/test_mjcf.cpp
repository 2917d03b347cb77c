// Tests of simulator/mjcf: the MuJoCo model generated from the robot description agrees with the
// URDF (mass, centre of mass, names, addresses) and the nominal posture stands on the floor.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include "model/config_error.hpp"
#include "simulator/mjcf.hpp"

using splitmpc::model::RobotDescription;
using splitmpc::simulator::loadMujocoModel;
using splitmpc::simulator::mapMujocoModel;

namespace {

std::string robotYaml(const std::string& name) {
  return std::string(SPLITMPC_CONFIG_DIR) + "/robots/" + name + ".yaml";
}

// Mass and centre of mass straight from the URDF text as parsed by urdfdom, composing the link
// poses along the tree at q = 0 with the base at the origin (independent of the MJCF generator).
void urdfMassAndCom(const RobotDescription& r, double& mass, Eigen::Vector3d& com) {
  mass = 0.0;
  com.setZero();
  std::function<void(const urdf::Link&, const Eigen::Isometry3d&)> walk = [&](const urdf::Link& link,
                                                                              const Eigen::Isometry3d& T) {
    if (link.inertial) {
      const auto& p = link.inertial->origin.position;
      mass += link.inertial->mass;
      com += link.inertial->mass * (T * Eigen::Vector3d(p.x, p.y, p.z));
    }
    for (const auto& j : link.child_joints) {
      const auto& o = j->parent_to_joint_origin_transform;
      Eigen::Isometry3d Tj = Eigen::Isometry3d::Identity();
      Tj.linear() = Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z).toRotationMatrix();
      Tj.translation() = Eigen::Vector3d(o.position.x, o.position.y, o.position.z);
      walk(*r.urdf->getLink(j->child_link_name), T * Tj);
    }
  };
  walk(*r.urdf->getLink(r.base_link), Eigen::Isometry3d::Identity());
  com /= mass;
}

}  // namespace

TEST_CASE("both robots compile in MuJoCo with the URDF's mass and centre of mass", "[mjcf]") {
  for (const std::string name : {"quadruped", "quadruped_arm"}) {
    SECTION(name) {
      const RobotDescription robot = splitmpc::model::loadRobotDescription(robotYaml(name));
      auto m = loadMujocoModel(robot);
      REQUIRE(m);
      CHECK(m->nq == robot.nq());
      CHECK(m->nv == robot.nv());
      CHECK(m->nu == robot.nj());
      CHECK(m->opt.timestep == Approx(0.001).epsilon(0));
      CHECK(m->opt.gravity[2] == Approx(-9.81).epsilon(0));

      double mass = 0.0;
      Eigen::Vector3d com;
      urdfMassAndCom(robot, mass, com);
      // Tolerance 1e-12 kg: the MJCF carries the URDF masses with 17 significant digits.
      CHECK(mj_getTotalmass(m.get()) == Approx(mass).margin(1e-12));

      // Centre of mass at q = 0, base at the origin: MuJoCo's subtree_com of the base vs the URDF.
      // 1e-12 m: the same numbers composed in a different order (round-off only).
      auto d = splitmpc::simulator::MjDataPtr(mj_makeData(m.get()));
      mj_resetData(m.get(), d.get());
      d->qpos[2] = 0.0;  // body pos puts the base at the nominal height; the URDF walk starts at 0
      mj_forward(m.get(), d.get());
      const int base = mj_name2id(m.get(), mjOBJ_BODY, robot.base_link.c_str());
      for (int k = 0; k < 3; ++k) CHECK(d->subtree_com[3 * base + k] == Approx(com[k]).margin(1e-12));
    }
  }
}

TEST_CASE("every YAML joint, contact and end-effector is found at a consistent address", "[mjcf]") {
  for (const std::string name : {"quadruped", "quadruped_arm"}) {
    SECTION(name) {
      const RobotDescription robot = splitmpc::model::loadRobotDescription(robotYaml(name));
      auto m = loadMujocoModel(robot);
      const auto map = mapMujocoModel(*m, robot);
      CHECK(map.base_qpos_adr == 0);
      CHECK(map.base_dof_adr == 0);
      REQUIRE(map.nj() == robot.nj());
      std::vector<int> seen_qpos(static_cast<std::size_t>(m->nq), 0);
      for (int i = 0; i < robot.nj(); ++i) {
        const auto u = static_cast<std::size_t>(i);
        INFO("joint " << robot.joints[u]);
        const int j = map.joint_id[u];
        CHECK(std::string(mj_id2name(m.get(), mjOBJ_JOINT, j)) == robot.joints[u]);
        CHECK(m->jnt_type[j] == mjJNT_HINGE);
        CHECK(map.joint_qpos_adr[u] >= 7);
        CHECK(map.joint_dof_adr[u] == map.joint_qpos_adr[u] - 1);  // hinges after one free joint
        seen_qpos[static_cast<std::size_t>(map.joint_qpos_adr[u])] += 1;
        // Motors are numbered in YAML order and act on their own joint with the URDF effort limit.
        CHECK(map.actuator_id[u] == i);
        CHECK(m->actuator_trnid[2 * i] == j);
        CHECK(m->actuator_ctrlrange[2 * i + 1] == robot.limits[u].effort);
        CHECK(m->jnt_range[2 * j] == robot.limits[u].lower);
        CHECK(m->jnt_range[2 * j + 1] == robot.limits[u].upper);
      }
      for (int k = 7; k < m->nq; ++k) CHECK(seen_qpos[static_cast<std::size_t>(k)] == 1);
      REQUIRE(map.contact_site.size() == robot.contacts.size());
      for (std::size_t c = 0; c < robot.contacts.size(); ++c) {
        CHECK(std::string(mj_id2name(m.get(), mjOBJ_SITE, map.contact_site[c])) == robot.contacts[c].frame);
        const int g = map.contact_geom[c];
        CHECK(m->geom_type[g] == mjGEOM_SPHERE);
        CHECK(m->geom_size[3 * g] == robot.contacts[c].radius);
        CHECK(m->geom_bodyid[g] == m->site_bodyid[map.contact_site[c]]);
      }
      REQUIRE(map.end_effector_site.size() == robot.end_effectors.size());
      for (std::size_t e = 0; e < robot.end_effectors.size(); ++e)
        CHECK(std::string(mj_id2name(m.get(), mjOBJ_SITE, map.end_effector_site[e])) ==
              robot.end_effectors[e].frame);
      // Every URDF link is a site.
      for (const auto& [link_name, link] : robot.urdf->links_)
        CHECK(mj_name2id(m.get(), mjOBJ_SITE, link_name.c_str()) >= 0);
    }
  }
}

TEST_CASE("nominal standing posture puts the feet on the floor, under the hips", "[mjcf]") {
  for (const std::string name : {"quadruped", "quadruped_arm"}) {
    SECTION(name) {
      const RobotDescription robot = splitmpc::model::loadRobotDescription(robotYaml(name));
      auto m = loadMujocoModel(robot);
      const auto map = mapMujocoModel(*m, robot);
      auto d = splitmpc::simulator::MjDataPtr(mj_makeData(m.get()));
      const Eigen::VectorXd q = robot.nominalConfiguration();
      const Eigen::VectorXd v = Eigen::VectorXd::Zero(robot.nv());
      map.toMujoco(q, v, d->qpos, d->qvel);
      mj_kinematics(m.get(), d.get());
      for (std::size_t c = 0; c < robot.contacts.size(); ++c) {
        INFO("contact " << robot.contacts[c].name);
        const double* p = d->site_xpos + 3 * map.contact_site[c];
        // 1 mm: the required standing accuracy (the YAML base height is rounded to 1 um).
        CHECK(std::abs(p[2] - robot.contacts[c].radius) < 1e-3);
      }
      // The keyframe "nominal" holds the same posture.
      const int key = mj_name2id(m.get(), mjOBJ_KEY, "nominal");
      REQUIRE(key >= 0);
      for (int k = 0; k < m->nq; ++k) CHECK(m->key_qpos[key * m->nq + k] == Approx(d->qpos[k]).margin(0));
    }
  }
}

TEST_CASE("q/v conversion to MuJoCo and back is the identity and maps the base velocity frame", "[mjcf]") {
  const RobotDescription robot = splitmpc::model::loadRobotDescription(robotYaml("quadruped_arm"));
  auto m = loadMujocoModel(robot);
  const auto map = mapMujocoModel(*m, robot);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(robot.nq()), v(robot.nv());
    for (int k = 0; k < q.size(); ++k) q[k] = u(rng);
    for (int k = 0; k < v.size(); ++k) v[k] = u(rng);
    q.segment<4>(3).normalize();
    std::vector<mjtNum> qpos(static_cast<std::size_t>(m->nq)), qvel(static_cast<std::size_t>(m->nv));
    map.toMujoco(q, v, qpos.data(), qvel.data());
    // MuJoCo's free-joint linear velocity is world-frame: R(quat) * v_lin(base frame).
    const Eigen::Quaterniond quat(q[3], q[4], q[5], q[6]);
    const Eigen::Vector3d lin_world = quat * v.head<3>();
    // 1e-14: a rotation of unit-size numbers (round-off only).
    for (int k = 0; k < 3; ++k) CHECK(qvel[static_cast<std::size_t>(k)] == Approx(lin_world[k]).margin(1e-14));
    Eigen::VectorXd q2(robot.nq()), v2(robot.nv());
    map.fromMujoco(qpos.data(), qvel.data(), q2, v2);
    CHECK((q2 - q).cwiseAbs().maxCoeff() < 1e-14);
    CHECK((v2 - v).cwiseAbs().maxCoeff() < 1e-14);
  }
}

TEST_CASE("options out of range are refused with a message naming the option", "[mjcf]") {
  const RobotDescription robot = splitmpc::model::loadRobotDescription(robotYaml("quadruped"));
  splitmpc::simulator::MjcfOptions opt;
  opt.timestep = -0.001;
  CHECK_THROWS_WITH(splitmpc::simulator::generateMjcf(robot, opt),
                    Catch::Contains("MjcfOptions.timestep") && Catch::Contains("-0.001"));
  opt = {};
  opt.integrator = "Verlet";
  CHECK_THROWS_AS(splitmpc::simulator::generateMjcf(robot, opt), splitmpc::ConfigError);
}

TEST_CASE("only the feet touch the floor unless trunk contact is asked for", "[mjcf]") {
  const RobotDescription robot = splitmpc::model::loadRobotDescription(robotYaml("quadruped"));
  const int floor_type = 1, floor_affinity = 2;  // as generated for the floor plane
  auto touchesFloor = [&](const mjModel& m, int g) {
    return (m.geom_contype[g] & floor_affinity) != 0 || (m.geom_conaffinity[g] & floor_type) != 0;
  };
  for (const bool trunk : {false, true}) {
    splitmpc::simulator::MjcfOptions opt;
    opt.trunk_contact = trunk;
    auto m = loadMujocoModel(robot, opt);
    const auto map = mapMujocoModel(*m, robot);
    int touching = 0;
    for (int g = 0; g < m->ngeom; ++g) {
      if (std::string(mj_id2name(m.get(), mjOBJ_GEOM, g) ? mj_id2name(m.get(), mjOBJ_GEOM, g) : "") == "floor") continue;
      if (touchesFloor(*m, g)) ++touching;
    }
    CHECK(touching == static_cast<int>(robot.contacts.size()) + (trunk ? 1 : 0));
    for (int g : map.contact_geom) CHECK(touchesFloor(*m, g));
    CHECK((mj_name2id(m.get(), mjOBJ_GEOM, "trunk_collision") >= 0) == trunk);
  }
}

namespace {

// A binary STL tetrahedron with corners at the origin and at size (1, 0.6, 0.3) along the axes.
std::string tetrahedronStl(float size) {
  const float p[4][3] = {{0, 0, 0}, {size, 0, 0}, {0, 0.6f * size, 0}, {0, 0, 0.3f * size}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string out(80, '\0');
  const std::uint32_t n = 4;
  out.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& f : faces) {
    const float normal[3] = {0, 0, 0};
    out.append(reinterpret_cast<const char*>(normal), sizeof normal);
    for (int v : f) out.append(reinterpret_cast<const char*>(p[v]), 3 * sizeof(float));
    out.append(2, '\0');
  }
  return out;
}

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

// The quadruped's YAML and URDF copied to `dir`, with `visuals` added to the trunk link.
RobotDescription quadrupedWithVisuals(const std::filesystem::path& dir, const std::string& visuals) {
  std::filesystem::create_directories(dir);
  std::ifstream in(std::string(SPLITMPC_CONFIG_DIR) + "/robots/quadruped.urdf");
  std::stringstream urdf;
  urdf << in.rdbuf();
  std::string text = urdf.str();
  const std::string trunk = "<link name=\"trunk\">";
  text.insert(text.find(trunk) + trunk.size(), visuals);
  writeText(dir / "quadruped.urdf", text);
  std::filesystem::copy_file(robotYaml("quadruped"), dir / "quadruped.yaml", std::filesystem::copy_options::overwrite_existing);
  return splitmpc::model::loadRobotDescription((dir / "quadruped.yaml").string());
}

std::string meshVisual(const std::string& file, const std::string& scale = "") {
  return "<visual><geometry><mesh filename=\"" + file + "\"" + (scale.empty() ? "" : " scale=\"" + scale + "\"") +
         "/></geometry></visual>";
}

}  // namespace

TEST_CASE("visual meshes are drawn from STL files without contacts, and unreadable ones are left out", "[mjcf]") {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("splitmpc_test_mjcf_meshes_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "meshes");
  writeText(dir / "meshes" / "tet.stl", tetrahedronStl(0.1f));
  writeText(dir / "meshes" / "part.dae", "<COLLADA/>");  // never opened: drawn from part.dae.stl
  writeText(dir / "meshes" / "part.dae.stl", tetrahedronStl(0.05f));
  const RobotDescription plain = splitmpc::model::loadRobotDescription(robotYaml("quadruped"));
  auto m0 = loadMujocoModel(plain);

  // The same file and scale twice (one asset), a Collada mesh with its STL copy, an absolute
  // file:// URI, and three that cannot be drawn (no file, no package, no STL copy).
  const RobotDescription robot = quadrupedWithVisuals(
      dir, meshVisual("meshes/tet.stl", "2 2 2") + meshVisual("meshes/tet.stl", "2 2 2") +
               meshVisual("meshes/part.dae") + meshVisual("file://" + (dir / "meshes" / "tet.stl").string()) +
               meshVisual("meshes/missing.stl") + meshVisual("package://no-such-package/x.stl") +
               meshVisual("meshes/tet.dae"));
  const std::string xml = splitmpc::simulator::generateMjcf(robot);
  auto m = loadMujocoModel(robot);
  CHECK(m->nmesh == 3);  // tet at scale 2, part, tet at scale 1
  int mesh_geoms = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_type[g] != mjGEOM_MESH) continue;
    ++mesh_geoms;
    CHECK(m->geom_contype[g] == 0);
    CHECK(m->geom_conaffinity[g] == 0);
    CHECK(m->geom_group[g] == 1);
    CHECK(m->body_parentid[m->geom_bodyid[g]] == 0);  // on the trunk, the world's child
  }
  CHECK(mesh_geoms == 4);
  CHECK(m->ngeom == m0->ngeom + 4);
  // Drawing changes no dynamics: the same masses and inertias, body by body.
  REQUIRE(m->nbody == m0->nbody);
  for (int b = 0; b < m->nbody; ++b) {
    CHECK(m->body_mass[b] == m0->body_mass[b]);
    for (int k = 0; k < 3; ++k) CHECK(m->body_inertia[3 * b + k] == m0->body_inertia[3 * b + k]);
  }
  // The files and the scale reach MuJoCo: the size of each mesh (RMS distance of its vertices from
  // their mean, unchanged by the frame MuJoCo moves a mesh to) is that of its file times its scale.
  // Vertices are floats: 1e-5 relative.
  auto size = [&](int mesh) {
    const int first = m->mesh_vertadr[mesh], n = m->mesh_vertnum[mesh];
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int v = first; v < first + n; ++v) mean += Eigen::Vector3f(m->mesh_vert + 3 * v).cast<double>();
    mean /= n;
    double sq = 0.0;
    for (int v = first; v < first + n; ++v) sq += (Eigen::Vector3f(m->mesh_vert + 3 * v).cast<double>() - mean).squaredNorm();
    return std::sqrt(sq / n);
  };
  CHECK(size(0) == Approx(2.0 * size(2)).epsilon(1e-5));
  CHECK(size(1) == Approx(0.5 * size(2)).epsilon(1e-5));
  CHECK(xml.find("missing.stl") == std::string::npos);
  CHECK(xml.find("tet.dae") == std::string::npos);

  // A visual_meshes = false model draws none of them.
  splitmpc::simulator::MjcfOptions no_meshes;
  no_meshes.visual_meshes = false;
  CHECK(loadMujocoModel(robot, no_meshes)->nmesh == 0);

  // An STL MuJoCo cannot read is left out (with a warning naming it), the other meshes are drawn.
  writeText(dir / "meshes" / "bad.stl", std::string(84, '\x7f'));
  const RobotDescription bad = quadrupedWithVisuals(dir / "bad", meshVisual("../meshes/tet.stl") + meshVisual("../meshes/bad.stl"));
  CHECK(splitmpc::simulator::generateMjcf(bad).find("bad.stl") != std::string::npos);
  auto mb = loadMujocoModel(bad);
  CHECK(mb->nmesh == 1);
  CHECK(mb->ngeom == m0->ngeom + 1);
  std::filesystem::remove_all(dir);
}
