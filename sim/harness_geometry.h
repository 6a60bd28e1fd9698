// Geometry of the harnesses of a virtual cell: smooth centerlines through the waypoints a cell
// gives, static routes laid onto a link's surface, branched trees, and tube surfaces with the few
// millimetres of irregularity real corrugated dress packs show.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "twin/core/mesh.h"

namespace twin::sim {

// Centripetal Catmull-Rom spline through `waypoints` (it does not overshoot or form cusps, Yuksel
// et al. 2011), resampled at equal arc length close to `spacing_m`; ends on the first and last
// waypoint.
std::vector<Eigen::Vector3d> smoothRoute(const std::vector<Eigen::Vector3d>& waypoints, double spacing_m);

// Lays a route onto a surface: every sample moves to the nearest surface point plus
// (radius + gap) along the outward direction, so the tube touches the link without entering it;
// a few rounds of smoothing and re-snapping keep the path fair over edges.
std::vector<Eigen::Vector3d> layOnSurface(const std::vector<Eigen::Vector3d>& path, double radius_m,
                                          const Mesh& surface, double gap_m = 0.0005);

// Resamples a polyline at equal arc length close to `spacing_m` (ends kept).
std::vector<Eigen::Vector3d> resampleByLength(const std::vector<Eigen::Vector3d>& path, double spacing_m);

double polylineLength(const std::vector<Eigen::Vector3d>& path);

// A closed tube of radius radii[i] around path[i] whose surface deviates from the ideal cylinder by
// up to about `irregularity_m` (smooth along the length plus fine ripple), deterministic for `seed`.
// The rings are polygons of `segments` sides whose mean distance from the path is the radius (their
// corners lie outside it by 1 / polygonMeanRadius(segments)): a scan of the tube sees the harness the
// truth describes, not one 0.8 % thinner (20 sides with the corners on the circle).
Mesh irregularTube(const std::vector<Eigen::Vector3d>& path, const std::vector<double>& radii,
                   double irregularity_m, std::uint64_t seed, int segments = 20);

// The mean distance from the centre of the perimeter of a regular polygon of n >= 3 sides and
// circumradius 1: 1/2 + cos^2(pi/n) / (4 sin(pi/n)) ln((1 + sin(pi/n)) / (1 - sin(pi/n))).
double polygonMeanRadius(int n);

// A harness as an obstacle to the ropes draped after it: a chain of capsules of its radius, one per
// piece of about `piece_m` along `path`. Each capsule is convex and a component of its own, so its
// convex decomposition (convex_pieces.h) is the capsules themselves, and a later rope rests on the
// tube instead of passing through it.
Mesh tubeObstacle(const std::vector<Eigen::Vector3d>& path, const std::vector<double>& radii, double piece_m);

}  // namespace twin::sim
