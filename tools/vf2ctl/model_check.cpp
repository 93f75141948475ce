// vf2ctl robot check-model: the comparison and the single-parameter explanation (model_check.hpp).
//
// The residual of a model is, per pose, the flange position difference (m) and the rotation between the
// two flange frames as a rotation vector times a 0.5 m lever arm. Each candidate parameter is fitted
// alone by a few Gauss–Newton steps on that residual (a numeric derivative; the model is smooth in every
// continuous parameter), and candidates are ranked by what is left. Two candidates whose derivatives point
// the same way (|cos| > 0.999) cannot be told apart by these poses and are reported together.
#include "model_check.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Dense>

#include "vf2/core/kinematics.hpp"

namespace vf2ctl {
namespace {

constexpr double kRadToDeg = 180.0 / vf2::kPi;

enum class Kind { FrameA, FrameB, FrameTheta, FrameAlpha, JointZero, JointSign };

struct Candidate {
  Kind kind;
  int index;  // frame number (1-based) or joint index (0-based)
};

struct Trial {
  vf2::RobotModel model;
  vf2::config::RobotLinkConfig link;
};

std::string name_of(const Candidate& c) {
  switch (c.kind) {
    case Kind::FrameA: return "frame " + std::to_string(c.index) + " a";
    case Kind::FrameB: return "frame " + std::to_string(c.index) + " b";
    case Kind::FrameTheta: return "frame " + std::to_string(c.index) + " theta";
    case Kind::FrameAlpha: return "frame " + std::to_string(c.index) + " alpha";
    case Kind::JointZero: return "J" + std::to_string(c.index + 1) + " zero";
    case Kind::JointSign: return "J" + std::to_string(c.index + 1) + " sign";
  }
  return "?";
}

std::string key_of(const Candidate& c) {
  const std::string frame = "robot.frames[" + std::to_string(c.index - 1) + "].";
  switch (c.kind) {
    case Kind::FrameA: return frame + "a_mm";
    case Kind::FrameB: return frame + "b_mm";
    case Kind::FrameTheta: return frame + "theta_deg";
    case Kind::FrameAlpha: return frame + "alpha_deg";
    case Kind::JointZero: return "robot_link.joint_zero_deg[" + std::to_string(c.index) + "]";
    case Kind::JointSign: return "robot_link.joint_sign[" + std::to_string(c.index) + "]";
  }
  return "?";
}

const char* unit_of(Kind k) {
  switch (k) {
    case Kind::FrameA:
    case Kind::FrameB: return "mm";
    case Kind::FrameTheta:
    case Kind::FrameAlpha:
    case Kind::JointZero: return "deg";
    case Kind::JointSign: return "";
  }
  return "";
}

// The parameter's value in SI (m, rad, ±1) and a setter.
double& slot(Trial& t, const Candidate& c) {
  switch (c.kind) {
    case Kind::FrameA: return t.model.frames[static_cast<std::size_t>(c.index - 1)].a;
    case Kind::FrameB: return t.model.frames[static_cast<std::size_t>(c.index - 1)].b;
    case Kind::FrameTheta: return t.model.frames[static_cast<std::size_t>(c.index - 1)].theta;
    case Kind::FrameAlpha: return t.model.frames[static_cast<std::size_t>(c.index - 1)].alpha;
    case Kind::JointZero: return t.link.joint_zero_rad[static_cast<std::size_t>(c.index)];
    case Kind::JointSign: return t.link.joint_sign[static_cast<std::size_t>(c.index)];
  }
  return t.link.joint_zero_rad[0];
}

double display(Kind k, double si) {
  switch (k) {
    case Kind::FrameA:
    case Kind::FrameB: return si * 1e3;
    case Kind::FrameTheta:
    case Kind::FrameAlpha:
    case Kind::JointZero: return si * kRadToDeg;
    case Kind::JointSign: return si;
  }
  return si;
}

// Flange pose of the model at the controller's joints (base frame = identity).
std::optional<vf2::Pose> model_flange(const Trial& t, int flange_frame, const std::array<double, 6>& q_controller) {
  vf2::JointVec q = vf2::JointVec::Zero();
  for (std::size_t j = 0; j < 6; ++j)
    q[static_cast<Eigen::Index>(j)] = vf2::config::model_joint(t.link, j, q_controller[j]);
  vf2::RobotModel chain = t.model;
  chain.base = vf2::Pose{};
  vf2::FrameSet fk;
  if (vf2::forward_kinematics(chain, q, fk) != vf2::Status::Ok || flange_frame < 1 || flange_frame > fk.count)
    return std::nullopt;
  return fk[flange_frame];
}

vf2::Vec3 rotation_vector(const vf2::Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

// 6 numbers per pose; empty when the model cannot be evaluated.
std::vector<double> residual(const Trial& t, int flange_frame, std::span<const ModelCheckPose> poses) {
  std::vector<double> r;
  r.reserve(poses.size() * 6);
  for (const ModelCheckPose& p : poses) {
    const auto f = model_flange(t, flange_frame, p.q_controller);
    if (!f) return {};
    const vf2::Vec3 dp = f->p - p.controller_flange.p;
    const vf2::Vec3 dr = rotation_vector(f->R * p.controller_flange.R.transpose()) * kOrientationLeverArm_m;
    for (int i = 0; i < 3; ++i) r.push_back(dp[i]);
    for (int i = 0; i < 3; ++i) r.push_back(dr[i]);
  }
  return r;
}

double rms_mm(const std::vector<double>& r, std::size_t pose_count) {
  if (r.empty() || pose_count == 0) return 1e300;
  double sum = 0.0;
  for (double v : r) sum += v * v;
  return 1e3 * std::sqrt(sum / static_cast<double>(pose_count));
}

std::vector<double> derivative(const Trial& base, const Candidate& c, int flange_frame,
                               std::span<const ModelCheckPose> poses) {
  constexpr double h = 1e-6;  // m or rad
  Trial plus = base, minus = base;
  slot(plus, c) += h;
  slot(minus, c) -= h;
  const auto rp = residual(plus, flange_frame, poses);
  const auto rm = residual(minus, flange_frame, poses);
  if (rp.empty() || rm.empty() || rp.size() != rm.size()) return {};
  std::vector<double> g(rp.size());
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = (rp[i] - rm[i]) / (2 * h);
  return g;
}

struct Fit {
  Trial trial;
  double rms_mm = 1e300;
  std::vector<double> gradient;  // at the starting model, for telling candidates apart
};

Fit fit_one(const Trial& start, const Candidate& c, int flange_frame, std::span<const ModelCheckPose> poses) {
  Fit fit{start, rms_mm(residual(start, flange_frame, poses), poses.size()), {}};
  if (c.kind == Kind::JointSign) {
    Trial flipped = start;
    slot(flipped, c) = -slot(flipped, c);
    fit.trial = flipped;
    fit.rms_mm = rms_mm(residual(flipped, flange_frame, poses), poses.size());
    return fit;
  }
  fit.gradient = derivative(start, c, flange_frame, poses);
  Trial t = start;
  for (int step = 0; step < 8; ++step) {  // Gauss–Newton on one parameter
    const auto r = residual(t, flange_frame, poses);
    const auto g = step == 0 ? fit.gradient : derivative(t, c, flange_frame, poses);
    if (r.empty() || g.size() != r.size()) break;
    double gg = 0.0, gr = 0.0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      gg += g[i] * g[i];
      gr += g[i] * r[i];
    }
    if (gg < 1e-12) break;  // the parameter does not move the flange at these poses
    slot(t, c) -= gr / gg;
    if (std::abs(gr / gg) < 1e-9) break;
  }
  const double after = rms_mm(residual(t, flange_frame, poses), poses.size());
  if (after < fit.rms_mm) {
    fit.trial = t;
    fit.rms_mm = after;
  }
  return fit;
}

// Several candidates fitted together (Gauss–Newton, numeric Jacobian): a sign is flipped once at the
// start, every continuous parameter is a column.
Fit fit_many(const Trial& start, const std::vector<Candidate>& chosen, int flange_frame,
             std::span<const ModelCheckPose> poses) {
  Trial t = start;
  std::vector<Candidate> columns;
  for (const Candidate& c : chosen) {
    if (c.kind == Kind::JointSign) slot(t, c) = -slot(t, c);
    else columns.push_back(c);
  }
  for (int step = 0; step < 10 && !columns.empty(); ++step) {
    const auto r = residual(t, flange_frame, poses);
    if (r.empty()) break;
    Eigen::MatrixXd J(static_cast<Eigen::Index>(r.size()), static_cast<Eigen::Index>(columns.size()));
    bool ok = true;
    for (std::size_t k = 0; k < columns.size() && ok; ++k) {
      const auto g = derivative(t, columns[k], flange_frame, poses);
      ok = g.size() == r.size();
      for (std::size_t i = 0; ok && i < g.size(); ++i) J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = g[i];
    }
    if (!ok) break;
    const Eigen::VectorXd rv = Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
    const Eigen::VectorXd delta = J.completeOrthogonalDecomposition().solve(rv);
    for (std::size_t k = 0; k < columns.size(); ++k) slot(t, columns[k]) -= delta[static_cast<Eigen::Index>(k)];
    if (delta.norm() < 1e-10) break;
  }
  return Fit{t, rms_mm(residual(t, flange_frame, poses), poses.size()), {}};
}

double cosine(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || a.size() != b.size()) return 0.0;
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += a[i] * b[i];
    aa += a[i] * a[i];
    bb += b[i] * b[i];
  }
  return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0.0;
}

