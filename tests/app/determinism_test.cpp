// Determinism of `twin synth` (DESIGN.md, "Conventions": same input and seed -> byte-identical
// outputs, also with another thread count). synth_test.cpp compares a few named files between the
// default thread count and one thread; this test pins both counts (1 and 2, so that it means the same
// on a 1-core machine), repeats the 2-thread run, and compares every file of the output tree, so that
// a new output file cannot escape the check.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include "test_paths.h"

namespace twin::test {
namespace {

namespace fs = std::filesystem;

// A small cell with everything that could depend on scheduling: a posed robot, clamps, a static
// pack, a dynamic rope (Bullet) and noisy scans from two stations.
std::string smallCell() {
  return R"(cell: determinism
seed: 11
robots:
  - name: r1
    urdf: )" + (sourceDir() / "assets/robots/ht_r6/ht_r6.urdf").string() + R"(
    base: {xyz: [0.05, 0, 0], rpy_deg: [0, 0, 3]}
truth:
  r1:
    joints_deg: {joint_a1: 10, joint_a2: -10, joint_a3: 15, joint_a4: 20, joint_a5: -30, joint_a6: 40}
clamps:
  - {name: c1, robot: r1, link: link_2, model: ring_clamp_50, pose: {xyz: [-0.209, -0.23, 0.95], rpy_deg: [0, -90, 0]}}
  - {name: c2, robot: r1, link: link_3, model: ring_clamp_50, pose: {xyz: [0.30, 0.0, 0.285], rpy_deg: [0, 8.9, 0]}}
harnesses:
  - {name: arm, kind: static, robot: r1, link: link_2, radius_m: 0.025, route: [[0, -0.37, 0.3], [-0.03, -0.37, 0.9]]}
  - {name: loop, kind: dynamic, from: c1, to: c2, length_m: 1.1, radius_m: 0.025}
environment:
  - {name: floor, box: {size: [6, 6, 0.02]}, pose: {xyz: [0, 0, -0.01]}}
scanner_stations:
  - {name: s1, pose: {xyz: [3.0, -2.0, 1.5]}, look_at: [0.3, 0, 1.2], azimuth_deg: [-35, 35], elevation_deg: [-35, 30], step_deg: 0.5}
  - {name: s2, pose: {xyz: [-2.5, 2.0, 1.8]}, look_at: [0.3, 0, 1.0], azimuth_deg: [-30, 30], elevation_deg: [-35, 30], step_deg: 0.5}
noise: {range_sigma_base_mm: 0.5, range_sigma_per_m_mm: 0.3, mixed_pixel_probability: 0.2}
)";
}

// Relative path -> bytes of every regular file below `root`.
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), root).string()] = readFileBytes(e.path());
  }
  return files;
}

int synth(const fs::path& cell, const fs::path& out, int threads) {
  const std::string cmd = twinBinary().string() + " -q --threads " + std::to_string(threads) + " synth " +
                          cell.string() + " --out " + out.string();
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(Determinism, SynthSameBytesWithOneAndTwoThreadsAndWhenRepeated) {
  const fs::path dir = scratchDir();
  const fs::path cell = dir / "cell.yaml";
  std::ofstream(cell) << smallCell();
  // Same folder name under different parents: files that name their folder compare equal.
  ASSERT_EQ(synth(cell, dir / "t1" / "out", 1), 0);
  ASSERT_EQ(synth(cell, dir / "t2" / "out", 2), 0);
  ASSERT_EQ(synth(cell, dir / "t2_again" / "out", 2), 0);

  const auto one = tree(dir / "t1" / "out");
  const auto two = tree(dir / "t2" / "out");
  const auto again = tree(dir / "t2_again" / "out");
  // The contract's files are there (docs/files.md), so the comparison is not of two empty trees.
  for (const char* f : {"cell.yaml", "scans/s1.ptx", "scans/s2.ptx", "truth/state.json", "truth/labels.ply",
                        "truth/harness.json", "truth/meshes/harness_1.stl"}) {
    EXPECT_EQ(one.count(f), 1u) << f;
  }
  ASSERT_EQ(one.size(), two.size());
  ASSERT_EQ(two.size(), again.size());
  for (const auto& [name, bytes] : one) {
    ASSERT_EQ(two.count(name), 1u) << name;
    EXPECT_TRUE(bytes == two.at(name)) << name << " differs between --threads 1 and --threads 2";
    EXPECT_TRUE(two.at(name) == again.at(name)) << name << " differs between two runs with --threads 2";
    EXPECT_FALSE(bytes.empty()) << name;
  }
}

}  // namespace
}  // namespace twin::test
