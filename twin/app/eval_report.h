// `twin eval OUT --truth DIR/truth`: every accuracy figure of DESIGN.md "Measuring" for the
// outputs a pipeline run left in OUT, against the virtual scanner's truth (docs/files.md). A section
// is present only when its stage's output exists: a stage that has not run is absent, never zero.
// Figures are rounded to 10 significant digits.
//
// "fit" (OUT/fit.json vs truth/state.json; robots matched by name):
//   robots[]: name; joint_error_deg {median, max: of |error|; per_joint: {joint: found - truth,
//     wrapped into (-180, 180]}}; joint_error_mm {...} likewise, only for prismatic joints ({"m": x});
//     base_translation_error_mm; base_rotation_error_deg (angle of R_truth^T R_found);
//     unobservable_joints: the joints the truth or the fit calls unobservable, left out of the error.
//     With every joint unobservable, median and max are absent.
//   robots_not_fitted: truth robots fit.json lacks (a fit robot the truth lacks is an error).
// "segmentation" (OUT/segmentation.ply vs truth/labels.ply, points matched by (scan, row, col); truth
//   points the segmentation does not hold, e.g. cropped away, are not counted):
//   points, truth_points; classes.{link, static_harness, dynamic_harness, clamp, environment}:
//   precision, recall, f1, tp, fp, fn, one class against the rest (noise and unlabelled points count
//   as "the rest"). precision is null when nothing was predicted as the class, recall null when the
//   truth has none of it; f1 = 2tp / (2tp + fp + fn). A class with neither is left out.
// "harnesses" (OUT/twin.json "harnesses" vs truth/harness.json), one entry per truth harness:
//   id, name, kind, branched (the truth's); found: {id, kind, branched, mean_centerline_distance_mm}
//   or null; then, when found: radius_error_rel {mean, min, max} ((r_found - r_truth) / r_truth per
//   truth sample, r_found from the nearest found sample: + = thicker, paper Table 3);
//   surface_distance_mm {mean, rms, max, points} from the truth points of the harness (label and
//   instance in labels.ply) to the found mesh (paper Table 4; absent without a mesh or points);
//   centerline_error_over_radius {mean, max} (truth sample to found centerline / truth radius);
//   with truth labels: seen_fraction (of the truth samples, those nearest to some scanned point of
//   the harness: the part the scan saw) and centerline_error_over_radius_seen {mean, max} over those
//   (absent when none was seen);
//   ends and junctions {truth, found} (counts; only truth when not found).
//   Matching: the mean distance from a truth harness's centerline samples to a found centerline
//   is the cost; pairs are taken greedily from the smallest cost up, one to one, up to
//   EvalParams::harness_match_max_distance_m. found_harnesses_unmatched: ids of the others.
// "cables" (OUT/cables.json of twin cables vs truth/cables.json of a before/after cell; cables matched
//   by name), one entry per cable and curve method: name, method, smoothness_per_mm, length_mm,
//   length_truth_mm, length_error_rel ((found - truth) / truth), chamfer_mm (as twin cables computed
//   them), truth_distance_mm {mean, max} (from each curve sample to the true centerline).
//   cables_not_found: truth cables without a curve. cable_registration {method,
//   translation_error_mm, rotation_error_deg}: the found T_before_after against the truth's.
// "timing_s": "fit" = the sum of fit.json robots[].time_s, the other stages from twin.json timing_s.
#pragma once

#include <filesystem>
#include <string>

namespace twin::app {

struct EvalParams {
  // A truth harness is matched to the found harness with the smallest mean distance from the
  // truth's centerline samples to the found centerline, if that mean is at most this (m).
  double harness_match_max_distance_m = 0.5;
};

// The report as a JSON document (2-space indent, ending in a newline). Throws InputError naming the
// file and the place for bad or inconsistent inputs, and for a truth file that an existing output
// needs but that is missing.
std::string evaluateOutputs(const std::filesystem::path& out_dir, const std::filesystem::path& truth_dir,
                            const EvalParams& params = {});

}  // namespace twin::app
