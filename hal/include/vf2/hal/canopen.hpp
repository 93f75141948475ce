#pragma once
// The CANopen (CiA 301) frames of the safety-I/O link, encoded and decoded without side effects.
//
//   NMT        COB-ID 0x000        dlc 2: [command, node id (0 = all nodes)]
//   EMCY       COB-ID 0x080 + id   dlc 8: [code lo, code hi, error register, 5 manufacturer bytes]
//   TPDO1      COB-ID 0x180 + id   dlc 1: node → controller digital inputs
//                                   bit 0: e-stop chain healthy (1) / pressed or broken (0)
//                                   bit 1: enable switch held (1)
//                                   bits 2..7: reserved, must be 0
//   RPDO1      COB-ID 0x200 + id   dlc 1: controller → node outputs
//                                   bit 0: drive enable, bit 1: blast-valve enable, bits 2..7: 0
//   Heartbeat  COB-ID 0x700 + id   dlc 1: [NMT state]  (0x00 boot-up, 0x04 stopped,
//                                   0x05 operational, 0x7F pre-operational)
//
// Validation is strict: a frame on one of these COB-IDs with any other length, an extended or
// remote frame, a wrong node id, an unknown command/state or a reserved bit set is rejected with
// a reason, never guessed at. The safety node treats a rejected frame as a fault (fail-safe).
#include <array>
#include <cstdint>

#include "vf2/hal/can_channel.hpp"

