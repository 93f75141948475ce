#pragma once
// hal::CanFrame <-> the kernel's `struct can_frame` (linux/can.h). Both fd backends put exactly
// these 16 bytes on their socket, so a capture from one is a capture from the other.
#include <linux/can.h>

#include "vf2/hal/can_channel.hpp"

namespace vf2::drivers::estop_can {

[[nodiscard]] struct can_frame to_linux(const hal::CanFrame& f);
// false when the bytes are not a frame any CAN controller could have sent (dlc > 8, unknown
// length code, identifier outside 11/29 bits); `out` is then unspecified.
[[nodiscard]] bool from_linux(const struct can_frame& in, hal::CanFrame& out);

}  // namespace vf2::drivers::estop_can
