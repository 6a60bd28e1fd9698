#include "reconstruction/generalized_cylinder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "twin/core/mesh_primitives.h"

namespace twin {

namespace {

// The ring plane normals sweepTube uses: the segment direction at the ends, the bisector inside.
std::vector<Eigen::Vector3d> ringNormals(const std::vector<Eigen::Vector3d>& path) {
  const std::size_t n = path.size();
  std::vector<Eigen::Vector3d> t(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (i == 0) {
      t[i] = (path[1] - path[0]).normalized();
    } else if (i + 1 == n) {
      t[i] = (path[i] - path[i - 1]).normalized();
    } else {
      const Eigen::Vector3d b = (path[i] - path[i - 1]).normalized() + (path[i + 1] - path[i]).normalized();
      t[i] = b.norm() > 1e-12 ? b.normalized() : (path[i + 1] - path[i]).normalized();
    }
  }
  return t;
}

// Where the planes of rings i and i+1 meet, measured from the chord's midpoint: the discrete
// curvature radius of the pair (infinite for parallel planes).
double planesMeetAt(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& ta,
                    const Eigen::Vector3d& tb) {
  const double c = std::clamp(ta.dot(tb), -1.0, 1.0);
  const double angle = std::acos(c);
  if (angle < 1e-9) return 1e300;
  return 0.5 * (b - a).norm() / std::tan(0.5 * angle);
}

}  // namespace

int ringSegments(double radius_m, double max_curvature, const GeneralizedCylinderParams& params) {
  // Sagitta r (1 - cos(pi / n)) <= tol, with the outer wall of a bend stretched by 1 + r kappa.
  const double r = radius_m * (1.0 + std::min(1.0, radius_m * std::max(0.0, max_curvature)));
  const double ratio = std::clamp(1.0 - params.max_sagitta_m / std::max(r, 1e-9), -1.0, 1.0);
  const double n = M_PI / std::max(std::acos(ratio), 1e-9);
  return std::clamp(int(std::ceil(n)), params.min_segments, params.max_segments);
}

GeneralizedCylinder sweepGeneralizedCylinder(const std::vector<Eigen::Vector3d>& centerline,
                                             const std::vector<double>& radii,
                                             const GeneralizedCylinderParams& params) {
  if (centerline.size() != radii.size()) throw std::invalid_argument("sweepGeneralizedCylinder: sizes differ");
  GeneralizedCylinder out;
  for (std::size_t i = 0; i < centerline.size(); ++i) {
    if (!(radii[i] > 0.0) || !centerline[i].allFinite()) {
      throw std::invalid_argument("sweepGeneralizedCylinder: radius <= 0 or non-finite point");
    }
    if (!out.path.empty() && (centerline[i] - out.path.back()).norm() < 1e-9) continue;
    out.path.push_back(centerline[i]);
    out.radii.push_back(radii[i]);
  }
  if (out.path.size() < 2) throw std::invalid_argument("sweepGeneralizedCylinder: fewer than 2 distinct points");
  // Merge inner samples whose rings would cross a neighbour's inside the tube.
  for (int guard = 0; guard < 100000 && out.path.size() > 2; ++guard) {
    const std::vector<Eigen::Vector3d> t = ringNormals(out.path);
    std::size_t worst = 0;
    double worst_ratio = 1e300;
    for (std::size_t i = 0; i + 1 < out.path.size(); ++i) {
      const double meet = planesMeetAt(out.path[i], out.path[i + 1], t[i], t[i + 1]);
      const double ratio = meet / (params.clearance_factor * std::max(out.radii[i], out.radii[i + 1]));
      if (ratio < worst_ratio) {
        worst_ratio = ratio;
        worst = i;
      }
    }
    if (worst_ratio >= 1.0) break;
    // Remove the inner sample of the pair (the one that is not an end) with the smaller radius.
    std::size_t drop = worst == 0 ? 1 : (worst + 1 == out.path.size() - 1 ? worst : worst + 1);
    if (drop == 0 || drop + 1 >= out.path.size()) break;
    // Merging only helps while the remaining chord is still short compared to the bend: stop when
    // the neighbours of the dropped sample are far apart already (a genuinely tight bend).
    if ((out.path[drop + 1] - out.path[drop - 1]).norm() > 4.0 * out.radii[drop]) break;
    out.path.erase(out.path.begin() + std::ptrdiff_t(drop));
    out.radii.erase(out.radii.begin() + std::ptrdiff_t(drop));
    ++out.merged;
  }
  // Cap radii where the rings still meet inside the tube.
  double max_curvature = 0.0;
  {
    const std::vector<Eigen::Vector3d> t = ringNormals(out.path);
    for (std::size_t i = 0; i + 1 < out.path.size(); ++i) {
      const double meet = planesMeetAt(out.path[i], out.path[i + 1], t[i], t[i + 1]);
      max_curvature = std::max(max_curvature, 1.0 / meet);
      const double cap = meet / params.clearance_factor;
      for (std::size_t k : {i, i + 1}) {
        if (out.radii[k] > cap) {
          out.radii[k] = std::max(cap, 1e-4);
          ++out.capped;
        }
      }
    }
  }
  double r_max = 0.0;
  for (double r : out.radii) r_max = std::max(r_max, r);
  out.segments = ringSegments(r_max, max_curvature, params);
  TubeSweepParams sweep;
  sweep.segments = out.segments;
  sweep.cap_start = true;
  sweep.cap_end = true;
  out.mesh = sweepTube(out.path, out.radii, sweep);
  return out;
}

}  // namespace twin
