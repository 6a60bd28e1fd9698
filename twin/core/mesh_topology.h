// Edge topology of a triangle mesh: is it a closed, consistently oriented 2-manifold? Sweeps,
// primitives and demo assets must be watertight (every edge shared by exactly two triangles that
// traverse it in opposite directions), or volumes, inside tests and Bullet/FCL contacts go wrong.
#pragma once

#include <cstddef>

#include "twin/core/mesh.h"

namespace twin {

struct MeshTopology {
  std::size_t edges = 0;               // distinct undirected edges
  std::size_t boundary_edges = 0;      // used by exactly one triangle
  std::size_t nonmanifold_edges = 0;   // used by three or more triangles
  std::size_t misoriented_edges = 0;   // two triangles traversing the edge in the same direction
  std::size_t degenerate_triangles = 0;  // a repeated vertex index
  std::size_t unreferenced_vertices = 0;

  bool watertight() const {
    return edges > 0 && boundary_edges == 0 && nonmanifold_edges == 0 && misoriented_edges == 0 &&
           degenerate_triangles == 0;
  }
};

// Counts by vertex index (not by position): duplicated positions count as distinct vertices.
MeshTopology analyzeTopology(const Mesh& mesh);

}  // namespace twin
