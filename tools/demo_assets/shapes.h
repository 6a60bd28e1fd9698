// Placement helpers over twin/core/mesh_primitives.h for building machine parts in a link frame:
// cylinders and frusta between two points, blocks, rounded blocks and lofted shells along an axis.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "twin/core/mesh.h"
#include "twin/core/mesh_primitives.h"

namespace twin::demo {

// Tessellation levels: visual meshes are finer than collision meshes.
struct Detail {
  int large = 48;   // segments of big housings (r > 0.15 m)
  int medium = 32;  // motors, hubs
  int small = 16;   // bolts, pins
  int corner = 5;   // segments per rounded corner of a profile
  int rings = 6;    // latitude bands of a dome end
};
inline Detail visualDetail() { return {}; }
inline Detail collisionDetail() { return {24, 16, 8, 2, 3}; }

// Solid of revolution (frustum) from p0 (radius r0) to p1 (radius r1).
Mesh rod(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double r0, double r1, int segments);
inline Mesh rod(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double r, int segments) {
  return rod(p0, p1, r, r, segments);
}
// A motor: cylinder from p0 to p1 with a domed end cap at p1 (radius r).
Mesh motor(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double r, const Detail& d,
           int segments);
// Axis-aligned box by centre and size.
Mesh block(const Eigen::Vector3d& centre, const Eigen::Vector3d& size);

// One section of a shell along an axis: centre, extent across (width along `side`, height along
// `up`) and corner radius.
struct ShellSection {
  Eigen::Vector3d centre;
  double width, height, corner;
};
// Loft of rounded rectangles; the sections follow one another along `axis` (unit), `side` is the
// width direction (made orthogonal to axis).
Mesh shell(const std::vector<ShellSection>& sections, const Eigen::Vector3d& axis,
           const Eigen::Vector3d& side, const Detail& d);

// Extruded simple profile: profile (u, v) in the plane spanned by `u_dir`, `v_dir` at `origin`,
// extruded by `length` along u_dir x v_dir.
Mesh prism(const Profile2d& profile, const Eigen::Vector3d& origin, const Eigen::Vector3d& u_dir,
           const Eigen::Vector3d& v_dir, double length);

}  // namespace twin::demo
