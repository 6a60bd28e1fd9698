#include "collision/mesh_point_distance.h"

#include <cmath>

#include "twin/core/closest_point.h"

namespace twin {

MeshPointDistance::MeshPointDistance(const Mesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  a_.reserve(n);
  b_.reserve(n);
  c_.reserve(n);
  centre_.reserve(n);
  sphere_.reserve(n);
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[std::size_t(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[std::size_t(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[std::size_t(t[2])];
    const Eigen::Vector3d m = (a + b + c) / 3.0;
    a_.push_back(a);
    b_.push_back(b);
    c_.push_back(c);
    centre_.push_back(m);
    sphere_.push_back(std::max({(a - m).norm(), (b - m).norm(), (c - m).norm()}));
  }
  for (const auto& v : mesh.vertices) radius_ = std::max(radius_, v.norm());
}

MeshPointHit MeshPointDistance::closest(const Eigen::Vector3d& p, double upper_bound) const {
  MeshPointHit best;
  best.distance = upper_bound;
  double best2 = std::isfinite(upper_bound) ? upper_bound * upper_bound : std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < a_.size(); ++i) {
    const double lb = (p - centre_[i]).norm() - sphere_[i];
    if (lb > 0.0 && lb * lb >= best2) continue;
    const Eigen::Vector3d q = closestPointOnTriangle(p, a_[i], b_[i], c_[i]);
    const double d2 = (q - p).squaredNorm();
    if (d2 < best2 || best.triangle < 0) {
      if (d2 > best2) continue;
      best2 = d2;
      best.point = q;
      best.triangle = int(i);
    }
  }
  if (best.triangle >= 0) best.distance = std::sqrt(best2);
  return best;
}

double MeshPointDistance::windingNumber(const Eigen::Vector3d& p) const {
  // Solid angle of each triangle seen from p (Van Oosterom & Strackee 1983), summed over 4 pi.
  double total = 0.0;
  for (std::size_t i = 0; i < a_.size(); ++i) {
    const Eigen::Vector3d a = a_[i] - p, b = b_[i] - p, c = c_[i] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double det = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2.0 * std::atan2(det, den);
  }
  return total / (4.0 * M_PI);
}

}  // namespace twin
