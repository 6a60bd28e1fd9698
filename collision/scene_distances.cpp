// The pair distances of CollisionScene (collision_scene.h) between its objects; against the
// environment: environment_clearance.cpp.
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/detail/traversal/collision_node.h>
#include <fcl/narrowphase/detail/traversal/distance/mesh_distance_traversal_node.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "collision/internal/collision_scene_impl.h"
#include "collision/segment_distance.h"

namespace twin {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A separated pair's FCL result (world-frame nearest points).
PairClearance separated(const fcl::DistanceResultd& result) {
  PairClearance out;
  out.clearance = result.min_distance;
  out.witness_a = result.nearest_points[0];
  out.witness_b = result.nearest_points[1];
  out.lower_bound = out.clearance;
  return out;
}

// FCL distance between two posed geometries; overlap -> clearance 0 with a contact point as witness
// on both sides (FCL gives no depth for meshes, LIBRARY_NOTES).
PairClearance fclDistance(const fcl::CollisionGeometryd* a, const Eigen::Isometry3d& Ta,
                          const fcl::CollisionGeometryd* b, const Eigen::Isometry3d& Tb) {
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  request.enable_signed_distance = false;
  fcl::DistanceResultd result;
  fcl::distance(a, Ta, b, Tb, request, result);
  if (result.min_distance > 0.0) return separated(result);
  PairClearance out;
  out.clearance = 0.0;
  fcl::CollisionRequestd creq(1, true);
  fcl::CollisionResultd cres;
  fcl::collide(a, Ta, b, Tb, creq, cres);
  if (cres.numContacts() > 0) out.witness_a = out.witness_b = cres.getContact(0).pos;
  else out.witness_a = result.nearest_points[0], out.witness_b = result.nearest_points[1];
  out.lower_bound = out.clearance;
  return out;
}

// Distance between two meshes to a relative error e: the traversal skips every box pair that
// could improve its answer by no more than that fraction, so the result is at most (1 + e) times
// the true one. Through FCL's traversal node, not fcl::distance: FCL 0.7 copies rel_err and
// abs_err into the node in its constructor, from a default request, and initialize() does not
// refresh them, so DistanceRequest::rel_err never reaches the traversal (every "estimate" was an
// exact query). Both tests of its canStop() must pass, so the absolute one is opened wide.
// Overlap (or a model FCL will not set up) falls back to fclDistance.
PairClearance estimatedDistance(const Bvh& a, const Eigen::Isometry3d& Ta, const Bvh& b, const Eigen::Isometry3d& Tb,
                                double relative_error) {
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  fcl::DistanceResultd result;
  fcl::detail::MeshDistanceTraversalNodeOBBRSS<double> node;
  if (!fcl::detail::initialize(node, a, Ta, b, Tb, request, result)) {
    return fclDistance(&a, Ta, &b, Tb);
  }
  node.rel_err = relative_error;
  node.abs_err = std::numeric_limits<double>::max();
  fcl::detail::distance(&node);
  return result.min_distance > 0.0 ? separated(result) : fclDistance(&a, Ta, &b, Tb);
}

double pointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (closestPointOnSegment(p, a, b) - p).norm();
}

}  // namespace

PairClearance CollisionScene::Impl::meshMesh(int a, int b, double exact_below, bool estimate) const {
  const auto [ca, ra] = sphere(a);
  const auto [cb, rb] = sphere(b);
  const double lb = (ca - cb).norm() - ra - rb;
  if (lb > exact_below && !estimate) return notMeasured(lb, lb);
  const fcl::CollisionGeometryd* ga = geometry[std::size_t(a)].bvh.get();
  const fcl::CollisionGeometryd* gb = geometry[std::size_t(b)].bvh.get();
  const Eigen::Isometry3d& Ta = T_world[std::size_t(a)];
  const Eigen::Isometry3d& Tb = T_world[std::size_t(b)];
  if (estimate && std::isfinite(exact_below)) {
    // A far pair needs only an estimate: the pruned traversal costs a fraction of the exact one.
    PairClearance c = estimatedDistance(*geometry[std::size_t(a)].bvh, Ta, *geometry[std::size_t(b)].bvh, Tb, kEstimateRelativeError);
    const double lower = c.clearance / (1.0 + kEstimateRelativeError);
    if (lower > exact_below) {
      c.exact = false;
      c.lower_bound = std::max(lb, lower);
      return c;
    }
  }
  return fclDistance(ga, Ta, gb, Tb);
}

