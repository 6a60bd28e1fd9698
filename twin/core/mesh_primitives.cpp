// URDF primitives and solids of revolution (mesh_primitives.h). Cylinders, frusta, spheres,
// capsules, tori and rings are all one surface of revolution of an (r, z) polyline, so they share
// one watertight construction: rings of vertices, single pole vertices on the axis.
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "twin/core/mesh_primitives.h"

namespace twin {
namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("mesh primitive: ") + what);
}

void requireSegments(int segments, int minimum, const char* what) {
  if (segments < minimum) {
    throw std::invalid_argument(std::string("mesh primitive: ") + what + " must be >= " +
                                std::to_string(minimum) + ", got " + std::to_string(segments));
  }
}

}  // namespace

Mesh makeBox(const Eigen::Vector3d& size) {
  require(size.allFinite() && (size.array() > 0.0).all(), "box size must be finite and > 0");
  Mesh m;
  const Eigen::Vector3d h = 0.5 * size;
  // Vertex i has x = +h.x if bit 0, y = +h.y if bit 1, z = +h.z if bit 2.
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z());
  }
  m.triangles = {{0, 2, 3}, {0, 3, 1},   // -z
                 {4, 5, 7}, {4, 7, 6},   // +z
                 {0, 1, 5}, {0, 5, 4},   // -y
                 {2, 6, 7}, {2, 7, 3},   // +y
                 {0, 4, 6}, {0, 6, 2},   // -x
                 {1, 3, 7}, {1, 7, 5}};  // +x
  return m;
}

Mesh makeRevolution(const std::vector<Eigen::Vector2d>& profile_rz, int segments, bool closed) {
  requireSegments(segments, 3, "segments");
  std::vector<Eigen::Vector2d> p;
  for (const Eigen::Vector2d& q : profile_rz) {
    require(q.allFinite() && q.x() >= 0.0, "revolution profile needs finite points with r >= 0");
    if (p.empty() || (q - p.back()).norm() > 0.0) p.push_back(q);
  }
  if (closed && p.size() > 1 && p.front() == p.back()) p.pop_back();
  if (!closed) {
    // Off-axis ends get a flat disc: an extra profile point on the axis at the same height.
    require(!p.empty(), "revolution profile is empty");
    if (p.front().x() > 0.0) p.insert(p.begin(), Eigen::Vector2d(0.0, p.front().y()));
    if (p.back().x() > 0.0) p.push_back(Eigen::Vector2d(0.0, p.back().y()));
    require(p.size() >= 3, "open revolution profile needs a point off the axis");
    for (std::size_t j = 1; j + 1 < p.size(); ++j) {
      require(p[j].x() > 0.0, "inner points of a revolution profile need r > 0");
    }
  } else {
    require(p.size() >= 3, "closed revolution profile needs >= 3 distinct points");
    for (const Eigen::Vector2d& q : p) require(q.x() > 0.0, "closed revolution profile needs r > 0");
  }

  Mesh m;
  const std::size_t n = p.size();
  std::vector<int> first(n);  // first vertex of ring j (a pole has one vertex)
  std::vector<bool> pole(n, false);
  for (std::size_t j = 0; j < n; ++j) {
    first[j] = int(m.vertices.size());
    if (!closed && (j == 0 || j + 1 == n)) {
      pole[j] = true;
      m.vertices.emplace_back(0.0, 0.0, p[j].y());
      continue;
    }
    for (int k = 0; k < segments; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / segments;
      m.vertices.emplace_back(p[j].x() * std::cos(phi), p[j].x() * std::sin(phi), p[j].y());
    }
  }
  // Outward = (direction of phi) x (direction along the profile) for a counter-clockwise profile.
  const std::size_t bands = closed ? n : n - 1;
  for (std::size_t j = 0; j < bands; ++j) {
    const std::size_t j1 = (j + 1) % n;
    for (int k = 0; k < segments; ++k) {
      const int k1 = (k + 1) % segments;
      const int a = first[j] + (pole[j] ? 0 : k), a1 = first[j] + (pole[j] ? 0 : k1);
      const int b = first[j1] + (pole[j1] ? 0 : k), b1 = first[j1] + (pole[j1] ? 0 : k1);
      if (!pole[j]) m.triangles.emplace_back(a, a1, b1);
      if (!pole[j1]) m.triangles.emplace_back(a, b1, b);
    }
  }
  return m;
}

