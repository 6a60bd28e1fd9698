// Colored ICP (ours, Park, Zhou, Koltun 2017) against plain point-to-plane ICP on the same clouds
// and the same coarse-to-fine schedule, side by side: time, iterations and pose error, with the
// time ratio. Not a test.
//   colored_icp_bench [SYNTH_DIR]
// Always: a flat textured board 0.5 m square, sampled twice (2 mm grid, 0.5 mm depth noise), the
// second copy 2 cm and 5 deg off. With SYNTH_DIR (the output of `twin synth scenarios/board/cell.yaml`):
// also its after.ply onto before.ply, against truth/cables.json's T_before_after.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <vector>

#include "reconstruction/colored_icp.h"
#include "reconstruction/point_to_plane_icp.h"
#include "twin/core/point_io.h"

namespace {

using twin::PointCloud;
using twin::RegistrationResult;

double texture(double x, double y) {
  double v = 0.55 + 0.2 * std::sin(2 * M_PI * x / 0.13 + 0.7) * std::cos(2 * M_PI * y / 0.17 - 0.3);
  const double blobs[5][3] = {{0.05, 0.08, 0.03}, {-0.11, -0.04, 0.04}, {0.12, -0.12, 0.025}, {-0.06, 0.13, 0.035}, {0.18, 0.15, 0.03}};
  for (const auto& b : blobs) v -= 0.3 * std::exp(-((x - b[0]) * (x - b[0]) + (y - b[1]) * (y - b[1])) / (b[2] * b[2]));
  return std::clamp(v, 0.0, 1.0);
}

PointCloud board(std::uint64_t seed, const Eigen::Isometry3d& T) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.001, 0.001);
  std::normal_distribution<double> depth(0.0, 0.0005), color(0.0, 2.0);
  PointCloud c;
  for (double x = -0.25; x <= 0.25; x += 0.002) {
    for (double y = -0.25; y <= 0.25; y += 0.002) {
      const Eigen::Vector3d p(x + jitter(rng), y + jitter(rng), depth(rng));
      const double v = texture(p.x(), p.y()) * 255.0;
      c.positions.push_back((T * p).cast<float>());
      twin::Rgb8 rgb;
      for (auto& ch : rgb) ch = std::uint8_t(std::clamp(std::lround(v + color(rng)), 0L, 255L));
      c.colors.push_back(rgb);
    }
  }
  return c;
}

struct Row {
  RegistrationResult result;
  double seconds = 0.0;  // median of the runs
};

template <class Run>
Row timed(Run run, int repeats) {
  std::vector<double> t;
  Row row;
  for (int k = 0; k < repeats; ++k) {
    row.result = run();
    t.push_back(row.result.seconds);
  }
  std::sort(t.begin(), t.end());
  row.seconds = t[t.size() / 2];
  return row;
}

void report(const char* scene, const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& truth,
            const std::vector<twin::RegistrationScale>& scales, int repeats) {
  twin::ColoredIcpParams cp;
  cp.scales = scales;
  twin::PointToPlaneIcpParams pp;
  pp.scales = scales;
  const Row colored = timed([&] { return twin::coloredIcp(source, target, Eigen::Isometry3d::Identity(), cp); }, repeats);
  const Row plane = timed([&] { return twin::pointToPlaneIcp(source, target, Eigen::Isometry3d::Identity(), pp); }, repeats);
  std::printf("\n%s: %zu source, %zu target points; voxels", scene, source.size(), target.size());
  for (const auto& s : scales) std::printf(" %.1f", s.voxel_m * 1e3);
  std::printf(" mm\n%-16s %10s %10s %18s %16s %12s\n", "method", "time [s]", "iterations", "translation [mm]",
              "rotation [deg]", "rmse [mm]");
  for (const auto& [name, row] : {std::pair<const char*, const Row&>{"colored ICP", colored}, {"point-to-plane", plane}}) {
    const Eigen::Isometry3d e = truth.inverse() * row.result.T_target_source;
    std::printf("%-16s %10.3f %10d %18.3f %16.4f %12.3f\n", name, row.seconds, row.result.iterations,
                e.translation().norm() * 1e3, Eigen::AngleAxisd(e.linear()).angle() * 180.0 / M_PI,
                row.result.scales.back().inlier_rmse_m * 1e3);
  }
  std::printf("time ratio colored / point-to-plane: %.2f\n", colored.seconds / std::max(plane.seconds, 1e-9));
}

}  // namespace

int main(int argc, char** argv) {
  const Eigen::Isometry3d offset = Eigen::Translation3d(0.014, -0.013, 0.004) *
                                   Eigen::AngleAxisd(5.0 * M_PI / 180.0, Eigen::Vector3d(0.08, -0.05, 1.0).normalized());
  const PointCloud target = board(1, Eigen::Isometry3d::Identity());
  const PointCloud source = board(2, offset.inverse());
  report("flat textured board, 2 cm / 5 deg off", source, target, offset, twin::coarseToFineSchedule(), 3);

  if (argc > 1) {
    const std::filesystem::path dir = argv[1];
    std::ifstream in(dir / "truth" / "cables.json");
    std::stringstream text;
    text << in.rdbuf();
    const nlohmann::json truth = nlohmann::json::parse(text.str());
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) T.matrix()(r, c) = truth["T_before_after"][std::size_t(4 * r + c)].get<double>();
    }
    const PointCloud before = twin::readPointCloud(dir / "before.ply");
    const PointCloud after = twin::readPointCloud(dir / "after.ply");
    report("assembly board (twin synth), after onto before", after, before, T, twin::coarseToFineSchedule(0.15), 1);
  } else {
    std::printf("\n(give the folder of `twin synth scenarios/board/cell.yaml` for the assembly board as well)\n");
  }
  return 0;
}
