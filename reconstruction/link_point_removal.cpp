#include "reconstruction/link_point_removal.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>

#include "reconstruction/link_surface_distance.h"
#include "reconstruction/link_surface_samples.h"
#include "twin/core/error.h"
#include "twin/core/kinematics.h"

namespace twin {

PosedLinkSurfaces poseLinkSurfaces(const RobotModel& robot,
                                   const std::vector<Eigen::Isometry3d>& T_world_links) {
  if (T_world_links.size() != robot.links.size())
    throw InternalError("poseLinkSurfaces: one pose per link expected");
  PosedLinkSurfaces out;
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    const Mesh& mesh = linkSurfaceMesh(robot, l);
    const auto offset = int(out.vertices.size());
    for (const Eigen::Vector3d& v : mesh.vertices) out.vertices.push_back(T_world_links[l] * v);
    for (const Eigen::Vector3i& t : mesh.triangles) {
      out.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
      out.triangle_link.push_back(std::int32_t(l));
    }
  }
  return out;
}

LinkPointRemovalResult removeLinkPoints(const PointCloud& cloud, const PosedLinkSurfaces& surfaces,
                                        const LinkPointRemovalParams& params) {
  if (!(params.link_distance_m > 0.0) || !(params.max_distance_m >= params.link_distance_m))
    throw InternalError("removeLinkPoints: need 0 < link_distance_m <= max_distance_m");
  const auto start = std::chrono::steady_clock::now();
  const TriangleDistanceTree tree(surfaces.vertices, surfaces.triangles, surfaces.triangle_link);

  LinkPointRemovalResult r;
  const std::size_t n = cloud.size();
  r.is_link_point.assign(n, 0);
  r.distance_m.assign(n, std::numeric_limits<float>::infinity());
  r.nearest_link.assign(n, -1);
  r.triangles = tree.triangleCount();
  // Each point is independent and written to its own slot: the same result with any thread count.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        const SurfaceNearest s =
                            tree.nearest(cloud.positions[i].cast<double>(), params.max_distance_m);
                        if (s.triangle < 0) continue;
                        r.distance_m[i] = float(s.distance);
                        r.nearest_link[i] = s.tag;
                        r.is_link_point[i] = s.distance <= params.link_distance_m ? 1 : 0;
                      }
                    });
  for (std::uint8_t f : r.is_link_point) r.link_points += f;
  r.candidate_points = n - r.link_points;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

LinkPointRemovalResult removeLinkPoints(const PointCloud& cloud, const RobotModel& robot,
                                        const Eigen::Isometry3d& T_world_base,
                                        const Eigen::VectorXd& q,
                                        const LinkPointRemovalParams& params) {
  if (q.size() != robot.dof()) throw InternalError("removeLinkPoints: q.size() != robot.dof()");
  const auto start = std::chrono::steady_clock::now();
  LinkPointRemovalResult r = removeLinkPoints(
      cloud, poseLinkSurfaces(robot, forwardKinematics(robot, T_world_base, q)), params);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

PointCloud candidatePoints(const PointCloud& cloud, const LinkPointRemovalResult& result) {
  if (result.is_link_point.size() != cloud.size())
    throw InternalError("candidatePoints: result does not belong to this cloud");
  std::vector<std::size_t> keep;
  keep.reserve(result.candidate_points);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (!result.is_link_point[i]) keep.push_back(i);
  return cloud.select(keep);
}

}  // namespace twin
