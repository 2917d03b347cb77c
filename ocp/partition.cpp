#include "ocp/partition.hpp"

#include <algorithm>
#include <set>

#include <yaml-cpp/yaml.h>

#include "model/config_error.hpp"
#include "model/limbs.hpp"
#include "model/model.hpp"

namespace splitmpc::ocp {

namespace {

std::string where(const YAML::Node& node, const std::string& key) {
  if (node.IsDefined() && node.Mark().line >= 0) return key + " (line " + std::to_string(node.Mark().line + 1) + ")";
  return key;
}

/// Names of a sequence of scalars at `key`.
std::vector<std::string> names(const std::string& file, const YAML::Node& node, const std::string& key,
                               const std::string& what) {
  if (!node.IsDefined()) throw configError(file, key, "is missing (expected a list of " + what + " names)");
  if (!node.IsSequence()) throw configError(file, where(node, key), "is not a list (expected a list of " + what + " names)");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    if (!node[i].IsScalar())
      throw configError(file, where(node[i], key + "[" + std::to_string(i) + "]"), "is not a name (expected a " + what + " name)");
    out.push_back(node[i].Scalar());
  }
  return out;
}

void onlyKeys(const std::string& file, const YAML::Node& map, const std::string& key, const std::vector<std::string>& known) {
  for (const auto& kv : map) {
    if (!kv.first.IsScalar())  // e.g. `[]: 1`; as<std::string>() would throw YAML::BadConversion
      throw configError(file, where(kv.first, key.empty() ? "key" : key + ".<key>"),
                        "is not a name (expected one of: " + joinNames(known) + ")");
    const std::string k = kv.first.Scalar();
    if (std::find(known.begin(), known.end(), k) == known.end())
      throw configError(file, where(kv.first, key.empty() ? k : key + "." + k), "unknown key (expected one of: " + joinNames(known) + ")");
  }
}

/// The parsed partition file (ConfigError for an unreadable or unparsable one).
YAML::Node loadFile(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw configError(path, "file", "cannot be read (expected a partition YAML)");
  } catch (const YAML::Exception& e) {
    throw configError(path, "line " + std::to_string(e.mark.line + 1), "is not valid YAML: " + e.msg);
  }
}

}  // namespace

