// The scanned environment (millions of points labelled environment) as a voxel grid holding the
// exact Euclidean distance transform of its occupied voxels (Felzenszwalb & Huttenlocher, "Distance
// Transforms of Sampled Functions", Theory of Computing 8, 2012: the lower envelope of parabolas,
// one pass per axis, linear in the voxel count), plus a k-d tree (nanoflann) over the points for the
// exact nearest-point queries near the safety margin. A clearance query against the environment
// then costs lookups; only the few closest candidates are measured exactly.
//
// Accuracy of approximate(): the value of the voxel holding q is the distance from that voxel's
// centre to the nearest occupied voxel's centre; each centre is within half a voxel diagonal of the
// point it stands for, so |approximate(q) - exact(q)| <= sqrt(3) * voxel (one voxel diagonal) for
// q inside region() and exact(q) below truncation(). Above the truncation the field answers
// truncation() or more.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

namespace twin {

struct DistanceFieldParams {
  double voxel_m = 0.02;
  // The grid spans region (default: the points' bounds) padded by this; distances are exact within
  // one voxel diagonal up to it and saturate beyond.
  double truncation_m = 0.5;
  // The voxel grows (never the memory) when region + padding would need more voxels than this.
  std::size_t max_voxels = 24'000'000;
  // Where queries will be made (the robot's workspace). The grid spans all of it, padded by
  // truncation_m, even where it holds no point; points farther than truncation_m outside it are
  // left out of the grid (the k-d tree keeps every point).
  std::optional<Eigen::AlignedBox3d> region;
};

struct EnvironmentPoint {
  bool found = false;
  std::uint32_t index = 0;
  double distance = 0.0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

struct DistanceFieldStats {
  std::size_t points = 0;
  std::size_t grid_points = 0;  // points rasterised into the grid
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();
  double voxel_m = 0.0;
  std::size_t occupied_voxels = 0;
};

class EnvironmentDistanceField {
 public:
  explicit EnvironmentDistanceField(std::vector<Eigen::Vector3f> points,
                                    const DistanceFieldParams& params = {});
  ~EnvironmentDistanceField();
  EnvironmentDistanceField(EnvironmentDistanceField&&) noexcept;
  EnvironmentDistanceField& operator=(EnvironmentDistanceField&&) noexcept;

  bool empty() const;
  double voxel() const;
  double truncation() const;
  // The bound on |approximate - exact| (sqrt(3) * voxel).
  double maxError() const;
  const DistanceFieldStats& stats() const;
  const std::vector<Eigen::Vector3f>& points() const;

  // Distance from q to the nearest point through the grid (see the accuracy note above). Where
  // points were left out beyond the grid box and the box's boundary is nearer than the grid's
  // value, and outside the grid box, the k-d tree has the last word (exact). Infinity for an empty
  // environment. So approximate(q) - maxError() is a lower bound of the exact distance anywhere.
  double approximate(const Eigen::Vector3d& q) const;
  // The exact nearest point (k-d tree); found == false for an empty environment or when nothing is
  // nearer than max_distance.
  EnvironmentPoint nearest(const Eigen::Vector3d& q,
                           double max_distance = std::numeric_limits<double>::infinity()) const;
  // Indices of every point within radius of q (unsorted, appended to out).
  void pointsWithin(const Eigen::Vector3d& q, double radius, std::vector<std::uint32_t>& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-dimensional squared Euclidean distance transform of f (Felzenszwalb & Huttenlocher,
// algorithm DT(f)): d[q] = min_p (q - p)^2 + f[p]. Exposed for tests. `v` and `z` are scratch of
// size n and n + 1.
void squaredDistanceTransform1d(const float* f, float* d, int n, int* v, float* z);

// The separable 3-D transform: f (x fastest, dims.x() * dims.y() * dims.z() values; 0 at the
// sites, infinity elsewhere) becomes each voxel's squared distance to the nearest site in voxel
// units, one axis after the other (DT(f) along x, then y, then z).
void squaredDistanceTransform3d(std::vector<float>& f, const Eigen::Vector3i& dims);

}  // namespace twin
