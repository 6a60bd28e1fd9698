// The pair distances of CollisionScene (collision_scene.h).
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "collision/internal/collision_scene_impl.h"
#include "collision/segment_distance.h"

namespace twin {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// FCL distance between two posed geometries; overlap -> clearance 0 with a contact point as witness
// on both sides (FCL gives no depth for meshes, LIBRARY_NOTES).
PairClearance fclDistance(const fcl::CollisionGeometryd* a, const Eigen::Isometry3d& Ta,
                          const fcl::CollisionGeometryd* b, const Eigen::Isometry3d& Tb) {
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  request.enable_signed_distance = false;
  fcl::DistanceResultd result;
  fcl::distance(a, Ta, b, Tb, request, result);
  PairClearance out;
  if (result.min_distance > 0.0) {
    out.clearance = result.min_distance;
    out.witness_a = result.nearest_points[0];
    out.witness_b = result.nearest_points[1];
  } else {
    out.clearance = 0.0;
    fcl::CollisionRequestd creq(1, true);
    fcl::CollisionResultd cres;
    fcl::collide(a, Ta, b, Tb, creq, cres);
    if (cres.numContacts() > 0) out.witness_a = out.witness_b = cres.getContact(0).pos;
    else out.witness_a = result.nearest_points[0], out.witness_b = result.nearest_points[1];
  }
  out.lower_bound = out.clearance;
  return out;
}

double pointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (closestPointOnSegment(p, a, b) - p).norm();
}

PairClearance notMeasured(double estimate, double lower_bound) {
  PairClearance c;
  c.exact = false;
  c.clearance = estimate;
  c.lower_bound = lower_bound;
  return c;
}

}  // namespace

