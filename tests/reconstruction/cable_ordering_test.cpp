// Ordering the points of a cable: shuffled points around a known 3-D curve with a hidden stretch
// come out in order along it, the gap reported where it is, a stray cluster of the same colour
// dropped; and the k-d tree under it against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "reconstruction/cable_ordering.h"
#include "reconstruction/neighbour_search.h"

namespace twin {
namespace {

Eigen::Vector3d curve(double s) {  // an S along x, 240 mm of chord
  return {s, 0.03 * std::sin(s / 0.04), 0.0213 + 0.002 * std::exp(-std::pow((s - 0.15) / 0.01, 2))};
}

TEST(CableOrdering, OrdersShuffledPointsAndBridgesTheHiddenStretch) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 0.0005);
  std::vector<Eigen::Vector3d> pts;
  std::vector<double> truth_s;
  while (pts.size() < 6000) {
    const double s = 0.24 * u(rng);
    if (s > 0.09 && s < 0.1) continue;  // hidden under a holder
    pts.push_back(curve(s) + Eigen::Vector3d(n(rng), n(rng), n(rng)));
    truth_s.push_back(s);
  }
  for (int i = 0; i < 40; ++i) {  // a stray cluster 25 mm off the cable
    pts.push_back(curve(0.05) + Eigen::Vector3d(0.0, 0.025, 0.0) + Eigen::Vector3d(n(rng), n(rng), n(rng)));
    truth_s.push_back(-1.0);
  }
  const CableOrdering o = orderCablePoints(pts);
  EXPECT_EQ(o.dropped_points, 40u);
  ASSERT_EQ(o.order.size(), 6000u);
  // Monotone along the truth (either direction), up to the noise (0.5 mm each way: 3 mm is 6 sigma).
  const bool forward = truth_s[o.order.front()] < truth_s[o.order.back()];
  std::size_t inversions = 0;
  for (std::size_t k = 1; k < o.order.size(); ++k) {
    const double a = truth_s[o.order[k - 1]], b = truth_s[o.order[k]];
    if (forward ? b < a - 0.003 : b > a + 0.003) ++inversions;
  }
  EXPECT_EQ(inversions, 0u);
  ASSERT_EQ(o.gaps.size(), 1u);
  EXPECT_NEAR(o.gaps[0].to_m - o.gaps[0].from_m, 0.01, 0.002);
  // The arc along the backbone is the arc along the cable (the backbone keeps a little of the
  // zigzag of the spanning tree across the cable's width).
  double length = 0.0;
  for (double s = 0.0; s < 0.24; s += 0.0001) length += (curve(s + 0.0001) - curve(s)).norm();
  const double span = o.point_arc[o.order.back()] - o.point_arc[o.order.front()];
  EXPECT_NEAR(span, length, 0.03 * length);
}

TEST(NeighbourSearch, AgreesWithBruteForce) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<Eigen::Vector3f> pts(3000);
  for (auto& p : pts) p = {u(rng), u(rng), std::round(u(rng) * 4) / 4};  // many equal distances
  const NeighbourSearch search(pts);
  std::vector<Neighbour> knn, within;
  for (int q = 0; q < 50; ++q) {
    const Eigen::Vector3f x(u(rng), u(rng), 0.5f);
    std::vector<Neighbour> brute;
    for (std::uint32_t i = 0; i < pts.size(); ++i) brute.push_back({i, (pts[i] - x).squaredNorm()});
    std::sort(brute.begin(), brute.end(), [](const Neighbour& a, const Neighbour& b) {
      return a.squared_distance < b.squared_distance || (a.squared_distance == b.squared_distance && a.index < b.index);
    });
    search.knn(x, 12, knn);
    ASSERT_EQ(knn.size(), 12u);
    for (std::size_t k = 0; k < 12; ++k) EXPECT_EQ(knn[k].index, brute[k].index);
    Neighbour nearest;
    ASSERT_TRUE(search.nearest(x, nearest));
    EXPECT_EQ(nearest.index, brute[0].index);
    search.radius(x, 0.1f, within);
    std::size_t expected = 0;
    while (expected < brute.size() && brute[expected].squared_distance <= 0.1f * 0.1f) ++expected;
    EXPECT_EQ(within.size(), expected);
  }
  Neighbour none;
  EXPECT_FALSE(search.nearest({5, 5, 5}, none, 1.0f));
}

}  // namespace
}  // namespace twin
