// Triangle meshes in metres: link geometry, clamps, harness sweeps, environment objects.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace twin {

struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  // counter-clockwise seen from outside

  bool empty() const { return triangles.empty(); }
  Eigen::AlignedBox3d bounds() const;
  double area() const;
  // Enclosed volume by the divergence theorem; positive for a closed mesh with outward CCW faces.
  double signedVolume() const;
  void append(const Mesh& other);
  void transform(const Eigen::Isometry3d& T);  // a reflection flips the winding too
  Mesh transformed(const Eigen::Isometry3d& T) const;
  void scale(const Eigen::Vector3d& s);  // per axis; a negative product flips the winding
  void flipOrientation();                 // reverses every triangle (inside <-> outside)
};

}  // namespace twin
