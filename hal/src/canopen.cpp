#include "vf2/hal/canopen.hpp"

namespace vf2::hal::canopen {

namespace {

constexpr std::uint8_t kPdoBitEstopHealthy = 0x01;
constexpr std::uint8_t kPdoBitEnableSwitch = 0x02;
constexpr std::uint8_t kPdoBitDriveEnable = 0x01;
constexpr std::uint8_t kPdoBitBlastValve = 0x02;
constexpr std::uint8_t kPdoUsedBits = 0x03;

CanFrame standard_frame(std::uint32_t cob_id, std::uint8_t dlc) {
  CanFrame f;
  f.id = cob_id;
  f.dlc = dlc;
  return f;
}

// The checks every frame on a node's COB-ID must pass before its bytes are looked at.
Error check_frame(const CanFrame& f, std::uint32_t expected_cob_id, std::uint8_t expected_dlc) {
  if (f.error()) return Error::ErrorFrame;
  if (f.extended()) return Error::ExtendedFrame;
  if (f.id != expected_cob_id) return Error::WrongCobId;
  if (f.remote()) return Error::RemoteFrame;
  if (f.dlc != expected_dlc) return Error::WrongLength;
  return Error::Ok;
}

bool known_state(std::uint8_t b) {
  return b == static_cast<std::uint8_t>(NmtState::BootUp) || b == static_cast<std::uint8_t>(NmtState::Stopped) ||
         b == static_cast<std::uint8_t>(NmtState::Operational) ||
         b == static_cast<std::uint8_t>(NmtState::PreOperational);
}

bool known_command(std::uint8_t b) {
  return b == static_cast<std::uint8_t>(NmtCommand::Start) || b == static_cast<std::uint8_t>(NmtCommand::Stop) ||
         b == static_cast<std::uint8_t>(NmtCommand::EnterPreOperational) ||
         b == static_cast<std::uint8_t>(NmtCommand::ResetNode) ||
         b == static_cast<std::uint8_t>(NmtCommand::ResetCommunication);
}

}  // namespace

const char* to_string(NmtCommand c) {
  switch (c) {
    case NmtCommand::Start: return "start remote node";
    case NmtCommand::Stop: return "stop remote node";
    case NmtCommand::EnterPreOperational: return "enter pre-operational";
    case NmtCommand::ResetNode: return "reset node";
    case NmtCommand::ResetCommunication: return "reset communication";
  }
  return "unknown NMT command";
}

const char* to_string(NmtState s) {
  switch (s) {
    case NmtState::BootUp: return "boot-up";
    case NmtState::Stopped: return "stopped";
    case NmtState::Operational: return "operational";
    case NmtState::PreOperational: return "pre-operational";
  }
  return "unknown NMT state";
}

const char* to_string(Error e) {
  switch (e) {
    case Error::Ok: return "ok";
    case Error::BadNodeId: return "node id outside 1..127";
    case Error::WrongCobId: return "wrong COB-ID for this frame kind and node";
    case Error::ExtendedFrame: return "extended (29-bit) frame where CANopen uses 11-bit identifiers";
    case Error::RemoteFrame: return "remote (RTR) frame where a data frame is required";
    case Error::ErrorFrame: return "CAN error frame, not a CANopen frame";
    case Error::WrongLength: return "wrong data length (DLC) for this frame kind";
    case Error::UnknownCommand: return "unknown NMT command specifier";
    case Error::UnknownState: return "unknown heartbeat NMT state";
    case Error::ReservedBitsSet: return "reserved PDO bits set";
  }
  return "unknown error";
}

const char* describe_emcy_code(std::uint16_t code) {
  struct Entry { std::uint16_t code; const char* text; };
  // Exact codes first, then groups (xx00), then classes (x000): the first match wins.
  static constexpr Entry kExact[] = {
      {0x0000, "error reset or no error"},
      {0x8110, "CAN overrun (objects lost)"},
      {0x8120, "CAN in error-passive mode"},
      {0x8130, "life guard or heartbeat error"},
      {0x8140, "recovered from bus-off"},
      {0x8150, "CAN-ID collision"},
      {0x8210, "PDO not processed due to length error"},
      {0x8220, "PDO length exceeded"},
      {0x8230, "DAM MPDO not processed, destination object not available"},
      {0x8240, "unexpected SYNC data length"},
      {0x8250, "RPDO timeout"},
  };
  static constexpr Entry kGroups[] = {
      {0x2100, "current, device input side"}, {0x2200, "current inside the device"},
      {0x2300, "current, device output side"}, {0x3100, "mains voltage"},
      {0x3200, "voltage inside the device"},   {0x3300, "output voltage"},
      {0x4100, "ambient temperature"},          {0x4200, "device temperature"},
      {0x6100, "internal software"},            {0x6200, "user software"},
      {0x6300, "data set"},                     {0x8100, "communication"},
      {0x8200, "protocol error"},               {0xFF00, "device specific"},
  };
  static constexpr Entry kClasses[] = {
      {0x1000, "generic error"},        {0x2000, "current"},          {0x3000, "voltage"},
      {0x4000, "temperature"},          {0x5000, "device hardware"},  {0x6000, "device software"},
      {0x7000, "additional modules"},   {0x8000, "monitoring"},       {0x9000, "external error"},
      {0xF000, "additional functions"},
  };
  for (const Entry& e : kExact)
    if (e.code == code) return e.text;
  for (const Entry& e : kGroups)
    if (e.code == (code & 0xFF00u)) return e.text;
  for (const Entry& e : kClasses)
    if (e.code == (code & 0xF000u)) return e.text;
  return "unknown emergency code";
}

FrameKind classify(const CanFrame& f) {
  if (f.error() || f.extended()) return FrameKind::Other;
  if (f.id == kCobNmt) return FrameKind::Nmt;
  const std::uint32_t function = f.id & kCobFunctionMask;
  const std::uint32_t node = f.id & kCobNodeMask;
  if (node == 0) return FrameKind::Other;  // 0x080 alone is SYNC; 0x100 TIME, etc.
  switch (function) {
    case kCobEmcyBase: return FrameKind::Emcy;
    case kCobTpdo1Base: return FrameKind::Tpdo1;
    case kCobRpdo1Base: return FrameKind::Rpdo1;
    case kCobHeartbeatBase: return FrameKind::Heartbeat;
    default: return FrameKind::Other;
  }
}

Error encode_nmt(NmtCommand command, std::uint8_t node_id, CanFrame& out) {
  if (node_id != 0 && !valid_node_id(node_id)) return Error::BadNodeId;
  if (!known_command(static_cast<std::uint8_t>(command))) return Error::UnknownCommand;
  out = standard_frame(kCobNmt, 2);
  out.data[0] = static_cast<std::uint8_t>(command);
  out.data[1] = node_id;
  return Error::Ok;
}

Error encode_heartbeat(std::uint8_t node_id, NmtState state, CanFrame& out) {
  if (!valid_node_id(node_id)) return Error::BadNodeId;
  if (!known_state(static_cast<std::uint8_t>(state))) return Error::UnknownState;
  out = standard_frame(kCobHeartbeatBase + node_id, 1);
  out.data[0] = static_cast<std::uint8_t>(state);
  return Error::Ok;
}

Error encode_tpdo1(std::uint8_t node_id, const DigitalInputs& in, CanFrame& out) {
  if (!valid_node_id(node_id)) return Error::BadNodeId;
  out = standard_frame(kCobTpdo1Base + node_id, 1);
  out.data[0] = static_cast<std::uint8_t>((in.estop_chain_healthy ? kPdoBitEstopHealthy : 0) |
                                          (in.enable_switch ? kPdoBitEnableSwitch : 0));
  return Error::Ok;
}

Error encode_rpdo1(std::uint8_t node_id, const DigitalOutputs& outputs, CanFrame& out) {
  if (!valid_node_id(node_id)) return Error::BadNodeId;
  out = standard_frame(kCobRpdo1Base + node_id, 1);
  out.data[0] = static_cast<std::uint8_t>((outputs.drive_enable ? kPdoBitDriveEnable : 0) |
                                          (outputs.blast_valve_enable ? kPdoBitBlastValve : 0));
  return Error::Ok;
}

Error encode_emcy(std::uint8_t node_id, const Emergency& e, CanFrame& out) {
  if (!valid_node_id(node_id)) return Error::BadNodeId;
  out = standard_frame(kCobEmcyBase + node_id, 8);
  out.data[0] = static_cast<std::uint8_t>(e.error_code & 0xFFu);  // little-endian, CiA 301
  out.data[1] = static_cast<std::uint8_t>(e.error_code >> 8);
  out.data[2] = e.error_register;
  for (std::size_t i = 0; i < e.manufacturer.size(); ++i) out.data[3 + i] = e.manufacturer[i];
  return Error::Ok;
}

Error decode_nmt(const CanFrame& f, NmtMessage& out) {
  if (const Error e = check_frame(f, kCobNmt, 2); e != Error::Ok) return e;
  if (!known_command(f.data[0])) return Error::UnknownCommand;
  if (f.data[1] > kMaxNodeId) return Error::BadNodeId;
  out.command = static_cast<NmtCommand>(f.data[0]);
  out.node_id = f.data[1];
  return Error::Ok;
}

Error decode_heartbeat(const CanFrame& f, std::uint8_t node_id, NmtState& out) {
  if (!valid_node_id(node_id)) return Error::BadNodeId;
  if (const Error e = check_frame(f, kCobHeartbeatBase + node_id, 1); e != Error::Ok) return e;
  if (!known_state(f.data[0])) return Error::UnknownState;
  out = static_cast<NmtState>(f.data[0]);
  return Error::Ok;
}

Error decode_tpdo1(const CanFrame& f, std::uint8_t node_id, DigitalInputs& out) {
  if (!valid_node_id(node_id)) return Error::BadNodeId;
  if (const Error e = check_frame(f, kCobTpdo1Base + node_id, 1); e != Error::Ok) return e;
  if ((f.data[0] & ~kPdoUsedBits) != 0) return Error::ReservedBitsSet;
  out.estop_chain_healthy = (f.data[0] & kPdoBitEstopHealthy) != 0;
  out.enable_switch = (f.data[0] & kPdoBitEnableSwitch) != 0;
  return Error::Ok;
}

Error decode_rpdo1(const CanFrame& f, std::uint8_t node_id, DigitalOutputs& out) {
  if (!valid_node_id(node_id)) return Error::BadNodeId;
  if (const Error e = check_frame(f, kCobRpdo1Base + node_id, 1); e != Error::Ok) return e;
  if ((f.data[0] & ~kPdoUsedBits) != 0) return Error::ReservedBitsSet;
  out.drive_enable = (f.data[0] & kPdoBitDriveEnable) != 0;
  out.blast_valve_enable = (f.data[0] & kPdoBitBlastValve) != 0;
  return Error::Ok;
}

Error decode_emcy(const CanFrame& f, std::uint8_t node_id, Emergency& out) {
  if (!valid_node_id(node_id)) return Error::BadNodeId;
  if (const Error e = check_frame(f, kCobEmcyBase + node_id, 8); e != Error::Ok) return e;
  out.error_code = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
  out.error_register = f.data[2];
  for (std::size_t i = 0; i < out.manufacturer.size(); ++i) out.manufacturer[i] = f.data[3 + i];
  return Error::Ok;
}

}  // namespace vf2::hal::canopen
