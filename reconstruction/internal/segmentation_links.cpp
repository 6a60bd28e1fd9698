// Segmentation step 1 (harness-reconstruction-from-tls, Sec. 4.1): the nearest posed link of every
// point, the scan geometry the thresholds follow from, and the link points.
#include <Eigen/Eigenvalues>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "reconstruction/internal/segmentation_steps.h"
#include "reconstruction/neighbour_search.h"
#include "reconstruction/scan_distance_field.h"
#include "twin/core/closest_point.h"

namespace twin::segmentation {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
// Median |distance| of half-normal noise is 0.6745 sigma.
constexpr double kMadToSigma = 1.0 / 0.6745;
constexpr double kFallbackSigma = 0.002;  // m, when a scan shows too little of the robot
constexpr std::size_t kMinSigmaSamples = 50;

double median(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + long(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

bool gridUsable(const PointCloud& cloud) {
  if (!cloud.hasGridIndex() || cloud.scans.empty()) return false;
  for (const ScanGrid& g : cloud.scans) {
    if (g.cell_to_point.empty() && g.cellCount() > 0) return false;
  }
  return true;
}

// sigma from |signed distances| of points near a link, twice: the second pass keeps 6 sigma.
double sigmaFrom(const std::vector<float>& sd) {
  double bound = 0.02;
  double sigma = 0.0;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<double> a;
    for (float s : sd) {
      if (std::abs(s) <= bound) a.push_back(std::abs(s));
    }
    if (a.size() < kMinSigmaSamples) return 0.0;
    sigma = median(a) * kMadToSigma;
    bound = std::max(6.0 * sigma, 0.003);
  }
  return sigma;
}

}  // namespace

NearestLinks nearestLinks(const PointCloud& cloud, const LinkSoup& soup, const TriangleDistanceTree& tree,
                          double exact_range, double max_distance) {
  NearestLinks out;
  out.exact_range = exact_range;
  const std::size_t n = cloud.size();
  out.distance.assign(n, kInf);
  out.signed_distance.assign(n, kInf);
  out.tag.assign(n, -1);
  if (soup.triangles.empty()) return out;
  // The coarse field: samples of every triangle at a third of the voxel, an exact distance
  // transform of their voxels (scan_distance_field.h), read trilinearly.
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : soup.vertices) box.extend(v);
  box.min().array() -= max_distance + 0.05;
  box.max().array() += max_distance + 0.05;
  DistanceFieldParams field_params;
  field_params.voxel_m = std::clamp(max_distance / 24.0, 0.01, 0.05);
  field_params.truncation_m = max_distance + 2 * field_params.voxel_m;
  field_params.max_voxels = 8'000'000;
  // Samples a voxel apart on every triangle: the transform only needs the voxels a surface passes
  // through (a voxel skipped between two samples costs half a voxel of accuracy, within the margin).
  std::vector<Eigen::Vector3f> samples;
  {
    const double spacing = field_params.voxel_m;
    for (const Eigen::Vector3i& t : soup.triangles) {
      const Eigen::Vector3d a = soup.vertices[std::size_t(t[0])], b = soup.vertices[std::size_t(t[1])],
                            c = soup.vertices[std::size_t(t[2])];
      const int steps =
          std::max(1, int(std::ceil(std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()}) / spacing)));
      for (int i = 0; i <= steps; ++i) {
        for (int j = 0; i + j <= steps; ++j) {
          const double u = double(i) / steps, v = double(j) / steps;
          samples.push_back((a + u * (b - a) + v * (c - a)).cast<float>());
        }
      }
    }
  }
  const ScanDistanceField field(samples, box, field_params);
  // Every point writes its own slots: identical with any thread count. Consecutive points of a
  // scan are neighbours: the previous point's nearest triangle bounds the search (the answer is
  // still the exact nearest, the bound only prunes).
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    std::int32_t hint = -1;
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const Eigen::Vector3d p = cloud.positions[i].cast<double>();
      const double coarse = field.distance(p);
      if (coarse > exact_range + 2.0 * field.voxel()) {
        if (coarse <= max_distance) out.distance[i] = float(coarse);
        continue;
      }
      double bound = exact_range;
      if (hint >= 0) {
        const Eigen::Vector3i& t = soup.triangles[std::size_t(hint)];
        const double d = (closestPointOnTriangle(p, soup.vertices[std::size_t(t[0])], soup.vertices[std::size_t(t[1])],
                                                 soup.vertices[std::size_t(t[2])]) -
                          p)
                             .norm();
        bound = std::min(exact_range, d * (1.0 + 1e-9) + 1e-12);
      }
      SurfaceNearest s = tree.nearest(p, bound);
      if (s.triangle < 0 && bound < exact_range) s = tree.nearest(p, exact_range);
      if (s.triangle < 0) {
        if (coarse <= max_distance) out.distance[i] = float(std::max(coarse, exact_range));
        continue;
      }
      hint = s.triangle;
      out.distance[i] = float(s.distance);
      // The side of the nearest triangle: scanned points lie outside, noise puts some behind.
      const double side = (p - s.point).dot(soup.normals[std::size_t(s.triangle)]);
      out.signed_distance[i] = side < 0.0 ? -float(s.distance) : float(s.distance);
      out.tag[i] = s.tag;
    }
  });
  return out;
}

