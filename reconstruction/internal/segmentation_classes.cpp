// Segmentation steps 3-5 (harness-reconstruction-from-tls, Sec. 4.1-4.3): environment, noise and
// harness components; dynamic segments by their deflection from the nearest link, bounded by the
// clamps at whose mounting surfaces they end; static segments on the links the joint cutting
// planes give their points.
#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Eigenvalues>

#include "reconstruction/internal/segmentation_classes.h"
#include "reconstruction/internal/piece_ends.h"
#include "reconstruction/neighbour_search.h"

namespace twin::segmentation {
namespace {

struct ClampReach {
  std::vector<Eigen::AlignedBox3d> boxes;  // world bounds grown by the reach
};

// At a clamp: beyond a mounting surface where the clamp holds the harness, or inside the body (the
// harness seen in the bore).
bool atAnyClamp(const std::vector<ClampCuttingPlanes>& clamps, const ClampReach& reach, const Eigen::Vector3d& p,
                const DerivedThresholds& th) {
  for (std::size_t k = 0; k < clamps.size(); ++k) {
    if (!reach.boxes[k].contains(p)) continue;
    if (clamps[k].atMountingSurface(p, th.clamp_reach, th.clamp_tolerance) || clamps[k].insideBody(p, th.clamp_tolerance)) {
      return true;
    }
  }
  return false;
}

ClampReach clampReach(const std::vector<ClampCuttingPlanes>& clamps, const DerivedThresholds& th) {
  ClampReach r;
  for (const auto& c : clamps) r.boxes.push_back(c.worldBounds(th.clamp_reach + th.clamp_tolerance));
  return r;
}

// The q-quantile of v (0 < q <= 1), by the nearest rank.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, std::size_t(std::ceil(q * double(v.size()))) - (q > 0 ? 1 : 0));
  std::nth_element(v.begin(), v.begin() + long(k), v.end());
  return v[k];
}

std::int32_t robotOf(std::int32_t tag) { return tag / kSegmentationLinkStride; }
std::int32_t linkOf(std::int32_t tag) { return tag % kSegmentationLinkStride; }

// Sec. 4.2: the coarse nearest-link label of each static point sliced by the planes of the
// joints around its link. Planes are placed first, where each joint's axis meets the static
// harness points of its two links.
void refineStaticLinks(const PointCloud& cloud, const std::vector<std::size_t>& points, std::vector<std::int32_t>& tag,
                       std::vector<JointCuttingPlane>& planes, const TriangleDistanceTree& tree,
                       const SegmentationParams& params, SegmentationDiagnostics& diag) {
  std::map<std::int32_t, std::size_t> parent_plane;               // child link tag -> plane
  std::map<std::int32_t, std::vector<std::size_t>> child_planes;  // parent link tag -> planes
  for (std::size_t k = 0; k < planes.size(); ++k) {
    const JointCuttingPlane& jp = planes[k];
    if (!jp.valid) continue;
    parent_plane[jp.robot * kSegmentationLinkStride + jp.child_link] = k;
    child_planes[jp.robot * kSegmentationLinkStride + jp.parent_link].push_back(k);
  }
  // Placement.
  std::map<std::int32_t, std::vector<Eigen::Vector3d>> by_link;
  for (std::size_t k = 0; k < points.size(); ++k) by_link[tag[k]].push_back(cloud.positions[points[k]].cast<double>());
  for (JointCuttingPlane& jp : planes) {
    if (!jp.valid) continue;
    std::vector<Eigen::Vector3d> near;
    for (const std::int32_t l : {jp.parent_link, jp.child_link}) {
      const auto it = by_link.find(jp.robot * kSegmentationLinkStride + l);
      if (it != by_link.end()) near.insert(near.end(), it->second.begin(), it->second.end());
    }
    if (placeOnHarness(jp, near, params.joint_plane_radius_m)) ++diag.joint_planes_placed;
  }
  // Slicing: a point beyond its link's parent plane goes to the parent link, one beyond a child
  // plane to that child, provided it could rest on that link: a harness point lies within one
  // harness diameter of the surface it lies on. A plane through the axis of a link that wraps
  // round its joint (the UR10 shoulder: folding cosine 0.17) may otherwise run along the next link and
  // slice off a pack lying on it well away from the joint.
  const double r2 = params.joint_plane_radius_m * params.joint_plane_radius_m;
  const double reach = params.harness_diameter_max_m;
  auto canRestOn = [&](const Eigen::Vector3d& p, std::int32_t link_tag) {
    return tree.nearest(p, reach, link_tag).triangle >= 0;
  };
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector3d p = cloud.positions[points[k]].cast<double>();
    const std::int32_t t = tag[k];
    std::int32_t moved = t;
    if (const auto it = parent_plane.find(t); it != parent_plane.end()) {
      const JointCuttingPlane& jp = planes[it->second];
      const std::int32_t parent = jp.robot * kSegmentationLinkStride + jp.parent_link;
      if (jp.placed && (p - jp.plane.point).squaredNorm() <= r2 && !jp.onChildSide(p) && canRestOn(p, parent)) {
        moved = parent;
      }
    }
    if (moved == t) {
      if (const auto it = child_planes.find(t); it != child_planes.end()) {
        for (std::size_t pk : it->second) {
          const JointCuttingPlane& jp = planes[pk];
          const std::int32_t child = jp.robot * kSegmentationLinkStride + jp.child_link;
          if (jp.placed && (p - jp.plane.point).squaredNorm() <= r2 && jp.onChildSide(p) && canRestOn(p, child)) {
            moved = child;
            break;
          }
        }
      }
    }
    if (moved != t) {
      tag[k] = moved;
      ++diag.points_moved_by_joint_planes;
    }
  }
}

}  // namespace

