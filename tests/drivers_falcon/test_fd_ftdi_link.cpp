// FdFtdiLink: the Falcon's FTDI stream over an inherited socketpair descriptor (`[falcon] device = "fd:N"`,
// `vf2hil mock-falcon --fd N`). The real driver (FalconDevice, FirmwareLoader) on one end; on the other the
// device side as vf2hil mock-falcon runs it — each datagram decoded and replayed on the host end of an
// in-memory FtdiWire with MockFalcon behind it — stepped here in one thread on simulated time.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <string>

#include "falcon_rig.hpp"
#include "vf2/drivers/falcon/falcon_device.hpp"
#include "vf2/drivers/falcon/fd_ftdi_link.hpp"

namespace {

using falcon_test::kMs;
using falcon_test::kUs;
using vf2::drivers::falcon::FdFtdiKind;
using vf2::drivers::falcon::FdFtdiLink;
using vf2::drivers::falcon::FdFtdiMessage;
using vf2::hal::HapticResult;
using vf2::hal::LinkStatus;
using vf2::hal::Nanoseconds;

struct Pair {
  int host = -1, device = -1;
  Pair() {
    int fds[2];
    REQUIRE(::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds) == 0);
    host = fds[0];
    device = fds[1];
  }
  ~Pair() {
    if (device >= 0) ::close(device);
  }
};

// The device side of the descriptor, as `vf2hil mock-falcon` runs it. `drop` = a message kind NOT replayed
// (the negative control: the controls must arrive, in order, for the upload to work).
struct DeviceSide {
  int fd;
  vf2::hal::FtdiWire wire;
  vf2::mocks::MockFalcon mock;
  vf2::hal::FtdiMemoryLink chip{wire};
  int drop = -1;
  std::size_t refused = 0;
  DeviceSide(int f, const std::vector<std::uint8_t>& image, bool running)
      : fd(f), mock(wire, falcon_test::Rig::mock_config(image, running)) {
    REQUIRE(chip.open() == LinkStatus::Ok);
  }
  void step(Nanoseconds now) {
    std::array<std::uint8_t, vf2::drivers::falcon::kFdFtdiMaxMessage> buf{};
    for (int i = 0; i < 10000; ++i) {
      const ssize_t got = ::recv(fd, buf.data(), buf.size(), MSG_DONTWAIT);
      if (got <= 0) break;
      FdFtdiMessage m;
      const char* why = "";
      if (!vf2::drivers::falcon::decode_fd_ftdi(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(got)), m, why)) {
        ++refused;
        continue;
      }
      if (static_cast<int>(m.kind) == drop) continue;
      vf2::drivers::falcon::replay_fd_ftdi(m, chip);
    }
    mock.step(now);
    for (int i = 0; i < 8; ++i) {
      const auto r = chip.read(std::span<std::uint8_t>(buf.data() + 1, vf2::drivers::falcon::kFdFtdiMaxData));
      if (r.bytes == 0) break;
      buf[0] = static_cast<std::uint8_t>(FdFtdiKind::Data);
      REQUIRE(::send(fd, buf.data(), r.bytes + 1, MSG_NOSIGNAL) == static_cast<ssize_t>(r.bytes + 1));
    }
  }
};

HapticResult configure(vf2::drivers::falcon::FalconDevice& dev, DeviceSide& side, Nanoseconds& now) {
  HapticResult r = HapticResult::Pending;
  for (const Nanoseconds end = now + 20'000 * kMs; now < end && r == HapticResult::Pending; now += 100 * kUs) {
    r = dev.configure(now);
    side.step(now);
  }
  return r;
}

}  // namespace

TEST_CASE("fd FTDI messages: each kind round-trips, malformed datagrams are refused with the reason",
          "[falcon][fdlink]") {
  std::array<std::uint8_t, 8> b{};
  FdFtdiMessage m;
  const char* why = "";
  REQUIRE(vf2::drivers::falcon::encode_fd_ftdi_control(FdFtdiKind::Baud, 1'456'312, b) == 5);
  REQUIRE(vf2::drivers::falcon::decode_fd_ftdi(std::span<const std::uint8_t>(b.data(), 5), m, why));
  CHECK(m.kind == FdFtdiKind::Baud);
  CHECK(m.value == 1'456'312U);
  REQUIRE(vf2::drivers::falcon::encode_fd_ftdi_control(FdFtdiKind::Divisor, 0x15, b) == 3);
  REQUIRE(vf2::drivers::falcon::decode_fd_ftdi(std::span<const std::uint8_t>(b.data(), 3), m, why));
  CHECK(m.value == 0x15U);
  REQUIRE(vf2::drivers::falcon::encode_fd_ftdi_control(FdFtdiKind::Line8N1, 0, b) == 1);
  REQUIRE(vf2::drivers::falcon::encode_fd_ftdi_control(FdFtdiKind::Dtr, 1, b) == 2);
  REQUIRE(vf2::drivers::falcon::decode_fd_ftdi(std::span<const std::uint8_t>(b.data(), 2), m, why));
  CHECK((m.kind == FdFtdiKind::Dtr && m.value == 1U));
  const std::array<std::uint8_t, 3> data{'D', 0x3C, 0x41};
  REQUIRE(vf2::drivers::falcon::decode_fd_ftdi(data, m, why));
  CHECK((m.kind == FdFtdiKind::Data && m.data.size() == 2 && m.data[0] == 0x3C));

  const std::array<std::uint8_t, 1> empty_data{'D'};
  CHECK_FALSE(vf2::drivers::falcon::decode_fd_ftdi(empty_data, m, why));
  const std::array<std::uint8_t, 3> short_baud{'B', 1, 2};
  CHECK_FALSE(vf2::drivers::falcon::decode_fd_ftdi(short_baud, m, why));
  CHECK(std::string(why) == "control message of the wrong size");
  const std::array<std::uint8_t, 2> unknown{'Z', 0};
  CHECK_FALSE(vf2::drivers::falcon::decode_fd_ftdi(unknown, m, why));
  CHECK(std::string(why) == "unknown message kind");
}

