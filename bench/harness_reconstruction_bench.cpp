// Dynamic harness reconstruction on a `twin synth` folder (harness-reconstruction-from-tls Sec.
// 7.3, Tables 3-4): for every unbranched harness of the truth, its scan points (label 3 dynamic, 2 static,
// instance = harness id, from truth/labels.ply) and its clamp ends (truth/harness.json) go through
// reconstructHarness; printed per harness: the time of each stage, the radius error (relative, over
// the reconstructed centerline against the truth radius at the nearest truth point), the
// centerline error over the radius, the surface distance of the scan points to the mesh, and the
// radius error of the three section-radius estimators side by side (the choice of ransac_circle.h).
// Then the centerline is compared with CGAL's mean curvature flow skeleton
// (Mean_curvature_flow_skeletonization) of the same points' surface - an alpha wrap
// (CGAL::alpha_wrap_3) of the points, since the skeleton needs a closed mesh - on quality and time.
// Not a test.
//
//   harness_reconstruction_bench SYNTH_DIR [--no-skeleton]
// The skeletonization solves its sparse systems with Eigen (CGAL::Eigen3 support).
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED 1
#endif
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mean_curvature_flow_skeletonization.h>
#include <CGAL/extract_mean_curvature_flow_skeleton.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <queue>

#include "reconstruction/harness_reconstruction.h"
#include "twin/core/closest_point.h"
#include "twin/core/point_io.h"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Truth {
  std::vector<Eigen::Vector3d> centerline;
  std::vector<double> radius;
};

// Distance to the truth polyline and the truth radius there.
std::pair<double, double> nearestTruth(const Eigen::Vector3d& p, const Truth& t) {
  double best = 1e300, radius = t.radius.front();
  for (std::size_t i = 0; i + 1 < t.centerline.size(); ++i) {
    const Eigen::Vector3d ab = t.centerline[i + 1] - t.centerline[i];
    const double s = std::clamp((p - t.centerline[i]).dot(ab) / std::max(ab.squaredNorm(), 1e-30), 0.0, 1.0);
    const double d = (p - (t.centerline[i] + s * ab)).norm();
    if (d < best) {
      best = d;
      radius = t.radius[i] + s * (t.radius[i + 1] - t.radius[i]);
    }
  }
  return {best, radius};
}

struct Stats {
  double mean = 0.0, min = 1e300, max = -1e300, rms = 0.0;
  std::size_t n = 0;
  void add(double v) {
    mean += v, rms += v * v, min = std::min(min, v), max = std::max(max, v), ++n;
  }
  void finish() {
    if (n) mean /= double(n), rms = std::sqrt(rms / double(n));
  }
};

// Radius error (rel) and centerline error (over the truth radius) of a branch, over the samples
// lying along the scanned truth (clamp extensions measured as well: they are part of the twin).
void branchErrors(const twin::HarnessBranch& b, const Truth& t, Stats& radius, Stats& centre) {
  for (std::size_t i = 0; i < b.centerline.size(); ++i) {
    const auto [d, r] = nearestTruth(b.centerline[i], t);
    centre.add(d / r);
    radius.add(b.radius_m[i] / r - 1.0);
  }
  radius.finish();
  centre.finish();
}

// The longest path (by length) of the skeleton graph: two Dijkstra sweeps.
template <class Graph>
std::vector<Eigen::Vector3d> longestSkeletonPath(const Graph& g) {
  const std::size_t n = boost::num_vertices(g);
  auto point = [&](std::size_t v) {
    const auto& p = g[v].point;
    return Eigen::Vector3d(p.x(), p.y(), p.z());
  };
  auto sweep = [&](std::size_t from, std::vector<std::size_t>& parent) {
    std::vector<double> dist(n, 1e300);
    parent.assign(n, n);
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
    dist[from] = 0.0;
    q.push({0.0, from});
    while (!q.empty()) {
      const auto [d, v] = q.top();
      q.pop();
      if (d > dist[v]) continue;
      for (auto [e, end] = boost::out_edges(v, g); e != end; ++e) {
        const std::size_t w = boost::target(*e, g);
        const double nd = d + (point(v) - point(w)).norm();
        if (nd < dist[w]) dist[w] = nd, parent[w] = v, q.push({nd, w});
      }
    }
    std::size_t far = from;
    for (std::size_t v = 0; v < n; ++v)
      if (dist[v] < 1e300 && dist[v] > dist[far]) far = v;
    return far;
  };
  std::vector<std::size_t> parent;
  if (n == 0) return {};
  const std::size_t a = sweep(0, parent);
  const std::size_t b = sweep(a, parent);
  std::vector<Eigen::Vector3d> path;
  for (std::size_t v = b; v != n; v = parent[v]) path.push_back(point(v));
  return path;
}

