// The CANopen codec (hal/canopen.hpp) and the CAN frame helpers (hal/can_channel.hpp): every frame
// kind against bytes worked out by hand from CiA 301 and our PDO mapping, and every malformed
// variant the decoders must reject.
#include <catch2/catch.hpp>

#include <cstring>

#include "vf2/hal/can_channel.hpp"
#include "vf2/hal/canopen.hpp"

namespace co = vf2::hal::canopen;
using vf2::hal::CanFrame;

namespace {
CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes, std::uint8_t flags = 0) {
  CanFrame f;
  f.id = id;
  f.flags = flags;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (std::uint8_t b : bytes) f.data[i++] = b;
  return f;
}
}  // namespace

TEST_CASE("NMT command frames: COB-ID 0x000, [command, node]", "[canopen][nmt]") {
  CanFrame f;
  REQUIRE(co::encode_nmt(co::NmtCommand::Start, 16, f) == co::Error::Ok);
  CHECK(f == frame(0x000, {0x01, 0x10}));
  REQUIRE(co::encode_nmt(co::NmtCommand::Stop, 127, f) == co::Error::Ok);
  CHECK(f == frame(0x000, {0x02, 0x7F}));
  REQUIRE(co::encode_nmt(co::NmtCommand::EnterPreOperational, 0, f) == co::Error::Ok);  // broadcast
  CHECK(f == frame(0x000, {0x80, 0x00}));
  REQUIRE(co::encode_nmt(co::NmtCommand::ResetNode, 1, f) == co::Error::Ok);
  CHECK(f == frame(0x000, {0x81, 0x01}));
  REQUIRE(co::encode_nmt(co::NmtCommand::ResetCommunication, 2, f) == co::Error::Ok);
  CHECK(f == frame(0x000, {0x82, 0x02}));

  CanFrame untouched = frame(0x123, {9});
  CHECK(co::encode_nmt(co::NmtCommand::Start, 128, untouched) == co::Error::BadNodeId);
  CHECK(untouched == frame(0x123, {9}));

  co::NmtMessage m;
  REQUIRE(co::decode_nmt(frame(0x000, {0x01, 0x10}), m) == co::Error::Ok);
  CHECK(m.command == co::NmtCommand::Start);
  CHECK(m.node_id == 16);
  REQUIRE(co::decode_nmt(frame(0x000, {0x82, 0x00}), m) == co::Error::Ok);
  CHECK(m.command == co::NmtCommand::ResetCommunication);
  CHECK(m.node_id == 0);
}

TEST_CASE("NMT malformed variants are rejected with their reason", "[canopen][nmt][malformed]") {
  co::NmtMessage m;
  CHECK(co::decode_nmt(frame(0x000, {0x01}), m) == co::Error::WrongLength);
  CHECK(co::decode_nmt(frame(0x000, {0x01, 0x10, 0x00}), m) == co::Error::WrongLength);
  CHECK(co::decode_nmt(frame(0x000, {0x03, 0x10}), m) == co::Error::UnknownCommand);
  CHECK(co::decode_nmt(frame(0x000, {0x00, 0x10}), m) == co::Error::UnknownCommand);
  CHECK(co::decode_nmt(frame(0x000, {0x01, 0x80}), m) == co::Error::BadNodeId);
  CHECK(co::decode_nmt(frame(0x001, {0x01, 0x10}), m) == co::Error::WrongCobId);
  CHECK(co::decode_nmt(frame(0x000, {0x01, 0x10}, vf2::hal::kCanFlagExtended), m) == co::Error::ExtendedFrame);
  CHECK(co::decode_nmt(frame(0x000, {0x01, 0x10}, vf2::hal::kCanFlagRemote), m) == co::Error::RemoteFrame);
  CHECK(co::decode_nmt(vf2::hal::make_error_frame(vf2::hal::kCanErrBusOff), m) == co::Error::ErrorFrame);
}

