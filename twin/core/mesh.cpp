#include "twin/core/mesh.h"

#include <utility>

namespace twin {

Eigen::AlignedBox3d Mesh::bounds() const {
  Eigen::AlignedBox3d box;  // empty until extended
  for (const Eigen::Vector3d& v : vertices) box.extend(v);
  return box;
}

double Mesh::area() const {
  double sum = 0.0;
  for (const Eigen::Vector3i& t : triangles) {
    const Eigen::Vector3d& a = vertices[t[0]];
    sum += 0.5 * (vertices[t[1]] - a).cross(vertices[t[2]] - a).norm();
  }
  return sum;
}

double Mesh::signedVolume() const {
  // Divergence theorem: V = 1/6 sum a . (b x c) over outward CCW triangles. Summing about the
  // bounding-box centre instead of the origin keeps the round-off small for meshes far from it.
  const Eigen::Vector3d c =
      vertices.empty() ? Eigen::Vector3d(Eigen::Vector3d::Zero()) : Eigen::Vector3d(bounds().center());
  double sum = 0.0;
  for (const Eigen::Vector3i& t : triangles) {
    sum += (vertices[t[0]] - c).dot((vertices[t[1]] - c).cross(vertices[t[2]] - c));
  }
  return sum / 6.0;
}

void Mesh::append(const Mesh& other) {
  const int offset = int(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const Eigen::Vector3i& t : other.triangles) {
    triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  }
}

void Mesh::flipOrientation() {
  for (Eigen::Vector3i& t : triangles) std::swap(t[1], t[2]);
}

void Mesh::transform(const Eigen::Isometry3d& T) {
  for (Eigen::Vector3d& v : vertices) v = T * v;
  // An Isometry3d may still hold a reflection; keep the triangles facing outward.
  if (T.linear().determinant() < 0.0) flipOrientation();
}

Mesh Mesh::transformed(const Eigen::Isometry3d& T) const {
  Mesh out = *this;
  out.transform(T);
  return out;
}

void Mesh::scale(const Eigen::Vector3d& s) {
  for (Eigen::Vector3d& v : vertices) v = v.cwiseProduct(s);
  if (s.prod() < 0.0) flipOrientation();
}

}  // namespace twin
