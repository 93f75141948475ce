#include "vf2/drivers/estop_can/linux_can_frame.hpp"

#include <linux/can/error.h>

#include <cstring>

namespace vf2::drivers::estop_can {

// The hal keeps its own copies of the kernel's numbers so it needs no Linux header; they must agree.
static_assert(hal::kCanErrTxTimeout == CAN_ERR_TX_TIMEOUT && hal::kCanErrLostArbitration == CAN_ERR_LOSTARB &&
              hal::kCanErrController == CAN_ERR_CRTL && hal::kCanErrProtocol == CAN_ERR_PROT &&
              hal::kCanErrTransceiver == CAN_ERR_TRX && hal::kCanErrNoAck == CAN_ERR_ACK &&
              hal::kCanErrBusOff == CAN_ERR_BUSOFF && hal::kCanErrBusError == CAN_ERR_BUSERROR &&
              hal::kCanErrRestarted == CAN_ERR_RESTARTED && hal::kCanErrAllClasses == CAN_ERR_MASK &&
              hal::kCanErrorFrameDlc == CAN_ERR_DLC);
static_assert(hal::kCanCtrlRxOverflow == CAN_ERR_CRTL_RX_OVERFLOW && hal::kCanCtrlTxOverflow == CAN_ERR_CRTL_TX_OVERFLOW &&
              hal::kCanCtrlRxWarning == CAN_ERR_CRTL_RX_WARNING && hal::kCanCtrlTxWarning == CAN_ERR_CRTL_TX_WARNING &&
              hal::kCanCtrlRxPassive == CAN_ERR_CRTL_RX_PASSIVE && hal::kCanCtrlTxPassive == CAN_ERR_CRTL_TX_PASSIVE &&
              hal::kCanCtrlActive == CAN_ERR_CRTL_ACTIVE);
static_assert(hal::kCanStandardIdMask == CAN_SFF_MASK && hal::kCanExtendedIdMask == CAN_EFF_MASK &&
              hal::kCanMaxDlc == CAN_MAX_DLEN && sizeof(struct can_frame) == 16);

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
