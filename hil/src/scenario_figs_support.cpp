#include "scenario_figs_support.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "vf2/core/controller.hpp"
#include "vf2/rtos/fnv1a.hpp"

namespace vf2::hil::figs {

void BringUp::tick(SimWorld& w, Nanoseconds now) const {
  if (now < homing_end) {
    const double f = static_cast<double>(now) / static_cast<double>(homing_end);
    w.board->falcon_mock().set_grip_position(Vec3(0.0, 0.0, 0.04 * std::sin(kPi * f)));
  }
  if (now == arm) w.app->request(runtime::Request::Reset);
}

PathLegs::PathLegs(SimWorld& w, std::vector<PathLeg> legs, BringUp bring_up)
    : w_(w), legs_(std::move(legs)), bring_up_(bring_up) {}

void PathLegs::fail(const std::string& why) {
  failures.push_back("leg " + std::to_string(leg_ + 1) + ": " + why);
  enable_ = false;
  phase_ = Phase::Done;
}

void PathLegs::tick(Nanoseconds now) {
  bring_up_.tick(w_, now);
  const SafetyState state = w_.app->state();
  switch (phase_) {
    case Phase::BringUp:
      if (now >= bring_up_.enable) enable_ = true;
      if (now >= bring_up_.first_request) {
        phase_ = legs_.empty() ? Phase::Done : Phase::Requesting;
        phase_since_ = now;
      }
      break;
    case Phase::Requesting:
      if (state == SafetyState::Ready && !loaded_) {
        const PathLeg& l = legs_[leg_];
        if (w_.app->load_path(l.points.data(), l.points.size()) != Status::Ok) {
          fail("the path (" + std::to_string(l.points.size()) + " waypoints) was refused");
          break;
        }
        loaded_ = true;
      }
      if (loaded_ && state == SafetyState::Ready) w_.app->request(runtime::Request::Path);
      if (state == SafetyState::PathFollow) {
        phase_ = Phase::Moving;
        leg_start_ = now;
      } else if (now - phase_since_ > 2 * kS) {
        fail(std::string("PathFollow not entered within 2 s (state ") + to_string(state) + ")");
      }
      break;
    case Phase::Moving:
      if (state != SafetyState::PathFollow) {
        fail(std::string("left PathFollow while moving (state ") + to_string(state) + ")");
      } else if (w_.app->path().current().finished) {
        phase_ = Phase::Dwelling;
        finished_at_ = now;
      }
      break;
    case Phase::Dwelling:
      if (state != SafetyState::PathFollow) {
        fail(std::string("left PathFollow while dwelling (state ") + to_string(state) + ")");
      } else if (now - finished_at_ >= legs_[leg_].dwell) {
        if (on_leg_end) on_leg_end(leg_, now);
        enable_ = false;  // let go: Hold
        phase_ = Phase::Releasing;
        phase_since_ = now;
      }
      break;
    case Phase::Releasing:
      if (state == SafetyState::Hold) w_.app->request(runtime::Request::Reset);
      if (state == SafetyState::Ready) {
        if (leg_ + 1 >= legs_.size()) {
          phase_ = Phase::Done;
        } else {
          ++leg_;
          loaded_ = false;
          enable_ = true;
          phase_ = Phase::Requesting;
          phase_since_ = now;
        }
      } else if (now - phase_since_ > 2 * kS) {
        fail(std::string("not back in Ready within 2 s of letting go (state ") + to_string(state) + ")");
      }
      break;
    case Phase::Done:
      break;
  }
  w_.board->falcon_mock().set_buttons(enable_ ? 0x1 : 0x0);
}

JointVec settled_pose(const runtime::AppParams& params, const std::vector<MapPoint>& cloud, const Targets& targets,
                      int ticks) {
  field::MapConfig mc;
  mc.max_points = cloud.size() + 16;  // as SimWorld builds its map
  field::OccupancyMap map(mc);
  const field::LoadReport report = map.load(cloud);
  if (report.status != Status::Ok) throw std::runtime_error("scene refused by the map: " + report.message);
  Controller c(params.controller);
  StepInput in;
  in.targets = targets;
  in.dt = params.dt;
  for (int t = 0; t < ticks; ++t) {
    if (c.step(in, &map).status != Status::Ok) throw std::runtime_error("the controller refused the parking target");
  }
  return c.robot().state().q;
}

SimBoardParams board_parked_at(const ScenarioOptions& opt, const JointVec& q) {
  SimBoardParams p = default_sim_params(sim_firmware_dir(), opt.seed);
  for (std::size_t j = 0; j < hal::kArmJoints; ++j) p.mock_denso.initial_q[j] = q[static_cast<int>(j)];
  return p;
}

ScenarioOptions run_options(const ScenarioOptions& opt, const std::string& run) {
  ScenarioOptions o = opt;
  o.out_dir = (std::filesystem::path(opt.out_dir) / "runs" / run).string();
  return o;
}

namespace {
// Appends one run's CSV to the merged file: the header once (every part must have the same header),
// each row prefixed with the run's name, the footer lines collected for the end.
bool append_part(std::ofstream& out, const RunResult& run, std::string& header, std::vector<std::string>& footers,
                 std::string& error) {
  std::ifstream in(run.summary.telemetry_csv);
  if (!in) {
    error = "cannot read " + run.summary.telemetry_csv;
    return false;
  }
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (first) {
      first = false;
      if (header.empty()) {
        header = line;
        out << "run," << line << '\n';
      } else if (line != header) {
        error = run.summary.telemetry_csv + ": header differs from the first run's";
        return false;
      }
      continue;
    }
    if (!line.empty() && line[0] == '#') {
      footers.push_back("# run " + run.name + ":" + line.substr(1));
      continue;
    }
    out << run.name << ',' << line << '\n';
  }
  return true;
}
}  // namespace

