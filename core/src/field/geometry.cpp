#include "vf2/core/field/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace vf2::field {
namespace {
double clamp01(double v) { return v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v); }
// Squared lengths below this are treated as a point (1 nm segments).
constexpr double kDegenerateLenSq = 1e-18;
}  // namespace

PointSegment closest_point_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len_sq = ab.squaredNorm();
  PointSegment r;
  r.u = len_sq > kDegenerateLenSq ? clamp01((p - a).dot(ab) / len_sq) : 0.0;
  r.point = a + r.u * ab;
  r.distance = (p - r.point).norm();
  return r;
}

SegmentSegment closest_segment_segment(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  const Vec3 d1 = q1 - p1;
  const Vec3 d2 = q2 - p2;
  const Vec3 r = p1 - p2;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  double s = 0.0;
  double t = 0.0;
  if (a <= kDegenerateLenSq && e <= kDegenerateLenSq) {
    s = 0.0;
    t = 0.0;
  } else if (a <= kDegenerateLenSq) {
    t = clamp01(f / e);
  } else {
    const double c = d1.dot(r);
    if (e <= kDegenerateLenSq) {
      s = clamp01(-c / a);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;  // = |d1 × d2|², ≥ 0
      // Parallel (or nearly): any s works for the infinite lines; take s = 0 and let the clamping below
      // pick the true minimum on the finite segments.
      s = denom > 1e-12 * a * e ? clamp01((b * f - c * e) / denom) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = clamp01(-c / a);
      } else if (t > 1.0) {
        t = 1.0;
        s = clamp01((b - c) / a);
      }
      // Two alternating projections: each can only shorten the distance, and they remove the
      // rounding left by a nearly singular denom without changing a well-conditioned answer.
      for (int k = 0; k < 2; ++k) {
        t = clamp01((p1 + s * d1 - p2).dot(d2) / e);
        s = clamp01((p2 + t * d2 - p1).dot(d1) / a);
      }
    }
  }
  SegmentSegment out;
  out.s = s;
  out.t = t;
  out.point1 = p1 + s * d1;
  out.point2 = p2 + t * d2;
  out.distance = (out.point1 - out.point2).norm();
  return out;
}

Box box_from_corners(const Vec3& p1, const Vec3& p2, const Vec3& p3, double thickness) {
  const Vec3 e1 = p2 - p1;
  const Vec3 e2 = p3 - p1;
  Box box;
  const Vec3 x = e1.normalized();
  Vec3 y = (e2 - e2.dot(x) * x);  // Gram–Schmidt: tolerate a slightly skewed corner
  const double ylen = y.norm();
  y /= ylen;
  const Vec3 z = x.cross(y);
  box.axes.col(0) = x;
  box.axes.col(1) = y;
  box.axes.col(2) = z;
  box.half = Vec3(0.5 * e1.norm(), 0.5 * ylen, 0.5 * thickness);
  box.center = p1 + 0.5 * e1 + 0.5 * e2 - 0.5 * thickness * z;  // thickness grows below the rectangle
  return box;
}

PointBox closest_point_box(const Vec3& p, const Box& box) {
  const Vec3 local = box.axes.transpose() * (p - box.center);
  const Vec3 clamped = local.cwiseMax(-box.half).cwiseMin(box.half);
  PointBox r;
  r.point = box.center + box.axes * clamped;
  r.distance = (local - clamped).norm();
  return r;
}

SegmentBox closest_segment_box(const Vec3& a, const Vec3& b, const Box& box) {
  const Vec3 la = box.axes.transpose() * (a - box.center);
  const Vec3 lb = box.axes.transpose() * (b - box.center);
  const Vec3 d = lb - la;
  // Slab clipping (Liang–Barsky): does the segment enter the solid box?
  double t0 = 0.0;
  double t1 = 1.0;
  bool meets = true;
  for (int k = 0; k < 3 && meets; ++k) {
    if (std::abs(d[k]) < 1e-300) {
      if (la[k] < -box.half[k] || la[k] > box.half[k]) meets = false;
    } else {
      double ta = (-box.half[k] - la[k]) / d[k];
      double tb = (box.half[k] - la[k]) / d[k];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) meets = false;
    }
  }
  SegmentBox best;
  if (meets) {
    best.u = t0;
    best.segment_point = a + t0 * (b - a);
    best.box_point = best.segment_point;
    best.distance = 0.0;
    return best;
  }
  // Disjoint: the minimum of a convex distance is reached either at a segment end against the box, or
  // on one of the box's 12 edges (a face-interior minimum with an interior segment point means the
  // segment is parallel to that face, and then an end or an edge reaches the same distance).
  const PointBox ea = closest_point_box(a, box);
  const PointBox eb = closest_point_box(b, box);
  best.distance = ea.distance;
  best.u = 0.0;
  best.segment_point = a;
  best.box_point = ea.point;
  if (eb.distance < best.distance) {
    best.distance = eb.distance;
    best.u = 1.0;
    best.segment_point = b;
    best.box_point = eb.point;
  }
  for (int axis = 0; axis < 3; ++axis) {
    const int i1 = (axis + 1) % 3;
    const int i2 = (axis + 2) % 3;
    for (int corner = 0; corner < 4; ++corner) {
      Vec3 lo;
      lo[axis] = -box.half[axis];
      lo[i1] = (corner & 1) != 0 ? box.half[i1] : -box.half[i1];
      lo[i2] = (corner & 2) != 0 ? box.half[i2] : -box.half[i2];
      Vec3 hi = lo;
      hi[axis] = box.half[axis];
      const Vec3 w_lo = box.center + box.axes * lo;
      const Vec3 w_hi = box.center + box.axes * hi;
      const SegmentSegment ss = closest_segment_segment(a, b, w_lo, w_hi);
      if (ss.distance < best.distance) {
        best.distance = ss.distance;
        best.u = ss.s;
        best.segment_point = ss.point1;
        best.box_point = ss.point2;
      }
    }
  }
  return best;
}

double segment_aabb_lower_bound(const Vec3& a, const Vec3& b, const Vec3& ab, double ab_len_sq, const Vec3& lo,
                                const Vec3& hi) {
  double gap_sq = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double smin = std::min(a[k], b[k]);
    const double smax = std::max(a[k], b[k]);
    double g = 0.0;
    if (lo[k] > smax) g = lo[k] - smax;
    else if (smin > hi[k]) g = smin - hi[k];
    gap_sq += g * g;
  }
  const Vec3 center = 0.5 * (lo + hi);
  const double half_diag = 0.5 * (hi - lo).norm();
  const double sphere = std::sqrt(point_segment_distance_sq(center, a, ab, ab_len_sq)) - half_diag;
  return std::max(std::sqrt(gap_sq), sphere);
}

}  // namespace vf2::field
