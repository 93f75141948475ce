// Firmware load against MockFalcon through the real loader and driver: the byte procedure,
// the probe that skips loading, retries on handshake loss and echo mismatch, the clear final
// errors, and a missing image.
#include "falcon_rig.hpp"

using namespace falcon_test;
using vf2::hal::HapticResult;
using vf2::hal::HapticState;
using vf2::mocks::MockFalcon;

TEST_CASE("Firmware is loaded when none runs, then the device answers runtime packets", "[falcon][firmware]") {
  Rig rig(/*firmware_running=*/false);
  REQUIRE(rig.mock.phase() == MockFalcon::Phase::Bootloader);
  const HapticResult r = rig.configure();
  INFO(rig.dev->last_error());
  REQUIRE(r == HapticResult::Ok);
  REQUIRE(rig.dev->state() == HapticState::Inactive);
  REQUIRE(rig.dev->firmware_uploaded());
  REQUIRE(rig.mock.phase() == MockFalcon::Phase::Running);
  REQUIRE(rig.mock.uploads_completed() == 1);
  REQUIRE(rig.mock.handshakes_answered() == 1);
  REQUIRE(rig.mock.image_bytes_received() == rig.image.size());
  REQUIRE(rig.dev->loader().attempts() == 0);
  // The procedure leaves the chip in runtime mode.
  REQUIRE(rig.wire.line().baud == 1456312);
  REQUIRE(rig.wire.line().latency_ms == 1);
  REQUIRE(rig.wire.line().line_8n1);
  REQUIRE(rig.wire.line().flow_none);
  REQUIRE_FALSE(rig.wire.line().dtr);
  REQUIRE_FALSE(rig.wire.line().rts);
  // And the runtime protocol works.
  for (int k = 0; k < 5; ++k) REQUIRE(rig.tick().read == HapticResult::Ok);
  REQUIRE(rig.tick().sample.fresh);
  REQUIRE(rig.mock.bad_host_packets() == 0);
}

TEST_CASE("A running firmware is detected by the probe and not reloaded", "[falcon][firmware]") {
  Rig rig(/*firmware_running=*/true);
  REQUIRE(rig.configure() == HapticResult::Ok);
  REQUIRE_FALSE(rig.dev->firmware_uploaded());
  REQUIRE(rig.mock.uploads_completed() == 0);
  REQUIRE(rig.mock.handshakes_answered() == 0);
  REQUIRE(rig.now < 5 * kMs);  // one probe round trip, not a load
}

TEST_CASE("Unanswered handshakes are retried", "[falcon][firmware]") {
  Rig rig;
  rig.mock.faults().ignore_next_handshakes = 3;  // fewer than the 5 tries per attempt
  REQUIRE(rig.configure() == HapticResult::Ok);
  REQUIRE(rig.dev->loader().handshake_tries() == 4);
  REQUIRE(rig.dev->loader().attempts() == 0);
  REQUIRE(rig.mock.phase() == MockFalcon::Phase::Running);
}

TEST_CASE("A handshake that never comes fails with a clear final error", "[falcon][firmware]") {
  Rig rig;
  rig.mock.faults().ignore_next_handshakes = 1000;
  REQUIRE(rig.configure() == HapticResult::FirmwareLoadFailed);
  REQUIRE(rig.dev->state() == HapticState::Fault);
  const std::string e = rig.dev->last_error();
  INFO(e);
  REQUIRE(rig.dev->loader().attempts() == 3);
  REQUIRE(rig.dev->loader().handshake_tries() == 15);
  REQUIRE(e.find("failed after 3 attempt(s)") != std::string::npos);
  REQUIRE(e.find("no handshake reply within 100 ms after 5 handshake tries") != std::string::npos);
  REQUIRE(e.find(rig.file.path) != std::string::npos);
  REQUIRE(e.find("1500 bytes") != std::string::npos);
}

TEST_CASE("An echo mismatch fails the attempt and the retry loads the image", "[falcon][firmware]") {
  Rig rig;
  rig.mock.faults().echo_mismatch_at_byte = 700;
  rig.mock.faults().echo_mismatch_loads = 1;
  REQUIRE(rig.configure() == HapticResult::Ok);
  REQUIRE(rig.dev->loader().attempts() == 1);   // one failed attempt before the good one
  REQUIRE(rig.mock.handshakes_answered() == 2);
  REQUIRE(rig.mock.phase() == MockFalcon::Phase::Running);
}

TEST_CASE("Echo mismatches in every attempt end in a final error naming the byte", "[falcon][firmware]") {
  Rig rig;
  rig.mock.faults().echo_mismatch_at_byte = 77;
  rig.mock.faults().echo_mismatch_loads = 100;
  REQUIRE(rig.configure() == HapticResult::FirmwareLoadFailed);
  const std::string e = rig.dev->last_error();
  INFO(e);
  char expect[96];
  std::snprintf(expect, sizeof expect, "echo mismatch at image byte 77: sent 0x%02X, got 0x%02X",
                rig.image[77], rig.image[77] ^ 0xFFU);
  REQUIRE(e.find(std::string("[1] ") + expect) != std::string::npos);
  REQUIRE(e.find(std::string("[3] ") + expect) != std::string::npos);
  REQUIRE(rig.mock.phase() != MockFalcon::Phase::Running);
}