std::vector<Subsystem> loadPartition(const std::string& path, const model::RobotDescription& robot) {
  const YAML::Node root = loadFile(path);
  if (!root.IsMap()) throw configError(path, "document", "is not a mapping (expected keys robot, subsystems)");
  onlyKeys(path, root, "", {"robot", "subsystems", "auto"});
  const YAML::Node r = root["robot"];
  if (!r.IsDefined()) throw configError(path, "robot", "is missing (expected '" + robot.name + "')");
  if (!r.IsScalar() || r.Scalar() != robot.name)
    throw configError(path, where(r, "robot"),
                      "'" + (r.IsScalar() ? r.Scalar() : std::string("?")) + "' is not the robot being partitioned (expected '" +
                          robot.name + "')");
  const YAML::Node subs = root["subsystems"], rule = root["auto"];
  if (subs.IsDefined() && rule.IsDefined())
    throw configError(path, where(rule, "auto"),
                      "is given with `subsystems` (expected either a list of subsystems or a rule that derives them)");
  if (rule.IsDefined()) {
    if (!rule.IsScalar() || rule.Scalar().empty())
      throw configError(path, where(rule, "auto"),
                        "is not a rule name (expected one of: " + joinNames(model::limbRules()) + ")");
    return derivePartition(robot, rule.Scalar(), path, where(rule, "auto"));
  }
  if (!subs.IsDefined())
    throw configError(path, "subsystems",
                      "is missing (expected a list of {name, joints, contacts}, or `auto: RULE` with RULE one of: " +
                          joinNames(model::limbRules()) + ")");
  if (!subs.IsSequence() || subs.size() == 0)
    throw configError(path, where(subs, "subsystems"), "is not a non-empty list (expected a list of {name, joints, contacts})");

  std::vector<std::string> contact_names;
  for (const auto& c : robot.contacts) contact_names.push_back(c.name);
  // Owner key of every joint and contact ("" = none yet).
  std::vector<std::string> joint_owner(robot.joints.size()), contact_owner(contact_names.size());
  std::vector<Subsystem> out;
  std::set<std::string> used_names;
  for (std::size_t s = 0; s < subs.size(); ++s) {
    const std::string key = "subsystems[" + std::to_string(s) + "]";
    const YAML::Node n = subs[s];
    if (!n.IsMap()) throw configError(path, where(n, key), "is not a mapping (expected {name, joints, contacts})");
    onlyKeys(path, n, key, {"name", "joints", "contacts"});
    if (!n["name"].IsDefined()) throw configError(path, where(n, key + ".name"), "is missing (expected a subsystem name)");
    if (!n["name"].IsScalar() || n["name"].Scalar().empty())
      throw configError(path, where(n["name"], key + ".name"), "is not a name (expected a non-empty subsystem name)");
    const std::string name = n["name"].Scalar();
    if (!used_names.insert(name).second)
      throw configError(path, where(n["name"], key + ".name"), "'" + name + "' is used twice (expected unique subsystem names)");
    const std::vector<std::string> joints = names(path, n["joints"], key + ".joints", "joint");
    const std::vector<std::string> contacts =
        n["contacts"].IsDefined() ? names(path, n["contacts"], key + ".contacts", "contact") : std::vector<std::string>{};
    if (joints.empty())
      throw configError(path, where(n["joints"], key + ".joints"),
                        "is empty (expected at least one joint of " + robot.name + " per subsystem)");
    for (std::size_t i = 0; i < joints.size(); ++i) {
      const std::string k = key + ".joints[" + std::to_string(i) + "]";
      const int j = robot.jointIndex(joints[i]);
      if (j < 0)
        throw configError(path, where(n["joints"][i], k),
                          "'" + joints[i] + "' is not a joint of " + robot.name + " (expected one of: " + joinNames(robot.joints) + ")");
      std::string& owner = joint_owner[static_cast<std::size_t>(j)];
      if (!owner.empty())
        throw configError(path, where(n["joints"][i], k),
                          "'" + joints[i] + "' is already in " + owner + " (expected each joint in exactly one subsystem)");
      owner = key + " '" + name + "'";
    }
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      const std::string k = key + ".contacts[" + std::to_string(i) + "]";
      const auto it = std::find(contact_names.begin(), contact_names.end(), contacts[i]);
      if (it == contact_names.end())
        throw configError(path, where(n["contacts"][i], k),
                          "'" + contacts[i] + "' is not a contact of " + robot.name + " (expected one of: " + joinNames(contact_names) + ")");
      std::string& owner = contact_owner[static_cast<std::size_t>(it - contact_names.begin())];
      if (!owner.empty())
        throw configError(path, where(n["contacts"][i], k),
                          "'" + contacts[i] + "' is already in " + owner + " (expected each contact in exactly one subsystem)");
      owner = key + " '" + name + "'";
    }
    out.push_back(makeSubsystem(robot, name, joints, contacts, path + ": " + key));
  }
  std::vector<std::string> missing_joints, missing_contacts;
  for (std::size_t j = 0; j < joint_owner.size(); ++j)
    if (joint_owner[j].empty()) missing_joints.push_back(robot.joints[j]);
  for (std::size_t c = 0; c < contact_owner.size(); ++c)
    if (contact_owner[c].empty()) missing_contacts.push_back(contact_names[c]);
  if (!missing_joints.empty())
    throw configError(path, "subsystems",
                      "joints " + joinNames(missing_joints) + " are in no subsystem (expected every joint of " + robot.name +
                          " in exactly one subsystem)");
  if (!missing_contacts.empty())
    throw configError(path, "subsystems",
                      "contacts " + joinNames(missing_contacts) + " are in no subsystem (expected every contact of " +
                          robot.name + " in exactly one subsystem)");
  return out;
}

std::vector<Subsystem> derivePartition(const model::RobotDescription& robot, const std::string& rule,
                                       const std::string& file, const std::string& field) {
  const model::Model md = model::buildModel(robot);
  std::vector<Subsystem> out;
  for (const model::LimbGroup& g : model::groupLimbs(robot, md, rule, file, field)) {
    for (const Subsystem& s : out)
      if (s.name == g.name)
        throw configError(file, field,
                          "rule '" + rule + "' names two subsystems '" + g.name + "' (expected contact names of " +
                              robot.name + " other than front, hind, left, right and arm)");
    out.push_back({g.name, g.joints, g.contacts});
  }
  return out;
}

std::string describePartition(const model::RobotDescription& robot, const std::vector<Subsystem>& partition) {
  std::string out;
  for (const Subsystem& s : partition) {
    std::vector<std::string> joints, contacts;
    for (int j : s.joints) joints.push_back(robot.joints[static_cast<std::size_t>(j)]);
    for (int c : s.contacts) contacts.push_back(robot.contacts[static_cast<std::size_t>(c)].name);
    out += "  " + s.name + ": joints " + joinNames(joints) + "; contacts " + (contacts.empty() ? "none" : joinNames(contacts)) + "\n";
  }
  return out;
}

std::string partitionPath(const std::string& name) { return std::string(SPLITMPC_OCP_CONFIG_DIR) + "/partitions/" + name + ".yaml"; }

}  // namespace splitmpc::ocp
