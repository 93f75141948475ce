#pragma once
// PathFollow (thesis §3.7.2.2): a target moved at a constant speed along a pre-planned blasting path
// (positions, nozzle directions, stream lengths); the attractive force pulls the blasting spot after it.
#include <array>
#include <cstddef>

#include "vf2/core/types.hpp"

namespace vf2 {

struct Waypoint {
  Vec3 position = Vec3::Zero();        // m, world frame: the blasting spot's target on the surface
  Vec3 direction = Vec3::UnitZ();      // unit: desired stream direction ⁰n_t (into the surface)
  double stream_length = 0.25;         // m: desired q7
};

struct PathTarget {
  Waypoint target;
  double arc_length = 0.0;  // m travelled along the path
  bool finished = false;
};

inline constexpr std::size_t kMaxWaypoints = 4096;

class PathFollower {
 public:
  // Copies the path (≤ kMaxWaypoints points, finite, non-zero directions: normalised here, stream > 0).
  // Returns InvalidArgument/CapacityExceeded/NonFiniteInput and keeps the previous path on failure;
  // `bad_index` names the first offending waypoint.
  [[nodiscard]] Status load(const Waypoint* points, std::size_t count, std::size_t* bad_index = nullptr);
  [[nodiscard]] Status set_speed(double metres_per_second);
  void restart() { s_ = 0.0; segment_ = 0; }

  // Advances the target by speed·dt along the path (dt = 0 while paused) and returns it.
  [[nodiscard]] PathTarget advance(double dt);
  [[nodiscard]] PathTarget current() const { return sample(); }

  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] double length() const { return count_ ? cumulative_[count_ - 1] : 0.0; }
  [[nodiscard]] double speed() const { return speed_; }
  [[nodiscard]] const Waypoint& waypoint(std::size_t i) const { return points_[i]; }

 private:
  [[nodiscard]] PathTarget sample() const;

  std::array<Waypoint, kMaxWaypoints> points_{};
  std::array<double, kMaxWaypoints> cumulative_{};
  std::size_t count_ = 0;
  std::size_t segment_ = 0;  // monotone cursor: each advance visits O(segments passed) only
  double s_ = 0.0;
  double speed_ = 0.035;
};

// A boustrophedon raster over a rectangle: from `corner`, `width` along `u`, `height` along `v`, rows
// `step` apart; every waypoint gets `direction` and `stream_length`. Writes at most `capacity` points
// and returns how many (0 on bad arguments).
[[nodiscard]] std::size_t make_raster(const Vec3& corner, const Vec3& u, const Vec3& v, double width, double height,
                                      double step, const Vec3& direction, double stream_length, Waypoint* out,
                                      std::size_t capacity);

// Coverage rasters (issue 20): the row spacing the spot's footprint allows, 2·r·(1 − overlap) with the
// footprint radius r = stream_length·tan(spread/2) (core/coverage.hpp); 0 on bad arguments (overlap in
// (−1, 1): a negative overlap leaves gaps between rows, as a negative control does).
[[nodiscard]] double footprint_row_spacing(double stream_length, double spread, double overlap);
// A boustrophedon over the selected region (corner, `width` along u, `height` along v) with rows on both
// edges and evenly between, at most footprint_row_spacing apart; each row runs r beyond the region at both
// ends. Returns the waypoint count (0 on bad arguments), the rows' spacing in `spacing` (optional).
[[nodiscard]] std::size_t make_coverage_raster(const Vec3& corner, const Vec3& u, const Vec3& v, double width,
                                               double height, double spread, double overlap, const Vec3& direction,
                                               double stream_length, Waypoint* out, std::size_t capacity,
                                               double* spacing = nullptr);

}  // namespace vf2