double flatness(const PointCloud& cloud, const std::vector<std::size_t>& pts, double ball, const ScanGeometry& geometry) {
  std::vector<Eigen::Vector3f> pos;
  for (std::size_t i : pts) pos.push_back(cloud.positions[i]);
  const NeighbourSearch search(pos);
  const std::size_t stride = std::max<std::size_t>(1, pos.size() / 64);
  std::vector<double> ratios;
  std::vector<Neighbour> found;
  for (std::size_t k = 0; k < pos.size(); k += stride) {
    search.radius(pos[k], float(ball), found);
    if (found.size() < 6) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Neighbour& f : found) mean += pos[f.index].cast<double>();
    mean /= double(found.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (const Neighbour& f : found) {
      const Eigen::Vector3d d = pos[f.index].cast<double>() - mean;
      C += d * d.transpose();
    }
    C /= double(found.size());
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvalues();  // ascending
    const double sigma = geometry.sigmaAt(cloud, pts[k]);
    if (ev[1] > 0) ratios.push_back((ev[0] - sigma * sigma) / ev[1]);
  }
  if (ratios.empty()) return 1.0;
  std::nth_element(ratios.begin(), ratios.begin() + long(ratios.size() / 2), ratios.end());
  return ratios[ratios.size() / 2];
}

double alongLimit(double radius, const DerivedThresholds& th, double diameter_min) {
  return 2.0 * radius + 3.0 * th.sigma + diameter_min / 3.0;
}

std::vector<ComponentFacts> componentFacts(const PointCloud& cloud, const std::vector<std::int32_t>& component,
                                           std::size_t count, const NearestLinks& nearest,
                                           const std::vector<ClampCuttingPlanes>& clamps,
                                           const DerivedThresholds& th) {
  std::vector<ComponentFacts> facts(count);
  const ClampReach reach = clampReach(clamps, th);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::int32_t c = component[i];
    if (c < 0) continue;
    ComponentFacts& f = facts[std::size_t(c)];
    ++f.size;
    const double d = nearest.distance[i];
    f.far = f.far || d >= th.far_distance;
    f.touches_link = f.touches_link || d <= th.touch_distance;
    if (!f.touches_clamp && !clamps.empty()) f.touches_clamp = atAnyClamp(clamps, reach, cloud.positions[i].cast<double>(), th);
  }
  return facts;
}