Mesh makeCylinder(double radius, double length, int segments) {
  require(radius > 0.0 && length > 0.0, "cylinder radius and length must be > 0");
  return makeRevolution({{radius, -0.5 * length}, {radius, 0.5 * length}}, segments);
}

Mesh makeFrustum(double radius_bottom, double radius_top, double length, int segments) {
  require(radius_bottom >= 0.0 && radius_top >= 0.0 && radius_bottom + radius_top > 0.0,
          "frustum radii must be >= 0 and not both 0");
  require(length > 0.0, "frustum length must be > 0");
  return makeRevolution({{0.0, 0.0}, {radius_bottom, 0.0}, {radius_top, length}, {0.0, length}},
                        segments);
}

Mesh makeSphere(double radius, int segments, int rings) {
  require(radius > 0.0, "sphere radius must be > 0");
  requireSegments(rings, 2, "sphere rings");
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i <= rings; ++i) {
    const double theta = -0.5 * std::numbers::pi + std::numbers::pi * i / rings;
    const bool at_pole = i == 0 || i == rings;
    p.emplace_back(at_pole ? 0.0 : radius * std::cos(theta), radius * std::sin(theta));
  }
  return makeRevolution(p, segments);
}

Mesh makeCapsule(double radius, double length, int segments, int cap_rings) {
  require(radius > 0.0 && length >= 0.0, "capsule radius must be > 0 and length >= 0");
  requireSegments(cap_rings, 1, "capsule cap rings");
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i <= cap_rings; ++i) {  // lower hemisphere, pole to equator
    const double theta = -0.5 * std::numbers::pi * (1.0 - double(i) / cap_rings);
    p.emplace_back(i == 0 ? 0.0 : radius * std::cos(theta), -0.5 * length + radius * std::sin(theta));
  }
  for (int i = 0; i <= cap_rings; ++i) {  // upper hemisphere, equator to pole
    const double theta = 0.5 * std::numbers::pi * double(i) / cap_rings;
    p.emplace_back(i == cap_rings ? 0.0 : radius * std::cos(theta),
                   0.5 * length + radius * std::sin(theta));
  }
  return makeRevolution(p, segments);
}

Mesh makeTorus(double major_radius, double minor_radius, int major_segments, int minor_segments) {
  require(minor_radius > 0.0 && major_radius > minor_radius,
          "torus needs major_radius > minor_radius > 0");
  requireSegments(minor_segments, 3, "torus minor segments");
  std::vector<Eigen::Vector2d> p;
  for (int j = 0; j < minor_segments; ++j) {
    const double phi = 2.0 * std::numbers::pi * j / minor_segments;
    p.emplace_back(major_radius + minor_radius * std::cos(phi), minor_radius * std::sin(phi));
  }
  return makeRevolution(p, major_segments, /*closed=*/true);
}

Mesh makeHollowCylinder(double inner_radius, double outer_radius, double length, int segments) {
  require(inner_radius > 0.0 && outer_radius > inner_radius && length > 0.0,
          "hollow cylinder needs 0 < inner_radius < outer_radius and length > 0");
  return makeRevolution({{inner_radius, 0.0}, {outer_radius, 0.0}, {outer_radius, length},
                         {inner_radius, length}},
                        segments, /*closed=*/true);
}

Eigen::Isometry3d frameAlong(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                             const std::optional<Eigen::Vector3d>& x_hint) {
  const Eigen::Vector3d d = to - from;
  require(d.allFinite() && d.norm() > 0.0, "frameAlong needs two distinct finite points");
  const Eigen::Vector3d z = d.normalized();
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  if (x_hint) x = *x_hint - x_hint->dot(z) * z;
  if (!(x.norm() > 1e-9)) {
    Eigen::Index axis;
    z.cwiseAbs().minCoeff(&axis);
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
    x = e - e.dot(z) * z;
  }
  x.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = from;
  return T;
}

}  // namespace twin
