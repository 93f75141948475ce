// The 6-DOF stylus protocol (hal/mocks/STYLUS_PROTOCOL.md) and StylusDevice against MockStylus.
#include <catch2/catch.hpp>

#include "vf2/drivers/stylus/stylus_device.hpp"
#include "vf2/hal/byte_stream.hpp"
#include "vf2/mocks/mock_stylus.hpp"

using namespace vf2;
namespace st = vf2::hal::stylus;

TEST_CASE("stylus protocol: a state frame round-trips to the wire resolution, a flipped byte is refused", "[stylus]") {
  st::StylusState s;
  s.seq = 7;
  s.buttons = 0x5;
  s.position_m = Vec3(0.0123456, -0.05, 0.001);
  s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  auto f = st::encode_state(s);
  CHECK(f[0] == 0xA5);
  CHECK(f[1] == 0x36);
  CHECK(f[2] == 7);
  CHECK(f[3] == 0x5);
  // x = 12346 µm = 0x0000303A little-endian
  CHECK(f[4] == 0x3A);
  CHECK(f[5] == 0x30);
  const auto d = st::decode_state(f);
  REQUIRE(d.has_value());
  CHECK((d->position_m - s.position_m).cwiseAbs().maxCoeff() <= 0.5e-6);
  CHECK(d->orientation.angularDistance(s.orientation) < 2e-4);
  f[10] ^= 0x01;
  CHECK_FALSE(st::decode_state(f).has_value());
}

TEST_CASE("stylus protocol: force frame in mN, saturated at the int16 range", "[stylus]") {
  const auto f = st::encode_force(3, Vec3(1.5, -40.0, 0.0004));
  const auto d = st::decode_force(f);
  REQUIRE(d.has_value());
  CHECK(d->x() == Approx(1.5));
  CHECK(d->y() == Approx(-32.767));
  CHECK(d->z() == 0.0);
}

TEST_CASE("StylusDevice: reads the mock's pose and buttons, its forces reach the mock clamped, silence is DeviceLost",
          "[stylus]") {
  hal::MemoryBytePipe pipe;
  REQUIRE(pipe.device().open() == hal::StreamError::Ok);
  mocks::MockStylus mock(pipe.device(), {});
  drivers::stylus::StylusDevice dev(pipe.host());
  CHECK(dev.capabilities().has_orientation);
  CHECK_FALSE(dev.capabilities().needs_homing);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.5, Vec3::UnitY()));
  mock.set_pose(Vec3(0.01, 0.02, -0.01), q);
  mock.set_buttons(0x1);
  hal::Nanoseconds now = 0;
  REQUIRE(dev.configure(now) == hal::HapticResult::Ok);
  REQUIRE(dev.activate(now) == hal::HapticResult::Ok);
  hal::HapticSample s;
  for (int i = 0; i < 5; ++i) {
    now += hal::kNsPerMs;
    mock.step(now);
    REQUIRE(dev.read(now, s) == hal::HapticResult::Ok);
    REQUIRE(dev.write(now, hal::HapticCommand{Vec3(1.0, -5.0, 0.0), Vec3::Zero()}) == hal::HapticResult::Ok);
  }
  CHECK(s.fresh);
  CHECK(s.homed);
  CHECK(s.buttons == 0x1);
  CHECK((s.position_m - Vec3(0.01, 0.02, -0.01)).norm() < 1e-6);
  CHECK(s.orientation.angularDistance(q) < 2e-4);
  mock.step(now + 1);
  CHECK(mock.force().x() == Approx(1.0));
  CHECK(mock.force().y() == Approx(-3.3));  // the driver's clamp to the capacity
  CHECK(mock.bad_frames() == 0);

  mock.set_silent(true);
  hal::HapticResult r = hal::HapticResult::Ok;
  for (int i = 0; i < 60 && r == hal::HapticResult::Ok; ++i) {
    now += hal::kNsPerMs;
    mock.step(now);
    r = dev.read(now, s);
  }
  CHECK(r == hal::HapticResult::DeviceLost);
  CHECK(dev.state() == hal::HapticState::Fault);
  CHECK(std::string(dev.last_error()) == "stylus: no valid state frame within the lost timeout");
}
