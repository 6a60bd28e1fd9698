// Rope-versus-piece contact with a conservative pre-filter in front of Bullet's sparse SDF.
//
// Bullet's soft contact (btSoftBody::defaultCollisionHandler, SDF_RS) asks its sparse signed
// distance field for every rope node inside a convex piece's box grown by the rope's margin. The
// field is cached in cells of 4x4x4 corners in the piece's frame, each corner one GJK query, and a
// cell is built the first time a node lands in it. Along a program the ropes keep entering new
// cells, and measured on rope_program_bench 95 % of the cells built lay wholly more than 3 cm
// from their piece: nodes inside a piece's box but far from the piece (the box of a slanted piece
// is mostly empty). Those builds were half the run time.
//
// The filter skips a node when a lower bound of its distance to the piece proves that the field
// cannot report contact there, and hands every other node to Bullet's own code unchanged (same
// cells, same contacts, same order), so the rope states are bit for bit those of Bullet alone.
// The bound: for a convex hull K with face planes n_f . y <= o_f (unit n_f, o_f = max over K's
// vertices), the distance from x to K is at least m(x) = max_f (n_f . x - o_f), and m is
// 1-Lipschitz. The field at x interpolates its voxel's eight corners c, each within sqrt(3) h of x
// (h the voxel), of value GJK(c) >= dist(c, K) - margin_piece >= m(x) - sqrt(3) h - margin_piece.
// When that exceeds the rope's contact margin (plus a GJK tolerance) no corner, hence no
// interpolated value, is below it: Bullet would find no contact.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "twin/core/mesh.h"

class btCollisionDispatcher;
class btCollisionShape;

namespace twin::sim::internal {

// Face planes of a convex hull: (n, o) per plane with unit n and n . v <= o for every vertex v.
struct HullPlanes {
  std::vector<Eigen::Vector4d> planes;

  // max_f (n_f . x - o_f): a lower bound of the distance from x to the hull (<= 0 inside).
  double lowerBound(const Eigen::Vector3d& x) const;
  // lowerBound(x) > d, stopping at the first plane that shows it (the common case far away).
  bool boundExceeds(const Eigen::Vector3d& x, double d) const;
};

// Planes of the hull's non-degenerate triangles, each oriented away from the vertex centroid and
// moved out to the farthest vertex (so the bound holds even for a badly oriented triangle).
HullPlanes hullPlanes(const Mesh& hull);

// `shape` (a convex piece) gets `planes` (which must outlive it) as its bound.
void attachHullPlanes(btCollisionShape& shape, const HullPlanes& planes);

// Rope-versus-convex-hull pairs of `dispatcher` go through the filter; hulls without planes, and
// ropes with other collision flags, go to Bullet's own handler.
void useRopeContactFilter(btCollisionDispatcher& dispatcher);

}  // namespace twin::sim::internal
