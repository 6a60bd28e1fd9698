// Harness reconstruction as a pipeline stage (harness-reconstruction-from-tls, Sec. 5;
// reconstruction/harness_reconstruction.h): every segment of the segmentation reconstructed, a
// dynamic one between the clamps that hold it, a static one on its link; the parameters from
// `stages: reconstruction:` and the harness material from `stages: harness:` of the cell YAML.
// `twin build` runs it.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "reconstruction/harness_reconstruction.h"
#include "reconstruction/harness_segmentation.h"
#include "twin/app/internal/twin_json.h"
#include "twin/core/cell_config.h"
#include "twin/core/point_cloud.h"

namespace twin::app {

// `stages: reconstruction:` (HarnessReconstructionParams field names; seed from the cell's seed).
// Unknown keys and out-of-range values are InputErrors at their line.
HarnessReconstructionParams readReconstructionParams(const CellConfig& cell);

// `stages: harness: {mass_per_m, bending_stiffness_Nm2}` (both > 0; TwinMaterial defaults).
TwinMaterial readHarnessMaterial(const CellConfig& cell);

// The world-frame pose of every clamp at the scan pose. T_world_links[r] = forwardKinematics of
// robot r at its fitted state.
std::vector<Eigen::Isometry3d> clampPoses(const std::vector<HarnessClamp>& clamps,
                                          const std::vector<std::vector<Eigen::Isometry3d>>& T_world_links);

// The cloud indices of every segment (label static/dynamic harness, instance = its id), in
// segmentation.segments order.
std::vector<std::vector<std::size_t>> segmentPoints(const SegmentationResult& segmentation);

// Where a dynamic harness is held: the clamp origin (the bore centre) and its x axis, turned to
// point into the harness, i.e. towards the segment points near the clamp (assets/clamps/README.md).
HarnessEnd harnessEnd(const PointCloud& cloud, const std::vector<std::size_t>& indices, const HarnessClamp& clamp,
                      const Eigen::Isometry3d& T_world_clamp);

// Every segment reconstructed, in segment order. Never throws for a segment the method cannot
// describe: its result says why (reconstructed false).
std::vector<HarnessReconstruction> reconstructSegments(const PointCloud& cloud, const SegmentationResult& segmentation,
                                                       const std::vector<HarnessClamp>& clamps,
                                                       const std::vector<Eigen::Isometry3d>& T_world_clamps,
                                                       const HarnessReconstructionParams& params);

}  // namespace twin::app
