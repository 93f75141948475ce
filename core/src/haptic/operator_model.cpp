#include "vf2/core/haptic/operator_model.hpp"

#include <algorithm>
#include <cmath>

namespace vf2::haptic {

Status OperatorModel::configure(const OperatorModelParams& p) {
  p_ = p;
  const TaskPathParams& t = p.path;
  if (!(t.axis_u.norm() > 0.0) || !(t.axis_v.norm() > 0.0)) return Status::InvalidArgument;
  u_ = t.axis_u.normalized();
  v_ = (t.axis_v - u_ * u_.dot(t.axis_v));
  if (!(v_.norm() > 1e-9)) return Status::InvalidArgument;
  v_.normalize();
  normal_ = u_.cross(v_);
  vertex_count_ = 0;
  length_ = 0.0;
  switch (t.kind) {
    case TaskPathKind::CircularTrack:
      if (!(t.radius_m > 0.0)) return Status::InvalidArgument;
      length_ = 2.0 * kPi * t.radius_m;
      break;
    case TaskPathKind::IBeamRaster: {
      if (!(t.raster_width_m > 0.0) || !(t.raster_height_m >= 0.0) || !(t.raster_pitch_m > 0.0))
        return Status::InvalidArgument;
      const double passes_d = std::floor(t.raster_height_m / t.raster_pitch_m + 1e-9) + 1.0;
      if (passes_d * 2.0 > static_cast<double>(kMaxPathVertices)) return Status::InvalidArgument;
      const auto passes = static_cast<std::size_t>(passes_d);
      for (std::size_t k = 0; k < passes; ++k) {
        const double y = static_cast<double>(k) * t.raster_pitch_m;
        const bool forward = (k % 2) == 0;  // boustrophedon
        vertices_[vertex_count_++] = t.centre_m + u_ * (forward ? 0.0 : t.raster_width_m) + v_ * y;
        vertices_[vertex_count_++] = t.centre_m + u_ * (forward ? t.raster_width_m : 0.0) + v_ * y;
      }
      break;
    }
    case TaskPathKind::PointToPoint:
      if (t.waypoint_count < 2 || t.waypoint_count > kMaxPathVertices) return Status::InvalidArgument;
      for (std::size_t k = 0; k < t.waypoint_count; ++k)
        vertices_[vertex_count_++] = t.centre_m + u_ * t.waypoints_uv[k].x() + v_ * t.waypoints_uv[k].y();
      break;
  }
  if (vertex_count_ > 0) {
    cumulative_[0] = 0.0;
    for (std::size_t k = 1; k < vertex_count_; ++k)
      cumulative_[k] = cumulative_[k - 1] + (vertices_[k] - vertices_[k - 1]).norm();
    length_ = cumulative_[vertex_count_ - 1];
    if (!(length_ > 0.0)) return Status::InvalidArgument;
  }
  reset();
  return Status::Ok;
}

void OperatorModel::reset() {
  rng_.reseed(p_.seed);
  time_ = 0.0;
  s_ = 0.0;
  dwell_left_ = 0.0;
  next_vertex_ = 1;
  scatter_ = rng_.normal();  // start from the stationary distribution (scaled by σ_op on the first step)
  scatter_normal_ = rng_.normal();
  scatter_offset_.setZero();
  scatter_drive_.setZero();
  scatter_seeded_ = false;
  grip_.setZero();
  started_ = false;
  approach_length_ = 0.0;
  approach_s_ = 0.0;
}

void OperatorModel::hold_grip(const Vec3& grip_device) {
  if (grip_device.allFinite()) grip_ = grip_device;
}

std::size_t OperatorModel::segment_at(double s, double& local) const {
  std::size_t k = 1;
  while (k + 1 < vertex_count_ && cumulative_[k] < s) ++k;  // bounded by kMaxPathVertices
  local = s - cumulative_[k - 1];
  return k;
}

Vec3 OperatorModel::path_point(double s) const {
  const TaskPathParams& t = p_.path;
  if (t.kind == TaskPathKind::CircularTrack) {
    const double a = (t.clockwise ? -1.0 : 1.0) * s / t.radius_m;
    return t.centre_m + t.radius_m * (u_ * std::cos(a) + v_ * std::sin(a));
  }
  s = std::clamp(s, 0.0, length_);
  double local = 0.0;
  const std::size_t k = segment_at(s, local);
  const Vec3 d = vertices_[k] - vertices_[k - 1];
  const double len = d.norm();
  return len > 0.0 ? Vec3(vertices_[k - 1] + d * (local / len)) : vertices_[k];
}

Vec3 OperatorModel::path_tangent(double s) const {
  const TaskPathParams& t = p_.path;
  if (t.kind == TaskPathKind::CircularTrack) {
    const double sign = t.clockwise ? -1.0 : 1.0;
    const double a = sign * s / t.radius_m;
    return sign * (-u_ * std::sin(a) + v_ * std::cos(a));
  }
  double local = 0.0;
  const std::size_t k = segment_at(std::clamp(s, 0.0, length_), local);
  return (vertices_[k] - vertices_[k - 1]).normalized();
}

double OperatorModel::preferred_speed() const {
  // (5.22) with σ = 0: the steering-law speed for the path width and control scale.
  const double v = p_.speed_factor * steering_speed(p_.xhm.b_s, p_.xhm.G_x, p_.path.width_m, p_.xhm.Z_ac, 0.0);
  return std::min(v, p_.max_speed_m_per_s);
}

double OperatorModel::scatter_sigma(double v, double F) const {
  const double speed_term = p_.xhm.b_s * v / (p_.xhm.G_x * p_.xhm.Z_ac);  // (5.22) solved for σ
  return speed_term + xhm_sigma(p_.xhm, F, v);                            // + (5.19)
}

OperatorOutput OperatorModel::step(const OperatorInput& in, double dt) {
  OperatorOutput out;
  const bool ok_input = in.felt_force_device.allFinite() && in.R_world_from_device.allFinite() &&
                        in.origin_world.allFinite() && std::isfinite(in.k_sc) && in.k_sc > 0.0 &&
                        std::isfinite(dt) && dt > 0.0;
  const Vec3 felt = ok_input ? in.felt_force_device : Vec3::Zero();
  const double k_sc = ok_input ? in.k_sc : 1.0;
  if (!ok_input) dt = 0.0;  // hold everything, keep the grip where it is

  if (ok_input && !started_) {
    // The hand starts where it holds the grip: the cursor it sees is origin + k_sc·R·grip (4.25). If
    // the path starts elsewhere the operator first moves the cursor there (a hand cannot teleport).
    started_ = true;
    approach_from_ = in.origin_world + k_sc * (in.R_world_from_device * grip_);
    const Vec3 to = path_point(0.0);
    approach_length_ = (to - approach_from_).norm();
    approach_s_ = 0.0;
    if (approach_length_ > 1e-6) approach_dir_ = (to - approach_from_) / approach_length_;
    else approach_length_ = 0.0;
  }
  const bool approaching = approach_s_ < approach_length_;

  time_ += dt;
  const bool polyline = p_.path.kind != TaskPathKind::CircularTrack;
  const Vec3 tangent_world = approaching ? approach_dir_ : path_tangent(s_);
  const Vec3 tangent_device = in.R_world_from_device.transpose() * tangent_world;

  // Resistance along the motion slows the hand (see the header).
  out.opposing_force_N = std::max(0.0, -felt.dot(tangent_device));
  double v = 0.0;
  // The approach is a transit, not a steering task: the operator's top speed, not the steering law's.
  const double v_free = approaching ? p_.max_speed_m_per_s : preferred_speed();
  if (time_ > p_.start_delay_s && (approaching || (dwell_left_ <= 0.0 && !(polyline && s_ >= length_))))
    v = v_free * p_.push_force_N / (p_.push_force_N + out.opposing_force_N);
  if (approaching) {
    approach_s_ = std::min(approach_s_ + v * dt, approach_length_);  // the path starts on the next tick
  } else {
    if (dwell_left_ > 0.0) dwell_left_ -= dt;
    s_ += v * dt;
    if (polyline) {
      if (p_.path.kind == TaskPathKind::PointToPoint && next_vertex_ < vertex_count_ && s_ >= cumulative_[next_vertex_]) {
        s_ = cumulative_[next_vertex_];  // stop on the waypoint and dwell
        dwell_left_ = p_.path.dwell_s;
        ++next_vertex_;
      }
      s_ = std::min(s_, length_);
      out.finished = s_ >= length_ && dwell_left_ <= 0.0;
    } else if (s_ >= length_) {
      s_ -= length_;  // keep going round the track
    }
  }
  out.speed = v;
  out.approaching = approaching;

  // Scatter at the speed actually moved (see the header): the hand's offset, in metres, a smoothed
  // OU process driven across the motion (in the wall plane) and along the wall normal with the
  // intensity of σ_op. Stationary at a constant speed its deviation is σ_op; when σ_op changes (the hand
  // stops at a corner, starts again) or the direction turns, the offset follows continuously and at a
  // hand's pace (no white-noise velocity) — the hand does not jump.
  out.sigma_m = scatter_sigma(v, felt.norm());
  const Vec3 lateral_world = normal_.cross(tangent_world);  // in the wall plane, across the path
  if (dt > 0.0) {
    const double tau_c = p_.scatter_correlation_s, tau_s = std::max(0.0, p_.scatter_smoothing_s);
    if (!scatter_seeded_) {
      scatter_drive_ = out.sigma_m * (lateral_world * scatter_ + normal_ * scatter_normal_);
      scatter_offset_ = scatter_drive_;
      scatter_seeded_ = true;
    } else {
      // OU drive w (τ_c) through a first-order lag (τ_s): var(offset) = var(w)·τ_c/(τ_c + τ_s), so w is
      // driven √((τ_c + τ_s)/τ_c) stronger to keep the offset's deviation at σ_op.
      const double a = std::exp(-dt / tau_c);
      const double q = std::sqrt(1.0 - a * a) * std::sqrt((tau_c + tau_s) / tau_c);
      const double n_lateral = rng_.normal();
      const double n_normal = rng_.normal();
      scatter_drive_ = a * scatter_drive_ + q * out.sigma_m * (lateral_world * n_lateral + normal_ * n_normal);
      const double lag = tau_s > 0.0 ? 1.0 - std::exp(-dt / tau_s) : 1.0;
      scatter_offset_ += lag * (scatter_drive_ - scatter_offset_);
    }
  }
  out.path_point_world = approaching ? Vec3(approach_from_ + approach_dir_ * approach_s_) : path_point(s_);
  out.intent_world = out.path_point_world + scatter_offset_;

  // The aim brought to the device by the inverse of (4.25)–(4.26).
  if (dt > 0.0) grip_ = in.R_world_from_device.transpose() * (out.intent_world - in.origin_world) / k_sc;
  out.grip_device = grip_;
  return out;
}

}  // namespace vf2::haptic
