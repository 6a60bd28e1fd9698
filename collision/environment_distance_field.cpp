#include "collision/environment_distance_field.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace twin {
namespace {

struct CloudAdaptor {
  const std::vector<Eigen::Vector3f>* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][int(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>,
                                                   CloudAdaptor, 3, std::uint32_t>;

// The best single point, ties broken by the lower index so that answers do not depend on traversal.
class BestOne {
 public:
  explicit BestOne(float max_d2) : worst_(max_d2) {}
  std::size_t size() const { return found_ ? 1 : 0; }
  bool full() const { return true; }
  bool addPoint(float d2, std::uint32_t index) {
    if (d2 < worst_ || (d2 == worst_ && (!found_ || index < index_))) {
      worst_ = d2;
      index_ = index;
      found_ = true;
    }
    return true;
  }
  float worstDist() const { return worst_; }
  bool found() const { return found_; }
  std::uint32_t index() const { return index_; }

 private:
  float worst_;
  std::uint32_t index_ = 0;
  bool found_ = false;
};

constexpr float kInf = std::numeric_limits<float>::infinity();

}  // namespace

void squaredDistanceTransform1d(const float* f, float* d, int n, int* v, float* z) {
  // Lower envelope of the parabolas y = (q - p)^2 + f[p] over the sites with finite f; z[0] = -inf
  // stops the pop loop at the first parabola.
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!(f[q] < kInf)) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    float s;
    while (true) {
      const int p = v[k];
      s = ((f[q] + float(q) * float(q)) - (f[p] + float(p) * float(p))) / (2.0f * float(q - p));
      if (s <= z[k]) {
        --k;
        continue;
      }
      break;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    std::fill(d, d + n, kInf);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < float(q)) ++j;
    const float dq = float(q - v[j]);
    d[q] = dq * dq + f[v[j]];
  }
}

void squaredDistanceTransform3d(std::vector<float>& f, const Eigen::Vector3i& dims) {
  auto at = [&](const Eigen::Vector3i& c) {
    return (std::size_t(c.z()) * std::size_t(dims.y()) + std::size_t(c.y())) * std::size_t(dims.x()) + std::size_t(c.x());
  };
  const auto len = static_cast<std::size_t>(dims.maxCoeff());
  std::vector<float> line(len), out(len), z(len + 1);
  std::vector<int> v(len);
  for (int axis = 0; axis < 3; ++axis) {
    const int n = dims[axis];
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    for (int i2 = 0; i2 < dims[a2]; ++i2) {
      for (int i1 = 0; i1 < dims[a1]; ++i1) {
        Eigen::Vector3i c;
        c[a1] = i1;
        c[a2] = i2;
        for (int i = 0; i < n; ++i) {
          c[axis] = i;
          line[std::size_t(i)] = f[at(c)];
        }
        squaredDistanceTransform1d(line.data(), out.data(), n, v.data(), z.data());
        for (int i = 0; i < n; ++i) {
          c[axis] = i;
          f[at(c)] = out[std::size_t(i)];
        }
      }
    }
  }
}

struct EnvironmentDistanceField::Impl {
  std::vector<Eigen::Vector3f> points;
  CloudAdaptor adaptor{&points};
  std::unique_ptr<KdTree> tree;
  DistanceFieldStats stats;
  double truncation = 0.5;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // corner of voxel (0,0,0)
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();
  double voxel = 0.02;
  std::vector<float> distance;  // metres, x fastest

  std::size_t at(int x, int y, int z) const {
    return (std::size_t(z) * std::size_t(dims.y()) + std::size_t(y)) * std::size_t(dims.x()) + std::size_t(x);
  }
};

EnvironmentDistanceField::EnvironmentDistanceField(std::vector<Eigen::Vector3f> points,
                                                   const DistanceFieldParams& params)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.points = std::move(points);
  m.adaptor.points = &m.points;
  m.truncation = params.truncation_m;
  m.stats.points = m.points.size();
  if (m.points.empty()) return;
  m.tree = std::make_unique<KdTree>(3, m.adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  m.tree->buildIndex();

  Eigen::AlignedBox3d bounds;
  for (const auto& p : m.points) bounds.extend(p.cast<double>());
  // The whole region, even where it holds no point: a query outside the grid box needs the k-d tree.
  Eigen::AlignedBox3d region = params.region ? *params.region : bounds;
  if (region.isEmpty()) region = bounds;
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(params.truncation_m);
  const Eigen::AlignedBox3d grid_box(region.min() - pad, region.max() + pad);
  const Eigen::AlignedBox3d grid_points_box = grid_box.intersection(bounds);
  // Voxel: the requested one unless the padded region would need more than max_voxels.
  double voxel = params.voxel_m;
  const Eigen::Vector3d extent = grid_box.sizes();
  const double need = extent.prod() / (voxel * voxel * voxel);
  if (need > double(params.max_voxels)) voxel = std::cbrt(extent.prod() / double(params.max_voxels)) * 1.0001;
  m.voxel = voxel;
  m.origin = grid_box.min();
  for (int a = 0; a < 3; ++a) m.dims[a] = std::max(1, int(std::ceil(extent[a] / voxel)));
  const std::size_t count = std::size_t(m.dims.x()) * std::size_t(m.dims.y()) * std::size_t(m.dims.z());
  std::vector<float> f(count, kInf);
  for (const auto& pf : m.points) {
    const Eigen::Vector3d p = pf.cast<double>();
    if (!grid_points_box.contains(p)) continue;
    Eigen::Vector3i c;
    for (int a = 0; a < 3; ++a) c[a] = std::clamp(int(std::floor((p[a] - m.origin[a]) / voxel)), 0, m.dims[a] - 1);
    float& cell = f[m.at(c.x(), c.y(), c.z())];
    if (cell != 0.0f) ++m.stats.occupied_voxels;
    cell = 0.0f;
    ++m.stats.grid_points;
  }
  squaredDistanceTransform3d(f, m.dims);  // squared voxel units
  for (float& x : f) x = std::isfinite(x) ? float(std::sqrt(double(x)) * voxel) : kInf;
  m.distance = std::move(f);
  m.stats.dims = m.dims;
  m.stats.voxel_m = voxel;
}

