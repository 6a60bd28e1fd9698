// Tessellated solids: the URDF primitives (box, cylinder along z, sphere) and the shaped pieces
// that the demo robot, clamps and harness sweeps are built from (capsule, frustum, surfaces of
// revolution, torus, ring, extruded and lofted profiles, tubes swept along polylines).
// Every mesh is closed and watertight (each edge shared by two triangles), with counter-clockwise
// triangles seen from outside, so signedVolume() > 0. Invalid parameters (a radius <= 0, fewer than
// 3 segments, profiles of different sizes, ...) throw std::invalid_argument: they are programming
// errors, callers validate file input (e.g. a URDF <cylinder>) before they get here.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "twin/core/mesh.h"

namespace twin {

// ---- URDF primitives, centred on the origin like URDF <box>, <cylinder> and <sphere> ----------

Mesh makeBox(const Eigen::Vector3d& size);  // 8 vertices, 12 triangles
// Axis z, from -length/2 to +length/2; `segments` around.
Mesh makeCylinder(double radius, double length, int segments = 32);
// UV sphere: `segments` around z, `rings` from pole to pole (poles are single vertices).
Mesh makeSphere(double radius, int segments = 32, int rings = 16);

// ---- shaped primitives ------------------------------------------------------------------------

// Cylinder of `length` (between the sphere centres) with hemispherical ends, axis z, centred.
Mesh makeCapsule(double radius, double length, int segments = 32, int cap_rings = 8);
// Tapered cylinder along z from z = 0 (radius_bottom) to z = length (radius_top); a radius may be 0
// (a cone).
Mesh makeFrustum(double radius_bottom, double radius_top, double length, int segments = 32);
// Surface of revolution about z of a polyline (r, z) in the half-plane r >= 0, given
// counter-clockwise (r to the right, z up: outward is to the right of the direction of travel).
// Open profiles: ends off the axis are closed by flat discs, ends on the axis (r = 0) become
// poles; inner points need r > 0. Closed profiles (closed = true, last point joins the first) need
// r > 0 everywhere and make rings and tori.
Mesh makeRevolution(const std::vector<Eigen::Vector2d>& profile_rz, int segments = 32,
                    bool closed = false);
// Torus about z in the xy plane: tube radius `minor_radius` around a circle of `major_radius`.
Mesh makeTorus(double major_radius, double minor_radius, int major_segments = 48,
               int minor_segments = 16);
// Thick-walled tube (a ring, a bore, a bushing) along z from 0 to length.
Mesh makeHollowCylinder(double inner_radius, double outer_radius, double length,
                        int segments = 48);

// ---- profiles, extrusions and lofts -----------------------------------------------------------

// A closed simple polygon in the xy plane, counter-clockwise, without repeating the first point.
using Profile2d = std::vector<Eigen::Vector2d>;

Profile2d circleProfile(double radius, int segments = 32, const Eigen::Vector2d& centre = {0, 0});
// Rectangle width (x) by height (y) centred on the origin with quarter-circle corners of
// `corner_radius` (0 = sharp; at most min(width, height)/2), `corner_segments` per corner.
Profile2d roundedRectangleProfile(double width, double height, double corner_radius,
                                  int corner_segments = 6);
double signedArea(const Profile2d& profile);  // > 0 for counter-clockwise
// Triangles (indices into the profile) covering a simple polygon, counter-clockwise (ear clipping).
std::vector<Eigen::Vector3i> triangulateProfile(const Profile2d& profile);

// A profile placed in space: profile point (x, y) goes to pose * (x, y, 0). Sections of a loft
// follow one another along their poses' z axes.
struct LoftSection {
  Profile2d profile;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};
LoftSection sectionAt(const Profile2d& profile, double z, const Eigen::Vector2d& centre = {0, 0});

// Ruled surface through two or more sections with the same number of points (point k of one joins
// point k of the next), closed by flat caps on the first and last section. Tapered, offset or bent
// arm shells come from rounded rectangles of changing size and placement.
Mesh loft(const std::vector<LoftSection>& sections);
// Profile straight along z from 0 to length (a prism with flat caps).
Mesh extrudeProfile(const Profile2d& profile, double length);
// Two profiles with the same number of points: `bottom` at z = 0, `top` at z = length moved by
// `top_offset` in xy.
Mesh loftProfiles(const Profile2d& bottom, const Profile2d& top, double length,
                  const Eigen::Vector2d& top_offset = {0, 0});

// ---- tubes swept along polylines (generalized cylinders) --------------------------------------

// Frames along a polyline that turn as little as possible (double reflection method, Wang,
// Juettler, Zheng, Liu: "Computation of rotation minimizing frames", ACM TOG 27(1), 2008).
// Column 0 is the unit tangent, columns 1 and 2 the normal and binormal (right-handed).
// Consecutive duplicate points must be removed first. For a closed loop the twist left after one
// turn is spread evenly along the loop so that the last frame meets the first.
std::vector<Eigen::Matrix3d> rotationMinimizingFrames(
    const std::vector<Eigen::Vector3d>& path, bool closed_loop = false,
    const std::optional<Eigen::Vector3d>& initial_normal = std::nullopt);

struct TubeSweepParams {
  int segments = 16;        // vertices around each ring
  bool cap_start = true;    // closed flat discs: with both caps the tube is watertight
  bool cap_end = true;
  bool closed_loop = false;  // the last point joins the first (a ring harness); caps ignored
  // First normal (projected off the first tangent); default: the axis least aligned with it.
  std::optional<Eigen::Vector3d> initial_normal;
};
// A tube of radius radii[i] at path[i] (one ring per point, in the plane of the rotation-minimizing
// frame; the tangent at an inner point bisects its two segments). Radii must be > 0 and sized like
// the path; consecutive duplicate points are skipped. Bends tighter than the radius fold the wall
// over itself: resample or smooth the centerline first.
Mesh sweepTube(const std::vector<Eigen::Vector3d>& path, const std::vector<double>& radii,
               const TubeSweepParams& params = {});

// ---- placement --------------------------------------------------------------------------------

// The frame with origin `from` and z axis towards `to` (x axis: `x_hint` made orthogonal, or the
// world axis least aligned with z). Place z-aligned primitives between two points with it.
Eigen::Isometry3d frameAlong(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                             const std::optional<Eigen::Vector3d>& x_hint = std::nullopt);

}  // namespace twin
