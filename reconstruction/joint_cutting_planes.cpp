#include "reconstruction/joint_cutting_planes.h"

#include <algorithm>
#include <cmath>

#include "twin/core/error.h"

namespace twin {
namespace {

// A link extends away from the axis when its reference point is at least this far from it (m).
constexpr double kMinExtent = 0.01;
// The two link directions must differ by more than about 6 degrees on each side of the plane.
constexpr double kMinFoldingCosine = 0.1;

// Unit direction from the joint towards `target`, perpendicular to `axis`; zero if too close.
Eigen::Vector3d across(const Eigen::Vector3d& origin, const Eigen::Vector3d& axis, const Eigen::Vector3d& target) {
  Eigen::Vector3d v = target - origin;
  v -= v.dot(axis) * axis;
  const double n = v.norm();
  return n >= kMinExtent ? Eigen::Vector3d(v / n) : Eigen::Vector3d::Zero();
}

// Where link `l` lies as seen from the joint: its surface centroid, else the given fallbacks.
Eigen::Vector3d linkDirection(int l, const std::vector<Eigen::Vector3d>& fallbacks, const Eigen::Vector3d& origin,
                              const Eigen::Vector3d& axis, const std::vector<Eigen::Isometry3d>& T_world_links,
                              const std::vector<const Mesh*>& surfaces) {
  const Mesh* mesh = surfaces[std::size_t(l)];
  if (mesh && !mesh->empty()) {
    const Eigen::Vector3d d = across(origin, axis, T_world_links[std::size_t(l)] * surfaceCentroid(*mesh));
    if (!d.isZero()) return d;
  }
  for (const Eigen::Vector3d& f : fallbacks) {
    const Eigen::Vector3d d = across(origin, axis, f);
    if (!d.isZero()) return d;
  }
  return Eigen::Vector3d::Zero();
}

}  // namespace

Eigen::Vector3d surfaceCentroid(const Mesh& mesh) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double area = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[std::size_t(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[std::size_t(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[std::size_t(t[2])];
    const double w = 0.5 * (b - a).cross(c - a).norm();
    sum += w * (a + b + c) / 3.0;
    area += w;
  }
  if (area > 0.0) return sum / area;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : mesh.vertices) mean += v;
  return mesh.vertices.empty() ? mean : Eigen::Vector3d(mean / double(mesh.vertices.size()));
}

std::vector<JointCuttingPlane> jointCuttingPlanes(const RobotModel& robot,
                                                  const std::vector<Eigen::Isometry3d>& T_world_links,
                                                  const std::vector<const Mesh*>& surfaces, int robot_index) {
  if (T_world_links.size() != robot.links.size() || surfaces.size() != robot.links.size()) {
    throw InternalError("jointCuttingPlanes: one pose and one surface per link expected");
  }
  std::vector<JointCuttingPlane> out;
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    const Joint& joint = robot.joints[j];
    if (!joint.moves()) continue;
    JointCuttingPlane jp;
    jp.robot = robot_index;
    jp.joint = int(j);
    jp.parent_link = joint.parent_link;
    jp.child_link = joint.child_link;
    const Eigen::Isometry3d& T_child = T_world_links[std::size_t(joint.child_link)];
    const Eigen::Isometry3d& T_parent = T_world_links[std::size_t(joint.parent_link)];
    // The joint frame is the child frame: the axis is fixed in it, the origin lies on the axis.
    const Eigen::Vector3d origin = T_child.translation();
    Eigen::Vector3d axis = (T_child.linear() * joint.axis).normalized();
    jp.plane.point = origin;

    // The child continues towards its own joints, the parent back towards its joint.
    std::vector<Eigen::Vector3d> child_fallbacks, parent_fallbacks;
    for (int cj : robot.links[std::size_t(joint.child_link)].child_joints) {
      child_fallbacks.push_back(T_child * robot.joints[std::size_t(cj)].T_parent_joint.translation());
    }
    parent_fallbacks.push_back(T_parent.translation());

    if (joint.type == JointType::kPrismatic) {
      // No rotation axis: the plane lies across the motion, its normal towards the child.
      const Mesh* mesh = surfaces[std::size_t(joint.child_link)];
      Eigen::Vector3d towards = (mesh && !mesh->empty()) ? Eigen::Vector3d(T_child * surfaceCentroid(*mesh)) : origin;
      if (!child_fallbacks.empty() && std::abs((towards - origin).dot(axis)) < kMinExtent) towards = child_fallbacks[0];
      const double s = (towards - origin).dot(axis);
      const Eigen::Vector3d z = s < 0 ? Eigen::Vector3d(-axis) : axis;
      Eigen::Vector3d x = z.unitOrthogonal();
      jp.plane.normal = z;
      jp.plane.x_axis = x;
      jp.plane.y_axis = z.cross(x);
      jp.folding_cosine = 1.0;
      jp.valid = true;
      out.push_back(jp);
      continue;
    }

    const Eigen::Vector3d u_child = linkDirection(joint.child_link, child_fallbacks, origin, axis, T_world_links, surfaces);
    const Eigen::Vector3d u_parent =
        linkDirection(joint.parent_link, parent_fallbacks, origin, axis, T_world_links, surfaces);
    if (u_child.isZero() || u_parent.isZero()) {
      jp.plane.x_axis = axis;
      jp.plane.y_axis = axis.unitOrthogonal();
      jp.plane.normal = axis.cross(jp.plane.y_axis);
      out.push_back(jp);
      continue;
    }
    // y bisects the angle between the links (Fig. 6a). A straight arm has no bisector in that
    // sense: the plane then stands across both links.
    const Eigen::Vector3d sum = u_child + u_parent;
    Eigen::Vector3d y = sum.norm() > 0.2 ? Eigen::Vector3d(sum.normalized()) : Eigen::Vector3d(axis.cross(u_child).normalized());
    Eigen::Vector3d z = axis.cross(y);
    double c = z.dot(u_child);
    if (c < 0) {  // flip the axis so that the normal points to the child
      axis = -axis;
      z = -z;
      c = -c;
    }
    jp.plane.x_axis = axis;
    jp.plane.y_axis = y;
    jp.plane.normal = z;
    jp.folding_cosine = c;
    jp.valid = c >= kMinFoldingCosine && z.dot(u_parent) <= -kMinFoldingCosine;
    out.push_back(jp);
  }
  return out;
}

bool placeOnHarness(JointCuttingPlane& plane, const std::vector<Eigen::Vector3d>& points, double radius) {
  const Eigen::Vector3d& o = plane.plane.point;
  const Eigen::Vector3d& x = plane.plane.x_axis;
  std::vector<double> t;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d v = p - o;
    const double along = v.dot(x);
    if ((v - along * x).squaredNorm() <= radius * radius) t.push_back(along);
  }
  if (t.empty()) return false;
  const auto mid = t.begin() + long(t.size() / 2);
  std::nth_element(t.begin(), mid, t.end());
  plane.plane.point = o + *mid * x;
  plane.placed = true;
  return true;
}

}  // namespace twin