TEST_CASE("Heartbeat: COB-ID 0x700+id, one state byte", "[canopen][heartbeat]") {
  CanFrame f;
  REQUIRE(co::encode_heartbeat(16, co::NmtState::Operational, f) == co::Error::Ok);
  CHECK(f == frame(0x710, {0x05}));
  REQUIRE(co::encode_heartbeat(1, co::NmtState::BootUp, f) == co::Error::Ok);
  CHECK(f == frame(0x701, {0x00}));
  REQUIRE(co::encode_heartbeat(127, co::NmtState::PreOperational, f) == co::Error::Ok);
  CHECK(f == frame(0x77F, {0x7F}));
  REQUIRE(co::encode_heartbeat(42, co::NmtState::Stopped, f) == co::Error::Ok);
  CHECK(f == frame(0x72A, {0x04}));
  CHECK(co::encode_heartbeat(0, co::NmtState::Operational, f) == co::Error::BadNodeId);
  CHECK(co::encode_heartbeat(128, co::NmtState::Operational, f) == co::Error::BadNodeId);

  co::NmtState s = co::NmtState::BootUp;
  REQUIRE(co::decode_heartbeat(frame(0x710, {0x05}), 16, s) == co::Error::Ok);
  CHECK(s == co::NmtState::Operational);
  REQUIRE(co::decode_heartbeat(frame(0x710, {0x7F}), 16, s) == co::Error::Ok);
  CHECK(s == co::NmtState::PreOperational);
  REQUIRE(co::decode_heartbeat(frame(0x710, {0x04}), 16, s) == co::Error::Ok);
  CHECK(s == co::NmtState::Stopped);
  REQUIRE(co::decode_heartbeat(frame(0x710, {0x00}), 16, s) == co::Error::Ok);
  CHECK(s == co::NmtState::BootUp);
}

TEST_CASE("Heartbeat malformed variants", "[canopen][heartbeat][malformed]") {
  co::NmtState s = co::NmtState::Operational;
  CHECK(co::decode_heartbeat(frame(0x710, {}), 16, s) == co::Error::WrongLength);
  CHECK(co::decode_heartbeat(frame(0x710, {0x05, 0x00}), 16, s) == co::Error::WrongLength);
  CHECK(co::decode_heartbeat(frame(0x711, {0x05}), 16, s) == co::Error::WrongCobId);   // another node
  CHECK(co::decode_heartbeat(frame(0x190, {0x05}), 16, s) == co::Error::WrongCobId);   // a PDO
  CHECK(co::decode_heartbeat(frame(0x710, {0x85}), 16, s) == co::Error::UnknownState);  // toggle bit set
  CHECK(co::decode_heartbeat(frame(0x710, {0x01}), 16, s) == co::Error::UnknownState);
  CHECK(co::decode_heartbeat(frame(0x710, {0x05}, vf2::hal::kCanFlagRemote), 16, s) == co::Error::RemoteFrame);
  CHECK(co::decode_heartbeat(frame(0x710, {0x05}, vf2::hal::kCanFlagExtended), 16, s) == co::Error::ExtendedFrame);
  CHECK(co::decode_heartbeat(frame(0x710, {0x05}), 0, s) == co::Error::BadNodeId);
  CHECK(s == co::NmtState::Operational);  // nothing written on failure
}

TEST_CASE("TPDO1 digital inputs: bit 0 e-stop chain healthy, bit 1 enable switch", "[canopen][pdo]") {
  CanFrame f;
  REQUIRE(co::encode_tpdo1(16, {true, false}, f) == co::Error::Ok);
  CHECK(f == frame(0x190, {0x01}));
  REQUIRE(co::encode_tpdo1(16, {true, true}, f) == co::Error::Ok);
  CHECK(f == frame(0x190, {0x03}));
  REQUIRE(co::encode_tpdo1(16, {false, true}, f) == co::Error::Ok);
  CHECK(f == frame(0x190, {0x02}));
  REQUIRE(co::encode_tpdo1(5, {false, false}, f) == co::Error::Ok);
  CHECK(f == frame(0x185, {0x00}));

  co::DigitalInputs in;
  REQUIRE(co::decode_tpdo1(frame(0x190, {0x03}), 16, in) == co::Error::Ok);
  CHECK(in.estop_chain_healthy);
  CHECK(in.enable_switch);
  REQUIRE(co::decode_tpdo1(frame(0x190, {0x00}), 16, in) == co::Error::Ok);
  CHECK_FALSE(in.estop_chain_healthy);  // 0 = pressed or chain broken
  CHECK_FALSE(in.enable_switch);
  REQUIRE(co::decode_tpdo1(frame(0x190, {0x02}), 16, in) == co::Error::Ok);
  CHECK_FALSE(in.estop_chain_healthy);
  CHECK(in.enable_switch);
}

