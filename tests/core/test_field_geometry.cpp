// Exact distance geometry: hand-worked cases and comparison with dense brute-force sampling.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "vf2/core/field/geometry.hpp"

using vf2::Vec3;
using namespace vf2::field;

namespace {
// Independent reference: minimum over a dense parameter grid plus a local refinement by golden section
// would be another algorithm; here only the grid, so the tolerance is its resolution.
double sampled_segment_segment(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2, int n) {
  double best = 1e300;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const Vec3 a = p1 + (q1 - p1) * (double(i) / n);
      const Vec3 b = p2 + (q2 - p2) * (double(j) / n);
      best = std::min(best, (a - b).norm());
    }
  return best;
}
}  // namespace

TEST_CASE("field: point–segment distance, hand-worked (3.49)–(3.50)") {
  const Vec3 a(0, 0, 0), b(2, 0, 0);
  auto r = closest_point_segment(Vec3(1, 1, 0), a, b);
  CHECK(r.u == Approx(0.5));
  CHECK(r.distance == Approx(1.0));
  r = closest_point_segment(Vec3(-3, 4, 0), a, b);  // beyond a: clamped, 3-4-5 triangle
  CHECK(r.u == 0.0);
  CHECK(r.distance == Approx(5.0));
  r = closest_point_segment(Vec3(5, 0, 4), a, b);   // beyond b
  CHECK(r.u == 1.0);
  CHECK(r.distance == Approx(5.0));
  r = closest_point_segment(Vec3(1, 2, 2), a, a);   // zero-length segment
  CHECK(r.u == 0.0);
  CHECK(r.distance == Approx(3.0));
}

TEST_CASE("field: segment–segment distance, crossing, parallel, collinear, degenerate (3.62)") {
  // Crossing at right angles 1 m apart.
  auto r = closest_segment_segment(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 1), Vec3(0, 1, 1));
  CHECK(r.distance == Approx(1.0));
  CHECK(r.s == Approx(0.5));
  CHECK(r.t == Approx(0.5));
  // Parallel, overlapping: distance is the gap.
  r = closest_segment_segment(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 0.5, 0), Vec3(3, 0.5, 0));
  CHECK(r.distance == Approx(0.5));
  // Parallel, disjoint along the axis: end to end.
  r = closest_segment_segment(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(4, 4, 0), Vec3(5, 4, 0));
  CHECK(r.distance == Approx(5.0));
  // Anti-parallel collinear, overlapping: 0.
  r = closest_segment_segment(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0), Vec3(1, 0, 0));
  CHECK(r.distance == Approx(0.0).margin(1e-12));
  // Both degenerate.
  r = closest_segment_segment(Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(1, 1, 4), Vec3(1, 1, 4));
  CHECK(r.distance == Approx(3.0));
  // One degenerate.
  r = closest_segment_segment(Vec3(0, 3, 0), Vec3(0, 3, 0), Vec3(-1, 0, 0), Vec3(1, 0, 0));
  CHECK(r.distance == Approx(3.0));
  CHECK(r.t == Approx(0.5));
  // Nearly parallel (1e-12 rad): still the true distance.
  r = closest_segment_segment(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.2, 0.3, 0), Vec3(1.2, 0.3 + 1e-12, 0));
  CHECK(r.distance == Approx(0.3).epsilon(1e-9));
}

TEST_CASE("field: segment–segment distance equals dense sampling on 500 random pairs") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    Vec3 p1(u(rng), u(rng), u(rng)), q1(u(rng), u(rng), u(rng)), p2(u(rng), u(rng), u(rng)), q2(u(rng), u(rng), u(rng));
    if (k % 5 == 0) q2 = p2 + (q1 - p1) * 0.7;  // exactly parallel
    if (k % 7 == 0) q1 = p1;                    // degenerate
    const auto r = closest_segment_segment(p1, q1, p2, q2);
    const int n = 300;
    const double sampled = sampled_segment_segment(p1, q1, p2, q2, n);
    // The exact minimum is never above any sample, and the grid is within its spacing of it.
    CHECK(r.distance <= sampled + 1e-12);
    const double res = ((q1 - p1).norm() + (q2 - p2).norm()) / n;
    CHECK(r.distance >= sampled - res);
    CHECK((r.point1 - r.point2).norm() == Approx(r.distance).margin(1e-12));
  }
}

TEST_CASE("field: point–box and segment–box distances (3.67)–(3.69)") {
  Box box;  // unit cube centred at the origin, rotated 90° about z (still axis aligned as a set)
  box.half = Vec3(0.5, 0.5, 0.5);
  CHECK(closest_point_box(Vec3(0.2, 0.1, 0), box).distance == 0.0);
  CHECK(closest_point_box(Vec3(1.5, 0, 0), box).distance == Approx(1.0));
  CHECK(closest_point_box(Vec3(1.5, 1.5, 0), box).distance == Approx(std::sqrt(2.0)));
  // Segment above the top face, parallel to it.
  auto r = closest_segment_box(Vec3(-2, 0, 1.5), Vec3(2, 0, 1.5), box);
  CHECK(r.distance == Approx(1.0));
  // Segment crossing the box.
  r = closest_segment_box(Vec3(-2, 0, 0), Vec3(2, 0.1, 0.1), box);
  CHECK(r.distance == 0.0);
  // Segment skew to an edge: box edge along z at (0.5, 0.5); segment along (1,-1,0) through (1,1,0).
  r = closest_segment_box(Vec3(2, 0, 0), Vec3(0, 2, 0), box);
  CHECK(r.distance == Approx(std::sqrt(0.5)));
  // The rectangle of (3.67) from three corners.
  const Box rect = box_from_corners(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 1, 0), 0.0);
  CHECK(closest_point_box(Vec3(1, 0.5, 0.3), rect).distance == Approx(0.3));
  CHECK(closest_point_box(Vec3(3, 0.5, 0), rect).distance == Approx(1.0));
}

TEST_CASE("field: segment–box distance equals dense sampling on 300 random cases") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::uniform_real_distribution<double> h(0.05, 0.6);
  for (int k = 0; k < 300; ++k) {
    Box box;
    box.center = Vec3(u(rng), u(rng), u(rng)) * 0.3;
    box.axes = Eigen::AngleAxisd(u(rng) * 2, Vec3(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    box.half = Vec3(h(rng), h(rng), k % 4 == 0 ? 0.0 : h(rng));
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const auto r = closest_segment_box(a, b, box);
    // Reference: sample the segment densely, exact point–box for each sample (a different algorithm:
    // no slab test, no edge pairs).
    const int n = 4000;
    double sampled = 1e300;
    for (int i = 0; i <= n; ++i) sampled = std::min(sampled, closest_point_box(a + (b - a) * (double(i) / n), box).distance);
    CHECK(r.distance <= sampled + 1e-12);
    CHECK(r.distance >= sampled - (b - a).norm() / n);
    CHECK(closest_point_box(r.segment_point, box).distance == Approx(r.distance).margin(1e-9));
  }
}

TEST_CASE("field: segment–AABB lower bound never exceeds the true distance") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    const Vec3 c(u(rng), u(rng), u(rng));
    const Vec3 e = Vec3(u(rng), u(rng), u(rng)).cwiseAbs() * 0.3;
    Box box;
    box.center = c;
    box.half = e;
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const double lb = segment_aabb_lower_bound(a, b, b - a, (b - a).squaredNorm(), c - e, c + e);
    CHECK(lb <= closest_segment_box(a, b, box).distance + 1e-12);
  }
}