void combine_runs(const ScenarioOptions& opt, const std::vector<RunResult>& runs, ScenarioSummary& sum) {
  rtos::Fnv1a64 hash;
  sum.min_clearance_m = 1e9;
  double force_min = 1e9;
  double speed_sum = 0.0;
  for (const RunResult& r : runs) {
    const ScenarioSummary& s = r.summary;
    sum.ticks += s.ticks;
    sum.simulated_s += s.simulated_s;
    sum.overruns += s.overruns;
    if (!r.oscillation_expected && s.oscillation_reversals >= sum.oscillation_reversals) {
      sum.oscillation_reversals = s.oscillation_reversals;
      sum.oscillation_joint = s.oscillation_joint;
    }
    sum.oscillation_field_ticks += s.oscillation_field_ticks;
    if (s.self_clearance_measured &&
        (!sum.self_clearance_measured || s.self_clearance_m < sum.self_clearance_m)) sum.self_clearance_m = s.self_clearance_m;
    if (s.platform_clearance_measured &&
        (!sum.platform_clearance_measured || s.platform_clearance_m < sum.platform_clearance_m)) sum.platform_clearance_m = s.platform_clearance_m;
    sum.self_clearance_measured = sum.self_clearance_measured || s.self_clearance_measured;
    sum.platform_clearance_measured = sum.platform_clearance_measured || s.platform_clearance_measured;
    sum.self_intrusions += s.self_intrusions;
    sum.platform_intrusions += s.platform_intrusions;
    if (!r.intrusion_expected) {
      sum.intrusions += s.intrusions;
      if (r.obstacle_seen) sum.min_clearance_m = std::min(sum.min_clearance_m, s.min_clearance_m);
    }
    if (s.haptic_force_max_n > 0.0) force_min = std::min(force_min, s.haptic_force_min_n);
    sum.haptic_force_max_n = std::max(sum.haptic_force_max_n, s.haptic_force_max_n);
    sum.estop_presses += s.estop_presses;
    sum.step_p50_us = std::max(sum.step_p50_us, s.step_p50_us);
    sum.step_p99_us = std::max(sum.step_p99_us, s.step_p99_us);
    sum.step_max_us = std::max(sum.step_max_us, s.step_max_us);
    speed_sum += s.mean_ee_speed_mps;
    sum.blast_s += s.blast_s;
    sum.path_completed_m += s.path_completed_m;
    sum.path_length_m += s.path_length_m;
    sum.telemetry_records += s.telemetry_records;
    sum.telemetry_dropped += s.telemetry_dropped;
    hash.update(&s.telemetry_hash, sizeof s.telemetry_hash);
    sum.final_state = s.final_state;
    for (const std::string& f : s.failures) {
      if (r.intrusion_expected && f.find("inside D_min") != std::string::npos) continue;
      if (r.oscillation_expected && f.find("sustained oscillation") != std::string::npos) continue;
      sum.failures.push_back(r.name + ": " + f);
    }
  }
  sum.clearance_measured = sum.min_clearance_m < 1e8;
  if (!sum.clearance_measured) sum.min_clearance_m = 0.0;
  sum.haptic_force_min_n = sum.haptic_force_max_n > 0.0 ? force_min : 0.0;
  sum.mean_ee_speed_mps = runs.empty() ? 0.0 : speed_sum / static_cast<double>(runs.size());
  sum.telemetry_hash = hash.value();
  sum.telemetry_hashed = true;
  sum.control_task_ran = !runs.empty();
  sum.runs = static_cast<std::uint32_t>(runs.size());
  sum.summary_json = (std::filesystem::path(opt.out_dir) / "summary.json").string();

  const std::string merged = (std::filesystem::path(opt.out_dir) / "telemetry.csv").string();
  std::ofstream out(merged, std::ios::trunc);
  std::string header, error;
  std::vector<std::string> footers;
  bool ok = static_cast<bool>(out);
  if (!ok) error = "cannot create " + merged;
  // Part by part, each deleted once copied (disk: the merged file plus one part at a time).
  for (const RunResult& r : runs) {
    if (!ok) break;
    ok = append_part(out, r, header, footers, error);
    std::error_code ec;
    std::filesystem::remove(r.summary.telemetry_csv, ec);
  }
  for (const std::string& f : footers) out << f << '\n';
  out.close();
  if (!ok || !out) {
    sum.failures.push_back("telemetry.csv could not be merged: " + (error.empty() ? "write error" : error));
    sum.telemetry_csv.clear();
  } else {
    sum.telemetry_csv = merged;
  }
  std::error_code ec;
  std::filesystem::remove_all(std::filesystem::path(opt.out_dir) / "runs", ec);
}

