// Rope physics against independent oracles: the analytic catenary for a free-hanging rope, the
// analytic distance to a box for a rope draped over a bar, exact repetition for determinism, the
// kinematic anchor path for a moving clamp, and InputError for bad input.
#include "sim/rope_simulation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <limits>

#include "sim/catenary.h"
#include "twin/core/error.h"
#include "twin/core/mesh_primitives.h"

namespace twin::sim {
namespace {

// Distance from p to the polyline.
double distanceToPolyline(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& poly) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < poly.size(); ++i) {
    const Eigen::Vector3d d = poly[i + 1] - poly[i];
    const double t = std::clamp((p - poly[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - (poly[i] + t * d)).norm());
  }
  return best;
}

// Signed distance from p to an axis-aligned box (negative inside).
double boxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& centre, const Eigen::Vector3d& half) {
  const Eigen::Vector3d q = (p - centre).cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

double polylineLength(const std::vector<Eigen::Vector3d>& poly) {
  double len = 0.0;
  for (std::size_t i = 1; i < poly.size(); ++i) len += (poly[i] - poly[i - 1]).norm();
  return len;
}

Collider boxCollider(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, bool kinematic = false) {
  Collider c;
  c.mesh = makeBox(size);
  c.T_world_body = Eigen::Translation3d(centre) * Eigen::Isometry3d::Identity();
  c.kinematic = kinematic;
  return c;
}

RopeParams flexibleRope(double length) {
  RopeParams p;
  p.length_m = length;
  p.radius_m = 0.015;
  p.bending_stiffness_Nm2 = 0.0;
  return p;
}

TEST(RopeSimulation, FreeHangingRopeSettlesToTheCatenary) {
  // 1 m span, 20 % slack, hinge ends: the discrete chain must lie on the analytic catenary.
  const Eigen::Vector3d a(0, 0, 1), b(1, 0, 1);
  const double L = 1.2;
  RopeWorld world;
  RopeEnd ea{a, Eigen::Vector3d::Zero(), -1}, eb{b, Eigen::Vector3d::Zero(), -1};
  // Start from a straight-ish wrong shape (a shallow parabola of the right length would be the
  // catenary itself): a V through a point below the middle, so the test sees the physics move it.
  const double depth = std::sqrt(0.36 - 0.25);
  world.addRope(flexibleRope(L), ea, eb, {a, Eigen::Vector3d(0.5, 0, 1 - depth), b});
  const SettleResult res = world.settle();
  const Catenary cat = Catenary::between(a, b, L);
  const std::vector<Eigen::Vector3d> truth = cat.sample(4000);
  double worst = 0.0;
  for (const auto& p : world.ropeNodes(0)) worst = std::max(worst, distanceToPolyline(p, truth));
  std::cout << "[ measured ] catenary deviation " << worst * 1000 << " mm, stretch " << res.max_stretch * 100
            << " %, settle " << res.time_s << " s simulated in " << res.seconds << " s, converged "
            << res.converged << "\n";
  EXPECT_TRUE(res.converged);
  EXPECT_LT(worst, 0.015);
  EXPECT_LT(std::abs(res.max_stretch), 0.01);
  EXPECT_LT(res.ropes[0].max_end_error_m, 1e-9);
  // The lowest node is at the catenary's sag.
  double zmin = 10.0;
  for (const auto& p : world.ropeNodes(0)) zmin = std::min(zmin, p.z());
  EXPECT_NEAR(zmin, cat.lowestPoint().z(), 0.01);
}

TEST(RopeSimulation, ClampedEndsLeaveAlongTheirTangents) {
  // Clamps with the catenary's own end tangents: same curve, and the first link along the tangent.
  const Eigen::Vector3d a(0, 0, 1), b(1.0, 0.3, 1.2);
  const double L = 1.5;
  const Catenary cat = Catenary::between(a, b, L);
  RopeWorld world;
  RopeEnd ea{a, cat.tangentAt(0.0), -1}, eb{b, -cat.tangentAt(L), -1};
  world.addRope(flexibleRope(L), ea, eb);
  const SettleResult res = world.settle();
  const std::vector<Eigen::Vector3d> nodes = world.ropeNodes(0);
  const std::vector<Eigen::Vector3d> truth = cat.sample(4000);
  double worst = 0.0;
  for (const auto& p : nodes) worst = std::max(worst, distanceToPolyline(p, truth));
  std::cout << "[ measured ] clamped catenary deviation " << worst * 1000 << " mm, stretch "
            << res.max_stretch * 100 << " %\n";
  EXPECT_TRUE(res.converged);
  EXPECT_LT(worst, 0.015);
  EXPECT_LT(std::abs(res.max_stretch), 0.01);
  EXPECT_LT(((nodes[1] - nodes[0]).normalized() - ea.tangent).norm(), 1e-9);
  EXPECT_LT(((nodes[nodes.size() - 2] - nodes.back()).normalized() - eb.tangent).norm(), 1e-9);
}

// A rope over a horizontal bar, both ends hanging lower at the sides.
struct BarScene {
  Eigen::Vector3d centre{0, 0, -0.025}, size{0.1, 1.0, 0.05};
  Eigen::Vector3d a{-0.3, 0, -0.4}, b{0.3, 0, -0.4};
  std::vector<Eigen::Vector3d> route() const {
    return {a, Eigen::Vector3d(-0.06, 0, 0.03), Eigen::Vector3d(0.06, 0, 0.03), b};
  }
};

std::vector<Eigen::Vector3d> settleOverBar(SettleResult* result = nullptr, bool precomputed_pieces = false) {
  const BarScene s;
  RopeWorld world;
  const Collider bar = boxCollider(s.centre, s.size);
  if (precomputed_pieces) {
    std::vector<Mesh> hulls;
    for (const ConvexPiece& piece : convexPieces(bar.mesh).pieces) hulls.push_back(piece.hull);
    Collider no_mesh = bar;
    no_mesh.mesh = Mesh{};
    world.addCollider(no_mesh, hulls);
  } else {
    world.addCollider(bar);
  }
  // Perfectly flexible: a stiff rope may bridge the bar's top as an arch held by friction at the
  // corners, which is physics, not hovering.
  RopeParams p = flexibleRope(polylineLength(s.route()));
  world.addRope(p, RopeEnd{s.a, Eigen::Vector3d::Zero(), -1}, RopeEnd{s.b, Eigen::Vector3d::Zero(), -1},
                s.route());
  const SettleResult res = world.settle();
  if (result) *result = res;
  return world.ropeNodes(0);
}

TEST(RopeSimulation, RopeRestsOnABarWithoutPenetratingOrHovering) {
  const BarScene s;
  SettleResult res;
  const std::vector<Eigen::Vector3d> nodes = settleOverBar(&res);
  const double r = 0.015;
  double closest = std::numeric_limits<double>::infinity(), highest_over = -1.0, lowest_over = 1.0;
  int over = 0;
  for (const auto& p : nodes) {
    closest = std::min(closest, boxDistance(p, s.centre, 0.5 * s.size));
    if (std::abs(p.x()) < 0.5 * s.size.x()) {
      ++over;
      highest_over = std::max(highest_over, p.z());
      lowest_over = std::min(lowest_over, p.z());
    }
  }
  std::cout << "[ measured ] bar: closest centreline-to-box " << closest * 1000 << " mm (radius 15), nodes over the top "
            << over << " at " << lowest_over * 1000 << ".." << highest_over * 1000 << " mm above it, stretch "
            << res.max_stretch * 100 << " %, reported clearance " << res.min_clearance_m * 1000 << " mm, "
            << res.time_s << " s simulated in " << res.seconds << " s\n";
  EXPECT_TRUE(res.converged);
  EXPECT_GE(over, 4);
  EXPECT_GE(closest, r - 0.002);
  EXPECT_GE(lowest_over, r - 0.002);
  EXPECT_LE(highest_over, r + 0.005);
  EXPECT_LT(std::abs(res.max_stretch), 0.01);
  EXPECT_GT(res.min_clearance_m, -0.002);
  EXPECT_LT(res.min_clearance_m, 0.003);
}

TEST(RopeSimulation, DrapesOverAConcaveBracketWithoutPenetrating) {
  // An L-shaped bracket (one closed concave mesh, split into several convex pieces), a 50 mm dress
  // pack of 2.4 m clamped above it on both sides: it falls onto the bracket and rests there. The
  // oracle is the exact distance to the union of the L's two boxes.
  const Profile2d L = {{0, 0}, {0.5, 0}, {0.5, 0.12}, {0.12, 0.12}, {0.12, 0.5}, {0, 0.5}};
  Collider bracket;
  bracket.mesh = extrudeProfile(L, 0.6);  // profile in xz after the rotation below, 0.6 m along y
  bracket.T_world_body = Eigen::Translation3d(-0.25, 0.3, 0.0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
  // Body (x, y, z) -> world (x - 0.25, 0.3 - z, y): arms [-0.25, 0.25] x [0, 0.12] (z) and
  // [-0.25, -0.13] x [0, 0.5] (z), both over y in [-0.3, 0.3].
  RopeWorld world;
  const int c = world.addCollider(bracket);
  EXPECT_GE(world.colliderPieceCount(c), 2);
  RopeParams p;
  p.length_m = 2.4;
  p.radius_m = 0.025;
  p.bending_stiffness_Nm2 = 0.5;
  const RopeEnd a{Eigen::Vector3d(-0.5, 0.0, 0.9), Eigen::Vector3d(0, 0, -1), -1};
  const RopeEnd b{Eigen::Vector3d(0.6, 0.0, 0.7), Eigen::Vector3d(0, 0, -1), -1};
  // Start above the bracket: a routing polyline over it of about the rope's length.
  const std::vector<Eigen::Vector3d> route = {a.point, Eigen::Vector3d(-0.45, 0, 0.62), Eigen::Vector3d(-0.19, 0, 0.62),
                                              Eigen::Vector3d(0.05, 0, 0.25), Eigen::Vector3d(0.3, 0, 0.25),
                                              Eigen::Vector3d(0.6, 0, 0.1), b.point};
  world.addRope(p, a, b, route);
  const SettleResult res = world.settle();
  auto distance = [](const Eigen::Vector3d& q) {
    return std::min(boxDistance(q, Eigen::Vector3d(0.0, 0.0, 0.06), Eigen::Vector3d(0.25, 0.3, 0.06)),
                    boxDistance(q, Eigen::Vector3d(-0.19, 0.0, 0.25), Eigen::Vector3d(0.06, 0.3, 0.25)));
  };
  double closest = std::numeric_limits<double>::infinity();
  int touching = 0;
  for (const auto& q : world.ropeNodes(0)) {
    const double d = distance(q);
    closest = std::min(closest, d);
    if (d < p.radius_m + 0.005) ++touching;
  }
  std::cout << "[ measured ] bracket: " << world.colliderPieceCount(c) << " pieces, closest centreline " << closest * 1000
            << " mm (radius 25), " << touching << " nodes within radius + 5 mm, reported clearance "
            << res.min_clearance_m * 1000 << " mm, stretch " << res.max_stretch * 100 << " %, " << res.time_s
            << " s simulated in " << res.seconds << " s\n";
  EXPECT_TRUE(res.converged);
  EXPECT_GE(closest, p.radius_m - 0.002);
  EXPECT_GE(touching, 3);
  EXPECT_LT(std::abs(res.max_stretch), 0.01);
}

TEST(RopeSimulation, SameInputGivesIdenticalNodes) {
  const std::vector<Eigen::Vector3d> first = settleOverBar();
  const std::vector<Eigen::Vector3d> second = settleOverBar();
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].x(), second[i].x());
    EXPECT_EQ(first[i].y(), second[i].y());
    EXPECT_EQ(first[i].z(), second[i].z());
  }
}

