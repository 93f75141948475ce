// vf2_site_recording DIR: a site recording for `vf2hil plot` (check_site_plot.cmake). Two sessions of
// the bridge PC's composition — the ControlApp on the sim board's devices (the real drivers on the mocks),
// its telemetry recorder drained into board::RotatingTelemetryFiles under DIR as vf2d --board bridge_pc
// does (small segments, so each session spans several) — in Teleop with the grip moving; each session
// gets DIR/session-N/summary.json with the fields the daemon writes for it (telemetry_dir,
// telemetry_segments). One segment of the second session is then gzip-compressed in place
// (telemetry-NNNNNN.csv → .csv.gz), as a technician may do with old segments. Prints the rows per session.
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "vf2/board/file_system.hpp"
#include "vf2/board/telemetry_files.hpp"
#include "vf2/boards/sim_board.hpp"
#include "vf2/hil/sim_world.hpp"
#include "vf2/core/scene/bridge_scene.hpp"
#include "vf2/rtos/executor.hpp"
#include "vf2/rtos/telemetry.hpp"
#include "vf2/runtime/control_app.hpp"

using namespace vf2;
namespace fs = std::filesystem;

namespace {

struct Session final : rtos::Task {
  Session() : board(boards::default_sim_params(boards::sim_firmware_dir(), 1)) {
    field::MapConfig mc;
    const auto cloud = scene::default_bridge_cloud(5000, 3);
    mc.max_points = cloud.size() + 16;
    auto map = std::make_unique<field::OccupancyMap>(mc);
    if (map->load(cloud).status != Status::Ok) throw std::runtime_error("map refused");
    std::unique_ptr<field::OccupancyMap> first = std::move(map);
    (void)maps.publish(first);
  }
  void begin_cycle(const rtos::CycleCounters& before) noexcept override { app->begin_cycle(before); }
  void tick(hal::Nanoseconds now) override {
    const double s = static_cast<double>(now) * 1e-9;
    mocks::MockFalcon& f = board.falcon_mock();
    if (s < 0.6) f.set_grip_position(Vec3(0, 0, 0.04 * std::sin(kPi * s / 0.6)));
    else f.set_grip_position(Vec3(0.02 * std::sin(2 * kPi * 0.5 * s), 0.02 * std::sin(2 * kPi * 0.3 * s), 0.02));
    f.set_buttons(0x1);
    board.step_devices(now);
    app->tick(now);
  }
  boards::SimBoard board;
  field::MapExchange maps;
  std::unique_ptr<runtime::ControlApp> app;
};

std::string quote(const std::string& s) { return "\"" + s + "\""; }

std::uint64_t record_session(const fs::path& dir, int n, double seconds) {
  board::PosixFileSystem disk;
  board::TelemetryFilesLimits lim;
  lim.segment_bytes = 256u << 10;
  lim.total_bytes = 64u << 20;
  board::RotatingTelemetryFiles files(disk, dir.string(), lim);
  std::set<std::string> earlier;
  for (const auto& s : files.segments()) earlier.insert(s.name);
  rtos::TelemetryRecorder telemetry(1 << 14);
  telemetry.open(files);
  Session task;
  task.app = std::make_unique<runtime::ControlApp>(hil::default_app_params(), task.board.haptic(), task.board.robot(),
                                                   task.board.safety(), task.maps, &telemetry);
  hal::ManualClock clock(0);
  rtos::LockstepRunner runner(task, clock);
  task.board.power_on(0);
  const auto ticks = static_cast<std::uint64_t>(seconds * 1000);
  for (std::uint64_t k = 0; k < ticks; ++k) {
    if (k == 700) task.app->request(runtime::Request::Reset);
    if (k > 700 && task.app->state() == SafetyState::Ready) task.app->request(runtime::Request::Teleop);
    runner.step();
    if (k % 512 == 0) (void)telemetry.drain();
  }
  const rtos::TelemetrySummary ts = telemetry.finish();
  const fs::path sdir = dir / ("session-" + std::to_string(n));
  fs::create_directories(sdir);
  std::ofstream j(sdir / "summary.json");
  j << "{\n  \"board\": \"bridge_pc\",\n  \"final_state\": " << quote(to_string(task.app->state())) << ",\n  \"telemetry_records\": "
    << ts.written << ",\n  \"telemetry_dir\": " << quote(fs::absolute(dir).string()) << ",\n  \"telemetry_segments\": [";
  bool first = true;
  for (const auto& s : files.segments()) {
    if (earlier.count(s.name) != 0) continue;
    j << (first ? "" : ", ") << quote(s.name);
    first = false;
  }
  j << "]\n}\n";
  std::printf("session-%d: %llu records, state %s\n", n, static_cast<unsigned long long>(ts.written), to_string(task.app->state()));
  return ts.written;
}

bool gzip_in_place(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  gzFile out = gzopen((p.string() + ".gz").c_str(), "wb6");
  if (out == nullptr) return false;
  const bool ok = gzwrite(out, data.data(), static_cast<unsigned>(data.size())) == static_cast<int>(data.size());
  if (gzclose(out) != Z_OK || !ok) return false;
  fs::remove(p);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: vf2_site_recording DIR\n");
    return 2;
  }
  const fs::path dir(argv[1]);
  fs::remove_all(dir);
  fs::create_directories(dir);
  (void)record_session(dir, 1, 1.5);
  (void)record_session(dir, 2, 3.0);
  // The second session's second segment, compressed after the fact.
  std::ifstream j(dir / "session-2" / "summary.json");
  std::string text((std::istreambuf_iterator<char>(j)), std::istreambuf_iterator<char>());
  const auto a = text.find("telemetry_segments");
  const auto q1 = text.find('"', text.find('[', a));
  const auto q2 = text.find('"', text.find(',', q1));
  const std::string second = text.substr(q2 + 1, text.find('"', q2 + 1) - q2 - 1);
  if (second.rfind("telemetry-", 0) != 0 || !gzip_in_place(dir / second)) {
    std::fprintf(stderr, "vf2_site_recording: cannot compress the second segment of session-2 ('%s')\n", second.c_str());
    return 1;
  }
  std::printf("compressed %s.gz\n", second.c_str());
  return 0;
}
