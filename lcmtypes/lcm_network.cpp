#include "lcmtypes/lcm_network.hpp"

#include <dirent.h>

#include <stdexcept>

namespace splitmpc::lcm_net {

bool networkIsIsolated(std::string* interfaces) {
  DIR* dir = opendir("/sys/class/net");
  if (!dir) {
    if (interfaces) *interfaces = "(cannot list /sys/class/net)";
    return false;
  }
  bool only_lo = true;
  std::string found;
  while (const dirent* entry = readdir(dir)) {
    const std::string name = entry->d_name;
    if (name == "." || name == "..") continue;
    if (!found.empty()) found += ", ";
    found += name;
    if (name != "lo") only_lo = false;
  }
  closedir(dir);
  if (interfaces) *interfaces = found;
  return only_lo;
}

void requireSafeLcmUrl(const std::string& url) {
  if (url.rfind("udpm://", 0) != 0 && !url.empty()) return;
  std::string interfaces;
  if (networkIsIsolated(&interfaces)) return;
  throw std::runtime_error("refusing LCM URL '" + (url.empty() ? std::string("(default udpm)") : url) +
                           "': UDP multicast is allowed only inside a private network namespace, but this "
                           "process sees interfaces [" + interfaces +
                           "]; run it under scripts/netns-run, or use memq:// in-process");
}

}  // namespace splitmpc::lcm_net
