#include "collision/internal/surface_samples.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <Eigen/Geometry>
#include <stdexcept>

namespace twin {
namespace {

bool lexLess(const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
  return std::lexicographical_compare(x.data(), x.data() + 3, y.data(), y.data() + 3);
}

void sortUnique(std::vector<Eigen::Vector3d>& points) {
  std::sort(points.begin(), points.end(), lexLess);
  points.erase(std::unique(points.begin(), points.end()), points.end());
}

using Triangle = std::array<Eigen::Vector3d, 3>;

// The triangle's longest edge first: {A, B, C} with AB the longest.
Triangle longestEdgeFirst(const Triangle& t, double& length) {
  int k = 0;
  length = -1.0;
  for (int e = 0; e < 3; ++e) {
    const double l = (t[std::size_t((e + 1) % 3)] - t[std::size_t(e)]).norm();
    if (l > length) length = l, k = e;
  }
  return {t[std::size_t(k)], t[std::size_t((k + 1) % 3)], t[std::size_t((k + 2) % 3)]};
}

// Rows parallel to AB (see the header); returns the triangle's gap.
double rowSamples(const Triangle& t, double G, std::vector<Eigen::Vector3d>& out) {
  double length = 0.0;
  const auto [A, B, C] = longestEdgeFirst(t, length);
  const double h = length > 0.0 ? (B - A).cross(C - A).norm() / length : 0.0;
  const int rows = std::max(1, int(std::ceil(h / (G / std::sqrt(2.0)))));
  const double d = h / rows;
  const double pitch = 2.0 * std::sqrt(std::max(0.0, G * G - d * d));
  double widest = 0.0;  // the largest gap between neighbours on a row
  for (int j = 0; j <= rows; ++j) {
    const double s = double(j) / rows;
    const Eigen::Vector3d L = A + s * (C - A), R = B + s * (C - B);
    const int steps = j == rows ? 0 : std::max(1, int(std::ceil((1.0 - s) * length / pitch)));
    if (steps > 0) widest = std::max(widest, (1.0 - s) * length / steps);
    out.push_back(L);
    for (int i = 1; i <= steps; ++i) out.push_back(i == steps ? R : Eigen::Vector3d(L + (double(i) / steps) * (R - L)));
  }
  return std::sqrt(d * d + 0.25 * widest * widest);
}

// Longest-edge bisection down to pieces with no edge longer than `spacing` (see the header);
// returns the triangle's gap.
double bisectionSamples(const Triangle& t, double spacing, std::vector<Eigen::Vector3d>& out) {
  double gap = 0.0;
  std::vector<Triangle> stack{t};
  while (!stack.empty()) {
    const Triangle piece = stack.back();
    stack.pop_back();
    double length = 0.0;
    const auto [A, B, C] = longestEdgeFirst(piece, length);
    if (length <= spacing) {
      out.insert(out.end(), {A, B, C});
      gap = std::max(gap, length / std::sqrt(3.0));
      continue;
    }
    // a + b == b + a in floating point: a neighbour splitting the same edge makes the same point.
    const Eigen::Vector3d M = 0.5 * (A + B);
    stack.push_back({A, M, C});
    stack.push_back({M, B, C});
  }
  return gap;
}

}  // namespace

SurfaceSamples surfaceSamples(const Mesh& mesh, double spacing) {
  if (!(spacing > 0.0)) throw std::invalid_argument("surfaceSamples: spacing must be > 0");
  const double G = spacing / std::sqrt(3.0);
  SurfaceSamples out;
  std::vector<Eigen::Vector3d> rows, pieces;
  for (const auto& tri : mesh.triangles) {
    const Triangle t{mesh.vertices[std::size_t(tri[0])], mesh.vertices[std::size_t(tri[1])], mesh.vertices[std::size_t(tri[2])]};
    rows.clear();
    pieces.clear();
    const double gap_rows = rowSamples(t, G, rows);
    const double gap_pieces = bisectionSamples(t, spacing, pieces);
    sortUnique(rows);
    sortUnique(pieces);  // corners shared by neighbouring pieces
    // Both cover the triangle within G; the one with fewer points (rows win on slivers).
    const bool by_rows = rows.size() <= pieces.size();
    const std::vector<Eigen::Vector3d>& chosen = by_rows ? rows : pieces;
    out.points.insert(out.points.end(), chosen.begin(), chosen.end());
    out.gap = std::max(out.gap, by_rows ? gap_rows : gap_pieces);
  }
  sortUnique(out.points);
  return out;
}

std::vector<SampleCluster> clusterSamples(std::vector<Eigen::Vector3d>& points, double cell) {
  if (!(cell > 0.0)) throw std::invalid_argument("clusterSamples: cell must be > 0");
  std::vector<SampleCluster> clusters;
  if (points.empty()) return clusters;
  Eigen::AlignedBox3d box;
  for (const auto& p : points) box.extend(p);
  using Key = std::array<std::int64_t, 3>;
  std::vector<std::pair<Key, std::uint32_t>> keyed;
  keyed.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d u = (points[i] - box.min()) / cell;
    keyed.push_back({{std::int64_t(std::floor(u.x())), std::int64_t(std::floor(u.y())), std::int64_t(std::floor(u.z()))}, std::uint32_t(i)});
  }
  std::sort(keyed.begin(), keyed.end());  // by cell, then by the original index
  std::vector<Eigen::Vector3d> sorted;
  sorted.reserve(points.size());
  for (std::size_t i = 0; i < keyed.size();) {
    std::size_t j = i;
    Eigen::AlignedBox3d cluster_box;
    while (j < keyed.size() && keyed[j].first == keyed[i].first) cluster_box.extend(points[keyed[j++].second]);
    SampleCluster c;
    c.centre = cluster_box.center();
    c.begin = std::uint32_t(sorted.size());
    for (std::size_t k = i; k < j; ++k) {
      sorted.push_back(points[keyed[k].second]);
      c.radius = std::max(c.radius, (sorted.back() - c.centre).norm());
    }
    c.end = std::uint32_t(sorted.size());
    clusters.push_back(c);
    i = j;
  }
  points = std::move(sorted);
  return clusters;
}

}  // namespace twin
