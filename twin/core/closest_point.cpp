#include "twin/core/closest_point.h"

#include <limits>

namespace twin {

Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return a;  // degenerate triangle
  const double v = vb / denom, w = vc / denom;
  return a + ab * v + ac * w;
}

MeshClosestPoint closestPointOnMesh(const Eigen::Vector3d& p, const Mesh& mesh) {
  MeshClosestPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d& a = mesh.vertices[std::size_t(tri.x())];
    const Eigen::Vector3d& b = mesh.vertices[std::size_t(tri.y())];
    const Eigen::Vector3d& c = mesh.vertices[std::size_t(tri.z())];
    const Eigen::Vector3d q = closestPointOnTriangle(p, a, b, c);
    const double d = (q - p).squaredNorm();
    if (d < best.distance) {
      best.distance = d;
      best.point = q;
      best.triangle = int(t);
    }
  }
  if (best.triangle < 0) {
    best.distance = 0;
    return best;
  }
  best.distance = std::sqrt(best.distance);
  const auto& tri = mesh.triangles[std::size_t(best.triangle)];
  const Eigen::Vector3d n = (mesh.vertices[std::size_t(tri.y())] - mesh.vertices[std::size_t(tri.x())])
                                .cross(mesh.vertices[std::size_t(tri.z())] - mesh.vertices[std::size_t(tri.x())]);
  best.normal = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
  return best;
}

}  // namespace twin
