// SAT box adjacency and endpoint boxes (obb_box_adjacency.h, harness-reconstruction-from-tls Sec.
// 6.2). Oracle for the overlap of two boxes, independent of the separating axis theorem: two convex
// polyhedra intersect iff a vertex of one lies in the other or an edge of one crosses a face of
// the other (brute force over 8 vertices, 12 edges and 6 faces each way). Endpoint boxes on a
// hand-made Y-shaped Reeb graph: exactly the three tips.
#include "reconstruction/obb_box_adjacency.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace twin {
namespace {

OrientedBox makeBox(const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes, const Eigen::Vector3d& half) {
  OrientedBox b;
  b.centre = centre;
  b.axes = axes;
  b.half_extents = half;
  return b;
}

Eigen::Vector3d corner(const OrientedBox& b, int k) {
  Eigen::Vector3d p = b.centre;
  for (int a = 0; a < 3; ++a) p += ((k >> a) & 1 ? 1.0 : -1.0) * b.half_extents[a] * b.axes.col(a);
  return p;
}

bool inside(const OrientedBox& b, const Eigen::Vector3d& p, double eps) {
  const Eigen::Vector3d q = b.axes.transpose() * (p - b.centre);
  return (q.cwiseAbs() - b.half_extents).maxCoeff() <= eps;
}

// Does segment pq cross any face of b (a face: |q_a| = h_a, the other two coordinates within)?
bool segmentHitsFace(const OrientedBox& b, const Eigen::Vector3d& p, const Eigen::Vector3d& q, double eps) {
  const Eigen::Vector3d lp = b.axes.transpose() * (p - b.centre), lq = b.axes.transpose() * (q - b.centre);
  for (int a = 0; a < 3; ++a) {
    for (double s : {-1.0, 1.0}) {
      const double plane = s * b.half_extents[a];
      const double dp = lp[a] - plane, dq = lq[a] - plane;
      if (dp * dq > 0.0 || dp == dq) continue;
      const double t = dp / (dp - dq);
      const Eigen::Vector3d x = lp + t * (lq - lp);
      bool within = true;
      for (int c = 0; c < 3; ++c) {
        if (c != a && std::abs(x[c]) > b.half_extents[c] + eps) within = false;
      }
      if (within) return true;
    }
  }
  return false;
}

bool bruteOverlap(const OrientedBox& a, const OrientedBox& b, double eps) {
  for (int k = 0; k < 8; ++k) {
    if (inside(b, corner(a, k), eps) || inside(a, corner(b, k), eps)) return true;
  }
  for (const auto* pair : {&a, &b}) {
    const OrientedBox& x = *pair;
    const OrientedBox& y = pair == &a ? b : a;
    for (int k = 0; k < 8; ++k) {
      for (int axis = 0; axis < 3; ++axis) {
        const int l = k ^ (1 << axis);
        if (l < k) continue;
        if (segmentHitsFace(y, corner(x, k), corner(x, l), eps)) return true;
      }
    }
  }
  return false;
}

TEST(ObbBoxAdjacency, SatAgreesWithBruteForceOnRandomBoxes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-0.3, 0.3), size(0.005, 0.2), angle(-M_PI, M_PI);
  std::size_t checked = 0, overlapping = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    auto randomBox = [&] {
      const Eigen::Vector3d axis = Eigen::Vector3d(pos(rng), pos(rng), pos(rng)).normalized();
      const Eigen::Matrix3d R = Eigen::AngleAxisd(angle(rng), axis).toRotationMatrix();
      return makeBox({pos(rng), pos(rng), pos(rng)}, R, {size(rng), size(rng), size(rng)});
    };
    const OrientedBox a = randomBox(), b = randomBox();
    // Skip touching cases, where the answer depends on rounding: the oracle must agree with itself
    // for slightly smaller and larger boxes.
    const bool lo = bruteOverlap(a, b, -1e-7), hi = bruteOverlap(a, b, 1e-7);
    if (lo != hi) continue;
    ++checked;
    overlapping += lo;
    EXPECT_EQ(boxesOverlapSat(a, b), lo) << "trial " << trial;
    EXPECT_EQ(boxesOverlapSat(b, a), lo) << "trial " << trial;
  }
  EXPECT_GT(checked, 3900u);
  EXPECT_GT(overlapping, 300u);  // both outcomes well represented
  EXPECT_LT(overlapping, checked - 300u);
}

