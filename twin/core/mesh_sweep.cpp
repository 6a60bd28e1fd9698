// Tubes swept along polylines with rotation-minimizing frames (mesh_primitives.h). The harness
// sweeps of the main paper (generalized cylinders: a centerline with a radius per point) are built
// with sweepTube.
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "twin/core/mesh_primitives.h"

namespace twin {
namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("tube sweep: ") + what);
}

Eigen::Vector3d leastAlignedAxis(const Eigen::Vector3d& t) {
  Eigen::Index axis;
  t.cwiseAbs().minCoeff(&axis);
  return Eigen::Vector3d::Unit(axis);
}

// Reflects v in the plane with normal u (u need not be unit; c = u.u > 0).
Eigen::Vector3d reflect(const Eigen::Vector3d& v, const Eigen::Vector3d& u, double c) {
  return v - (2.0 / c) * u.dot(v) * u;
}

}  // namespace

std::vector<Eigen::Matrix3d> rotationMinimizingFrames(const std::vector<Eigen::Vector3d>& path,
                                                      bool closed_loop,
                                                      const std::optional<Eigen::Vector3d>& initial_normal) {
  const std::size_t n = path.size();
  require(n >= (closed_loop ? 3u : 2u), "a path needs >= 2 points (>= 3 for a closed loop)");
  for (const Eigen::Vector3d& p : path) require(p.allFinite(), "path points must be finite");
  const std::size_t segs = closed_loop ? n : n - 1;
  std::vector<Eigen::Vector3d> dir(segs);
  for (std::size_t i = 0; i < segs; ++i) {
    const Eigen::Vector3d d = path[(i + 1) % n] - path[i];
    require(d.norm() > 0.0, "consecutive path points must differ");
    dir[i] = d.normalized();
  }
  // Tangents: segment direction at open ends, the bisector of the two segments elsewhere.
  std::vector<Eigen::Vector3d> t(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool has_prev = closed_loop || i > 0, has_next = closed_loop || i + 1 < n;
    const Eigen::Vector3d prev = has_prev ? dir[(i + segs - 1) % segs] : dir[0];
    const Eigen::Vector3d next = has_next ? dir[i % segs] : dir[segs - 1];
    const Eigen::Vector3d sum = prev + next;
    t[i] = sum.norm() > 1e-9 ? Eigen::Vector3d(sum.normalized()) : next;  // a U-turn keeps `next`
  }
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  if (initial_normal) r = *initial_normal - initial_normal->dot(t[0]) * t[0];
  if (!(r.norm() > 1e-9)) {
    const Eigen::Vector3d e = leastAlignedAxis(t[0]);
    r = e - e.dot(t[0]) * t[0];
  }
  r.normalize();

  // Double reflection (Wang et al. 2008, Algorithm 1): reflect the frame in the bisecting plane of
  // x_i, x_i+1, then in the plane that maps the reflected tangent onto t_i+1.
  std::vector<Eigen::Vector3d> normals(n + 1);
  normals[0] = r;
  const std::size_t steps = closed_loop ? n : n - 1;
  for (std::size_t i = 0; i < steps; ++i) {
    const std::size_t j = (i + 1) % n;
    const Eigen::Vector3d v1 = path[j] - path[i];
    const double c1 = v1.dot(v1);
    const Eigen::Vector3d rL = reflect(normals[i], v1, c1);
    const Eigen::Vector3d tL = reflect(t[i], v1, c1);
    const Eigen::Vector3d v2 = t[j] - tL;
    const double c2 = v2.dot(v2);
    Eigen::Vector3d next = c2 > 1e-24 ? reflect(rL, v2, c2) : rL;
    next -= next.dot(t[j]) * t[j];  // keep it exactly orthogonal against round-off drift
    normals[i + 1] = next.normalized();
  }
  if (closed_loop) {
    // The frame that comes back to point 0 is turned by the loop's total twist: spread it out.
    const Eigen::Vector3d& back = normals[n];
    const double alpha = std::atan2(normals[0].cross(back).dot(t[0]), normals[0].dot(back));
    for (std::size_t i = 1; i < n; ++i) {
      const double angle = -alpha * double(i) / double(n);
      normals[i] = Eigen::AngleAxisd(angle, t[i]) * normals[i];
    }
  }
  std::vector<Eigen::Matrix3d> frames(n);
  for (std::size_t i = 0; i < n; ++i) {
    frames[i].col(0) = t[i];
    frames[i].col(1) = normals[i];
    frames[i].col(2) = t[i].cross(normals[i]);
  }
  return frames;
}

Mesh sweepTube(const std::vector<Eigen::Vector3d>& path, const std::vector<double>& radii,
               const TubeSweepParams& params) {
  require(path.size() == radii.size(), "path and radii need the same length");
  require(params.segments >= 3, "segments must be >= 3");
  std::vector<Eigen::Vector3d> pts;
  std::vector<double> rad;
  for (std::size_t i = 0; i < path.size(); ++i) {
    require(path[i].allFinite(), "path points must be finite");
    require(std::isfinite(radii[i]) && radii[i] > 0.0, "radii must be finite and > 0");
    if (!pts.empty() && (path[i] - pts.back()).norm() == 0.0) continue;
    pts.push_back(path[i]);
    rad.push_back(radii[i]);
  }
  const bool loop = params.closed_loop;
  if (loop && pts.size() > 1 && (pts.front() - pts.back()).norm() == 0.0) {
    pts.pop_back();
    rad.pop_back();
  }
  const auto frames = rotationMinimizingFrames(pts, loop, params.initial_normal);
  const int n = int(pts.size()), S = params.segments;
  Mesh m;
  m.vertices.reserve(std::size_t(n) * S + 2);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d N = frames[i].col(1), B = frames[i].col(2);
    for (int k = 0; k < S; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / S;
      m.vertices.push_back(pts[i] + rad[i] * (std::cos(phi) * N + std::sin(phi) * B));
    }
  }
  // Ring k runs counter-clockwise seen from ahead (N towards B): outward = around x along.
  const int bands = loop ? n : n - 1;
  for (int i = 0; i < bands; ++i) {
    const int j = (i + 1) % n;
    for (int k = 0; k < S; ++k) {
      const int k1 = (k + 1) % S;
      m.triangles.emplace_back(i * S + k, i * S + k1, j * S + k1);
      m.triangles.emplace_back(i * S + k, j * S + k1, j * S + k);
    }
  }
  if (!loop && params.cap_start) {
    const int c = int(m.vertices.size());
    m.vertices.push_back(pts.front());
    for (int k = 0; k < S; ++k) m.triangles.emplace_back(c, (k + 1) % S, k);
  }
  if (!loop && params.cap_end) {
    const int c = int(m.vertices.size());
    m.vertices.push_back(pts.back());
    const int base = (n - 1) * S;
    for (int k = 0; k < S; ++k) m.triangles.emplace_back(c, base + k, base + (k + 1) % S);
  }
  return m;
}

}  // namespace twin
