// Partitions from config/partitions/ and the errors of loadPartition (overlap, gap, unknown name,
// wrong robot, empty subsystem), asserted on the messages; partitions derived from the kinematic
// tree (`auto: RULE`, derivePartition) against the shipped hand-written ones.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

#include "model/config_error.hpp"
#include "model/robot_description.hpp"
#include "ocp/partition.hpp"

using namespace splitmpc;

namespace {

model::RobotDescription robot(const std::string& name) {
  return model::loadRobotDescription(std::string(SPLITMPC_CONFIG_DIR) + "/robots/" + name + ".yaml");
}

/// Writes `text` to a temporary file (removed by the destructor).
struct TempFile {
  std::string path;
  explicit TempFile(const std::string& text) {
    path = "/tmp/splitmpc_partition_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++) + ".yaml";
    std::ofstream(path) << text;
  }
  ~TempFile() { std::remove(path.c_str()); }
  static int& counter() {
    static int c = 0;
    return c;
  }
};

std::string errorOf(const std::string& text, const model::RobotDescription& r) {
  TempFile f(text);
  try {
    ocp::loadPartition(f.path, r);
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    CHECK(m.rfind(f.path + ": ", 0) == 0);  // the message starts with the file
    return m.substr(f.path.size() + 2);
  }
  FAIL("no ConfigError for:\n" << text);
  return "";
}

const char* kHind = "  - {name: hind, joints: [LH_HAA, LH_HFE, LH_KFE, RH_HAA, RH_HFE, RH_KFE], contacts: [LH, RH]}\n";

}  // namespace

TEST_CASE("partition: the shipped partitions load and cover their robot", "[partition]") {
  const model::RobotDescription q = robot("quadruped"), qa = robot("quadruped_arm");
  struct Case {
    std::string file;
    const model::RobotDescription* r;
    std::size_t subsystems;
  };
  for (const Case& c : {Case{"quadruped_front_hind", &q, 2}, Case{"quadruped_left_right", &q, 2},
                        Case{"quadruped_per_leg", &q, 4}, Case{"quadruped_arm_front_hind_arm", &qa, 3},
                        Case{"quadruped_arm_per_leg_arm", &qa, 5}}) {
    INFO(c.file);
    const std::vector<ocp::Subsystem> p = ocp::loadPartition(ocp::partitionPath(c.file), *c.r);
    REQUIRE(p.size() == c.subsystems);
    std::vector<int> joints(static_cast<std::size_t>(c.r->nj()), 0), contacts(c.r->contacts.size(), 0);
    for (const ocp::Subsystem& s : p) {
      for (int j : s.joints) ++joints[static_cast<std::size_t>(j)];
      for (int k : s.contacts) ++contacts[static_cast<std::size_t>(k)];
    }
    for (int n : joints) CHECK(n == 1);
    for (int n : contacts) CHECK(n == 1);
  }
  const std::vector<ocp::Subsystem> fh = ocp::loadPartition(ocp::partitionPath("quadruped_front_hind"), q);
  CHECK(fh[0].name == "front");
  CHECK(fh[0].joints == std::vector<int>{0, 1, 2, 3, 4, 5});
  CHECK(fh[0].contacts == std::vector<int>{0, 1});
  CHECK(fh[1].joints == std::vector<int>{6, 7, 8, 9, 10, 11});
}

