// Mass, centre of mass and inertia of a closed mesh as a solid of uniform density, for URDF
// <inertial> elements (the demo robot's links, static harness pieces in the twin URDF).
// Integrals over signed tetrahedra (origin + each outward triangle), the divergence-theorem
// approach of Mirtich, "Fast and accurate computation of polyhedral mass properties" (1996);
// closed-form tetrahedron moments from Tonon, J. Math. Stat. 1(1), 2004.
#pragma once

#include <Eigen/Core>

#include "twin/core/mesh.h"

namespace twin {

struct MassProperties {
  double volume = 0.0;                          // m^3, > 0 for a closed outward mesh
  double mass = 0.0;                            // kg
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();  // m, mesh frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // kg m^2 about the centre of mass, mesh axes
};

// Overlapping closed shells (a mesh appended from several solids) count their overlap twice.
// Throws std::invalid_argument if density <= 0 or the mesh encloses no positive volume.
MassProperties massProperties(const Mesh& mesh, double density);

// The same with the density chosen so that the mass is `mass`.
MassProperties massPropertiesForMass(const Mesh& mesh, double mass);

}  // namespace twin