PairClearance CollisionScene::Impl::ropeMesh(int rope_obj, int mesh_obj, double exact_below) const {
  const int rope = objects[std::size_t(rope_obj)].rope;
  const auto& nodes = state.rope_nodes[std::size_t(rope)];
  const auto& radius = rope_radius[std::size_t(rope)];
  const auto [lo, hi] = segmentRange(rope, mesh_obj);
  const auto [c, r] = sphere(mesh_obj);
  // Branch and bound over the capsules: the nearest bounding-sphere bound first.
  std::vector<std::pair<double, int>> order;
  for (int k = lo; k < hi; ++k) {
    const double lb = pointSegmentDistance(c, nodes[std::size_t(k)], nodes[std::size_t(k) + 1]) - r - radius[std::size_t(k)];
    order.emplace_back(lb, k);
  }
  std::sort(order.begin(), order.end());
  if (order.empty()) return notMeasured(kInf, kInf);
  if (order.front().first > exact_below) return notMeasured(order.front().first, order.front().first);
  // Each capsule's axis against the mesh's triangles (MeshPointDistance::closestToSegment), in the
  // mesh's frame: clearance = axis distance - radius, negative as far as the capsule dips into the
  // surface (down to -radius where its axis crosses a triangle).
  const RigidGeometry& g = geometry[std::size_t(mesh_obj)];
  const Eigen::Isometry3d& T = T_world[std::size_t(mesh_obj)];
  const Eigen::Isometry3d T_inv = T.inverse();
  PairClearance best;
  best.clearance = kInf;
  for (const auto& [lb, k] : order) {
    if (lb >= best.clearance) break;
    const double rk = radius[std::size_t(k)];
    const MeshSegmentHit hit = g.points.closestToSegment(T_inv * nodes[std::size_t(k)], T_inv * nodes[std::size_t(k) + 1],
                                                         best.clearance + rk);
    if (hit.triangle < 0 || !(hit.distance - rk < best.clearance)) continue;
    best.clearance = hit.distance - rk;
    const Eigen::Vector3d on_axis = T * hit.on_segment, on_mesh = T * hit.on_mesh;
    const Eigen::Vector3d dir = on_mesh - on_axis;
    best.witness_a = hit.distance > 1e-12 ? Eigen::Vector3d(on_axis + dir * (rk / hit.distance)) : on_axis;  // a is the rope
    best.witness_b = on_mesh;
  }
  best.lower_bound = best.clearance;
  return best;
}

PairClearance CollisionScene::Impl::ropeRope(int a, int b) const {
  const int ra = objects[std::size_t(a)].rope, rb = objects[std::size_t(b)].rope;
  const auto& na = state.rope_nodes[std::size_t(ra)];
  const auto& nb = state.rope_nodes[std::size_t(rb)];
  PairClearance best;
  best.clearance = kInf;
  for (std::size_t i = 0; i + 1 < na.size(); ++i) {
    for (std::size_t j = 0; j + 1 < nb.size(); ++j) {
      const SegmentClosest s = segmentSegmentClosest(na[i], na[i + 1], nb[j], nb[j + 1]);
      const double ri = rope_radius[std::size_t(ra)][i], rj = rope_radius[std::size_t(rb)][j];
      const double d = s.distance - ri - rj;
      if (d < best.clearance) {
        best.clearance = d;
        const Eigen::Vector3d dir = s.distance > 1e-12 ? Eigen::Vector3d((s.on_second - s.on_first) / s.distance) : Eigen::Vector3d::UnitZ();
        best.witness_a = s.on_first + ri * dir;
        best.witness_b = s.on_second - rj * dir;
      }
    }
  }
  best.lower_bound = best.clearance;
  return best;
}
}  // namespace twin
