// fig-3-28-orientation: the stream's orientation along a 500 mm straight line on the I-beam web at
// 15, 35, 75 and 115 mm/s (thesis §3.7.2.3, Fig. 3.28), through the real drivers and the mocks in
// lockstep. The desired orientation is normal to the web for the whole line; the arm starts parked on
// point 1; PathFollow moves the target to point 2 at each speed, one run per speed.
//
// Pass (as the core test "scenario 3"): the mean orientation error angle(⁰n_e, ⁰n_t) (after the first
// second of motion) grows with the speed, 15 < 35 < 75 < 115 mm/s; every line is followed to its end;
// no intrusion into any D_min, no overrun.
//
// Full: the whole 500 mm line at every speed. Quick (CI): the first 2 s of it at every speed.
// Negative control (issue 16) "speed-lowered": the runs at 115, 75, 35, 15 mm/s — the speed falls from run
// to run while the criterion expects the error to grow with it: "the orientation error did not grow" must
// fail (tests/boards_sim/test_negative_controls.cpp).
#include <chrono>
#include <cmath>
#include <utility>

#include "scenario_figs_support.hpp"
#include "vf2/core/scene/bridge_scene.hpp"

namespace vf2::hil {

ScenarioSummary run_fig_3_28_orientation(const ScenarioOptions& opt) {
  using namespace figs;
  const auto wall_start = std::chrono::steady_clock::now();
  ScenarioSummary sum;
  sum.name = "fig-3-28-orientation";

  const scene::BridgeLayout layout{};
  constexpr std::size_t kPoints = 50'000;  // as the core test
  const std::vector<MapPoint> cloud = scene::default_bridge_cloud(kPoints, opt.seed);
  const Vec3 face = layout.raster_center - Vec3(0.002, 0.0, 0.0);  // 2 mm in front of the web
  const Vec3 normal = Vec3::UnitX();
  const double stream = default_app_params().path_stream_length;
  const Vec3 point1 = face + Vec3(0.0, -0.25, 0.0), point2 = face + Vec3(0.0, 0.25, 0.0);

  Targets start;
  start.mode = TargetMode::PositionOrientation;
  start.point = point1;
  start.direction = normal;
  const JointVec parked = settled_pose(default_app_params(), cloud, start, 4000);

  const bool lowered = negative_control(opt, sum) == "speed-lowered";
  const std::vector<double> speeds = lowered ? std::vector<double>{0.115, 0.075, 0.035, 0.015}
                                             : std::vector<double>{0.015, 0.035, 0.075, 0.115};
  std::vector<TrackingRun> runs;
  for (const double v : speeds) {
    const double length = opt.quick ? std::min(0.5, 2.0 * v) : 0.5;
    const Vec3 end = point1 + (point2 - point1).normalized() * length;
    const std::vector<Waypoint> line = {Waypoint{point1, normal, stream}, Waypoint{end, normal, stream}};
    runs.push_back(run_tracking(opt, speed_run_name(v), cloud, line, v, parked));
  }

  combine_tracking_runs(opt, runs, "line", sum);
  for (std::size_t k = 1; k < runs.size(); ++k)
    if (!(runs[k - 1].mean_angle_error < runs[k].mean_angle_error))
      sum.failures.push_back("the orientation error did not grow from " + runs[k - 1].run.name + " to " +
                             runs[k].run.name);
  if (sum.overruns > 0) sum.failures.push_back(std::to_string(sum.overruns) + " overrun(s)");

  std::FILE* md = open_report(opt, sum);
  if (md != nullptr) {
    std::fprintf(md,
                 "# fig-3-28-orientation — orientation along a 500 mm line (thesis §3.7.2.3, Fig. 3.28)\n\n"
                 "Bridge scene (%zu points); PathFollow from point 1 to point 2 on the I-beam web, 2 mm in front "
                 "of it, desired stream direction normal to the web throughout; %s; the arm parked on point 1; "
                 "lockstep 1 kHz through the real drivers and the mocks. Measured after the first second of "
                 "motion while the target moves.\n\n"
                 "| speed | mean orientation error | max orientation error | mean speed error | max spot–target "
                 "distance |\n|---|---|---|---|---|\n",
                 kPoints, opt.quick ? "quick: the first 2 s of the line at each speed" : "the whole line");
    for (const TrackingRun& r : runs)
      std::fprintf(md, "| %.0f mm/s | %.3f° | %.3f° | %.2f mm/s | %.1f mm |\n", r.speed * 1e3,
                   r.mean_angle_error / kDegToRad, r.max_angle_error / kDegToRad, r.mean_speed_error * 1e3,
                   r.max_position_error * 1e3);
    std::fprintf(md,
                 "\nThesis (Fig. 3.28 d): a higher speed results in a greater orientation change; the VF² approach "
                 "does not control the orientation precisely (the figure's values are traces, not tabulated).\n\n"
                 "Minimum clearance to D_min %s, intrusions %llu ticks, overruns %llu.\n\n"
                 "Pass: orientation error 15 < 35 < 75 < 115 mm/s, every line to its end, no intrusion, no overrun. "
                 "Result: **%s**.\n\n"
                 "Plots: ee_orientation.png (Fig. 3.28 d style), ee_speed.png, ee_trajectory.png.\n",
                 clearance_text(runs).c_str(), static_cast<unsigned long long>(sum.intrusions),
                 static_cast<unsigned long long>(sum.overruns), sum.failures.empty() ? "PASSED" : "FAILED");
  }
  return finish_scenario(std::move(sum), wall_start, md);
}

}  // namespace vf2::hil
