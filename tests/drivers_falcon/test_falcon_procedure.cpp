// The firmware-load procedure, call by call, as the issue states it: a recording FtdiLink in
// front of the in-memory one logs every control call and write the loader makes.
#include "falcon_rig.hpp"

#include <cstdio>

#include "vf2/drivers/falcon/firmware_loader.hpp"

using namespace falcon_test;
using namespace vf2::hal;
using vf2::drivers::falcon::FirmwareLoader;
using vf2::drivers::falcon::LoaderOutcome;

namespace {
class RecordingLink final : public FtdiLink {
 public:
  explicit RecordingLink(FtdiLink& inner) : inner_(inner) {}
  std::vector<std::string> log;
  LinkStatus open() override { return inner_.open(); }
  void close() override { inner_.close(); }
  bool is_open() const override { return inner_.is_open(); }
  FtdiIoResult read(std::span<std::uint8_t> out) override { return inner_.read(out); }
  FtdiIoResult write(std::span<const std::uint8_t> data) override {
    if (data.size() <= 4) {  // control-sized writes are logged byte for byte
      std::string s = "write";
      char b[4];
      for (auto v : data) { std::snprintf(b, sizeof b, " %02X", v); s += b; }
      log.push_back(s);
    } else if (data.size() == 16 && data[0] == '<') {
      log.push_back("packet");
    } else {
      log.push_back("image " + std::to_string(data.size()));
    }
    return inner_.write(data);
  }
  LinkStatus set_baud_rate(std::uint32_t baud) override { log.push_back("baud " + std::to_string(baud)); return inner_.set_baud_rate(baud); }
  LinkStatus set_baud_divisor(std::uint16_t d) override { log.push_back("divisor " + std::to_string(d)); return inner_.set_baud_divisor(d); }
  LinkStatus set_line_8n1() override { log.push_back("8N1"); return inner_.set_line_8n1(); }
  LinkStatus set_flow_control_none() override { log.push_back("no flow control"); return inner_.set_flow_control_none(); }
  LinkStatus set_dtr(bool h) override { log.push_back(h ? "DTR high" : "DTR low"); return inner_.set_dtr(h); }
  LinkStatus set_rts(bool h) override { log.push_back(h ? "RTS high" : "RTS low"); return inner_.set_rts(h); }
  LinkStatus set_latency_timer(std::uint8_t ms) override { log.push_back("latency " + std::to_string(ms)); return inner_.set_latency_timer(ms); }
  LinkStatus purge(FtdiPurge w) override { log.push_back("purge " + std::to_string(static_cast<int>(w))); return inner_.purge(w); }
  const char* last_error() const override { return inner_.last_error(); }

 private:
  FtdiLink& inner_;
};
}  // namespace

TEST_CASE("Firmware load: the exact call sequence of the procedure", "[falcon][firmware][procedure]") {
  const auto image = random_image(300, 5);
  FtdiWire wire;
  FtdiMemoryLink memory(wire);
  REQUIRE(memory.open() == LinkStatus::Ok);
  RecordingLink link(memory);
  vf2::mocks::MockFalconConfig mc;
  mc.firmware = image;
  vf2::mocks::MockFalcon mock(wire, mc);
  vf2::config::FalconIoConfig io;
  io.chunk_bytes = 100;
  FirmwareLoader loader(link, io);
  Nanoseconds now = 0;
  loader.start(image, "test image", now);
  LoaderOutcome o = LoaderOutcome::Pending;
  while (o == LoaderOutcome::Pending && now < 5'000 * kMs) {
    o = loader.step(now);
    mock.step(now);
    now += 100 * kUs;
  }
  REQUIRE(o == LoaderOutcome::Loaded);
  // Collapse the repeated probe packets for the comparison.
  std::vector<std::string> seq;
  for (const auto& s : link.log)
    if (seq.empty() || !(s == "packet" && seq.back() == "packet")) seq.push_back(s);
  const std::vector<std::string> expected{
      // probe: is a firmware running already?
      "8N1", "no flow control", "latency 1", "baud 1456312", "purge 3", "packet",
      // reset
      "purge 3", "latency 16", "baud 9600", "8N1", "no flow control", "RTS low", "DTR low", "DTR high",
      // handshake, then the load rate and the sync byte
      "write 0A 43 0D", "DTR low", "divisor 21", "write 41",
      // the image in chunks (3 × 100 bytes, each echo checked before the next)
      "image 100", "image 100", "image 100",
      // runtime mode, and the verifying probe
      "8N1", "no flow control", "latency 1", "baud 1456312", "purge 3", "packet"};
  INFO([&] { std::string all; for (auto& s : seq) all += s + " | "; return all; }());
  REQUIRE(seq == expected);
}
