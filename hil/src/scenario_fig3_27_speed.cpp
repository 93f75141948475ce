// fig-3-27-speed: the constant-speed raster on the I-beam web (thesis §3.7.2.2, Figs. 3.26–3.27),
// now through the real drivers and the mocks in lockstep. The arm starts parked on the raster's first
// corner; PathFollow moves the target along a pre-planned raster 2 mm in front of the web (stream
// normal to the web) at 15, 35 and 75 mm/s, one run each; the attractive force pulls the blasting spot
// after it, the 3D-VF² fields keep every link out of the bridge scene.
//
// Pass (as the core test "scenario 2"): the mean speed error |‖ṗ_e‖ − v| (after the first second)
// grows with the speed, 15 < 35 < 75 mm/s, and at 15 mm/s it is under half the speed; every path is
// followed to its end; no intrusion into any D_min, no overrun.
//
// Full: the thesis's 600 × 300 mm area, 4 rows 100 mm apart (the core test's raster, 2.7 m: 180 s at
// 15 mm/s). Quick (CI): the raster scaled in time, 1.2 s along the first row, 0.4 s down, 0.6 s back
// along the second, at every speed, so each run has the same two corners in its measured window.
// Negative control (issue 16) "speed-lowered": the runs at 75, 35, 15 mm/s — the speed falls from run to
// run while the criterion expects it to rise: "the speed error did not grow" must fail
// (tests/boards_sim/test_negative_controls.cpp).
#include <chrono>
#include <cmath>
#include <utility>

#include "scenario_figs_support.hpp"
#include "vf2/core/scene/bridge_scene.hpp"

namespace vf2::hil {

ScenarioSummary run_fig_3_27_speed(const ScenarioOptions& opt) {
  using namespace figs;
  const auto wall_start = std::chrono::steady_clock::now();
  ScenarioSummary sum;
  sum.name = "fig-3-27-speed";

  const scene::BridgeLayout layout{};
  const std::vector<MapPoint> cloud = scene::default_bridge_cloud(scene::kThesisCloudPoints, opt.seed);
  const Vec3 face = layout.raster_center - Vec3(0.002, 0.0, 0.0);  // 2 mm in front of the web
  const Vec3 normal = Vec3::UnitX();                                // stream into the web
  const double stream = default_app_params().path_stream_length;
  auto raster = [&](double width, double pitch, int rows) {
    // Boustrophedon from the top-left corner (as seen from the robot), rows along y, stepping down z.
    std::vector<Waypoint> w;
    const Vec3 corner = face + Vec3(0.0, -width / 2, (rows - 1) * pitch / 2);
    for (int r = 0; r < rows; ++r) {
      const Vec3 row = corner - Vec3(0.0, 0.0, r * pitch);
      const bool forward = r % 2 == 0;
      w.push_back(Waypoint{row + Vec3(0.0, forward ? 0.0 : width, 0.0), normal, stream});
      w.push_back(Waypoint{row + Vec3(0.0, forward ? width : 0.0, 0.0), normal, stream});
    }
    return w;
  };

  const bool lowered = negative_control(opt, sum) == "speed-lowered";
  const std::vector<double> speeds = lowered ? std::vector<double>{0.075, 0.035, 0.015} : std::vector<double>{0.015, 0.035, 0.075};
  std::vector<TrackingRun> runs;
  JointVec parked = JointVec::Zero();
  for (std::size_t k = 0; k < speeds.size(); ++k) {
    const double v = speeds[k];
    std::vector<Waypoint> path = raster(0.6, 0.1, 4);
    if (opt.quick) {  // 1.2 s along the first row, 0.4 s down, 0.6 s back along the second row
      path = raster(1.2 * v, 0.4 * v, 2);
      path.back().position = path[2].position + (path.back().position - path[2].position) * 0.5;
    }
    if (k == 0 || opt.quick) {  // quick: each speed's raster has its own first corner
      Targets start;
      start.mode = TargetMode::PositionOrientation;
      start.point = path.front().position;
      start.direction = normal;
      parked = settled_pose(default_app_params(), cloud, start, 4000);
    }
    runs.push_back(run_tracking(opt, speed_run_name(v), cloud, path, v, parked));
  }

  combine_tracking_runs(opt, runs, "path", sum);
  for (std::size_t k = 1; k < runs.size(); ++k)
    if (!(runs[k - 1].mean_speed_error < runs[k].mean_speed_error))
      sum.failures.push_back("the speed error did not grow from " + runs[k - 1].run.name + " to " + runs[k].run.name);
  if (!(runs[0].mean_speed_error < 0.5 * speeds[0]))
    sum.failures.push_back("at 15 mm/s the mean speed error is not under half the speed");
  if (sum.overruns > 0) sum.failures.push_back(std::to_string(sum.overruns) + " overrun(s)");

  std::FILE* md = open_report(opt, sum);
  if (md != nullptr) {
    std::fprintf(md,
                 "# fig-3-27-speed — constant-speed raster on the I-beam web (thesis §3.7.2.2, Figs. 3.26–3.27)\n\n"
                 "Bridge scene (%zu points); PathFollow on a raster 2 mm in front of the web, stream normal to it; %s; "
                 "the arm parked on the raster's first corner; lockstep 1 kHz through the real drivers and the mocks. "
                 "Measured after the first second of motion while the target moves.\n\n"
                 "| speed | mean ‖ṗ_e‖ | mean speed error | mean / max orientation error | max spot–target distance "
                 "|\n|---|---|---|---|---|\n",
                 static_cast<std::size_t>(scene::kThesisCloudPoints),
                 opt.quick ? "quick: the raster scaled in time, 1.2 s along a row, 0.4 s down, 0.6 s back"
                           : "600 × 300 mm, 4 rows 100 mm apart (2.7 m)");
    for (const TrackingRun& r : runs)
      std::fprintf(md, "| %.0f mm/s | %.1f mm/s | %.2f mm/s (%.1f %%) | %.2f° / %.2f° | %.1f mm |\n", r.speed * 1e3,
                   r.mean_speed * 1e3, r.mean_speed_error * 1e3, 100.0 * r.mean_speed_error / r.speed,
                   r.mean_angle_error / kDegToRad, r.max_angle_error / kDegToRad, r.max_position_error * 1e3);
    std::fprintf(md,
                 "\nThesis (Fig. 3.27, speed traces, no tabulated values): the speed is controlled; the error between "
                 "the expected and the actual speed is less when the speed is low; the orientation is not always "
                 "kept at high speed.\n\n"
                 "Minimum clearance to D_min %s, intrusions %llu ticks, overruns %llu.\n\n"
                 "Pass: speed error 15 < 35 < 75 mm/s, under half the speed at 15 mm/s, every path to its end, "
                 "no intrusion, no overrun. Result: **%s**.\n\n"
                 "Plots: ee_speed.png (Fig. 3.27 style), ee_trajectory.png (Fig. 3.26 style), ee_orientation.png.\n",
                 clearance_text(runs).c_str(), static_cast<unsigned long long>(sum.intrusions),
                 static_cast<unsigned long long>(sum.overruns), sum.failures.empty() ? "PASSED" : "FAILED");
  }
  return finish_scenario(std::move(sum), wall_start, md);
}

}  // namespace vf2::hil
