#include "ocp/subsystem.hpp"

#include <algorithm>

#include "model/config_error.hpp"

namespace splitmpc::ocp {

Subsystem centralized(const model::Model& model) {
  Subsystem s;
  s.name = "centralized";
  for (int j = 0; j < model.nj; ++j) s.joints.push_back(j);
  for (std::size_t c = 0; c < model.contact_frames.size(); ++c) s.contacts.push_back(static_cast<int>(c));
  return s;
}

Subsystem makeSubsystem(const model::RobotDescription& robot, const std::string& name,
                        const std::vector<std::string>& joints, const std::vector<std::string>& contacts,
                        const std::string& source) {
  Subsystem s;
  s.name = name;
  if (joints.empty())
    throw configError(source, "subsystem '" + name + "' joints", "is empty (expected at least one joint of " + robot.name + ")");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const int j = robot.jointIndex(joints[i]);
    const std::string element = "subsystem '" + name + "' joints[" + std::to_string(i) + "]";
    if (j < 0)
      throw configError(source, element,
                        "'" + joints[i] + "' is not a joint of " + robot.name + " (expected one of: " + joinNames(robot.joints) + ")");
    if (std::find(s.joints.begin(), s.joints.end(), j) != s.joints.end())
      throw configError(source, element, "'" + joints[i] + "' is listed twice (expected each joint once)");
    s.joints.push_back(j);
  }
  std::vector<std::string> contact_names;
  for (const auto& c : robot.contacts) contact_names.push_back(c.name);
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const auto it = std::find(contact_names.begin(), contact_names.end(), contacts[i]);
    const std::string element = "subsystem '" + name + "' contacts[" + std::to_string(i) + "]";
    if (it == contact_names.end())
      throw configError(source, element,
                        "'" + contacts[i] + "' is not a contact of " + robot.name + " (expected one of: " + joinNames(contact_names) + ")");
    const int c = static_cast<int>(it - contact_names.begin());
    if (std::find(s.contacts.begin(), s.contacts.end(), c) != s.contacts.end())
      throw configError(source, element, "'" + contacts[i] + "' is listed twice (expected each contact once)");
    s.contacts.push_back(c);
  }
  std::sort(s.joints.begin(), s.joints.end());
  std::sort(s.contacts.begin(), s.contacts.end());
  return s;
}

}  // namespace splitmpc::ocp
