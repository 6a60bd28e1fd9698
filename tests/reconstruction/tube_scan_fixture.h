// Synthetic harness scans for the reconstruction tests: a tube of known centerline and radius
// (made with sweepTube) seen by one terrestrial scanner on an azimuth x elevation grid, so only
// the side facing the scanner is hit, with Gaussian range noise along each ray, like
// sim/virtual_scanner.h does (that module is not linked by these tests; the ray cast here is a
// brute-force Moller-Trumbore over the tube's ring segments, fast enough for test tubes).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "twin/core/mesh.h"
#include "twin/core/mesh_primitives.h"
#include "twin/core/point_cloud.h"

namespace twin::test {

struct TubeScan {
  PointCloud cloud;
  std::vector<std::size_t> indices;      // all points of the cloud (the harness)
  std::vector<Eigen::Vector3d> centerline;  // truth, densely sampled
  double radius = 0.0;
  Mesh mesh;
};

inline std::vector<Eigen::Vector3d> straightCenterline(double length, int samples = 101) {
  std::vector<Eigen::Vector3d> c;
  for (int i = 0; i < samples; ++i) c.emplace_back(-0.5 * length + length * i / (samples - 1), 0.0, 1.0);
  return c;
}

// An arc in the vertical xz plane of bend radius R over `degrees`, centred at x = 0.
inline std::vector<Eigen::Vector3d> arcCenterline(double R, double degrees, int samples = 121) {
  std::vector<Eigen::Vector3d> c;
  const double span = degrees * M_PI / 180.0;
  for (int i = 0; i < samples; ++i) {
    const double a = -0.5 * span + span * i / (samples - 1);
    c.emplace_back(R * std::sin(a), 0.0, 1.0 + R * std::cos(a) - R);
  }
  return c;
}

// A sagging catenary z = a cosh(x / a) between x = -half and +half, lowest at z = 0.8.
inline std::vector<Eigen::Vector3d> catenaryCenterline(double half, double a, int samples = 121) {
  std::vector<Eigen::Vector3d> c;
  for (int i = 0; i < samples; ++i) {
    const double x = -half + 2.0 * half * i / (samples - 1);
    c.emplace_back(x, 0.05 * x, 0.8 + a * (std::cosh(x / a) - 1.0));
  }
  return c;
}

inline bool rayTriangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b, const Eigen::Vector3d& c, double& t) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-14) return false;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return false;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return false;
  t = e2.dot(q) * inv;
  return t > 0.0;
}

// Scans the tube from `scanner` with angular step `step_rad`; `noise_sigma` metres of range noise.
// The cloud has one ScanGrid and grid indices unless with_grid is false.
inline TubeScan scanTube(const std::vector<Eigen::Vector3d>& centerline, double radius,
                         const Eigen::Vector3d& scanner, double step_rad, double noise_sigma, std::uint64_t seed,
                         bool with_grid = true, int segments = 48) {
  TubeScan out;
  out.centerline = centerline;
  out.radius = radius;
  TubeSweepParams sweep;
  sweep.segments = segments;
  out.mesh = sweepTube(centerline, std::vector<double>(centerline.size(), radius), sweep);
  // Angular bounds of the mesh seen from the scanner.
  double az0 = 1e9, az1 = -1e9, el0 = 1e9, el1 = -1e9;
  for (const auto& v : out.mesh.vertices) {
    const Eigen::Vector3d d = v - scanner;
    const double az = std::atan2(d.y(), d.x()), el = std::atan2(d.z(), std::hypot(d.x(), d.y()));
    az0 = std::min(az0, az), az1 = std::max(az1, az), el0 = std::min(el0, el), el1 = std::max(el1, el);
  }
  const int cols = int(std::ceil((az1 - az0) / step_rad)) + 1;
  const int rows = int(std::ceil((el1 - el0) / step_rad)) + 1;
  // Bounding spheres of the ring segments (2 * segments triangles each, in sweep order).
  const std::size_t per_segment = 2 * std::size_t(segments);
  const std::size_t groups = (out.mesh.triangles.size() + per_segment - 1) / per_segment;
  std::vector<Eigen::Vector3d> centre(groups);
  std::vector<double> reach(groups, 0.0);
  for (std::size_t g = 0; g < groups; ++g) {
    Eigen::AlignedBox3d box;
    for (std::size_t t = g * per_segment; t < std::min(out.mesh.triangles.size(), (g + 1) * per_segment); ++t) {
      for (int k = 0; k < 3; ++k) box.extend(out.mesh.vertices[std::size_t(out.mesh.triangles[t][k])]);
    }
    centre[g] = box.center();
    reach[g] = 0.5 * box.diagonal().norm();
  }
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sigma);
  ScanGrid grid;
  grid.rows = rows;
  grid.cols = cols;
  grid.T_world_scanner = Eigen::Isometry3d::Identity();
  grid.T_world_scanner.translation() = scanner;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double el = el0 + r * step_rad, az = az0 + c * step_rad;
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      double best = 1e300;
      for (std::size_t g = 0; g < groups; ++g) {
        const Eigen::Vector3d w = centre[g] - scanner;
        const double along = w.dot(d);
        if ((w - along * d).squaredNorm() > reach[g] * reach[g]) continue;
        for (std::size_t t = g * per_segment; t < std::min(out.mesh.triangles.size(), (g + 1) * per_segment); ++t) {
          const auto& tri = out.mesh.triangles[t];
          double hit = 0.0;
          if (rayTriangle(scanner, d, out.mesh.vertices[std::size_t(tri[0])], out.mesh.vertices[std::size_t(tri[1])],
                          out.mesh.vertices[std::size_t(tri[2])], hit) &&
              hit < best) {
            best = hit;
          }
        }
      }
      if (best > 1e299) continue;
      const double range = best + noise(rng);
      out.cloud.positions.push_back((scanner + range * d).cast<float>());
      if (with_grid) {
        out.cloud.scan_index.push_back(0);
        out.cloud.row.push_back(r);
        out.cloud.col.push_back(c);
      }
    }
  }
  if (with_grid) {
    out.cloud.scans.push_back(grid);
    out.cloud.rebuildGrids();
  }
  for (std::size_t i = 0; i < out.cloud.size(); ++i) out.indices.push_back(i);
  return out;
}

// Distance from p to the truth polyline.
inline double distanceToPolyline(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& line) {
  double best = 1e300;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Eigen::Vector3d ab = line[i + 1] - line[i];
    const double t = std::clamp((p - line[i]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - (line[i] + t * ab)).norm());
  }
  return best;
}

}  // namespace twin::test
