// CGAL corefinement union and mesh checks; see mesh_union.h.
#include "reconstruction/internal/mesh_union.h"

// The library links no GMP (only benchmarks link CGAL::CGAL): CGAL's exact fallbacks use its own
// header-only number types instead (corefinement's exact predicates would otherwise call GMP).
#ifndef CGAL_DISABLE_GMP
#define CGAL_DISABLE_GMP 1
#endif

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <map>
#include <tuple>
#include <utility>

namespace twin::internal {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

bool toSurfaceMesh(const Mesh& mesh, SurfaceMesh& out) {
  out.clear();
  std::vector<SurfaceMesh::Vertex_index> v;
  v.reserve(mesh.vertices.size());
  for (const auto& p : mesh.vertices) v.push_back(out.add_vertex(Point(p.x(), p.y(), p.z())));
  for (const auto& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    if (out.add_face(v[std::size_t(t[0])], v[std::size_t(t[1])], v[std::size_t(t[2])]) ==
        SurfaceMesh::null_face()) {
      return false;  // non-manifold input
    }
  }
  return true;
}

Mesh fromSurfaceMesh(SurfaceMesh& sm) {
  PMP::triangulate_faces(sm);
  Mesh out;
  std::map<std::size_t, int> index;
  for (auto v : sm.vertices()) {
    const Point& p = sm.point(v);
    index[std::size_t(v)] = int(out.vertices.size());
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : sm.faces()) {
    std::vector<int> ids;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) ids.push_back(index[std::size_t(v)]);
    if (ids.size() == 3) out.triangles.emplace_back(ids[0], ids[1], ids[2]);
  }
  return out;
}

// The same surface in one order: vertices sorted by position, each triangle starting at its
// smallest vertex (orientation kept), triangles sorted. Corefinement returns the same triangles
// in an order that follows the heap layout of the process (it differs between --threads 1 and 2),
// and DESIGN.md asks for the same bytes with any thread count.
Mesh canonicalOrder(const Mesh& mesh) {
  std::vector<int> order(mesh.vertices.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  auto key = [&](int i) {
    const Eigen::Vector3d& v = mesh.vertices[std::size_t(i)];
    return std::make_tuple(v.x(), v.y(), v.z(), i);
  };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  std::vector<int> new_index(order.size());
  Mesh out;
  out.vertices.reserve(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    new_index[std::size_t(order[k])] = int(k);
    out.vertices.push_back(mesh.vertices[std::size_t(order[k])]);
  }
  out.triangles.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    Eigen::Vector3i r(new_index[std::size_t(t[0])], new_index[std::size_t(t[1])], new_index[std::size_t(t[2])]);
    while (r[0] > r[1] || r[0] > r[2]) r = Eigen::Vector3i(r[1], r[2], r[0]);
    out.triangles.push_back(r);
  }
  std::sort(out.triangles.begin(), out.triangles.end(), [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    return std::make_tuple(a[0], a[1], a[2]) < std::make_tuple(b[0], b[1], b[2]);
  });
  return out;
}

}  // namespace

MeshUnionResult unionClosedMeshes(const std::vector<Mesh>& parts) {
  MeshUnionResult result;
  if (parts.empty()) return result;
  SurfaceMesh acc;
  std::vector<Mesh> leftovers;
  std::size_t first = 0;
  while (first < parts.size() && !toSurfaceMesh(parts[first], acc)) leftovers.push_back(parts[first++]);
  for (std::size_t i = first + 1; i < parts.size(); ++i) {
    SurfaceMesh next, united;
    bool ok = toSurfaceMesh(parts[i], next) && CGAL::is_closed(next);
    if (ok) {
      SurfaceMesh a = acc;  // corefinement modifies its inputs: keep acc on failure
      try {
        ok = PMP::corefine_and_compute_union(a, next, united);
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (ok) {
      acc = std::move(united);
    } else {
      leftovers.push_back(parts[i]);
    }
  }
  result.failed_unions = leftovers.size();
  result.mesh = first < parts.size() ? canonicalOrder(fromSurfaceMesh(acc)) : Mesh{};
  for (const Mesh& m : leftovers) result.mesh.append(m);
  result.ok = leftovers.empty() && meshIsClosed(result.mesh);
  return result;
}

bool meshIsClosed(const Mesh& mesh) {
  if (mesh.triangles.empty()) return false;
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (++directed[{t[k], t[(k + 1) % 3]}] > 1) return false;  // a directed edge twice: not oriented
    }
  }
  for (const auto& [edge, count] : directed) {
    if (!directed.count({edge.second, edge.first})) return false;
  }
  return true;
}

bool meshSelfIntersects(const Mesh& mesh) {
  SurfaceMesh sm;
  if (!toSurfaceMesh(mesh, sm)) return true;  // not even a manifold
  return PMP::does_self_intersect(sm);
}

}  // namespace twin::internal