TEST(RopeSimulation, PrecomputedConvexPiecesGiveTheSameRope) {
  const std::vector<Eigen::Vector3d> automatic = settleOverBar();
  const std::vector<Eigen::Vector3d> given = settleOverBar(nullptr, true);
  ASSERT_EQ(automatic.size(), given.size());
  for (std::size_t i = 0; i < given.size(); ++i) EXPECT_EQ(automatic[i], given[i]) << i;
}

TEST(RopeSimulation, EndOnAMovingBoxFollowsIt) {
  // A 10 cm kinematic cube; the rope leaves its -x face along -x and hangs to a fixed clamp.
  RopeWorld world;
  const Eigen::Vector3d centre(0.6, 0, 1.0);
  const int box = world.addCollider(boxCollider(centre, Eigen::Vector3d(0.1, 0.1, 0.1), true));
  RopeParams p;
  p.length_m = 1.0;
  p.radius_m = 0.015;
  p.bending_stiffness_Nm2 = 0.2;
  RopeEnd fixed{Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d(1, 0, 0), -1};
  RopeEnd moving{centre - Eigen::Vector3d(0.05, 0, 0), Eigen::Vector3d(-1, 0, 0), box};
  world.addRope(p, fixed, moving);
  world.settle();
  const double dt = 1.0 / 60.0;
  double worst = 0.0;
  for (int k = 1; k <= 60; ++k) {
    const Eigen::Vector3d c = centre + Eigen::Vector3d(0, 0.3 * k / 60.0, 0);
    world.setColliderPose(box, Eigen::Translation3d(c) * Eigen::Isometry3d::Identity());
    world.step(dt);
    const std::vector<Eigen::Vector3d> nodes = world.ropeNodes(0);
    for (const auto& q : nodes) ASSERT_TRUE(q.allFinite()) << "step " << k;
    const Eigen::Vector3d clamp = c - Eigen::Vector3d(0.05, 0, 0);
    EXPECT_LT((world.clampPoint(0, 1) - clamp).norm(), 1e-12);
    worst = std::max(worst, (nodes.back() - clamp).norm());
    // The tangent link moves with the box too.
    worst = std::max(worst, (nodes[nodes.size() - 2] - (clamp - Eigen::Vector3d(p.length_m / (nodes.size() - 1), 0, 0))).norm());
  }
  const RopeStatus st = world.ropeStatus(0);
  std::cout << "[ measured ] moving anchor: end error " << worst * 1000 << " mm, stretch " << st.stretch * 100
            << " %, max link strain " << st.max_link_strain * 100 << " %\n";
  EXPECT_LT(worst, 0.003);
  EXPECT_LT(std::abs(st.stretch), 0.01);
  // After the move the rope hangs between the fixed clamp and the box's new place.
  const SettleResult res = world.settle();
  EXPECT_TRUE(res.converged);
  EXPECT_NEAR(world.ropeNodes(0).back().y(), 0.3, 1e-9);
}

