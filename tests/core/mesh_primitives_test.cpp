// Primitives against closed-form areas and volumes (the divergence-theorem volume of the mesh, and
// the exact value of the inscribed polygonal solid where one exists), watertightness by edge
// counting, outward orientation, and rotation-minimizing frames against their defining property.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "twin/core/mesh.h"
#include "twin/core/mesh_primitives.h"
#include "twin/core/mesh_topology.h"

namespace twin {
namespace {

constexpr double kPi = std::numbers::pi;

// Area of the regular n-gon inscribed in a circle of radius r.
double ngonArea(double r, int n) { return 0.5 * n * r * r * std::sin(2.0 * kPi / n); }

void expectClosed(const Mesh& m, const char* what) {
  const MeshTopology t = analyzeTopology(m);
  EXPECT_TRUE(t.watertight()) << what << ": boundary " << t.boundary_edges << " nonmanifold "
                              << t.nonmanifold_edges << " misoriented " << t.misoriented_edges
                              << " degenerate " << t.degenerate_triangles;
  EXPECT_EQ(t.unreferenced_vertices, 0u) << what;
  EXPECT_GT(m.signedVolume(), 0.0) << what << " faces inward";
  // Euler characteristic of a closed genus-0 surface: V - E + F = 2.
}

int euler(const Mesh& m) {
  return int(m.vertices.size()) - int(analyzeTopology(m).edges) + int(m.triangles.size());
}

TEST(MeshTopology, TetrahedronAndItsDefects) {
  Mesh tet;
  tet.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  EXPECT_TRUE(analyzeTopology(tet).watertight());
  EXPECT_NEAR(tet.signedVolume(), 1.0 / 6.0, 1e-15);
  EXPECT_EQ(analyzeTopology(tet).edges, 6u);

  Mesh open = tet;
  open.triangles.pop_back();
  EXPECT_EQ(analyzeTopology(open).boundary_edges, 3u);
  EXPECT_FALSE(analyzeTopology(open).watertight());

  Mesh flipped = tet;
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  EXPECT_EQ(analyzeTopology(flipped).misoriented_edges, 3u);
  EXPECT_FALSE(analyzeTopology(flipped).watertight());

  Mesh doubled = tet;
  doubled.triangles.push_back(tet.triangles[0]);
  EXPECT_EQ(analyzeTopology(doubled).nonmanifold_edges, 3u);

  Mesh inward = tet;
  inward.flipOrientation();
  EXPECT_TRUE(analyzeTopology(inward).watertight());
  EXPECT_NEAR(inward.signedVolume(), -1.0 / 6.0, 1e-15);
}

TEST(Mesh, TransformKeepsOrientationUnderReflection) {
  Mesh box = makeBox({1.0, 2.0, 3.0});
  Eigen::Isometry3d mirror = Eigen::Isometry3d::Identity();
  mirror.linear() = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  mirror.translation() = Eigen::Vector3d(5, 0, 0);
  const Mesh m = box.transformed(mirror);
  EXPECT_NEAR(m.signedVolume(), 6.0, 1e-12);
  EXPECT_NEAR(m.bounds().min().x(), 4.5, 1e-15);
  Mesh s = box;
  s.scale({-2.0, 1.0, 1.0});
  EXPECT_NEAR(s.signedVolume(), 12.0, 1e-12);
  Mesh two = box;
  two.append(m);
  EXPECT_EQ(two.triangles.size(), 24u);
  EXPECT_NEAR(two.signedVolume(), 12.0, 1e-12);
  EXPECT_NEAR(two.area(), 2.0 * 22.0, 1e-12);
}

TEST(MeshPrimitives, BoxIsExact) {
  const Mesh b = makeBox({0.2, 0.3, 0.5});
  expectClosed(b, "box");
  EXPECT_EQ(b.triangles.size(), 12u);
  EXPECT_NEAR(b.signedVolume(), 0.2 * 0.3 * 0.5, 1e-15);
  EXPECT_NEAR(b.area(), 2 * (0.06 + 0.15 + 0.1), 1e-15);
  EXPECT_NEAR(b.bounds().min().z(), -0.25, 1e-15);
  EXPECT_EQ(euler(b), 2);
  EXPECT_THROW(makeBox({0.0, 1.0, 1.0}), std::invalid_argument);
}

TEST(MeshPrimitives, CylinderMatchesPolygonPrismAndConverges) {
  const double r = 0.08, L = 0.5;
  for (int n : {8, 32, 128}) {
    const Mesh c = makeCylinder(r, L, n);
    expectClosed(c, "cylinder");
    EXPECT_EQ(euler(c), 2);
    EXPECT_NEAR(c.signedVolume(), ngonArea(r, n) * L, 1e-14);
    const double side = n * 2.0 * r * std::sin(kPi / n) * L;
    EXPECT_NEAR(c.area(), side + 2.0 * ngonArea(r, n), 1e-13);
    // Inscribed polygon: relative volume error 1 - sin(2 pi/n)/(2 pi/n) ~ (2 pi/n)^2 / 6.
    const double rel = 1.0 - c.signedVolume() / (kPi * r * r * L);
    EXPECT_GT(rel, 0.0);
    EXPECT_LT(rel, std::pow(2.0 * kPi / n, 2) / 6.0 * 1.01);
    EXPECT_NEAR(c.bounds().max().z(), L / 2, 1e-15);
  }
  EXPECT_THROW(makeCylinder(0.1, 0.2, 2), std::invalid_argument);
}

TEST(MeshPrimitives, SphereVolumeAndAreaConverge) {
  const double R = 0.3;
  double previous = 1.0;
  for (int n : {16, 32, 64}) {
    const Mesh s = makeSphere(R, n, n / 2);
    expectClosed(s, "sphere");
    EXPECT_EQ(euler(s), 2);
    const double err_v = std::abs(s.signedVolume() / (4.0 / 3.0 * kPi * R * R * R) - 1.0);
    const double err_a = std::abs(s.area() / (4.0 * kPi * R * R) - 1.0);
    EXPECT_LT(err_v, 8.0 / (n * n) * 4.0);
    EXPECT_LT(err_a, 8.0 / (n * n) * 4.0);
    EXPECT_LT(err_v, previous / 3.0);  // second order: halving the step quarters the error
    previous = err_v;
    EXPECT_NEAR(s.bounds().max().z(), R, 1e-15);
    for (const Eigen::Vector3d& v : s.vertices) EXPECT_NEAR(v.norm(), R, 1e-15);
  }
}

TEST(MeshPrimitives, CapsuleFrustumTorusRing) {
  const double r = 0.05, L = 0.4;
  const Mesh cap = makeCapsule(r, L, 64, 16);
  expectClosed(cap, "capsule");
  EXPECT_EQ(euler(cap), 2);
  EXPECT_NEAR(cap.signedVolume() / (kPi * r * r * L + 4.0 / 3.0 * kPi * r * r * r), 1.0, 5e-3);
  EXPECT_NEAR(cap.area() / (2 * kPi * r * L + 4 * kPi * r * r), 1.0, 5e-3);
  EXPECT_NEAR(cap.bounds().max().z(), L / 2 + r, 1e-15);

  // Frustum of a regular pyramid: V = h/3 (A0 + A1 + sqrt(A0 A1)), exact for the polygons.
  const double r0 = 0.2, r1 = 0.1, h = 0.7;
  const int n = 40;
  const Mesh f = makeFrustum(r0, r1, h, n);
  expectClosed(f, "frustum");
  const double A0 = ngonArea(r0, n), A1 = ngonArea(r1, n);
  EXPECT_NEAR(f.signedVolume(), h / 3 * (A0 + A1 + std::sqrt(A0 * A1)), 1e-14);
  const Mesh cone = makeFrustum(r0, 0.0, h, n);
  expectClosed(cone, "cone");
  EXPECT_NEAR(cone.signedVolume(), h / 3 * A0, 1e-14);

  const double Rm = 0.25, rm = 0.04;
  const Mesh t = makeTorus(Rm, rm, 96, 32);
  expectClosed(t, "torus");
  EXPECT_EQ(euler(t), 0);  // genus 1
  // A discrete revolution in n steps has n-gon cross-sections: n sin(2 pi/n) / (2 pi) times the
  // smooth solid of the same (polygonal) profile, whose volume is 2 pi * area * centroid radius.
  EXPECT_NEAR(t.signedVolume(), 96 * std::sin(2 * kPi / 96) * ngonArea(rm, 32) * Rm, 1e-15);
  EXPECT_NEAR(t.signedVolume() / (2 * kPi * kPi * Rm * rm * rm), 1.0, 1e-2);
  EXPECT_NEAR(t.area() / (4 * kPi * kPi * Rm * rm), 1.0, 1e-2);

  const Mesh ring = makeHollowCylinder(0.025, 0.035, 0.02, 48);
  expectClosed(ring, "ring");
  EXPECT_EQ(euler(ring), 0);
  EXPECT_NEAR(ring.signedVolume(), (ngonArea(0.035, 48) - ngonArea(0.025, 48)) * 0.02, 1e-16);
  EXPECT_THROW(makeHollowCylinder(0.03, 0.02, 0.1), std::invalid_argument);
  EXPECT_THROW(makeTorus(0.01, 0.02), std::invalid_argument);
}

TEST(MeshPrimitives, RevolutionOfSteppedProfile) {
  // A flange: disc r=0.1 (0..0.02), hub r=0.05 (0.02..0.06). Counter-clockwise in (r, z).
  const int n = 64;
  const Mesh m =
      makeRevolution({{0.1, 0.0}, {0.1, 0.02}, {0.05, 0.02}, {0.05, 0.06}}, n);
  expectClosed(m, "flange");
  EXPECT_NEAR(m.signedVolume(), ngonArea(0.1, n) * 0.02 + ngonArea(0.05, n) * 0.04, 1e-15);
  // Given clockwise it faces inward.
  const Mesh inward = makeRevolution({{0.05, 0.06}, {0.05, 0.02}, {0.1, 0.02}, {0.1, 0.0}}, n);
  EXPECT_LT(inward.signedVolume(), 0.0);
  EXPECT_THROW(makeRevolution({{0.1, 0.0}, {0.0, 0.5}, {0.1, 1.0}}, n), std::invalid_argument);
}

TEST(MeshProfiles, RoundedRectangleAndTriangulation) {
  const double w = 0.3, hh = 0.2, rc = 0.05;
  const Profile2d p = roundedRectangleProfile(w, hh, rc, 16);
  ASSERT_EQ(p.size(), 4u * 17u);
  const double exact = w * hh - (4.0 - kPi) * rc * rc;
  EXPECT_NEAR(signedArea(p) / exact, 1.0, 1e-3);
  EXPECT_LT(signedArea(p), exact);  // inscribed corners
  EXPECT_EQ(roundedRectangleProfile(w, hh, 0.0).size(), 4u);
  EXPECT_NEAR(signedArea(roundedRectangleProfile(w, hh, 0.0)), w * hh, 1e-15);
  EXPECT_EQ(roundedRectangleProfile(0.2, 0.2, 0.1, 4).size(), 16u);  // a circle: no repeats

  // A non-convex profile (an L and a star): n - 2 triangles, all counter-clockwise, same area.
  const Profile2d L = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 2}, {0, 2}};
  Profile2d star;
  for (int k = 0; k < 10; ++k) {
    const double a = 2 * kPi * k / 10, r = k % 2 ? 0.4 : 1.0;
    star.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  for (const Profile2d& poly : {p, L, star}) {
    const auto tris = triangulateProfile(poly);
    ASSERT_EQ(tris.size(), poly.size() - 2);
    double sum = 0.0;
    for (const Eigen::Vector3i& t : tris) {
      const double a = signedArea({poly[t[0]], poly[t[1]], poly[t[2]]});
      EXPECT_GT(a, 0.0);
      sum += a;
    }
    EXPECT_NEAR(sum, signedArea(poly), 1e-14);
  }
  Profile2d clockwise(L.rbegin(), L.rend());
  EXPECT_THROW(triangulateProfile(clockwise), std::invalid_argument);
}

TEST(MeshProfiles, ExtrusionAndLoftVolumes) {
  const Profile2d L = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 2}, {0, 2}};
  const Mesh e = extrudeProfile(L, 0.5);
  expectClosed(e, "L extrusion");
  EXPECT_NEAR(e.signedVolume(), 4.0 * 0.5, 1e-13);
  EXPECT_NEAR(e.area(), 2 * 4.0 + 10.0 * 0.5, 1e-13);

  // A tapered, offset loft: the cross-section area of a ruled surface made of triangles is
  // quadratic in z, so Simpson's rule (prismatoid formula) is exact with the true mid-section:
  // the midpoints of the vertical edges a_k b_k and of the diagonals a_k b_k+1, in order.
  const Profile2d a = roundedRectangleProfile(0.40, 0.30, 0.06, 6);
  const Profile2d b = roundedRectangleProfile(0.22, 0.16, 0.03, 6);
  const double h = 1.1;
  const Eigen::Vector2d off(0.05, -0.02);
  const Mesh lo = loftProfiles(a, b, h, off);
  expectClosed(lo, "loft");
  Profile2d mid;
  const std::size_t n = a.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d bk = b[k] + off, bk1 = b[(k + 1) % n] + off;
    mid.push_back(0.5 * (a[k] + bk));
    mid.push_back(0.5 * (a[k] + bk1));
  }
  const double simpson = h / 6.0 * (signedArea(a) + 4.0 * signedArea(mid) + signedArea(b));
  EXPECT_NEAR(lo.signedVolume(), simpson, 1e-13);

  // Several sections with tilted poses stay closed.
  std::vector<LoftSection> sections;
  for (int i = 0; i < 5; ++i) {
    LoftSection s = sectionAt(roundedRectangleProfile(0.3 - 0.03 * i, 0.2, 0.04, 4), 0.3 * i);
    s.pose.rotate(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitX()));
    sections.push_back(s);
  }
  expectClosed(loft(sections), "bent loft");
  EXPECT_THROW(loftProfiles(a, circleProfile(0.1, 5), 1.0), std::invalid_argument);
}

