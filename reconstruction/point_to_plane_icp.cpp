#include "reconstruction/point_to_plane_icp.h"

#include <chrono>
#include <stdexcept>

#include "reconstruction/internal/icp_iterations.h"
#include "reconstruction/neighbour_search.h"
#include "reconstruction/registration_cloud.h"

namespace twin {

RegistrationResult pointToPlaneIcp(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& initial,
                                   const PointToPlaneIcpParams& params) {
  if (params.scales.empty()) throw std::invalid_argument("pointToPlaneIcp: no scale");
  const auto t0 = std::chrono::steady_clock::now();
  RegistrationResult result;
  result.T_target_source = initial;
  for (const RegistrationScale& scale : params.scales) {
    if (!(scale.voxel_m > 0 && scale.max_correspondence_m > 0)) {
      throw std::invalid_argument("pointToPlaneIcp: a scale with a non-positive voxel or distance");
    }
    const RegistrationCloudParams prep{scale.voxel_m, 2.0 * scale.voxel_m, params.normal_neighbours, true, false};
    const RegistrationCloud src =
        prepareRegistrationCloud(source.positions, {}, {scale.voxel_m, 0.0, params.normal_neighbours, false, false});
    const RegistrationCloud tgt = prepareRegistrationCloud(target.positions, {}, prep);
    std::vector<Eigen::Vector3f> tgt_points(tgt.points.size());
    for (std::size_t i = 0; i < tgt.points.size(); ++i) tgt_points[i] = tgt.points[i].cast<float>();
    const NeighbourSearch search(std::move(tgt_points));
    auto linearize = [&](std::size_t, std::size_t j, const Eigen::Vector3d& q) {
      internal::IcpTerms t;
      const Eigen::Vector3d& n = tgt.normals[j];
      t.raw_geometric = t.r_geometric = (q - tgt.points[j]).dot(n);
      t.J_geometric << q.cross(n), n;
      return t;
    };
    result.scales.push_back(
        internal::runIcpScale(src, search, result.T_target_source, scale, params.convergence, linearize));
    result.iterations += result.scales.back().iterations;
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace twin