TEST_CASE("partition: errors name file, key, value and expectation", "[partition]") {
  const model::RobotDescription q = robot("quadruped");
  SECTION("overlap") {
    const std::string m = errorOf(
        "robot: quadruped\nsubsystems:\n"
        "  - {name: front, joints: [LF_HAA, LF_HFE, LF_KFE, RF_HAA, RF_HFE, RF_KFE], contacts: [LF, RF]}\n"
        "  - {name: hind, joints: [LH_HAA, LH_HFE, LF_KFE, LH_KFE, RH_HAA, RH_HFE, RH_KFE], contacts: [LH, RH]}\n",
        q);
    CHECK(m == "subsystems[1].joints[2] (line 4): 'LF_KFE' is already in subsystems[0] 'front' (expected each joint in "
               "exactly one subsystem)");
  }
  SECTION("contact overlap") {
    const std::string m = errorOf(
        "robot: quadruped\nsubsystems:\n"
        "  - {name: front, joints: [LF_HAA, LF_HFE, LF_KFE, RF_HAA, RF_HFE, RF_KFE], contacts: [LF, RF, LH]}\n" +
            std::string(kHind),
        q);
    CHECK(m == "subsystems[1].contacts[0] (line 4): 'LH' is already in subsystems[0] 'front' (expected each contact in "
               "exactly one subsystem)");
  }
  SECTION("gap") {
    const std::string m = errorOf(
        "robot: quadruped\nsubsystems:\n"
        "  - {name: front, joints: [LF_HAA, LF_HFE, RF_HAA, RF_HFE, RF_KFE], contacts: [LF, RF]}\n" + std::string(kHind),
        q);
    CHECK(m == "subsystems: joints LF_KFE are in no subsystem (expected every joint of quadruped in exactly one subsystem)");
  }
  SECTION("contact gap") {
    const std::string m = errorOf(
        "robot: quadruped\nsubsystems:\n"
        "  - {name: front, joints: [LF_HAA, LF_HFE, LF_KFE, RF_HAA, RF_HFE, RF_KFE], contacts: [LF]}\n" + std::string(kHind),
        q);
    CHECK(m == "subsystems: contacts RF are in no subsystem (expected every contact of quadruped in exactly one subsystem)");
  }
  SECTION("unknown joint") {
    const std::string m = errorOf(
        "robot: quadruped\nsubsystems:\n"
        "  - {name: front, joints: [LF_HAA, LF_HFE, LF_KNEE], contacts: [LF]}\n",
        q);
    CHECK(m == "subsystems[0].joints[2] (line 3): 'LF_KNEE' is not a joint of quadruped (expected one of: LF_HAA, LF_HFE, "
               "LF_KFE, RF_HAA, RF_HFE, RF_KFE, LH_HAA, LH_HFE, LH_KFE, RH_HAA, RH_HFE, RH_KFE)");
  }
  SECTION("unknown contact") {
    const std::string m = errorOf(
        "robot: quadruped\nsubsystems:\n"
        "  - {name: front, joints: [LF_HAA], contacts: [LF_FOOT]}\n",
        q);
    CHECK(m == "subsystems[0].contacts[0] (line 3): 'LF_FOOT' is not a contact of quadruped (expected one of: LF, RF, LH, RH)");
  }
  SECTION("wrong robot") {
    const std::string m = errorOf(
        "robot: quadruped_arm\nsubsystems:\n"
        "  - {name: front, joints: [LF_HAA], contacts: [LF]}\n",
        q);
    CHECK(m == "robot (line 1): 'quadruped_arm' is not the robot being partitioned (expected 'quadruped')");
  }
  SECTION("empty subsystem") {
    const std::string m = errorOf("robot: quadruped\nsubsystems:\n  - {name: front, joints: [], contacts: [LF]}\n", q);
    CHECK(m == "subsystems[0].joints (line 3): is empty (expected at least one joint of quadruped per subsystem)");
  }
  SECTION("repeated subsystem name") {
    const std::string m = errorOf(
        "robot: quadruped\nsubsystems:\n  - {name: a, joints: [LF_HAA]}\n  - {name: a, joints: [LF_HFE]}\n", q);
    CHECK(m == "subsystems[1].name (line 4): 'a' is used twice (expected unique subsystem names)");
  }
  SECTION("unknown key") {
    const std::string m = errorOf("robot: quadruped\nsubsystems:\n  - {name: a, joint: [LF_HAA]}\n", q);
    CHECK(m == "subsystems[0].joint (line 3): unknown key (expected one of: name, joints, contacts)");
  }
}

TEST_CASE("partition: the iteration budget per cycle is not a partition key", "[partition]") {
  // Its homes are admm.yaml's ipopt_iterations with the robot YAML's tuning (a subsystem's,
  // admm::forRobot) and ocp.yaml's solver.max_iter (the centralized MPC's); a partition file that
  // sets one is refused like any unknown key.
  const std::string m = errorOf(
      "robot: quadruped\nsubsystems:\n"
      "  - {name: front, joints: [LF_HAA, LF_HFE, LF_KFE, RF_HAA, RF_HFE, RF_KFE], contacts: [LF, RF]}\n" +
          std::string(kHind) + "mpc: {admm_iterations: 1, ipopt_iterations: 2}\n",
      robot("quadruped"));
  CHECK(m == "mpc (line 5): unknown key (expected one of: robot, subsystems, auto)");
}