ScanGeometry scanGeometry(const PointCloud& cloud, const NearestLinks& nearest, double fixed_sigma) {
  ScanGeometry g;
  g.grid = gridUsable(cloud);
  const std::size_t n = cloud.size();
  if (g.grid) {
    g.range.assign(n, 0.0f);
    std::vector<Eigen::Vector3d> origins;
    for (const ScanGrid& s : cloud.scans) origins.push_back(s.worldFromScanner().translation());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8192), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        g.range[i] = float((cloud.positions[i].cast<double>() - origins[std::size_t(cloud.scan_index[i])]).norm());
      }
    });
    // Angular step: the median spacing/range of grid neighbours on or near the robot (other
    // surfaces, a floor seen at grazing angles, would inflate it).
    for (const ScanGrid& s : cloud.scans) {
      std::vector<double> near, all;
      const std::int32_t row_step = std::max<std::int32_t>(1, s.rows / 400);
      for (std::int32_t r = 0; r + 1 < s.rows; r += row_step) {
        for (std::int32_t c = 0; c + 1 < s.cols; ++c) {
          const std::int32_t a = s.pointAt(r, c);
          if (a < 0 || g.range[std::size_t(a)] <= 0.0f) continue;
          for (const std::int32_t b : {s.pointAt(r, c + 1), s.pointAt(r + 1, c)}) {
            if (b < 0) continue;
            const double ratio =
                double((cloud.positions[std::size_t(a)] - cloud.positions[std::size_t(b)]).norm()) / g.range[std::size_t(a)];
            all.push_back(ratio);
            if (nearest.tag[std::size_t(a)] >= 0 && nearest.tag[std::size_t(b)] >= 0) near.push_back(ratio);
          }
        }
      }
      g.angular_step.push_back(near.size() >= 100 ? median(near) : median(all));
    }
    std::vector<double> spacing;
    for (std::size_t i = 0; i < n; i += 7) {
      if (nearest.tag[i] >= 0) spacing.push_back(g.angular_step[std::size_t(cloud.scan_index[i])] * g.range[i]);
    }
    g.spacing_m = median(spacing);
    // Noise per station.
    std::vector<std::vector<float>> sd(cloud.scans.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (nearest.tag[i] >= 0) sd[std::size_t(cloud.scan_index[i])].push_back(nearest.signed_distance[i]);
    }
    std::vector<float> all_sd;
    for (const auto& v : sd) all_sd.insert(all_sd.end(), v.begin(), v.end());
    double global = sigmaFrom(all_sd);
    if (!(global > 0.0)) global = kFallbackSigma;
    for (const auto& v : sd) {
      const double s = sigmaFrom(v);
      g.sigma.push_back(fixed_sigma > 0.0 ? fixed_sigma : (s > 0.0 ? s : global));
    }
  } else {
    std::vector<Eigen::Vector3f> near;
    std::vector<float> sd;
    for (std::size_t i = 0; i < n; ++i) {
      if (nearest.tag[i] < 0) continue;
      near.push_back(cloud.positions[i]);
      sd.push_back(nearest.signed_distance[i]);
    }
    if (near.size() >= 2) {
      const NeighbourSearch search(near);
      const std::size_t stride = std::max<std::size_t>(1, near.size() / 20000);
      std::vector<double> nn;
      std::vector<Neighbour> found;
      for (std::size_t k = 0; k < near.size(); k += stride) {
        search.knn(near[k], 2, found);
        if (found.size() == 2) nn.push_back(std::sqrt(double(found[1].squared_distance)));
      }
      g.spacing_m = median(nn);
    }
    const double s = sigmaFrom(sd);
    g.sigma.push_back(fixed_sigma > 0.0 ? fixed_sigma : (s > 0.0 ? s : kFallbackSigma));
  }
  if (!(g.spacing_m > 0.0)) g.spacing_m = 0.005;
  return g;
}

