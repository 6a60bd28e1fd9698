// Mass properties against closed forms: a translated, rotated box; a cylinder; two boxes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "twin/core/mesh_mass_properties.h"
#include "twin/core/mesh_primitives.h"

namespace twin {
namespace {

TEST(MeshMassProperties, RotatedBox) {
  const double a = 0.4, b = 0.2, c = 0.1, rho = 7800.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  T.pretranslate(Eigen::Vector3d(1.0, -2.0, 0.5));
  const MassProperties p = massProperties(makeBox({a, b, c}).transformed(T), rho);
  const double m = rho * a * b * c;
  EXPECT_NEAR(p.volume, a * b * c, 1e-15);
  EXPECT_NEAR(p.mass, m, 1e-10);
  EXPECT_NEAR((p.centre_of_mass - T.translation()).norm(), 0.0, 1e-12);
  const Eigen::Matrix3d body =
      Eigen::Vector3d(m / 12 * (b * b + c * c), m / 12 * (a * a + c * c), m / 12 * (a * a + b * b))
          .asDiagonal();
  const Eigen::Matrix3d expected = T.linear() * body * T.linear().transpose();
  EXPECT_NEAR((p.inertia - expected).norm(), 0.0, 1e-10 * expected.norm());
}

TEST(MeshMassProperties, CylinderAndTwoBodies) {
  const double r = 0.1, h = 0.5;
  const int n = 256;
  const MassProperties p = massPropertiesForMass(makeCylinder(r, h, n), 10.0);
  EXPECT_NEAR(p.mass, 10.0, 1e-12);
  // A 256-gon is within 1e-4 of the circle; the axial moment m r^2 / 2, the transverse
  // m (3 r^2 + h^2) / 12.
  EXPECT_NEAR(p.inertia(2, 2) / (10.0 * r * r / 2), 1.0, 2e-4);
  EXPECT_NEAR(p.inertia(0, 0) / (10.0 * (3 * r * r + h * h) / 12), 1.0, 2e-4);
  EXPECT_NEAR(p.inertia(0, 1), 0.0, 1e-12);
  // Two unit boxes at x = +-1: parallel axis theorem.
  Mesh two = makeBox({1, 1, 1}).transformed(Eigen::Isometry3d(Eigen::Translation3d(1, 0, 0)));
  two.append(makeBox({1, 1, 1}).transformed(Eigen::Isometry3d(Eigen::Translation3d(-1, 0, 0))));
  const MassProperties q = massProperties(two, 1.0);
  EXPECT_NEAR(q.centre_of_mass.norm(), 0.0, 1e-14);
  EXPECT_NEAR(q.inertia(0, 0), 2.0 / 6.0, 1e-13);
  EXPECT_NEAR(q.inertia(1, 1), 2.0 / 6.0 + 2.0, 1e-13);
  Mesh inward = makeBox({1, 1, 1});
  inward.flipOrientation();
  EXPECT_THROW(massProperties(inward, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace twin
