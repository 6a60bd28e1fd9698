// reconstructSegments of internal/harness_stage.h, on its own so that the rest of the stage (and the
// exporter that uses it) links without the reconstruction itself.
#include "twin/app/internal/harness_stage.h"

namespace twin::app {

std::vector<HarnessReconstruction> reconstructSegments(const PointCloud& cloud, const SegmentationResult& seg,
                                                       const std::vector<HarnessClamp>& clamps,
                                                       const std::vector<Eigen::Isometry3d>& T_world_clamps,
                                                       const HarnessReconstructionParams& params) {
  const std::vector<std::vector<std::size_t>> points = segmentPoints(seg);
  std::vector<HarnessReconstruction> out;
  out.reserve(seg.segments.size());
  for (std::size_t k = 0; k < seg.segments.size(); ++k) {
    const HarnessSegment& s = seg.segments[k];
    if (s.kind == HarnessSegment::Kind::kStatic) {
      out.push_back(reconstructStaticHarness(cloud, points[k], params));
      continue;
    }
    std::vector<HarnessEnd> ends;
    for (int c : s.clamps) {
      ends.push_back(harnessEnd(cloud, points[k], clamps.at(std::size_t(c)), T_world_clamps.at(std::size_t(c))));
    }
    out.push_back(reconstructHarness(cloud, points[k], ends, params));
  }
  return out;
}

}  // namespace twin::app
