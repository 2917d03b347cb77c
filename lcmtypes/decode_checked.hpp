#pragma once
// LCM packets from outside the process decoded with their array counts and string lengths checked
// against the packet before the generated decoder runs.
//
// The decoders lcm-gen 1.3.1 writes resize each variable array to the count read from the packet
// before checking that the packet holds that many elements, and assign each string with its length
// minus one unchecked below: a negative count throws std::length_error out of decode(), a count
// near 2^31 allocates and zeroes up to 16 GiB, a string length <= 0 throws from std::string. One
// flipped byte in a ROBOT_STATE or USER_COMMAND packet would end the coordinator (the exception
// leaves the LCM handler). decodeChecked() walks the packet's layout (lcmtypes/*.lcm) first and
// refuses such a packet without calling the generated decoder.

#include "splitmpc/lcmt_joint_command.hpp"
#include "splitmpc/lcmt_mpc_telemetry.hpp"
#include "splitmpc/lcmt_robot_state.hpp"
#include "splitmpc/lcmt_user_command.hpp"

namespace splitmpc::lcmtypes {

/// Decodes the `size` bytes at `data` into `out` as out.decode(data, 0, size) does (in place: a
/// message of the same sizes as the last one allocates nothing) and returns the bytes used; returns
/// -1 with `out` unchanged when the type hash differs, the packet is shorter than its fields, or an
/// array count or string length is negative or larger than the rest of the packet. Never throws.
int decodeChecked(const void* data, int size, lcmt_robot_state& out);
int decodeChecked(const void* data, int size, lcmt_user_command& out);
int decodeChecked(const void* data, int size, lcmt_joint_command& out);
int decodeChecked(const void* data, int size, lcmt_mpc_telemetry& out);

}  // namespace splitmpc::lcmtypes
