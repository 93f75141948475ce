// Runtime packet codec and framer: hand-worked bytes, round trips, every malformed variant,
// resynchronisation on garbage.
#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include "vf2/hal/falcon_protocol.hpp"

using namespace vf2::hal::falcon;

namespace {
PacketBytes bytes_of(const char* s) {  // 16 printable characters
  PacketBytes b{};
  for (std::size_t i = 0; i < kPacketBytes; ++i) b[i] = static_cast<std::uint8_t>(s[i]);
  return b;
}
}  // namespace

TEST_CASE("Host packet: hand-worked bytes", "[falcon][protocol]") {
  HostPacket p;
  p.motor = {0x1234, -1, 0};
  p.homing = true;
  p.leds = kLedRed;
  // 0x1234 → nibbles 4,3,2,1 (LS first) → 'E','D','C','B'; −1 = 0xFFFF → 'P' ×4; 0 → 'A' ×4;
  // byte 13 = 0x41 + (0x01 | 0x08) = 0x4A 'J'; byte 14 = 'A'.
  REQUIRE(encode(p) == bytes_of("<EDCBPPPPAAAAJA>"));
  HostPacket back;
  REQUIRE(decode(bytes_of("<EDCBPPPPAAAAJA>"), back) == PacketError::Ok);
  REQUIRE(back == p);
}

TEST_CASE("Device packet: hand-worked bytes", "[falcon][protocol]") {
  // encoders −32768 (0x8000 → 'A','A','A','I'), 32767 (0x7FFF → 'P','P','P','H'), 0x0A0B;
  // status: buttons 0b0101, homed 0b110 → 0x65 → byte 0x41 + 0x65 = 0xA6.
  PacketBytes b = bytes_of("<AAAIPPPHLAKAxA>");
  b[13] = 0xA6;
  DevicePacket p;
  REQUIRE(decode(b, p) == PacketError::Ok);
  REQUIRE(p.encoder[0] == -32768);
  REQUIRE(p.encoder[1] == 32767);
  REQUIRE(p.encoder[2] == 0x0A0B);
  REQUIRE(p.buttons == 0x5);
  REQUIRE(p.homed == 0x6);
  REQUIRE(encode(p) == b);
}

TEST_CASE("Packets round-trip over random and extreme values", "[falcon][protocol]") {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> i16(-32768, 32767), nib(0, 15), bits3(0, 7), bit(0, 1);
  const std::array<std::int16_t, 5> extremes{-32768, -1, 0, 1, 32767};
  for (int k = 0; k < 2000; ++k) {
    HostPacket h;
    DevicePacket d;
    for (std::size_t m = 0; m < 3; ++m) {
      h.motor[m] = k < 5 ? extremes[static_cast<std::size_t>(k)] : static_cast<std::int16_t>(i16(rng));
      d.encoder[m] = k < 5 ? extremes[static_cast<std::size_t>(k)] : static_cast<std::int16_t>(i16(rng));
    }
    h.homing = bit(rng) == 1;
    h.leds = static_cast<std::uint8_t>(nib(rng) & kLedMask);
    d.buttons = static_cast<std::uint8_t>(nib(rng));
    d.homed = static_cast<std::uint8_t>(bits3(rng));
    HostPacket h2;
    DevicePacket d2;
    REQUIRE(decode(encode(h), h2) == PacketError::Ok);
    REQUIRE(decode(encode(d), d2) == PacketError::Ok);
    REQUIRE(h2 == h);
    REQUIRE(d2 == d);
  }
}

TEST_CASE("Every malformed packet is rejected with its reason", "[falcon][protocol]") {
  const PacketBytes good_host = encode(HostPacket{{100, -200, 300}, true, kLedGreen});
  const PacketBytes good_dev = encode(DevicePacket{{100, -200, 300}, 0xF, 0x7});
  HostPacket h;
  DevicePacket d;
  auto host_with = [&](std::size_t i, std::uint8_t v) { PacketBytes b = good_host; b[i] = v; return decode(b, h); };
  auto dev_with = [&](std::size_t i, std::uint8_t v) { PacketBytes b = good_dev; b[i] = v; return decode(b, d); };

  REQUIRE(host_with(0, '[') == PacketError::BadStart);
  REQUIRE(dev_with(0, 'A') == PacketError::BadStart);
  REQUIRE(host_with(15, '<') == PacketError::BadEnd);
  REQUIRE(dev_with(15, 0x00) == PacketError::BadEnd);
  for (std::size_t i = 1; i <= 12; ++i) {
    INFO("byte " << i);
    REQUIRE(host_with(i, 0x40) == PacketError::BadNibble);  // just below 0x41
    REQUIRE(host_with(i, 0x51) == PacketError::BadNibble);  // just above 0x50
    REQUIRE(dev_with(i, 0x40) == PacketError::BadNibble);
    REQUIRE(dev_with(i, 0xFF) == PacketError::BadNibble);
  }
  REQUIRE(host_with(13, 0x40) == PacketError::BadStatus);
  REQUIRE(host_with(13, 0x51) == PacketError::BadStatus);  // host status is one nibble
  REQUIRE(dev_with(13, 0x40) == PacketError::BadStatus);
  REQUIRE(dev_with(13, 0xC1) == PacketError::BadStatus);   // device status carries 7 bits at most
  REQUIRE(dev_with(13, 0xC0) == PacketError::Ok);
  REQUIRE(host_with(14, 0x42) == PacketError::BadPadding);
  REQUIRE(dev_with(14, 0x39) == PacketError::BadNibble);
  // A rejected decode leaves the output untouched.
  DevicePacket untouched{{1, 2, 3}, 1, 1};
  PacketBytes broken = good_dev;
  broken[5] = 0;
  REQUIRE(decode(broken, untouched) == PacketError::BadNibble);
  REQUIRE(untouched == DevicePacket{{1, 2, 3}, 1, 1});
}

