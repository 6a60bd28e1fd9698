// Dense, area-weighted samples of the link surfaces of a robot, in each link's frame, with their
// outward normals. The articulated fit (harness-reconstruction-from-tls, Sec. 3: CAD models of the
// links aligned to the scan by constrained ICP, Kawasaki et al. [17]) matches scan points against
// these samples; link-point removal uses the exact triangles instead (link_point_removal.h).
//
// Samples are deterministic: one std::mt19937_64 per link, seeded from the parameter seed and the
// link index, so a link's samples do not change when another link's mesh or count changes.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "twin/core/mesh.h"
#include "twin/core/robot_model.h"

namespace twin {

struct LinkSurfaceSampleParams {
  double spacing_m = 0.005;                   // target spacing; count per link = area / spacing^2
  std::size_t max_samples_per_link = 100000;  // cap, so a huge CAD part does not dominate ICP
  std::uint64_t seed = 1;
};

// Samples of one link, in the link frame. triangle[i] is the index (into the link's surface mesh,
// see linkSurfaceMesh) of the triangle sample i lies on; normals are unit and outward (the
// triangle's CCW normal).
struct LinkSamples {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
  std::vector<std::int32_t> triangle;
  double area_m2 = 0.0;  // surface area of the link mesh
  bool capped = false;   // the count was cut to max_samples_per_link
  std::size_t size() const { return points.size(); }
};

struct LinkSurfaceSamples {
  std::vector<LinkSamples> links;  // indexed like RobotModel::links; empty for links without mesh
  std::size_t totalCount() const;
};

// The mesh a link's surface is taken from: the visual mesh, or the collision mesh when the link
// has no visual geometry (a scanner sees the visual shape; collision meshes are often hulls).
const Mesh& linkSurfaceMesh(const Link& link);

// The same for link `link` of a robot, deciding per robot: when any link has visual geometry, a
// link without it has no surface (an empty mesh). Collision-only links of such a robot are
// envelopes for planning (Franka's *_sc capsules pad every link by centimetres), not what a laser
// hits; matched as surface they pull the links off their scan. A robot with no visual geometry
// at all is taken from its collision meshes.
const Mesh& linkSurfaceMesh(const RobotModel& robot, std::size_t link);

// Area-weighted uniform samples of one mesh (degenerate triangles never receive a sample).
LinkSamples sampleMeshSurface(const Mesh& mesh, std::size_t count, std::uint64_t seed);

LinkSurfaceSamples sampleLinkSurfaces(const RobotModel& robot,
                                      const LinkSurfaceSampleParams& params = {});

// Which samples some scanner station can see at the given link poses (T_world_links from
// forwardKinematics). A sample counts as visible when its outward normal faces at least one
// station: n . (station - p) > 0. This is only the front-facing (back-face culling) test: a
// sample hidden behind another link or behind the environment still counts as visible. The fit
// uses it to drop samples on the far side of a link, which no scan can contain.
// Result: per link, one flag per sample.
std::vector<std::vector<std::uint8_t>> frontFacingSamples(
    const LinkSurfaceSamples& samples, const std::vector<Eigen::Isometry3d>& T_world_links,
    const std::vector<Eigen::Vector3d>& station_positions);

}  // namespace twin