TEST(MeshSweep, StraightTubeIsAPolygonPrismOrFrustum) {
  const int S = 24;
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i <= 10; ++i) line.push_back(Eigen::Vector3d(0.1, 0.2, 0.3) + 0.1 * i * Eigen::Vector3d(1, 2, 2) / 3.0);
  const std::vector<double> r(line.size(), 0.02);
  TubeSweepParams p;
  p.segments = S;
  const Mesh tube = sweepTube(line, r, p);
  expectClosed(tube, "tube");
  EXPECT_NEAR(tube.signedVolume(), ngonArea(0.02, S) * 1.0, 1e-14);
  // Radius changing linearly: a frustum of a regular pyramid.
  std::vector<double> taper;
  for (std::size_t i = 0; i < line.size(); ++i) taper.push_back(0.03 - 0.002 * double(i));
  const Mesh f = sweepTube(line, taper, p);
  expectClosed(f, "tapered tube");
  const double A0 = ngonArea(0.03, S), A1 = ngonArea(0.01, S);
  EXPECT_NEAR(f.signedVolume(), 1.0 / 3.0 * (A0 + A1 + std::sqrt(A0 * A1)), 1e-14);
  // Without caps: two open rings.
  p.cap_start = p.cap_end = false;
  EXPECT_EQ(analyzeTopology(sweepTube(line, r, p)).boundary_edges, 2u * S);
  // Duplicate points are skipped, bad radii refused.
  std::vector<Eigen::Vector3d> dup = line;
  dup.insert(dup.begin() + 3, dup[3]);
  std::vector<double> rdup(dup.size(), 0.02);
  p.cap_start = p.cap_end = true;
  EXPECT_EQ(sweepTube(dup, rdup, p).triangles.size(), tube.triangles.size());
  rdup[2] = 0.0;
  EXPECT_THROW(sweepTube(dup, rdup, p), std::invalid_argument);
}

