// The catenary solver against its defining properties, checked independently of its closed forms:
// the curve length by numerical integration of z(x), the end points, the catenary ODE
// z'' = sqrt(1 + z'^2) / a by finite differences, the level-span sag from a bisection solution of
// L = 2 a sinh(h / 2a), the parabolic limit of near-taut ropes, and the plumb-line limit.
#include "sim/catenary.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

#include "twin/core/error.h"

namespace twin::sim {
namespace {

struct Case {
  double span, rise, slack;  // slack: length / chord
};

const Case kCases[] = {
    {1.0, 0.0, 1.2},   {1.0, 0.0, 1.0001}, {1.0, 0.0, 1.000001}, {1.0, 0.0, 5.0},  {2.5, 0.7, 1.05},
    {0.5, -0.3, 1.5},  {3.0, 1.0, 1.01},   {0.8, 2.0, 1.3},      {1.0, -0.99, 1.02}, {0.02, 0.0, 40.0},
};

// Length of the curve (x, z(x)) over [0, span] by polylines with n and 2n pieces and Richardson
// extrapolation (the polyline error is O(1/n^2)).
double integratedLength(const Catenary& c, int n) {
  auto poly = [&](int m) {
    double len = 0.0, z0 = c.heightAt(0.0);
    for (int i = 1; i <= m; ++i) {
      const double x0 = c.span() * (i - 1) / m, x1 = c.span() * i / m;
      const double z1 = c.heightAt(x1);
      len += std::hypot(x1 - x0, z1 - z0);
      z0 = z1;
    }
    return len;
  };
  const double a = poly(n), b = poly(2 * n);
  return (4.0 * b - a) / 3.0;
}

TEST(Catenary, PassesThroughBothEndsWithItsLength) {
  for (const Case& k : kCases) {
    const Eigen::Vector3d a(0.3, -0.2, 1.0);
    const Eigen::Vector3d dir = Eigen::Vector3d(1.0, 2.0, 0.0).normalized();
    const Eigen::Vector3d b = a + k.span * dir + Eigen::Vector3d(0, 0, k.rise);
    const double L = k.slack * (b - a).norm();
    const Catenary c = Catenary::between(a, b, L);
    SCOPED_TRACE("span " + std::to_string(k.span) + " rise " + std::to_string(k.rise) + " slack " +
                 std::to_string(k.slack));
    EXPECT_LT((c.pointAt(0.0) - a).norm(), 1e-12);
    EXPECT_LT((c.pointAt(L) - b).norm(), 1e-9 * L);
    EXPECT_NEAR(c.heightAt(c.span()), k.rise, 1e-10 * L);
    EXPECT_NEAR(integratedLength(c, 200000), L, 1e-8 * L);
    // Arc length of the closed form matches, and the curve stays in the vertical plane through a, b.
    EXPECT_NEAR(c.arcLengthAt(c.span()), L, 1e-10 * L);
    for (int i = 0; i <= 50; ++i) {
      const Eigen::Vector3d p = c.pointAt(L * i / 50);
      const Eigen::Vector3d off = p - a;
      EXPECT_LT(std::abs(off.dot(dir.cross(Eigen::Vector3d::UnitZ()))), 1e-9 * L);
    }
  }
}

TEST(Catenary, SatisfiesTheCatenaryEquation) {
  for (const Case& k : kCases) {
    const Catenary c = Catenary::between({0, 0, 0}, {k.span, 0, k.rise}, k.slack * std::hypot(k.span, k.rise));
    SCOPED_TRACE("slack " + std::to_string(k.slack));
    const double a = c.parameter();
    const double dx = 1e-4 * c.span();
    for (int i = 1; i < 20; ++i) {
      const double x = c.span() * i / 20;
      const double zm = c.heightAt(x - dx), z0 = c.heightAt(x), zp = c.heightAt(x + dx);
      const double d1 = (zp - zm) / (2 * dx), d2 = (zp - 2 * z0 + zm) / (dx * dx);
      const double expected = std::sqrt(1.0 + d1 * d1) / a;
      // Finite differences of a huge-a near-taut curve lose digits: compare with a tolerance scaled
      // to the rounding of z (1e-16 |z| / dx^2).
      const double tol = 1e-4 * expected + 1e-13 * (std::abs(z0) + c.span()) / (dx * dx);
      EXPECT_NEAR(d2, expected, tol) << "x = " << x;
    }
  }
}

// Independent solution of L = 2 a sinh(h / 2a) by bisection on a.
double bisectParameter(double h, double L) {
  double lo = 1e-9, hi = 1e12;
  for (int i = 0; i < 400; ++i) {
    const double mid = std::sqrt(lo * hi);
    (2 * mid * std::sinh(h / (2 * mid)) > L ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

TEST(Catenary, LevelSpanSagFormula) {
  for (double slack : {1.00001, 1.001, 1.05, 1.2, 2.0, 5.0}) {
    const double h = 1.7, L = slack * h;
    const Catenary c = Catenary::between({0, 0, 2}, {h, 0, 2}, L);
    const double a = bisectParameter(h, L);
    EXPECT_NEAR(c.parameter(), a, 1e-7 * a) << slack;
    // Level supports: (sag + a)^2 = a^2 + (L/2)^2.
    const double sag = std::sqrt(a * a + 0.25 * L * L) - a;
    EXPECT_NEAR(c.sagBelowChord(), sag, 1e-7 * L) << slack;
    EXPECT_NEAR(c.lowestPoint().z(), 2.0 - sag, 1e-7 * L) << slack;
    EXPECT_NEAR(c.lowestPoint().x(), 0.5 * h, 1e-9) << slack;
  }
}

TEST(Catenary, NearTautRopeApproachesTheParabola) {
  // Small sag s: L = h + 8 s^2 / (3 h) + O(s^4 / h^3), so s = sqrt(3 h (L - h) / 8) to first order.
  for (double excess : {1e-4, 1e-6, 1e-9, 1e-12}) {
    const double h = 2.0, L = h * (1.0 + excess);
    const Catenary c = Catenary::between({0, 0, 0}, {0, h, 0}, L);
    const double s = std::sqrt(3.0 * h * (L - h) / 8.0);
    EXPECT_NEAR(c.sagBelowChord(), s, 2.0 * excess * s + 1e-12) << excess;
    EXPECT_LT((c.pointAt(L) - Eigen::Vector3d(0, h, 0)).norm(), 1e-9);
  }
}

TEST(Catenary, VerySlackRopeHangsNearlyFolded) {
  // 40 times the span: the two halves hang almost vertically, the bottom close to L/2 below.
  const Catenary c = Catenary::between({0, 0, 0}, {0.1, 0, 0}, 4.0);
  EXPECT_NEAR(c.sagBelowChord(), 2.0, 0.1);
  EXPECT_LT(c.sagBelowChord(), 2.0);
  EXPECT_NEAR(integratedLength(c, 400000), 4.0, 1e-6);
  EXPECT_LT(c.parameter(), 0.02);
}

TEST(Catenary, PlumbLinePair) {
  const Catenary c = Catenary::between({1, 1, 3}, {1, 1, 2}, 2.0);
  EXPECT_TRUE(c.vertical());
  // Down 1.5 from the top, up 0.5 to the lower point.
  EXPECT_LT((c.lowestPoint() - Eigen::Vector3d(1, 1, 1.5)).norm(), 1e-12);
  EXPECT_LT((c.pointAt(1.0) - Eigen::Vector3d(1, 1, 2.0)).norm(), 1e-12);
  EXPECT_LT((c.pointAt(2.0) - Eigen::Vector3d(1, 1, 2.0)).norm(), 1e-12);
  EXPECT_NEAR(c.sagBelowChord(), 0.5, 1e-12);
}

TEST(Catenary, LowestPointAndTangentsAgreeWithSamples) {
  const Catenary c = Catenary::between({0, 0, 0}, {1.2, 0.4, 0.5}, 2.0);
  const std::vector<Eigen::Vector3d> pts = c.sample(20000);
  double zmin = std::numeric_limits<double>::infinity();
  for (const auto& p : pts) zmin = std::min(zmin, p.z());
  EXPECT_NEAR(c.lowestPoint().z(), zmin, 1e-7);
  for (int i = 1; i < 10; ++i) {
    const double s = 0.2 * i, ds = 1e-5;
    const Eigen::Vector3d fd = (c.pointAt(s + ds) - c.pointAt(s - ds)).normalized();
    EXPECT_LT((c.tangentAt(s) - fd).norm(), 1e-8) << s;
  }
  // Equal arc spacing: the chords of a fine sampling are equal to within the curvature effect.
  double total = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const double chord = (pts[i] - pts[i - 1]).norm();
    EXPECT_NEAR(chord, 2.0 / 20000, 1e-9);
    total += chord;
  }
  EXPECT_NEAR(total, 2.0, 1e-8);
  EXPECT_LE(total, 2.0);
}

TEST(Catenary, AnyGravityDirection) {
  // The same rope in a Y-up world: the curve is the Z-up one rotated.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d a(0, 0, 0), b(1.0, 0.2, 0.3);
  const Catenary zup = Catenary::between(a, b, 1.5);
  const Catenary yup = Catenary::between(R * a, R * b, 1.5, R * Eigen::Vector3d(0, 0, -9.81));
  EXPECT_NEAR((R * Eigen::Vector3d(0, 0, -1)).y(), -1.0, 1e-12);
  for (int i = 0; i <= 10; ++i) {
    EXPECT_LT((yup.pointAt(0.15 * i) - R * zup.pointAt(0.15 * i)).norm(), 1e-10);
  }
}

TEST(Catenary, BadInputThrows) {
  EXPECT_THROW(Catenary::between({0, 0, 0}, {1, 0, 0}, 1.0), InputError);   // taut
  EXPECT_THROW(Catenary::between({0, 0, 0}, {1, 0, 0}, 0.5), InputError);   // too short
  EXPECT_THROW(Catenary::between({0, 0, 0}, {1, 0, 0}, -2.0), InputError);
  EXPECT_THROW(Catenary::between({0, 0, 0}, {1, 0, 0}, std::nan("")), InputError);
  EXPECT_THROW(Catenary::between({0, std::nan(""), 0}, {1, 0, 0}, 2.0), InputError);
  EXPECT_THROW(Catenary::between({0, 0, 0}, {1, 0, INFINITY}, 2.0), InputError);
  EXPECT_THROW(Catenary::between({0, 0, 0}, {1, 0, 0}, 2.0, Eigen::Vector3d::Zero()), InputError);
  try {
    Catenary::between({0, 0, 0}, {3, 4, 0}, 4.0, Eigen::Vector3d(0, 0, -9.81), "cell.yaml");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "cell.yaml");
    EXPECT_EQ(e.field(), "length_m");
    EXPECT_NE(e.expected().find("5 m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace twin::sim