TEST(RopeSimulation, RotatingLinkCarriesItsClamp) {
  // A bar rotating 90 degrees about z around its far end; the clamp on its tip follows the arc.
  RopeWorld world;
  Collider arm = boxCollider(Eigen::Vector3d(0.25, 0, 0), Eigen::Vector3d(0.5, 0.08, 0.08), true);
  arm.T_world_body = Eigen::Translation3d(0, 0, 1.2) * Eigen::Isometry3d::Identity();
  arm.mesh = makeBox(Eigen::Vector3d(0.5, 0.08, 0.08)).transformed(Eigen::Isometry3d(Eigen::Translation3d(0.25, 0, 0)));
  const int link = world.addCollider(arm);
  RopeParams p;
  p.length_m = 1.4;
  RopeEnd base{Eigen::Vector3d(-0.2, 0, 0.5), Eigen::Vector3d(0, 0, 1), -1};
  RopeEnd tip{Eigen::Vector3d(0.5, 0, 1.2 - 0.04), Eigen::Vector3d(0, 0, -1), link};
  world.addRope(p, base, tip);
  for (int k = 1; k <= 50; ++k) {
    const double angle = 0.5 * M_PI * k / 50.0;
    world.setColliderPose(link, Eigen::Translation3d(0, 0, 1.2) * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()));
    world.step(0.02);
    const Eigen::Vector3d expected(0.5 * std::cos(angle), 0.5 * std::sin(angle), 1.16);
    const std::vector<Eigen::Vector3d> nodes = world.ropeNodes(0);
    for (const auto& q : nodes) ASSERT_TRUE(q.allFinite());
    EXPECT_LT((nodes.back() - expected).norm(), 1e-9) << k;
  }
  EXPECT_LT(std::abs(world.ropeStatus(0).stretch), 0.01);
}

