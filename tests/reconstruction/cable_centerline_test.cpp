// The centerline from points on a cable's visible surface: circle fits in the plane (analytic
// circles and arcs), then synthetic cables - the upper half of a tube around a known curve, with
// noise - against the known axis and radius.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "reconstruction/cable_centerline.h"
#include "reconstruction/cable_ordering.h"

namespace twin {
namespace {

TEST(CircleFit2d, RecoversACircleFromAFullAndAPartialArc) {
  for (double span : {2 * M_PI, M_PI, 0.5 * M_PI}) {
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i < 40; ++i) {
      const double a = 0.3 + span * i / 39.0;
      pts.emplace_back(1.5 + 0.7 * std::cos(a), -2.0 + 0.7 * std::sin(a));
    }
    const auto fit = fitCircle2d(pts);
    ASSERT_TRUE(fit.has_value()) << span;
    EXPECT_NEAR(fit->center.x(), 1.5, 1e-9);
    EXPECT_NEAR(fit->center.y(), -2.0, 1e-9);
    EXPECT_NEAR(fit->radius, 0.7, 1e-9);
    EXPECT_LT(fit->rms, 1e-9);
    // Along rays from a sensor far up +y: the same circle, freely and with the radius held.
    std::vector<Eigen::Vector2d> rays;
    for (const auto& p : pts) rays.push_back((Eigen::Vector2d(1.5, 100.0) - p).normalized());
    CircleFit2d start;  // where the pipeline starts: near, a little small (the geometric fit)
    start.center = {1.45, -2.05};
    start.radius = 0.63;
    std::vector<Eigen::Vector2d> visible, visible_rays;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if ((pts[i] - Eigen::Vector2d(1.5, -2.0)).dot(rays[i]) > 0.3 * 0.7) {  // seen at most 72 deg off the normal
        visible.push_back(pts[i]);
        visible_rays.push_back(rays[i]);
      }
    }
    if (visible.size() < 5) continue;
    const auto along = fitCircleAlongRays2d(visible, visible_rays, start);
    ASSERT_TRUE(along.has_value()) << span;
    EXPECT_NEAR((along->center - Eigen::Vector2d(1.5, -2.0)).norm(), 0.0, 1e-7) << span;
    EXPECT_NEAR(along->radius, 0.7, 1e-7) << span;
    const auto fixed = fitCircleAlongRays2d(visible, visible_rays, start, 0.7);
    ASSERT_TRUE(fixed.has_value());
    EXPECT_NEAR((fixed->center - Eigen::Vector2d(1.5, -2.0)).norm(), 0.0, 1e-7);
  }
  EXPECT_FALSE(fitCircle2d({{0, 0}, {1, 1}}).has_value());
  EXPECT_FALSE(fitCircle2d({{0, 0}, {1, 1}, {2, 2}, {3, 3}}).has_value());  // collinear
}

// Points on the upper half (angles within `half_angle` of +z) of a tube of radius r around
// axis(s), s in [0, length], noise sigma along z (a camera above), shuffled.
struct Tube {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> axis;
};
template <class Axis>
Tube sampleTube(Axis axis, double length, double r, double half_angle, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, sigma);
  Tube t;
  for (double s = 0; s <= length + 1e-12; s += 0.0005) t.axis.push_back(axis(s));
  const int n = int(length / 0.0005 * 60);
  for (int i = 0; i < n; ++i) {
    const double s = u(rng) * length;
    const Eigen::Vector3d c = axis(s);
    const Eigen::Vector3d tangent = (axis(std::min(length, s + 1e-4)) - axis(std::max(0.0, s - 1e-4))).normalized();
    const Eigen::Vector3d up = (Eigen::Vector3d::UnitZ() - tangent.z() * tangent).normalized();
    const Eigen::Vector3d side = tangent.cross(up);
    const double a = (2 * u(rng) - 1) * half_angle;
    Eigen::Vector3d p = c + r * (std::cos(a) * up + std::sin(a) * side);
    p.z() += noise(rng);
    t.points.push_back(p);
  }
  return t;
}

double meanDistanceToAxis(const std::vector<Eigen::Vector3d>& centers, const std::vector<Eigen::Vector3d>& axis) {
  std::vector<double> arc(axis.size(), 0.0);
  for (std::size_t i = 1; i < axis.size(); ++i) arc[i] = arc[i - 1] + (axis[i] - axis[i - 1]).norm();
  double sum = 0.0;
  for (const auto& c : centers) sum += projectOntoPolyline(c, axis, arc).distance;
  return sum / double(centers.size());
}

TEST(CableCenterline, FindsTheAxisOneRadiusBelowTheVisibleSurface) {
  const double r = 0.0013;
  auto straight = [](double s) { return Eigen::Vector3d(s, 0.02 * s, 0.0213); };
  const Tube tube = sampleTube(straight, 0.1, r, 1.3, 0.00026, 1);
  const CableOrdering order = orderCablePoints(tube.points);
  const CableCenterline line = cableCenterline(tube.points, order);
  ASSERT_GT(line.centers.size(), 40u);
  EXPECT_NEAR(line.radius_m, r, 0.05 * r);
  EXPECT_LT(meanDistanceToAxis(line.centers, tube.axis), 0.1e-3);
  // The surface points themselves lie one radius off the axis: the trap the centres avoid.
  EXPECT_GT(meanDistanceToAxis(order.backbone, tube.axis), 0.8 * r);
}

TEST(CableCenterline, FollowsABendAndAGivenRadius) {
  const double r = 0.00115, R = 0.04;
  auto arc = [&](double s) { return Eigen::Vector3d(R * std::sin(s / R), R - R * std::cos(s / R), 0.02115); };
  const Tube tube = sampleTube(arc, 0.08, r, 1.2, 0.0002, 2);
  const CableOrdering order = orderCablePoints(tube.points);
  CableCenterlineParams params;
  params.radius_m = r;
  const CableCenterline line = cableCenterline(tube.points, order, params);
  EXPECT_FALSE(line.radius_estimated);
  EXPECT_DOUBLE_EQ(line.radius_m, r);
  EXPECT_LT(meanDistanceToAxis(line.centers, tube.axis), 0.1e-3);
}

}  // namespace
}  // namespace twin
