// The hidden end of a dynamic harness seen out of one clamp only (segmentation_classes.h,
// SegmentationParams::infer_hidden_ends). Dress packs run from clamp to clamp (Sec. 4.3: dynamic
// harnesses are secured at clamp positions); when the scan shows one of them leaving a clamp and
// losing itself behind the robot, and a clamp of the cell holds nothing the scan shows, the
// harness runs there. Left with unknown ends it would be no rope in the interference check at all.
#include <algorithm>
#include <limits>
#include <tuple>

#include "reconstruction/internal/segmentation_classes.h"

namespace twin::segmentation {

void inferHiddenEnds(const PointCloud& cloud, SegmentationResult& result) {
  const std::size_t nc = result.clamp_planes.size();
  std::vector<bool> held(nc, false);
  for (const HarnessSegment& s : result.segments) {
    if (s.kind != HarnessSegment::Kind::kDynamic) continue;
    for (int c : s.clamps) held[std::size_t(c)] = true;
  }
  std::vector<std::size_t> open;  // one-clamp dynamic segments
  for (std::size_t k = 0; k < result.segments.size(); ++k) {
    const HarnessSegment& s = result.segments[k];
    if (s.kind == HarnessSegment::Kind::kDynamic && s.clamps.size() == 1) open.push_back(k);
  }
  if (open.empty()) return;
  // The open end: the segment's point farthest from its clamp's bore centre.
  std::vector<std::int64_t> slot(result.segments.size(), -1);
  for (std::size_t j = 0; j < open.size(); ++j) slot[open[j]] = std::int64_t(j);
  std::vector<double> far_d(open.size(), -1.0);
  std::vector<Eigen::Vector3d> far_end(open.size(), Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (result.label[i] != std::int32_t(PointLabel::kDynamicHarness) || result.instance[i] < 0) continue;
    const std::size_t seg = std::size_t(result.instance[i]);
    if (seg >= slot.size() || slot[seg] < 0) continue;
    const std::size_t j = std::size_t(slot[seg]);
    const Eigen::Vector3d p = cloud.positions[i].cast<double>();
    const int own = result.segments[seg].clamps[0];
    const double d = (p - result.clamp_planes[std::size_t(own)].T_world_clamp.translation()).norm();
    if (d > far_d[j]) {
      far_d[j] = d;
      far_end[j] = p;
    }
  }
  // Candidate pairs (distance from the open end to the free clamp, segment, clamp), nearest first.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t j = 0; j < open.size(); ++j) {
    if (far_d[j] < 0.0) continue;
    const Eigen::Vector3d own = result.clamp_planes[std::size_t(result.segments[open[j]].clamps[0])].T_world_clamp.translation();
    for (std::size_t c = 0; c < nc; ++c) {
      if (held[c]) continue;
      const Eigen::Vector3d free = result.clamp_planes[c].T_world_clamp.translation();
      const double to_end = (free - far_end[j]).norm();
      // The seen part runs towards the free clamp: its open end is nearer it than its own clamp.
      if (to_end < (free - own).norm()) pairs.emplace_back(to_end, j, c);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> done(open.size(), false);
  for (const auto& [d, j, c] : pairs) {
    if (done[j] || held[c]) continue;
    done[j] = true;
    held[c] = true;
    HarnessSegment& s = result.segments[open[j]];
    s.clamps.push_back(int(c));
    std::sort(s.clamps.begin(), s.clamps.end());
    s.inferred_clamps = {int(c)};
  }
}

}  // namespace twin::segmentation