double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

}  // namespace vf2::hil::figs

namespace vf2::hil::figs {

std::string clearance_text(const std::vector<TrackingRun>& runs) {
  double m = 1e9;
  for (const TrackingRun& r : runs)
    if (r.run.obstacle_seen) m = std::min(m, r.run.summary.min_clearance_m);
  if (m > 1e8) return "— (no obstacle came within any link's field)";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f mm", m * 1e3);
  return buf;
}

std::string speed_run_name(double speed) {
  return "v" + std::to_string(static_cast<int>(std::lround(speed * 1000))) + "mm_s";
}

TrackingRun run_tracking(const ScenarioOptions& opt, const std::string& name, const std::vector<MapPoint>& cloud,
                         const std::vector<Waypoint>& path, double speed, const JointVec& parked) {
  TrackingRun tr;
  tr.run.name = name;
  tr.speed = speed;
  runtime::AppParams params = default_app_params();
  params.controller.q_initial = parked;
  params.path_speed = speed;
  const SimBoardParams board = board_parked_at(opt, parked);
  SimWorld world(run_options(opt, name), cloud, params, &board);

  PathLegs legs(world, {PathLeg{path, 200 * kMs}});
  world.script = [&legs](Nanoseconds now) { legs.tick(now); };
  double speed_error = 0.0, speed_sum = 0.0, angle_sum = 0.0;
  legs.on_leg_end = [&tr](std::size_t, Nanoseconds) { tr.finished = true; };
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i].position - path[i - 1].position).norm();
  const Nanoseconds limit = BringUp{}.first_request + static_cast<Nanoseconds>((length / speed + 3.0) * 1e9);
  world.run(limit, [&](Nanoseconds now) {
    if (legs.phase() != PathLegs::Phase::Moving || world.app->state() != SafetyState::PathFollow) return legs.done();
    const PathTarget t = world.app->path().current();
    if (t.finished || now - legs.leg_started_at() <= kS) return false;
    const StepOutput& o = world.app->step_output();
    speed_error += std::abs(o.end_effector_speed - speed);
    speed_sum += o.end_effector_speed;
    const double a = angle_between(o.end_effector.R.col(2), t.target.direction);
    angle_sum += a;
    tr.max_angle_error = std::max(tr.max_angle_error, a);
    tr.max_position_error = std::max(tr.max_position_error, (o.end_effector.p - t.target.position).norm());
    ++tr.samples;
    return false;
  });
  tr.run.obstacle_seen = world.app->stats().min_clearance < 1e8;
  world.finish(tr.run.summary);
  tr.run.summary.path_length_m = world.app->path().length();
  tr.run.summary.path_completed_m = world.app->path().current().arc_length;
  for (const std::string& f : legs.failures) tr.run.summary.failures.push_back(f);
  if (tr.samples > 0) {
    const double n = static_cast<double>(tr.samples);
    tr.mean_speed_error = speed_error / n;
    tr.mean_speed = speed_sum / n;
    tr.mean_angle_error = angle_sum / n;
  }
  return tr;
}

void combine_tracking_runs(const ScenarioOptions& opt, const std::vector<TrackingRun>& runs,
                           const std::string& path_word, ScenarioSummary& sum) {
  std::vector<RunResult> results;
  for (const TrackingRun& r : runs) results.push_back(r.run);
  combine_runs(opt, results, sum);
  for (const TrackingRun& r : runs) {
    if (!r.finished) sum.failures.push_back(r.run.name + ": the " + path_word + " was not followed to its end");
    if (r.samples == 0) sum.failures.push_back(r.run.name + ": nothing measured (the run never moved past 1 s)");
    // Each run's figures in summary.json (the README is written from them); NaN where nothing was measured.
    const double none = std::nan("");
    const bool measured = r.samples > 0;
    sum.figures.emplace_back(r.run.name + ".mean_speed_mm_s", measured ? r.mean_speed * 1e3 : none);
    sum.figures.emplace_back(r.run.name + ".mean_speed_error_mm_s", measured ? r.mean_speed_error * 1e3 : none);
    sum.figures.emplace_back(r.run.name + ".mean_angle_error_deg", measured ? r.mean_angle_error / kDegToRad : none);
    sum.figures.emplace_back(r.run.name + ".max_angle_error_deg", measured ? r.max_angle_error / kDegToRad : none);
    sum.figures.emplace_back(r.run.name + ".max_position_error_mm", measured ? r.max_position_error * 1e3 : none);
  }
}

}  // namespace vf2::hil::figs