TEST(MeshSweep, ArcObeysPappusAndClosedLoopIsATorus) {
  // Quarter arc of radius R: volume = ring area * arc length (Pappus), within tessellation.
  const double R = 0.5, r = 0.03;
  std::vector<Eigen::Vector3d> arc;
  for (int i = 0; i <= 90; ++i) {
    const double a = 0.5 * kPi * i / 90;
    arc.emplace_back(R * std::cos(a), R * std::sin(a), 0.0);
  }
  TubeSweepParams p;
  p.segments = 32;
  const Mesh bend = sweepTube(arc, std::vector<double>(arc.size(), r), p);
  expectClosed(bend, "bend");
  EXPECT_NEAR(bend.signedVolume() / (ngonArea(r, 32) * 0.5 * kPi * R), 1.0, 1e-3);

  std::vector<Eigen::Vector3d> loop;
  for (int i = 0; i < 180; ++i) {
    const double a = 2 * kPi * i / 180;
    loop.emplace_back(R * std::cos(a), R * std::sin(a), 0.0);
  }
  p.closed_loop = true;
  const Mesh torus = sweepTube(loop, std::vector<double>(loop.size(), r), p);
  expectClosed(torus, "swept torus");
  EXPECT_EQ(euler(torus), 0);
  EXPECT_NEAR(torus.signedVolume() / (ngonArea(r, 32) * 2 * kPi * R), 1.0, 1e-3);
}

