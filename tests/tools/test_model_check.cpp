// vf2ctl robot check-model's analysis (tools/vf2ctl/model_check.cpp): a "true robot" that differs from
// our model in one known parameter must be found — the parameter named and its value recovered — and a
// true robot equal to the model must pass without any suggestion (the negative control).
#include <catch2/catch.hpp>

#include <algorithm>

#include "model_check.hpp"
#include "vf2/core/kinematics.hpp"

using vf2ctl::ModelCheckPose;

namespace {
constexpr double kDeg = vf2::kDegToRad;

// What the controller would report at the built-in poses if it were `truth` (its joints its own readings).
std::vector<ModelCheckPose> measure(const vf2::RobotModel& truth) {
  std::vector<ModelCheckPose> out;
  for (const auto& deg : vf2ctl::builtin_check_poses_deg()) {
    ModelCheckPose p;
    vf2::JointVec q = vf2::JointVec::Zero();
    for (std::size_t j = 0; j < 6; ++j) {
      p.q_controller[j] = deg[j] * kDeg;
      q[static_cast<Eigen::Index>(j)] = p.q_controller[j];
    }
    vf2::RobotModel chain = truth;
    chain.base = vf2::Pose{};
    vf2::FrameSet fk;
    REQUIRE(vf2::forward_kinematics(chain, q, fk) == vf2::Status::Ok);
    p.controller_flange = fk[10];
    out.push_back(p);
  }
  return out;
}

bool names(const vf2ctl::ParameterFix& fix, const std::string& name) {
  if (fix.name == name) return true;
  return std::any_of(fix.equally_likely.begin(), fix.equally_likely.end(),
                     [&](const std::string& s) { return s.rfind(name + " (", 0) == 0; });
}
}  // namespace

TEST_CASE("check-model: the built-in poses are inside the model's joint limits with 20 degrees to spare") {
  const vf2::RobotModel m = vf2::thesis_vm6083_model();
  for (const auto& deg : vf2ctl::builtin_check_poses_deg())
    for (std::size_t j = 0; j < 6; ++j) {
      CHECK(deg[j] * kDeg >= m.joints[j].min + 20 * kDeg);
      CHECK(deg[j] * kDeg <= m.joints[j].max - 20 * kDeg);
    }
}

TEST_CASE("check-model: a robot equal to the model passes with nothing to fix (negative control)") {
  const vf2::RobotModel m = vf2::thesis_vm6083_model();
  const auto poses = measure(m);
  const auto r = vf2ctl::check_model(m, {}, 10, poses);
  CHECK(r.within_tolerance);
  CHECK(r.max_position_mm < 1e-6);
  CHECK(r.best_single.empty());
  CHECK(r.combined.empty());
}

TEST_CASE("check-model: a frame height 10 mm off is found, with the frames the poses cannot tell apart") {
  const vf2::RobotModel m = vf2::thesis_vm6083_model();
  vf2::RobotModel truth = m;
  truth.frames[1].b += 0.010;  // frame 2: 195 mm where the model says 185
  const auto r = vf2ctl::check_model(m, {}, 10, measure(truth));
  CHECK_FALSE(r.within_tolerance);
  CHECK(r.max_position_mm == Approx(10.0).margin(1e-6));  // a pure lift: the same 10 mm at every pose
  REQUIRE_FALSE(r.best_single.empty());
  const auto& best = r.best_single.front();
  CHECK(names(best, "frame 2 b"));
  CHECK(names(best, "frame 1 b"));  // both lift everything above them: these poses cannot tell them apart
  CHECK(best.suggested - best.current == Approx(10.0).margin(1e-3));
  CHECK(best.rms_after_mm < 1e-3);
  REQUIRE(r.combined.size() == 1);
  CHECK(r.rms_after_combined_mm < 1e-3);
}

TEST_CASE("check-model: a J2 zero 3 degrees off is found as robot_link.joint_zero_deg[1], and the fix works") {
  const vf2::RobotModel m = vf2::thesis_vm6083_model();
  vf2::RobotModel truth = m;
  truth.frames[3].alpha += 3.0 * kDeg;  // frame 4 carries J2 (alpha4 = q2 - 90°): the controller's zero differs
  const auto poses = measure(truth);
  const auto r = vf2ctl::check_model(m, {}, 10, poses);
  CHECK_FALSE(r.within_tolerance);
  REQUIRE_FALSE(r.best_single.empty());
  const auto& best = r.best_single.front();
  CHECK(best.name == "J2 zero");
  CHECK(best.key == "robot_link.joint_zero_deg[1]");
  CHECK(best.unit == "deg");
  CHECK(best.current == 0.0);
  CHECK(best.suggested == Approx(-3.0).margin(1e-4));  // q_model = q_controller - zero: the controller reads 3° less
  CHECK(best.rms_after_mm < 1e-3);
  // Applied in [robot_link], the same measurements now agree with the model.
  vf2::config::RobotLinkConfig link;
  link.joint_zero_rad[1] = best.suggested * kDeg;
  CHECK(vf2ctl::check_model(m, link, 10, poses).within_tolerance);
}

TEST_CASE("check-model: a joint counted the other way is found as its sign") {
  const vf2::RobotModel m = vf2::thesis_vm6083_model();
  vf2::RobotModel truth = m;
  truth.frames[5].sign = -1.0;  // frame 6 carries J3
  const auto poses = measure(truth);
  const auto r = vf2ctl::check_model(m, {}, 10, poses);
  REQUIRE_FALSE(r.best_single.empty());
  CHECK(r.best_single.front().name == "J3 sign");
  CHECK(r.best_single.front().suggested == -1.0);
  vf2::config::RobotLinkConfig link;
  link.joint_sign[2] = -1.0;
  CHECK(vf2ctl::check_model(m, link, 10, poses).within_tolerance);
}

TEST_CASE("check-model: two wrong parameters are both found by the greedy combination") {
  const vf2::RobotModel m = vf2::thesis_vm6083_model();
  vf2::RobotModel truth = m;
  truth.frames[2].b += 0.008;           // frame 3: the shoulder's forward offset 188 mm
  truth.frames[5].alpha -= 2.0 * kDeg;  // J3 zero
  const auto r = vf2ctl::check_model(m, {}, 10, measure(truth));
  CHECK(r.rms_after_combined_mm < 0.05);
  REQUIRE(r.combined.size() == 2);
  const auto has = [&](const std::string& name) {
    return std::any_of(r.combined.begin(), r.combined.end(), [&](const auto& f) { return names(f, name); });
  };
  CHECK(has("J3 zero"));
  CHECK(has("frame 3 b"));
  // The upper arm's fixed angle (frame 5 alpha) turns about an axis through the J3 axis: the same motion
  // as J3's zero, which these (or any) poses cannot tell apart. It is listed, not hidden.
  for (const auto& f : r.combined)
    if (f.name == "J3 zero") CHECK(names(f, "frame 5 alpha"));
}

TEST_CASE("check-model: fewer than three poses compare but do not guess") {
  const vf2::RobotModel m = vf2::thesis_vm6083_model();
  vf2::RobotModel truth = m;
  truth.frames[1].b += 0.010;
  auto poses = measure(truth);
  poses.resize(2);
  const auto r = vf2ctl::check_model(m, {}, 10, poses);
  CHECK_FALSE(r.within_tolerance);
  CHECK(r.best_single.empty());
}
