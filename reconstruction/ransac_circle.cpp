#include "reconstruction/ransac_circle.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

namespace twin {

namespace {

// The circle through three points; false when they are (nearly) collinear.
bool circumcircle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                  Eigen::Vector2d& centre, double& radius) {
  const Eigen::Vector2d ab = b - a, ac = c - a;
  const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
  const double scale = ab.squaredNorm() * ac.squaredNorm();
  if (!(std::abs(d) > 1e-9 * std::sqrt(scale))) return false;
  const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm();
  const Eigen::Vector2d offset((ac.y() * ab2 - ab.y() * ac2) / d, (ab.x() * ac2 - ac.x() * ab2) / d);
  centre = a + offset;
  radius = offset.norm();
  return std::isfinite(radius);
}

double coveredArcDeg(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& centre) {
  if (points.size() < 2) return 0.0;
  std::vector<double> angles;
  angles.reserve(points.size());
  for (const auto& p : points) angles.push_back(std::atan2(p.y() - centre.y(), p.x() - centre.x()));
  std::sort(angles.begin(), angles.end());
  double widest = angles.front() + 2.0 * M_PI - angles.back();
  for (std::size_t i = 1; i < angles.size(); ++i) widest = std::max(widest, angles[i] - angles[i - 1]);
  return (2.0 * M_PI - widest) * 180.0 / M_PI;
}

}  // namespace

bool fitCircleLeastSquares(const std::vector<Eigen::Vector2d>& points, Eigen::Vector2d& centre, double& radius,
                           int iterations) {
  if (points.size() < 3) return false;
  Eigen::Vector3d x(centre.x(), centre.y(), radius);
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
    for (const auto& p : points) {
      const Eigen::Vector2d d = p - x.head<2>();
      const double n = d.norm();
      if (!(n > 1e-12)) continue;
      // r_i = |p - c| - R; dr/dc = -(p - c)/|p - c|, dr/dR = -1.
      const Eigen::Vector3d J(-d.x() / n, -d.y() / n, -1.0);
      const double r = n - x.z();
      JtJ.noalias() += J * J.transpose();
      Jtr += J * r;
    }
    const Eigen::Vector3d delta = JtJ.ldlt().solve(-Jtr);
    if (!delta.allFinite()) return false;
    x += delta;
    if (delta.norm() < 1e-10) break;
  }
  if (!x.allFinite() || !(x.z() > 0.0)) return false;
  centre = x.head<2>();
  radius = x.z();
  return true;
}

RansacCircle fitCircleRansac(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& plane_point,
                             const Eigen::Vector3d& plane_normal, const RansacCircleParams& params,
                             const std::vector<double>& chord_terms) {
  RansacCircle out;
  const std::size_t n = points.size();
  if (n < std::max<std::size_t>(params.min_points, 3)) return out;
  // An orthonormal basis of the plane.
  const Eigen::Vector3d normal = plane_normal.normalized();
  const Eigen::Vector3d seed_axis =
      std::abs(normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = normal.cross(seed_axis).normalized();
  const Eigen::Vector3d v = normal.cross(u);
  std::vector<Eigen::Vector2d> p2(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = points[i] - plane_point;
    p2[i] = Eigen::Vector2d(d.dot(u), d.dot(v));
  }
  std::mt19937_64 rng(params.seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::size_t best_inliers = 0;
  double best_cost = 0.0;
  Eigen::Vector2d best_centre = Eigen::Vector2d::Zero();
  double best_radius = 0.0;
  const double threshold = params.inlier_threshold_m;
  for (int it = 0; it < params.iterations; ++it) {
    const std::size_t a = pick(rng), b = pick(rng), c = pick(rng);
    if (a == b || b == c || a == c) continue;
    Eigen::Vector2d centre;
    double radius = 0.0;
    if (!circumcircle(p2[a], p2[b], p2[c], centre, radius)) continue;
    if (radius < params.min_radius_m || radius > params.max_radius_m) continue;
    std::size_t count = 0;
    double cost = 0.0;
    for (const auto& p : p2) {
      const double r = std::abs((p - centre).norm() - radius);
      if (r < threshold) {
        ++count;
        cost += r * r;
      }
    }
    if (count > best_inliers || (count == best_inliers && cost < best_cost)) {
      best_inliers = count;
      best_cost = cost;
      best_centre = centre;
      best_radius = radius;
    }
  }
  if (best_inliers < params.min_points) return out;
  // Refine on the inliers, then once more on the inliers of the refined circle.
  Eigen::Vector2d centre = best_centre;
  double radius = best_radius;
  std::vector<Eigen::Vector2d> inliers;
  std::vector<std::size_t> inlier_index;
  for (int pass = 0; pass < 2; ++pass) {
    inliers.clear();
    inlier_index.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (std::abs((p2[i] - centre).norm() - radius) < threshold) {
        inliers.push_back(p2[i]);
        inlier_index.push_back(i);
      }
    }
    if (inliers.size() < params.min_points) return out;
    Eigen::Vector2d c = centre;
    double r = radius;
    if (!fitCircleLeastSquares(inliers, c, r)) return out;
    centre = c;
    radius = r;
  }
  if (radius < params.min_radius_m || radius > params.max_radius_m) return out;
  std::vector<double> distances;
  distances.reserve(inliers.size());
  double sq = 0.0;
  for (const auto& p : inliers) {
    const double d = (p - centre).norm();
    distances.push_back(d);
    sq += (d - radius) * (d - radius);
  }
  out.arc_deg = coveredArcDeg(inliers, centre);
  if (out.arc_deg < params.min_arc_deg) return out;
  std::sort(distances.begin(), distances.end());
  out.inliers = inliers.size();
  out.fit_radius_m = radius;
  out.farthest_m = distances.back();
  out.residual_rms_m = std::sqrt(sq / double(inliers.size()));
  out.centre = plane_point + centre.x() * u + centre.y() * v;
  if (chord_terms.size() == n) {
    double sum = 0.0;
    for (std::size_t i : inlier_index) sum += chord_terms[i];
    out.chord_correction_m = sum / (2.0 * radius * double(inlier_index.size()));
  }
  out.fit_radius_m += out.chord_correction_m;
  out.farthest_m += out.chord_correction_m;
  switch (params.estimator) {
    case SectionRadiusEstimator::kFit:
      out.radius_m = out.fit_radius_m;
      break;
    case SectionRadiusEstimator::kFarthest:
      out.radius_m = out.farthest_m;
      break;
    case SectionRadiusEstimator::kQuantile: {
      const double q = std::clamp(params.quantile, 0.0, 1.0) * double(distances.size() - 1);
      const std::size_t lo = std::size_t(std::floor(q));
      const std::size_t hi = std::min(lo + 1, distances.size() - 1);
      out.radius_m = distances[lo] + (q - double(lo)) * (distances[hi] - distances[lo]) + out.chord_correction_m;
      break;
    }
  }
  out.ok = true;
  return out;
}

}  // namespace twin
