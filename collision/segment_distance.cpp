#include "collision/segment_distance.h"

#include <algorithm>
#include <limits>

#include "twin/core/closest_point.h"

namespace twin {

Eigen::Vector3d closestPointOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return a;
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

SegmentClosest segmentSegmentClosest(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                     const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  constexpr double kEps = 1e-18;
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= kEps && e <= kEps) {
    s = t = 0.0;
  } else if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > kEps * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  SegmentClosest out;
  out.on_first = p0 + s * d1;
  out.on_second = q0 + t * d2;
  out.distance = (out.on_first - out.on_second).norm();
  return out;
}

SegmentClosest segmentTriangleClosest(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double s0 = n.dot(p0 - a), s1 = n.dot(p1 - a);
  if (n.squaredNorm() > 0.0 && s0 != s1 && ((s0 <= 0.0 && s1 >= 0.0) || (s0 >= 0.0 && s1 <= 0.0))) {
    const Eigen::Vector3d x = p0 + (s0 / (s0 - s1)) * (p1 - p0);
    // Inside when x is on the inner side of all three edges.
    if (n.dot((b - a).cross(x - a)) >= 0.0 && n.dot((c - b).cross(x - b)) >= 0.0 && n.dot((a - c).cross(x - c)) >= 0.0) {
      return {0.0, x, x};
    }
  }
  SegmentClosest best;
  best.distance = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d* end : {&p0, &p1}) {
    const Eigen::Vector3d q = closestPointOnTriangle(*end, a, b, c);
    const double d = (q - *end).norm();
    if (d < best.distance) best = {d, *end, q};
  }
  const Eigen::Vector3d* corner[3] = {&a, &b, &c};
  for (int e = 0; e < 3; ++e) {
    const SegmentClosest s = segmentSegmentClosest(p0, p1, *corner[e], *corner[(e + 1) % 3]);
    if (s.distance < best.distance) best = s;
  }
  return best;
}

}  // namespace twin