void classifySegments(const PointCloud& cloud, const std::vector<std::int32_t>& component, std::size_t count,
                      const NearestLinks& nearest, const ScanGeometry& geometry, const TriangleDistanceTree& tree,
                      const std::vector<HarnessClamp>& clamps, SegmentationResult& result,
                      const DerivedThresholds& th, const SegmentationParams& params) {
  const std::vector<ComponentFacts> facts = componentFacts(cloud, component, count, nearest, result.clamp_planes, th);
  // Points of each harness component, in index order.
  std::vector<std::vector<std::size_t>> members(count);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::int32_t c = component[i];
    if (c < 0) continue;
    const ComponentFacts& f = facts[std::size_t(c)];
    if (f.far) continue;  // environment (already labelled)
    if (std::int64_t(f.size) < th.noise_min_points) {
      result.label[i] = std::int32_t(PointLabel::kNoise);
      continue;
    }
    if (f.touches_link || f.touches_clamp) members[std::size_t(c)].push_back(i);
  }
  // Mixed pixels at the harness silhouettes lie on no surface: noise, not harness. Off the local
  // surface by more than 3 sigma and a quarter of the thinnest harness diameter (the surface of a
  // corrugated tube bulges by millimetres).
  if (geometry.grid) {
    for (std::vector<std::size_t>& pts : members) {
      if (pts.empty()) continue;
      const std::vector<std::uint8_t> outlier =
          surfaceOutliers(cloud, pts, geometry, params.harness_diameter_min_m / 4.0);
      std::vector<std::size_t> kept;
      for (std::size_t k = 0; k < pts.size(); ++k) {
        if (outlier[k]) {
          result.label[pts[k]] = std::int32_t(PointLabel::kNoise);
        } else {
          kept.push_back(pts[k]);
        }
      }
      pts = std::move(kept);
    }
  }
  std::map<std::int32_t, int> mounted_tag_of_clamp_link;
  for (const HarnessClamp& c : clamps) {
    if (c.clamp_link >= 0) {
      mounted_tag_of_clamp_link[c.robot * kSegmentationLinkStride + c.clamp_link] = c.robot * kSegmentationLinkStride + c.link;
    }
  }
  const ClampReach reach = clampReach(result.clamp_planes, th);

  struct Piece {
    HarnessSegment segment;
    std::vector<std::size_t> points;
  };
  std::vector<Piece> pieces;
  // Groups of harness points still to be told static or dynamic: whole components, or, for those
  // reaching a clamp, the harnesses tracked out of the clamps and the pieces left over.
  struct Group {
    std::vector<std::size_t> points;
    std::vector<int> clamps;    // tracked: the clamps it leaves and reaches
    double along_limit = -1.0;  // tracked: static when its deflection stays within this (m)
    bool leftover = false;      // what tracking left of a component that reaches a clamp
  };
  std::vector<Group> groups;
  std::vector<std::size_t> tracked;
  for (std::size_t c = 0; c < count; ++c) {
    if (members[c].empty()) continue;
    if (facts[c].touches_clamp) {
      tracked.insert(tracked.end(), members[c].begin(), members[c].end());
    } else {
      groups.push_back({members[c], {}, -1.0, false});
    }
  }
  if (!tracked.empty()) {
    RopeSplit split = splitByRopes(cloud, tracked, nearest.distance, result.clamp_planes, clamps, th,
                                   params.harness_diameter_min_m);
    for (std::size_t r = 0; r < split.ropes.size(); ++r) {
      // A harness held by clamps on two links cannot move with both: dynamic. One out of clamps
      // on a single link that lies along it, within its own diameter, has no significant slack
      // (Sec. 4.3): static.
      std::vector<std::pair<int, int>> links;
      for (int k : split.rope_clamps[r]) links.emplace_back(clamps[std::size_t(k)].robot, clamps[std::size_t(k)].link);
      std::sort(links.begin(), links.end());
      const bool across_links = std::unique(links.begin(), links.end()) - links.begin() > 1;
      const double limit = across_links ? 0.0 : alongLimit(split.rope_radius[r], th, params.harness_diameter_min_m);
      groups.push_back({std::move(split.ropes[r]), std::move(split.rope_clamps[r]), limit, false});
    }
    // What tracking left over of a component that reaches a clamp is a piece of a harness held by
    // clamps (past a junction, or where tracking lost it): it is judged by the same own-diameter
    // rule as the ropes tracked out of those clamps, with the thickest of their radii, rather than
    // by the threshold for the thickest harness there could be (a piece hanging three diameters
    // off its link is not lying on it).
    double thickest = 0.0;
    for (double r : split.rope_radius) thickest = std::max(thickest, r);
    const double leftover_limit =
        split.rope_radius.empty() ? -1.0 : std::max(alongLimit(thickest, th, params.harness_diameter_min_m), 0.0);
    for (auto& left : split.leftovers) groups.push_back({std::move(left), {}, leftover_limit, true});
  }

  std::vector<std::size_t> static_points;
  std::vector<std::int32_t> static_tag, static_component;
  std::vector<double> static_deflection(groups.size(), 0.0);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::vector<std::size_t> pts = groups[g].points;
    if (pts.empty()) continue;
    std::vector<double> d;
    d.reserve(pts.size());
    for (std::size_t i : pts) d.push_back(nearest.distance[i]);
    const double deflection = quantile(std::move(d), params.deflection_quantile);
    if (groups[g].along_limit < 0.0) {
      const double flat = flatness(cloud, pts, params.harness_diameter_max_m, geometry);
      if (flat < kFlatRatio) continue;  // a patch of floor or wall by the robot: environment (already labelled)
    }
    const bool tracked_group = groups[g].along_limit >= 0.0;
    const bool dynamic = tracked_group ? deflection > groups[g].along_limit : deflection > th.deflection_threshold;
    // A leftover may hold a pack lying on its link and, bridged to it, a harness hanging past it:
    // only its points beyond the limit hang; the rest lies along the link (static, below).
    std::vector<std::size_t> lying;
    if (dynamic && groups[g].leftover) {
      std::vector<std::size_t> hanging;
      for (std::size_t i : pts) (nearest.distance[i] > groups[g].along_limit ? hanging : lying).push_back(i);
      pts = std::move(hanging);
    }
    if (dynamic) {
      // Sec. 4.3: dynamic, bounded by the clamps where it ends.
      Piece piece;
      piece.segment.kind = HarnessSegment::Kind::kDynamic;
      piece.segment.component = std::int32_t(g);
      piece.segment.deflection_m = deflection;
      if (!groups[g].clamps.empty()) {  // tracked out of these clamps
        piece.segment.clamps = groups[g].clamps;
      } else {
        std::vector<std::int64_t> at_clamp(result.clamp_planes.size(), 0);
        for (std::size_t i : pts) {
          const Eigen::Vector3d p = cloud.positions[i].cast<double>();
          for (std::size_t k = 0; k < result.clamp_planes.size(); ++k) {
            if (reach.boxes[k].contains(p) &&
                result.clamp_planes[k].atMountingSurface(p, th.clamp_reach, th.clamp_tolerance)) {
              ++at_clamp[k];
            }
          }
        }
        const std::int64_t needed = std::min<std::int64_t>(params.clamp_min_points, std::int64_t(pts.size()));
        for (std::size_t k = 0; k < at_clamp.size(); ++k) {
          if (at_clamp[k] >= needed) piece.segment.clamps.push_back(int(k));
        }
      }
      piece.segment.unknown_ends = piece.segment.clamps.size() < 2;
      piece.points = pts;
      pieces.push_back(std::move(piece));
      if (lying.empty()) continue;
      pts = std::move(lying);
    }
    // Sec. 4.2 / 4.3: along its links, no significant slack: static.
    static_deflection[g] = deflection;
    for (std::size_t i : pts) {
      std::int32_t tag = nearest.tag[i];
      if (tag < 0) tag = tree.nearest(cloud.positions[i].cast<double>(), params.max_link_distance_m).tag;
      if (const auto it = mounted_tag_of_clamp_link.find(tag); it != mounted_tag_of_clamp_link.end()) tag = it->second;
      static_points.push_back(i);
      static_tag.push_back(tag);
      static_component.push_back(std::int32_t(g));
    }
  }
  refineStaticLinks(cloud, static_points, static_tag, result.joint_planes, tree, params, result.diagnostics);

  // One static segment per (component, link); a piece too small to stand as a segment stays with
  // the component's largest link.
  std::map<std::pair<std::int32_t, std::int32_t>, std::vector<std::size_t>> by_piece;
  for (std::size_t k = 0; k < static_points.size(); ++k) by_piece[{static_component[k], static_tag[k]}].push_back(k);
  std::map<std::int32_t, std::pair<std::size_t, std::int32_t>> largest;  // component -> (size, tag)
  for (const auto& [key, ks] : by_piece) {
    auto& best = largest[key.first];
    if (ks.size() > best.first) best = {ks.size(), key.second};
  }
  std::map<std::pair<std::int32_t, std::int32_t>, std::vector<std::size_t>> merged;
  for (const auto& [key, ks] : by_piece) {
    const bool small = std::int64_t(ks.size()) < th.noise_min_points;
    const std::pair<std::int32_t, std::int32_t> target = small ? std::make_pair(key.first, largest[key.first].second) : key;
    auto& dst = merged[target];
    for (std::size_t k : ks) dst.push_back(static_points[k]);
  }
  for (auto& [key, pts] : merged) {
    std::sort(pts.begin(), pts.end());
    Piece piece;
    piece.segment.kind = HarnessSegment::Kind::kStatic;
    piece.segment.component = key.first;
    piece.segment.robot = robotOf(key.second);
    piece.segment.link = linkOf(key.second);
    piece.segment.deflection_m = static_deflection[std::size_t(key.first)];
    piece.points = std::move(pts);
    pieces.push_back(std::move(piece));
  }

  // Static pieces of one link that come within the bridge radius of each other (one pack seen by
  // two stations, or cut where a dynamic harness crossed it), or whose ends face each other across
  // an occlusion gap (piece_ends.h), are one segment. The ends are those of what the touching
  // pieces form together: a pack hidden in the middle is often fringed at the gap by a few small
  // pieces (points a crossing harness's track left), whose own ends say nothing; and a joined pair
  // may continue a third, so the gap test repeats until nothing more joins.
  const auto sameLink = [](const Piece& a, const Piece& b) {
    return a.segment.kind == HarnessSegment::Kind::kStatic && b.segment.kind == HarnessSegment::Kind::kStatic &&
           a.segment.robot == b.segment.robot && a.segment.link == b.segment.link;
  };
  const auto mergeSets = [&](DisjointSets& sets) {
    std::vector<Piece> merged_pieces;
    std::map<std::uint32_t, std::size_t> slot;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const std::uint32_t root = sets.find(std::uint32_t(k));
      const auto it = slot.find(root);
      if (it == slot.end()) {
        slot[root] = merged_pieces.size();
        merged_pieces.push_back(std::move(pieces[k]));
        continue;
      }
      Piece& dst = merged_pieces[it->second];
      dst.points.insert(dst.points.end(), pieces[k].points.begin(), pieces[k].points.end());
      std::sort(dst.points.begin(), dst.points.end());
      dst.segment.deflection_m = std::max(dst.segment.deflection_m, pieces[k].segment.deflection_m);
    }
    const bool joined = merged_pieces.size() < pieces.size();
    pieces = std::move(merged_pieces);
    return joined;
  };
  {
    DisjointSets sets(pieces.size());
    const float r2 = float(th.bridge_radius * th.bridge_radius);
    for (std::size_t a = 0; a < pieces.size(); ++a) {
      if (pieces[a].segment.kind != HarnessSegment::Kind::kStatic) continue;
      std::vector<Eigen::Vector3f> pos;
      for (std::size_t i : pieces[a].points) pos.push_back(cloud.positions[i]);
      const NeighbourSearch search(pos);
      Neighbour nb;
      for (std::size_t b = a + 1; b < pieces.size(); ++b) {
        if (!sameLink(pieces[a], pieces[b])) continue;
        for (std::size_t i : pieces[b].points) {
          if (search.nearest(cloud.positions[i], nb, r2)) {
            sets.unite(std::uint32_t(a), std::uint32_t(b));
            break;
          }
        }
      }
    }
    mergeSets(sets);
  }
  for (bool joined = true; joined;) {
    DisjointSets sets(pieces.size());
    std::vector<PieceEnds> ends(pieces.size());
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      if (pieces[k].segment.kind == HarnessSegment::Kind::kStatic) ends[k] = pieceEnds(cloud, pieces[k].points, th.bridge_radius);
    }
    for (std::size_t a = 0; a < pieces.size(); ++a) {
      for (std::size_t b = a + 1; b < pieces.size(); ++b) {
        if (sameLink(pieces[a], pieces[b]) && piecesContinue(ends[a], ends[b], th.static_gap_max)) {
          sets.unite(std::uint32_t(a), std::uint32_t(b));
        }
      }
    }
    joined = mergeSets(sets);
  }
  // A static piece still smaller than a noise component after the merges (a few points a rope's
  // track or a joint plane cut off, stray points beside a link) is noise, not a segment: the twin
  // would carry it as a harness it cannot reconstruct. So is a dynamic one that no clamp bounds
  // (the few points of a leftover that hang off the link beside a tracked harness).
  pieces.erase(std::remove_if(pieces.begin(), pieces.end(),
                              [&](const Piece& piece) {
                                const bool unbounded = piece.segment.kind == HarnessSegment::Kind::kStatic ||
                                                       piece.segment.clamps.empty();
                                if (!unbounded || std::int64_t(piece.points.size()) >= th.noise_min_points) {
                                  return false;
                                }
                                for (std::size_t i : piece.points) {
                                  result.label[i] = std::int32_t(PointLabel::kNoise);
                                  result.instance[i] = -1;
                                }
                                return true;
                              }),
               pieces.end());

  // Ids in the order of each segment's first point: independent of map and thread order.
  std::sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) { return a.points.front() < b.points.front(); });
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    Piece& piece = pieces[k];
    piece.segment.id = std::int32_t(k);
    piece.segment.points = piece.points.size();
    const std::int32_t label = std::int32_t(piece.segment.kind == HarnessSegment::Kind::kStatic ? PointLabel::kStaticHarness
                                                                                                  : PointLabel::kDynamicHarness);
    for (std::size_t i : piece.points) {
      result.label[i] = label;
      result.instance[i] = piece.segment.id;
      piece.segment.bounds.extend(cloud.positions[i].cast<double>());
    }
    result.segments.push_back(std::move(piece.segment));
  }
}

}  // namespace twin::segmentation