PairClearance CollisionScene::Impl::meshMesh(int a, int b, double exact_below) const {
  const auto [ca, ra] = sphere(a);
  const auto [cb, rb] = sphere(b);
  const double lb = (ca - cb).norm() - ra - rb;
  if (lb > exact_below) return notMeasured(lb, lb);
  return fclDistance(geometry[std::size_t(a)].bvh.get(), T_world[std::size_t(a)], geometry[std::size_t(b)].bvh.get(),
                     T_world[std::size_t(b)]);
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

// Object against the scanned points. Samples x_i of the object's surface (meshes) or axis (ropes)
// with offsets o_i (the sample gap, plus the capsule radius for ropes) such that, for every point p,
// clearance(p) >= |p - x_i| - o_i for some... and every p with clearance(p) <= U lies within U + o_i
// of some sample x_i. So: an upper bound U (a sample's exact nearest point), then every point within
// U + o_i of a sample is a candidate with lower bound |p - x_i| - o_i; candidates are measured
// exactly in order of their bounds until the bound passes the best (exact: no point is missed).
PairClearance CollisionScene::Impl::againstEnvironment(int object, DistanceMethod method, double exact_below) const {
  const SceneObject& obj = objects[std::size_t(object)];
  const bool rope = obj.rope >= 0;
  const EnvironmentDistanceField& field = *env;
  const double err = field.maxError();
  // Samples (world), offsets to the surface, and the bounding sphere.
  std::vector<Eigen::Vector3d> x;
  std::vector<double> offset, radius_of;  // radius_of: capsule radius (0 for meshes)
  Eigen::Vector3d centre;
  double bound_r = 0.0;
  if (rope) {
    const auto& nodes = state.rope_nodes[std::size_t(obj.rope)];
    const auto& rad = rope_radius[std::size_t(obj.rope)];
    const double spacing = params.surface_sample_m;
    Eigen::AlignedBox3d box;
    for (const auto& n : nodes) box.extend(n);
    centre = box.center();
    for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
      const double len = (nodes[k + 1] - nodes[k]).norm();
      const int n = std::max(1, int(std::ceil(len / spacing)));
      for (int i = 0; i <= n; ++i) {
        x.push_back(nodes[k] + (double(i) / n) * (nodes[k + 1] - nodes[k]));
        offset.push_back(0.5 * len / n + rad[k]);
        radius_of.push_back(rad[k]);
        bound_r = std::max(bound_r, (x.back() - centre).norm() + rad[k]);
      }
    }
  } else {
    const RigidGeometry& g = geometry[std::size_t(object)];
    const Eigen::Isometry3d& T = T_world[std::size_t(object)];
    x.reserve(g.samples.size());
    for (const auto& s : g.samples) x.push_back(T * s);
    offset.assign(x.size(), g.sample_gap);
    radius_of.assign(x.size(), 0.0);
    centre = T * g.centre;
    bound_r = g.radius;
  }
  if (x.empty()) return notMeasured(kInf, kInf);
  // Exact signed clearance of one environment point and the object's closest point to it.
  auto exactAt = [&](const Eigen::Vector3d& p, double upper, Eigen::Vector3d& on_object) -> double {
    if (rope) {
      const auto& nodes = state.rope_nodes[std::size_t(obj.rope)];
      const auto& rad = rope_radius[std::size_t(obj.rope)];
      double best = kInf;
      for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
        const Eigen::Vector3d q = closestPointOnSegment(p, nodes[k], nodes[k + 1]);
        const double dq = (q - p).norm();
        const double d = dq - rad[k];
        if (d < best) {
          best = d;
          on_object = dq > 1e-12 ? Eigen::Vector3d(q + (p - q) * (rad[k] / dq)) : q;
        }
      }
      return best;
    }
    const RigidGeometry& g = geometry[std::size_t(object)];
    const Eigen::Isometry3d& T = T_world[std::size_t(object)];
    const MeshPointHit hit = g.points.closest(T.inverse() * p, upper);
    if (hit.triangle < 0) return kInf;
    on_object = T * hit.point;
    return hit.distance;
  };
  double upper = kInf;
  // Per sample: the exact distance to its nearest point (kInf when farther than needed), which
  // bounds the object's clearance within the sample's offset: n_i - o_i <= clearance <= n_i - r_i.
  std::vector<double> nearest_d;
  if (method == DistanceMethod::kFast) {
    const double lb_sphere = field.approximate(centre) - err - bound_r;
    if (lb_sphere > exact_below) return notMeasured(lb_sphere, lb_sphere);
    std::vector<double> field_value(x.size());
    double estimate = kInf, lower = kInf;
    for (std::size_t i = 0; i < x.size(); ++i) {
      field_value[i] = field.approximate(x[i]);
      estimate = std::min(estimate, field_value[i] - radius_of[i]);
      lower = std::min(lower, field_value[i] - err - offset[i]);
    }
    if (lower > exact_below) return notMeasured(estimate, lower);
    // The field is only good to a voxel diagonal: the k-d tree tightens the bound to the sample
    // offsets, looking only at the samples the field cannot rule out.
    // Samples in order of their field bound, so that once one is near, the others the field puts
    // farther than it (no nearer point, no tighter bound) are never searched. Their nearest_d stays
    // infinite, and rightly so below: their balls of radius upper + o_i hold no point.
    nearest_d.assign(x.size(), kInf);
    std::vector<std::uint32_t> order;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (field_value[i] - err - offset[i] <= exact_below) order.push_back(std::uint32_t(i));
    }
    std::sort(order.begin(), order.end(), [&](std::uint32_t l, std::uint32_t r) {
      const double bl = field_value[l] - offset[l], br = field_value[r] - offset[r];
      return bl != br ? bl < br : l < r;
    });
    double tight = kInf;
    for (const std::uint32_t i : order) {
      if (field_value[i] - err - offset[i] > std::min(exact_below, upper)) break;
      // Nothing within min(exact_below, U) + o_i: the sample's ball below holds no point either.
      const EnvironmentPoint n = field.nearest(x[i], std::min(exact_below, upper) + offset[i]);
      if (!n.found) continue;
      nearest_d[i] = n.distance;
      upper = std::min(upper, n.distance - radius_of[i]);
      tight = std::min(tight, n.distance - offset[i]);
    }
    if (!(tight <= exact_below)) return notMeasured(std::min(estimate, upper), std::min(tight, exact_below));
  } else {
    const EnvironmentPoint n = field.nearest(centre);
    if (!n.found) return notMeasured(kInf, kInf);
    const double lb_sphere = n.distance - bound_r;
    if (lb_sphere > exact_below) return notMeasured(lb_sphere, lb_sphere);
    Eigen::Vector3d unused;
    upper = exactAt(n.point, kInf, unused);
  }
  // Candidates within U + o_i of a sample, each with its best lower bound.
  std::vector<std::uint32_t> hits;
  std::vector<std::pair<double, std::uint32_t>> candidates;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = upper + offset[i];
    if (!nearest_d.empty() && nearest_d[i] > r) continue;  // no point of the ball is nearer than n_i
    hits.clear();
    field.pointsWithin(x[i], r, hits);
    for (std::uint32_t h : hits) {
      candidates.emplace_back((field.points()[h].cast<double>() - x[i]).norm() - offset[i], h);
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const auto& l, const auto& r) {
    return l.second != r.second ? l.second < r.second : l.first < r.first;
  });
  candidates.erase(std::unique(candidates.begin(), candidates.end(),
                               [](const auto& l, const auto& r) { return l.second == r.second; }),
                   candidates.end());
  std::sort(candidates.begin(), candidates.end());
  PairClearance best;
  best.clearance = upper;
  bool found = false;
  for (const auto& [lb, index] : candidates) {
    if (found && lb >= best.clearance) break;
    const Eigen::Vector3d p = field.points()[index].cast<double>();
    Eigen::Vector3d on_object;
    const double d = exactAt(p, found ? best.clearance + 1e-12 : kInf, on_object);
    if (d < best.clearance || !found) {
      if (d > best.clearance && found) continue;
      if (!std::isfinite(d)) continue;
      best.clearance = d;
      best.witness_a = on_object;
      best.witness_b = p;
      found = true;
    }
  }
  if (!found) return notMeasured(upper, upper);  // cannot happen: U came from a point
  // Points inside a closed mesh (winding number, mesh_point_distance.h) have gone through the
  // surface: in contact, the clearance is minus the deepest candidate's distance to the surface
  // (candidates reach about one sample gap deep, so deeper penetration reads as at least that).
  if (!rope && best.clearance <= geometry[std::size_t(object)].sample_gap) {
    const RigidGeometry& g = geometry[std::size_t(object)];
    const Eigen::Isometry3d T_inv = T_world[std::size_t(object)].inverse();
    // The deepest candidate inside (MeshPointDistance::inside: ray crossings, the winding number
    // where they disagree). A point is no farther from the surface than from a sample on it, so
    // lb + gap bounds its depth: candidates go from the largest bound down, inside-or-not is asked
    // only of one deeper than the deepest inside so far, and once the bound falls below that depth
    // none of the rest can be deeper. Ties go to the lower point index.
    std::vector<std::pair<double, std::uint32_t>> by_reach;
    for (const auto& [lb, index] : candidates) {
      if (lb > g.sample_gap) break;
      by_reach.emplace_back(lb + g.sample_gap, index);
    }
    std::sort(by_reach.begin(), by_reach.end(), [](const auto& l, const auto& r) {
      return l.first != r.first ? l.first > r.first : l.second < r.second;
    });
    bool inside = false;
    double deepest = 0.0;
    std::uint32_t deepest_index = 0;
    Eigen::Vector3d deepest_on_mesh = Eigen::Vector3d::Zero();
    for (const auto& [reach, index] : by_reach) {
      if (inside && reach + 1e-9 < deepest) break;  // 1e-9: rounding between the world and link frames
      const Eigen::Vector3d local = T_inv * field.points()[index].cast<double>();
      const MeshPointHit hit = g.points.closest(local, 2.0 * g.sample_gap + 1e-9);
      if (hit.triangle < 0 || !(hit.distance > 0.0)) continue;
      const bool deeper = !inside || hit.distance > deepest || (hit.distance == deepest && index < deepest_index);
      if (!deeper || !g.points.inside(local)) continue;
      inside = true;
      deepest = hit.distance;
      deepest_index = index;
      deepest_on_mesh = hit.point;
    }
    if (inside) {
      best.clearance = -deepest;
      best.witness_a = T_world[std::size_t(object)] * deepest_on_mesh;
      best.witness_b = field.points()[deepest_index].cast<double>();
    }
  }
  best.lower_bound = best.clearance;
  return best;
}

}  // namespace twin
