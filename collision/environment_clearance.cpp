// CollisionScene's clearance of one object against the scanned points (collision_scene.h).
//
// Samples x_i of the object's surface (meshes) or axis (ropes) carry offsets o_i (the sample gap,
// plus the capsule radius on a rope) such that every point of the object lies within o_i of some
// x_i. So a scan point p has clearance(p) >= min_i |p - x_i| - o_i, and every p with clearance(p)
// <= B lies within B + o_i of some sample. The query:
// 0. a closed mesh whose bounding sphere reaches the scan: the scan point deepest inside it
//    (environment_penetration.cpp) gives minus its depth, exactly; with none inside, on:
// 1. the distance field rules out what it can (bounding sphere, then sample clusters, then
//    samples): what it puts farther than exact_below is answered with its lower bound;
// 2. the k-d tree finds each remaining sample's nearest point n_i, which bounds the clearance from
//    above (U = min n_i - r_i) and, within o_i, from below;
// 3. points within B + o_i of the samples are measured exactly against the object, nearest bound
//    first, B the best so far (exact: no point nearer than the answer is missed);
// 4. a mesh that is not closed (no interior grid), in contact: minus the depth of the deepest
//    candidate inside (the points within about two sample gaps of its surface).
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

#include "collision/internal/collision_scene_impl.h"
#include "collision/segment_distance.h"

namespace twin {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Each point's smallest bound over the sample balls that hold it (overlapping balls meet a point
// several times): open addressing on the point index.
class SmallestBounds {
 public:
  void add(std::uint32_t index, double bound) {
    if (2 * (entries_.size() + 1) > slots_.size()) grow();
    std::size_t s = slot(index);
    while (slots_[s] != kEmpty && entries_[slots_[s]].second != index) s = (s + 1) & (slots_.size() - 1);
    if (slots_[s] == kEmpty) {
      slots_[s] = std::uint32_t(entries_.size());
      entries_.emplace_back(bound, index);
    } else {
      double& b = entries_[slots_[s]].first;
      b = std::min(b, bound);
    }
  }
  // (bound, point index) of every point met, in the order first met.
  std::vector<std::pair<double, std::uint32_t>> take() { return std::move(entries_); }

