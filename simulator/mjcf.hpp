#pragma once
// The simulator's MuJoCo model, generated from the same RobotDescription (URDF + YAML) as the
// controller's dynamics model, at launch time, so the two cannot drift apart.
//
// Generated MJCF, per URDF link: links joined by revolute or continuous joints become MuJoCo bodies
// with a hinge (unlimited for a joint without position limits); locked joints are fixed joints;
// links joined by fixed joints are folded into their parent body (inertia merged, a site left at the
// link frame). Every URDF link is a site named like the link (body frames included), so that any
// frame can be looked up with mj_name2id(m, mjOBJ_SITE, link). The base gets a free joint named
// "root"; motors are named like their joints and numbered in YAML joint order (ctrl[i] = tau_i);
// each contact gets a sphere geom "<contact>_contact" at its frame, the only geoms (with the trunk,
// if enabled) that touch the floor. Visual geoms (group 1, no contacts, the URDF material's colour
// or grey) are the URDF <visual> primitives and meshes; a link none of whose visuals can be drawn
// shows its <collision> primitives. MuJoCo 2.2 reads STL meshes only: a mesh is drawn from its file
// if that is an STL, else from the copy FILE.stl beside it (scripts/install-deps writes those for the
// Collada meshes of the published robots with scripts/lib/collada_to_stl.py), else not at all.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "model/robot_description.hpp"

namespace splitmpc::simulator {

/// Physics options of the generated model. Defaults: no joint damping/armature so that MuJoCo's
/// M(q) and bias forces match the URDF rigid-body model exactly (the oracle of the model tests).
struct MjcfOptions {
  double timestep = 0.001;            // s, physics step
  double gravity_z = -9.81;           // m/s^2, world z component of gravity
  double friction = 0.9;              // foot-floor sliding friction coefficient (-)
  double torsional_friction = 0.005;  // MuJoCo torsional friction (m)
  double rolling_friction = 0.0001;   // MuJoCo rolling friction (m)
  double contact_timeconst = 0.005;   // s, contact solref[0] (keep >= 2 timestep)
  double contact_dampratio = 1.0;     // contact solref[1] (-)
  double joint_damping = 0.0;         // Nm s/rad, every hinge
  double joint_armature = 0.0;        // kg m^2, every hinge
  bool trunk_contact = false;         // the base link's collision primitives also touch the floor
  bool elliptic_cone = false;         // friction cone: elliptic (true) or pyramidal (false)
  bool ctrl_limited = true;           // motors clamp ctrl to +-effort (URDF/YAML effort limit)
  bool visual_meshes = true;          // draw the URDF's visual meshes (loadMujocoModel turns it off
                                      // and retries if MuJoCo refuses a mesh without naming it)
  std::string integrator = "Euler";   // MuJoCo integrator: Euler | RK4 | implicit
  int offscreen_width = 1280;         // px, offscreen buffer (for --record)
  int offscreen_height = 720;         // px
};

/// MJCF XML text of the robot standing on a floor plane (see the file comment for the layout).
/// Throws ConfigError (naming the URDF file and link) for a moving link without mass or an
/// option out of range.
std::string generateMjcf(const model::RobotDescription& robot, const MjcfOptions& options = {});

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// Generates the MJCF and compiles it with mj_loadXML from an in-memory VFS (no file written; mesh
/// files are read from disk). MuJoCo's compiler message is rethrown as ConfigError naming the robot
/// YAML. A visual mesh MuJoCo refuses (an STL it cannot read) is left out and the model compiled
/// again, with a warning on stderr naming the file and MuJoCo's message; if MuJoCo's message names
/// no mesh, the model is compiled without any.
MjModelPtr loadMujocoModel(const model::RobotDescription& robot, const MjcfOptions& options = {});

/// Name of the MuJoCo sphere geom of a contact (e.g. "LF_contact").
std::string contactGeomName(const model::ContactSpec& contact);

/// Where the robot's quantities live in a MuJoCo model made by loadMujocoModel (looked up by name,
/// since MuJoCo numbers joints in tree order), plus the conversion to and from the controller's
/// convention: q (nq = 7 + nj) = [p_world (3), quat base->world (w,x,y,z), joints (YAML order)],
/// v (nv = 6 + nj) = [v_lin base frame (3), omega base frame (3), joint rates (YAML order)];
/// MuJoCo's free-joint qvel is [v_lin world frame; omega body frame].
struct MujocoMap {
  int base_body = -1;                    // body id of the base link
  int base_qpos_adr = -1;                // qpos address of the free joint (7 entries)
  int base_dof_adr = -1;                 // qvel address of the free joint (6 entries)
  std::vector<int> joint_id;             // per YAML joint: MuJoCo joint id
  std::vector<int> joint_qpos_adr;       // per YAML joint: qpos address
  std::vector<int> joint_dof_adr;        // per YAML joint: qvel / dof address
  std::vector<int> actuator_id;          // per YAML joint: motor id (= YAML index)
  std::vector<int> contact_site;         // per YAML contact: site id of its frame
  std::vector<int> contact_geom;         // per YAML contact: sphere geom id
  std::vector<int> end_effector_site;    // per YAML end-effector: site id of its frame

  int nj() const { return static_cast<int>(joint_id.size()); }

  /// q (7 + nj), v (6 + nj) in the controller convention -> qpos (m.nq), qvel (m.nv).
  void toMujoco(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                mjtNum* qpos, mjtNum* qvel) const;
  /// qpos (m.nq), qvel (m.nv) -> q (7 + nj), v (6 + nj) in the controller convention.
  void fromMujoco(const mjtNum* qpos, const mjtNum* qvel, Eigen::Ref<Eigen::VectorXd> q,
                  Eigen::Ref<Eigen::VectorXd> v) const;
};

/// Looks every YAML joint, contact and end-effector up by name; throws ConfigError naming the
/// robot YAML and the missing element.
MujocoMap mapMujocoModel(const mjModel& m, const model::RobotDescription& robot);

}  // namespace splitmpc::simulator