void skeletonComparison(const std::vector<Eigen::Vector3d>& points, const Truth& truth) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using SM = CGAL::Surface_mesh<K::Point_3>;
  const Clock::time_point t0 = Clock::now();
  std::vector<K::Point_3> input;
  for (const auto& p : points) input.emplace_back(p.x(), p.y(), p.z());
  SM wrap;
  // alpha about a third of the radius keeps the tube's shape; the offset is the noise scale.
  const double alpha = std::max(0.006, truth.radius.front() / 3.0), offset = 0.002;
  CGAL::alpha_wrap_3(input, alpha, offset, wrap);
  const double wrap_s = since(t0);
  const Clock::time_point t1 = Clock::now();
  using Skeletonization = CGAL::Mean_curvature_flow_skeletonization<SM>;
  Skeletonization::Skeleton skeleton;
  try {
    CGAL::extract_mean_curvature_flow_skeleton(wrap, skeleton);
  } catch (const std::exception& e) {
    std::printf("    MCF skeleton: failed (%s)\n", e.what());
    return;
  }
  const double mcf_s = since(t1);
  const std::vector<Eigen::Vector3d> path = longestSkeletonPath(skeleton);
  Stats centre;
  for (const auto& p : path) {
    const auto [d, r] = nearestTruth(p, truth);
    centre.add(d / r);
  }
  centre.finish();
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  std::printf("    MCF skeleton (alpha wrap %zu faces %.2f s + skeleton %.2f s): %zu skeleton vertices, longest path %zu "
              "vertices %.3f m; centerline err/r mean %.3f max %.3f\n",
              std::size_t(wrap.number_of_faces()), wrap_s, mcf_s, std::size_t(boost::num_vertices(skeleton)), path.size(),
              length, centre.mean, centre.max);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace twin;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SYNTH_DIR [--no-skeleton]\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  const bool skeleton = !(argc > 2 && std::strcmp(argv[2], "--no-skeleton") == 0);
  try {
    const PointCloud cloud = readPointCloud(dir / "truth/labels.ply");
    std::ifstream f(dir / "truth/harness.json");
    const auto doc = nlohmann::json::parse(f);
    std::printf("%s: %zu points\n", dir.string().c_str(), cloud.size());
    for (const auto& h : doc.at("harnesses")) {
      const std::string kind = h.at("kind").get<std::string>();
      if (h.at("branched").get<bool>()) continue;  // issue 7
      const bool dynamic = kind == "dynamic";
      const std::int32_t label = std::int32_t(dynamic ? PointLabel::kDynamicHarness : PointLabel::kStaticHarness);
      const int id = h.at("id").get<int>();
      Truth truth;
      for (const auto& p : h.at("branches")[0].at("centerline"))
        truth.centerline.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
      for (const auto& r : h.at("branches")[0].at("radius")) truth.radius.push_back(r.get<double>());
      std::vector<std::size_t> indices;
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (cloud.label[i] == label && cloud.instance[i] == id) indices.push_back(i);
      }
      // Dynamic: the clamp bore centres are the truth ends; static pieces have no clamps.
      std::vector<HarnessEnd> ends;
      const auto& e = h.at("ends");
      if (dynamic) for (std::size_t k : {std::size_t(0), e.size() - 1}) {
        HarnessEnd end;
        end.point = Eigen::Vector3d(e[k][0].get<double>(), e[k][1].get<double>(), e[k][2].get<double>());
        ends.push_back(end);
      }
      std::printf("%s harness %d %s: %zu points, truth length %.3f m, radius %.1f mm\n", kind.c_str(), id,
                  h.at("name").get<std::string>().c_str(), indices.size(), h.at("length_m").get<double>(),
                  1000.0 * truth.radius.front());
      auto run = [&](const HarnessReconstructionParams& p) {
        return dynamic ? reconstructHarness(cloud, indices, ends, p) : reconstructStaticHarness(cloud, indices, p);
      };
      const Clock::time_point t0 = Clock::now();
      const HarnessReconstruction r = run(HarnessReconstructionParams{});
      const double total = since(t0);
      if (!r.reconstructed) {
        std::printf("    not reconstructed: %s\n", r.failure.c_str());
        continue;
      }
      if (r.branches.empty()) {
        std::printf("    %s\n", r.failure.c_str());
        continue;
      }
      const auto& d = r.diagnostics;
      std::printf("    time: centerline %.3f s, radius %.3f s, sweep %.3f s, total %.3f s\n", d.centerline_s, d.radius_s,
                  d.sweep_s, total);
      std::printf("    component %zu/%zu points, %zu OBB leaves, %zu polyline centres, sections %zu fitted of %zu, "
                  "length %.3f m\n",
                  d.component_points, d.points, d.obb_leaves, d.polyline_centres, d.sections_fitted, d.sections,
                  r.length_m);
      Stats radius, centre;
      branchErrors(r.branches[0], truth, radius, centre);
      std::size_t interpolated = 0;
      for (bool b : r.branches[0].interpolated) interpolated += b ? 1 : 0;
      std::printf("    radius error rel mean %+.4f min %+.4f max %+.4f; centerline err/r mean %.3f max %.3f; "
                  "interpolated %zu/%zu\n",
                  radius.mean, radius.min, radius.max, centre.mean, centre.max, interpolated,
                  r.branches[0].interpolated.size());
      {  // where the radius is smallest against the truth: inside a fitted span or a guessed one
        const HarnessBranch& b = r.branches[0];
        std::size_t worst = 0;
        double worst_err = 1e300;
        for (std::size_t i = 0; i < b.centerline.size(); ++i) {
          const double err = b.radius_m[i] / nearestTruth(b.centerline[i], truth).second - 1.0;
          if (err < worst_err) worst_err = err, worst = i;
        }
        std::printf("    smallest radius error %+.4f at arc %.3f of %.3f m (%s)\n", worst_err, b.arc_length_m[worst],
                    b.arc_length_m.back(), b.interpolated[worst] ? "interpolated" : "fitted");
      }
      Stats surface;
      const std::size_t stride = std::max<std::size_t>(1, indices.size() / 20000);
      for (std::size_t k = 0; k < indices.size(); k += stride) {
        surface.add(closestPointOnMesh(cloud.positions[indices[k]].cast<double>(), r.mesh).distance);
      }
      surface.finish();
      std::printf("    surface distance (scan points to mesh) mean %.2f mm RMS %.2f mm max %.2f mm; mesh %zu triangles\n",
                  1000.0 * surface.mean, 1000.0 * surface.rms, 1000.0 * surface.max, r.mesh.triangles.size());
      for (auto [name, est] : {std::pair{"fit", SectionRadiusEstimator::kFit},
                               std::pair{"quantile 0.9", SectionRadiusEstimator::kQuantile},
                               std::pair{"farthest", SectionRadiusEstimator::kFarthest}}) {
        for (double z : {0.0, 2.0}) {
          HarnessReconstructionParams p;
          p.radius_estimator = est;
          p.radius_confidence_z = z;
          const HarnessReconstruction v = run(p);
          if (!v.reconstructed) continue;
          Stats vr, vc;
          branchErrors(v.branches[0], truth, vr, vc);
          std::printf("    estimator %-12s z %.0f (+%.1f %% margin): radius rel mean %+.4f min %+.4f max %+.4f\n", name, z,
                      100.0 * p.radius_margin, vr.mean, vr.min,
                      vr.max);
        }
      }
      if (skeleton) {
        std::vector<Eigen::Vector3d> pts;
        for (std::size_t i : indices) pts.push_back(cloud.positions[i].cast<double>());
        skeletonComparison(pts, truth);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "harness_reconstruction_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