TEST_CASE("Lost echo bytes time out the attempt", "[falcon][firmware]") {
  Rig rig;
  rig.reconfigure([](vf2::config::FalconConfig& c) { c.io.load_attempts = 2; });
  // Drop every device byte: the handshake reply never arrives either.
  rig.mock.faults().drop_probability = 1.0;
  REQUIRE(rig.configure() == HapticResult::FirmwareLoadFailed);
  REQUIRE(rig.dev->loader().attempts() == 2);
  // With the handshake through but echoes lost mid-image:
  Rig rig2;
  rig2.reconfigure([](vf2::config::FalconConfig& c) { c.io.load_attempts = 1; });
  rig2.mock.faults().drop_next_bytes = 0;
  // let the handshake and sync pass, then drop: step until Loading, then drop everything
  Nanoseconds& now = rig2.now;
  HapticResult r = HapticResult::Pending;
  while (r == HapticResult::Pending && now < 10'000 * kMs) {
    r = rig2.dev->configure(now);
    rig2.mock.step(now);
    if (rig2.mock.phase() == MockFalcon::Phase::Loading && rig2.mock.image_bytes_received() > 200)
      rig2.mock.faults().drop_probability = 1.0;
    now += 100 * kUs;
  }
  REQUIRE(r == HapticResult::FirmwareLoadFailed);
  const std::string e = rig2.dev->last_error();
  INFO(e);
  REQUIRE(e.find("no echo for image bytes") != std::string::npos);
  REQUIRE(e.find("within 200 ms") != std::string::npos);
}

TEST_CASE("A wrong image is uploaded byte-exact but never answers: the verify probe catches it",
          "[falcon][firmware]") {
  Rig rig;
  rig.reconfigure([](vf2::config::FalconConfig& c) { c.io.load_attempts = 1; });
  // The mock expects the rig's image; the file now holds different bytes of the same size.
  const auto other = random_image(rig.image.size(), 999);
  {
    std::ofstream out(rig.file.path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(other.data()), static_cast<std::streamsize>(other.size()));
  }
  REQUIRE(rig.configure() == HapticResult::FirmwareLoadFailed);
  REQUIRE(rig.mock.phase() == MockFalcon::Phase::Crashed);
  REQUIRE(std::string(rig.dev->last_error()).find("the firmware did not answer after the upload") != std::string::npos);
}

TEST_CASE("No firmware running and none configured: the error says which file and where", "[falcon][firmware]") {
  Rig rig(/*firmware_running=*/false, 1500, /*configure_path=*/false);
  REQUIRE(rig.configure() == HapticResult::FirmwareMissing);
  const std::string e = rig.dev->last_error();
  INFO(e);
  REQUIRE(e.find("firmware is not running") != std::string::npos);
  REQUIRE(e.find("set [falcon] firmware_path") != std::string::npos);
  REQUIRE(e.find("Falcon firmware image from Novint's driver/SDK") != std::string::npos);
  REQUIRE(rig.mock.handshakes_answered() == 0);  // nothing was attempted without an image
}

TEST_CASE("A configured firmware path that does not exist is named in the error", "[falcon][firmware]") {
  Rig rig;
  rig.reconfigure([](vf2::config::FalconConfig& c) { c.firmware_path = "/nonexistent/falcon_fw.bin"; });
  REQUIRE(rig.configure() == HapticResult::FirmwareMissing);
  const std::string e = rig.dev->last_error();
  INFO(e);
  REQUIRE(e.find("'/nonexistent/falcon_fw.bin' cannot be opened") != std::string::npos);
  REQUIRE(e.find("No such file or directory") != std::string::npos);
}

TEST_CASE("No device on the bus: DeviceNotFound", "[falcon][firmware]") {
  Rig rig;
  rig.mock.unplug();
  REQUIRE(rig.configure() == HapticResult::DeviceNotFound);
  REQUIRE(std::string(rig.dev->last_error()).find("unplugged") != std::string::npos);
}

TEST_CASE("An empty or oversized firmware file is refused before anything is sent", "[falcon][firmware]") {
  Rig rig;
  const std::vector<std::uint8_t> empty;
  TempFile empty_file(empty, "empty");
  rig.reconfigure([&](vf2::config::FalconConfig& c) { c.firmware_path = empty_file.path; });
  REQUIRE(rig.configure() == HapticResult::FirmwareMissing);
  REQUIRE(std::string(rig.dev->last_error()).find("is empty") != std::string::npos);
  TempFile big(std::vector<std::uint8_t>((1U << 20) + 1, 0x55), "big");
  rig.reconfigure([&](vf2::config::FalconConfig& c) { c.firmware_path = big.path; });
  REQUIRE(rig.configure() == HapticResult::FirmwareMissing);
  REQUIRE(std::string(rig.dev->last_error()).find("more than 1 MiB: not a Falcon firmware image") != std::string::npos);
  REQUIRE(rig.mock.handshakes_answered() == 0);
}
