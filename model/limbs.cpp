#include "model/limbs.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "model/config_error.hpp"
#include "model/kinematics.hpp"

namespace splitmpc::model {

namespace {

/// YAML indices of the joints between the base and `frame` (frame -> base order).
std::vector<int> jointsToBase(const Model& model, int frame) {
  std::vector<int> out;
  for (int b = model.frames[static_cast<std::size_t>(frame)].body; b > 0; b = model.parent[static_cast<std::size_t>(b)])
    out.push_back(model.joint[static_cast<std::size_t>(b)]);
  return out;
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

std::vector<std::string> limbRules() {
  return {"front_hind", "left_right", "per_leg", "front_hind_arm", "left_right_arm", "per_leg_arm"};
}

std::vector<LimbGroup> limbs(const RobotDescription& robot, const Model& model, const std::string& file,
                             const std::string& field) {
  const std::size_t nc = robot.contacts.size();
  std::vector<std::vector<int>> paths(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    paths[c] = jointsToBase(model, model.contact_frames[c]);
    if (paths[c].empty())
      throw configError(file, field,
                        "contact '" + robot.contacts[c].name + "' (frame '" + robot.contacts[c].frame + "') of " +
                            robot.name + " moves with the base (expected a joint between the base link '" +
                            robot.base_link + "' and every contact frame, so that its joints form a leg)");
  }
  // Contacts whose paths share a joint are one leg: the leg of contact c is owner[c], the first
  // contact it is linked to (transitively, by contact order).
  std::vector<std::size_t> owner(nc);
  std::iota(owner.begin(), owner.end(), std::size_t{0});
  const auto root = [&](std::size_t c) {
    while (owner[c] != c) c = owner[c];
    return c;
  };
  for (std::size_t a = 0; a < nc; ++a)
    for (std::size_t b = a + 1; b < nc; ++b)
      for (int j : paths[b])
        if (std::find(paths[a].begin(), paths[a].end(), j) != paths[a].end()) {
          const std::size_t ra = root(a), rb = root(b);
          owner[std::max(ra, rb)] = std::min(ra, rb);
          break;
        }
  std::vector<LimbGroup> out;
  std::vector<int> leg_of_joint(static_cast<std::size_t>(robot.nj()), -1);
  std::vector<int> leg_of_root(nc, -1);
  for (std::size_t c = 0; c < nc; ++c) {
    const std::size_t r = root(c);
    if (leg_of_root[r] < 0) {
      leg_of_root[r] = static_cast<int>(out.size());
      out.push_back({robot.contacts[r].name, {}, {}});
    }
    LimbGroup& leg = out[static_cast<std::size_t>(leg_of_root[r])];
    leg.contacts.push_back(static_cast<int>(c));
    for (int j : paths[c]) leg_of_joint[static_cast<std::size_t>(j)] = leg_of_root[r];
  }
  for (std::size_t l = 0; l < out.size(); ++l)
    for (int j = 0; j < robot.nj(); ++j)
      if (leg_of_joint[static_cast<std::size_t>(j)] == static_cast<int>(l)) out[l].joints.push_back(j);
  LimbGroup arm{"arm", {}, {}};
  for (int j = 0; j < robot.nj(); ++j)
    if (leg_of_joint[static_cast<std::size_t>(j)] < 0) arm.joints.push_back(j);
  if (!arm.joints.empty()) out.push_back(arm);
  return out;
}

std::vector<LimbGroup> groupLimbs(const RobotDescription& robot, const Model& model, const std::string& rule,
                                  const std::string& file, const std::string& field) {
  const std::vector<std::string> rules = limbRules();
  if (std::find(rules.begin(), rules.end(), rule) == rules.end())
    throw configError(file, field, "'" + rule + "' is not a partition rule (expected one of: " + joinNames(rules) + ")");
  if (robot.contacts.empty())
    throw configError(file, field,
                      "rule '" + rule + "' needs legs, and " + robot.name +
                          " has no contacts (expected a robot YAML with `contacts`, or a partition file listing "
                          "`subsystems`)");
  std::vector<LimbGroup> all = limbs(robot, model, file, field);
  const bool has_arm = all.back().contacts.empty();
  std::vector<LimbGroup> legs(all.begin(), all.end() - (has_arm ? 1 : 0));
  const bool wants_arm = endsWith(rule, "_arm");
  if (wants_arm && !has_arm)
    throw configError(file, field,
                      "rule '" + rule + "' needs an arm, and every joint of " + robot.name +
                          " is on a leg (expected a rule without '_arm': " +
                          rule.substr(0, rule.size() - 4) + ")");
  const std::string grouping = wants_arm ? rule.substr(0, rule.size() - 4) : rule;

  std::vector<LimbGroup> out;
  if (grouping == "per_leg") {
    out = legs;
  } else {
    // Foot positions in the base frame at the nominal configuration (identity orientation).
    Data data = model.createData();
    const Eigen::VectorXd q = robot.nominalConfiguration();
    forwardKinematics(model, data, q);
    const int axis = grouping == "front_hind" ? 0 : 1;
    std::vector<double> side(legs.size(), 0.0);  // mean coordinate of the leg's feet along `axis`, m
    double centroid = 0.0;
    for (std::size_t l = 0; l < legs.size(); ++l) {
      for (int c : legs[l].contacts) {
        const double x = updateFramePlacement(model, data, model.contact_frames[static_cast<std::size_t>(c)]).p[axis] - q[axis];
        side[l] += x / static_cast<double>(legs[l].contacts.size());
        centroid += x / static_cast<double>(robot.contacts.size());
      }
    }
    const std::string names[2] = {axis == 0 ? "front" : "left", axis == 0 ? "hind" : "right"};
    const std::string coordinate = axis == 0 ? "x" : "y";
    LimbGroup groups[2] = {{names[0], {}, {}}, {names[1], {}, {}}};
    for (std::size_t l = 0; l < legs.size(); ++l) {
      const double d = side[l] - centroid;
      if (std::abs(d) < kSideTolerance)
        throw configError(file, field,
                          "rule '" + rule + "': the foot of leg '" + legs[l].name + "' is at " + coordinate + " = " +
                              formatNumber(side[l]) + " m in the base frame at the nominal posture, " +
                              formatNumber(d) + " m from the feet's centroid (expected every foot more than " +
                              formatNumber(kSideTolerance) + " m on the " + names[0] + " or " + names[1] +
                              " side: a robot whose feet are " + names[0] + "/" + names[1] +
                              " of each other, or another rule)");
      LimbGroup& g = groups[d > 0.0 ? 0 : 1];
      g.joints.insert(g.joints.end(), legs[l].joints.begin(), legs[l].joints.end());
      g.contacts.insert(g.contacts.end(), legs[l].contacts.begin(), legs[l].contacts.end());
    }
    for (LimbGroup& g : groups) {
      if (g.contacts.empty())
        throw configError(file, field,
                          "rule '" + rule + "': no foot of " + robot.name + " is on the " + g.name +
                              " side at the nominal posture (expected feet on both the " + names[0] + " and the " +
                              names[1] + " side, or another rule)");
      std::sort(g.joints.begin(), g.joints.end());
      std::sort(g.contacts.begin(), g.contacts.end());
      out.push_back(g);
    }
  }
  if (has_arm) out.push_back(all.back());
  return out;
}

}  // namespace splitmpc::model
