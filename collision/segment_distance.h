// Closest points between line segments, from points to segments (Ericson, Real-Time Collision
// Detection, 5.1.2 and 5.1.9) and between a segment and a triangle: the axes of the capsules a
// rope is made of, against each other and against meshes.
#pragma once

#include <Eigen/Core>

namespace twin {

struct SegmentClosest {
  double distance = 0.0;
  Eigen::Vector3d on_first = Eigen::Vector3d::Zero();
  Eigen::Vector3d on_second = Eigen::Vector3d::Zero();
};

// Closest point of segment [a, b] to p.
Eigen::Vector3d closestPointOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b);
// Closest points of segments [p0, p1] and [q0, q1] (degenerate segments allowed).
SegmentClosest segmentSegmentClosest(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                     const Eigen::Vector3d& q0, const Eigen::Vector3d& q1);

// Closest points of segment [p0, p1] (on_first) and triangle (a, b, c) (on_second). A segment
// through the triangle is at distance 0 where it crosses; otherwise the closest pair has an end
// of the segment or a point of an edge of the triangle (Ericson 5.1.10), so the answer is the
// nearest of the two ends against the triangle and the segment against the three edges.
SegmentClosest segmentTriangleClosest(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace twin
