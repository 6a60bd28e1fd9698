#include "reconstruction/scan_distance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "twin/core/error.h"

namespace twin {
namespace {

constexpr float kFar = std::numeric_limits<float>::max() / 4;

// Algorithm 1 of Felzenszwalb & Huttenlocher: squared distance transform of the sampled function
// f (0 at occupied voxels, kFar elsewhere) along one line, in voxel units. v, z: work buffers.
void transformLine(const float* f, float* d, int n, std::vector<int>& v, std::vector<float>& z) {
  v.resize(std::size_t(n));
  z.resize(std::size_t(n) + 1);
  int k = 0;
  int first = -1;
  for (int q = 0; q < n; ++q)
    if (f[q] < kFar) {
      first = q;
      break;
    }
  if (first < 0) {
    std::fill(d, d + n, kFar);
    return;
  }
  v[0] = first;
  z[0] = -std::numeric_limits<float>::infinity();
  z[1] = std::numeric_limits<float>::infinity();
  auto intersect = [&](int q, int p) {
    return ((f[q] + float(q) * float(q)) - (f[p] + float(p) * float(p))) / (2.0f * float(q - p));
  };
  for (int q = first + 1; q < n; ++q) {
    if (!(f[q] < kFar)) continue;  // unoccupied voxels contribute no parabola
    float s = intersect(q, v[std::size_t(k)]);
    while (s <= z[std::size_t(k)]) {  // z[0] = -inf ends the loop at k = 0
      --k;
      s = intersect(q, v[std::size_t(k)]);
    }
    ++k;
    v[std::size_t(k)] = q;
    z[std::size_t(k)] = s;
    z[std::size_t(k) + 1] = std::numeric_limits<float>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[std::size_t(k) + 1] < float(q)) ++k;
    const float dq = float(q - v[std::size_t(k)]);
    d[q] = dq * dq + f[v[std::size_t(k)]];
  }
}

// One pass along `axis` of the squared transform, in place, lines in parallel.
void transformAxis(std::vector<float>& g, const Eigen::Vector3i& dims, int axis) {
  const int n = dims[axis];
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  const std::size_t stride[3] = {1, std::size_t(dims[0]), std::size_t(dims[0]) * std::size_t(dims[1])};
  tbb::parallel_for(tbb::blocked_range<int>(0, dims[a2]), [&](const tbb::blocked_range<int>& r) {
    std::vector<float> in(static_cast<std::size_t>(n)), out(static_cast<std::size_t>(n)), z;
    std::vector<int> v;
    for (int j = r.begin(); j < r.end(); ++j)
      for (int i = 0; i < dims[a1]; ++i) {
        const std::size_t base = std::size_t(i) * stride[a1] + std::size_t(j) * stride[a2];
        for (int q = 0; q < n; ++q) in[std::size_t(q)] = g[base + std::size_t(q) * stride[axis]];
        transformLine(in.data(), out.data(), n, v, z);
        for (int q = 0; q < n; ++q) g[base + std::size_t(q) * stride[axis]] = out[std::size_t(q)];
      }
  });
}

}  // namespace

ScanDistanceField::ScanDistanceField(const std::vector<Eigen::Vector3f>& points,
                                     const Eigen::AlignedBox3d& box, const DistanceFieldParams& params) {
  if (box.isEmpty() || !box.min().allFinite() || !box.max().allFinite())
    throw InternalError("ScanDistanceField: empty or non-finite box");
  if (!(params.voxel_m > 0.0) || !(params.truncation_m > 0.0) || params.max_voxels < 8)
    throw InternalError("ScanDistanceField: parameters must be positive");
  voxel_ = params.voxel_m;
  truncation_ = params.truncation_m;
  const Eigen::Vector3d size = box.sizes();
  for (;;) {
    for (int a = 0; a < 3; ++a) dims_[a] = std::max(1, int(std::ceil(size[a] / voxel_)) + 1);
    if (double(dims_[0]) * dims_[1] * dims_[2] <= double(params.max_voxels)) break;
    voxel_ *= 1.25;
  }
  origin_ = box.min();
  const std::size_t count = std::size_t(dims_[0]) * std::size_t(dims_[1]) * std::size_t(dims_[2]);
  distance_.assign(count, kFar);
  for (const Eigen::Vector3f& pf : points) {
    const Eigen::Vector3d p = pf.cast<double>();
    if (!p.allFinite()) continue;
    const Eigen::Vector3d c = ((p - origin_) / voxel_).array().round();
    if ((c.array() < 0).any() || c.x() >= dims_[0] || c.y() >= dims_[1] || c.z() >= dims_[2]) continue;
    distance_[std::size_t(c.x()) + std::size_t(dims_[0]) * (std::size_t(c.y()) + std::size_t(dims_[1]) * std::size_t(c.z()))] = 0.0f;
  }
  for (int axis = 0; axis < 3; ++axis) transformAxis(distance_, dims_, axis);
  const float trunc = float(truncation_);
  for (float& d : distance_) d = std::min(trunc, float(std::sqrt(double(d))) * float(voxel_));
}

double ScanDistanceField::at(int x, int y, int z) const {
  if (x < 0 || y < 0 || z < 0 || x >= dims_[0] || y >= dims_[1] || z >= dims_[2]) return truncation_;
  return distance_[std::size_t(x) + std::size_t(dims_[0]) * (std::size_t(y) + std::size_t(dims_[1]) * std::size_t(z))];
}

double ScanDistanceField::distance(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d g = (p - origin_) / voxel_;
  if (!g.allFinite()) return truncation_;
  const Eigen::Vector3d f = g.array().floor();
  if ((f.array() < -1.0).any() || f.x() >= dims_[0] || f.y() >= dims_[1] || f.z() >= dims_[2])
    return truncation_;
  const int x = int(f.x()), y = int(f.y()), z = int(f.z());
  const Eigen::Vector3d t = g - f;
  if (x >= 0 && y >= 0 && z >= 0 && x + 1 < dims_[0] && y + 1 < dims_[1] && z + 1 < dims_[2]) {
    // Inside: the eight corners by strides, no bounds tests (the coarse search's hot path). The
    // same weights and summation order as below, so both paths give the same value.
    const std::size_t sx = 1, sy = std::size_t(dims_[0]), sz = sy * std::size_t(dims_[1]);
    const float* c = distance_.data() + std::size_t(x) + sy * std::size_t(y) + sz * std::size_t(z);
    const double v[8] = {c[0], c[sx], c[sy], c[sx + sy], c[sz], c[sx + sz], c[sy + sz], c[sx + sy + sz]};
    double acc = 0.0;
    for (int k = 0; k < 8; ++k) {
      const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
      acc += (dx ? t.x() : 1 - t.x()) * (dy ? t.y() : 1 - t.y()) * (dz ? t.z() : 1 - t.z()) * v[k];
    }
    return acc;
  }
  double acc = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    const double w = (dx ? t.x() : 1 - t.x()) * (dy ? t.y() : 1 - t.y()) * (dz ? t.z() : 1 - t.z());
    acc += w * at(x + dx, y + dy, z + dz);
  }
  return acc;
}

}  // namespace twin
