// Segmentation, Sec. 4.3: the harnesses that leave the clamps, tracked out of them
// (clamp_rope_tracking.h), and what is left of their components.
#include <algorithm>
#include <map>

#include "reconstruction/accuracy_metrics.h"
#include "reconstruction/clamp_rope_tracking.h"
#include "reconstruction/internal/segmentation_classes.h"
#include "reconstruction/neighbour_search.h"

namespace twin::segmentation {
namespace {

// Connected pieces of the points (indices into `pos`) with `owner` < 0, joined within `join`.
std::vector<std::vector<std::uint32_t>> unclaimedPieces(const std::vector<Eigen::Vector3f>& pos,
                                                        const std::vector<std::int32_t>& owner, float join) {
  std::vector<std::uint32_t> rest;
  std::vector<Eigen::Vector3f> rest_pos;
  for (std::size_t k = 0; k < pos.size(); ++k) {
    if (owner[k] < 0) {
      rest.push_back(std::uint32_t(k));
      rest_pos.push_back(pos[k]);
    }
  }
  std::vector<std::vector<std::uint32_t>> pieces;
  if (rest.empty()) return pieces;
  const NeighbourSearch search(rest_pos);
  DisjointSets sets(rest.size());
  std::vector<Neighbour> found;
  for (std::size_t a = 0; a < rest.size(); ++a) {
    search.radius(rest_pos[a], join, found);
    for (const Neighbour& f : found) {
      if (f.index > a) sets.unite(std::uint32_t(a), f.index);
    }
  }
  std::map<std::uint32_t, std::size_t> piece_of_root;
  for (std::size_t a = 0; a < rest.size(); ++a) {
    const std::uint32_t root = sets.find(std::uint32_t(a));
    auto it = piece_of_root.find(root);
    if (it == piece_of_root.end()) {
      it = piece_of_root.emplace(root, pieces.size()).first;
      pieces.emplace_back();
    }
    pieces[it->second].push_back(rest[a]);
  }
  return pieces;
}

// True when at least half of `piece` lies on the tube of one of `rope`'s tracks: within its radius
// plus the claim band of its axis. The silhouette of a tracked harness (points its slabs did not
// claim) lies on its tube; the side of another harness it rests on, seen past it, lies a radius
// or more farther out.
bool onRopeTube(const std::vector<std::uint32_t>& piece, const std::vector<Eigen::Vector3f>& pos,
                const std::vector<RopeTrack>& tracks, const std::vector<std::int32_t>& rope_of_track, std::int32_t rope,
                const RopeTrackParams& tp) {
  std::vector<Eigen::Vector3d> samples;
  samples.reserve(piece.size());
  for (std::uint32_t k : piece) samples.push_back(pos[k].cast<double>());
  std::vector<bool> on_tube(piece.size(), false);
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    if (rope_of_track[t] != rope || tracks[t].centerline.empty()) continue;
    const double reach = tracks[t].radius_m + claimBand(tp, tracks[t].radius_m);
    const std::vector<double> d = pointToPolylineDistances(samples, {tracks[t].centerline});
    for (std::size_t k = 0; k < d.size(); ++k) on_tube[k] = on_tube[k] || d[k] <= reach;
  }
  const std::size_t on = std::size_t(std::count(on_tube.begin(), on_tube.end(), true));
  return 2 * on >= piece.size();
}

}  // namespace