namespace {
struct Collected {
  std::vector<PacketBytes> frames;
  PacketFramer framer;
  void feed(const std::vector<std::uint8_t>& bytes) {
    for (std::uint8_t b : bytes)
      if (framer.push(b)) frames.push_back(framer.frame());
  }
};
std::vector<std::uint8_t> vec(const PacketBytes& b) { return {b.begin(), b.end()}; }
}  // namespace

TEST_CASE("Framer: packets split across reads are reassembled", "[falcon][protocol][framer]") {
  const PacketBytes p = encode(DevicePacket{{7, 8, 9}, 1, 0});
  Collected c;
  for (std::size_t split = 0; split <= kPacketBytes; ++split) {
    c.feed(std::vector<std::uint8_t>(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(split)));
    c.feed(std::vector<std::uint8_t>(p.begin() + static_cast<std::ptrdiff_t>(split), p.end()));
  }
  REQUIRE(c.frames.size() == kPacketBytes + 1);
  for (const auto& f : c.frames) REQUIRE(f == p);
  REQUIRE(c.framer.broken_frames() == 0);
  REQUIRE(c.framer.discarded_bytes() == 0);
}

TEST_CASE("Framer: resynchronises on garbage and counts it", "[falcon][protocol][framer]") {
  const PacketBytes p1 = encode(DevicePacket{{1, 2, 3}, 0, 7});
  const PacketBytes p2 = encode(DevicePacket{{-4, -5, -6}, 2, 7});
  Collected c;
  SECTION("leading garbage without '<' is discarded byte by byte") {
    c.feed({0x00, 0xFF, 'A', '>', 0x13});
    c.feed(vec(p1));
    REQUIRE(c.frames.size() == 1);
    REQUIRE(c.frames[0] == p1);
    REQUIRE(c.framer.discarded_bytes() == 5);
    REQUIRE(c.framer.broken_frames() == 0);
  }
  SECTION("a truncated packet followed by a whole one: the '<' restarts the frame") {
    std::vector<std::uint8_t> s(p1.begin(), p1.begin() + 9);
    s.insert(s.end(), p2.begin(), p2.end());
    c.feed(s);
    REQUIRE(c.frames.size() == 1);
    REQUIRE(c.frames[0] == p2);
    REQUIRE(c.framer.broken_frames() == 1);
  }
  SECTION("an early '>' breaks the frame; the next packet is still found") {
    std::vector<std::uint8_t> s(p1.begin(), p1.begin() + 6);
    s.push_back('>');
    s.insert(s.end(), p2.begin(), p2.end());
    c.feed(s);
    REQUIRE(c.frames.size() == 1);
    REQUIRE(c.frames[0] == p2);
    REQUIRE(c.framer.broken_frames() == 1);
  }
  SECTION("16 bytes without the closing '>' are dropped") {
    PacketBytes bad = p1;
    bad[15] = 'A';
    std::vector<std::uint8_t> s = vec(bad);
    s.insert(s.end(), p2.begin(), p2.end());
    c.feed(s);
    REQUIRE(c.frames.size() == 1);
    REQUIRE(c.frames[0] == p2);
    REQUIRE(c.framer.broken_frames() == 1);
  }
  SECTION("random noise between packets never yields a false packet that decodes") {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> byte(0, 255), len(0, 40);
    std::vector<std::uint8_t> s;
    const int kPackets = 500;
    for (int k = 0; k < kPackets; ++k) {
      const int n = len(rng);
      for (int i = 0; i < n; ++i) {
        auto b = static_cast<std::uint8_t>(byte(rng));
        if (b == '<') b = 0x00;  // noise without a start byte, so each real packet stays intact
        s.push_back(b);
      }
      const PacketBytes p = encode(DevicePacket{{static_cast<std::int16_t>(k), 0, 0}, 0, 0});
      s.insert(s.end(), p.begin(), p.end());
    }
    c.feed(s);
    REQUIRE(c.frames.size() == kPackets);
    for (int k = 0; k < kPackets; ++k) {
      DevicePacket d;
      REQUIRE(decode(c.frames[static_cast<std::size_t>(k)], d) == PacketError::Ok);
      REQUIRE(d.encoder[0] == k);
    }
  }
}