namespace {

/// Names of the joints and contacts of each subsystem, for readable comparisons.
std::vector<std::string> described(const model::RobotDescription& r, const std::vector<ocp::Subsystem>& p) {
  std::vector<std::string> out;
  for (const ocp::Subsystem& s : p) out.push_back(ocp::describePartition(r, {s}));
  return out;
}

std::string ruleError(const model::RobotDescription& r, const std::string& rule) {
  try {
    ocp::derivePartition(r, rule, "--partition", "auto:" + rule);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("partition: rules derive the shipped hand-written partitions from the tree", "[partition]") {
  const model::RobotDescription q = robot("quadruped"), qa = robot("quadruped_arm");
  struct Case {
    std::string file, rule;
    const model::RobotDescription* r;
  };
  for (const Case& c : {Case{"quadruped_front_hind", "front_hind", &q}, Case{"quadruped_left_right", "left_right", &q},
                        Case{"quadruped_per_leg", "per_leg", &q}, Case{"quadruped_arm_front_hind_arm", "front_hind_arm", &qa},
                        Case{"quadruped_arm_per_leg_arm", "per_leg_arm", &qa}}) {
    INFO(c.file << " vs rule " << c.rule);
    const std::vector<ocp::Subsystem> shipped = ocp::loadPartition(ocp::partitionPath(c.file), *c.r);
    const std::vector<ocp::Subsystem> derived = ocp::derivePartition(*c.r, c.rule, "test", "auto");
    // Same subsystems in the same order (the ADMM iterates' order): names, joints, contacts.
    CHECK(described(*c.r, derived) == described(*c.r, shipped));
  }
  // The arm goes to its own subsystem whatever the leg rule.
  CHECK(described(qa, ocp::derivePartition(qa, "front_hind", "test", "auto")) ==
        described(qa, ocp::loadPartition(ocp::partitionPath("quadruped_arm_front_hind_arm"), qa)));
}

TEST_CASE("partition: `auto: RULE` in a file and its errors", "[partition]") {
  const model::RobotDescription q = robot("quadruped");
  {
    const TempFile f("robot: quadruped\nauto: left_right\n");
    CHECK(described(q, ocp::loadPartition(f.path, q)) ==
          described(q, ocp::loadPartition(ocp::partitionPath("quadruped_left_right"), q)));
  }
  CHECK(errorOf("robot: quadruped\nauto: diagonal\n", q) ==
        "auto (line 2): 'diagonal' is not a partition rule (expected one of: front_hind, left_right, per_leg, "
        "front_hind_arm, left_right_arm, per_leg_arm)");
  CHECK(errorOf("robot: quadruped\nauto: front_hind_arm\n", q) ==
        "auto (line 2): rule 'front_hind_arm' needs an arm, and every joint of quadruped is on a leg (expected a rule "
        "without '_arm': front_hind)");
  CHECK(errorOf("robot: quadruped\nauto: [front_hind]\n", q).find("auto (line 2): is not a rule name") == 0);
  CHECK(errorOf("robot: quadruped\nauto: per_leg\nsubsystems:\n  - {name: a, joints: [LF_HAA]}\n", q) ==
        "auto (line 2): is given with `subsystems` (expected either a list of subsystems or a rule that derives them)");
  CHECK(errorOf("robot: quadruped\n", q).find("subsystems: is missing (expected a list of {name, joints, contacts}, or "
                                              "`auto: RULE`") == 0);
  CHECK(ruleError(q, "per_leg_arm") ==
        "--partition: auto:per_leg_arm: rule 'per_leg_arm' needs an arm, and every joint of quadruped is on a leg "
        "(expected a rule without '_arm': per_leg)");
}

TEST_CASE("partition: a rule that does not fit the tree is refused with the foot and the side", "[partition]") {
  // The vendor fixture (test/model/data/vendor.*): fixed chains and locked fingers fold into the
  // bodies; the arm yaw and the lidar joint are on no path from the base to a foot, so they are the arm.
  const model::RobotDescription v =
      model::loadRobotDescription(std::string(SPLITMPC_CONFIG_DIR) + "/../test/model/data/vendor.yaml");
  CHECK(described(v, ocp::derivePartition(v, "per_leg_arm", "test", "auto")) ==
        std::vector<std::string>{"  LF: joints LF_hip, LF_knee; contacts LF\n", "  RF: joints RF_hip, RF_knee; contacts RF\n",
                                 "  LH: joints LH_hip, LH_knee; contacts LH\n", "  RH: joints RH_hip, RH_knee; contacts RH\n",
                                 "  arm: joints arm_yaw, lidar_spin; contacts none\n"});
  // Only the front feet touch the ground: both are at the same x, neither front nor hind of their
  // centroid (the hind legs' joints become the arm).
  model::RobotDescription front = robot("quadruped");
  front.contacts.resize(2);
  const std::string m = ruleError(front, "front_hind");
  CHECK(m.rfind("--partition: auto:front_hind: rule 'front_hind': the foot of leg 'LF' is at x = ", 0) == 0);
  CHECK(m.find("(expected every foot more than 0.001 m on the front or hind side") != std::string::npos);
  CHECK(described(front, ocp::derivePartition(front, "left_right_arm", "test", "auto")) ==
        std::vector<std::string>{"  left: joints LF_HAA, LF_HFE, LF_KFE; contacts LF\n",
                                 "  right: joints RF_HAA, RF_HFE, RF_KFE; contacts RF\n",
                                 "  arm: joints LH_HAA, LH_HFE, LH_KFE, RH_HAA, RH_HFE, RH_KFE; contacts none\n"});
  // A contact on the base has no leg.
  model::RobotDescription belly = robot("quadruped");
  belly.contacts.push_back({"belly", belly.base_link, 0.05});
  CHECK(ruleError(belly, "per_leg") ==
        "--partition: auto:per_leg: contact 'belly' (frame 'trunk') of quadruped moves with the base (expected a joint "
        "between the base link 'trunk' and every contact frame, so that its joints form a leg)");
}

TEST_CASE("partition: the published robots split by rule (feet positions, not names)", "[partition]") {
  // solo12's joints are FL_*, FR_*, HL_*, HR_*; the Kinova arm is what is on no leg.
  const model::RobotDescription solo = robot("solo12"), kinova = robot("anymal_kinova");
  CHECK(described(solo, ocp::derivePartition(solo, "front_hind", "test", "auto")) ==
        std::vector<std::string>{"  front: joints FL_HAA, FL_HFE, FL_KFE, FR_HAA, FR_HFE, FR_KFE; contacts LF, RF\n",
                                 "  hind: joints HL_HAA, HL_HFE, HL_KFE, HR_HAA, HR_HFE, HR_KFE; contacts LH, RH\n"});
  CHECK(described(solo, ocp::derivePartition(solo, "left_right", "test", "auto")) ==
        std::vector<std::string>{"  left: joints FL_HAA, FL_HFE, FL_KFE, HL_HAA, HL_HFE, HL_KFE; contacts LF, LH\n",
                                 "  right: joints FR_HAA, FR_HFE, FR_KFE, HR_HAA, HR_HFE, HR_KFE; contacts RF, RH\n"});
  const std::vector<ocp::Subsystem> k = ocp::derivePartition(kinova, "front_hind_arm", "test", "auto");
  REQUIRE(k.size() == 3);
  CHECK(ocp::describePartition(kinova, {k[2]}) ==
        "  arm: joints j2s6s200_joint_1, j2s6s200_joint_2, j2s6s200_joint_3, j2s6s200_joint_4, j2s6s200_joint_5, "
        "j2s6s200_joint_6; contacts none\n");
  CHECK(ocp::describePartition(kinova, {k[0]}) ==
        "  front: joints LF_HAA, LF_HFE, LF_KFE, RF_HAA, RF_HFE, RF_KFE; contacts LF, RF\n");
}
