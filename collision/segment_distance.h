// Closest points between line segments and from points to segments (Ericson, Real-Time Collision
// Detection, 5.1.2 and 5.1.9): the axes of the capsules a rope is made of.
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

}  // namespace twin
