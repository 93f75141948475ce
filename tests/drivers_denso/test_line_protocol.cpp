// vf2 line protocol v1.1 conformance: every frame type formatted byte for byte (checksums worked out
// independently), its size, the round trip, and every malformed variant with its precise error.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "vf2/hal/line_protocol.hpp"

using namespace vf2::hal::line;

namespace {
std::string fmt(std::size_t n, const FrameBuffer& b) { return std::string(reinterpret_cast<const char*>(b.data()), n); }
const JointsMilliDeg kQ{10'000, -20'500, 90'000, 0, -45'125, 180'000};
// Recomputes the checksum of a hand-edited frame so that a test reaches the check after it.
std::string reseal(std::string f) {
  const auto star = f.rfind('*');
  std::uint8_t cs = 0;
  for (std::size_t i = 1; i < star; ++i) cs = static_cast<std::uint8_t>(cs ^ static_cast<std::uint8_t>(f[i]));
  const char* hex = "0123456789ABCDEF";
  f[star + 1] = hex[cs >> 4];
  f[star + 2] = hex[cs & 0xF];
  return f;
}
}  // namespace

TEST_CASE("frame sizes match the protocol table ($J 66 bytes with CR, $Q 12)") {
  CHECK(kJointFrameBytes == 66);
  CHECK(kQueryFrameBytes == 12);
  CHECK(kHoldFrameBytes == 12);
  CHECK(kSpeedFrameBytes == 16);
  CHECK(kStateFrameBytes == 71);
  CHECK(kErrorFrameBytes == 21);
  CHECK(kAckFrameBytes == 12);
}

TEST_CASE("every frame type formats byte for byte, checksum = XOR between $ and *") {
  FrameBuffer b{};
  std::size_t n = format_joint(b, 1, kQ);
  CHECK(n == 66);
  CHECK(fmt(n, b) == "$J,00001,+010.000,-020.500,+090.000,+000.000,-045.125,+180.000*56\r");
  n = format_query(b, 1);
  CHECK(fmt(n, b) == "$Q,00001*4C\r");
  n = format_hold(b, 42);
  CHECK(fmt(n, b) == "$H,00042*52\r");
  n = format_speed(b, 2, 25);
  CHECK(fmt(n, b) == "$V,00002,025*53\r");
  n = format_state(b, 7, kQ, flag::kServoOn | flag::kMoving);
  CHECK(n == 71);
  CHECK(fmt(n, b) == "$S,00007,+010.000,-020.500,+090.000,+000.000,-045.125,+180.000,0005*60\r");
  n = format_error(b, 3, robot_code::kJ1SpeedLimitOver);
  CHECK(fmt(n, b) == "$E,00003,84204051*78\r");
  n = format_ack(b, 99'999);
  CHECK(fmt(n, b) == "$A,99999*54\r");
}

TEST_CASE("parse gives back every field of every frame type") {
  auto r = parse_frame("$J,00001,+010.000,-020.500,+090.000,+000.000,-045.125,+180.000*56\r");
  REQUIRE(r.ok());
  CHECK(r.frame.type == FrameType::Joint);
  CHECK(r.frame.seq == 1);
  CHECK(r.frame.joints_mdeg == kQ);

  r = parse_frame("$S,00007,+010.000,-020.500,+090.000,+000.000,-045.125,+180.000,0005*60\r");
  REQUIRE(r.ok());
  CHECK(r.frame.type == FrameType::State);
  CHECK(r.frame.seq == 7);
  CHECK(r.frame.joints_mdeg == kQ);
  CHECK(r.frame.flags == 0x0005);

  r = parse_frame("$E,00003,84204051*78\r");
  REQUIRE(r.ok());
  CHECK(r.frame.type == FrameType::Error);
  CHECK(r.frame.code == 0x84204051u);

  r = parse_frame("$V,00002,025*53\r");
  REQUIRE(r.ok());
  CHECK(r.frame.type == FrameType::Speed);
  CHECK(r.frame.speed_percent == 25);

  CHECK(parse_frame("$Q,00001*4C\r").frame.type == FrameType::Query);
  CHECK(parse_frame("$H,00042*52\r").frame.seq == 42);
  CHECK(parse_frame("$A,99999*54\r").frame.type == FrameType::Ack);
}

TEST_CASE("format → parse → format is the identity for every type") {
  const Frame frames[] = {
      {FrameType::Joint, 12'345, {-359'999, 359'999, 1, -1, 0, 123'456}, 0, 0, 0},
      {FrameType::Query, 0, {}, 0, 0, 0},
      {FrameType::Hold, 99'999, {}, 0, 0, 0},
      {FrameType::Speed, 5, {}, 0, 0, 100},
      {FrameType::Speed, 6, {}, 0, 0, 1},
      {FrameType::State, 77, {360'000, -360'000, 5, 6, 7, 8}, 0xFFFF, 0, 0},
      {FrameType::Error, 8, {}, 0, 0x0F000002u, 0},
      {FrameType::Ack, 9, {}, 0, 0, 0},
  };
  for (const Frame& f : frames) {
    FrameBuffer a{};
    const std::size_t n = format_frame(a, f);
    REQUIRE(n == frame_bytes(f.type));
    const ParseResult r = parse_frame(std::span<const std::uint8_t>(a.data(), n));
    REQUIRE(r.ok());
    FrameBuffer b{};
    REQUIRE(format_frame(b, r.frame) == n);
    CHECK(fmt(n, a) == fmt(n, b));
  }
}

TEST_CASE("formatting refuses what the wire cannot carry") {
  FrameBuffer b{};
  CHECK(format_query(b, 100'000) == 0);                  // sequence beyond 5 digits
  JointsMilliDeg q{};
  q[3] = 360'001;
  CHECK(format_joint(b, 1, q) == 0);                     // beyond ±360.000°
  CHECK(format_speed(b, 1, 0) == 0);
  CHECK(format_speed(b, 1, 101) == 0);
  std::array<std::uint8_t, 20> small{};
  CHECK(format_joint(small, 1, kQ) == 0);                // buffer too small
  std::int32_t m = 7;
  CHECK_FALSE(degrees_to_mdeg(std::nan(""), m));
  CHECK_FALSE(degrees_to_mdeg(360.0006, m));
  CHECK(m == 7);
  CHECK(degrees_to_mdeg(-45.1255, m));
  CHECK(m == -45'126);                                   // half away from zero
  CHECK(degrees_to_mdeg(0.0004, m));
  CHECK(m == 0);
}

TEST_CASE("every malformed variant gets its own error") {
  const std::string good = "$J,00001,+010.000,-020.500,+090.000,+000.000,-045.125,+180.000*56\r";
  CHECK(parse_frame("").error == ParseError::Empty);
  CHECK(parse_frame("J,00001*4C\r").error == ParseError::MissingStart);
  CHECK(parse_frame(good.substr(0, good.size() - 1)).error == ParseError::MissingCR);
  CHECK(parse_frame(good.substr(0, good.size() - 1) + "\n").error == ParseError::MissingCR);
  std::string bad = good;
  bad[10] = static_cast<char>(0xB0);  // non-ASCII
  CHECK(parse_frame(bad).error == ParseError::NonAscii);
  bad = good;
  bad[10] = '\t';  // control character
  CHECK(parse_frame(bad).error == ParseError::NonAscii);
  CHECK(parse_frame("$X,00001*55\r").error == ParseError::UnknownType);
  CHECK(parse_frame("$j,00001*4C\r").error == ParseError::UnknownType);  // types are upper case
  CHECK(parse_frame("$Q,0001*7C\r").error == ParseError::WrongLength);    // 4-digit sequence
  CHECK(parse_frame("$J,00001,+010.000*56\r").error == ParseError::WrongLength);
  CHECK(parse_frame(good.substr(0, 20) + good.substr(21)).error == ParseError::WrongLength);  // a byte lost
  CHECK(parse_frame("$Q,00001#4C\r").error == ParseError::MissingChecksum);
  CHECK(parse_frame("$Q,00001*4c\r").error == ParseError::BadChecksumDigits);  // lower-case hex
  CHECK(parse_frame("$Q,00001*G0\r").error == ParseError::BadChecksumDigits);
  CHECK(parse_frame("$Q,00001*4D\r").error == ParseError::BadChecksum);
  bad = good;
  bad[12] = '1';  // one digit changed in transit: the checksum catches it
  CHECK(parse_frame(bad).error == ParseError::BadChecksum);
  CHECK(parse_frame(reseal("$Q;00001*00\r")).error == ParseError::BadSeparator);
  CHECK(parse_frame(reseal("$Q,00A01*00\r")).error == ParseError::BadSequence);
  CHECK(parse_frame(reseal("$Q,-0001*00\r")).error == ParseError::BadSequence);
  bad = good;
  bad[9] = ' ';  // sign missing
  CHECK(parse_frame(reseal(bad)).error == ParseError::BadJoint);
  bad = good;
  bad[13] = ',';  // decimal point replaced
  CHECK(parse_frame(reseal(bad)).error == ParseError::BadJoint);
  bad = good;
  bad[17] = ';';  // joint separator replaced
  CHECK(parse_frame(reseal(bad)).error == ParseError::BadSeparator);
  CHECK(parse_frame(reseal("$J,00001,+010.000,-020.500,+090.000,+000.000,-045.125,+360.001*00\r")).error ==
        ParseError::JointOutOfRange);
  CHECK(parse_frame(reseal("$J,00001,-999.999,-020.500,+090.000,+000.000,-045.125,+000.000*00\r")).error ==
        ParseError::JointOutOfRange);
  CHECK(parse_frame(reseal("$J,00001,+360.000,-360.000,+090.000,+000.000,-045.125,+000.000*00\r")).ok());
  CHECK(parse_frame(reseal("$V,00002,000*00\r")).error == ParseError::BadSpeed);
  CHECK(parse_frame(reseal("$V,00002,101*00\r")).error == ParseError::BadSpeed);
  CHECK(parse_frame(reseal("$V,00002,0x5*00\r")).error == ParseError::BadSpeed);
  CHECK(parse_frame(reseal("$S,00007,+010.000,-020.500,+090.000,+000.000,-045.125,+180.000,00g5*00\r")).error ==
        ParseError::BadFlags);
  CHECK(parse_frame(reseal("$E,00003,8420405Z*00\r")).error == ParseError::BadCode);
  CHECK(parse_frame(reseal("$E,00003,84204051*00\r")).ok());
  for (int e = 0; e <= static_cast<int>(ParseError::BadPose); ++e)
    CHECK(std::string(to_string(static_cast<ParseError>(e))) != "unknown parse error");
}

TEST_CASE("sequence numbers wrap at 99999 and order across the wrap") {
  CHECK(next_seq(0) == 1);
  CHECK(next_seq(99'999) == 0);
  CHECK(seq_older(5, 6));
  CHECK_FALSE(seq_older(6, 5));
  CHECK_FALSE(seq_older(6, 6));
  CHECK(seq_older(99'998, 2));   // 2 came after the wrap
  CHECK_FALSE(seq_older(2, 99'998));
}

TEST_CASE("wire time is 10 bit times per byte, thesis Table 4.1 figures follow") {
  // $J at 115,200 baud: 66 × 10 / 115200 = 5.7292 ms (ceil to ns).
  CHECK(wire_time(66, 115'200) == 5'729'167);
  CHECK(wire_time(12, 38'400) == 3'125'000);
  // The thesis: a 67-byte command at 112 kbit/s "approximately 6 ms" (5.98 ms) + 2.7 ms response
  // = 8.7 ms, the t_op − t_ct it measured (§4.5.2).
  CHECK(static_cast<double>(wire_time(67, 112'000) + 2'700'000) * 1e-6 == Approx(8.68).margin(0.01));
  // Closed loop: (66 + 12 + 71) bytes = 1490 bits.
  CHECK(closed_loop_exchange_time(115'200, 2'700'000) == wire_time(149, 115'200) + 2'700'000);
  CHECK(static_cast<double>(closed_loop_exchange_time(115'200, 2'700'000)) * 1e-6 == Approx(15.634).margin(0.001));
  CHECK(static_cast<double>(closed_loop_exchange_time(38'400, 2'700'000)) * 1e-6 == Approx(41.503).margin(0.001));
  CHECK(static_cast<double>(open_loop_command_time(38'400, 2'700'000)) * 1e-6 == Approx(19.888).margin(0.001));
}

TEST_CASE("the line assembler resynchronises on '$' and counts garbage") {
  LineAssembler a;
  const std::string stream = std::string("xx\r") + "$Q,000" + "$Q,00001*4C\r" + "junk" + "$A,99999*54\r";
  int lines = 0;
  std::string last;
  for (char c : stream) {
    if (a.push(static_cast<std::uint8_t>(c))) {
      ++lines;
      last.assign(reinterpret_cast<const char*>(a.line().data()), a.line().size());
      CHECK(parse_frame(a.line()).ok());
    }
  }
  CHECK(lines == 2);
  CHECK(last == "$A,99999*54\r");
  CHECK(a.garbage_bytes() == 3 + 4);  // "xx\r" and "junk"
  CHECK(a.dropped_lines() == 1);      // the truncated "$Q,000"
  // An overlong line without '$' or CR is dropped, and the next frame still parses.
  for (int i = 0; i < 200; ++i) a.push(static_cast<std::uint8_t>(i == 0 ? '$' : 'A'));
  std::size_t got = 0;
  for (char c : std::string("$Q,00001*4C\r")) got += a.push(static_cast<std::uint8_t>(c)) ? 1u : 0u;
  CHECK(got == 1);
  CHECK(a.dropped_lines() == 2);
}

// ---- v1.1: the controller's own flange pose ($P → $C), for vf2ctl robot check-model.
// Checksums worked out independently (a Python one-liner XOR-ing the bytes between '$' and '*').
TEST_CASE("v1.1 pose request and pose frames: sizes, bytes, fields") {
  CHECK(kPoseRequestFrameBytes == 12);
  CHECK(kPoseFrameBytes == 69);
  CHECK(kMaxFrameBytes >= kPoseFrameBytes);
  FrameBuffer b{};
  std::size_t n = format_pose_request(b, 5);
  CHECK(fmt(n, b) == "$P,00005*49\r");
  n = format_pose(b, 7, {807'000, 0, 960'000}, {0, 90'000, 0});
  CHECK(n == 69);
  CHECK(fmt(n, b) == "$C,00007,+0807.000,+0000.000,+0960.000,+000.000,+090.000,+000.000*61\r");
  const auto r = parse_frame("$C,00007,-1234.567,+0000.001,+9999.999,-180.000,-045.500,+179.999*6D\r");
  REQUIRE(r.ok());
  CHECK(r.frame.type == FrameType::Pose);
  CHECK(r.frame.seq == 7);
  CHECK(r.frame.position_um == std::array<std::int32_t, 3>{-1'234'567, 1, 9'999'999});
  CHECK(r.frame.rotation_mdeg == std::array<std::int32_t, 3>{-180'000, -45'500, 179'999});
  FrameBuffer again{};
  CHECK(fmt(format_frame(again, r.frame), again) ==
        "$C,00007,-1234.567,+0000.001,+9999.999,-180.000,-045.500,+179.999*6D\r");
  CHECK(parse_frame("$P,00005*49\r").frame.type == FrameType::PoseRequest);
}

TEST_CASE("v1.1 pose frames: what the wire cannot carry is refused, malformed fields named") {
  FrameBuffer b{};
  CHECK(format_pose(b, 1, {10'000'000, 0, 0}, {0, 0, 0}) == 0);  // 10 m
  CHECK(format_pose(b, 1, {0, 0, 0}, {0, 180'001, 0}) == 0);
  const std::string good = "$C,00007,+0807.000,+0000.000,+0960.000,+000.000,+090.000,+000.000*61\r";
  std::string bad = good;
  bad[14] = ',';  // the position's decimal point
  CHECK(parse_frame(reseal(bad)).error == ParseError::BadPose);
  CHECK(parse_frame(reseal("$C,00007,+0807.000,+0000.000,+0960.000,+000.000,+180.001,+000.000*00\r")).error ==
        ParseError::BadPose);
  CHECK(parse_frame(reseal("$C,00007,+0807.000,+0000.000,+0960.000,+000.000,+090.000;+000.000*00\r")).error ==
        ParseError::BadSeparator);
  CHECK(parse_frame("$C,00007,+0807.000*61\r").error == ParseError::WrongLength);
  CHECK(std::string(to_string(ParseError::BadPose)) ==
        "pose value is not +dddd.ddd mm / +ddd.ddd degrees within +-180.000");
}

TEST_CASE("v1.1 pose ↔ wire: R = Rz(RZ)·Ry(RY)·Rx(RX), hand-worked and round trip") {
  // RX = 90°: y → z, z → −y. Hand-worked matrix, no library rotation used.
  vf2::Pose p;
  p.p = vf2::Vec3(0.5, -0.25, 1.0);
  p.R << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  std::array<std::int32_t, 3> pos{}, rot{};
  REQUIRE(pose_to_wire(p, pos, rot));
  CHECK(pos == std::array<std::int32_t, 3>{500'000, -250'000, 1'000'000});
  CHECK(rot == std::array<std::int32_t, 3>{90'000, 0, 0});
  // RY = 30°, RZ = 90° (about the fixed axes, X first, then Y, then Z): column 0 of Rz(90°)·Ry(30°) is
  // Rz(90°)·(cos 30°, 0, −sin 30°) = (0, cos 30°, −sin 30°).
  const vf2::Pose q = wire_to_pose({0, 0, 0}, {0, 30'000, 90'000});
  CHECK(q.R(0, 0) == Approx(0.0).margin(1e-12));
  CHECK(q.R(1, 0) == Approx(std::cos(30.0 * vf2::kDegToRad)));
  CHECK(q.R(2, 0) == Approx(-0.5));
  for (const auto& angles : {std::array<std::int32_t, 3>{12'345, -67'890, 170'000},
                             std::array<std::int32_t, 3>{-179'999, 5'000, -90'000},
                             std::array<std::int32_t, 3>{0, 89'000, 45'000}}) {
    REQUIRE(pose_to_wire(wire_to_pose({1, 2, 3}, angles), pos, rot));
    CHECK(rot == angles);
    CHECK(pos == std::array<std::int32_t, 3>{1, 2, 3});
  }
  vf2::Pose nan_pose;
  nan_pose.p.x() = std::nan("");
  CHECK_FALSE(pose_to_wire(nan_pose, pos, rot));
}