// Joint zeros and signs first: where two candidates explain the poses equally, the earlier one is named
// and the other listed as equally likely — and a controller's joint convention is the likelier cause on
// site than a wrong fixed angle in the table.
std::vector<Candidate> candidates(const vf2::RobotModel& m, int flange_frame) {
  std::vector<Candidate> out;
  for (int j = 0; j < 6; ++j) out.push_back({Kind::JointZero, j});
  for (int j = 0; j < 6; ++j) out.push_back({Kind::JointSign, j});
  for (int f = 1; f <= std::min(flange_frame, m.frame_count); ++f) {
    const vf2::FrameSpec& spec = m.frames[static_cast<std::size_t>(f - 1)];
    out.push_back({Kind::FrameA, f});
    if (spec.slot != vf2::JointSlot::B) out.push_back({Kind::FrameB, f});
    // A joint's own angle offset is its zero: tried as robot_link.joint_zero_deg (the controller's convention).
    if (spec.slot != vf2::JointSlot::Theta) out.push_back({Kind::FrameTheta, f});
    if (spec.slot != vf2::JointSlot::Alpha) out.push_back({Kind::FrameAlpha, f});
  }
  return out;
}

ParameterFix describe(const Candidate& c, const Trial& before, const Fit& fit) {
  Trial b = before, a = fit.trial;
  ParameterFix fix;
  fix.name = name_of(c);
  fix.key = key_of(c);
  fix.unit = unit_of(c.kind);
  fix.current = display(c.kind, slot(b, c));
  fix.suggested = display(c.kind, slot(a, c));
  fix.rms_after_mm = fit.rms_mm;
  return fix;
}

}  // namespace

