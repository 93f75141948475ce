#pragma once
// Fuzz entry: the CANopen frames of the safety-I/O link (hal/canopen.hpp) and the controller's side of the
// link, SafetyIoNode (drivers/estop_can), driven through a MemoryCanBus endpoint.
//
// The input is a sequence of 15-byte steps: id (u32 LE, all 32 bits), flags (u8, low 3 bits), dlc (u8, low
// 4 bits: 9..15 included, as a raw CAN DLC can carry), 8 data bytes, action (u8).
//  * Every frame goes through classify/node_of and all five decoders; an accepted frame re-encodes to the
//    same id/flags/dlc/payload (decode → encode is exact).
//  * action & 3: 0 = the frame is sent on the bus to the node, 1 = set_outputs(bits 2,3), 2 = reset_latch,
//    3 = nothing; then the clock advances (action >> 4) ms and the node polls.
//  * After every poll: estop == (live causes != 0 || stop latched); a live cause implies a latched stop;
//    live causes ⊆ latched causes; the blast valve is never commanded while a stop is latched; a malformed
//    frame on the node's COB-IDs latches a stop; every frame the node sends decodes as one of our kinds.
#include <cstddef>
#include <cstdint>

#include "vf2/config/safety_io_config.hpp"
#include "vf2/drivers/estop_can/safety_io_node.hpp"
#include "vf2/fuzz/check.hpp"
#include "vf2/hal/canopen.hpp"
#include "vf2/mocks/memory_can_bus.hpp"

