#include "lcmtypes/lcm_network.hpp"

#include <fstream>
#include <stdexcept>

namespace splitmpc::lcmtypes {

bool networkIsIsolated(std::string* interfaces, const std::string& proc_net_dev) {
  std::ifstream in(proc_net_dev);
  if (!in) {
    if (interfaces) *interfaces = "(cannot read " + proc_net_dev + ")";
    return false;
  }
  // Two header lines, then one "  name: counters..." line per interface.
  std::string line, found;
  bool only_lo = true;
  int interface_count = 0;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const auto first = line.find_first_not_of(' ');
    const std::string name = line.substr(first, colon - first);
    if (!found.empty()) found += ", ";
    found += name;
    ++interface_count;
    if (name != "lo") only_lo = false;
  }
  if (interfaces) *interfaces = found;
  return only_lo && interface_count > 0;
}

void requireSafeLcmUrl(const std::string& url, const std::string& proc_net_dev) {
  // An empty URL makes LCM fall back to $LCM_DEFAULT_URL or its udpm default: treat as udpm.
  if (url.rfind("udpm://", 0) != 0 && !url.empty()) return;
  std::string interfaces;
  if (networkIsIsolated(&interfaces, proc_net_dev)) return;
  throw std::runtime_error("refusing LCM URL '" + (url.empty() ? std::string("(default udpm)") : url) +
                           "': UDP multicast is allowed only inside a private network namespace, but this "
                           "process sees interfaces [" + interfaces +
                           "]; run it under scripts/netns-run, or use memq:// in-process");
}

}  // namespace splitmpc::lcmtypes
