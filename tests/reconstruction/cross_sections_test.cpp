// Cross-sections of a wireframe: on an analytic cylinder every crossing lies in its plane at the
// radius from the axis; edges of a far piece of the same wireframe (a harness passing by itself)
// do not leak into a section.
#include "reconstruction/cross_sections.h"

#include <gtest/gtest.h>

#include <cmath>

namespace twin {
namespace {

// Rings of `around` points every 5 mm along x, joined along and around.
// Staggered: odd rings turned by half a step, so axial edges are chords of the surface.
void addCylinder(Wireframe& w, const Eigen::Vector3d& origin, double r, double length, int around,
                 bool staggered = false) {
  const std::uint32_t base = std::uint32_t(w.vertices.size());
  const int rings = int(std::lround(length / 0.005)) + 1;
  for (int i = 0; i < rings; ++i)
    for (int k = 0; k < around; ++k) {
      const double a = 2.0 * M_PI * (k + (staggered ? 0.5 * (i % 2) : 0.0)) / around;
      w.vertices.push_back(origin + Eigen::Vector3d(0.005 * i, r * std::cos(a), r * std::sin(a)));
    }
  for (int i = 0; i < rings; ++i)
    for (int k = 0; k < around; ++k) {
      const std::uint32_t v = base + std::uint32_t(i * around + k);
      if (i + 1 < rings) w.edges.push_back({v, v + std::uint32_t(around)});
      w.edges.push_back({std::min(v, base + std::uint32_t(i * around + (k + 1) % around)),
                         std::max(v, base + std::uint32_t(i * around + (k + 1) % around))});
    }
}

std::vector<CuttingPlaneAt> planesAlongX(double x0, double x1, double step) {
  std::vector<Eigen::Vector3d> p, t;
  std::vector<double> s;
  for (double x = x0; x <= x1 + 1e-9; x += step) {
    p.emplace_back(x, 0.0, 0.0);
    t.emplace_back(1.0, 0.0, 0.0);
    s.push_back(x - x0);
  }
  return cuttingPlanes(p, t, s);
}

TEST(CrossSections, CylinderCrossingsLieOnTheCircle) {
  Wireframe w;
  addCylinder(w, Eigen::Vector3d::Zero(), 0.02, 0.5, 24);
  const auto planes = planesAlongX(0.0123, 0.4823, 0.01);
  const auto sections = crossSections(w, planes);
  ASSERT_EQ(sections.size(), planes.size());
  for (const CrossSection& s : sections) {
    EXPECT_EQ(s.points.size(), 24u);  // one axial edge per around position
    for (const auto& q : s.points) {
      EXPECT_NEAR((q - s.plane.point).dot(s.plane.normal), 0.0, 1e-12);
      EXPECT_NEAR(std::hypot(q.y(), q.z()), 0.02, 1e-12);
    }
    for (double c : s.chord_terms) EXPECT_NEAR(c, 0.0, 1e-20);  // edges along the surface
  }
}

TEST(CrossSections, ChordTermsGiveTheSagittaOfStaggeredEdges) {
  Wireframe w;
  addCylinder(w, Eigen::Vector3d::Zero(), 0.02, 0.5, 24, true);
  const auto sections = crossSections(w, planesAlongX(0.0123, 0.4823, 0.01));
  for (const CrossSection& s : sections) {
    ASSERT_EQ(s.chord_terms.size(), s.points.size());
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const double inside = 0.02 - std::hypot(s.points[i].y(), s.points[i].z());
      EXPECT_GT(inside, 0.0);
      // The chord's sagitta at t, t (1 - t) |c|^2 / (2 R), to second order.
      EXPECT_NEAR(inside, s.chord_terms[i] / (2.0 * 0.02), 1e-7);
    }
  }
}

TEST(CrossSections, FarPiecesDoNotLeak) {
  Wireframe w;
  addCylinder(w, Eigen::Vector3d::Zero(), 0.02, 0.5, 16);
  // The same harness coming back 6 cm away (within max_radius of the planes, but far along the
  // centerline: its nearest plane is not this part's) - only the planes of the first half exist.
  addCylinder(w, Eigen::Vector3d(0.0, 0.0, 0.06), 0.02, 0.5, 16);
  std::vector<Eigen::Vector3d> p, t;
  std::vector<double> s;
  for (int i = 0; i <= 45; ++i) {
    p.emplace_back(0.0123 + 0.01 * i, 0.0, 0.0);
    t.emplace_back(1.0, 0.0, 0.0);
    s.push_back(0.01 * i);
  }
  // The centerline runs on along the second piece, the opposite way, so its edges find their
  // nearest planes there.
  for (int i = 0; i <= 45; ++i) {
    p.emplace_back(0.4623 - 0.01 * i, 0.0, 0.06);
    t.emplace_back(-1.0, 0.0, 0.0);
    s.push_back(0.46 + 0.06 + 0.01 * i);
  }
  CrossSectionParams params;
  params.max_radius_m = 0.1;
  const auto sections = crossSections(w, cuttingPlanes(p, t, s), params);
  // Away from the jump between the two runs (indices 45/46, adjacent in index and place):
  for (std::size_t k = 0; k < sections.size(); ++k) {
    if (k > 40 && k < 51) continue;
    const double z = k <= 45 ? 0.0 : 0.06;
    EXPECT_EQ(sections[k].points.size(), 16u) << k;
    for (const auto& q : sections[k].points) EXPECT_NEAR(std::hypot(q.y(), q.z() - z), 0.02, 1e-9) << k;
  }
}

TEST(CrossSections, MaxRadiusBoundsTheSection) {
  Wireframe w;
  addCylinder(w, Eigen::Vector3d::Zero(), 0.05, 0.2, 12);
  CrossSectionParams params;
  params.max_radius_m = 0.03;
  for (const auto& s : crossSections(w, planesAlongX(0.05, 0.15, 0.01), params)) EXPECT_TRUE(s.points.empty());
}

}  // namespace
}  // namespace twin
