// Algorithm 2 (reeb_graph.h). Oracles: a closed tube wireframe built by hand (rings joined around,
// along and diagonally), whose Reeb graph is a path with one node per level on the axis, for both
// level functions; the bidirectional links (Fig. 11) consistent; on a scanned T whose side branch
// runs inside the PCA planes, the paper's planes collapse that branch into a node spanning it
// while geodesic levels keep every section about one diameter wide (the reason for the default).
#include "reconstruction/reeb_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "reconstruction/branched_tube_fixture.h"

namespace twin {
namespace {

// A tube of radius r along x from 0 to length: rings of `around` vertices every `dx`.
Wireframe tubeWireframe(double length, double r, double dx, int around) {
  Wireframe w;
  const int rings = int(std::round(length / dx)) + 1;
  for (int i = 0; i < rings; ++i) {
    for (int k = 0; k < around; ++k) {
      const double a = 2.0 * M_PI * k / around;
      w.vertices.emplace_back(i * dx, r * std::cos(a), r * std::sin(a));
    }
  }
  auto id = [&](int i, int k) { return std::uint32_t(i * around + (k % around)); };
  for (int i = 0; i < rings; ++i) {
    for (int k = 0; k < around; ++k) {
      std::array<std::uint32_t, 2> e{id(i, k), id(i, k + 1)};
      w.edges.push_back({std::min(e[0], e[1]), std::max(e[0], e[1])});
      if (i + 1 < rings) {
        w.edges.push_back({id(i, k), id(i + 1, k)});
        w.edges.push_back({std::min(id(i, k), id(i + 1, k + 1)), std::max(id(i, k), id(i + 1, k + 1))});
      }
    }
  }
  std::sort(w.edges.begin(), w.edges.end());
  return w;
}

void expectLinksConsistent(const ReebGraph& g) {
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    for (std::size_t j : g.nodes[i].above) {
      EXPECT_EQ(g.nodes[j].level, g.nodes[i].level + 1);
      const auto& below = g.nodes[j].below;
      EXPECT_NE(std::find(below.begin(), below.end(), i), below.end());
    }
  }
  for (std::size_t e = 0; e < g.edges.size(); ++e) {
    const auto& ea = g.nodes[g.edges[e].a].edges;
    EXPECT_NE(std::find(ea.begin(), ea.end(), e), ea.end());
  }
}

TEST(ReebGraph, StraightTubeIsAPathOnTheAxis) {
  const Wireframe w = tubeWireframe(0.6, 0.02, 0.005, 24);
  for (ReebLevelFunction f : {ReebLevelFunction::kPcaPlanes, ReebLevelFunction::kGeodesic}) {
    ReebGraphParams p;
    p.function = f;
    p.step_m = 0.02;
    const ReebGraph g = buildReebGraph(w, p);
    ASSERT_GT(g.nodes.size(), 20u);
    int components = 0;
    g.components(&components);
    EXPECT_EQ(components, 1);
    EXPECT_EQ(g.edges.size(), g.nodes.size() - 1);  // a path
    std::vector<int> per_level(std::size_t(g.levels) + 1, 0);
    for (const ReebNode& n : g.nodes) {
      ++per_level[std::size_t(n.level)];
      EXPECT_LE(n.below.size() + n.above.size(), 2u);
      // PCA planes cut the rings across: centroids on the axis. Geodesic levels from a vertex on
      // an end ring are circles about it near that ring, but a few radii away they wrap the tube.
      if (f == ReebLevelFunction::kPcaPlanes || std::abs(n.position.x() - 0.3) < 0.15) {
        EXPECT_LT(std::hypot(n.position.y(), n.position.z()), 0.004) << int(f) << " level " << n.level;
      }
    }
    for (int c : per_level) EXPECT_LE(c, 1);
    expectLinksConsistent(g);
  }
}

TEST(ReebGraph, PcaAxisIsTheTubeDirection) {
  const Wireframe w = tubeWireframe(0.5, 0.02, 0.01, 16);
  Eigen::Vector3d axis;
  const std::vector<double> f = reebLevelFunction(w, ReebLevelFunction::kPcaPlanes, &axis);
  EXPECT_NEAR(std::abs(axis.x()), 1.0, 1e-9);
  EXPECT_NEAR(f.back() - f.front(), 0.5, 1e-9);
}

TEST(ReebGraph, GeodesicStartsAtAnEndAndCountsComponents) {
  Wireframe w = tubeWireframe(0.4, 0.02, 0.01, 12);
  const std::size_t first = w.vertices.size();
  Wireframe other = tubeWireframe(0.2, 0.02, 0.01, 12);
  for (auto& v : other.vertices) w.vertices.push_back(v + Eigen::Vector3d(0.0, 1.0, 0.0));
  for (auto e : other.edges) w.edges.push_back({e[0] + std::uint32_t(first), e[1] + std::uint32_t(first)});
  std::size_t components = 0;
  const std::vector<double> f = reebLevelFunction(w, ReebLevelFunction::kGeodesic, nullptr, &components);
  EXPECT_EQ(components, 2u);
  const double top = *std::max_element(f.begin(), f.begin() + std::ptrdiff_t(first));
  EXPECT_GT(top, 0.4);  // from one end to the other (at least the length)
  EXPECT_LT(top, 0.4 + M_PI * 0.02 + 0.01);
}

TEST(ReebGraph, GeodesicLevelsCutABranchAlongThePcaPlanesAcross) {
  const auto shape = test::trunkWithBranches(0.45, {0.0}, {90.0}, {0.3});
  const auto scan = test::scanBranched(shape, {0.05, -1.4, 2.3}, 0.1 * M_PI / 180.0, 0.002, 21);
  std::vector<Eigen::Vector3d> points;
  for (const auto& p : scan.cloud.positions) points.push_back(p.cast<double>());
  const Wireframe w = knnWireframe(points);
  double widest[2] = {0.0, 0.0};
  for (int k = 0; k < 2; ++k) {
    ReebGraphParams p;
    p.function = k == 0 ? ReebLevelFunction::kPcaPlanes : ReebLevelFunction::kGeodesic;
    const ReebGraph g = buildReebGraph(w, p);
    expectLinksConsistent(g);
    for (const ReebNode& n : g.nodes) {
      for (const auto& a : n.crossings) {
        for (const auto& b : n.crossings) widest[k] = std::max(widest[k], (a - b).norm());
      }
    }
    std::printf("%s: nodes %zu edges %zu levels %d widest section %.3f m\n", k == 0 ? "PCA planes" : "geodesic",
                g.nodes.size(), g.edges.size(), g.levels, widest[k]);
  }
  EXPECT_GT(widest[0], 0.2);  // the branch (0.3 m along y) lies in a PCA plane
  EXPECT_LT(widest[1], 0.1);  // every geodesic section is about one diameter across
}

TEST(ReebGraph, EmptyWireframeAndBadStep) {
  EXPECT_TRUE(buildReebGraph(Wireframe{}).nodes.empty());
  ReebGraphParams p;
  p.step_m = 0.0;
  EXPECT_THROW(buildReebGraph(tubeWireframe(0.1, 0.01, 0.01, 8), p), std::invalid_argument);
}

}  // namespace
}  // namespace twin
