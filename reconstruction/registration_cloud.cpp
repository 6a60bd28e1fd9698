#include "reconstruction/registration_cloud.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <utility>

#include "reconstruction/neighbour_search.h"

namespace twin {
namespace {

double intensityOf(const Rgb8& c) { return (double(c[0]) + c[1] + c[2]) / (3.0 * 255.0); }

// The voxel of p as one sortable 64-bit key: 21 bits per axis, offset so that the order is the
// order of the voxel indices (x, then y, then z); a grid of 2^21 voxels per axis (4 km at 2 mm).
std::uint64_t voxelKey(const Eigen::Vector3f& p, double inv) {
  constexpr std::int64_t kHalf = std::int64_t(1) << 20;
  std::uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t v = std::clamp<std::int64_t>(std::int64_t(std::floor(double(p[a]) * inv)) + kHalf, 0, 2 * kHalf - 1);
    key = (key << 21) | std::uint64_t(v);
  }
  return key;
}

struct Local {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double variation = 0.0, edge = 0.0;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  double low = 0.0, high = 0.0;
  bool valid = false;
};

// Normal, surface variation and edge offset from the neighbourhood; with `gradient`, also the
// tangent-plane intensity gradient (Park et al. eq. 10) and the intensity range.
Local analyse(std::size_t i, const std::vector<Eigen::Vector3d>& pts, const std::vector<double>& intensity,
              const std::vector<Neighbour>& nb, double radius, bool gradient) {
  Local out;
  if (nb.size() < 3) return out;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Neighbour& n : nb) mean += pts[n.index];
  mean /= double(nb.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Neighbour& n : nb) {
    const Eigen::Vector3d d = pts[n.index] - mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d normal = eig.eigenvectors().col(0);
  if (!normal.allFinite() || eig.eigenvalues()(1) <= 0.0) return out;
  if (normal.z() < 0) normal = -normal;
  out.normal = normal.normalized();
  out.variation = std::max(0.0, eig.eigenvalues()(0)) / std::max(eig.eigenvalues().sum(), 1e-300);
  out.edge = (mean - pts[i]).norm() / radius;
  out.valid = true;
  if (!gradient) return out;
  // Least squares over the neighbours projected onto the tangent plane, plus the constraint
  // d . n = 0 as one more row weighted like all the others together (as Open3D does).
  const Eigen::Vector3d& p = pts[i];
  const Eigen::Vector3d& n = out.normal;
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  out.low = out.high = intensity[i];
  std::size_t used = 0;
  for (const Neighbour& k : nb) {
    if (k.index == i) continue;
    const Eigen::Vector3d& q = pts[k.index];
    const Eigen::Vector3d a = q - ((q - p).dot(n)) * n - p;
    AtA += a * a.transpose();
    Atb += a * (intensity[k.index] - intensity[i]);
    out.low = std::min(out.low, intensity[k.index]);
    out.high = std::max(out.high, intensity[k.index]);
    ++used;
  }
  const Eigen::Vector3d c = double(used) * n;
  AtA += c * c.transpose();
  const Eigen::Vector3d d = AtA.ldlt().solve(Atb);
  if (d.allFinite()) out.gradient = d;
  return out;
}

}  // namespace

RegistrationCloud prepareRegistrationCloud(const std::vector<Eigen::Vector3f>& points,
                                           const std::vector<Rgb8>& colors, const RegistrationCloudParams& params) {
  const bool has_color = colors.size() == points.size();
  std::vector<Eigen::Vector3d> centroids;
  std::vector<double> intensity;
  if (params.voxel_m > 0) {
    const double inv = 1.0 / params.voxel_m;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> entries(points.size());
    std::vector<char> finite(points.size(), 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 1 << 14), [&](const auto& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        finite[i] = points[i].allFinite();
        entries[i] = {finite[i] ? voxelKey(points[i], inv) : 0, std::uint32_t(i)};
      }
    });
    std::size_t kept = 0;
    for (std::size_t i = 0; i < entries.size(); ++i) {
      if (finite[i]) entries[kept++] = entries[i];
    }
    entries.resize(kept);
    tbb::parallel_sort(entries.begin(), entries.end());  // (key, index) pairs are unique: one order
    for (std::size_t i = 0; i < entries.size();) {
      std::size_t j = i;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double isum = 0.0;
      for (; j < entries.size() && entries[j].first == entries[i].first; ++j) {
        sum += points[entries[j].second].cast<double>();
        if (has_color) isum += intensityOf(colors[entries[j].second]);
      }
      centroids.push_back(sum / double(j - i));
      intensity.push_back(isum / double(j - i));
      i = j;
    }
  } else {
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!points[i].allFinite()) continue;
      centroids.push_back(points[i].cast<double>());
      intensity.push_back(has_color ? intensityOf(colors[i]) : 0.0);
    }
  }

  RegistrationCloud out;
  if (!params.normals) {
    out.points = std::move(centroids);
    out.intensity = std::move(intensity);
    return out;
  }
  std::vector<Eigen::Vector3f> as_float(centroids.size());
  for (std::size_t i = 0; i < centroids.size(); ++i) as_float[i] = centroids[i].cast<float>();
  const NeighbourSearch search(std::move(as_float));
  std::vector<Local> local(centroids.size());
  const float r2 = float(params.normal_radius_m * params.normal_radius_m);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, centroids.size(), 1024), [&](const auto& range) {
    std::vector<Neighbour> nb;
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      search.knn(centroids[i].cast<float>(), params.normal_neighbours, nb);
      while (!nb.empty() && nb.back().squared_distance > r2) nb.pop_back();
      local[i] = analyse(i, centroids, intensity, nb, params.normal_radius_m, params.gradients);
    }
  });
  for (std::size_t i = 0; i < centroids.size(); ++i) {
    if (!local[i].valid) continue;
    out.points.push_back(centroids[i]);
    out.intensity.push_back(intensity[i]);
    out.normals.push_back(local[i].normal);
    out.surface_variation.push_back(local[i].variation);
    out.edge_offset.push_back(local[i].edge);
    if (params.gradients) {
      out.gradient.push_back(local[i].gradient);
      out.intensity_low.push_back(local[i].low);
      out.intensity_high.push_back(local[i].high);
    }
  }
  return out;
}

}  // namespace twin