TEST_CASE("TPDO1 malformed variants", "[canopen][pdo][malformed]") {
  co::DigitalInputs in;
  CHECK(co::decode_tpdo1(frame(0x190, {}), 16, in) == co::Error::WrongLength);
  CHECK(co::decode_tpdo1(frame(0x190, {0x01, 0x00}), 16, in) == co::Error::WrongLength);
  CHECK(co::decode_tpdo1(frame(0x190, {0x01, 0, 0, 0, 0, 0, 0, 0}), 16, in) == co::Error::WrongLength);
  CHECK(co::decode_tpdo1(frame(0x190, {0x05}), 16, in) == co::Error::ReservedBitsSet);
  CHECK(co::decode_tpdo1(frame(0x190, {0x81}), 16, in) == co::Error::ReservedBitsSet);
  CHECK(co::decode_tpdo1(frame(0x191, {0x01}), 16, in) == co::Error::WrongCobId);
  CHECK(co::decode_tpdo1(frame(0x210, {0x01}), 16, in) == co::Error::WrongCobId);  // RPDO1, not TPDO1
  CHECK(co::decode_tpdo1(frame(0x190, {0x01}, vf2::hal::kCanFlagRemote), 16, in) == co::Error::RemoteFrame);
  CHECK(co::decode_tpdo1(frame(0x190, {0x01}, vf2::hal::kCanFlagExtended), 16, in) == co::Error::ExtendedFrame);
  CHECK(co::decode_tpdo1(vf2::hal::make_error_frame(vf2::hal::kCanErrProtocol), 16, in) == co::Error::ErrorFrame);
  CHECK(co::decode_tpdo1(frame(0x190, {0x01}), 200, in) == co::Error::BadNodeId);
}

TEST_CASE("RPDO1 outputs: bit 0 drive enable, bit 1 blast-valve enable", "[canopen][pdo]") {
  CanFrame f;
  REQUIRE(co::encode_rpdo1(16, {true, true}, f) == co::Error::Ok);
  CHECK(f == frame(0x210, {0x03}));
  REQUIRE(co::encode_rpdo1(16, {true, false}, f) == co::Error::Ok);
  CHECK(f == frame(0x210, {0x01}));
  REQUIRE(co::encode_rpdo1(16, {false, true}, f) == co::Error::Ok);
  CHECK(f == frame(0x210, {0x02}));
  REQUIRE(co::encode_rpdo1(127, {false, false}, f) == co::Error::Ok);
  CHECK(f == frame(0x27F, {0x00}));
  CHECK(co::encode_rpdo1(0, {}, f) == co::Error::BadNodeId);

  co::DigitalOutputs out;
  REQUIRE(co::decode_rpdo1(frame(0x210, {0x02}), 16, out) == co::Error::Ok);
  CHECK_FALSE(out.drive_enable);
  CHECK(out.blast_valve_enable);
  CHECK(co::decode_rpdo1(frame(0x210, {0x02, 0x00}), 16, out) == co::Error::WrongLength);
  CHECK(co::decode_rpdo1(frame(0x210, {0x40}), 16, out) == co::Error::ReservedBitsSet);
  CHECK(co::decode_rpdo1(frame(0x190, {0x01}), 16, out) == co::Error::WrongCobId);
  CHECK(co::decode_rpdo1(frame(0x210, {0x01}, vf2::hal::kCanFlagRemote), 16, out) == co::Error::RemoteFrame);
}

TEST_CASE("EMCY: 0x080+id, code little-endian, error register, 5 manufacturer bytes", "[canopen][emcy]") {
  co::Emergency e;
  e.error_code = 0x8130;
  e.error_register = co::kErrRegGeneric | co::kErrRegCommunication;
  e.manufacturer = {0xDE, 0xAD, 0xBE, 0xEF, 0x01};
  CanFrame f;
  REQUIRE(co::encode_emcy(16, e, f) == co::Error::Ok);
  CHECK(f == frame(0x090, {0x30, 0x81, 0x11, 0xDE, 0xAD, 0xBE, 0xEF, 0x01}));

  co::Emergency d;
  REQUIRE(co::decode_emcy(frame(0x090, {0x10, 0x42, 0x09, 1, 2, 3, 4, 5}), 16, d) == co::Error::Ok);
  CHECK(d.error_code == 0x4210);
  CHECK(d.error_register == 0x09);
  CHECK(d.manufacturer == std::array<std::uint8_t, 5>{1, 2, 3, 4, 5});
  CHECK_FALSE(d.is_reset());
  REQUIRE(co::decode_emcy(frame(0x090, {0, 0, 0, 0, 0, 0, 0, 0}), 16, d) == co::Error::Ok);
  CHECK(d.is_reset());

  CHECK(co::decode_emcy(frame(0x090, {0x10, 0x42, 0x09, 1, 2, 3, 4}), 16, d) == co::Error::WrongLength);
  CHECK(co::decode_emcy(frame(0x090, {0x10, 0x42}), 16, d) == co::Error::WrongLength);
  CHECK(co::decode_emcy(frame(0x091, {0, 0, 0, 0, 0, 0, 0, 0}), 16, d) == co::Error::WrongCobId);
  CHECK(co::decode_emcy(frame(0x080, {0, 0, 0, 0, 0, 0, 0, 0}), 16, d) == co::Error::WrongCobId);  // SYNC id
  CHECK(co::decode_emcy(frame(0x090, {0, 0, 0, 0, 0, 0, 0, 0}, vf2::hal::kCanFlagRemote), 16, d) ==
        co::Error::RemoteFrame);
}

