// The sections of `twin eval` that need the truth's points: segmentation scores and harness surface
// distances (harness-reconstruction-from-tls, Sec. 7.1 Table 1 and Sec. 7.3 Tables 3-4).
#include <map>
#include <string>

#include "reconstruction/accuracy_metrics.h"
#include "twin/app/internal/eval_sections.h"
#include "twin/core/error.h"
#include "twin/core/mesh_io.h"
#include "twin/core/point_io.h"

namespace twin::app {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

// The classes the report scores, in report order (PointLabel values, docs/files.md).
struct ReportClass {
  const char* key;
  PointLabel label;
};
constexpr ReportClass kClasses[] = {
    {"link", PointLabel::kLink},
    {"static_harness", PointLabel::kStaticHarness},
    {"dynamic_harness", PointLabel::kDynamicHarness},
    {"clamp", PointLabel::kClamp},
    {"environment", PointLabel::kEnvironment},
};

Json optionalNumber(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

void requireAttributes(const PointCloud& cloud, const fs::path& file, bool instances) {
  std::string missing;
  if (!cloud.hasGridIndex()) missing += " scan row col";
  if (!cloud.hasLabels()) missing += " label";
  if (instances && !cloud.hasInstances()) missing += " instance";
  if (!missing.empty()) {
    throw InputError(file.string(), "header", "vertex properties",
                     instances ? "x y z scan row col label instance" : "x y z scan row col label",
                     "no" + missing);
  }
}

// The index of the truth point in (scan, row, col), or -1.
std::int64_t truthPointAt(const PointCloud& truth, std::int32_t scan, std::int32_t row, std::int32_t col) {
  if (scan < 0 || std::size_t(scan) >= truth.scans.size()) return -1;
  const ScanGrid& g = truth.scans[std::size_t(scan)];
  if (row < 0 || row >= g.rows || col < 0 || col >= g.cols || g.cell_to_point.empty()) return -1;
  return g.pointAt(row, col);
}

std::int32_t harnessLabel(const HarnessRecord& h) {
  return std::int32_t(h.kind == "static" ? PointLabel::kStaticHarness : PointLabel::kDynamicHarness);
}

Json foundSummary(const HarnessRecord& f, double mean_distance_m) {
  Json j;
  j["id"] = f.id;
  j["kind"] = f.kind;
  j["branched"] = f.branched;
  j["mean_centerline_distance_mm"] = mean_distance_m * 1000.0;
  return j;
}

}  // namespace

PointCloud readTruthLabels(const fs::path& file) {
  PointCloud cloud = readPointCloud(file);
  requireAttributes(cloud, file, true);
  return cloud;
}

Json evalSegmentationSection(const fs::path& segmentation_file, const PointCloud& truth,
                             const fs::path& truth_labels_file) {
  const PointCloud found = readPointCloud(segmentation_file);
  requireAttributes(found, segmentation_file, false);
  // Labels are small integers (-1 .. 5): count them in a dense table, hand the rest to the map.
  constexpr std::int32_t kLo = -1, kHi = 15;
  std::vector<std::int64_t> dense(std::size_t((kHi - kLo + 1) * (kHi - kLo + 1)), 0);
  LabelConfusion confusion;
  for (std::size_t i = 0; i < found.size(); ++i) {
    const std::int64_t t = truthPointAt(truth, found.scan_index[i], found.row[i], found.col[i]);
    if (t < 0) {
      throw InputError(segmentation_file.string(), "point " + std::to_string(i), "scan/row/col",
                       "a cell that " + truth_labels_file.filename().string() + " has a point in",
                       "scan " + std::to_string(found.scan_index[i]) + ", row " + std::to_string(found.row[i]) +
                           ", col " + std::to_string(found.col[i]) + ", which the truth lacks");
    }
    const std::int32_t tl = truth.label[std::size_t(t)], fl = found.label[i];
    if (tl >= kLo && tl <= kHi && fl >= kLo && fl <= kHi) {
      ++dense[std::size_t((tl - kLo) * (kHi - kLo + 1) + (fl - kLo))];
    } else {
      confusion.add(tl, fl);
    }
  }
  for (std::int32_t tl = kLo; tl <= kHi; ++tl) {
    for (std::int32_t fl = kLo; fl <= kHi; ++fl) {
      const std::int64_t n = dense[std::size_t((tl - kLo) * (kHi - kLo + 1) + (fl - kLo))];
      if (n > 0) confusion.add(tl, fl, n);
    }
  }
  Json classes = Json::object();
  for (const ReportClass& c : kClasses) {
    const auto s = classScores(confusion, std::int32_t(c.label));
    if (!s) continue;  // neither true nor predicted anywhere: absent
    Json j;
    j["precision"] = optionalNumber(s->precision);
    j["recall"] = optionalNumber(s->recall);
    j["f1"] = s->f1;
    j["tp"] = s->tp;
    j["fp"] = s->fp;
    j["fn"] = s->fn;
    classes[c.key] = j;
  }
  Json out;
  out["points"] = found.size();
  out["truth_points"] = truth.size();
  out["classes"] = classes;
  return out;
}

HarnessSection evalHarnessSection(const std::vector<HarnessRecord>& truth, const std::vector<HarnessRecord>& found,
                                  const fs::path& twin_file, const PointCloud* truth_labels,
                                  const EvalParams& params) {
  std::vector<std::vector<CenterlineBranch>> truth_lines, found_lines;
  for (const HarnessRecord& h : truth) truth_lines.push_back(h.branches);
  for (const HarnessRecord& h : found) found_lines.push_back(h.branches);
  const std::vector<HarnessMatch> matches = matchHarnesses(truth_lines, found_lines, params.harness_match_max_distance_m);

  // The truth's harness points by (label, instance), gathered in one pass.
  std::map<std::pair<std::int32_t, std::int32_t>, std::vector<Eigen::Vector3f>> harness_points;
  if (truth_labels) {
    for (std::size_t i = 0; i < truth_labels->size(); ++i) {
      const std::int32_t label = truth_labels->label[i];
      if (label == std::int32_t(PointLabel::kStaticHarness) || label == std::int32_t(PointLabel::kDynamicHarness)) {
        harness_points[{label, truth_labels->instance[i]}].push_back(truth_labels->positions[i]);
      }
    }
  }

  HarnessSection out;
  std::vector<bool> used(found.size(), false);
  for (const HarnessMatch& m : matches) {
    const HarnessRecord& t = truth[m.truth];
    Json j;
    j["id"] = t.id;
    j["name"] = t.name;
    j["kind"] = t.kind;
    j["branched"] = t.branched;
    if (!m.found) {
      j["found"] = nullptr;
      j["ends"] = Json{{"truth", t.ends}};
      j["junctions"] = Json{{"truth", t.junctions}};
      out.harnesses.push_back(j);
      continue;
    }
    const HarnessRecord& f = found[*m.found];
    used[*m.found] = true;
    j["found"] = foundSummary(f, m.mean_distance_m);

    const auto radius = summarize(radiusErrorsRelative(t.branches, f.branches));
    j["radius_error_rel"] = Json{{"mean", radius->mean}, {"min", radius->min}, {"max", radius->max}};

    if (f.mesh) {
      if (!fs::is_regular_file(*f.mesh)) {
        throw InputError(twin_file.string(), f.where + ".mesh", "", "an existing mesh file", f.mesh->string());
      }
      if (!truth_labels) throw InternalError("eval: truth labels not read for a harness with a mesh");
      const auto it = harness_points.find({harnessLabel(t), std::int32_t(t.id)});
      if (it != harness_points.end()) {
        const Mesh mesh = importMesh(*f.mesh).mesh;
        const auto d = summarize(pointToMeshDistances(it->second, mesh));
        j["surface_distance_mm"] =
            Json{{"mean", d->mean * 1000.0}, {"rms", d->rms * 1000.0}, {"max", d->max * 1000.0}, {"points", d->count}};
      }
      // No truth point of this harness (fully occluded): no surface figure.
    }

    const std::vector<double> errors = centerlineErrorsOverRadius(t.branches, f.branches);
    const auto over = summarize(errors);
    j["centerline_error_over_radius"] = Json{{"mean", over->mean}, {"max", over->max}};
    // The same over the samples the scan saw, and how many it saw (none: no figure).
    if (truth_labels) {
      const auto it = harness_points.find({harnessLabel(t), std::int32_t(t.id)});
      const std::vector<bool> seen =
          seenCenterlineSamples(t.branches, it != harness_points.end() ? it->second : std::vector<Eigen::Vector3f>{});
      if (seen.size() != errors.size()) throw InternalError("eval: seen samples and centerline errors differ in count");
      std::vector<double> seen_errors;
      for (std::size_t i = 0; i < errors.size(); ++i) {
        if (seen[i]) seen_errors.push_back(errors[i]);
      }
      j["seen_fraction"] = double(seen_errors.size()) / double(errors.size());
      if (const auto seen_stats = summarize(seen_errors)) {
        j["centerline_error_over_radius_seen"] = Json{{"mean", seen_stats->mean}, {"max", seen_stats->max}};
      }
    }
    j["ends"] = Json{{"truth", t.ends}, {"found", f.ends}};
    j["junctions"] = Json{{"truth", t.junctions}, {"found", f.junctions}};
    out.harnesses.push_back(j);
  }
  for (std::size_t k = 0; k < found.size(); ++k) {
    if (!used[k]) out.unmatched_found.push_back(found[k].id);
  }
  return out;
}

}  // namespace twin::app