 private:
  static constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();
  std::size_t slot(std::uint32_t index) const {
    return std::size_t((std::uint64_t(index) * 0x9E3779B97F4A7C15ull) >> 20) & (slots_.size() - 1);
  }
  void grow() {
    slots_.assign(std::max<std::size_t>(1024, 2 * slots_.size()), kEmpty);
    for (std::size_t e = 0; e < entries_.size(); ++e) {
      std::size_t s = slot(entries_[e].second);
      while (slots_[s] != kEmpty) s = (s + 1) & (slots_.size() - 1);
      slots_[s] = std::uint32_t(e);
    }
  }
  std::vector<std::uint32_t> slots_;  // entry index or kEmpty
  std::vector<std::pair<double, std::uint32_t>> entries_;
};

}  // namespace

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
    if (g.samples.empty()) return notMeasured(kInf, kInf);
    centre = T_world[std::size_t(object)] * g.centre;
    bound_r = g.radius;
  }
  if (rope && x.empty()) return notMeasured(kInf, kInf);
  // A mesh's samples [begin, end) in the world, with their offsets.
  auto addMeshSamples = [&](std::uint32_t begin, std::uint32_t end) {
    const RigidGeometry& g = geometry[std::size_t(object)];
    const Eigen::Isometry3d& T = T_world[std::size_t(object)];
    for (std::uint32_t i = begin; i < end; ++i) {
      x.push_back(T * g.samples[i]);
      offset.push_back(g.sample_gap);
      radius_of.push_back(0.0);
    }
  };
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
  // A closed mesh with scan points inside it: the deepest point gives the clearance (minus its
  // depth), exactly and before anything else. Points are inside only if some lies within the
  // bounding sphere; a mesh without a valid interior grid (not closed) falls back to the points
  // near its surface (deepestInside below).
  // The field's lower bound on the gap between the bounding sphere and the scan.
  const double lb_sphere = field.approximate(centre) - err - bound_r;
  const bool near_scan = !rope && lb_sphere <= 0.0;
  const InteriorGrid* interior = near_scan ? geometry[std::size_t(object)].interiorGrid() : nullptr;
  if (interior) {
    PairClearance deep;
    if (deepestPointInside(object, *interior, deep)) return deep;
  }
  const bool inside_settled = rope || !near_scan || interior;  // no scan point is inside, or it was answered
  double upper = kInf;
  // Per sample: the exact distance to its nearest point (kInf when farther than needed), which
  // bounds the object's clearance within the sample's offset: n_i - o_i <= clearance <= n_i - r_i.
  std::vector<double> nearest_d;
  if (method == DistanceMethod::kFast) {
    if (lb_sphere > exact_below) return notMeasured(lb_sphere, lb_sphere);
    std::vector<double> field_value;
    double estimate = kInf, lower = kInf;
    auto lookUp = [&](std::size_t from) {
      for (std::size_t i = from; i < x.size(); ++i) {
        field_value.push_back(field.approximate(x[i]));
        estimate = std::min(estimate, field_value[i] - radius_of[i]);
        lower = std::min(lower, field_value[i] - err - offset[i]);
      }
    };
    // The sample the field puts nearest the scan, of [0, end).
    auto lowestBound = [&](std::size_t end) {
      std::size_t best = 0;
      for (std::size_t i = 1; i < end; ++i) {
        if (field_value[i] - offset[i] < field_value[best] - offset[best]) best = i;
      }
      return best;
    };
    if (rope) {
      lookUp(0);
    } else {
      // Clusters nearest first by the field's bound on their samples' clearance, c = f(centre) -
      // err - radius - gap; a cluster is looked into while c could matter: below exact_below (its
      // samples may need the k-d tree) or below the lowest sample bound so far (it may lower it).
      // The first cluster left out bounds every later one, and it is above both: the samples'
      // lower bound stands for the whole object, and no left-out sample is near enough to search.
      const RigidGeometry& g = geometry[std::size_t(object)];
      const Eigen::Isometry3d& T = T_world[std::size_t(object)];
      std::vector<std::pair<double, std::uint32_t>> by_bound;
      by_bound.reserve(g.clusters.size());
      for (std::uint32_t k = 0; k < g.clusters.size(); ++k) {
        const SampleCluster& c = g.clusters[k];
        by_bound.emplace_back(field.approximate(T * c.centre) - err - c.radius - g.sample_gap, k);
      }
      std::sort(by_bound.begin(), by_bound.end());
      // A point found near the first cluster bounds the clearance from above (U0): a cluster whose
      // bound is above U0 covers no surface point that near, nor does any after it, and none of
      // its samples would be searched below (their field bound is above U0 too). With U0 above
      // exact_below the first rule has already stopped there, so the answer is the same.
      double upper_first = kInf;
      for (const auto& [bound, k] : by_bound) {
        if ((bound > exact_below && bound >= lower) || bound > upper_first) break;
        const std::size_t from = x.size();
        addMeshSamples(g.clusters[k].begin, g.clusters[k].end);
        lookUp(from);
        if (from == 0 && x.size() > 0) {
          const std::size_t best = lowestBound(x.size());
          const EnvironmentPoint n = field.nearest(x[best], exact_below + offset[best]);
          if (n.found) upper_first = n.distance;  // a mesh sample lies on the surface: its distance is a clearance
        }
      }
    }
    if (lower > exact_below) return notMeasured(estimate, lower);
    // The field is only good to a voxel diagonal: the k-d tree tightens the bound to the sample
    // offsets, looking only at the samples the field cannot rule out. The sample the field puts
    // nearest goes first, so that U is small from the start: then a sample whose field bound is
    // above min(exact_below, U) is never searched (no nearer point, no tighter bound). Its
    // nearest_d stays infinite, and rightly so below: its ball of radius U + o_i holds no point.
    // The rest in index order (the bound only shrinks; no order is needed for exactness).
    nearest_d.assign(x.size(), kInf);
    double tight = kInf;
    auto search = [&](std::size_t i) {
      if (field_value[i] - err - offset[i] > std::min(exact_below, upper)) return;
      // Nothing within min(exact_below, U) + o_i: the sample's ball below holds no point either.
      const EnvironmentPoint n = field.nearest(x[i], std::min(exact_below, upper) + offset[i]);
      if (!n.found) return;
      nearest_d[i] = n.distance;
      upper = std::min(upper, n.distance - radius_of[i]);
      tight = std::min(tight, n.distance - offset[i]);
    };
    const std::size_t first = lowestBound(x.size());
    search(first);
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (i != first) search(i);
    }
    if (!(tight <= exact_below)) return notMeasured(std::min(estimate, upper), std::min(tight, exact_below));
  } else {
    if (!rope) addMeshSamples(0, std::uint32_t(geometry[std::size_t(object)].samples.size()));
    const EnvironmentPoint n = field.nearest(centre);
    if (!n.found) return notMeasured(kInf, kInf);
    const double lb_nearest = n.distance - bound_r;
    if (lb_nearest > exact_below) return notMeasured(lb_nearest, lb_nearest);
    Eigen::Vector3d unused;
    upper = exactAt(n.point, kInf, unused);
  }
  // Points within r + o_i of a sample (r + o_i at least the sample's nearest distance), each with
  // its best lower bound min_i |p - x_i| - o_i.
  auto gather = [&](double r) {
    std::vector<std::uint32_t> hits;
    SmallestBounds bounds;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double ri = r + offset[i];
      if (!nearest_d.empty() && nearest_d[i] > ri) continue;  // no point of the ball is nearer than n_i
      hits.clear();
      field.pointsWithin(x[i], ri, hits);
      for (std::uint32_t h : hits) bounds.add(h, (field.points()[h].cast<double>() - x[i]).norm() - offset[i]);
    }
    return bounds.take();
  };
  const double gap = rope ? 0.0 : geometry[std::size_t(object)].sample_gap;
  // Points inside a closed mesh (winding number, mesh_point_distance.h) have gone through the
  // surface: in contact, the clearance is minus the deepest candidate's distance to the surface
  // (candidates reach about one sample gap deep, so deeper penetration reads as at least that).
  // Candidates: the points within min(U, gap) + gap of a sample (those of lower bound <= gap).
  auto deepestInside = [&](PairClearance& out) -> bool {
    const RigidGeometry& g = geometry[std::size_t(object)];
    const Eigen::Isometry3d T_inv = T_world[std::size_t(object)].inverse();
    // The deepest candidate inside (MeshPointDistance::inside: ray crossings, the winding number
    // where they disagree). A point is no farther from the surface than from a sample on it, so
    // lb + gap bounds its depth: candidates go from the largest bound down, inside-or-not is asked
    // only of one deeper than the deepest inside so far, and once the bound falls below that depth
    // none of the rest can be deeper. Ties go to the lower point index.
    std::vector<std::pair<double, std::uint32_t>> by_reach;
    for (const auto& [lb, index] : gather(std::min(upper, gap))) {
      if (lb <= gap) by_reach.emplace_back(lb + gap, index);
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
    if (!inside) return false;
    out.clearance = -deepest;
    out.witness_a = T_world[std::size_t(object)] * deepest_on_mesh;
    out.witness_b = field.points()[deepest_index].cast<double>();
    out.lower_bound = out.clearance;
    return true;
  };
  PairClearance best;
  // U <= gap: the exact clearance is too, so the depth decides when a point is inside.
  const bool depth_first = !inside_settled && upper <= gap;
  if (depth_first && deepestInside(best)) return best;
  best.clearance = upper;
  bool found = false;
  // Candidates measured exactly in order of their bounds until the bound passes the best.
  auto measure = [&](std::uint32_t index) {
    const Eigen::Vector3d p = field.points()[index].cast<double>();
    Eigen::Vector3d on_object = Eigen::Vector3d::Zero();
    const double d = exactAt(p, found ? best.clearance + 1e-12 : kInf, on_object);
    if (!std::isfinite(d) || (found && !(d < best.clearance))) return;
    best.clearance = d;
    best.witness_a = on_object;
    best.witness_b = p;
    found = true;
  };
  if (method == DistanceMethod::kFast) {
    // Sample by sample from the smallest n_i - o_i, each ball only as large as the best so far
    // allows (best + o_i), until a sample's bound passes the best: every point nearer than the
    // best lies within best + o_i of some sample, whose n_i - o_i is then below the best too.
    std::vector<std::uint32_t> by_bound;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (std::isfinite(nearest_d[i])) by_bound.push_back(std::uint32_t(i));
    }
    std::sort(by_bound.begin(), by_bound.end(), [&](std::uint32_t l, std::uint32_t r) {
      const double bl = nearest_d[l] - offset[l], br = nearest_d[r] - offset[r];
      return bl != br ? bl < br : l < r;
    });
    std::unordered_set<std::uint32_t> measured;
    std::vector<std::uint32_t> hits;
    for (const std::uint32_t i : by_bound) {
      if (found && nearest_d[i] - offset[i] >= best.clearance) break;
      hits.clear();
      field.pointsWithin(x[i], best.clearance + offset[i], hits);
      std::sort(hits.begin(), hits.end());
      for (const std::uint32_t h : hits) {
        if (found && (field.points()[h].cast<double>() - x[i]).norm() - offset[i] >= best.clearance) continue;
        if (measured.insert(h).second) measure(h);
      }
    }
  } else {
    std::vector<std::pair<double, std::uint32_t>> candidates = gather(upper);
    std::sort(candidates.begin(), candidates.end());
    for (const auto& [lb, index] : candidates) {
      if (found && lb >= best.clearance) break;
      measure(index);
    }
  }
  if (!found) return notMeasured(upper, upper);  // cannot happen: U came from a point
  if (!inside_settled && !depth_first && best.clearance <= gap) deepestInside(best);
  best.lower_bound = best.clearance;
  return best;
}

}  // namespace twin
