// MockFalcon at the byte level, driven through the host end of the in-memory wire without the
// driver: the bootloader's handshake and echo, line-rate checks, the reset pulse, the runtime
// packet answer, refused grip positions and the force it renders.
#include <catch2/catch.hpp>

#include <vector>

#include "vf2/hal/falcon_kinematics.hpp"
#include "vf2/hal/falcon_protocol.hpp"
#include "vf2/hal/ftdi_link.hpp"
#include "vf2/mocks/mock_falcon.hpp"

using namespace vf2;
using namespace vf2::hal;
using vf2::mocks::MockFalcon;
namespace fp = vf2::hal::falcon;

namespace {
std::vector<std::uint8_t> drain(FtdiMemoryLink& link) {
  std::vector<std::uint8_t> out;
  std::array<std::uint8_t, 64> buf{};
  for (;;) {
    const FtdiIoResult r = link.read(buf);
    REQUIRE(r.status == LinkStatus::Ok);
    if (r.bytes == 0) return out;
    out.insert(out.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(r.bytes));
  }
}
mocks::MockFalconConfig config_with(std::vector<std::uint8_t> fw, bool running) {
  mocks::MockFalconConfig c;
  c.firmware = std::move(fw);
  c.firmware_running = running;
  return c;
}
}  // namespace

TEST_CASE("MockFalcon bootloader: handshake at 9600, sync and per-byte echo at divisor 0x15", "[falcon][mock]") {
  FtdiWire wire;
  FtdiMemoryLink link(wire);
  REQUIRE(link.open() == LinkStatus::Ok);
  const std::vector<std::uint8_t> fw{0x10, 0x20, 0x30, 0x40, 0x50};
  MockFalcon mock(wire, config_with(fw, false));

  // At the wrong rate the request is garbage to the device.
  REQUIRE(link.set_baud_rate(19200) == LinkStatus::Ok);
  REQUIRE(link.write(fp::boot::kHandshakeRequest).bytes == 3);
  mock.step(0);
  REQUIRE(drain(link).empty());
  REQUIRE(mock.garbled_bytes() == 3);

  REQUIRE(link.set_baud_rate(9600) == LinkStatus::Ok);
  REQUIRE(link.write(fp::boot::kHandshakeRequest).bytes == 3);
  mock.step(0);
  REQUIRE(drain(link) == std::vector<std::uint8_t>(fp::boot::kHandshakeReply.begin(), fp::boot::kHandshakeReply.end()));
  REQUIRE(mock.phase() == MockFalcon::Phase::Handshaken);

  REQUIRE(link.set_baud_divisor(fp::boot::kLoadBaudDivisor) == LinkStatus::Ok);
  const std::uint8_t sync = fp::boot::kSyncByte;
  REQUIRE(link.write(std::span<const std::uint8_t>(&sync, 1)).bytes == 1);
  mock.step(0);
  REQUIRE(drain(link) == std::vector<std::uint8_t>{0x41});
  REQUIRE(mock.phase() == MockFalcon::Phase::Loading);

  REQUIRE(link.write(fw).bytes == fw.size());
  mock.step(0);
  REQUIRE(drain(link) == fw);  // every byte echoed
  REQUIRE(mock.phase() == MockFalcon::Phase::Running);
  REQUIRE(mock.uploads_completed() == 1);
}

