// The sections of the `twin eval` report (eval_report.h), one function each. Internal to twin/app.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "twin/app/eval_report.h"
#include "twin/app/internal/eval_inputs.h"
#include "twin/core/point_cloud.h"

namespace twin::app {

// "fit": {"robots": [...], "robots_not_fitted": [...]}.
nlohmann::ordered_json evalFitSection(const std::vector<RobotRecord>& fit, const std::filesystem::path& fit_file,
                                      const std::vector<RobotRecord>& truth);

// truth/labels.ply, read once for the segmentation and harness sections. Requires scan/row/col,
// label and instance on every point.
PointCloud readTruthLabels(const std::filesystem::path& file);

// "segmentation": {"points", "classes": {...}}: OUT/segmentation.ply against the truth labels.
nlohmann::ordered_json evalSegmentationSection(const std::filesystem::path& segmentation_file,
                                               const PointCloud& truth_labels,
                                               const std::filesystem::path& truth_labels_file);

// "harnesses": [...] and the ids of found harnesses no truth harness was matched to.
struct HarnessSection {
  nlohmann::ordered_json harnesses = nlohmann::ordered_json::array();
  nlohmann::ordered_json unmatched_found = nlohmann::ordered_json::array();
};
// `truth_labels` is needed for surface distances (nullptr: truth/labels.ply is missing, which is an
// error only when a found harness has a mesh).
HarnessSection evalHarnessSection(const std::vector<HarnessRecord>& truth, const std::vector<HarnessRecord>& found,
                                  const std::filesystem::path& twin_file, const PointCloud* truth_labels,
                                  const EvalParams& params);

}  // namespace twin::app