TEST(ObbBoxAdjacency, EdgeOnEdgeCrossingIsSeparatedOnlyByACrossAxis) {
  // Two long thin boxes crossing like an X, one lifted just above the other: only an edge-edge
  // axis (a cross product) separates them, face normals do not.
  const Eigen::Matrix3d R1 = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d R2 = (Eigen::AngleAxisd(-M_PI / 4, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitX())).toRotationMatrix();
  const OrientedBox a = makeBox(Eigen::Vector3d::Zero(), R1, {0.5, 0.01, 0.01});
  for (double lift : {0.012, 0.03, 0.05}) {
    const OrientedBox b = makeBox({0.0, 0.0, lift}, R2, {0.5, 0.01, 0.01});
    EXPECT_EQ(boxesOverlapSat(a, b), bruteOverlap(a, b, 0.0)) << lift;
  }
}

// A Reeb graph made by hand: a chain of nodes every 2 cm along each polyline, ring crossings of
// radius r around each node, linked consecutively.
struct HandGraph {
  ReebGraph g;
  std::size_t add(const Eigen::Vector3d& p, const Eigen::Vector3d& dir, double r) {
    ReebNode n;
    n.position = p;
    const Eigen::Vector3d u = dir.unitOrthogonal(), v = dir.cross(u);
    for (int k = 0; k < 12; ++k) n.crossings.push_back(p + r * (std::cos(k * M_PI / 6) * u + std::sin(k * M_PI / 6) * v));
    g.nodes.push_back(n);
    return g.nodes.size() - 1;
  }
  void link(std::size_t a, std::size_t b) {
    g.nodes[a].above.push_back(b);
    g.nodes[b].below.push_back(a);
    g.nodes[a].edges.push_back(g.edges.size());
    g.nodes[b].edges.push_back(g.edges.size());
    g.edges.push_back({a, b, (g.nodes[a].position - g.nodes[b].position).norm()});
  }
  // Nodes from `from` (exclusive when prev given) to `to`, returns the last.
  std::size_t chain(std::size_t prev, const Eigen::Vector3d& from, const Eigen::Vector3d& to, double r) {
    const int n = int(std::round((to - from).norm() / 0.02));
    const Eigen::Vector3d dir = (to - from).normalized();
    for (int i = 1; i <= n; ++i) {
      const std::size_t v = add(from + (to - from) * (double(i) / n), dir, r);
      link(prev, v);
      prev = v;
    }
    return prev;
  }
};

TEST(ObbBoxAdjacency, EndpointBoxesAreTheTipsOfAY) {
  HandGraph h;
  const Eigen::Vector3d start(-0.5, 0.0, 0.0), j(0.0, 0.0, 0.0), a(0.4, 0.3, 0.0), b(0.35, -0.35, 0.1);
  const std::size_t s = h.add(start, Eigen::Vector3d::UnitX(), 0.02);
  const std::size_t jn = h.chain(s, start, j, 0.02);
  const std::size_t ta = h.chain(jn, j, a, 0.015);
  const std::size_t tb = h.chain(jn, j, b, 0.015);
  const ReebBoxes boxes = groupReebNodes(h.g);
  // Adjacency is symmetric and every box has a neighbour (the graph is connected).
  for (std::size_t i = 0; i < boxes.boxes.size(); ++i) {
    EXPECT_FALSE(boxes.boxes[i].adjacent.empty()) << i;
    for (std::size_t k : boxes.boxes[i].adjacent) {
      const auto& back = boxes.boxes[k].adjacent;
      EXPECT_NE(std::find(back.begin(), back.end(), i), back.end());
    }
  }
  ASSERT_EQ(boxes.endpoints.size(), 3u);
  std::vector<std::size_t> found = boxes.endpoints;
  std::sort(found.begin(), found.end());
  std::vector<std::size_t> tips{s, ta, tb};
  std::sort(tips.begin(), tips.end());
  EXPECT_EQ(found, tips);
  // Every node is in exactly one box, and each box encloses its nodes' sections.
  std::vector<int> seen(h.g.nodes.size(), 0);
  for (const ReebBox& box : boxes.boxes) {
    for (std::size_t v : box.nodes) {
      ++seen[v];
      for (const auto& c : h.g.nodes[v].crossings) EXPECT_TRUE(box.box.contains(c, 1e-9));
    }
  }
  for (int c : seen) EXPECT_EQ(c, 1);
}

}  // namespace
}  // namespace twin
