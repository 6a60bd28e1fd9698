// Surface samples of a rigid object's mesh for the environment clearance (scene_distances.cpp):
// points such that every point of the surface lies within `gap` of one of them, so a sample's
// distance to the scan minus the gap bounds the object's clearance from below.
//
// Two coverings of each triangle, both to a gap of at most G = spacing / sqrt(3) (the covering radius
// of a triangular lattice of pitch `spacing`); the one with fewer points is kept:
// - Longest-edge bisection: the triangle is split at the midpoint of its longest edge until no piece
//   has an edge longer than `spacing`; the samples are the pieces' corners. Any point of a piece is
//   within (its longest edge) / sqrt(3) of a corner (the circumradius of an acute triangle is at
//   most that, the equilateral case; an obtuse one is covered within half its longest edge).
// - Rows parallel to the longest edge AB, from AB to the opposite corner C: m rows d = h / m apart
//   (h: the height of C over AB), each sampled end to end (its ends lie on the two other edges) at
//   a pitch of at most p. A point between rows j and j + 1 lies within d of row j, across the rows,
//   and its foot on row j lies inside that row (the rows shrink toward C, and the angles at A and B
//   are acute since AB is the longest edge), within p / 2 of a sample: so within sqrt(d^2 + p^2/4).
//   d <= G / sqrt(2) and p = 2 sqrt(G^2 - d^2) make that G. On a sliver (h small) this is one row of
//   about length / (2 G) points, where bisection needs several times more.
// Why not a barycentric grid of n = longest / spacing steps: it puts n^2 / 2 samples on a sliver
// (the long thin triangles of a cylinder mesh) whose area needs about n; the demo robot's base had
// 69 000 samples on 612 triangles.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "twin/core/mesh.h"

namespace twin {

struct SurfaceSamples {
  std::vector<Eigen::Vector3d> points;  // sorted lexicographically, no two equal
  double gap = 0.0;                     // every surface point is this close to a sample
};

// spacing > 0 (m).
SurfaceSamples surfaceSamples(const Mesh& mesh, double spacing);

// Samples grouped by the cells of a grid of pitch `cell` in the object's frame, so that a query
// can rule out a whole group at once: every sample of a cluster lies within `radius` of its
// centre, so one that is farther than radius + t from everything holds no sample nearer than t.
struct SampleCluster {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // of the samples' bounding box
  double radius = 0.0;                               // the farthest sample from the centre
  std::uint32_t begin = 0, end = 0;                  // the samples [begin, end) of the reordered list
};

// Reorders `points` cluster by cluster (cells in lexicographic order, points within a cell as they
// came) and returns the clusters in that order. cell > 0 (m).
std::vector<SampleCluster> clusterSamples(std::vector<Eigen::Vector3d>& points, double cell);

}  // namespace twin
