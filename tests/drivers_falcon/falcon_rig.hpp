#pragma once
// Test rig: FalconDevice (the real driver) ↔ FtdiMemoryLink ↔ FtdiWire ↔ MockFalcon, stepped on
// simulated time. The firmware image is generated here (random bytes): the real one is not ours.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "vf2/config/falcon_config.hpp"
#include "vf2/drivers/falcon/falcon_device.hpp"
#include "vf2/hal/ftdi_link.hpp"
#include "vf2/mocks/mock_falcon.hpp"

namespace falcon_test {

using vf2::hal::Nanoseconds;
inline constexpr Nanoseconds kUs = 1000;
inline constexpr Nanoseconds kMs = 1'000'000;

inline std::vector<std::uint8_t> random_image(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::uint8_t> v(n);
  for (auto& b : v) b = static_cast<std::uint8_t>(byte(rng));
  return v;
}

// A file the test owns, removed at the end.
struct TempFile {
  std::string path;
  explicit TempFile(const std::vector<std::uint8_t>& bytes, const std::string& tag) {
    path = (std::filesystem::temp_directory_path() /
            ("vf2_falcon_fw_" + tag + "_" + std::to_string(std::random_device{}()) + ".bin"))
               .string();
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  ~TempFile() { std::remove(path.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
};

struct Rig {
  std::vector<std::uint8_t> image;
  TempFile file;
  vf2::hal::FtdiWire wire;
  vf2::hal::FtdiMemoryLink link{wire};
  vf2::mocks::MockFalcon mock;
  vf2::config::FalconConfig cfg;
  std::unique_ptr<vf2::drivers::falcon::FalconDevice> dev;
  Nanoseconds now = 0;

  static vf2::mocks::MockFalconConfig mock_config(const std::vector<std::uint8_t>& img, bool running) {
    vf2::mocks::MockFalconConfig m;
    m.firmware = img;
    m.firmware_running = running;
    return m;
  }
  static vf2::config::FalconConfig falcon_config(const std::string& path) {
    vf2::config::FalconConfig c;
    c.firmware_path = path;
    return c;
  }

  explicit Rig(bool firmware_running = false, std::size_t image_bytes = 1500, bool configure_path = true)
      : image(random_image(image_bytes, 1234)),
        file(image, "rig"),
        mock(wire, mock_config(image, firmware_running)),
        cfg(falcon_config(configure_path ? file.path : "")),
        dev(std::make_unique<vf2::drivers::falcon::FalconDevice>(link, cfg)) {}

  // Rebuilds the driver with a changed configuration (the driver keeps a copy).
  template <typename F>
  void reconfigure(F&& edit) {
    edit(cfg);
    dev = std::make_unique<vf2::drivers::falcon::FalconDevice>(link, cfg);
  }

  // Drives configure() at 100 µs steps until it stops returning Pending (or `limit` passes).
  vf2::hal::HapticResult configure(Nanoseconds limit = 20'000 * kMs) {
    const Nanoseconds end = now + limit;
    vf2::hal::HapticResult r = vf2::hal::HapticResult::Pending;
    while (now < end) {
      r = dev->configure(now);
      mock.step(now);
      now += 100 * kUs;
      if (r != vf2::hal::HapticResult::Pending) break;
    }
    return r;
  }

  // One 1 kHz tick: read, write, the device answers, time moves on.
  struct TickResult {
    vf2::hal::HapticResult read = vf2::hal::HapticResult::Ok;
    vf2::hal::HapticResult write = vf2::hal::HapticResult::Ok;
    vf2::hal::HapticSample sample;
  };
  TickResult tick(const vf2::hal::HapticCommand& cmd = {}, Nanoseconds dt = kMs) {
    TickResult t;
    t.read = dev->read(now, t.sample);
    if (t.read == vf2::hal::HapticResult::Ok) t.write = dev->write(now, cmd);
    mock.step(now);
    now += dt;
    return t;
  }

  // Homes the device: grip pulled out through the index mark and pushed back in.
  void home() {
    const vf2::Vec3 start = mock.grip_position();
    for (int k = 0; k <= 80; ++k) {
      const double s = k <= 40 ? k / 40.0 : (80 - k) / 40.0;
      REQUIRE(mock.set_grip_position(start + s * vf2::Vec3(0, 0, 0.036 - start.z())));
      REQUIRE(tick().read == vf2::hal::HapticResult::Ok);
    }
    tick();
    tick();
  }
};

}  // namespace falcon_test
