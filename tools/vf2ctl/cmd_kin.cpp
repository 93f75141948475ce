// vf2ctl kin fk [--config FILE] q1 … q7
// World pose of every frame of the model at the given joints (degrees for revolute joints, mm for
// prismatic), as JSON: positions in mm, rotation matrices row by row. Used at commissioning to compare
// the model with the teach pendant.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "config_file.hpp"
#include "vf2/core/kinematics.hpp"
#include "vf2/tools/json_out.hpp"

namespace vf2ctl {
namespace {

// "position_mm" to 0.1 µm, "rotation" row by row to 1e-9 (the digits that carry information).
void add_pose(vf2::tools::Json& frame, const vf2::Pose& p) {
  using vf2::tools::rounded;
  frame["position_mm"] = {rounded(p.p.x() * 1e3, 4), rounded(p.p.y() * 1e3, 4), rounded(p.p.z() * 1e3, 4)};
  vf2::tools::Json rows = vf2::tools::Json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({rounded(p.R(r, 0), 9), rounded(p.R(r, 1), 9), rounded(p.R(r, 2), 9)});
  frame["rotation"] = std::move(rows);
}

int run_fk(const std::string& config_path, const std::vector<double>& values) {
  if (values.size() != static_cast<std::size_t>(vf2::kJoints)) {
    std::fprintf(stderr, "vf2ctl kin fk: expected %d joint values (q1..q6 in degrees, q7 in mm), got %zu\n",
                 vf2::kJoints, values.size());
    return kExitUsage;
  }
  const auto cfg = load_config_file(config_path);
  if (!cfg) return kExitFailed;
  const vf2::RobotModel& m = cfg->robot;
  vf2::JointVec q;
  bool within = true;
  std::string outside;
  for (int j = 0; j < vf2::kJoints; ++j) {
    const auto& spec = m.joints[static_cast<std::size_t>(j)];
    const double unit = spec.type == vf2::JointType::Revolute ? vf2::kDegToRad : vf2::kMmToM;
    q[j] = values[static_cast<std::size_t>(j)] * unit;
    if (!std::isfinite(q[j])) {
      std::fprintf(stderr, "vf2ctl kin fk: q%d is not a finite number\n", j + 1);
      return kExitUsage;
    }
    if (q[j] < spec.min || q[j] > spec.max) {
      within = false;
      // The value as typed and the limits in the same unit ([robot.joints], rounded to what the file can hold).
      const char* u = spec.type == vf2::JointType::Revolute ? "deg" : "mm";
      auto lim = [&](double si) { return vf2::config::echo_number(std::round(si / unit * 1e6) / 1e6); };
      outside += "vf2ctl kin fk: warning: q" + std::to_string(j + 1) + " = " +
                 vf2::config::echo_number(values[static_cast<std::size_t>(j)]) + " " + u + " is outside the joint limits [" +
                 lim(spec.min) + ", " + lim(spec.max) + "] " + u + " of J" + std::to_string(j + 1) + "\n";
    }
  }
  vf2::FrameSet fk;
  if (vf2::forward_kinematics(m, q, fk) != vf2::Status::Ok) {
    std::fprintf(stderr, "vf2ctl kin fk: forward kinematics failed\n");
    return kExitFailed;
  }
  if (!within) std::fputs(outside.c_str(), stderr);
  vf2::tools::Json frames = vf2::tools::Json::array();
  for (int k = 0; k <= m.frame_count; ++k) {
    vf2::tools::Json f{{"frame", k}};
    add_pose(f, fk[k]);
    frames.push_back(std::move(f));
  }
  vf2::tools::Json end{{"frame", m.end_effector_frame}};
  add_pose(end, fk[m.end_effector_frame]);
  const vf2::Vec3 n = vf2::end_effector_direction(m, fk);
  end["direction"] = {vf2::tools::rounded(n.x(), 9), vf2::tools::rounded(n.y(), 9), vf2::tools::rounded(n.z(), 9)};
  const vf2::tools::Json doc{{"config", config_path.empty() ? "<built-in default>" : config_path},
                             {"joints", values},
                             {"within_limits", within},
                             {"frames", std::move(frames)},
                             {"end_effector", std::move(end)}};
  std::printf("%s\n", vf2::tools::json_text(doc).c_str());
  return kExitOk;
}

const Registrar kin_registrar([](CLI::App& app, int& exit_code) {
  CLI::App* kin = app.add_subcommand("kin", "kinematics diagnostics");
  kin->require_subcommand(1);
  CLI::App* fk = kin->add_subcommand("fk", "world pose of every frame at joints q1..q6 (deg) and q7 (mm), as JSON");
  auto config = std::make_shared<std::string>();
  auto values = std::make_shared<std::vector<double>>();
  fk->add_option("--config", *config, "configuration file (default: the built-in thesis model)");
  fk->add_option("q", *values, "joint values: q1 … q6 in degrees, q7 (stream length) in mm")->required()->expected(-1);
  fk->callback([config, values, &exit_code] { exit_code = run_fk(*config, *values); });
});

}  // namespace
}  // namespace vf2ctl
