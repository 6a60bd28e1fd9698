// Harness segmentation throughput (harness-reconstruction-from-tls Sec. 7.2, Table 2: segmentation
// time from the candidate points): candidate points per second and the time of each step, at the
// true robot states of a `twin synth` folder, best of N runs. Not a test.
//
//   harness_segmentation_bench SOURCE_CELL.yaml SYNTH_DIR [runs]
//
// SOURCE_CELL.yaml gives the clamps (the scenario the folder was synthesized from); SYNTH_DIR holds
// truth/labels.ply (the scan points with their grids) and truth/state.json.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <thread>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "reconstruction/harness_segmentation.h"
#include "twin/core/cell_config.h"
#include "twin/core/clamp_model.h"
#include "twin/core/point_io.h"
#include "twin/core/robot_loader.h"

int main(int argc, char** argv) {
  using namespace twin;
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s SOURCE_CELL.yaml SYNTH_DIR [runs]\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[2];
  const int runs = argc > 3 ? std::max(1, std::atoi(argv[3])) : 5;
  try {
    const CellConfig cell = loadCellConfig(argv[1]);
    PointCloud scan = readPointCloud(dir / "truth/labels.ply");
    scan.label.clear();
    scan.instance.clear();
    std::ifstream f(dir / "truth/state.json");
    const auto state = nlohmann::json::parse(f);
    std::vector<RobotModel> models;
    for (const auto& r : state.at("robots")) models.push_back(loadRobotModel(r.at("urdf").get<std::string>()));
    std::vector<PosedRobot> robots;
    for (std::size_t r = 0; r < models.size(); ++r) {
      const auto& s = state.at("robots")[r];
      Eigen::Matrix4d T;
      for (int k = 0; k < 16; ++k) T(k / 4, k % 4) = s.at("T_world_base")[std::size_t(k)].get<double>();
      Eigen::VectorXd q(models[r].dof());
      const auto names = models[r].jointNames();
      for (int k = 0; k < models[r].dof(); ++k) q[k] = s.at("joints").at(names[std::size_t(k)]).at("rad").get<double>();
      robots.push_back({s.at("name").get<std::string>(), &models[r], Eigen::Isometry3d(T), q});
    }
    std::vector<std::filesystem::path> roots = {cell.folder};
    for (const auto& r : defaultClampRoots()) roots.push_back(r);
    std::vector<HarnessClamp> clamps;
    for (const ClampConfig& c : cell.clamps) {
      const ClampModel m = loadClampModel(c.model_file.empty() ? c.model : c.model_file.string(), roots);
      const int r = cell.robotIndex(c.robot);
      clamps.push_back(clampFromModel(c.name, r, models[std::size_t(r)].linkIndex(c.link), c.pose, m.mesh, m.bore_radius_m));
    }
    const SegmentationParams params = segmentationParamsFrom(cell.stage("segmentation"));
    // Wall time per step (best run) and the processor time of the whole stage (best run): on a
    // shared machine the latter over the core count tells what an idle machine would do.
    SegmentationDiagnostics best;
    best.total_s = 1e30;
    double best_cpu = 1e30;
    for (int k = 0; k < runs; ++k) {
      const std::clock_t c0 = std::clock();
      const SegmentationResult r = segmentHarnesses(scan, robots, clamps, params);
      best_cpu = std::min(best_cpu, double(std::clock() - c0) / CLOCKS_PER_SEC);
      if (r.diagnostics.total_s < best.total_s) best = r.diagnostics;
    }
    const double after = best.total_s - best.nearest_link_s;
    std::printf("%s: %zu points, %zu candidates (not link points), best of %d runs\n", cell.name.c_str(), best.points,
                best.candidate_points, runs);
    std::printf("  nearest link %.3f s | link points %.3f s | clamp points %.3f s | components %.3f s | classes %.3f s "
                "| environment noise %.3f s | total %.3f s\n",
                best.nearest_link_s, best.link_points_s, best.clamp_points_s, best.components_s, best.classification_s,
                best.environment_noise_s, best.total_s);
    std::printf("  %.2f M candidate points/s over the whole stage, %.2f M/s after the nearest-link distances\n",
                double(best.candidate_points) / best.total_s / 1e6, double(best.candidate_points) / after / 1e6);
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    std::printf("  processor time %.3f s: %.2f M candidate points/s per core, %.2f M/s on %u idle cores\n", best_cpu,
                double(best.candidate_points) / best_cpu / 1e6, double(best.candidate_points) * cores / best_cpu / 1e6,
                cores);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "harness_segmentation_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