TEST_CASE("EMCY codes have readable text: exact, group, class", "[canopen][emcy]") {
  CHECK(std::strcmp(co::describe_emcy_code(0x0000), "error reset or no error") == 0);
  CHECK(std::strcmp(co::describe_emcy_code(0x8130), "life guard or heartbeat error") == 0);
  CHECK(std::strcmp(co::describe_emcy_code(0x8250), "RPDO timeout") == 0);
  CHECK(std::strcmp(co::describe_emcy_code(0x8210), "PDO not processed due to length error") == 0);
  CHECK(std::strcmp(co::describe_emcy_code(0x8140), "recovered from bus-off") == 0);
  CHECK(std::strcmp(co::describe_emcy_code(0x4210), "device temperature") == 0);      // group 0x42xx
  CHECK(std::strcmp(co::describe_emcy_code(0x2310), "current, device output side") == 0);
  CHECK(std::strcmp(co::describe_emcy_code(0x3210), "voltage inside the device") == 0);
  CHECK(std::strcmp(co::describe_emcy_code(0x5030), "device hardware") == 0);         // class 0x5xxx
  CHECK(std::strcmp(co::describe_emcy_code(0x9001), "external error") == 0);
  CHECK(std::strcmp(co::describe_emcy_code(0xFF42), "device specific") == 0);
  CHECK(std::strcmp(co::describe_emcy_code(0x1000), "generic error") == 0);
  CHECK(std::strcmp(co::describe_emcy_code(0xA000), "unknown emergency code") == 0);
}

TEST_CASE("classify() sorts frames by COB-ID function code", "[canopen]") {
  CHECK(co::classify(frame(0x000, {1, 16})) == co::FrameKind::Nmt);
  CHECK(co::classify(frame(0x090, {})) == co::FrameKind::Emcy);
  CHECK(co::classify(frame(0x080, {})) == co::FrameKind::Other);  // SYNC, not EMCY of node 0
  CHECK(co::classify(frame(0x190, {})) == co::FrameKind::Tpdo1);
  CHECK(co::classify(frame(0x210, {})) == co::FrameKind::Rpdo1);
  CHECK(co::classify(frame(0x710, {})) == co::FrameKind::Heartbeat);
  CHECK(co::classify(frame(0x290, {})) == co::FrameKind::Other);  // TPDO2: not mapped
  CHECK(co::classify(frame(0x710, {}, vf2::hal::kCanFlagExtended)) == co::FrameKind::Other);
  CHECK(co::classify(vf2::hal::make_error_frame(vf2::hal::kCanErrBusOff)) == co::FrameKind::Other);
  CHECK(co::node_of(frame(0x77F, {})) == 127);
}

