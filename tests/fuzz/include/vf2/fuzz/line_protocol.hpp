#pragma once
// Fuzz entry: the vf2 line protocol (hal/line_protocol.hpp).
//  1. The whole input as one line → parse_frame (both overloads agree). An accepted frame formats back to
//     a frame of the same fixed size that parses to the same fields (parse → format → parse is exact).
//  2. The input as a byte stream → LineAssembler; every completed line is '$'…CR, within kMaxLineBytes,
//     and goes through (1).
//  3. The first bytes as values → every format_*: a non-zero result must parse back to those values.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "vf2/fuzz/check.hpp"
#include "vf2/hal/line_protocol.hpp"

namespace vf2::fuzz {

inline bool same_frame(const hal::line::Frame& a, const hal::line::Frame& b) {
  return a.type == b.type && a.seq == b.seq && a.joints_mdeg == b.joints_mdeg && a.flags == b.flags &&
         a.code == b.code && a.speed_percent == b.speed_percent;
}

inline void check_line(std::span<const std::uint8_t> line) {
  namespace l = hal::line;
  const l::ParseResult r = l::parse_frame(line);
  const l::ParseResult r2 =
      l::parse_frame(std::string_view(reinterpret_cast<const char*>(line.data()), line.size()));
  VF2_FUZZ_CHECK(r.error == r2.error);
  VF2_FUZZ_CHECK(l::to_string(r.error) != nullptr);
  if (!r.ok()) return;
  VF2_FUZZ_CHECK(same_frame(r.frame, r2.frame));
  VF2_FUZZ_CHECK(line.size() == l::frame_bytes(r.frame.type));
  l::FrameBuffer buf{};
  const std::size_t n = l::format_frame(buf, r.frame);
  VF2_FUZZ_CHECK(n == line.size());
  const l::ParseResult back = l::parse_frame(std::span<const std::uint8_t>(buf.data(), n));
  VF2_FUZZ_CHECK(back.ok());
  VF2_FUZZ_CHECK(same_frame(back.frame, r.frame));
}

inline void check_formatters(ByteReader in) {
  namespace l = hal::line;
  const auto seq = static_cast<std::uint32_t>(in.u32() % 200'000U);  // half of them out of range
  l::JointsMilliDeg q{};
  for (auto& j : q) j = static_cast<std::int32_t>(static_cast<std::int64_t>(in.u32() % 800'001U) - 400'000);
  const auto flags = static_cast<std::uint16_t>(in.u16());
  const auto code = static_cast<std::uint32_t>(in.u32());
  const int percent = static_cast<int>(in.u8()) - 20;
  l::FrameBuffer buf{};
  const auto reparse = [&](std::size_t n) {
    VF2_FUZZ_CHECK(n == 0 || n <= buf.size());
    return l::parse_frame(std::span<const std::uint8_t>(buf.data(), n));
  };
  const bool seq_ok = seq <= l::kMaxSequence;
  bool joints_ok = true;
  for (auto j : q) joints_ok = joints_ok && j >= -l::kMaxAbsJointMilliDeg && j <= l::kMaxAbsJointMilliDeg;

  std::size_t n = l::format_joint(buf, seq, q);
  VF2_FUZZ_CHECK((n != 0) == (seq_ok && joints_ok));
  if (n != 0) {
    const auto r = reparse(n);
    VF2_FUZZ_CHECK(r.ok() && r.frame.type == l::FrameType::Joint && r.frame.seq == seq && r.frame.joints_mdeg == q);
  }
  n = l::format_state(buf, seq, q, flags);
  VF2_FUZZ_CHECK((n != 0) == (seq_ok && joints_ok));
  if (n != 0) {
    const auto r = reparse(n);
    VF2_FUZZ_CHECK(r.ok() && r.frame.type == l::FrameType::State && r.frame.joints_mdeg == q && r.frame.flags == flags);
  }
  n = l::format_speed(buf, seq, percent);
  VF2_FUZZ_CHECK((n != 0) == (seq_ok && percent >= l::kMinSpeedPercent && percent <= l::kMaxSpeedPercent));
  if (n != 0) {
    const auto r = reparse(n);
    VF2_FUZZ_CHECK(r.ok() && r.frame.speed_percent == percent && r.frame.seq == seq);
  }
  n = l::format_error(buf, seq, code);
  VF2_FUZZ_CHECK((n != 0) == seq_ok);
  if (n != 0) {
    const auto r = reparse(n);
    VF2_FUZZ_CHECK(r.ok() && r.frame.code == code && r.frame.seq == seq);
  }
  for (auto fmt : {l::format_query, l::format_hold, l::format_ack}) {
    n = fmt(buf, seq);
    VF2_FUZZ_CHECK((n != 0) == seq_ok);
    if (n != 0) VF2_FUZZ_CHECK(reparse(n).ok() && reparse(n).frame.seq == seq);
  }
  // A buffer one byte too small is refused, never overrun.
  std::array<std::uint8_t, l::kJointFrameBytes - 1> small{};
  VF2_FUZZ_CHECK(l::format_joint(small, seq, q) == 0);
}

inline void fuzz_line_protocol(const std::uint8_t* data, std::size_t size) {
  namespace l = hal::line;
  const std::span<const std::uint8_t> bytes(data, size);
  check_line(bytes);
  l::LineAssembler assembler;
  for (const std::uint8_t b : bytes) {
    if (!assembler.push(b)) continue;
    const auto line = assembler.line();
    VF2_FUZZ_CHECK(!line.empty() && line.size() <= l::kMaxLineBytes);
    VF2_FUZZ_CHECK(line.front() == '$' && line.back() == '\r');
    check_line(line);
  }
  check_formatters(ByteReader(data, size));
}

}  // namespace vf2::fuzz