RopeSplit splitByRopes(const PointCloud& cloud, const std::vector<std::size_t>& points,
                       const std::vector<float>& distance, const std::vector<ClampCuttingPlanes>& planes,
                       const std::vector<HarnessClamp>& clamps, const DerivedThresholds& th, double diameter_min) {
  RopeSplit out;
  if (points.empty()) return out;
  std::vector<Eigen::Vector3f> pos;
  pos.reserve(points.size());
  for (std::size_t i : points) pos.push_back(cloud.positions[i]);
  std::vector<double> radii;
  for (const HarnessClamp& c : clamps) radii.push_back(c.bore_radius_m > 0 ? c.bore_radius_m : 0.025);
  RopeTrackParams tp;
  tp.noise_sigma_m = th.sigma;
  tp.min_points = std::size_t(std::max<std::int64_t>(4, th.noise_min_points / 2));
  RopeTracker tracker(pos, planes, tp);
  tracker.trackFromClamps(radii);
  const std::size_t primary = tracker.tracks().size();
  const float join = float(3.0 * th.spacing + 3.0 * th.sigma);

  tracker.finish();
  const std::vector<RopeTrack>& tracks = tracker.tracks();
  // Tracks of one harness: one ends where another starts (at a clamp surface), runs along
  // another (the far end, a junction), or left another at a contact.
  const std::size_t nt = tracks.size();
  DisjointSets sets(nt);
  std::map<std::pair<int, int>, std::uint32_t> started_at;
  for (std::size_t t = 0; t < primary; ++t) started_at[{tracks[t].clamp, tracks[t].face}] = std::uint32_t(t);
  for (std::size_t t = 0; t < nt; ++t) {
    const RopeTrack& tr = tracks[t];
    if (tr.end == RopeTrack::End::kTrack && tr.end_track >= 0) sets.unite(std::uint32_t(t), std::uint32_t(tr.end_track));
    if (tr.end == RopeTrack::End::kClamp) {
      const auto it = started_at.find({tr.end_clamp, tr.end_face});
      if (it != started_at.end()) sets.unite(std::uint32_t(t), it->second);
    }
  }
  std::map<std::uint32_t, std::size_t> rope_of_root;
  std::vector<std::int32_t> rope_of_track(nt, -1);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t root = sets.find(std::uint32_t(t));
    auto it = rope_of_root.find(root);
    if (it == rope_of_root.end()) {
      it = rope_of_root.emplace(root, out.ropes.size()).first;
      out.ropes.emplace_back();
      out.rope_clamps.emplace_back();
      out.rope_radius.push_back(0.0);
    }
    const std::size_t r = it->second;
    rope_of_track[t] = std::int32_t(r);
    const RopeTrack& tr = tracks[t];
    if (tr.clamp >= 0) out.rope_clamps[r].push_back(tr.clamp);
    if (tr.end == RopeTrack::End::kClamp) out.rope_clamps[r].push_back(tr.end_clamp);
    out.rope_radius[r] = std::max(out.rope_radius[r], tr.radius_m);
  }
  // A rope one of whose tracks lost its harness (ended with no clamp or track ahead).
  std::vector<bool> rope_open(out.ropes.size(), false);
  for (std::size_t t = 0; t < nt; ++t) {
    if (tracks[t].end == RopeTrack::End::kOpen) rope_open[std::size_t(rope_of_track[t])] = true;
  }
  std::vector<std::int32_t> rope_of_point(points.size(), -1);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::int32_t t = tracker.owner()[k];
    if (t >= 0) rope_of_point[k] = rope_of_track[std::size_t(t)];
  }

  // Left over: pieces of unclaimed points. A piece lying along a harness (its silhouette, points
  // off the fitted surface: nearly all of them near the harness's claimed points, and on its
  // tube) belongs to it.
  // A piece lying along a lost harness and another of its radius at once is where the lost one
  // went on: they are one harness (a branch tracked from its own clamp and lost before it reached
  // the junction).
  DisjointSets rope_sets(out.ropes.size());
  std::vector<Eigen::Vector3f> claimed_pos;
  std::vector<std::int32_t> claimed_rope;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (rope_of_point[k] >= 0) {
      claimed_pos.push_back(pos[k]);
      claimed_rope.push_back(rope_of_point[k]);
    }
  }
  std::unique_ptr<NeighbourSearch> claimed_search;
  if (!claimed_pos.empty()) claimed_search = std::make_unique<NeighbourSearch>(claimed_pos);
  // A piece left over, as cloud indices.
  const auto leave = [&](const std::vector<std::uint32_t>& piece) {
    std::vector<std::size_t> cloud_points;
    for (std::uint32_t k : piece) cloud_points.push_back(points[k]);
    std::sort(cloud_points.begin(), cloud_points.end());
    out.leftovers.push_back(std::move(cloud_points));
  };
  for (const std::vector<std::uint32_t>& piece : unclaimedPieces(pos, rope_of_point, join)) {
    std::map<std::int32_t, std::size_t> near_rope;
    Neighbour nb;
    if (claimed_search) {
      for (std::uint32_t k : piece) {
        if (claimed_search->nearest(pos[k], nb, 4.0f * join * join)) ++near_rope[claimed_rope[nb.index]];
      }
    }
    std::int32_t best = -1;
    std::size_t best_count = 0;
    for (const auto& [r, count] : near_rope) {
      if (count > best_count) {
        best = r;
        best_count = count;
      }
    }
    if (best >= 0) {
      std::vector<std::int32_t> partners;
      std::size_t bridged = best_count;
      for (const auto& [r, count] : near_rope) {
        if (r == best || count < tp.min_points || best_count < tp.min_points) continue;
        const double ra = out.rope_radius[std::size_t(r)], rb = out.rope_radius[std::size_t(best)];
        if (std::abs(ra - rb) > 0.25 * std::max(ra, rb)) continue;
        if (!rope_open[std::size_t(r)] && !rope_open[std::size_t(best)]) continue;
        partners.push_back(r);
        bridged += count;
      }
      // Without a partner the piece must also lie on the rope's tube; a piece bridging two ropes
      // is the span between their tracks' ends, off both centrelines by construction.
      const bool along = partners.empty() ? onRopeTube(piece, pos, tracks, rope_of_track, best, tp) : true;
      if (4 * bridged >= 3 * piece.size() && along) {
        for (std::int32_t r : partners) rope_sets.unite(std::uint32_t(r), std::uint32_t(best));
        for (std::uint32_t k : piece) rope_of_point[k] = best;
        continue;
      }
    }
    leave(piece);
  }
  for (std::size_t r = 0; r < out.ropes.size(); ++r) {
    const std::uint32_t root = rope_sets.find(std::uint32_t(r));
    if (root == r) continue;
    out.rope_clamps[root].insert(out.rope_clamps[root].end(), out.rope_clamps[r].begin(), out.rope_clamps[r].end());
    out.rope_radius[root] = std::max(out.rope_radius[root], out.rope_radius[r]);
  }
  // The points a lost track claimed while it rode another surface (clamp_rope_tracking.h) kept the
  // harnesses together above; they are not the harness's own, so they go back, as pieces of their
  // own, to what is left.
  // A piece of them that touches its rope's own points more than what is left over (the surface
  // it rode: the rest of a pack) is the harness's after all: its silhouette where the track began
  // to drift.
  std::vector<std::int32_t> rode(points.size(), 0), rope_of_rode(points.size(), -1);
  bool any_rode = false;
  for (std::size_t t = 0; t < nt; ++t) {
    for (std::uint32_t k : tracks[t].rode_points) {
      if (tracker.owner()[k] != std::int32_t(t) || rope_of_point[k] < 0) continue;
      rope_of_rode[k] = rope_of_point[k];
      rope_of_point[k] = -1;
      rode[k] = -1;
      any_rode = true;
    }
  }
  if (any_rode) {
    std::vector<Eigen::Vector3f> other_pos;
    std::vector<std::int32_t> other_rope;  // -1: left over
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (rode[k] < 0) continue;
      other_pos.push_back(pos[k]);
      other_rope.push_back(rope_of_point[k]);
    }
    std::unique_ptr<NeighbourSearch> other;
    if (!other_pos.empty()) other = std::make_unique<NeighbourSearch>(other_pos);
    for (const std::vector<std::uint32_t>& piece : unclaimedPieces(pos, rode, join)) {
      // The harness (the ropes joined above) of the piece's first point; one lost track made it.
      const std::int32_t rope = rope_of_rode[piece.front()];
      const std::uint32_t harness = rope_sets.find(std::uint32_t(rope));
      std::size_t to_rope = 0, to_rest = 0;
      Neighbour nb;
      for (std::uint32_t k : piece) {
        if (!other || !other->nearest(pos[k], nb, 4.0f * join * join)) continue;
        const std::int32_t o = other_rope[nb.index];
        if (o < 0) ++to_rest;
        else if (rope_sets.find(std::uint32_t(o)) == harness) ++to_rope;
      }
      if (to_rope > to_rest) {
        for (std::uint32_t k : piece) rope_of_point[k] = rope;
        continue;
      }
      leave(piece);
    }
  }
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (rope_of_point[k] >= 0) out.ropes[rope_sets.find(std::uint32_t(rope_of_point[k]))].push_back(points[k]);
  }
  // Ropes in the order of their first point, without empty ones (a surface whose harness was
  // traced from its other end has its clamps merged into that one).
  RopeSplit kept;
  kept.leftovers = std::move(out.leftovers);
  std::vector<std::size_t> order;
  for (std::size_t r = 0; r < out.ropes.size(); ++r) {
    if (!out.ropes[r].empty()) order.push_back(r);
  }
  for (std::size_t r : order) {
    std::sort(out.ropes[r].begin(), out.ropes[r].end());
    auto& c = out.rope_clamps[r];
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    kept.ropes.push_back(std::move(out.ropes[r]));
    kept.rope_clamps.push_back(std::move(c));
    kept.rope_radius.push_back(out.rope_radius[r]);
  }
  return kept;
}

}  // namespace twin::segmentation