TEST_CASE("FalconDevice over an fd link: the firmware upload, homing and runtime packets reach the mock",
          "[falcon][fdlink]") {
  Pair pair;
  falcon_test::Rig ref;  // its image file and configuration (its own in-memory mock is not used)
  DeviceSide side(pair.device, ref.image, false);
  FdFtdiLink link(pair.host);
  vf2::drivers::falcon::FalconDevice dev(link, ref.cfg);
  Nanoseconds now = 0;
  REQUIRE(configure(dev, side, now) == HapticResult::Ok);
  CHECK(dev.firmware_uploaded());
  CHECK(side.mock.uploads_completed() == 1);
  CHECK(side.mock.phase() == vf2::mocks::MockFalcon::Phase::Running);
  REQUIRE(dev.activate(now) == HapticResult::Ok);
  // Homing: the grip out past the index marks and back, one 1 kHz tick each step.
  vf2::hal::HapticSample s;
  for (int k = 0; k <= 80; ++k) {
    const double f = k <= 40 ? k / 40.0 : (80 - k) / 40.0;
    REQUIRE(side.mock.set_grip_position(vf2::Vec3(0, 0, 0.036 * f)));
    REQUIRE(dev.read(now, s) == HapticResult::Ok);
    REQUIRE(dev.write(now, vf2::hal::HapticCommand{}) == HapticResult::Ok);
    side.step(now);
    now += kMs;
  }
  const vf2::Vec3 p(0.010, -0.005, 0.012);
  REQUIRE(side.mock.set_grip_position(p));
  for (int k = 0; k < 5; ++k) {
    REQUIRE(dev.read(now, s) == HapticResult::Ok);
    REQUIRE(dev.write(now, vf2::hal::HapticCommand{}) == HapticResult::Ok);
    side.step(now);
    now += kMs;
  }
  CHECK(side.mock.homed_mask() == vf2::hal::falcon::kAllMotorsHomed);
  CHECK(s.homed);
  CHECK((s.position_m - p).cwiseAbs().maxCoeff() < 0.0635e-3);  // the encoder resolution (README)
  CHECK(side.mock.host_packets() > 80);
  CHECK(side.mock.bad_host_packets() == 0);
  CHECK(side.refused == 0);
}

TEST_CASE("Negative control: without the baud-rate messages the upload fails, named by its stage", "[falcon][fdlink]") {
  Pair pair;
  falcon_test::Rig ref;
  DeviceSide side(pair.device, ref.image, false);
  side.drop = static_cast<int>(FdFtdiKind::Baud);  // the mock's chip stays at 9600 baud
  FdFtdiLink link(pair.host);
  vf2::drivers::falcon::FalconDevice dev(link, ref.cfg);
  Nanoseconds now = 0;
  CHECK(configure(dev, side, now) != HapticResult::Ok);
  CHECK_FALSE(dev.firmware_uploaded());
  // The upload itself runs at the raw divisor (still replayed); the runtime rate after it is never set on the
  // mock's chip, so the new firmware's answer is never heard: the stage is named.
  INFO(dev.last_error());
  CHECK_THAT(dev.last_error(), Catch::Contains("after the upload"));
}

TEST_CASE("fd link: the peer closing is Disconnected at once, open() says why, a non-socket is refused",
          "[falcon][fdlink]") {
  Pair pair;
  FdFtdiLink link(pair.host);
  REQUIRE(link.open() == LinkStatus::Ok);
  std::array<std::uint8_t, 16> buf{};
  CHECK(link.read(buf).status == LinkStatus::Ok);
  CHECK(link.read(buf).bytes == 0);
  ::close(pair.device);
  pair.device = -1;
  CHECK(link.read(buf).status == LinkStatus::Disconnected);
  link.close();
  CHECK(link.open() == LinkStatus::Disconnected);
  CHECK_THAT(link.last_error(), Catch::Contains("has closed it"));

  int p[2];
  REQUIRE(::pipe(p) == 0);
  std::string why;
  CHECK_FALSE(vf2::drivers::falcon::check_inherited_seqpacket(p[0], why));
  CHECK_THAT(why, Catch::Contains("is not an AF_UNIX SOCK_SEQPACKET socket"));
  ::close(p[0]);
  ::close(p[1]);
  CHECK_FALSE(vf2::drivers::falcon::check_inherited_seqpacket(p[0], why));
  CHECK_THAT(why, Catch::Contains("is not open"));
}

TEST_CASE("fd link: close() keeps the descriptor, so the driver's close/open cycle finds the device again",
          "[falcon][fdlink]") {
  Pair pair;
  FdFtdiLink link(pair.host);
  REQUIRE(link.open() == LinkStatus::Ok);
  link.close();
  CHECK_FALSE(link.is_open());
  CHECK(link.write(std::array<std::uint8_t, 1>{0x41}).status == LinkStatus::NotOpen);
  REQUIRE(link.open() == LinkStatus::Ok);
  CHECK(link.write(std::array<std::uint8_t, 1>{0x41}).bytes == 1);
  std::array<std::uint8_t, 8> got{};
  CHECK(::recv(pair.device, got.data(), got.size(), 0) == 2);
  CHECK((got[0] == 'D' && got[1] == 0x41));
}
