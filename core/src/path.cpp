#include "vf2/core/path.hpp"

#include <cmath>

namespace vf2 {

Status PathFollower::load(const Waypoint* points, std::size_t count, std::size_t* bad_index) {
  if (count < 2 || points == nullptr) {
    if (bad_index) *bad_index = 0;
    return Status::InvalidArgument;
  }
  if (count > kMaxWaypoints) {
    if (bad_index) *bad_index = kMaxWaypoints;
    return Status::CapacityExceeded;
  }
  for (std::size_t i = 0; i < count; ++i) {
    const Waypoint& w = points[i];
    if (!w.position.allFinite() || !w.direction.allFinite() || !std::isfinite(w.stream_length)) {
      if (bad_index) *bad_index = i;
      return Status::NonFiniteInput;
    }
    if (w.direction.norm() < 1e-9 || !(w.stream_length > 0.0)) {
      if (bad_index) *bad_index = i;
      return Status::InvalidArgument;
    }
  }
  for (std::size_t i = 0; i < count; ++i) {
    points_[i] = points[i];
    points_[i].direction.normalize();
    cumulative_[i] = i == 0 ? 0.0 : cumulative_[i - 1] + (points[i].position - points[i - 1].position).norm();
  }
  count_ = count;
  restart();
  return Status::Ok;
}

Status PathFollower::set_speed(double v) {
  if (!(std::isfinite(v) && v > 0.0)) return Status::InvalidArgument;
  speed_ = v;
  return Status::Ok;
}

PathTarget PathFollower::advance(double dt) {
  if (std::isfinite(dt) && dt > 0.0) s_ = std::fmin(s_ + speed_ * dt, length());
  // Move the segment cursor forward to the segment holding s_: bounded by the path size, and
  // amortised O(1) per tick since it never moves back.
  while (segment_ + 2 < count_ && cumulative_[segment_ + 1] < s_) ++segment_;
  return sample();
}

PathTarget PathFollower::sample() const {
  PathTarget t;
  if (count_ == 0) {
    t.finished = true;
    return t;
  }
  const std::size_t k = segment_;
  const Waypoint& a = points_[k];
  const Waypoint& b = points_[k + 1];
  const double len = cumulative_[k + 1] - cumulative_[k];
  const double f = len > 0.0 ? std::fmin(1.0, std::fmax(0.0, (s_ - cumulative_[k]) / len)) : 1.0;
  t.target.position = a.position + f * (b.position - a.position);
  Vec3 n = (1.0 - f) * a.direction + f * b.direction;
  t.target.direction = n.norm() > 1e-12 ? Vec3(n.normalized()) : b.direction;
  t.target.stream_length = a.stream_length + f * (b.stream_length - a.stream_length);
  t.arc_length = s_;
  t.finished = s_ >= length();
  return t;
}

std::size_t make_raster(const Vec3& corner, const Vec3& u, const Vec3& v, double width, double height, double step,
                        const Vec3& direction, double stream_length, Waypoint* out, std::size_t capacity) {
  if (out == nullptr || !(width > 0.0) || !(height >= 0.0) || !(step > 0.0) || u.norm() < 1e-12 || v.norm() < 1e-12)
    return 0;
  const Vec3 du = u.normalized(), dv = v.normalized();
  const auto rows = static_cast<std::size_t>(std::floor(height / step + 1e-9)) + 1;
  std::size_t n = 0;
  for (std::size_t r = 0; r < rows && n + 2 <= capacity; ++r) {
    const Vec3 row = corner + dv * (static_cast<double>(r) * step);
    const bool forward = r % 2 == 0;
    out[n++] = Waypoint{row + du * (forward ? 0.0 : width), direction, stream_length};
    out[n++] = Waypoint{row + du * (forward ? width : 0.0), direction, stream_length};
  }
  return n;
}

double footprint_row_spacing(double stream_length, double spread, double overlap) {
  if (!(stream_length > 0.0) || !(spread > 0.0 && spread < kPi) || !(overlap > -1.0 && overlap < 1.0)) return 0.0;
  return 2.0 * stream_length * std::tan(0.5 * spread) * (1.0 - overlap);
}

std::size_t make_coverage_raster(const Vec3& corner, const Vec3& u, const Vec3& v, double width, double height, double spread,
                                 double overlap, const Vec3& direction, double stream_length, Waypoint* out,
                                 std::size_t capacity, double* spacing) {
  const double max_spacing = footprint_row_spacing(stream_length, spread, overlap);
  if (spacing != nullptr) *spacing = 0.0;
  if (out == nullptr || !(max_spacing > 0.0) || !(width > 0.0) || !(height >= 0.0) || u.norm() < 1e-12 || v.norm() < 1e-12)
    return 0;
  // Rows on both edges and evenly between, no farther apart than the spacing; each row runs one footprint
  // radius beyond the region at both ends so the region's ends get a whole footprint's chord too.
  const double r = stream_length * std::tan(0.5 * spread);
  const auto intervals = static_cast<std::size_t>(std::ceil(height / max_spacing - 1e-9));
  const double step = intervals > 0 ? height / static_cast<double>(intervals) : 0.0;
  const Vec3 du = u.normalized(), dv = v.normalized();
  std::size_t n = 0;
  for (std::size_t row = 0; row <= intervals && n + 2 <= capacity; ++row) {
    const Vec3 start = corner + dv * (static_cast<double>(row) * step);
    const bool forward = row % 2 == 0;
    out[n++] = Waypoint{start + du * (forward ? -r : width + r), direction, stream_length};
    out[n++] = Waypoint{start + du * (forward ? width + r : -r), direction, stream_length};
  }
  if (spacing != nullptr) *spacing = intervals > 0 ? step : max_spacing;
  return n;
}

}  // namespace vf2
