#pragma once
// Exact distance geometry of the 3D-VF² fields: point–segment, segment–segment (robust to parallel
// and zero-length segments), and segment–oriented box (the platform of (3.67)–(3.71)).
// All in double, SI metres; no allocation, bounded loops, no exceptions.
#include "vf2/core/types.hpp"

namespace vf2::field {

// Closest point of segment [a, b] to p: u ∈ [0, 1] is the parameter of (3.47)/(3.49) clamped to the
// segment, point = a + u (b − a). A zero-length segment gives u = 0.
struct PointSegment {
  double u = 0.0;
  Vec3 point = Vec3::Zero();
  double distance = 0.0;
};
[[nodiscard]] PointSegment closest_point_segment(const Vec3& p, const Vec3& a, const Vec3& b);
// Squared distance only (the inner loop of every nearest-point search uses exactly this function,
// so brute force and the indexed search compare bit-identical numbers).
[[nodiscard]] inline double point_segment_distance_sq(const Vec3& p, const Vec3& a, const Vec3& ab,
                                                      double ab_len_sq) {
  const Vec3 ap = p - a;
  double u = ab_len_sq > 0.0 ? ap.dot(ab) / ab_len_sq : 0.0;
  u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
  return (ap - u * ab).squaredNorm();
}

// Closest points of segments [p1, q1] (parameter s) and [p2, q2] (parameter t), (3.60)–(3.62).
struct SegmentSegment {
  double s = 0.0;
  double t = 0.0;
  Vec3 point1 = Vec3::Zero();
  Vec3 point2 = Vec3::Zero();
  double distance = 0.0;
};
[[nodiscard]] SegmentSegment closest_segment_segment(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2);

// A solid rectangular prism: centre, orientation (columns = the box axes in the world frame) and half
// extents. A zero half extent makes it a rectangle, the literal surface of (3.67).
struct Box {
  Vec3 center = Vec3::Zero();
  Mat3 axes = Mat3::Identity();
  Vec3 half = Vec3::Zero();
};
// The rectangle of (3.67) from the corner p1 and its two neighbours p2, p3, thickened by `thickness`
// along its normal (0 = the flat rectangle of the thesis). Corners must span a non-degenerate rectangle.
[[nodiscard]] Box box_from_corners(const Vec3& p1, const Vec3& p2, const Vec3& p3, double thickness);

struct PointBox {
  Vec3 point = Vec3::Zero();  // closest point of the (solid) box
  double distance = 0.0;      // 0 inside
};
[[nodiscard]] PointBox closest_point_box(const Vec3& p, const Box& box);

// Exact closest points between segment [a, b] and a solid box, (3.68). distance = 0 when they meet.
struct SegmentBox {
  double u = 0.0;             // on the segment
  Vec3 segment_point = Vec3::Zero();
  Vec3 box_point = Vec3::Zero();
  double distance = 0.0;
};
[[nodiscard]] SegmentBox closest_segment_box(const Vec3& a, const Vec3& b, const Box& box);

// Lower bound of the distance between segment [a, b] and an axis-aligned box [lo, hi]: the larger of
// (i) the gap between the box and the segment's own bounding box and (ii) the distance from the box
// centre to the segment minus the box's half diagonal. Both never exceed the true distance.
[[nodiscard]] double segment_aabb_lower_bound(const Vec3& a, const Vec3& b, const Vec3& ab, double ab_len_sq,
                                              const Vec3& lo, const Vec3& hi);

}  // namespace vf2::field