// Largest angle between consecutive links (rad).
double maxTurn(const std::vector<Eigen::Vector3d>& nodes) {
  double worst = 0.0;
  for (std::size_t i = 1; i + 1 < nodes.size(); ++i) {
    const Eigen::Vector3d u = (nodes[i] - nodes[i - 1]).normalized(), v = (nodes[i + 1] - nodes[i]).normalized();
    worst = std::max(worst, std::acos(std::clamp(u.dot(v), -1.0, 1.0)));
  }
  return worst;
}

TEST(RopeSimulation, BendingStiffnessRemovesTheKinkAtTheClamps) {
  // Horizontal clamps, 30 % slack: a perfectly flexible rope kinks right after the clamp links
  // (its catenary leaves at about 60 degrees), a stiff one turns smoothly; shapes stay
  // mirror-symmetric.
  for (double ei : {0.0, 0.05, 0.3, 1.5}) {
    RopeParams p = flexibleRope(1.3);
    p.bending_stiffness_Nm2 = ei;
    const Eigen::Vector3d a(0, 0, 1), b(1, 0, 1);
    const DrapeResult d = drapeRope(p, RopeEnd{a, Eigen::Vector3d(1, 0, 0), -1},
                                    RopeEnd{b, Eigen::Vector3d(-1, 0, 0), -1}, {});
    const double turn = maxTurn(d.centerline) * 180 / M_PI;
    std::cout << "[ measured ] EI " << ei << " N m^2: largest link angle " << turn << " deg, settled in "
              << d.settle.time_s << " s (" << d.settle.seconds << " s wall)\n";
    EXPECT_TRUE(d.settle.converged);
    if (ei == 0.0) {
      EXPECT_GT(turn, 30.0);
    } else {
      EXPECT_LT(turn, 15.0);
    }
    const std::size_t n = d.centerline.size();
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_NEAR(d.centerline[i].z(), d.centerline[n - 1 - i].z(), 0.003);
      EXPECT_NEAR(d.centerline[i].x(), 1.0 - d.centerline[n - 1 - i].x(), 0.003);
    }
  }
}

