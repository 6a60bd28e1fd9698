// Every cell in scenarios/ synthesizes, and its truth holds up against an independent posing: the
// link points lie on the link meshes posed by FK from truth/state.json, every harness and clamp is
// seen, and the written cell.yaml loads again (twin info).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_paths.h"
#include "twin/core/closest_point.h"
#include "twin/core/kinematics.h"
#include "twin/core/point_io.h"
#include "twin/core/robot_loader.h"

namespace twin::test {
namespace {

namespace fs = std::filesystem;

class ScenarioCell : public ::testing::TestWithParam<std::string> {};

TEST_P(ScenarioCell, SynthesizesWithConsistentTruth) {
  const fs::path cell = sourceDir() / "scenarios" / GetParam() / "cell.yaml";
  const fs::path out = fs::temp_directory_path() / "twin_tests" / ("cell_" + GetParam() + "." + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cmd = twinBinary().string() + " -q synth " + cell.string() + " --out " + out.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string info = twinBinary().string() + " -q info " + (out / "cell.yaml").string() + " > /dev/null";
  EXPECT_EQ(std::system(info.c_str()), 0) << info;

  std::ifstream state_in(out / "truth/state.json");
  const auto state = nlohmann::json::parse(state_in);
  std::ifstream harness_in(out / "truth/harness.json");
  const auto harness = nlohmann::json::parse(harness_in);
  const auto& r = state["robots"][0];
  const RobotModel robot = loadRobotModel(r["urdf"].get<std::string>());
  Eigen::Matrix4d M;
  for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = r["T_world_base"][std::size_t(i)].get<double>();
  Eigen::Isometry3d base(M);
  Eigen::VectorXd q(robot.dof());
  for (int k = 0; k < robot.dof(); ++k) q[k] = r["joints"][robot.jointNames()[std::size_t(k)]]["rad"].get<double>();
  const auto T = forwardKinematics(robot, base, q);

  const PointCloud labels = readPointCloud(out / "truth/labels.ply");
  std::vector<int> per_harness(harness["harnesses"].size(), 0);
  int clamp_points = 0, checked = 0;
  double worst = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const int label = labels.label[i];
    if (label == int(PointLabel::kStaticHarness) || label == int(PointLabel::kDynamicHarness)) {
      ASSERT_GE(labels.instance[i], 0);
      ASSERT_LT(std::size_t(labels.instance[i]), per_harness.size());
      ++per_harness[std::size_t(labels.instance[i])];
    }
    clamp_points += label == int(PointLabel::kClamp);
    if (label != int(PointLabel::kLink) || i % 97 != 0) continue;
    const std::size_t link = std::size_t(labels.instance[i] % 1000);
    const Eigen::Vector3d p = T[link].inverse() * labels.positions[i].cast<double>();
    worst = std::max(worst, closestPointOnMesh(p, robot.links[link].visual.mesh).distance);
    ++checked;
  }
  EXPECT_GT(checked, 50);
  // Range noise is at most ~3 mm (1 sigma) in these cells; 5 sigma bounds every point.
  EXPECT_LT(worst, 0.016);
  for (std::size_t h = 0; h < per_harness.size(); ++h) EXPECT_GT(per_harness[h], 30) << "harness " << h << " unseen";
  std::ifstream cell_in(cell);
  const std::string cell_text((std::istreambuf_iterator<char>(cell_in)), std::istreambuf_iterator<char>());
  if (cell_text.find("clamps:") != std::string::npos) EXPECT_GT(clamp_points, 30);
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(AllCells, ScenarioCell,
                         ::testing::Values("demo", "demo_occluded", "kr210", "kr16", "ur10", "panda", "fanuc"));

}  // namespace
}  // namespace twin::test
