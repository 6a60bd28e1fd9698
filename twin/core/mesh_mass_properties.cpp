#include "twin/core/mesh_mass_properties.h"

#include <stdexcept>

namespace twin {

MassProperties massProperties(const Mesh& mesh, double density) {
  if (!(density > 0.0)) throw std::invalid_argument("massProperties: density must be > 0");
  // Moments about a reference point near the mesh keep the round-off small.
  const Eigen::Vector3d ref = mesh.vertices.empty() ? Eigen::Vector3d(Eigen::Vector3d::Zero())
                                                    : Eigen::Vector3d(mesh.bounds().center());
  double volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();  // integral of x dV
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // integral of x x^T dV
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]] - ref, b = mesh.vertices[t[1]] - ref,
                          c = mesh.vertices[t[2]] - ref;
    const double v = a.dot(b.cross(c)) / 6.0;  // signed tetrahedron (0, a, b, c)
    volume += v;
    first += v * (a + b + c) / 4.0;
    // Tetrahedron with one vertex at the origin: int x_i x_j dV =
    // v/20 (sum_k 2 p_ki p_kj + sum_{k != l} p_ki p_lj) over its other vertices p = a, b, c.
    const Eigen::Vector3d s = a + b + c;
    second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (!(volume > 0.0)) {
    throw std::invalid_argument("massProperties: the mesh encloses no positive volume");
  }
  MassProperties out;
  out.volume = volume;
  out.mass = density * volume;
  const Eigen::Vector3d com = first / volume;
  out.centre_of_mass = ref + com;
  // Second moment about the centre of mass, then I = tr(S) 1 - S.
  const Eigen::Matrix3d S = density * (second - volume * com * com.transpose());
  out.inertia = S.trace() * Eigen::Matrix3d::Identity() - S;
  return out;
}

MassProperties massPropertiesForMass(const Mesh& mesh, double mass) {
  if (!(mass > 0.0)) throw std::invalid_argument("massPropertiesForMass: mass must be > 0");
  const double volume = massProperties(mesh, 1.0).volume;
  return massProperties(mesh, mass / volume);
}

}  // namespace twin
