// Internals of CollisionScene shared by collision_scene.cpp (building, posing) and
// scene_distances.cpp (the pair distances). FCL appears only here and in those .cpp files.
#pragma once

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>

#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "collision/collision_scene.h"
#include "collision/internal/interior_grid.h"
#include "collision/internal/surface_samples.h"
#include "collision/mesh_point_distance.h"

namespace twin {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

// A rigid object's geometry in its own (link) frame.
struct RigidGeometry {
  Mesh mesh;
  std::shared_ptr<Bvh> bvh;
  MeshPointDistance points;
  std::vector<Eigen::Vector3d> samples;  // surface samples, cluster by cluster
  double sample_gap = 0.0;               // every surface point is this close to a sample
  std::vector<SampleCluster> clusters;   // of `samples` (surface_samples.h)
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;  // about centre
  // Inside and outside on a voxel grid, built when first asked (shared by the scene's copies).
  std::shared_ptr<LazyInteriorGrid> interior = std::make_shared<LazyInteriorGrid>();
  const InteriorGrid* interiorGrid() const { return interior->get(mesh, points); }
};

// A pair farther than asked to measure: an estimate and a guaranteed lower bound.
inline PairClearance notMeasured(double estimate, double lower_bound) {
  PairClearance c;
  c.exact = false;
  c.clearance = estimate;
  c.lower_bound = lower_bound;
  return c;
}

struct CollisionScene::Impl {
  SceneDescription desc;
  const EnvironmentDistanceField* env = nullptr;
  SceneParams params;
  std::vector<SceneObject> objects;
  std::vector<RigidGeometry> geometry;          // per object (empty for ropes)
  std::vector<Eigen::Isometry3d> T_link_object;  // per object
  std::vector<double> extent;                   // per object: max distance of a point from its link origin
  std::vector<Eigen::Isometry3d> T_world;       // per object, current
  std::vector<ObjectPair> pairs, allowed_pairs;
  std::set<std::pair<int, int>> allowed;
  // Per rope: objects its first / last end segments may touch.
  std::vector<std::set<int>> rope_first, rope_last;
  std::vector<std::vector<double>> rope_radius;  // per rope, per segment
  SceneState state;

  std::pair<int, int> key(int a, int b) const { return a < b ? std::make_pair(a, b) : std::make_pair(b, a); }
  bool isAllowed(int a, int b) const { return allowed.count(key(a, b)) > 0; }

  PairClearance meshMesh(int a, int b, double exact_below, bool estimate) const;
  PairClearance ropeMesh(int rope_obj, int mesh_obj, double exact_below) const;
  PairClearance ropeRope(int a, int b) const;
  PairClearance againstEnvironment(int object, DistanceMethod method, double exact_below) const;
  // The scan point deepest inside a rigid object's closed mesh (environment_penetration.cpp):
  // clearance minus its depth, witnesses on the mesh and at the point; false when none is inside.
  bool deepestPointInside(int object, const InteriorGrid& grid, PairClearance& out) const;
  // Sphere bounding a rigid object in the world.
  std::pair<Eigen::Vector3d, double> sphere(int o) const {
    return {T_world[std::size_t(o)] * geometry[std::size_t(o)].centre, geometry[std::size_t(o)].radius};
  }
  // Segment range of a rope that may be measured against `other` (end segments left out).
  std::pair<int, int> segmentRange(int rope, int other) const {
    const int segments = int(rope_radius[std::size_t(rope)].size());
    const int end = std::max(0, desc.ropes[std::size_t(rope)].end_segments);
    int lo = 0, hi = segments;
    if (rope_first[std::size_t(rope)].count(other)) lo = std::min(segments, end);
    if (rope_last[std::size_t(rope)].count(other)) hi = std::max(lo, segments - end);
    return {lo, hi};
  }
};


}  // namespace twin