std::vector<std::uint8_t> linkPoints(const PointCloud& cloud, const NearestLinks& nearest, const ScanGeometry& geometry,
                                     const SegmentationParams& params, double height_radius,
                                     double* largest_distance) {
  const std::size_t n = cloud.size();
  std::vector<std::uint8_t> link(n, 0);
  auto maxDistance = [&](std::size_t i) {
    return std::min(params.link_distance_max_m, params.link_distance_sigmas * geometry.sigmaAt(cloud, i));
  };
  double largest = 0.0;
  for (double s : geometry.sigma) largest = std::max(largest, std::min(params.link_distance_max_m, params.link_distance_sigmas * s));
  if (largest_distance) *largest_distance = largest;
  const float r2 = float(height_radius * height_radius);
  auto heightOf = [&](std::size_t j) {
    return nearest.tag[j] >= 0 ? nearest.signed_distance[j] : std::numeric_limits<float>::max();
  };

  if (geometry.grid) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 2048), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        if (nearest.tag[i] < 0 || double(nearest.distance[i]) > maxDistance(i)) continue;
        const ScanGrid& s = cloud.scans[std::size_t(cloud.scan_index[i])];
        const double spacing = std::max(geometry.spacingAt(cloud, i), 1e-6);
        const int w = std::clamp(int(std::lround(height_radius / spacing)), 1, 2);
        const float limit = float(params.link_height_sigmas * geometry.sigmaAt(cloud, i));
        // The median height is above the limit exactly when more than half the neighbourhood is.
        int above = 0, total = 0;
        for (int dr = -w; dr <= w; ++dr) {
          const std::int32_t row = cloud.row[i] + dr;
          if (row < 0 || row >= s.rows) continue;
          for (int dc = -w; dc <= w; ++dc) {
            const std::int32_t col = cloud.col[i] + dc;
            if (col < 0 || col >= s.cols) continue;
            const std::int32_t j = s.pointAt(row, col);
            if (j < 0 || (cloud.positions[std::size_t(j)] - cloud.positions[i]).squaredNorm() > r2) continue;
            ++total;
            above += heightOf(std::size_t(j)) > limit;
          }
        }
        link[i] = 2 * above <= total ? 1 : 0;
      }
    });
    return link;
  }

  // No grid: the neighbourhood from a radius search among the points near the links.
  std::vector<std::uint32_t> near_index;
  std::vector<Eigen::Vector3f> near;
  for (std::size_t i = 0; i < n; ++i) {
    if (nearest.tag[i] >= 0 && double(nearest.distance[i]) <= largest + height_radius) {
      near_index.push_back(std::uint32_t(i));
      near.push_back(cloud.positions[i]);
    }
  }
  if (near.empty()) return link;
  const NeighbourSearch search(near);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, near.size(), 1024), [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<Neighbour> found;
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      const std::size_t i = near_index[k];
      if (double(nearest.distance[i]) > maxDistance(i)) continue;
      search.radius(near[k], float(height_radius), found);
      const float limit = float(params.link_height_sigmas * geometry.sigmaAt(cloud, i));
      std::size_t above = 0;
      for (const Neighbour& f : found) above += heightOf(near_index[f.index]) > limit;
      link[i] = 2 * above <= found.size() ? 1 : 0;
    }
  });
  return link;
}

}  // namespace twin::segmentation