ModelCheckResult check_model(const vf2::RobotModel& model, const vf2::config::RobotLinkConfig& link, int flange_frame,
                             std::span<const ModelCheckPose> poses, ModelCheckTolerance tolerance) {
  ModelCheckResult out;
  const Trial start{model, link};
  bool all_within = !poses.empty();
  for (const ModelCheckPose& p : poses) {
    PoseDifference d;
    const auto f = model_flange(start, flange_frame, p.q_controller);
    if (!f) {
      all_within = false;
      out.poses.push_back(d);
      continue;
    }
    d.position_m = f->p - p.controller_flange.p;
    d.position_norm_m = d.position_m.norm();
    const double c = std::clamp(f->R.col(2).dot(p.controller_flange.R.col(2)), -1.0, 1.0);
    d.approach_deg = std::acos(c) * kRadToDeg;
    d.rotation_deg = Eigen::AngleAxisd(f->R * p.controller_flange.R.transpose()).angle() * kRadToDeg;
    out.max_position_mm = std::max(out.max_position_mm, d.position_norm_m * 1e3);
    out.max_rotation_deg = std::max(out.max_rotation_deg, d.rotation_deg);
    all_within = all_within && d.position_norm_m * 1e3 <= tolerance.position_mm && d.rotation_deg <= tolerance.rotation_deg;
    out.poses.push_back(d);
  }
  out.within_tolerance = all_within;
  out.rms_mm = rms_mm(residual(start, flange_frame, poses), poses.size());
  out.rms_after_combined_mm = out.rms_mm;
  if (out.within_tolerance || poses.size() < 3) return out;

  // Every candidate alone, ranked by what it leaves.
  const auto cands = candidates(model, flange_frame);
  std::vector<Fit> fits;
  fits.reserve(cands.size());
  for (const Candidate& c : cands) fits.push_back(fit_one(start, c, flange_frame, poses));
  std::vector<std::size_t> order(cands.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return fits[a].rms_mm < fits[b].rms_mm; });
  std::vector<bool> reported(cands.size(), false);
  for (std::size_t k : order) {
    if (out.best_single.size() == 3) break;
    if (reported[k] || fits[k].rms_mm >= out.rms_mm * 0.999) continue;
    // The group of candidates these poses cannot tell from k (parallel effect, the same result up to the
    // wire's rounding); the first in candidate order is named, the others listed.
    std::vector<std::size_t> group{k};
    for (std::size_t other : order) {
      if (other == k || reported[other]) continue;
      const bool parallel = std::abs(cosine(fits[k].gradient, fits[other].gradient)) > 0.999;
      const bool same_result = std::abs(fits[other].rms_mm - fits[k].rms_mm) <= std::max(0.01, 0.02 * fits[k].rms_mm);
      if (parallel && same_result) group.push_back(other);
    }
    std::sort(group.begin(), group.end());
    ParameterFix fix = describe(cands[group.front()], start, fits[group.front()]);
    for (std::size_t g : group) {
      reported[g] = true;
      if (g != group.front()) fix.equally_likely.push_back(name_of(cands[g]) + " (" + key_of(cands[g]) + ")");
    }
    out.best_single.push_back(std::move(fix));
  }

  // Greedy (orthogonal matching pursuit): add the candidate that, fitted together with the ones already
  // chosen, leaves the least; stop within tolerance, when nothing helps by 20 %, or at four.
  std::vector<Candidate> chosen;
  std::vector<bool> used(cands.size(), false);
  Fit current{start, out.rms_mm, {}};
  for (int round = 0; round < 4 && current.rms_mm > tolerance.position_mm * 0.1; ++round) {
    std::optional<std::size_t> best;
    Fit best_fit = current;
    for (std::size_t i = 0; i < cands.size(); ++i) {
      if (used[i]) continue;
      auto trial = chosen;
      trial.push_back(cands[i]);
      Fit f = fit_many(start, trial, flange_frame, poses);
      if (f.rms_mm < best_fit.rms_mm * 0.8 && f.rms_mm < best_fit.rms_mm - 0.005) {
        best = i;
        best_fit = std::move(f);
      }
    }
    if (!best) break;
    used[*best] = true;
    chosen.push_back(cands[*best]);
    current = std::move(best_fit);
  }
  // A parameter chosen early can become unnecessary once later ones are in (it stood in for one of them):
  // drop those the joint fit left unchanged, and fit the rest again.
  std::vector<Candidate> kept;
  for (const Candidate& c : chosen) {
    Trial before = start, after = current.trial;
    if (c.kind == Kind::JointSign || std::abs(display(c.kind, slot(after, c) - slot(before, c))) > 1e-4) kept.push_back(c);
  }
  if (kept.size() != chosen.size() && !kept.empty()) current = fit_many(start, kept, flange_frame, poses);
  for (const Candidate& c : kept) {
    ParameterFix fix = describe(c, start, current);
    const auto g = derivative(start, c, flange_frame, poses);
    for (const Candidate& other : cands) {
      if (other.kind == c.kind && other.index == c.index) continue;
      if (other.kind == Kind::JointSign || c.kind == Kind::JointSign) continue;
      if (std::abs(cosine(g, derivative(start, other, flange_frame, poses))) > 0.999)
        fix.equally_likely.push_back(name_of(other) + " (" + key_of(other) + ")");
    }
    out.combined.push_back(std::move(fix));
  }
  out.rms_after_combined_mm = current.rms_mm;
  return out;
}

std::vector<std::array<double, 6>> builtin_check_poses_deg() {
  // Every joint at two or more values of either sign; J5 kept ≥ 20° from 0 (the wrist singularity, where
  // J4 and J6 cannot be told apart); within Table 3.1's limits with ≥ 20° to spare.
  return {
      {0, 0, 90, 0, 45, 0},        {30, 10, 60, 30, -45, 60},    {-30, 25, 45, -45, 30, -90},
      {45, -15, 100, 60, 60, 30},  {-45, 35, 30, -60, -60, 120}, {15, -25, 120, 50, 40, -45},
      {-15, 15, 75, -30, -30, 150}, {60, 5, 50, 45, 55, -120},
  };
}

}  // namespace vf2ctl