TEST(MeshSweep, RotationMinimizingFrames) {
  // Planar curve: the RMF normal that starts perpendicular to the plane stays there (its binormal
  // lies in the plane), whatever the curve does.
  std::vector<Eigen::Vector3d> wave;
  for (int i = 0; i < 200; ++i) wave.emplace_back(0.01 * i, 0.3 * std::sin(0.05 * i), 0.0);
  const auto f = rotationMinimizingFrames(wave, false, Eigen::Vector3d::UnitZ());
  for (const Eigen::Matrix3d& F : f) {
    EXPECT_NEAR((F.transpose() * F - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(F.determinant(), 1.0, 1e-12);
    EXPECT_NEAR((F.col(1) - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  }
  // Helix (a cos t, a sin t, c t): relative to the Frenet frame (N_F, B_F) the RMF normal turns by
  // theta(s) = theta0 - tau s with the torsion tau = c / (a^2 + c^2) (from U' parallel to T).
  const double ha = 0.2, hc = 0.05, w = std::sqrt(ha * ha + hc * hc), tau = hc / (w * w);
  std::vector<Eigen::Vector3d> helix;
  std::vector<double> ts;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const double t = 4 * kPi * i / (n - 1);
    ts.push_back(t);
    helix.emplace_back(ha * std::cos(t), ha * std::sin(t), hc * t);
  }
  const auto h = rotationMinimizingFrames(helix);
  auto theta = [&](int i) {
    const double t = ts[i];
    const Eigen::Vector3d T(-ha * std::sin(t) / w, ha * std::cos(t) / w, hc / w);
    const Eigen::Vector3d NF(-std::cos(t), -std::sin(t), 0.0);
    const Eigen::Vector3d BF = T.cross(NF);
    return std::atan2(h[i].col(1).dot(BF), h[i].col(1).dot(NF));
  };
  const double theta0 = theta(0);
  double worst_angle = 0.0;
  for (int i = 1; i < n; ++i) {
    const double expected = theta0 - tau * w * ts[i];
    worst_angle = std::max(worst_angle, std::abs(std::remainder(theta(i) - expected, 2 * kPi)));
  }
  // The whole helix turns tau * length = 2.8 rad against Frenet; the polyline RMF follows it.
  EXPECT_LT(worst_angle, 2e-3);
  // Closed non-planar loop: frames still meet after the twist is spread out.
  std::vector<Eigen::Vector3d> saddle;
  for (int i = 0; i < 120; ++i) {
    const double a = 2 * kPi * i / 120;
    saddle.emplace_back(std::cos(a), std::sin(a), 0.3 * std::cos(2 * a));
  }
  const auto c = rotationMinimizingFrames(saddle, true);
  double worst = 0.0;
  for (int i = 0; i < 120; ++i) {
    worst = std::max(worst, (c[(i + 1) % 120].col(1) - c[i].col(1)).norm());
  }
  EXPECT_LT(worst, 0.15);  // no jump anywhere, including 119 -> 0
}

TEST(MeshPrimitives, FrameAlongPlacesZBetweenPoints) {
  const Eigen::Vector3d a(1, 2, 3), b(1, 2, 5);
  const Eigen::Isometry3d T = frameAlong(a, b, Eigen::Vector3d::UnitY());
  EXPECT_NEAR((T * Eigen::Vector3d(0, 0, 2) - b).norm(), 0.0, 1e-15);
  EXPECT_NEAR((T.linear().col(0) - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);
  const Mesh c = makeFrustum(0.1, 0.1, 2.0, 16).transformed(T);
  EXPECT_NEAR(c.bounds().min().z(), 3.0, 1e-12);
  EXPECT_NEAR(c.bounds().max().z(), 5.0, 1e-12);
  EXPECT_THROW(frameAlong(a, a), std::invalid_argument);
}

}  // namespace
}  // namespace twin
