// What every LCM user in splitmpc shares: channel names, the default URL and
// the guard that keeps UDP multicast inside a private network namespace.
#pragma once

#include <string>

namespace splitmpc::lcmtypes {

/// Channel names (one message type each).
inline constexpr const char* kRobotStateChannel = "ROBOT_STATE";     ///< lcmt_robot_state
inline constexpr const char* kJointCommandChannel = "JOINT_COMMAND"; ///< lcmt_joint_command
inline constexpr const char* kUserCommandChannel = "USER_COMMAND";   ///< lcmt_user_command
inline constexpr const char* kTelemetryChannel = "MPC_TELEMETRY";    ///< lcmt_mpc_telemetry

/// Multicast on loopback with ttl=0; only valid inside the private namespace
/// that scripts/netns-run creates (lo up, multicast on, 239.0.0.0/8 routed to lo).
inline constexpr const char* kDefaultUdpmUrl = "udpm://239.255.76.67:7667?ttl=0";

/// True when the only network interface listed in `proc_net_dev` (a file in the
/// format of /proc/net/dev; /proc/self/net/dev is this process's namespace,
/// unlike /sys/class/net, which shows the namespace that mounted sysfs) is `lo`.
/// Otherwise false, and `interfaces` (if given) lists what was found.
bool networkIsIsolated(std::string* interfaces = nullptr, const std::string& proc_net_dev = "/proc/self/net/dev");

/// Throws std::runtime_error if `url` would send UDP multicast while the process
/// can reach a network other than loopback. memq:// and file:// pass.
/// `proc_net_dev` as for networkIsIsolated.
void requireSafeLcmUrl(const std::string& url, const std::string& proc_net_dev = "/proc/self/net/dev");

}  // namespace splitmpc::lcmtypes