EnvironmentDistanceField::~EnvironmentDistanceField() = default;
EnvironmentDistanceField::EnvironmentDistanceField(EnvironmentDistanceField&&) noexcept = default;
EnvironmentDistanceField& EnvironmentDistanceField::operator=(EnvironmentDistanceField&&) noexcept = default;

bool EnvironmentDistanceField::empty() const { return impl_->points.empty(); }
double EnvironmentDistanceField::voxel() const { return impl_->voxel; }
double EnvironmentDistanceField::truncation() const { return impl_->truncation; }
double EnvironmentDistanceField::maxError() const { return std::sqrt(3.0) * impl_->voxel; }
const DistanceFieldStats& EnvironmentDistanceField::stats() const { return impl_->stats; }
const std::vector<Eigen::Vector3f>& EnvironmentDistanceField::points() const { return impl_->points; }

double EnvironmentDistanceField::approximate(const Eigen::Vector3d& q) const {
  const Impl& m = *impl_;
  if (m.distance.empty()) return std::numeric_limits<double>::infinity();
  // Points beyond the grid box are not in the grid; each is at least as far as the box's boundary.
  // Outside the box nothing bounds them, so the answer is the k-d tree's; inside, it is asked only
  // where the boundary is nearer than the grid's value.
  Eigen::Vector3i c;
  double to_boundary = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double u = (q[a] - m.origin[a]) / m.voxel;
    if (!(u >= 0.0 && u <= double(m.dims[a]))) {
      const EnvironmentPoint n = nearest(q);
      return n.found ? n.distance : std::numeric_limits<double>::infinity();
    }
    to_boundary = std::min({to_boundary, u * m.voxel, (double(m.dims[a]) - u) * m.voxel});
    c[a] = std::min(int(std::floor(u)), m.dims[a] - 1);
  }
  const double value = m.distance[m.at(c.x(), c.y(), c.z())];
  if (m.stats.grid_points == m.points.size() || value <= to_boundary) return value;
  // A left-out point could be nearer than the grid says. Beyond the truncation (in the region)
  // the boundary itself is the answer the contract asks for; nearer the boundary only the k-d tree
  // can tell.
  if (to_boundary >= m.truncation) return to_boundary;
  const EnvironmentPoint n = nearest(q, value);
  return n.found ? std::min(value, n.distance) : value;
}

EnvironmentPoint EnvironmentDistanceField::nearest(const Eigen::Vector3d& q, double max_distance) const {
  EnvironmentPoint out;
  const Impl& m = *impl_;
  if (!m.tree || !q.allFinite()) return out;
  const float max_d2 = std::isfinite(max_distance) ? float(max_distance * max_distance) : std::numeric_limits<float>::max();
  BestOne best(max_d2);
  const float query[3] = {float(q.x()), float(q.y()), float(q.z())};
  m.tree->findNeighbors(best, query, nanoflann::SearchParams());
  if (!best.found()) return out;
  out.found = true;
  out.index = best.index();
  out.point = m.points[best.index()].cast<double>();
  out.distance = (out.point - q).norm();
  return out;
}

void EnvironmentDistanceField::pointsWithin(const Eigen::Vector3d& q, double radius,
                                            std::vector<std::uint32_t>& out) const {
  const Impl& m = *impl_;
  if (!m.tree || !(radius >= 0.0)) return;
  const float query[3] = {float(q.x()), float(q.y()), float(q.z())};
  std::vector<std::pair<std::uint32_t, float>> hits;
  nanoflann::SearchParams sp;
  sp.sorted = false;
  // float rounding of the query and the points: widen a little, callers re-measure in double.
  const float r = float(radius) + 1e-5f;
  m.tree->radiusSearch(query, r * r, hits, sp);
  for (const auto& h : hits) out.push_back(h.first);
}

}  // namespace twin