TEST_CASE("CAN frame validity, filters and SocketCAN-style filter defaults", "[can]") {
  using namespace vf2::hal;
  CHECK(can_frame_valid(frame(0x7FF, {1, 2, 3, 4, 5, 6, 7, 8})));
  CHECK_FALSE(can_frame_valid(frame(0x800, {})));  // 12 bits in a standard frame
  CHECK(can_frame_valid(frame(0x1FFFFFFF, {}, kCanFlagExtended)));
  CHECK_FALSE(can_frame_valid(frame(0x20000000, {}, kCanFlagExtended)));
  CanFrame long_frame = frame(0x100, {});
  long_frame.dlc = 9;
  CHECK_FALSE(can_frame_valid(long_frame));
  CanFrame bad_flags = frame(0x100, {});
  bad_flags.flags = 0x80;
  CHECK_FALSE(can_frame_valid(bad_flags));
  CHECK(can_frame_valid(make_error_frame(kCanErrBusOff)));
  CanFrame short_error = make_error_frame(kCanErrBusOff);
  short_error.dlc = 4;
  CHECK_FALSE(can_frame_valid(short_error));

  const CanFilter hb{0x710, 0x7FF, false, false};
  CHECK(can_filter_matches(hb, frame(0x710, {5})));
  CHECK_FALSE(can_filter_matches(hb, frame(0x711, {5})));
  CHECK_FALSE(can_filter_matches(hb, frame(0x710, {5}, kCanFlagExtended)));  // format must match
  CHECK_FALSE(can_filter_matches(hb, frame(0x710, {}, kCanFlagRemote)));     // RTR only if asked
  CHECK(can_filter_matches(CanFilter{0x710, 0x7FF, false, true}, frame(0x710, {}, kCanFlagRemote)));
  const CanFilter all_heartbeats{0x700, 0x780, false, false};
  CHECK(can_filter_matches(all_heartbeats, frame(0x77F, {5})));
  CHECK_FALSE(can_filter_matches(all_heartbeats, frame(0x190, {1})));

  CanChannelStats stats;
  CanSoftwareFilter soft;  // fresh: receives everything, no error frames
  CHECK(soft.admit(frame(0x123, {}), stats) == CanSoftwareFilter::Verdict::Deliver);
  CHECK(soft.admit(frame(0x123, {}, kCanFlagExtended), stats) == CanSoftwareFilter::Verdict::Deliver);
  CHECK(soft.admit(make_error_frame(kCanErrProtocol), stats) == CanSoftwareFilter::Verdict::Drop);
  REQUIRE(soft.set_filters(std::span<const CanFilter>()) == CanStatus::Ok);  // empty = no data frames
  CHECK(soft.admit(frame(0x123, {}), stats) == CanSoftwareFilter::Verdict::Drop);
  CHECK(stats.rx_filtered == 1);
  const CanFilter too_many[kCanMaxFilters + 1] = {};
  CHECK(soft.set_filters(too_many) == CanStatus::InvalidArgument);
  CanFrame malformed = frame(0x100, {});
  malformed.dlc = 12;
  CHECK(soft.admit(malformed, stats) == CanSoftwareFilter::Verdict::Drop);
  CHECK(stats.rx_malformed == 1);
}

TEST_CASE("Bus state follows the controller's error frames", "[can][bus-off]") {
  using namespace vf2::hal;
  CanBusState s = CanBusState::ErrorActive;
  s = next_bus_state(s, make_error_frame(0, kCanCtrlRxWarning));
  CHECK(s == CanBusState::ErrorWarning);
  s = next_bus_state(s, make_error_frame(0, kCanCtrlTxPassive));
  CHECK(s == CanBusState::ErrorPassive);
  s = next_bus_state(s, make_error_frame(kCanErrProtocol));  // no state change by itself
  CHECK(s == CanBusState::ErrorPassive);
  s = next_bus_state(s, make_error_frame(kCanErrBusOff));
  CHECK(s == CanBusState::BusOff);
  s = next_bus_state(s, frame(0x190, {1}));  // data frames never move it
  CHECK(s == CanBusState::BusOff);
  s = next_bus_state(s, make_error_frame(kCanErrRestarted));
  CHECK(s == CanBusState::ErrorActive);
  s = next_bus_state(CanBusState::ErrorPassive, make_error_frame(0, kCanCtrlActive));
  CHECK(s == CanBusState::ErrorActive);

  // A bus-off emulating receiver loses data frames until the restart.
  CanChannelStats stats;
  CanSoftwareFilter soft;
  soft.set_error_mask(kCanErrAllClasses);
  CHECK(soft.admit(make_error_frame(kCanErrBusOff), stats) == CanSoftwareFilter::Verdict::Deliver);
  CHECK(soft.bus_state() == CanBusState::BusOff);
  CHECK(soft.admit(frame(0x190, {1}), stats) == CanSoftwareFilter::Verdict::Drop);
  CHECK(stats.rx_lost_bus_off == 1);
  CHECK(soft.admit(make_error_frame(kCanErrRestarted), stats) == CanSoftwareFilter::Verdict::Deliver);
  CHECK(soft.admit(frame(0x190, {1}), stats) == CanSoftwareFilter::Verdict::Deliver);
  CHECK(stats.rx_error_frames == 2);
}

