#include "reconstruction/colored_icp.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "reconstruction/internal/icp_iterations.h"
#include "reconstruction/neighbour_search.h"
#include "reconstruction/registration_cloud.h"

namespace twin {

RegistrationResult coloredIcp(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& initial,
                              const ColoredIcpParams& params) {
  if (!source.hasColors() || !target.hasColors()) throw std::invalid_argument("coloredIcp: both clouds need colours");
  if (params.scales.empty()) throw std::invalid_argument("coloredIcp: no scale");
  if (!(params.lambda_geometric >= 0 && params.lambda_geometric <= 1)) {
    throw std::invalid_argument("coloredIcp: lambda outside [0, 1]");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const double wg = std::sqrt(params.lambda_geometric), wc = std::sqrt(1.0 - params.lambda_geometric);
  RegistrationResult result;
  result.T_target_source = initial;
  for (const RegistrationScale& scale : params.scales) {
    if (!(scale.voxel_m > 0 && scale.max_correspondence_m > 0)) {
      throw std::invalid_argument("coloredIcp: a scale with a non-positive voxel or distance");
    }
    // Normals and colour gradients from the neighbours within 2 voxels (the tutorial's radius).
    const RegistrationCloud src =
        prepareRegistrationCloud(source.positions, source.colors, {scale.voxel_m, 0.0, params.neighbours, false, false});
    const RegistrationCloud tgt =
        prepareRegistrationCloud(target.positions, target.colors, {scale.voxel_m, 2.0 * scale.voxel_m, params.neighbours, true, true});
    std::vector<Eigen::Vector3f> tgt_points(tgt.points.size());
    for (std::size_t i = 0; i < tgt.points.size(); ++i) tgt_points[i] = tgt.points[i].cast<float>();
    const NeighbourSearch search(std::move(tgt_points));
    const double tangent2 = std::pow(params.max_tangent_offset_voxels * scale.voxel_m, 2);
    auto linearize = [&](std::size_t i, std::size_t j, const Eigen::Vector3d& q) {
      internal::IcpTerms t;
      if (src.intensity[i] < tgt.intensity_low[j] - params.color_gate ||
          src.intensity[i] > tgt.intensity_high[j] + params.color_gate) {
        t.valid = false;
        return t;
      }
      const Eigen::Vector3d& p = tgt.points[j];
      const Eigen::Vector3d& n = tgt.normals[j];
      // Geometric term: point-to-plane.
      const double rg = (q - p).dot(n);
      if ((q - p - rg * n).squaredNorm() > tangent2) {
        t.valid = false;
        return t;
      }
      t.raw_geometric = rg;
      t.r_geometric = wg * rg;
      t.J_geometric << q.cross(n), n;
      t.J_geometric *= wg;
      if (tgt.surface_variation[j] > params.max_color_surface_variation ||
          tgt.edge_offset[j] > params.max_color_edge_offset) {
        return t;
      }
      // Colour term: the target's intensity continued to q's projection onto its tangent plane,
      // against q's own intensity. d/dq of d . (q - ((q - p) . n) n - p) is (I - n n^T) d.
      const Eigen::Vector3d& d = tgt.gradient[j];
      const Eigen::Vector3d q_on_plane = q - rg * n;
      const double rc = tgt.intensity[j] + d.dot(q_on_plane - p) - src.intensity[i];
      const Eigen::Vector3d dm = d - d.dot(n) * n;
      t.has_color = true;
      t.raw_color = rc;
      t.r_color = wc * rc;
      t.J_color << q.cross(dm), dm;
      t.J_color *= wc;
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
