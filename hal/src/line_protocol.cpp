// vf2 line protocol v1.1 codec. Fixed layouts: every field sits at a known offset, so parsing is a
// sequence of position checks with no allocation and no library number parsing.
#include "vf2/hal/line_protocol.hpp"

#include <algorithm>
#include <cmath>

namespace vf2::hal::line {
namespace {

constexpr std::uint8_t kStart = '$';
constexpr std::uint8_t kStar = '*';
constexpr std::uint8_t kCR = '\r';
constexpr char kHex[] = "0123456789ABCDEF";

// Layout offsets shared by all frames: "$T,sssss" occupies bytes 0–7.
constexpr std::size_t kSeqOffset = 3;
constexpr std::size_t kSeqDigits = 5;
constexpr std::size_t kFirstFieldOffset = kSeqOffset + kSeqDigits;  // the ',' after the sequence (or '*')
constexpr std::size_t kJointChars = 8;                              // ±ddd.ddd

bool is_digit(std::uint8_t c) { return c >= '0' && c <= '9'; }
int hex_value(std::uint8_t c) {  // upper-case only: the protocol is strict
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool parse_decimal(std::span<const std::uint8_t> s, std::uint32_t& out) {
  std::uint32_t v = 0;
  for (std::uint8_t c : s) {
    if (!is_digit(c)) return false;
    v = v * 10 + static_cast<std::uint32_t>(c - '0');
  }
  out = v;
  return true;
}

bool parse_hex(std::span<const std::uint8_t> s, std::uint32_t& out) {
  std::uint32_t v = 0;
  for (std::uint8_t c : s) {
    const int h = hex_value(c);
    if (h < 0) return false;
    v = (v << 4) | static_cast<std::uint32_t>(h);
  }
  out = v;
  return true;
}

// Sign, `whole` digits, '.', 3 digits → thousandths (±ddd.ddd degrees → millidegrees; ±dddd.ddd mm → µm).
bool parse_fixed3(std::span<const std::uint8_t> s, std::size_t whole_digits, std::int32_t& out) {
  if (s.size() != whole_digits + 5) return false;
  if (s[0] != '+' && s[0] != '-') return false;
  if (s[1 + whole_digits] != '.') return false;
  std::uint32_t whole = 0;
  std::uint32_t frac = 0;
  if (!parse_decimal(s.subspan(1, whole_digits), whole) || !parse_decimal(s.subspan(2 + whole_digits, 3), frac))
    return false;
  const auto magnitude = static_cast<std::int32_t>(whole * 1000 + frac);
  out = s[0] == '-' ? -magnitude : magnitude;
  return true;
}
bool parse_joint(std::span<const std::uint8_t> s, std::int32_t& out) { return parse_fixed3(s, 3, out); }

constexpr std::size_t kPositionChars = 9;  // ±dddd.ddd, a $C position in mm
bool parse_position(std::span<const std::uint8_t> s, std::int32_t& out) { return parse_fixed3(s, 4, out); }

class Writer {
 public:
  explicit Writer(std::span<std::uint8_t> out) : out_(out) {}
  void put(std::uint8_t c) {
    if (pos_ < out_.size()) out_[pos_] = c;
    ++pos_;
  }
  void put(char c) { put(static_cast<std::uint8_t>(c)); }
  void decimal(std::uint32_t v, std::size_t digits) {
    for (std::size_t i = digits; i-- > 0;) {
      std::uint32_t d = v;
      for (std::size_t k = 0; k < i; ++k) d /= 10;
      put(static_cast<char>('0' + d % 10));
    }
  }
  void hex(std::uint32_t v, std::size_t digits) {
    for (std::size_t i = digits; i-- > 0;) put(kHex[(v >> (4 * i)) & 0xF]);
  }
  // Thousandths as sign, `whole` digits, '.', 3 digits.
  void fixed3(std::int32_t thousandths, std::size_t whole) {
    put(thousandths < 0 ? '-' : '+');
    const auto mag = static_cast<std::uint32_t>(thousandths < 0 ? -static_cast<std::int64_t>(thousandths) : thousandths);
    decimal(mag / 1000, whole);
    put('.');
    decimal(mag % 1000, 3);
  }
  void joint(std::int32_t mdeg) { fixed3(mdeg, 3); }
  void position(std::int32_t um) { fixed3(um, 4); }
  void header(FrameType t, std::uint32_t seq) {
    put(kStart);
    put(type_letter(t));
    put(',');
    decimal(seq, kSeqDigits);
  }
  // Appends "*HH\r" and returns the size, or 0 if the buffer was too small.
  std::size_t finish() {
    if (pos_ + 4 > out_.size()) return 0;
    const std::uint8_t cs = xor_checksum(out_.subspan(1, pos_ - 1));
    put(kStar);
    hex(cs, 2);
    put(kCR);
    return pos_;
  }

 private:
  std::span<std::uint8_t> out_;
  std::size_t pos_ = 0;
};

bool joints_sendable(const JointsMilliDeg& q) {
  for (std::int32_t v : q)
    if (v > kMaxAbsJointMilliDeg || v < -kMaxAbsJointMilliDeg) return false;
  return true;
}


}  // namespace

const char* to_string(ParseError e) {
  switch (e) {
    case ParseError::Ok: return "ok";
    case ParseError::Empty: return "empty line";
    case ParseError::MissingStart: return "frame does not start with '$'";
    case ParseError::MissingCR: return "frame not terminated by CR";
    case ParseError::NonAscii: return "non-printable or non-ASCII byte in frame";
    case ParseError::UnknownType: return "unknown frame type";
    case ParseError::WrongLength: return "wrong length for the frame type";
    case ParseError::MissingChecksum: return "no '*' before the checksum";
    case ParseError::BadChecksumDigits: return "checksum is not two upper-case hex digits";
    case ParseError::BadChecksum: return "checksum mismatch";
    case ParseError::BadSeparator: return "missing ',' between fields";
    case ParseError::BadSequence: return "sequence number is not 5 decimal digits";
    case ParseError::BadJoint: return "joint value is not +ddd.ddd";
    case ParseError::JointOutOfRange: return "joint value beyond +-360.000 degrees";
    case ParseError::BadSpeed: return "speed override is not 3 digits in 001-100";
    case ParseError::BadFlags: return "status flags are not 4 upper-case hex digits";
    case ParseError::BadCode: return "error code is not 8 upper-case hex digits";
    case ParseError::BadPose: return "pose value is not +dddd.ddd mm / +ddd.ddd degrees within +-180.000";
  }
  return "unknown parse error";
}

std::uint8_t xor_checksum(std::span<const std::uint8_t> bytes) {
  std::uint8_t cs = 0;
  for (std::uint8_t b : bytes) cs = static_cast<std::uint8_t>(cs ^ b);
  return cs;
}

ParseResult parse_frame(std::string_view line) {
  return parse_frame(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(line.data()), line.size()));
}

ParseResult parse_frame(std::span<const std::uint8_t> s) {
  ParseResult r;
  const std::size_t n = s.size();
  if (n == 0) { r.error = ParseError::Empty; return r; }
  if (s[0] != kStart) { r.error = ParseError::MissingStart; return r; }
  if (s[n - 1] != kCR) { r.error = ParseError::MissingCR; return r; }
  for (std::size_t i = 0; i + 1 < n; ++i)
    if (s[i] < 0x20 || s[i] > 0x7E) { r.error = ParseError::NonAscii; return r; }
  if (n < 2) { r.error = ParseError::UnknownType; return r; }

  Frame& f = r.frame;
  switch (s[1]) {
    case 'J': f.type = FrameType::Joint; break;
    case 'Q': f.type = FrameType::Query; break;
    case 'H': f.type = FrameType::Hold; break;
    case 'V': f.type = FrameType::Speed; break;
    case 'S': f.type = FrameType::State; break;
    case 'E': f.type = FrameType::Error; break;
    case 'A': f.type = FrameType::Ack; break;
    case 'P': f.type = FrameType::PoseRequest; break;
    case 'C': f.type = FrameType::Pose; break;
    default: r.error = ParseError::UnknownType; return r;
  }
  if (n != frame_bytes(f.type)) { r.error = ParseError::WrongLength; return r; }

  // Checksum: "*HH" just before the CR, over bytes 1 .. n-5.
  const std::size_t star = n - 4;
  if (s[star] != kStar) { r.error = ParseError::MissingChecksum; return r; }
  std::uint32_t sent_cs = 0;
  if (!parse_hex(s.subspan(star + 1, 2), sent_cs)) { r.error = ParseError::BadChecksumDigits; return r; }
  if (xor_checksum(s.subspan(1, star - 1)) != sent_cs) { r.error = ParseError::BadChecksum; return r; }

  if (s[2] != ',') { r.error = ParseError::BadSeparator; return r; }
  if (!parse_decimal(s.subspan(kSeqOffset, kSeqDigits), f.seq)) { r.error = ParseError::BadSequence; return r; }

  std::size_t pos = kFirstFieldOffset;
  auto expect_comma = [&]() {
    if (s[pos] != ',') return false;
    ++pos;
    return true;
  };

  if (f.type == FrameType::Joint || f.type == FrameType::State) {
    for (std::size_t j = 0; j < kArmJoints; ++j) {
      if (!expect_comma()) { r.error = ParseError::BadSeparator; return r; }
      if (!parse_joint(s.subspan(pos, kJointChars), f.joints_mdeg[j])) { r.error = ParseError::BadJoint; return r; }
      if (f.joints_mdeg[j] > kMaxAbsJointMilliDeg || f.joints_mdeg[j] < -kMaxAbsJointMilliDeg) {
        r.error = ParseError::JointOutOfRange;
        return r;
      }
      pos += kJointChars;
    }
  }
  if (f.type == FrameType::State) {
    if (!expect_comma()) { r.error = ParseError::BadSeparator; return r; }
    std::uint32_t flags = 0;
    if (!parse_hex(s.subspan(pos, 4), flags)) { r.error = ParseError::BadFlags; return r; }
    f.flags = static_cast<std::uint16_t>(flags);
    pos += 4;
  }
  if (f.type == FrameType::Speed) {
    if (!expect_comma()) { r.error = ParseError::BadSeparator; return r; }
    std::uint32_t pct = 0;
    if (!parse_decimal(s.subspan(pos, 3), pct) || pct < kMinSpeedPercent || pct > kMaxSpeedPercent) {
      r.error = ParseError::BadSpeed;
      return r;
    }
    f.speed_percent = static_cast<int>(pct);
    pos += 3;
  }
  if (f.type == FrameType::Error) {
    if (!expect_comma()) { r.error = ParseError::BadSeparator; return r; }
    if (!parse_hex(s.subspan(pos, 8), f.code)) { r.error = ParseError::BadCode; return r; }
    pos += 8;
  }
  if (f.type == FrameType::Pose) {
    for (std::size_t i = 0; i < 3; ++i) {
      if (!expect_comma()) { r.error = ParseError::BadSeparator; return r; }
      if (!parse_position(s.subspan(pos, kPositionChars), f.position_um[i])) { r.error = ParseError::BadPose; return r; }
      pos += kPositionChars;
    }
    for (std::size_t i = 0; i < 3; ++i) {
      if (!expect_comma()) { r.error = ParseError::BadSeparator; return r; }
      if (!parse_joint(s.subspan(pos, kJointChars), f.rotation_mdeg[i]) ||
          f.rotation_mdeg[i] > kMaxAbsRotationMilliDeg || f.rotation_mdeg[i] < -kMaxAbsRotationMilliDeg) {
        r.error = ParseError::BadPose;
        return r;
      }
      pos += kJointChars;
    }
  }
  // With fixed lengths the fields must end exactly at the '*'; anything else is a misplaced separator.
  if (pos != star) { r.error = ParseError::BadSeparator; return r; }
  r.error = ParseError::Ok;
  return r;
}

bool degrees_to_mdeg(double deg, std::int32_t& out) {
  if (!std::isfinite(deg)) return false;
  const double mdeg = std::round(deg * 1000.0);  // round half away from zero
  if (mdeg > kMaxAbsJointMilliDeg || mdeg < -kMaxAbsJointMilliDeg) return false;
  out = static_cast<std::int32_t>(mdeg);
  return true;
}

std::size_t format_joint(std::span<std::uint8_t> out, std::uint32_t seq, const JointsMilliDeg& q) {
  if (seq > kMaxSequence || !joints_sendable(q) || out.size() < kJointFrameBytes) return 0;
  Writer w(out);
  w.header(FrameType::Joint, seq);
  for (std::int32_t v : q) { w.put(','); w.joint(v); }
  return w.finish();
}

namespace {
std::size_t format_seq_only(std::span<std::uint8_t> out, FrameType t, std::uint32_t seq) {
  if (seq > kMaxSequence || out.size() < frame_bytes(t)) return 0;
  Writer w(out);
  w.header(t, seq);
  return w.finish();
}
}  // namespace

std::size_t format_query(std::span<std::uint8_t> out, std::uint32_t seq) {
  return format_seq_only(out, FrameType::Query, seq);
}
std::size_t format_hold(std::span<std::uint8_t> out, std::uint32_t seq) {
  return format_seq_only(out, FrameType::Hold, seq);
}
std::size_t format_ack(std::span<std::uint8_t> out, std::uint32_t seq) {
  return format_seq_only(out, FrameType::Ack, seq);
}

std::size_t format_pose_request(std::span<std::uint8_t> out, std::uint32_t seq) {
  return format_seq_only(out, FrameType::PoseRequest, seq);
}

std::size_t format_pose(std::span<std::uint8_t> out, std::uint32_t seq, const std::array<std::int32_t, 3>& position_um,
                        const std::array<std::int32_t, 3>& rotation_mdeg) {
  if (seq > kMaxSequence || out.size() < kPoseFrameBytes) return 0;
  for (std::int32_t v : position_um)
    if (v > kMaxAbsPositionMicron || v < -kMaxAbsPositionMicron) return 0;
  for (std::int32_t v : rotation_mdeg)
    if (v > kMaxAbsRotationMilliDeg || v < -kMaxAbsRotationMilliDeg) return 0;
  Writer w(out);
  w.header(FrameType::Pose, seq);
  for (std::int32_t v : position_um) { w.put(','); w.position(v); }
  for (std::int32_t v : rotation_mdeg) { w.put(','); w.joint(v); }
  return w.finish();
}

bool pose_to_wire(const Pose& pose, std::array<std::int32_t, 3>& position_um, std::array<std::int32_t, 3>& rotation_mdeg) {
  if (!pose.p.allFinite() || !pose.R.allFinite()) return false;
  std::array<std::int32_t, 3> p{};
  for (int i = 0; i < 3; ++i) {
    const double um = std::round(pose.p[i] * 1e6);
    if (um > kMaxAbsPositionMicron || um < -kMaxAbsPositionMicron) return false;
    p[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(um);
  }
  // R = Rz(c)·Ry(b)·Rx(a): R20 = −sin b, R21 = cos b sin a, R22 = cos b cos a, R10 = sin c cos b, R00 = cos c cos b.
  const Mat3& R = pose.R;
  const double b = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  double a = 0.0;
  double c = 0.0;
  if (std::abs(R(2, 0)) < 1.0 - 1e-12) {
    a = std::atan2(R(2, 1), R(2, 2));
    c = std::atan2(R(1, 0), R(0, 0));
  } else {  // gimbal lock: only a ∓ c is defined; put a = 0
    c = std::atan2(-R(0, 1), R(1, 1));
  }
  std::array<std::int32_t, 3> r{};
  const std::array<double, 3> angles{a, b, c};
  for (std::size_t i = 0; i < 3; ++i) {
    double mdeg = std::round(angles[i] / kDegToRad * 1000.0);
    if (mdeg < -kMaxAbsRotationMilliDeg) mdeg += 360'000.0;  // −180.000° and +180.000° are one angle
    if (mdeg > kMaxAbsRotationMilliDeg) mdeg -= 360'000.0;
    r[i] = static_cast<std::int32_t>(mdeg);
  }
  position_um = p;
  rotation_mdeg = r;
  return true;
}

Pose wire_to_pose(const std::array<std::int32_t, 3>& position_um, const std::array<std::int32_t, 3>& rotation_mdeg) {
  Pose out;
  for (std::size_t i = 0; i < 3; ++i) out.p[static_cast<Eigen::Index>(i)] = static_cast<double>(position_um[i]) * 1e-6;
  const double a = static_cast<double>(rotation_mdeg[0]) * 1e-3 * kDegToRad;
  const double b = static_cast<double>(rotation_mdeg[1]) * 1e-3 * kDegToRad;
  const double c = static_cast<double>(rotation_mdeg[2]) * 1e-3 * kDegToRad;
  out.R = (Eigen::AngleAxisd(c, Vec3::UnitZ()) * Eigen::AngleAxisd(b, Vec3::UnitY()) * Eigen::AngleAxisd(a, Vec3::UnitX()))
              .toRotationMatrix();
  return out;
}

std::size_t format_speed(std::span<std::uint8_t> out, std::uint32_t seq, int percent) {
  if (seq > kMaxSequence || percent < kMinSpeedPercent || percent > kMaxSpeedPercent ||
      out.size() < kSpeedFrameBytes)
    return 0;
  Writer w(out);
  w.header(FrameType::Speed, seq);
  w.put(',');
  w.decimal(static_cast<std::uint32_t>(percent), 3);
  return w.finish();
}

std::size_t format_state(std::span<std::uint8_t> out, std::uint32_t seq, const JointsMilliDeg& q,
                         std::uint16_t flags) {
  if (seq > kMaxSequence || !joints_sendable(q) || out.size() < kStateFrameBytes) return 0;
  Writer w(out);
  w.header(FrameType::State, seq);
  for (std::int32_t v : q) { w.put(','); w.joint(v); }
  w.put(',');
  w.hex(flags, 4);
  return w.finish();
}

std::size_t format_error(std::span<std::uint8_t> out, std::uint32_t seq, std::uint32_t code) {
  if (seq > kMaxSequence || out.size() < kErrorFrameBytes) return 0;
  Writer w(out);
  w.header(FrameType::Error, seq);
  w.put(',');
  w.hex(code, 8);
  return w.finish();
}

std::size_t format_frame(std::span<std::uint8_t> out, const Frame& f) {
  switch (f.type) {
    case FrameType::Joint: return format_joint(out, f.seq, f.joints_mdeg);
    case FrameType::Query: return format_query(out, f.seq);
    case FrameType::Hold: return format_hold(out, f.seq);
    case FrameType::Speed: return format_speed(out, f.seq, f.speed_percent);
    case FrameType::State: return format_state(out, f.seq, f.joints_mdeg, f.flags);
    case FrameType::Error: return format_error(out, f.seq, f.code);
    case FrameType::Ack: return format_ack(out, f.seq);
    case FrameType::PoseRequest: return format_pose_request(out, f.seq);
    case FrameType::Pose: return format_pose(out, f.seq, f.position_um, f.rotation_mdeg);
  }
  return 0;
}

bool LineAssembler::push(std::uint8_t byte) {
  if (complete_) {  // the previous line was handed out; start afresh
    len_ = 0;
    in_line_ = false;
    complete_ = false;
  }
  if (byte == kStart) {
    if (in_line_) ++dropped_lines_;  // a new '$' inside a line: the earlier one was truncated
    in_line_ = true;
    len_ = 0;
    buf_[len_++] = byte;
    return false;
  }
  if (!in_line_) {
    ++garbage_bytes_;
    return false;
  }
  if (len_ >= buf_.size()) {  // overlong: cannot be a frame
    ++dropped_lines_;
    garbage_bytes_ += len_ + 1;
    len_ = 0;
    in_line_ = false;
    return false;
  }
  buf_[len_++] = byte;
  if (byte == kCR) {
    complete_ = true;
    return true;
  }
  return false;
}

}  // namespace vf2::hal::line
