#include "reconstruction/internal/convex_hull_mesh.h"

// twin_reconstruction (and its tests) link no GMP: CGAL's exact fallback then uses Boost.Multiprecision
// (header-only). Without this, CGAL detects <gmp.h> and needs -lgmp at link time.
#ifndef CGAL_DISABLE_GMP
#define CGAL_DISABLE_GMP 1
#endif
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <unordered_map>

namespace twin::internal {

Mesh convexHullMesh(const std::vector<Eigen::Vector3d>& points) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Point = Kernel::Point_3;
  Mesh out;
  if (points.size() < 4) return out;
  std::vector<Point> input;
  input.reserve(points.size());
  for (const auto& p : points) input.emplace_back(p.x(), p.y(), p.z());
  CGAL::Surface_mesh<Point> hull;
  CGAL::convex_hull_3(input.begin(), input.end(), hull);
  if (hull.number_of_faces() < 4) return out;  // coplanar input gives a flat polygon
  std::unordered_map<std::size_t, int> index;
  for (auto v : hull.vertices()) {
    const Point& p = hull.point(v);
    index[std::size_t(v)] = int(out.vertices.size());
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : hull.faces()) {
    std::vector<int> ids;
    for (auto v : CGAL::vertices_around_face(hull.halfedge(f), hull)) ids.push_back(index[std::size_t(v)]);
    for (std::size_t k = 1; k + 1 < ids.size(); ++k) out.triangles.emplace_back(ids[0], ids[k], ids[k + 1]);
  }
  if (out.signedVolume() < 0.0) out.flipOrientation();
  if (!(out.signedVolume() > 0.0)) return Mesh{};
  return out;
}

}  // namespace twin::internal