TEST(RopeSimulation, StiffRopeShapeConvergesInTheTimeStep) {
  // Bending is integrated implicitly (sim/internal/rope_bending.h), which weakens node-scale
  // bending modes by 1 / (1 + h^2 EI q^4 / mu); the equilibrium shape must not depend on it.
  std::vector<Eigen::Vector3d> shapes[2];
  for (int k = 0; k < 2; ++k) {
    RopeWorldParams wp;
    wp.time_step_s = k == 0 ? 0.001 : 0.0004;
    RopeParams p = flexibleRope(1.3);
    p.bending_stiffness_Nm2 = 0.3;
    SettleParams sp;
    sp.speed_tolerance_m_per_s = 2e-4;
    shapes[k] = drapeRope(p, RopeEnd{Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0), -1},
                          RopeEnd{Eigen::Vector3d(1, 0, 1), Eigen::Vector3d(-1, 0, 0), -1}, {}, wp, sp)
                    .centerline;
  }
  ASSERT_EQ(shapes[0].size(), shapes[1].size());
  double worst = 0.0;
  for (std::size_t i = 0; i < shapes[0].size(); ++i) worst = std::max(worst, (shapes[0][i] - shapes[1][i]).norm());
  std::cout << "[ measured ] EI 0.3: shape change from h = 1 ms to 0.4 ms " << worst * 1000 << " mm\n";
  EXPECT_LT(worst, 0.001);
}

