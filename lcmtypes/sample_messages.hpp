// Seeded random instances of every splitmpc LCM type, with every variable
// array sized at random: used by the round-trip tests and by splitmpc_lcm_probe
// (which feeds lcm-spy when no controller runs). Not for the control loop.
#pragma once

#include <random>

#include "splitmpc/lcmt_joint_command.hpp"
#include "splitmpc/lcmt_mpc_telemetry.hpp"
#include "splitmpc/lcmt_robot_state.hpp"
#include "splitmpc/lcmt_user_command.hpp"

namespace splitmpc::lcmtypes {

lcmt_robot_state sampleRobotState(std::mt19937_64& rng);
lcmt_joint_command sampleJointCommand(std::mt19937_64& rng);
lcmt_user_command sampleUserCommand(std::mt19937_64& rng);
lcmt_mpc_telemetry sampleTelemetry(std::mt19937_64& rng);

}  // namespace splitmpc::lcmtypes
