// Synthetic branched harnesses for the branched-reconstruction tests: straight tubes of known
// radius meeting at junctions (the truth: ends, junctions, branch segments), seen by one
// terrestrial scanner on an azimuth x elevation grid (visible side only) with Gaussian range noise
// along each ray. The nearest hit over all tubes is on the surface of their union, so overlapping
// tubes need no boolean. Brute-force ray casting with bounding spheres per group of triangles
// (like tube_scan_fixture.h, which scans one centerline only).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <tuple>
#include <vector>

#include "reconstruction/tube_scan_fixture.h"
#include "twin/core/mesh.h"
#include "twin/core/mesh_primitives.h"
#include "twin/core/point_cloud.h"

namespace twin::test {

struct TruthBranch {
  Eigen::Vector3d from, to;  // straight segment
  double radius = 0.02;
};

struct BranchedShape {
  std::vector<TruthBranch> branches;
  std::vector<Eigen::Vector3d> ends;
  std::vector<Eigen::Vector3d> junctions;
};

struct BranchedScan {
  PointCloud cloud;
  std::vector<std::size_t> indices;
  BranchedShape shape;
};

inline Eigen::Vector3d inPlane(double x, double y) { return {x, y, 1.0}; }
inline Eigen::Vector3d direction(double deg) {
  const double a = deg * M_PI / 180.0;
  return {std::cos(a), std::sin(a), 0.0};
}

// A trunk from (-half, 0) to (+half, 0) at z = 1 with side branches leaving it at x = at[k], at
// angle[k] degrees from +x in the horizontal plane (90 = along +y: parallel to the PCA planes of a
// long trunk), length len[k]. The trunk is cut at the junctions into branches.
inline BranchedShape trunkWithBranches(double half, const std::vector<double>& at, const std::vector<double>& angle,
                                       const std::vector<double>& len, double trunk_r = 0.02,
                                       double branch_r = 0.015) {
  BranchedShape s;
  std::vector<double> xs = at;
  std::sort(xs.begin(), xs.end());
  double x0 = -half;
  for (double x : xs) {
    s.branches.push_back({inPlane(x0, 0.0), inPlane(x, 0.0), trunk_r});
    x0 = x;
  }
  s.branches.push_back({inPlane(x0, 0.0), inPlane(half, 0.0), trunk_r});
  s.ends = {inPlane(-half, 0.0), inPlane(half, 0.0)};
  for (std::size_t k = 0; k < at.size(); ++k) {
    const Eigen::Vector3d j = inPlane(at[k], 0.0);
    const Eigen::Vector3d e = j + len[k] * direction(angle[k]);
    s.branches.push_back({j, e, branch_r});
    s.ends.push_back(e);
    s.junctions.push_back(j);
  }
  return s;
}

// A Y: a trunk from (-0.45, 0) to the junction at the origin, two arms at +-spread/2 degrees.
inline BranchedShape yShape(double spread_deg, double arm = 0.4, double r = 0.02) {
  BranchedShape s;
  const Eigen::Vector3d j = inPlane(0.0, 0.0);
  s.branches.push_back({inPlane(-0.45, 0.0), j, r});
  const Eigen::Vector3d a = j + arm * direction(0.5 * spread_deg), b = j + arm * direction(-0.5 * spread_deg);
  s.branches.push_back({j, a, r});
  s.branches.push_back({j, b, r});
  s.ends = {inPlane(-0.45, 0.0), a, b};
  s.junctions = {j};
  return s;
}

inline Mesh shapeMesh(const BranchedShape& shape, int segments = 32) {
  Mesh mesh;
  TubeSweepParams sweep;
  sweep.segments = segments;
  for (const TruthBranch& b : shape.branches) {
    std::vector<Eigen::Vector3d> path;
    const int n = std::max(2, int(std::ceil((b.to - b.from).norm() / 0.01)) + 1);
    for (int i = 0; i < n; ++i) path.push_back(b.from + (b.to - b.from) * (double(i) / (n - 1)));
    mesh.append(sweepTube(path, std::vector<double>(path.size(), b.radius), sweep));
  }
  return mesh;
}

// Scans the shape from `scanner` with angular step `step_rad` and `noise_sigma` metres of range
// noise; one ScanGrid with grid indices.
inline BranchedScan scanBranched(const BranchedShape& shape, const Eigen::Vector3d& scanner, double step_rad,
                                 double noise_sigma, std::uint64_t seed) {
  BranchedScan out;
  out.shape = shape;
  const Mesh mesh = shapeMesh(shape);
  double az0 = 1e9, az1 = -1e9, el0 = 1e9, el1 = -1e9;
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d d = v - scanner;
    const double az = std::atan2(d.y(), d.x()), el = std::atan2(d.z(), std::hypot(d.x(), d.y()));
    az0 = std::min(az0, az), az1 = std::max(az1, az), el0 = std::min(el0, el), el1 = std::max(el1, el);
  }
  const int cols = int(std::ceil((az1 - az0) / step_rad)) + 1;
  const int rows = int(std::ceil((el1 - el0) / step_rad)) + 1;
  const std::size_t per_group = 64;
  const std::size_t groups = (mesh.triangles.size() + per_group - 1) / per_group;
  std::vector<Eigen::Vector3d> centre(groups);
  std::vector<double> reach(groups, 0.0);
  for (std::size_t g = 0; g < groups; ++g) {
    Eigen::AlignedBox3d box;
    for (std::size_t t = g * per_group; t < std::min(mesh.triangles.size(), (g + 1) * per_group); ++t) {
      for (int k = 0; k < 3; ++k) box.extend(mesh.vertices[std::size_t(mesh.triangles[t][k])]);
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
        for (std::size_t t = g * per_group; t < std::min(mesh.triangles.size(), (g + 1) * per_group); ++t) {
          const auto& tri = mesh.triangles[t];
          double hit = 0.0;
          if (rayTriangle(scanner, d, mesh.vertices[std::size_t(tri[0])], mesh.vertices[std::size_t(tri[1])],
                          mesh.vertices[std::size_t(tri[2])], hit) &&
              hit < best) {
            best = hit;
          }
        }
      }
      if (best > 1e299) continue;
      const double range = best + noise(rng);
      out.cloud.positions.push_back((scanner + range * d).cast<float>());
      out.cloud.scan_index.push_back(0);
      out.cloud.row.push_back(r);
      out.cloud.col.push_back(c);
    }
  }
  out.cloud.scans.push_back(grid);
  out.cloud.rebuildGrids();
  for (std::size_t i = 0; i < out.cloud.size(); ++i) out.indices.push_back(i);
  return out;
}

// Distance from p to the nearest truth branch segment.
inline double distanceToShape(const Eigen::Vector3d& p, const BranchedShape& shape, std::size_t* which = nullptr) {
  double best = 1e300;
  for (std::size_t b = 0; b < shape.branches.size(); ++b) {
    const double d = distanceToPolyline(p, {shape.branches[b].from, shape.branches[b].to});
    if (d < best) {
      best = d;
      if (which) *which = b;
    }
  }
  return best;
}

// Each truth point matched to a distinct found point (greedy, nearest first); returns the largest
// matched distance, or +inf when the counts differ.
inline double matchPoints(const std::vector<Eigen::Vector3d>& truth, const std::vector<Eigen::Vector3d>& found) {
  if (truth.size() != found.size()) return 1e300;
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    for (std::size_t j = 0; j < found.size(); ++j) pairs.emplace_back((truth[i] - found[j]).norm(), i, j);
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> ti(truth.size(), false), fj(found.size(), false);
  double worst = 0.0;
  for (const auto& [d, i, j] : pairs) {
    if (ti[i] || fj[j]) continue;
    ti[i] = fj[j] = true;
    worst = std::max(worst, d);
  }
  return worst;
}

}  // namespace twin::test