TEST(RopeSimulation, ElasticLoopWithoutWeightIsACircle) {
  // Both clamps at one point of a circle of N links, each along its polygon side: among closed
  // polygons of N equal sides with one corner angle fixed, the regular one minimises the sum of the
  // squared turning angles (the discrete form of: among closed curves the circle minimises the
  // bending energy, integral kappa^2 >= 4 pi^2 / L). So a weightless elastic loop is that circle.
  RopeWorldParams wp;
  wp.gravity = Eigen::Vector3d(0, 0, -1e-3);
  RopeWorld world(wp);
  RopeParams p = flexibleRope(1.0);  // 50 links of 2 cm
  p.bending_stiffness_Nm2 = 0.5;
  const int N = 50;
  const double R = 0.02 / (2 * std::sin(M_PI / N));
  const Eigen::Vector3d centre(0, 0, -R);
  auto vertex = [&](int k) {
    return Eigen::Vector3d(centre + R * Eigen::Vector3d(std::sin(2 * M_PI * k / N), 0, std::cos(2 * M_PI * k / N)));
  };
  world.addRope(p, RopeEnd{vertex(0), (vertex(1) - vertex(0)).normalized(), -1},
                RopeEnd{vertex(0), (vertex(N - 1) - vertex(0)).normalized(), -1});
  ASSERT_EQ(world.ropeNodes(0).size(), static_cast<std::size_t>(N + 1));
  SettleParams sp;
  sp.speed_tolerance_m_per_s = 5e-4;
  const SettleResult res = world.settle(sp);
  double worst = 0.0;
  for (const auto& q : world.ropeNodes(0)) {
    worst = std::max(worst, std::abs((q - centre).norm() - R));
    EXPECT_NEAR(q.y(), 0.0, 1e-9);
  }
  std::cout << "[ measured ] elastic loop: largest distance from the circle " << worst * 1000 << " mm (R = "
            << R * 1000 << " mm), settled in " << res.time_s << " s\n";
  EXPECT_TRUE(res.converged);
  EXPECT_LT(worst, 0.001);
}

TEST(RopeSimulation, BadInputThrowsInputError) {
  RopeWorld world;
  const RopeEnd a{Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero(), -1};
  const RopeEnd b{Eigen::Vector3d(1, 0, 1), Eigen::Vector3d::Zero(), -1};
  EXPECT_THROW(world.addRope(flexibleRope(0.9), a, b), InputError);  // shorter than the gap
  EXPECT_THROW(world.addRope(flexibleRope(1.0), a, b), InputError);  // taut
  RopeParams p = flexibleRope(1.5);
  p.radius_m = 0.0;
  EXPECT_THROW(world.addRope(p, a, b), InputError);
  p.radius_m = -0.01;
  EXPECT_THROW(world.addRope(p, a, b), InputError);
  p = flexibleRope(std::nan(""));
  EXPECT_THROW(world.addRope(p, a, b), InputError);
  RopeEnd nan_end = a;
  nan_end.point.y() = std::nan("");
  EXPECT_THROW(world.addRope(flexibleRope(1.5), nan_end, b), InputError);
  RopeEnd bad_tangent = a;
  bad_tangent.tangent = Eigen::Vector3d(0, 0, 2);
  EXPECT_THROW(world.addRope(flexibleRope(1.5), bad_tangent, b), InputError);
  RopeEnd no_collider = a;
  no_collider.collider = 3;
  EXPECT_THROW(world.addRope(flexibleRope(1.5), no_collider, b), InputError);
  // Tangents pointing away from each other need more than the straight distance.
  RopeEnd away_a{a.point, Eigen::Vector3d(-1, 0, 0), -1}, away_b{b.point, Eigen::Vector3d(1, 0, 0), -1};
  EXPECT_THROW(world.addRope(flexibleRope(1.02), away_a, away_b), InputError);
  EXPECT_EQ(world.ropeCount(), 0);
  try {
    RopeParams named = flexibleRope(0.5);
    named.name = "dress pack A3";
    named.source = "cell.yaml";
    world.addRope(named, a, b);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "cell.yaml");
    EXPECT_NE(e.where().find("dress pack A3"), std::string::npos);
    EXPECT_EQ(e.field(), "length_m");
  }
  EXPECT_THROW(world.step(0.0), InputError);
  EXPECT_THROW(world.step(std::nan("")), InputError);
  Collider empty;
  EXPECT_THROW(world.addCollider(empty), InputError);
  RopeWorldParams wp;
  wp.gravity = Eigen::Vector3d::Zero();
  EXPECT_THROW(RopeWorld{wp}, InputError);
}

}  // namespace
}  // namespace twin::sim
