// Closed-mesh booleans for the branched harness (issue 7): the swept branches of a harness are
// joined at their junctions into one watertight mesh by CGAL's Polygon_mesh_processing
// corefinement union, and meshes are checked closed and free of self-intersection. CGAL stays in
// the .cpp (DESIGN.md: public headers speak Eigen, std and our types).
#pragma once

#include <cstddef>
#include <vector>

#include "twin/core/mesh.h"

namespace twin::internal {

struct MeshUnionResult {
  Mesh mesh;
  bool ok = false;                 // every union succeeded and the result is closed
  std::size_t failed_unions = 0;   // parts that could not be united (appended as they are)
};

// The union of closed, self-intersection-free meshes (in order). A part whose union fails is
// appended unchanged (the result then is a set of overlapping closed meshes, ok = false).
MeshUnionResult unionClosedMeshes(const std::vector<Mesh>& parts);

// Every edge shared by exactly two triangles, consistently oriented (a closed 2-manifold).
bool meshIsClosed(const Mesh& mesh);
// CGAL::Polygon_mesh_processing::does_self_intersect on the mesh.
bool meshSelfIntersects(const Mesh& mesh);

}  // namespace twin::internal
