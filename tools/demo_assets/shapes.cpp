#include "demo_assets/shapes.h"

#include <cmath>
#include <numbers>

namespace twin::demo {

Mesh rod(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double r0, double r1, int segments) {
  return makeFrustum(r0, r1, (p1 - p0).norm(), segments).transformed(frameAlong(p0, p1));
}

Mesh motor(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double r, const Detail& d,
           int segments) {
  // Profile (r, z): flat flange end, body, a quarter-round edge and a flat end at p1.
  const double L = (p1 - p0).norm(), edge = 0.3 * r;
  std::vector<Eigen::Vector2d> p = {{r, 0.0}};
  for (int i = 0; i <= d.rings; ++i) {
    const double a = 0.5 * std::numbers::pi * i / d.rings;
    p.emplace_back(r - edge + edge * std::cos(a), L - edge + edge * std::sin(a));
  }
  return makeRevolution(p, segments).transformed(frameAlong(p0, p1));
}

Mesh block(const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
  return makeBox(size).transformed(Eigen::Isometry3d(Eigen::Translation3d(centre)));
}

Mesh shell(const std::vector<ShellSection>& sections, const Eigen::Vector3d& axis,
           const Eigen::Vector3d& side, const Detail& d) {
  const Eigen::Vector3d z = axis.normalized();
  const Eigen::Vector3d x = (side - side.dot(z) * z).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  std::vector<LoftSection> loft_sections;
  for (const ShellSection& s : sections) {
    LoftSection l;
    l.profile = roundedRectangleProfile(s.width, s.height, s.corner, d.corner);
    l.pose.linear() = R;
    l.pose.translation() = s.centre;
    loft_sections.push_back(l);
  }
  return loft(loft_sections);
}

Mesh prism(const Profile2d& profile, const Eigen::Vector3d& origin, const Eigen::Vector3d& u_dir,
           const Eigen::Vector3d& v_dir, double length) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = u_dir.normalized();
  T.linear().col(1) = v_dir.normalized();
  T.linear().col(2) = u_dir.normalized().cross(v_dir.normalized());
  T.translation() = origin;
  return extrudeProfile(profile, length).transformed(T);
}

}  // namespace twin::demo