namespace twin::segmentation {

std::vector<std::uint8_t> surfaceOutliers(const PointCloud& cloud, const std::vector<std::size_t>& points,
                                          const ScanGeometry& geometry, double extra_tolerance,
                                          bool midpoint_shortcut) {
  std::vector<std::uint8_t> out(points.size(), 0);
  if (!geometry.grid) return out;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 512), [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<Eigen::Vector3d> nb;
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      const std::size_t i = points[k];
      const ScanGrid& s = cloud.scans[std::size_t(cloud.scan_index[i])];
      const double sigma = geometry.sigmaAt(cloud, i);
      // The 5 x 5 neighbourhood; neighbours on the same surface lie within a few spacings (a surface seen at up to ~70
      // degrees); a mixed pixel sits in the depth gap between two surfaces.
      const double reach = 3.0 * geometry.spacingAt(cloud, i) + 3.0 * sigma;
      const Eigen::Vector3d p = cloud.positions[i].cast<double>();
      if (midpoint_shortcut) {
        auto at = [&](int dr, int dc, Eigen::Vector3d& q) {
          const std::int32_t row = cloud.row[i] + dr, col = cloud.col[i] + dc;
          if (row < 0 || row >= s.rows || col < 0 || col >= s.cols) return false;
          const std::int32_t j = s.pointAt(row, col);
          if (j < 0) return false;
          q = cloud.positions[std::size_t(j)].cast<double>();
          return (q - p).norm() <= reach;
        };
        const double tolerance = 3.0 * sigma + extra_tolerance;
        Eigen::Vector3d l, r, u, d;
        if (at(0, -1, l) && at(0, 1, r) && at(-1, 0, u) && at(1, 0, d) && (p - 0.5 * (l + r)).norm() <= tolerance &&
            (p - 0.5 * (u + d)).norm() <= tolerance) {
          continue;  // out[k] stays 0
        }
      }
      nb.clear();
      for (int dr = -2; dr <= 2; ++dr) {
        const std::int32_t row = cloud.row[i] + dr;
        if (row < 0 || row >= s.rows) continue;
        for (int dc = -2; dc <= 2; ++dc) {
          const std::int32_t col = cloud.col[i] + dc;
          if ((dr == 0 && dc == 0) || col < 0 || col >= s.cols) continue;
          const std::int32_t j = s.pointAt(row, col);
          if (j < 0) continue;
          const Eigen::Vector3d q = cloud.positions[std::size_t(j)].cast<double>();
          if ((q - p).norm() <= reach) nb.push_back(q);
        }
      }
      if (nb.size() < 3) {
        out[k] = 1;
        continue;
      }
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& q : nb) mean += q;
      mean /= double(nb.size());
      Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
      for (const auto& q : nb) C += (q - mean) * (q - mean).transpose();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
      const Eigen::Vector3d n = es.eigenvectors().col(0);
      out[k] = std::abs((p - mean).dot(n)) > 3.0 * sigma + extra_tolerance ? 1 : 0;
    }
  });
  return out;
}

}  // namespace twin::segmentation
