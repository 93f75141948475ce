// The in-memory FTDI transport: bytes both ways, line controls as the device end sees them,
// DTR edges in stream order, purge, capacity, unplug/replug.
#include <catch2/catch.hpp>

#include <array>
#include <vector>

#include "vf2/hal/ftdi_link.hpp"

using namespace vf2::hal;

TEST_CASE("FtdiMemoryLink carries bytes both ways, never blocking", "[falcon][link]") {
  FtdiWire wire(64);
  FtdiMemoryLink link(wire);
  std::array<std::uint8_t, 8> buf{};
  REQUIRE(link.read(buf).status == LinkStatus::NotOpen);
  REQUIRE(link.open() == LinkStatus::Ok);
  REQUIRE(link.read(buf).bytes == 0);  // nothing yet: returns at once
  const std::array<std::uint8_t, 3> out{1, 2, 3};
  REQUIRE(link.set_baud_rate(9600) == LinkStatus::Ok);
  REQUIRE(link.write(out).bytes == 3);
  FtdiWireUnit u;
  for (std::uint8_t expect : out) {
    REQUIRE(wire.device_read(u));
    REQUIRE(u.kind == FtdiWireUnit::Kind::Byte);
    REQUIRE(u.value == expect);
    REQUIRE(u.baud == 9600);
  }
  REQUIRE_FALSE(wire.device_read(u));
  const std::array<std::uint8_t, 2> back{9, 8};
  REQUIRE(wire.device_write(back) == 2);
  const FtdiIoResult r = link.read(buf);
  REQUIRE(r.bytes == 2);
  REQUIRE(buf[0] == 9);
  REQUIRE(buf[1] == 8);
}

TEST_CASE("FtdiMemoryLink: line controls, divisor, DTR edges in order, purge", "[falcon][link]") {
  FtdiWire wire(64);
  FtdiMemoryLink link(wire);
  REQUIRE(link.open() == LinkStatus::Ok);
  REQUIRE(link.set_baud_divisor(0x15) == LinkStatus::Ok);
  REQUIRE(wire.line().baud == 142857);  // 3 MHz / 21
  REQUIRE(link.set_baud_divisor(0) == LinkStatus::InvalidArgument);
  REQUIRE(link.set_baud_rate(5'000'000) == LinkStatus::InvalidArgument);
  REQUIRE(link.set_latency_timer(0) == LinkStatus::InvalidArgument);
  REQUIRE(link.set_latency_timer(1) == LinkStatus::Ok);
  REQUIRE(link.set_line_8n1() == LinkStatus::Ok);
  REQUIRE(link.set_flow_control_none() == LinkStatus::Ok);
  REQUIRE(link.set_rts(false) == LinkStatus::Ok);
  REQUIRE(wire.line().latency_ms == 1);
  REQUIRE(wire.line().line_8n1);
  REQUIRE(wire.line().flow_none);
  const std::array<std::uint8_t, 1> a{0xAA};
  REQUIRE(link.write(a).bytes == 1);
  REQUIRE(link.set_dtr(true) == LinkStatus::Ok);
  REQUIRE(link.set_dtr(true) == LinkStatus::Ok);  // no edge: no unit
  REQUIRE(link.write(a).bytes == 1);
  REQUIRE(link.set_dtr(false) == LinkStatus::Ok);
  std::vector<FtdiWireUnit::Kind> kinds;
  FtdiWireUnit u;
  while (wire.device_read(u)) kinds.push_back(u.kind);
  using K = FtdiWireUnit::Kind;
  REQUIRE(kinds == std::vector<K>{K::Byte, K::DtrRise, K::Byte, K::DtrFall});
  REQUIRE(link.write(a).bytes == 1);
  REQUIRE(wire.device_write(a) == 1);
  REQUIRE(link.purge(FtdiPurge::Both) == LinkStatus::Ok);
  REQUIRE(wire.pending_to_device() == 0);
  REQUIRE(wire.pending_to_host() == 0);
  REQUIRE(wire.line().purges == 1);
}

TEST_CASE("FtdiMemoryLink: a full wire accepts part of a write", "[falcon][link]") {
  FtdiWire wire(4);
  FtdiMemoryLink link(wire);
  REQUIRE(link.open() == LinkStatus::Ok);
  const std::array<std::uint8_t, 6> data{1, 2, 3, 4, 5, 6};
  const FtdiIoResult r = link.write(data);
  REQUIRE(r.status == LinkStatus::Ok);
  REQUIRE(r.bytes == 4);
}

TEST_CASE("FtdiMemoryLink: unplug reports Disconnected and a replug needs a new open", "[falcon][link]") {
  FtdiWire wire(64);
  FtdiMemoryLink link(wire);
  REQUIRE(link.open() == LinkStatus::Ok);
  const std::array<std::uint8_t, 2> data{1, 2};
  REQUIRE(wire.device_write(data) == 2);
  wire.unplug();
  std::array<std::uint8_t, 4> buf{};
  REQUIRE(link.read(buf).status == LinkStatus::Disconnected);  // and the bytes in flight are gone
  REQUIRE(link.write(data).status == LinkStatus::Disconnected);
  REQUIRE(link.set_dtr(true) == LinkStatus::Disconnected);
  REQUIRE(wire.device_write(data) == 0);
  REQUIRE(link.open() == LinkStatus::NotFound);
  wire.replug();
  REQUIRE(link.read(buf).status == LinkStatus::Disconnected);  // the old handle stays dead
  link.close();
  REQUIRE(link.open() == LinkStatus::Ok);
  REQUIRE(link.read(buf).status == LinkStatus::Ok);
  REQUIRE(wire.line().baud == 9600);  // the replugged chip is back at its defaults
}
