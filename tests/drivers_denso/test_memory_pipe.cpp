// hal::MemoryBytePipe, the lockstep transport: order, capacity, partial writes, disconnect.
#include <catch2/catch.hpp>

#include <vector>

#include "vf2/hal/byte_stream.hpp"

using vf2::hal::MemoryBytePipe;
using vf2::hal::StreamError;

TEST_CASE("memory pipe: bytes cross in order each way, closed ends refuse") {
  MemoryBytePipe p;
  std::array<std::uint8_t, 8> buf{};
  CHECK(p.host().read(buf, 0).error == StreamError::NotOpen);
  CHECK(p.host().write(buf, 0).error == StreamError::NotOpen);
  REQUIRE(p.host().open() == StreamError::Ok);
  REQUIRE(p.device().open() == StreamError::Ok);
  const std::array<std::uint8_t, 3> abc{'a', 'b', 'c'};
  CHECK(p.host().write(abc, 0).bytes == 3);
  CHECK(p.host().read(buf, 0).bytes == 0);  // nothing echoed back
  auto r = p.device().read(std::span<std::uint8_t>(buf.data(), 2), 0);
  CHECK(r.bytes == 2);
  CHECK(buf[0] == 'a');
  CHECK(buf[1] == 'b');
  r = p.device().read(buf, 0);
  CHECK(r.bytes == 1);
  CHECK(buf[0] == 'c');
  CHECK(p.device().write(abc, 0).bytes == 3);
  p.host().discard_input();
  CHECK(p.host().read(buf, 0).bytes == 0);
}

TEST_CASE("memory pipe: a full direction takes a partial write") {
  MemoryBytePipe p;
  REQUIRE(p.host().open() == StreamError::Ok);
  std::vector<std::uint8_t> big(MemoryBytePipe::kCapacity + 100, 0x55);
  const auto w = p.host().write(big, 0);
  CHECK(w.ok());
  CHECK(w.bytes == MemoryBytePipe::kCapacity);
  CHECK(p.host().write(big, 0).bytes == 0);
}

TEST_CASE("memory pipe: a pulled cable loses what was in flight and refuses to reopen until plugged") {
  MemoryBytePipe p;
  REQUIRE(p.host().open() == StreamError::Ok);
  REQUIRE(p.device().open() == StreamError::Ok);
  const std::array<std::uint8_t, 2> xy{'x', 'y'};
  REQUIRE(p.host().write(xy, 0).bytes == 2);
  p.set_connected(false);
  std::array<std::uint8_t, 4> buf{};
  CHECK(p.device().read(buf, 0).error == StreamError::Disconnected);
  CHECK(p.host().write(xy, 0).error == StreamError::Disconnected);
  p.host().close();
  CHECK(p.host().open() == StreamError::OpenFailed);
  p.set_connected(true);
  CHECK(p.host().open() == StreamError::Ok);
  CHECK(p.device().read(buf, 0).bytes == 0);  // "xy" was lost with the cable
}
