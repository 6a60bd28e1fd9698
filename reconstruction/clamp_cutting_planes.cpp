#include "reconstruction/clamp_cutting_planes.h"

#include <cmath>

namespace twin {
namespace {

bool crossSection(const Eigen::Vector3d& c, const Eigen::AlignedBox3d& body, double margin) {
  return c.y() >= body.min().y() - margin && c.y() <= body.max().y() + margin &&
         c.z() >= body.min().z() - margin && c.z() <= body.max().z() + margin;
}

}  // namespace

ClampCuttingPlanes clampCuttingPlanes(const HarnessClamp& clamp, const Eigen::Isometry3d& T_world_link,
                                      int clamp_index) {
  ClampCuttingPlanes out;
  out.clamp = clamp_index;
  out.T_world_clamp = T_world_link * clamp.T_link_clamp;
  out.T_clamp_world = out.T_world_clamp.inverse();
  out.body = clamp.body;
  const Eigen::Matrix3d R = out.T_world_clamp.linear();
  const Eigen::Vector3d X = R.col(0), Y = R.col(1), Z = R.col(2);
  // Upper: x = Y, y = Z, normal = Y x Z = +X. Lower: x = Z, y = Y, normal = Z x Y = -X.
  out.upper.point = out.T_world_clamp * Eigen::Vector3d(clamp.body.max().x(), 0, 0);
  out.upper.x_axis = Y;
  out.upper.y_axis = Z;
  out.upper.normal = X;
  out.lower.point = out.T_world_clamp * Eigen::Vector3d(clamp.body.min().x(), 0, 0);
  out.lower.x_axis = Z;
  out.lower.y_axis = Y;
  out.lower.normal = -X;
  return out;
}

int ClampCuttingPlanes::side(const Eigen::Vector3d& p_world) const {
  if (lower.signedDistance(p_world) > 0.0) return -1;
  if (upper.signedDistance(p_world) > 0.0) return 1;
  return 0;
}

bool ClampCuttingPlanes::insideBody(const Eigen::Vector3d& p_world, double tolerance) const {
  const Eigen::Vector3d c = T_clamp_world * p_world;
  return body.exteriorDistance(c) <= tolerance;
}

bool ClampCuttingPlanes::insideBody(const Eigen::Vector3d& p_world, double tolerance, double axial_tolerance) const {
  const Eigen::Vector3d c = T_clamp_world * p_world;
  return c.x() >= body.min().x() - axial_tolerance && c.x() <= body.max().x() + axial_tolerance &&
         crossSection(c, body, tolerance);
}

bool ClampCuttingPlanes::withinCrossSection(const Eigen::Vector3d& p_world, double margin) const {
  return crossSection(T_clamp_world * p_world, body, margin);
}

bool ClampCuttingPlanes::separates(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double margin) const {
  const Eigen::Vector3d ca = T_clamp_world * a, cb = T_clamp_world * b;
  for (const double x : {body.min().x(), body.max().x()}) {
    const double da = ca.x() - x, db = cb.x() - x;
    if ((da > 0) == (db > 0) || da == db) continue;
    const double t = da / (da - db);  // where the segment meets this mounting surface
    if (crossSection(ca + t * (cb - ca), body, margin)) return true;
  }
  return false;
}

bool ClampCuttingPlanes::atMountingSurface(const Eigen::Vector3d& p_world, double reach, double margin) const {
  const Eigen::Vector3d c = T_clamp_world * p_world;
  const double beyond = std::max(body.min().x() - c.x(), c.x() - body.max().x());
  return beyond >= 0.0 && beyond <= reach && crossSection(c, body, margin);
}

Eigen::AlignedBox3d ClampCuttingPlanes::worldBounds(double margin) const {
  Eigen::AlignedBox3d out;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner = body.corner(Eigen::AlignedBox3d::CornerType(k));
    out.extend(T_world_clamp * corner);
  }
  out.min().array() -= margin;
  out.max().array() += margin;
  return out;
}

}  // namespace twin
