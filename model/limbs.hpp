#pragma once
// The limbs of a robot read off its kinematic tree, and their grouping by a named rule: what a
// partition `auto: RULE` (ocp/partition.hpp) and the coordinator's `--partition auto`
// turn into ADMM subsystems.
//
// A leg is the set of joints on the paths from the base to its contact frames: contacts whose paths
// share a joint (a toe and a heel on one foot) form one leg. Every joint on no such path belongs to
// the arm (whatever hangs from the base without touching the ground: an arm, a head).
//
// Rules group the legs by where their feet are, not by their names (vendors spell a left front foot
// LF, FL, lf_foot, ...): the contact frames' positions in the base frame at the nominal
// configuration, relative to the centroid of all feet (the base origin need not be centred between
// the hips):
//   front_hind  two groups "front" (x > centroid) and "hind" (x < centroid)
//   left_right  two groups "left" (y > centroid) and "right" (y < centroid)
//   per_leg     one group per leg, named after its first contact, in contact order
// then, if the robot has arm joints, one more group "arm" with them. A rule name ending in "_arm"
// (front_hind_arm, left_right_arm, per_leg_arm) also requires that group: it is refused for a robot
// without arm joints. A foot within kSideTolerance of the centroid along the rule's axis is on
// neither side and is refused, as is a rule that leaves one side empty.

#include <string>
#include <vector>

#include "model/model.hpp"
#include "model/robot_description.hpp"

namespace splitmpc::model {

/// A group of joints and contacts (indices in YAML order, ascending).
struct LimbGroup {
  std::string name;
  std::vector<int> joints;    // YAML joint indices
  std::vector<int> contacts;  // YAML contact indices
};

/// m: a foot closer than this to the feet's centroid along the rule's axis is on neither side.
constexpr double kSideTolerance = 1e-3;

/// The rules groupLimbs knows, in the order they are documented.
std::vector<std::string> limbRules();

/// The legs of `robot` (one per group of contacts sharing joints, in the order of their first
/// contact, named after it) and, last, "arm" with every other joint if there is any. Throws
/// splitmpc::ConfigError "<file>: <field>: ..." for a contact whose frame moves with the base (no
/// joint between the base and it).
std::vector<LimbGroup> limbs(const RobotDescription& robot, const Model& model, const std::string& file,
                             const std::string& field);

/// The groups of `rule` (see the file comment), every joint and contact of `robot` in exactly one.
/// Throws splitmpc::ConfigError "<file>: <field>: ..." naming the rule and what is expected for an
/// unknown rule, a robot without contacts, an "_arm" rule on a robot without arm joints, a foot on
/// neither side, or a side without feet.
std::vector<LimbGroup> groupLimbs(const RobotDescription& robot, const Model& model, const std::string& rule,
                                  const std::string& file, const std::string& field);

}  // namespace splitmpc::model