TEST_CASE("MockFalcon runtime: one answer per packet at 1.456 Mbaud, a DTR pulse resets to the bootloader",
          "[falcon][mock]") {
  FtdiWire wire;
  FtdiMemoryLink link(wire);
  REQUIRE(link.open() == LinkStatus::Ok);
  MockFalcon mock(wire, config_with({1, 2, 3}, true));
  REQUIRE(link.set_baud_rate(fp::boot::kRuntimeBaud) == LinkStatus::Ok);
  fp::HostPacket cmd;
  cmd.motor = {1000, -2000, 3000};
  cmd.leds = fp::kLedBlue;
  const fp::PacketBytes bytes = fp::encode(cmd);
  // Two packets, split across writes.
  REQUIRE(link.write(std::span<const std::uint8_t>(bytes.data(), 5)).bytes == 5);
  mock.step(0);
  REQUIRE(drain(link).empty());
  REQUIRE(link.write(std::span<const std::uint8_t>(bytes.data() + 5, 11)).bytes == 11);
  REQUIRE(link.write(bytes).bytes == 16);
  mock.step(0);
  const auto reply = drain(link);
  REQUIRE(reply.size() == 32);
  fp::PacketBytes first{};
  std::copy(reply.begin(), reply.begin() + 16, first.begin());
  fp::DevicePacket d;
  REQUIRE(fp::decode(first, d) == fp::PacketError::Ok);
  REQUIRE(d.encoder == std::array<std::int16_t, 3>{0, 0, 0});  // counters start at zero where the arms are
  REQUIRE(d.homed == 0);
  REQUIRE(mock.motor_commands() == cmd.motor);
  REQUIRE(mock.leds() == fp::kLedBlue);
  REQUIRE(mock.host_packets() == 2);
  // A malformed host packet is counted, not answered.
  fp::PacketBytes bad = bytes;
  bad[14] = 0x42;
  REQUIRE(link.write(bad).bytes == 16);
  mock.step(0);
  REQUIRE(drain(link).empty());
  REQUIRE(mock.bad_host_packets() == 1);
  // The reset pulse.
  REQUIRE(link.set_dtr(true) == LinkStatus::Ok);
  mock.step(0);
  REQUIRE(mock.phase() == MockFalcon::Phase::Bootloader);
  REQUIRE(mock.cartesian_force() == Vec3::Zero());
}

TEST_CASE("MockFalcon grip: unreachable positions are refused, encoders follow the IK", "[falcon][mock]") {
  FtdiWire wire;
  MockFalcon mock(wire, config_with({1}, true));
  REQUIRE_FALSE(mock.set_grip_position(Vec3(0, 0, 0.5)));
  REQUIRE_FALSE(mock.set_grip_position(Vec3(std::nan(""), 0, 0)));
  REQUIRE(mock.grip_position() == Vec3::Zero());
  REQUIRE(mock.set_grip_position(Vec3(0.01, 0, 0)));
  // Relative counts = IK counts here − IK counts at power-up (the origin).
  Vec3 th0, th1;
  REQUIRE(fp::inverse_kinematics(fp::device_to_kinematic(Vec3::Zero()), th0) == fp::KinStatus::Ok);
  REQUIRE(fp::inverse_kinematics(fp::device_to_kinematic(Vec3(0.01, 0, 0)), th1) == fp::KinStatus::Ok);
  const auto enc = mock.reported_encoders();
  for (Eigen::Index i = 0; i < 3; ++i) {
    const double expect = std::round(fp::angle_to_encoder_exact(th1[i])) - std::round(fp::angle_to_encoder_exact(th0[i]));
    REQUIRE(enc[static_cast<std::size_t>(i)] == static_cast<std::int16_t>(expect));
  }
}

TEST_CASE("MockFalcon renders the commanded torques as the Cartesian force F = (∂θ/∂p)ᵀ τ", "[falcon][mock]") {
  FtdiWire wire;
  FtdiMemoryLink link(wire);
  REQUIRE(link.open() == LinkStatus::Ok);
  MockFalcon mock(wire, config_with({1}, true));
  REQUIRE(link.set_baud_rate(fp::boot::kRuntimeBaud) == LinkStatus::Ok);
  const Vec3 p(0.005, -0.01, 0.02);
  REQUIRE(mock.set_grip_position(p));
  const Vec3 f(1.0, -2.0, 5.0);
  Vec3 tau;
  REQUIRE(fp::force_to_joint_torque(fp::device_to_kinematic(p), f, tau) == fp::KinStatus::Ok);
  fp::HostPacket cmd;
  cmd.motor = fp::torque_to_motor_commands(tau);
  REQUIRE(link.write(fp::encode(cmd)).bytes == 16);
  mock.step(0);
  // Only the int16 rounding of the commands separates the two (1e-4 N·m per step).
  REQUIRE((mock.cartesian_force() - f).norm() < 0.01);
}
