// 2D profiles, their triangulation, and lofts/extrusions through placed profiles
// (mesh_primitives.h).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "twin/core/mesh_primitives.h"

namespace twin {
namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("mesh profile: ") + what);
}

double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, v = c - a;
  return u.x() * v.y() - u.y() * v.x();
}

// Appends p unless it repeats the previous point.
void pushDistinct(Profile2d& profile, const Eigen::Vector2d& p) {
  if (profile.empty() || (p - profile.back()).norm() > 1e-12) profile.push_back(p);
}

void requireProfile(const Profile2d& profile) {
  require(profile.size() >= 3, "a profile needs >= 3 points");
  for (const Eigen::Vector2d& p : profile) require(p.allFinite(), "profile points must be finite");
  require(signedArea(profile) > 0.0, "a profile must be counter-clockwise with area > 0");
}

}  // namespace

Profile2d circleProfile(double radius, int segments, const Eigen::Vector2d& centre) {
  require(radius > 0.0 && std::isfinite(radius), "circle radius must be > 0");
  require(segments >= 3, "a circle profile needs >= 3 segments");
  Profile2d p;
  for (int k = 0; k < segments; ++k) {
    const double phi = 2.0 * std::numbers::pi * k / segments;
    p.push_back(centre + radius * Eigen::Vector2d(std::cos(phi), std::sin(phi)));
  }
  return p;
}

Profile2d roundedRectangleProfile(double width, double height, double corner_radius,
                                  int corner_segments) {
  require(width > 0.0 && height > 0.0, "rounded rectangle needs width and height > 0");
  require(corner_radius >= 0.0 && corner_radius <= 0.5 * std::min(width, height) + 1e-15,
          "corner radius must be in [0, min(width, height) / 2]");
  require(corner_segments >= 1, "a rounded corner needs >= 1 segment");
  const double r = std::min(corner_radius, 0.5 * std::min(width, height));
  const double cx = 0.5 * width - r, cy = 0.5 * height - r;
  const Eigen::Vector2d centres[4] = {{cx, -cy}, {cx, cy}, {-cx, cy}, {-cx, -cy}};
  Profile2d p;
  for (int c = 0; c < 4; ++c) {  // counter-clockwise from the lower right corner
    const double start = -0.5 * std::numbers::pi + 0.5 * std::numbers::pi * c;
    const int steps = r > 0.0 ? corner_segments : 0;
    for (int k = 0; k <= steps; ++k) {
      const double phi = start + 0.5 * std::numbers::pi * (steps ? double(k) / steps : 0.0);
      pushDistinct(p, centres[c] + r * Eigen::Vector2d(std::cos(phi), std::sin(phi)));
    }
  }
  if (p.size() > 1 && (p.front() - p.back()).norm() <= 1e-12) p.pop_back();
  return p;
}

double signedArea(const Profile2d& profile) {
  double twice = 0.0;  // shoelace formula
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const Eigen::Vector2d& a = profile[i];
    const Eigen::Vector2d& b = profile[(i + 1) % profile.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * twice;
}

std::vector<Eigen::Vector3i> triangulateProfile(const Profile2d& profile) {
  requireProfile(profile);
  // Ear clipping (Meisters 1975): a convex vertex whose triangle holds no other vertex is an ear.
  // Among the ears the best-shaped one is cut (small profiles), which avoids fans of slivers.
  std::vector<int> ring(profile.size());
  for (std::size_t i = 0; i < ring.size(); ++i) ring[i] = int(i);
  double scale = 0.0;
  for (const Eigen::Vector2d& p : profile) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  const double eps = 1e-14 * scale * scale;
  const bool pick_best = profile.size() <= 256;
  std::vector<Eigen::Vector3i> tris;
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    int best = -1;
    double best_quality = -1.0;
    double fallback_cross = -INFINITY;
    int fallback = 0;
    for (std::size_t i = 0; i < m; ++i) {
      const Eigen::Vector2d& a = profile[ring[(i + m - 1) % m]];
      const Eigen::Vector2d& b = profile[ring[i]];
      const Eigen::Vector2d& c = profile[ring[(i + 1) % m]];
      const double cross = orient(a, b, c);
      if (cross > fallback_cross) {
        fallback_cross = cross;
        fallback = int(i);
      }
      if (cross <= eps) continue;  // reflex or straight
      bool empty = true;
      for (std::size_t j = 0; j < m && empty; ++j) {
        if (j == i || j == (i + m - 1) % m || j == (i + 1) % m) continue;
        const Eigen::Vector2d& p = profile[ring[j]];
        if (p == a || p == b || p == c) continue;
        empty = !(orient(a, b, p) >= 0.0 && orient(b, c, p) >= 0.0 && orient(c, a, p) >= 0.0);
      }
      if (!empty) continue;
      const double quality = cross / ((b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm());
      if (quality > best_quality) {
        best_quality = quality;
        best = int(i);
      }
      if (!pick_best) break;
    }
    if (best < 0) best = fallback;  // only round-off left: cut the most convex corner
    tris.emplace_back(ring[(best + m - 1) % m], ring[best], ring[(best + 1) % m]);
    ring.erase(ring.begin() + best);
  }
  tris.emplace_back(ring[0], ring[1], ring[2]);
  return tris;
}

LoftSection sectionAt(const Profile2d& profile, double z, const Eigen::Vector2d& centre) {
  LoftSection s;
  s.profile = profile;
  s.pose.translation() = Eigen::Vector3d(centre.x(), centre.y(), z);
  return s;
}

Mesh loft(const std::vector<LoftSection>& sections) {
  require(sections.size() >= 2, "a loft needs >= 2 sections");
  const std::size_t n = sections.front().profile.size();
  for (const LoftSection& s : sections) {
    requireProfile(s.profile);
    require(s.profile.size() == n, "loft sections need the same number of points");
    require(s.pose.matrix().allFinite(), "loft section poses must be finite");
  }
  Mesh m;
  for (const LoftSection& s : sections) {
    for (const Eigen::Vector2d& p : s.profile) m.vertices.push_back(s.pose * Eigen::Vector3d(p.x(), p.y(), 0.0));
  }
  const int N = int(n);
  // Outward = (along the profile) x (towards the next section) for counter-clockwise profiles.
  for (int s = 0; s + 1 < int(sections.size()); ++s) {
    for (int k = 0; k < N; ++k) {
      const int k1 = (k + 1) % N;
      const int a = s * N + k, a1 = s * N + k1, b = (s + 1) * N + k, b1 = (s + 1) * N + k1;
      m.triangles.emplace_back(a, a1, b1);
      m.triangles.emplace_back(a, b1, b);
    }
  }
  // Caps: the first faces back along -z of its pose, the last forward.
  for (const Eigen::Vector3i& t : triangulateProfile(sections.front().profile)) {
    m.triangles.emplace_back(t[0], t[2], t[1]);
  }
  const int last = int(sections.size() - 1) * N;
  for (const Eigen::Vector3i& t : triangulateProfile(sections.back().profile)) {
    m.triangles.emplace_back(last + t[0], last + t[1], last + t[2]);
  }
  return m;
}

Mesh extrudeProfile(const Profile2d& profile, double length) {
  require(length > 0.0, "extrusion length must be > 0");
  return loft({sectionAt(profile, 0.0), sectionAt(profile, length)});
}

Mesh loftProfiles(const Profile2d& bottom, const Profile2d& top, double length,
                  const Eigen::Vector2d& top_offset) {
  require(length > 0.0, "loft length must be > 0");
  return loft({sectionAt(bottom, 0.0), sectionAt(top, length, top_offset)});
}

}  // namespace twin
