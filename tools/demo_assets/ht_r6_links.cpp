// The shapes of ht_r6's links. Every part is a closed shell; a link is the union (appended, may
// overlap) of its parts. Coordinates in metres in the link frame; the kinematic constants are in
// ht_r6_robot.cpp (A2 at (0.35, 0, 0.425) in link_1, A3 1.15 above A2, A4 0.04 above A3, ...).
#include <cmath>
#include <numbers>

#include "demo_assets/ht_r6.h"

namespace twin::demo {
namespace {

using V = Eigen::Vector3d;

// A smooth polyline through control points: quadratic B-spline (corner cutting, Chaikin 1974).
std::vector<V> smoothPath(std::vector<V> p, int rounds) {
  for (int r = 0; r < rounds; ++r) {
    std::vector<V> q = {p.front()};
    for (std::size_t i = 0; i + 1 < p.size(); ++i) {
      q.push_back(0.75 * p[i] + 0.25 * p[i + 1]);
      q.push_back(0.25 * p[i] + 0.75 * p[i + 1]);
    }
    q.push_back(p.back());
    p = q;
  }
  return p;
}

}  // namespace

Mesh htR6BaseLink(const Detail& d) {
  // Foot plate (off centre towards the back), four bolt bosses, the A1 bearing housing and the
  // connector box for the robot cable at the back.
  Mesh m = prism(roundedRectangleProfile(0.92, 0.82, 0.10, d.corner), V(-0.03, 0.0, 0.0), V::UnitX(),
                 V::UnitY(), 0.045);
  for (double x : {-0.40, 0.34}) {
    for (double y : {-0.33, 0.33}) m.append(rod(V(x, y, 0.04), V(x, y, 0.075), 0.038, d.small));
  }
  m.append(makeRevolution({{0.40, 0.04}, {0.40, 0.09}, {0.36, 0.15}, {0.36, 0.215}, {0.385, 0.215},
                           {0.385, 0.25}},
                          d.large));
  m.append(block(V(-0.43, 0.10, 0.15), V(0.16, 0.28, 0.20)));
  m.append(rod(V(-0.50, 0.03, 0.16), V(-0.58, 0.03, 0.16), 0.036, d.medium));
  m.append(rod(V(-0.50, 0.16, 0.16), V(-0.56, 0.16, 0.16), 0.028, d.medium));
  m.append(block(V(0.36, -0.22, 0.09), V(0.10, 0.10, 0.10)));  // lifting lug at the front right
  return m;
}

Mesh htR6Link1(const Detail& d) {
  // Carousel: turntable, a column leaning towards the shoulder, the A2 gear housing (axis y)
  // with its motor on +y, the A1 motor standing at the back and the counterbalance cylinder.
  Mesh m = makeRevolution({{0.37, 0.0}, {0.37, 0.06}, {0.335, 0.09}}, d.large);
  m.append(shell({{V(0.0, 0.0, 0.06), 0.74, 0.64, 0.16},
                  {V(0.15, 0.03, 0.30), 0.56, 0.58, 0.14},
                  {V(0.29, 0.06, 0.52), 0.40, 0.48, 0.12}},
                 V::UnitZ(), V::UnitX(), d));
  const V a2(0.35, 0.0, 0.425);
  m.append(rod(a2 + V(0, -0.05, 0), a2 + V(0, 0.30, 0), 0.25, d.large));
  m.append(rod(a2 + V(0, 0.30, 0), a2 + V(0, 0.40, 0), 0.19, d.large));
  m.append(motor(a2 + V(0, 0.40, 0), a2 + V(0, 0.64, 0), 0.11, d, d.medium));
  // A1 motor: vertical, behind the column on the -y side, on a bracket.
  m.append(block(V(-0.25, -0.19, 0.16), V(0.20, 0.22, 0.12)));
  m.append(motor(V(-0.31, -0.19, 0.10), V(-0.31, -0.19, 0.50), 0.10, d, d.medium));
  // Counterbalance: pivot eye at the back, body, piston rod, rod eye on a bracket at the housing.
  const V p0(-0.30, 0.36, 0.20), p1(0.12, 0.36, 0.60);
  const V split = p0 + 0.62 * (p1 - p0);
  m.append(rod(p0 + V(0, -0.07, 0), p0 + V(0, 0.07, 0), 0.055, d.medium));
  m.append(block(V(-0.27, 0.27, 0.16), V(0.12, 0.16, 0.10)));
  m.append(motor(p0, split, 0.085, d, d.medium));
  m.append(rod(split, p1, 0.032, d.small));
  m.append(rod(p1 + V(0, -0.05, 0), p1 + V(0, 0.05, 0), 0.045, d.medium));
  m.append(block(V(0.20, 0.34, 0.57), V(0.16, 0.08, 0.10)));
  return m;
}

Mesh htR6Link2(const Detail& d) {
  // Upper arm beside the column (body at y = -0.21): shoulder and elbow hubs on y, a tapered
  // shell between them, the balancer lug behind the shoulder and a dress-pack bracket.
  const double y = -0.21;
  Mesh m = rod(V(0, -0.36, 0), V(0, -0.06, 0), 0.24, d.large);
  m.append(rod(V(0, -0.34, 1.15), V(0, -0.08, 1.15), 0.19, d.large));
  m.append(shell({{V(-0.03, y, 0.0), 0.46, 0.28, 0.08},
                  {V(0.0, y, 0.55), 0.34, 0.26, 0.07},
                  {V(0.02, y, 1.15), 0.30, 0.24, 0.06}},
                 V::UnitZ(), V::UnitX(), d));
  m.append(block(V(-0.27, y, 0.10), V(0.14, 0.20, 0.16)));
  m.append(rod(V(-0.30, y - 0.11, 0.10), V(-0.30, y + 0.11, 0.10), 0.05, d.small));
  m.append(block(V(0.0, -0.37, 0.72), V(0.10, 0.05, 0.14)));
  return m;
}

Mesh htR6Link3(const Detail& d) {
  // Elbow housing: hub on y beside the upper arm, a box-like body along the forearm axis
  // (z = 0.04), the three wrist motors sticking out at the back, a terminal box on top and the
  // A4 bearing ring at the front.
  const double z = 0.04;
  Mesh m = rod(V(0, -0.07, 0), V(0, 0.17, 0), 0.21, d.large);
  m.append(shell({{V(-0.30, 0.03, z), 0.40, 0.38, 0.09},
                  {V(0.10, 0.03, z + 0.01), 0.40, 0.40, 0.10},
                  {V(0.42, 0.0, z), 0.32, 0.32, 0.08}},
                 V::UnitX(), V::UnitY(), d));
  m.append(rod(V(0.40, 0, z), V(0.45, 0, z), 0.17, d.large));
  m.append(motor(V(-0.28, 0.11, z + 0.12), V(-0.62, 0.11, z + 0.12), 0.075, d, d.medium));
  m.append(motor(V(-0.28, -0.07, z + 0.12), V(-0.58, -0.07, z + 0.12), 0.07, d, d.medium));
  m.append(motor(V(-0.28, 0.03, z - 0.12), V(-0.55, 0.03, z - 0.12), 0.065, d, d.medium));
  m.append(block(V(-0.05, 0.03, z + 0.23), V(0.22, 0.18, 0.07)));
  return m;
}

Mesh htR6Link4(const Detail& d) {
  // Forearm: a tapered tube to the wrist fork (two plates round about A5 at x = 0.75), a side
  // cover on +y and a dress-pack ring on top, so that A4 roll shows.
  Mesh m = rod(V(0, 0, 0), V(0.52, 0, 0), 0.155, 0.125, d.large);
  m.append(block(V(0.50, 0, 0), V(0.10, 0.30, 0.22)));
  const Profile2d plate = roundedRectangleProfile(0.38, 0.24, 0.115, d.corner);
  for (double y0 : {0.15, -0.115}) {
    m.append(prism(plate, V(0.67, y0, 0.0), V::UnitX(), V::UnitZ(), 0.035));
  }
  m.append(block(V(0.28, 0.135, 0.0), V(0.20, 0.05, 0.12)));
  m.append(block(V(0.24, 0.0, 0.165), V(0.10, 0.08, 0.06)));
  m.append(makeHollowCylinder(0.045, 0.058, 0.05, d.medium)
               .transformed(frameAlong(V(0.215, 0, 0.245), V(0.265, 0, 0.245), V::UnitZ())));
  return m;
}

Mesh htR6Link5(const Detail& d) {
  // Wrist: hub on y between the fork plates and the nose to the A6 flange at x = 0.19, with a
  // cover bump on top.
  Mesh m = rod(V(0, -0.112, 0), V(0, 0.112, 0), 0.11, d.medium);
  m.append(rod(V(0, 0, 0), V(0.19, 0, 0), 0.105, 0.085, d.medium));
  m.append(block(V(0.04, 0.0, 0.105), V(0.10, 0.09, 0.05)));
  return m;
}

Mesh htR6Link6(const Detail& d) {
  // Flange (ISO 9409-like, 175 mm) with a dowel pin that marks the A6 roll.
  Mesh m = rod(V(0, 0, 0), V(0.025, 0, 0), 0.0875, d.large);
  m.append(rod(V(-0.02, 0, 0), V(0.0, 0, 0), 0.06, d.medium));
  m.append(rod(V(0.025, 0, 0.0625), V(0.033, 0, 0.0625), 0.005, d.small));
  return m;
}

Mesh htR6SpotWeldGun(const Detail& d) {
  // A C-type servo spot-weld gun hanging on the +x side of tool0 (tool0 x points down at zero
  // joints): mounting plate, adapter, transformer body, servo cylinder with the moving electrode,
  // and the C yoke carrying the fixed electrode. The electrode tips meet at z = 0.465 (TCP).
  Mesh m = rod(V(0, 0, 0), V(0, 0, 0.025), 0.09, d.large);
  m.append(block(V(0.08, 0, 0.06), V(0.24, 0.12, 0.07)));
  m.append(shell({{V(0.17, 0, 0.08), 0.22, 0.16, 0.03},
                  {V(0.18, 0, 0.33), 0.20, 0.15, 0.03}},
                 V::UnitZ(), V::UnitX(), d));
  m.append(rod(V(0.28, 0, 0.16), V(0.34, 0, 0.16), 0.025, d.small));
  m.append(motor(V(0.0, 0, 0.05), V(0.0, 0, 0.30), 0.05, d, d.medium));
  // Moving electrode: shank and tapered cap as one solid of revolution (separate solids would
  // share their end rings, which is not a manifold once welded).
  m.append(makeRevolution({{0.018, 0.29}, {0.018, 0.43}, {0.007, 0.45}}, d.small));
  const std::vector<V> yoke = smoothPath(
      {V(0.22, 0, 0.30), V(0.34, 0, 0.40), V(0.34, 0, 0.58), V(0.18, 0, 0.64), V(0.0, 0, 0.64)}, 3);
  TubeSweepParams tube;
  tube.segments = d.medium;
  tube.initial_normal = V::UnitY();
  m.append(sweepTube(yoke, std::vector<double>(yoke.size(), 0.03), tube));
  // Fixed electrode holder and cap, pointing down at the moving one.
  m.append(makeRevolution({{0.007, 0.48}, {0.018, 0.50}, {0.03, 0.66}}, d.small));
  return m;
}

}  // namespace twin::demo