TEST_CASE("Error frames are described in words", "[can]") {
  using namespace vf2::hal;
  char buf[128];
  CHECK(std::string(describe_error_frame(make_error_frame(kCanErrBusOff), buf, sizeof buf)) == "bus-off");
  CHECK(std::string(describe_error_frame(make_error_frame(kCanErrNoAck | kCanErrProtocol), buf, sizeof buf)) ==
        "protocol violation, no ACK on transmission");
  CHECK(std::string(describe_error_frame(make_error_frame(0, kCanCtrlRxPassive), buf, sizeof buf)) ==
        "controller problem (error-passive)");
  CHECK(std::string(describe_error_frame(frame(0x100, {}), buf, sizeof buf)) == "not an error frame");
  char tiny[8];
  describe_error_frame(make_error_frame(kCanErrNoAck | kCanErrProtocol), tiny, sizeof tiny);
  CHECK(std::strlen(tiny) < sizeof tiny);  // truncated, still terminated
}

TEST_CASE("Strictness: every frame a decoder accepts re-encodes to exactly the same frame", "[canopen][malformed]") {
  // 200k pseudo-random frames concentrated on the interesting COB-IDs and lengths. A decoder that
  // accepted anything non-canonical (extra bytes, reserved bits, flags) would fail the round trip.
  std::uint32_t state = 0xC0FFEEu;
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return state >> 8;
  };
  const std::uint32_t bases[] = {0x000, 0x080, 0x180, 0x200, 0x700};
  int accepted[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 200000; ++i) {
    CanFrame f;
    const std::uint32_t kind = next() % 5;
    f.id = bases[kind] + ((next() % 4 == 0) ? next() % 0x80 : 16u);
    if (kind == 0 && next() % 2 == 0) f.id = 0;
    const std::uint32_t fl = next() % 16;
    f.flags = static_cast<std::uint8_t>(fl < 13 ? 0 : (fl == 13 ? vf2::hal::kCanFlagRemote
                                                                : (fl == 14 ? vf2::hal::kCanFlagExtended : 0)));
    f.dlc = static_cast<std::uint8_t>((next() % 3 == 0) ? next() % 9 : (kind == 0 ? 2 : (kind == 1 ? 8 : 1)));
    for (std::size_t b = 0; b < f.dlc; ++b) {
      const std::uint32_t r = next();
      // Mostly small, valid-looking bytes, sometimes anything.
      f.data[b] = static_cast<std::uint8_t>((r % 4 == 0) ? (r >> 4) & 0xFF : (r >> 4) % 4);
      if (kind == 4 && b == 0 && r % 3 == 0) f.data[b] = 0x05;
      if (kind == 0 && b == 0 && r % 3 == 0) f.data[b] = 0x01;
    }
    CanFrame again;
    co::NmtMessage nmt;
    if (co::decode_nmt(f, nmt) == co::Error::Ok) {
      ++accepted[0];
      REQUIRE(co::encode_nmt(nmt.command, nmt.node_id, again) == co::Error::Ok);
      REQUIRE(again == f);
    }
    co::Emergency e;
    if (co::decode_emcy(f, 16, e) == co::Error::Ok) {
      ++accepted[1];
      REQUIRE(co::encode_emcy(16, e, again) == co::Error::Ok);
      REQUIRE(again == f);
    }
    co::DigitalInputs in;
    if (co::decode_tpdo1(f, 16, in) == co::Error::Ok) {
      ++accepted[2];
      REQUIRE(co::encode_tpdo1(16, in, again) == co::Error::Ok);
      REQUIRE(again == f);
    }
    co::DigitalOutputs out;
    if (co::decode_rpdo1(f, 16, out) == co::Error::Ok) {
      ++accepted[3];
      REQUIRE(co::encode_rpdo1(16, out, again) == co::Error::Ok);
      REQUIRE(again == f);
    }
    co::NmtState s;
    if (co::decode_heartbeat(f, 16, s) == co::Error::Ok) {
      ++accepted[4];
      REQUIRE(co::encode_heartbeat(16, s, again) == co::Error::Ok);
      REQUIRE(again == f);
    }
  }
  for (int a : accepted) CHECK(a > 100);  // each decoder accepted enough frames for the check to bite
}
