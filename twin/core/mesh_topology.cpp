#include "twin/core/mesh_topology.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace twin {

MeshTopology analyzeTopology(const Mesh& mesh) {
  MeshTopology out;
  // Directed half-edges (from, to) sorted by their undirected key: a closed oriented manifold has
  // every undirected edge exactly twice, once in each direction.
  struct HalfEdge {
    std::uint64_t key;  // min << 32 | max
    bool forward;       // from < to
  };
  std::vector<HalfEdge> half;
  half.reserve(mesh.triangles.size() * 3);
  std::vector<char> used(mesh.vertices.size(), 0);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++out.degenerate_triangles;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const auto a = std::uint32_t(t[k]), b = std::uint32_t(t[(k + 1) % 3]);
      if (a < used.size()) used[a] = 1;
      const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
      half.push_back({(std::uint64_t(lo) << 32) | hi, a < b});
    }
  }
  out.unreferenced_vertices = std::size_t(std::count(used.begin(), used.end(), char(0)));
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.key != y.key ? x.key < y.key : x.forward < y.forward;
  });
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i, forward = 0;
    while (j < half.size() && half[j].key == half[i].key) forward += half[j++].forward ? 1 : 0;
    const std::size_t uses = j - i;
    ++out.edges;
    if (uses == 1) {
      ++out.boundary_edges;
    } else if (uses > 2) {
      ++out.nonmanifold_edges;
    } else if (forward != 1) {
      ++out.misoriented_edges;
    }
    i = j;
  }
  return out;
}

}  // namespace twin
