#include "sim/board_cables.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sim/harness_geometry.h"
#include "twin/core/mesh_primitives.h"

namespace twin::sim {
namespace {

struct NearestOnPolyline {
  double distance = std::numeric_limits<double>::infinity();  // horizontal (x, y)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();            // 3-D point on the polyline
  Eigen::Vector2d tangent = Eigen::Vector2d::UnitX();         // horizontal unit tangent there
};

NearestOnPolyline nearestHorizontally(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& line) {
  NearestOnPolyline best;
  const Eigen::Vector2d q = p.head<2>();
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Eigen::Vector2d a = line[i].head<2>(), b = line[i + 1].head<2>();
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d = (a + t * ab - q).norm();
    if (d < best.distance) {
      best.distance = d;
      best.point = line[i] + t * (line[i + 1] - line[i]);
      if (len2 > 0) best.tangent = ab / std::sqrt(len2);
    }
  }
  return best;
}

Eigen::Vector2d horizontalTangent(const std::vector<Eigen::Vector3d>& path, std::size_t i) {
  const std::size_t a = i > 0 ? i - 1 : 0, b = std::min(i + 1, path.size() - 1);
  const Eigen::Vector2d d = (path[b] - path[a]).head<2>();
  return d.norm() > 0 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d::UnitX();
}

// Raises `path` over every earlier cable it crosses: flat over the contact (long enough for the
// crossing angle), raised-cosine ramps of `ramp` either side, the larger lift where two overlap.
void liftOverCrossings(std::vector<Eigen::Vector3d>& path, double radius, const std::vector<BoardCable>& below,
                       const BoardCableParams& params, const std::string& name, int& crossings) {
  std::vector<double> s(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) s[i] = s[i - 1] + (path[i] - path[i - 1]).head<2>().norm();
  std::vector<double> lift(path.size(), 0.0);
  for (const BoardCable& other : below) {
    const double contact = radius + other.radius_m;
    std::vector<NearestOnPolyline> near(path.size());
    for (std::size_t i = 0; i < path.size(); ++i) near[i] = nearestHorizontally(path[i], other.centerline);
    // One crossing per run of samples closer than the contact distance; its centre is the closest.
    for (std::size_t i = 0; i < path.size();) {
      if (near[i].distance >= contact) {
        ++i;
        continue;
      }
      std::size_t best = i;
      for (; i < path.size() && near[i].distance < contact; ++i) {
        if (near[i].distance < near[best].distance) best = i;
      }
      const double sin_angle = std::abs(horizontalTangent(path, best).x() * near[best].tangent.y() -
                                        horizontalTangent(path, best).y() * near[best].tangent.x());
      if (sin_angle < 0.2) {
        throw std::invalid_argument("cable " + name + " runs along cable " + other.name +
                                    " instead of crossing it (crossing angle below 11.5 deg)");
      }
      const double top = near[best].point.z() + contact + params.crossing_gap_m;
      const double rise = top - path[best].z();
      if (rise <= 0) continue;
      ++crossings;
      const double flat = contact / sin_angle;
      for (std::size_t k = 0; k < path.size(); ++k) {
        const double u = std::abs(s[k] - s[best]);
        double g = 0.0;
        if (u <= flat) {
          g = 1.0;
        } else if (u < flat + params.crossing_ramp_m) {
          g = 0.5 * (1.0 + std::cos(M_PI * (u - flat) / params.crossing_ramp_m));
        }
        lift[k] = std::max(lift[k], rise * g);
      }
    }
  }
  for (std::size_t i = 0; i < path.size(); ++i) path[i].z() += lift[i];
}

Mesh connectorBox(const Eigen::Vector3d& face, const Eigen::Vector2d& outward, const Eigen::Vector3d& size,
                  double board_z) {
  const double yaw = std::atan2(outward.y(), outward.x());
  const Eigen::Vector3d centre(face.x() + outward.x() * size.x() / 2, face.y() + outward.y() * size.x() / 2,
                               board_z + size.z() / 2);
  return makeBox(size).transformed(Eigen::Translation3d(centre) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

}  // namespace

std::vector<BoardCable> layBoardCables(const std::vector<BoardCableSpec>& specs, const BoardCableParams& params) {
  std::vector<BoardCable> cables;
  for (const BoardCableSpec& spec : specs) {
    if (spec.route.size() < 2) throw std::invalid_argument("cable " + spec.name + ": fewer than 2 waypoints");
    std::vector<Eigen::Vector3d> waypoints;
    for (const Eigen::Vector2d& w : spec.route) waypoints.emplace_back(w.x(), w.y(), spec.board_z + spec.radius_m);
    std::vector<Eigen::Vector3d> path = smoothRoute(waypoints, params.sample_spacing_m);
    BoardCable cable;
    cable.name = spec.name;
    cable.color = spec.material.color;
    cable.radius_m = spec.radius_m;
    liftOverCrossings(path, spec.radius_m, cables, params, spec.name, cable.crossings_over);
    cable.centerline = resampleByLength(path, params.sample_spacing_m);
    cable.length_m = polylineLength(cable.centerline);

    // The tube reaches 1 mm into each connector so that no cap shows at the connector face.
    const Eigen::Vector2d out_start = -horizontalTangent(cable.centerline, 0);
    const Eigen::Vector2d out_end = horizontalTangent(cable.centerline, cable.centerline.size() - 1);
    const bool connectors = spec.connector_size.x() > 0;
    std::vector<Eigen::Vector3d> tube = cable.centerline;
    if (connectors) {
      const Eigen::Vector3d a = tube.front(), b = tube.back();
      tube.insert(tube.begin(), a + 0.001 * Eigen::Vector3d(out_start.x(), out_start.y(), 0));
      tube.push_back(b + 0.001 * Eigen::Vector3d(out_end.x(), out_end.y(), 0));
      cable.connectors = connectorBox(a, out_start, spec.connector_size, spec.board_z);
      cable.connectors.append(connectorBox(b, out_end, spec.connector_size, spec.board_z));
    }
    TubeSweepParams sweep;
    sweep.segments = params.tube_segments;
    cable.mesh = sweepTube(tube, std::vector<double>(tube.size(), spec.radius_m), sweep);
    cables.push_back(std::move(cable));
  }
  return cables;
}

std::vector<ScanSurface> boardCableSurfaces(const std::vector<BoardCable>& cables,
                                            const std::vector<BoardCableSpec>& specs) {
  std::vector<ScanSurface> out;
  for (std::size_t k = 0; k < cables.size(); ++k) {
    out.push_back({cables[k].mesh, PointLabel::kStaticHarness, std::int32_t(k), specs[k].material});
    if (!cables[k].connectors.empty()) {
      out.push_back({cables[k].connectors, PointLabel::kEnvironment, std::int32_t(1000 + k),
                     ScanMaterial{specs[k].connector_color, 0.4}});
    }
  }
  return out;
}

}  // namespace twin::sim
