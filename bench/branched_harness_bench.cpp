// Branched harness reconstruction on a `twin synth` folder (harness-reconstruction-from-tls Sec. 6,
// issue 7): for every branched harness of the truth, its scan points (truth/labels.ply: label 3,
// instance = harness id) go through reconstructBranchedHarness, once with the clamps of the truth
// as ends and once without (the graph alone must find the ends), for both Reeb level functions
// (geodesic, the default, and the paper's PCA planes). Printed per run: ends and junctions found
// against the truth (counts, worst matched distance), centerline error (every reconstructed sample
// to the nearest truth branch), radius error relative to the truth radius there, surface distance
// of the scan points to the mesh, whether the mesh is closed, and the time of each stage.
// Not a test.
//
//   branched_harness_bench SYNTH_DIR
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tuple>

#include "reconstruction/branched_harness.h"
#include "twin/core/closest_point.h"
#include "twin/core/point_io.h"

namespace {

using namespace twin;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct TruthBranch {
  std::vector<Eigen::Vector3d> centerline;
  std::vector<double> radius;
};

Eigen::Vector3d point(const nlohmann::json& p) { return {p[0].get<double>(), p[1].get<double>(), p[2].get<double>()}; }

// Distance to the nearest truth branch and the truth radius there.
std::pair<double, double> nearestTruth(const Eigen::Vector3d& p, const std::vector<TruthBranch>& truth) {
  double best = 1e300, radius = 0.0;
  for (const TruthBranch& t : truth) {
    for (std::size_t i = 0; i + 1 < t.centerline.size(); ++i) {
      const Eigen::Vector3d ab = t.centerline[i + 1] - t.centerline[i];
      const double s = std::clamp((p - t.centerline[i]).dot(ab) / std::max(ab.squaredNorm(), 1e-30), 0.0, 1.0);
      const double d = (p - (t.centerline[i] + s * ab)).norm();
      if (d < best) best = d, radius = t.radius[i] + s * (t.radius[i + 1] - t.radius[i]);
    }
  }
  return {best, radius};
}

// Greedy nearest matching; the worst matched distance (inf when the counts differ).
double matchPoints(const std::vector<Eigen::Vector3d>& truth, const std::vector<Eigen::Vector3d>& found) {
  if (truth.size() != found.size()) return INFINITY;
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < truth.size(); ++i)
    for (std::size_t j = 0; j < found.size(); ++j) pairs.emplace_back((truth[i] - found[j]).norm(), i, j);
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> ti(truth.size()), fj(found.size());
  double worst = 0.0;
  for (const auto& [d, i, j] : pairs) {
    if (ti[i] || fj[j]) continue;
    ti[i] = fj[j] = true;
    worst = std::max(worst, d);
  }
  return worst;
}