namespace vf2::fuzz {

inline bool same_wire(const hal::CanFrame& a, const hal::CanFrame& b) {
  if (a.id != b.id || a.flags != b.flags || a.dlc != b.dlc) return false;
  for (std::size_t i = 0; i < a.dlc && i < a.data.size(); ++i)
    if (a.data[i] != b.data[i]) return false;
  return true;
}

// Runs every decoder on `f`; returns true when it is a valid frame of one of the kinds for `node`.
inline bool check_codecs(const hal::CanFrame& f, std::uint8_t node) {
  namespace co = hal::canopen;
  VF2_FUZZ_CHECK(co::node_of(f) <= co::kMaxNodeId);
  (void)co::classify(f);
  bool valid = false;
  hal::CanFrame re{};
  co::NmtMessage nmt;
  co::Error e = co::decode_nmt(f, nmt);
  VF2_FUZZ_CHECK(co::to_string(e) != nullptr);
  if (e == co::Error::Ok) {
    valid = true;
    VF2_FUZZ_CHECK(co::to_string(nmt.command) != nullptr);
    VF2_FUZZ_CHECK(co::encode_nmt(nmt.command, nmt.node_id, re) == co::Error::Ok && same_wire(re, f));
  }
  co::NmtState state{};
  if (co::decode_heartbeat(f, node, state) == co::Error::Ok) {
    valid = true;
    VF2_FUZZ_CHECK(co::to_string(state) != nullptr);
    VF2_FUZZ_CHECK(co::encode_heartbeat(node, state, re) == co::Error::Ok && same_wire(re, f));
  }
  co::DigitalInputs in;
  if (co::decode_tpdo1(f, node, in) == co::Error::Ok) {
    valid = true;
    VF2_FUZZ_CHECK(co::encode_tpdo1(node, in, re) == co::Error::Ok && same_wire(re, f));
  }
  co::DigitalOutputs out;
  if (co::decode_rpdo1(f, node, out) == co::Error::Ok) {
    valid = true;
    VF2_FUZZ_CHECK(co::encode_rpdo1(node, out, re) == co::Error::Ok && same_wire(re, f));
  }
  co::Emergency emcy;
  if (co::decode_emcy(f, node, emcy) == co::Error::Ok) {
    valid = true;
    VF2_FUZZ_CHECK(co::describe_emcy_code(emcy.error_code) != nullptr);
    VF2_FUZZ_CHECK(co::encode_emcy(node, emcy, re) == co::Error::Ok && same_wire(re, f));
  }
  return valid;
}

inline void fuzz_canopen(const std::uint8_t* data, std::size_t size) {
  namespace co = hal::canopen;
  const config::SafetyIoConfig cfg{};  // node 16, controller 1, the shipped timings
  mocks::MemoryCanBus bus;
  auto& node_end = bus.endpoint(0);
  auto& wire = bus.endpoint(1);  // the fuzzer's end of the bus: the node's frames arrive here
  VF2_FUZZ_CHECK(wire.open() == hal::CanStatus::Ok);
  drivers::estop_can::SafetyIoNode node(node_end, cfg);
  VF2_FUZZ_CHECK(node.configure() == hal::SafetyIoStatus::Ok);
  hal::Nanoseconds now = 1'000'000'000;
  VF2_FUZZ_CHECK(node.activate(now) == hal::SafetyIoStatus::Ok);

  ByteReader in(data, size);
  for (std::size_t step = 0; in.remaining() > 0 && step < 512; ++step) {
    hal::CanFrame f{};
    f.id = static_cast<std::uint32_t>(in.u32());
    f.flags = static_cast<std::uint8_t>(in.u8() & 0x07U);
    f.dlc = static_cast<std::uint8_t>(in.u8() & 0x0FU);
    for (auto& b : f.data) b = in.u8();
    const std::uint8_t action = in.u8();

    // Pure codecs, for the node and for whatever node id the frame carries.
    (void)check_codecs(f, cfg.node_id);
    if (co::valid_node_id(co::node_of(f))) (void)check_codecs(f, co::node_of(f));

    bool sent_malformed_to_node = false;
    switch (action & 3U) {
      case 0: {
        const bool on_node_cob = !f.error() && (f.id & hal::kCanStandardIdMask & co::kCobNodeMask) == cfg.node_id &&
                                 f.id <= hal::kCanStandardIdMask &&
                                 ((f.id & co::kCobFunctionMask) == co::kCobHeartbeatBase ||
                                  (f.id & co::kCobFunctionMask) == co::kCobTpdo1Base ||
                                  (f.id & co::kCobFunctionMask) == co::kCobEmcyBase);
        if (wire.send(f) == hal::CanStatus::Ok && on_node_cob && !f.extended() && !check_codecs(f, cfg.node_id))
          sent_malformed_to_node = true;
        break;
      }
      case 1: (void)node.set_outputs({(action & 4U) != 0, (action & 8U) != 0}); break;
      case 2: (void)node.reset_latch(now); break;
      default: break;
    }
    now += static_cast<hal::Nanoseconds>(action >> 4U) * 1'000'000;
    (void)node.poll(now);

    const hal::SafetyInputs& s = node.inputs();
    VF2_FUZZ_CHECK(s.estop == (s.causes != 0 || s.stop_latched));  // a latched stop reads as e-stop
    VF2_FUZZ_CHECK(s.causes == 0 || s.stop_latched);               // any live cause latches a stop
    VF2_FUZZ_CHECK((s.causes & ~s.latched_causes) == 0);
    VF2_FUZZ_CHECK(!(s.stop_latched && node.commanded_outputs().blast_valve_enable));
    if (sent_malformed_to_node) VF2_FUZZ_CHECK(s.stop_latched);
    VF2_FUZZ_CHECK(node.last_error() != nullptr);

    hal::CanFrame out{};
    while (wire.receive(out, 0) == hal::CanStatus::Ok) {
      co::NmtMessage nmt;
      co::NmtState st{};
      co::DigitalOutputs o;
      const bool ours = co::decode_nmt(out, nmt) == co::Error::Ok ||
                        co::decode_heartbeat(out, cfg.controller_node_id, st) == co::Error::Ok ||
                        co::decode_rpdo1(out, cfg.node_id, o) == co::Error::Ok;
      VF2_FUZZ_CHECK(ours);
    }
  }
}

}  // namespace vf2::fuzz
