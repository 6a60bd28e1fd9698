#include "collision/internal/interior_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "collision/environment_distance_field.h"  // squaredDistanceTransform3d
#include "twin/core/closest_point.h"

namespace twin {
namespace {

constexpr float kInfF = std::numeric_limits<float>::infinity();

}  // namespace

InteriorGrid::InteriorGrid(const Mesh& mesh, const MeshPointDistance& distance, const InteriorGridParams& params) {
  if (mesh.empty() || distance.empty()) return;
  const Eigen::AlignedBox3d bounds = mesh.bounds();
  const Eigen::Vector3d size = bounds.sizes();
  // Voxel: the smallest allowed that keeps the padded grid under max_voxels (the pad, two voxels,
  // keeps the border layer clear of surface voxels: their centres lie within r of the mesh).
  double h = params.min_voxel_m;
  for (int round = 0; round < 64; ++round) {
    const Eigen::Vector3d n = ((size.array() + 4.0 * h) / h).ceil();
    if (n.prod() <= double(params.max_voxels)) break;
    h *= 1.1;
  }
  voxel_ = h;
  inverse_voxel_ = 1.0 / h;
  origin_ = bounds.min() - Eigen::Vector3d::Constant(2.0 * h);
  for (int a = 0; a < 3; ++a) dims_[a] = std::max(3, int(std::ceil((size[a] + 4.0 * h) / h)));
  const std::size_t count = std::size_t(dims_.x()) * std::size_t(dims_.y()) * std::size_t(dims_.z());
  if (count > 4 * params.max_voxels) return;
  const double r = 0.5 * std::sqrt(3.0) * h;
  auto at = [&](int x, int y, int z) {
    return (std::size_t(z) * std::size_t(dims_.y()) + std::size_t(y)) * std::size_t(dims_.x()) + std::size_t(x);
  };
  // Surface voxels: centre within r of a triangle (a hair more, against rounding).
  state_.assign(count, kExterior);
  const double reach = r * (1.0 + 1e-9) + 1e-12;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[std::size_t(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[std::size_t(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[std::size_t(t[2])];
    const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c).array() - reach, hi = a.cwiseMax(b).cwiseMax(c).array() + reach;
    Eigen::Vector3i v0, v1;
    for (int k = 0; k < 3; ++k) {
      v0[k] = std::clamp(int(std::floor((lo[k] - origin_[k]) / h - 0.5)), 0, dims_[k] - 1);
      v1[k] = std::clamp(int(std::ceil((hi[k] - origin_[k]) / h - 0.5)), 0, dims_[k] - 1);
    }
    for (int z = v0.z(); z <= v1.z(); ++z) {
      for (int y = v0.y(); y <= v1.y(); ++y) {
        for (int x = v0.x(); x <= v1.x(); ++x) {
          std::uint8_t& s = state_[at(x, y, z)];
          if (s == kSurface) continue;
          const Eigen::Vector3d centre = origin_ + (Eigen::Vector3d(x, y, z).array() + 0.5).matrix() * h;
          if ((closestPointOnTriangle(centre, a, b, c) - centre).norm() <= reach) s = kSurface;
        }
      }
    }
  }
  // Flood the exterior from the border through face-adjacent non-surface voxels; the rest is inside.
  for (auto& s : state_) {
    if (s == kExterior) s = kInterior;
  }
  std::vector<std::int64_t> queue;
  auto seed = [&](int x, int y, int z) {
    std::uint8_t& s = state_[at(x, y, z)];
    if (s == kInterior) {
      s = kExterior;
      queue.push_back(std::int64_t(at(x, y, z)));
    }
  };
  for (int z = 0; z < dims_.z(); ++z) {
    for (int y = 0; y < dims_.y(); ++y) {
      for (int x = 0; x < dims_.x(); ++x) {
        if (x == 0 || y == 0 || z == 0 || x == dims_.x() - 1 || y == dims_.y() - 1 || z == dims_.z() - 1) seed(x, y, z);
      }
    }
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Eigen::Vector3i c = coordsOf(queue[head]);
    const int x = c.x(), y = c.y(), z = c.z();
    if (x > 0) seed(x - 1, y, z);
    if (x + 1 < dims_.x()) seed(x + 1, y, z);
    if (y > 0) seed(x, y - 1, z);
    if (y + 1 < dims_.y()) seed(x, y + 1, z);
    if (z > 0) seed(x, y, z - 1);
    if (z + 1 < dims_.z()) seed(x, y, z + 1);
  }
  // A closed mesh's inside() agrees with the flood next to the surface, on both sides; an open
  // one (the flood leaks in) or a cavity (sealed off, outside by the winding number) does not.
  std::vector<std::int64_t> next_to_surface;
  for (std::size_t v = 0; v < count; ++v) {
    if (state_[v] == kSurface) continue;
    const Eigen::Vector3i c = coordsOf(std::int64_t(v));
    const int x = c.x(), y = c.y(), z = c.z();
    const bool near = (x > 0 && state_[at(x - 1, y, z)] == kSurface) || (x + 1 < dims_.x() && state_[at(x + 1, y, z)] == kSurface) ||
                      (y > 0 && state_[at(x, y - 1, z)] == kSurface) || (y + 1 < dims_.y() && state_[at(x, y + 1, z)] == kSurface) ||
                      (z > 0 && state_[at(x, y, z - 1)] == kSurface) || (z + 1 < dims_.z() && state_[at(x, y, z + 1)] == kSurface);
    if (near) next_to_surface.push_back(std::int64_t(v));
  }
  if (next_to_surface.empty()) return;
  const std::size_t stride = std::max<std::size_t>(1, next_to_surface.size() / std::max<std::size_t>(1, params.leak_checks));
  for (std::size_t k = 0; k < next_to_surface.size(); k += stride) {
    const std::int64_t v = next_to_surface[k];
    if (distance.inside(centreOf(v)) != (state_[std::size_t(v)] == kInterior)) return;
  }
  // Distance transform from the surface voxels (squared voxel units).
  std::vector<float> f(count, kInfF);
  for (std::size_t v = 0; v < count; ++v) {
    if (state_[v] == kSurface) f[v] = 0.0f;
  }
  squaredDistanceTransform3d(f, dims_);
  edt_.resize(count);
  // Float rounding of the squared transform: a hair more keeps it an upper bound.
  for (std::size_t v = 0; v < count; ++v) edt_[v] = std::isfinite(f[v]) ? float(std::sqrt(double(f[v])) * h * (1.0 + 1e-6)) : kInfF;
  // Blocks holding a voxel that is not exterior, grouped into regions; a block's depth bound is
  // its deepest voxel's edt + 2r (distanceBound with |p - centre| <= r).
  block_voxels_ = std::max(1, params.block_voxels);
  const int bv = block_voxels_;
  for (int a = 0; a < 3; ++a) block_dims_[a] = (dims_[a] + bv - 1) / bv;
  // A block's ball holds only its voxels that are not exterior (the box of their cubes), so that a
  // block on the surface does not reach far into the scan outside.
  std::vector<double> block_depth(std::size_t(block_dims_.prod()), -1.0);
  std::vector<Eigen::AlignedBox3d> block_box(std::size_t(block_dims_.prod()));
  for (std::size_t v = 0; v < count; ++v) {
    if (state_[v] == kExterior) continue;
    const std::int32_t b = blockOf(std::int64_t(v));
    block_depth[std::size_t(b)] = std::max(block_depth[std::size_t(b)], double(edt_[v]) + 2.0 * r + 1e-9);
    const Eigen::Vector3d c = centreOf(std::int64_t(v));
    block_box[std::size_t(b)].extend(c - Eigen::Vector3d::Constant(0.5 * h));
    block_box[std::size_t(b)].extend(c + Eigen::Vector3d::Constant(0.5 * h));
  }
  const int rb = 4;  // blocks per region edge
  const double block_edge = bv * h, region_edge = rb * block_edge;
  const Eigen::Vector3i region_dims = (block_dims_.array() + rb - 1) / rb;
  std::vector<std::int32_t> region_of(std::size_t(region_dims.prod()), -1);
  for (int z = 0; z < block_dims_.z(); ++z) {
    for (int y = 0; y < block_dims_.y(); ++y) {
      for (int x = 0; x < block_dims_.x(); ++x) {
        const std::int32_t id = std::int32_t((std::size_t(z) * std::size_t(block_dims_.y()) + std::size_t(y)) * std::size_t(block_dims_.x()) + std::size_t(x));
        if (block_depth[std::size_t(id)] < 0.0) continue;
        const int X = x / rb, Y = y / rb, Z = z / rb;
        std::int32_t& region = region_of[(std::size_t(Z) * std::size_t(region_dims.y()) + std::size_t(Y)) * std::size_t(region_dims.x()) + std::size_t(X)];
        if (region < 0) {
          region = std::int32_t(regions_.size());
          regions_.push_back({origin_ + (Eigen::Vector3d(X, Y, Z).array() + 0.5).matrix() * region_edge, 0.5 * std::sqrt(3.0) * region_edge});
        }
        Block b;
        b.centre = block_box[std::size_t(id)].center();
        b.radius = 0.5 * block_box[std::size_t(id)].sizes().norm() * (1.0 + 1e-9);
        b.depth_bound = block_depth[std::size_t(id)];
        b.id = id;
        b.region = region;
        b.first_voxel = Eigen::Vector3i(x, y, z) * bv;
        blocks_.push_back(b);
      }
    }
  }
  std::sort(blocks_.begin(), blocks_.end(), [](const Block& a, const Block& b) {
    return a.depth_bound != b.depth_bound ? a.depth_bound > b.depth_bound : a.id < b.id;
  });
  valid_ = true;
}

Eigen::Vector3i InteriorGrid::coordsOf(std::int64_t voxel) const {
  return Eigen::Vector3i(int(voxel % dims_.x()), int((voxel / dims_.x()) % dims_.y()), int(voxel / (std::int64_t(dims_.x()) * dims_.y())));
}

Eigen::Vector3d InteriorGrid::centreOf(std::int64_t voxel) const {
  return origin_ + (coordsOf(voxel).cast<double>().array() + 0.5).matrix() * voxel_;
}

std::int64_t InteriorGrid::voxelOf(const Eigen::Vector3d& p) const {
  std::int64_t index = 0, scale = 1;
  for (int a = 0; a < 3; ++a) {
    const double u = std::floor((p[a] - origin_[a]) * inverse_voxel_);  // as voxelInBlock
    if (!(u >= 0.0 && u < double(dims_[a]))) return -1;
    index += std::int64_t(u) * scale;
    scale *= dims_[a];
  }
  return index;
}

std::int64_t InteriorGrid::voxelInBlock(const Eigen::Vector3d& p, const Block& block) const {
  std::int64_t index = 0, scale = 1;
  for (int a = 0; a < 3; ++a) {
    const double u = std::floor((p[a] - origin_[a]) * inverse_voxel_);
    const int first = block.first_voxel[a];
    if (!(u >= double(first) && u < double(std::min(first + block_voxels_, dims_[a])))) return -1;
    index += std::int64_t(u) * scale;
    scale *= dims_[a];
  }
  return state_[std::size_t(index)] == kExterior ? -1 : index;
}

std::int32_t InteriorGrid::blockOf(std::int64_t voxel) const {
  const Eigen::Vector3i b = coordsOf(voxel) / block_voxels_;
  return std::int32_t((b.z() * block_dims_.y() + b.y()) * block_dims_.x() + b.x());
}

double InteriorGrid::distanceBound(std::int64_t voxel, const Eigen::Vector3d& p) const {
  const double r = 0.5 * std::sqrt(3.0) * voxel_;
  return double(edt_[std::size_t(voxel)]) + r + (p - centreOf(voxel)).norm() + 1e-9;
}

const InteriorGrid* LazyInteriorGrid::get(const Mesh& mesh, const MeshPointDistance& distance) {
  std::call_once(once_, [&] {
    auto grid = std::make_unique<InteriorGrid>(mesh, distance);
    if (grid->valid()) grid_ = std::move(grid);
  });
  return grid_.get();
}

}  // namespace twin