void runOnce(const char* label, const PointCloud& cloud, const std::vector<std::size_t>& indices,
             const std::vector<HarnessEnd>& ends, const std::vector<TruthBranch>& truth,
             const std::vector<Eigen::Vector3d>& truth_ends, const std::vector<Eigen::Vector3d>& truth_junctions,
             ReebLevelFunction function, int rounds = 2) {
  BranchedParams bp;
  bp.reeb.function = function;
  bp.junction_rounds = rounds;
  BranchedHarnessDiagnostics d;
  const Clock::time_point t0 = Clock::now();
  const HarnessReconstruction r = reconstructBranchedHarness(cloud, indices, ends, HarnessReconstructionParams{}, bp, &d);
  const double total = since(t0);
  std::printf("  [%s, %s levels, %d junction rounds]\n", label,
              function == ReebLevelFunction::kGeodesic ? "geodesic" : "PCA-plane", rounds);
  if (!r.reconstructed) {
    std::printf("    not reconstructed: %s\n", r.failure.c_str());
    return;
  }
  std::printf("    ends %zu (truth %zu, worst %.1f mm), junctions %zu (truth %zu, worst %.1f mm), branches %zu\n",
              r.ends.size(), truth_ends.size(), 1000.0 * matchPoints(truth_ends, r.ends), r.junctions.size(),
              truth_junctions.size(), 1000.0 * matchPoints(truth_junctions, r.junctions), r.branches.size());
  double cmean = 0.0, cmax = 0.0, rmean = 0.0, rmin = 1e9, rmax = -1e9;
  std::size_t n = 0, m = 0;
  Eigen::Vector3d worst_at = Eigen::Vector3d::Zero();
  for (const HarnessBranch& b : r.branches) {
    for (std::size_t i = 0; i < b.centerline.size(); ++i) {
      const auto [dist, radius] = nearestTruth(b.centerline[i], truth);
      if (dist > cmax) worst_at = b.centerline[i];
      cmean += dist, cmax = std::max(cmax, dist), ++n;
      const double rel = b.radius_m[i] / radius - 1.0;
      rmean += rel, rmin = std::min(rmin, rel), rmax = std::max(rmax, rel), ++m;
    }
  }
  std::printf("    centerline error mean %.1f mm max %.1f mm; radius rel mean %+.3f min %+.3f max %+.3f; length %.3f m\n",
              1000.0 * cmean / double(std::max<std::size_t>(1, n)), 1000.0 * cmax,
              rmean / double(std::max<std::size_t>(1, m)), rmin, rmax, r.length_m);
  for (const HarnessBranch& b : r.branches) {
    std::printf("    branch (%.3f %.3f %.3f) -> (%.3f %.3f %.3f), %.3f m\n", b.centerline.front().x(), b.centerline.front().y(),
                b.centerline.front().z(), b.centerline.back().x(), b.centerline.back().y(), b.centerline.back().z(),
                b.arc_length_m.back());
  }
  std::printf("    worst centerline sample at (%.3f %.3f %.3f)\n", worst_at.x(), worst_at.y(), worst_at.z());
  double smean = 0.0, srms = 0.0;
  std::size_t sn = 0;
  const std::size_t stride = std::max<std::size_t>(1, indices.size() / 5000);
  for (std::size_t k = 0; k < indices.size(); k += stride) {
    const double s = closestPointOnMesh(cloud.positions[indices[k]].cast<double>(), r.mesh).distance;
    smean += s, srms += s * s, ++sn;
  }
  std::printf("    surface distance mean %.2f mm RMS %.2f mm; mesh %zu triangles, closed %s, failed unions %zu\n",
              1000.0 * smean / double(sn), 1000.0 * std::sqrt(srms / double(sn)), r.mesh.triangles.size(),
              d.mesh_closed ? "yes" : "no", d.failed_unions);
  std::printf("    Reeb nodes %zu edges %zu, boxes %zu (endpoint %zu), spurs %zu, bridges %zu, sections %zu/%zu\n",
              d.reeb_nodes, d.reeb_edges, d.boxes, d.endpoint_boxes, d.pruned_spurs, d.bridges, d.sections_fitted,
              d.sections);
  std::printf("    time: graph+tree %.3f s, radii %.3f s, mesh %.3f s, total %.3f s\n", d.graph_s, d.radius_s, d.mesh_s,
              total);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SYNTH_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  try {
    const PointCloud cloud = readPointCloud(dir / "truth/labels.ply");
    std::ifstream f(dir / "truth/harness.json");
    const auto doc = nlohmann::json::parse(f);
    for (const auto& h : doc.at("harnesses")) {
      if (!h.at("branched").get<bool>()) continue;
      const int id = h.at("id").get<int>();
      std::vector<TruthBranch> truth;
      for (const auto& b : h.at("branches")) {
        TruthBranch t;
        for (const auto& p : b.at("centerline")) t.centerline.push_back(point(p));
        for (const auto& r : b.at("radius")) t.radius.push_back(r.get<double>());
        truth.push_back(std::move(t));
      }
      std::vector<Eigen::Vector3d> truth_ends, truth_junctions;
      for (const auto& p : h.at("ends")) truth_ends.push_back(point(p));
      for (const auto& p : h.at("junctions")) truth_junctions.push_back(point(p));
      std::vector<HarnessEnd> clamps;
      for (const auto& e : truth_ends) clamps.push_back({e, Eigen::Vector3d::Zero(), ""});
      std::vector<std::size_t> indices;
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (cloud.label[i] == std::int32_t(PointLabel::kDynamicHarness) && cloud.instance[i] == id) indices.push_back(i);
      }
      std::printf("harness %d %s: %zu points, %zu truth branches, %zu ends, %zu junctions\n", id,
                  h.at("name").get<std::string>().c_str(), indices.size(), truth.size(), truth_ends.size(),
                  truth_junctions.size());
      for (ReebLevelFunction fn : {ReebLevelFunction::kGeodesic, ReebLevelFunction::kPcaPlanes}) {
        runOnce("clamps as ends", cloud, indices, clamps, truth, truth_ends, truth_junctions, fn);
        if (fn == ReebLevelFunction::kGeodesic) {
          runOnce("clamps as ends", cloud, indices, clamps, truth, truth_ends, truth_junctions, fn, 1);
          runOnce("clamps as ends", cloud, indices, clamps, truth, truth_ends, truth_junctions, fn, 0);
        }
        runOnce("no clamps", cloud, indices, {}, truth, truth_ends, truth_junctions, fn);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "branched_harness_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
