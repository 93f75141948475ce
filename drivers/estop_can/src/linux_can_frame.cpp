#include "vf2/drivers/estop_can/linux_can_frame.hpp"

#include <cstring>

namespace vf2::drivers::estop_can {

struct can_frame to_linux(const hal::CanFrame& f) {
  struct can_frame out;
  std::memset(&out, 0, sizeof out);
  canid_t id = f.id;
  if (f.extended()) id |= CAN_EFF_FLAG;
  if (f.remote()) id |= CAN_RTR_FLAG;
  if (f.error()) id |= CAN_ERR_FLAG;
  out.can_id = id;
  out.len = f.dlc;
  std::memcpy(out.data, f.data.data(), f.data.size());
  return out;
}

bool from_linux(const struct can_frame& in, hal::CanFrame& out) {
  out = hal::CanFrame{};
  out.flags = static_cast<std::uint8_t>(((in.can_id & CAN_EFF_FLAG) ? hal::kCanFlagExtended : 0) |
                                        ((in.can_id & CAN_RTR_FLAG) ? hal::kCanFlagRemote : 0) |
                                        ((in.can_id & CAN_ERR_FLAG) ? hal::kCanFlagError : 0));
  if (out.error()) out.id = in.can_id & CAN_ERR_MASK;
  else out.id = in.can_id & (out.extended() ? CAN_EFF_MASK : CAN_SFF_MASK);
  // A standard frame whose id has bits above 11 set is not something a controller delivers.
  if (!out.error() && !out.extended() && (in.can_id & CAN_EFF_MASK & ~CAN_SFF_MASK) != 0) return false;
  if (in.len > CAN_MAX_DLEN) return false;
  out.dlc = in.len;
  std::memcpy(out.data.data(), in.data, out.data.size());
  return hal::can_frame_valid(out);
}

}  // namespace vf2::drivers::estop_can
