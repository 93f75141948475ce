// A sim board whose map is swapped while a viewer watches — for check_map_swap.py:
//   vf2_view_map_swap DIR
// The sim world (the thesis's bridge cloud of 92,841 points) runs at 1 kHz of wall time with the viewer
// server (port printed as "port N") and the MCAP recorder (DIR/swap.mcap). Once a viewer is connected
// and 1.5 s have passed, the map is swapped the way a site swaps it: a new OccupancyMap of another cloud
// (20,000 points, another seed) published to the control task's MapExchange, and its points handed to
// the view (ViewPublisher::set_map). 2 s later it stops and prints "swapped A -> B points" and the
// recording's message count. The check (check_map_swap.py) asserts that the viewer got the map twice,
// A then B points, the log line of the swap, and the same in swap.mcap (read by @mcap/core).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "vf2/core/field/occupancy_map.hpp"
#include "vf2/core/scene/bridge_scene.hpp"
#include "vf2/hil/sim_world.hpp"
#include "vf2/runtime/view_snapshot.hpp"
#include "vf2/viewer/mcap_recorder.hpp"
#include "vf2/viewer/view_server.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: vf2_view_map_swap DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  vf2::runtime::ViewPublisher view(33'333'333);
  vf2::viewer::McapRecorder recorder(view);
  std::string error;
  if (!recorder.open(dir + "/swap.mcap", error)) {
    std::fprintf(stderr, "vf2_view_map_swap: %s\n", error.c_str());
    return 1;
  }
  vf2::hil::ScenarioOptions opt;
  opt.out_dir = dir + "/world";
  opt.live_status = false;
  opt.view = &view;
  const auto first = vf2::scene::default_bridge_cloud(vf2::scene::kThesisCloudPoints, 1);
  vf2::hil::SimWorld world(opt, first);
  world.telemetry->start_writer();
  recorder.start();
  vf2::viewer::ViewServer server(view);
  if (!server.start(error)) {
    std::fprintf(stderr, "vf2_view_map_swap: %s\n", error.c_str());
    return 1;
  }
  std::printf("port %u\n", static_cast<unsigned>(server.port()));
  std::fflush(stdout);

  const auto start = std::chrono::steady_clock::now();
  auto next = start;
  std::size_t second = 0;
  std::chrono::steady_clock::time_point connected{};
  bool swapped = false;
  for (;;) {
    world.step_once();
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
    const auto now = std::chrono::steady_clock::now();
    if (connected == std::chrono::steady_clock::time_point{} && server.stats().clients_connected > 0) connected = now;
    if (connected == std::chrono::steady_clock::time_point{}) {
      if (now - start > std::chrono::seconds(30)) {
        std::fprintf(stderr, "vf2_view_map_swap: no viewer connected within 30 s\n");
        return 1;
      }
      continue;
    }
    if (!swapped && now - connected > std::chrono::milliseconds(1500)) {
      const auto cloud = vf2::scene::default_bridge_cloud(20'000, 2);
      vf2::field::MapConfig mc;
      mc.max_points = cloud.size() + 16;
      auto map = std::make_unique<vf2::field::OccupancyMap>(mc);
      const vf2::field::LoadReport lr = map->load(cloud);
      (void)world.maps.try_reclaim();
      if (lr.status != vf2::Status::Ok || !world.maps.publish(map)) {
        std::fprintf(stderr, "vf2_view_map_swap: the new map was refused: %s\n", lr.message.c_str());
        return 1;
      }
      std::vector<std::array<float, 3>> points(cloud.size());
      for (std::size_t i = 0; i < cloud.size(); ++i) points[i] = {cloud[i].x(), cloud[i].y(), cloud[i].z()};
      view.set_map(points);
      second = cloud.size();
      swapped = true;
    }
    if (swapped && now - connected > std::chrono::milliseconds(3500)) break;
  }
  server.stop();
  const vf2::viewer::McapRecordSummary r = recorder.finish();
  (void)world.telemetry->finish();
  std::printf("swapped %zu -> %zu points\n", first.size(), second);
  std::printf("MCAP recording %s (%llu messages, %llu dropped)%s\n", r.path.c_str(), static_cast<unsigned long long>(r.messages),
              static_cast<unsigned long long>(r.dropped), r.error.empty() ? "" : (" INCOMPLETE: " + r.error).c_str());
  return r.error.empty() ? 0 : 1;
}