namespace vf2::hal::canopen {

inline constexpr std::uint8_t kMinNodeId = 1;
inline constexpr std::uint8_t kMaxNodeId = 127;
[[nodiscard]] constexpr bool valid_node_id(std::uint8_t id) { return id >= kMinNodeId && id <= kMaxNodeId; }

inline constexpr std::uint32_t kCobNmt = 0x000;
inline constexpr std::uint32_t kCobEmcyBase = 0x080;
inline constexpr std::uint32_t kCobTpdo1Base = 0x180;
inline constexpr std::uint32_t kCobRpdo1Base = 0x200;
inline constexpr std::uint32_t kCobHeartbeatBase = 0x700;
inline constexpr std::uint32_t kCobFunctionMask = 0x780;  // function code bits of an 11-bit COB-ID
inline constexpr std::uint32_t kCobNodeMask = 0x07F;

enum class NmtCommand : std::uint8_t {
  Start = 0x01,
  Stop = 0x02,
  EnterPreOperational = 0x80,
  ResetNode = 0x81,
  ResetCommunication = 0x82,
};
enum class NmtState : std::uint8_t {
  BootUp = 0x00,
  Stopped = 0x04,
  Operational = 0x05,
  PreOperational = 0x7F,
};
[[nodiscard]] const char* to_string(NmtCommand c);
[[nodiscard]] const char* to_string(NmtState s);

enum class Error : std::uint8_t {
  Ok = 0,
  BadNodeId,       // not 1..127 (0 allowed only as the NMT broadcast target)
  WrongCobId,      // not the COB-ID of this frame kind for this node
  ExtendedFrame,   // CANopen uses 11-bit identifiers only
  RemoteFrame,     // RTR on a PDO/heartbeat/EMCY COB-ID
  ErrorFrame,      // a controller error report, not a CANopen frame
  WrongLength,     // dlc differs from the mapping
  UnknownCommand,  // NMT command specifier not in NmtCommand
  UnknownState,    // heartbeat state byte not in NmtState (includes a set toggle bit)
  ReservedBitsSet, // PDO bits 2..7 must be 0 in our mapping
};
[[nodiscard]] const char* to_string(Error e);

struct NmtMessage {
  NmtCommand command = NmtCommand::Stop;
  std::uint8_t node_id = 0;  // 0 = all nodes
};

struct DigitalInputs {
  bool estop_chain_healthy = false;
  bool enable_switch = false;
  friend bool operator==(const DigitalInputs&, const DigitalInputs&) = default;
};

struct DigitalOutputs {
  bool drive_enable = false;
  bool blast_valve_enable = false;
  friend bool operator==(const DigitalOutputs&, const DigitalOutputs&) = default;
};

// Error register bits (object 0x1001)
inline constexpr std::uint8_t kErrRegGeneric = 0x01;
inline constexpr std::uint8_t kErrRegCurrent = 0x02;
inline constexpr std::uint8_t kErrRegVoltage = 0x04;
inline constexpr std::uint8_t kErrRegTemperature = 0x08;
inline constexpr std::uint8_t kErrRegCommunication = 0x10;
inline constexpr std::uint8_t kErrRegDeviceProfile = 0x20;
inline constexpr std::uint8_t kErrRegManufacturer = 0x80;

// Common emergency error codes (CiA 301 table 21)
inline constexpr std::uint16_t kEmcyNoError = 0x0000;       // error reset / no error
inline constexpr std::uint16_t kEmcyGeneric = 0x1000;
inline constexpr std::uint16_t kEmcyHeartbeat = 0x8130;     // life guard or heartbeat error
inline constexpr std::uint16_t kEmcyRecoveredBusOff = 0x8140;
inline constexpr std::uint16_t kEmcyPdoLength = 0x8210;     // PDO not processed due to length error
inline constexpr std::uint16_t kEmcyRpdoTimeout = 0x8250;
inline constexpr std::uint16_t kEmcyExternal = 0x9000;

struct Emergency {
  std::uint16_t error_code = 0;
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, 5> manufacturer{};
  // An EMCY with code 0x0000 announces that the node's errors were reset.
  [[nodiscard]] bool is_reset() const { return error_code == kEmcyNoError; }
  friend bool operator==(const Emergency&, const Emergency&) = default;
};
// Readable text of an emergency error code: exact code, else its group (e.g. 0x23xx), else its class.
[[nodiscard]] const char* describe_emcy_code(std::uint16_t code);

// Which CANopen frame a received frame is, judged by COB-ID alone (validation is the decoder's).
enum class FrameKind : std::uint8_t { Nmt, Emcy, Tpdo1, Rpdo1, Heartbeat, Other };
[[nodiscard]] FrameKind classify(const CanFrame& f);
[[nodiscard]] constexpr std::uint8_t node_of(const CanFrame& f) {
  return static_cast<std::uint8_t>(f.id & kCobNodeMask);
}

// Encoders: Error::BadNodeId when the node id is out of range; `out` untouched then.
[[nodiscard]] Error encode_nmt(NmtCommand command, std::uint8_t node_id, CanFrame& out);
[[nodiscard]] Error encode_heartbeat(std::uint8_t node_id, NmtState state, CanFrame& out);
[[nodiscard]] Error encode_tpdo1(std::uint8_t node_id, const DigitalInputs& in, CanFrame& out);
[[nodiscard]] Error encode_rpdo1(std::uint8_t node_id, const DigitalOutputs& outputs, CanFrame& out);
[[nodiscard]] Error encode_emcy(std::uint8_t node_id, const Emergency& e, CanFrame& out);

// Decoders: `node_id` is the node the frame must come from (or, for NMT, any target is returned).
[[nodiscard]] Error decode_nmt(const CanFrame& f, NmtMessage& out);
[[nodiscard]] Error decode_heartbeat(const CanFrame& f, std::uint8_t node_id, NmtState& out);
[[nodiscard]] Error decode_tpdo1(const CanFrame& f, std::uint8_t node_id, DigitalInputs& out);
[[nodiscard]] Error decode_rpdo1(const CanFrame& f, std::uint8_t node_id, DigitalOutputs& out);
[[nodiscard]] Error decode_emcy(const CanFrame& f, std::uint8_t node_id, Emergency& out);

}  // namespace vf2::hal::canopen
