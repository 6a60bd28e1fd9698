// Joint cutting planes of static harness segmentation (harness-reconstruction-from-tls, Sec. 4.2,
// Fig. 6): at each joint between two connected links, a plane whose x axis is the joint's rotation
// axis and whose y axis bisects the angle formed by the two links; z, the normal, separates them.
// The plane is placed where the rotation axis meets the harness points, and slicing the coarse
// nearest-link labels with it puts each static harness point on the right link.
//
// Link directions: a link "points" from the joint towards the area centroid of its surface mesh
// (or, where that lies on the axis, towards the origin of its next joint / its own joint), taken
// perpendicular to the axis. Prismatic joints have no rotation axis: their plane is the one
// through the joint origin across the direction of motion.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "reconstruction/cutting_plane.h"
#include "twin/core/robot_model.h"

namespace twin {

struct JointCuttingPlane {
  int robot = -1;        // index of the robot in the caller's list
  int joint = -1;        // index into RobotModel::joints
  int parent_link = -1;  // link indices of that robot
  int child_link = -1;
  // x = the joint axis (its sign chosen so that z = x cross y points to the child link's side),
  // y = the bisector of the two link directions. point: on the axis; the joint origin until
  // placeOnHarness moves it along the axis.
  CuttingPlane plane;
  // false when the two links cannot be told apart by a plane through the axis (folded onto one
  // side, or a link without extent away from the axis): such a joint does not slice.
  bool valid = false;
  bool placed = false;  // placeOnHarness found harness points at the axis
  double folding_cosine = 0.0;  // |z . link direction| of the child: 1 = a straight arm

  // True when p lies on the child link's side.
  bool onChildSide(const Eigen::Vector3d& p) const { return plane.signedDistance(p) > 0.0; }
};

// One plane per moving joint (revolute, continuous, prismatic) of `robot` posed at T_world_links
// (forwardKinematics). `surfaces[l]` is the mesh link l is seen as (may be empty). Throws
// InternalError when the sizes disagree.
std::vector<JointCuttingPlane> jointCuttingPlanes(const RobotModel& robot,
                                                  const std::vector<Eigen::Isometry3d>& T_world_links,
                                                  const std::vector<const Mesh*>& surfaces,
                                                  int robot_index = 0);

// Places the plane where the joint axis meets the harness: along the axis at the median axial
// coordinate of the `points` that lie within `radius` of the axis line. Returns false (plane left
// where it was) when none does.
bool placeOnHarness(JointCuttingPlane& plane, const std::vector<Eigen::Vector3d>& points,
                    double radius);

// The area-weighted centroid of a mesh's surface (vertex mean for a mesh of zero area).
Eigen::Vector3d surfaceCentroid(const Mesh& mesh);

}  // namespace twin
