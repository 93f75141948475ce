#pragma once
// Fuzz entry: the Falcon runtime packets (hal/falcon_protocol.hpp).
//  1. The first 16 bytes decoded directly as a host and as a device packet; an accepted packet encodes to
//     bytes that decode to the same packet (decode → encode → decode is exact).
//  2. The whole input through a PacketFramer: every completed frame is 16 bytes '<'…'>', no '<' or '>'
//     inside, and goes through (1); pending() never exceeds the packet size.
#include <cstddef>
#include <cstdint>

#include "vf2/fuzz/check.hpp"
#include "vf2/hal/falcon_protocol.hpp"

namespace vf2::fuzz {

inline void check_packet(const hal::falcon::PacketBytes& bytes) {
  namespace f = hal::falcon;
  f::HostPacket host;
  const f::PacketError he = f::decode(bytes, host);
  VF2_FUZZ_CHECK(f::to_string(he) != nullptr);
  if (he == f::PacketError::Ok) {
    VF2_FUZZ_CHECK((host.leds & ~f::kLedMask) == 0);
    f::HostPacket back;
    VF2_FUZZ_CHECK(f::decode(f::encode(host), back) == f::PacketError::Ok);
    VF2_FUZZ_CHECK(back == host);
  }
  f::DevicePacket dev;
  const f::PacketError de = f::decode(bytes, dev);
  VF2_FUZZ_CHECK(f::to_string(de) != nullptr);
  if (de == f::PacketError::Ok) {
    VF2_FUZZ_CHECK((dev.buttons & ~f::kButtonMask) == 0 && (dev.homed & ~f::kAllMotorsHomed) == 0);
    f::DevicePacket back;
    VF2_FUZZ_CHECK(f::decode(f::encode(dev), back) == f::PacketError::Ok);
    VF2_FUZZ_CHECK(back == dev);
  }
}

inline void fuzz_falcon_protocol(const std::uint8_t* data, std::size_t size) {
  namespace f = hal::falcon;
  if (size >= f::kPacketBytes) {
    f::PacketBytes direct{};
    for (std::size_t i = 0; i < f::kPacketBytes; ++i) direct[i] = data[i];
    check_packet(direct);
  }
  f::PacketFramer framer;
  for (std::size_t i = 0; i < size; ++i) {
    const bool complete = framer.push(data[i]);
    VF2_FUZZ_CHECK(framer.pending() <= f::kPacketBytes);
    if (!complete) continue;
    const f::PacketBytes& fr = framer.frame();
    VF2_FUZZ_CHECK(fr.front() == f::kPacketStart && fr.back() == f::kPacketEnd);
    for (std::size_t k = 1; k + 1 < f::kPacketBytes; ++k)
      VF2_FUZZ_CHECK(fr[k] != f::kPacketStart && fr[k] != f::kPacketEnd);
    check_packet(fr);
  }
}

}  // namespace vf2::fuzz
