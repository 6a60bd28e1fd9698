// Wireframes: the scan-grid one joins grid neighbours and not across a depth jump, stays within
// the selected points; the k-NN one joins near points only, without duplicates.
#include "reconstruction/harness_wireframe.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace twin {
namespace {

// A 20 x 30 grid seen from the origin: columns < 15 hit a wall at 3 m, the others one at 3.2 m.
PointCloud steppedWall() {
  PointCloud c;
  ScanGrid g;
  g.rows = 20;
  g.cols = 30;
  const double step = 0.001;
  for (int r = 0; r < g.rows; ++r)
    for (int col = 0; col < g.cols; ++col) {
      const double range = col < 15 ? 3.0 : 3.2;
      const double az = col * step, el = r * step;
      c.positions.emplace_back(float(range * std::cos(el) * std::cos(az)), float(range * std::cos(el) * std::sin(az)),
                               float(range * std::sin(el)));
      c.scan_index.push_back(0);
      c.row.push_back(r);
      c.col.push_back(col);
    }
  c.scans.push_back(g);
  c.rebuildGrids();
  return c;
}

TEST(HarnessWireframe, GridJoinsNeighboursButNotAcrossDepthJumps) {
  const PointCloud c = steppedWall();
  std::vector<std::size_t> all(c.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const Wireframe w = gridWireframe(c, all);
  EXPECT_TRUE(w.from_grid);
  // Per side: a 20 x 15 grid has 20*14 + 19*15 straight and 2*19*14 diagonal edges.
  const std::size_t per_side = 20 * 14 + 19 * 15 + 2 * 19 * 14;
  EXPECT_EQ(w.edges.size(), 2 * per_side);
  // The cut edges: the 20 + 2*19 that would cross the step.
  EXPECT_EQ(w.cut_edges, 20u + 2u * 19u);
  for (const auto& e : w.edges) {
    EXPECT_LT(e[0], e[1]);
    EXPECT_EQ(c.col[e[0]] < 15, c.col[e[1]] < 15);
    EXPECT_LE(std::abs(c.row[e[0]] - c.row[e[1]]), 1);
    EXPECT_LE(std::abs(c.col[e[0]] - c.col[e[1]]), 1);
  }
  EXPECT_NEAR(w.median_edge_m, 0.003, 0.0003);
}

TEST(HarnessWireframe, GridStaysInsideTheSelection) {
  const PointCloud c = steppedWall();
  std::vector<std::size_t> some;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.col[i] < 10 && c.row[i] % 2 == 0) some.push_back(i);  // every other row: no row edges
  }
  const Wireframe w = gridWireframe(c, some);
  ASSERT_EQ(w.vertices.size(), some.size());
  for (const auto& e : w.edges) EXPECT_EQ(c.row[some[e[0]]], c.row[some[e[1]]]);
  EXPECT_EQ(w.edges.size(), 10u * 9u);
}

TEST(HarnessWireframe, KnnJoinsNearPointsOnce) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) pts.emplace_back(0.002 * i, 0.002 * j, 0.0);
  pts.emplace_back(1.0, 1.0, 1.0);  // an isolated point joins nothing
  WireframeParams p;
  p.knn = 4;
  const Wireframe w = knnWireframe(pts, p);
  EXPECT_FALSE(w.from_grid);
  std::set<std::array<std::uint32_t, 2>> unique(w.edges.begin(), w.edges.end());
  EXPECT_EQ(unique.size(), w.edges.size());
  for (const auto& e : w.edges) {
    EXPECT_LT(e[0], e[1]);
    EXPECT_LE((pts[e[0]] - pts[e[1]]).norm(), 3.0 * 0.002 + 1e-9);
    EXPECT_NE(e[1], pts.size() - 1);
  }
  // Every inner grid point has its four axis neighbours.
  EXPECT_GE(w.edges.size(), std::size_t(2 * 29 * 30));
}

TEST(HarnessWireframe, FallsBackToKnnWithoutGrid) {
  PointCloud c = steppedWall();
  c.scan_index.clear();
  c.row.clear();
  c.col.clear();
  c.scans.clear();
  std::vector<std::size_t> all(c.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const Wireframe w = harnessWireframe(c, all);
  EXPECT_FALSE(w.from_grid);
  EXPECT_GT(w.edges.size(), c.size());
}

}  // namespace
}  // namespace twin
