// Determinism of `twin build` and `twin check` (DESIGN.md "Conventions": same input and seed ->
// the same output bytes, with any thread count). The small demo cell is built with --threads 1 and
// with --threads 2 and a short program is checked on each twin with the same thread counts; every
// file of both output trees must be byte-identical once the wall-clock timings (and nothing else)
// are taken out of the JSON files. A scheduling-dependent result (a parallel reduction in another
// order, a race) shows as a difference between the two runs, whichever of the two it comes from.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "small_demo_cell.h"
#include "test_paths.h"

namespace twin::test {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

int runTwin(const std::string& args, const fs::path& log, const fs::path& cwd = {}) {
  const std::string cd = cwd.empty() ? "" : "cd " + cwd.string() + " && ";
  const std::string cmd = cd + twinBinary().string() + " " + args + " > " + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// The keys that hold wall-clock seconds (docs/files.md): fit.json time_s and coarse_time_s,
// twin.json and report.json timing_s. Erased wherever they are; counted so that the test knows
// it erased what it meant to.
std::size_t eraseWallClock(Json& j) {
  static const std::set<std::string> kWallClock = {"time_s", "coarse_time_s", "timing_s"};
  std::size_t erased = 0;
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      if (kWallClock.count(it.key())) {
        it = j.erase(it);
        ++erased;
      } else {
        erased += eraseWallClock(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (Json& e : j) erased += eraseWallClock(e);
  }
  return erased;
}

struct Tree {
  std::map<std::string, std::string> files;  // relative path -> bytes (JSON without wall clock)
  std::size_t wall_clock_keys = 0;
};

Tree readTree(const fs::path& root) {
  Tree t;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const std::string name = fs::relative(e.path(), root).string();
    std::string bytes = readFileBytes(e.path());
    if (e.path().extension() == ".json") {
      Json j = Json::parse(bytes);
      t.wall_clock_keys += eraseWallClock(j);
      bytes = j.dump(1);
    }
    t.files[name] = bytes;
  }
  return t;
}

void expectSameTrees(const fs::path& a, const fs::path& b, const std::vector<std::string>& must_have) {
  const Tree ta = readTree(a), tb = readTree(b);
  for (const std::string& f : must_have) EXPECT_EQ(ta.files.count(f), 1u) << a / f;
  EXPECT_GT(ta.wall_clock_keys, 0u) << a;
  ASSERT_EQ(ta.files.size(), tb.files.size()) << a << " vs " << b;
  for (const auto& [name, bytes] : ta.files) {
    ASSERT_EQ(tb.files.count(name), 1u) << name;
    EXPECT_FALSE(bytes.empty()) << name;
    EXPECT_TRUE(bytes == tb.files.at(name)) << name << " differs between --threads 1 and --threads 2";
  }
}

// A short move from the demo's program start: the arm swings its dress packs past the fixture, so
// the ropes and the clearance sampling both have work to do.
constexpr const char* kShortProgram = R"(program: short_move
robot: r1
velocity: 0.5
acceleration: 0.8
start_deg: {joint_a1: 20, joint_a2: -25, joint_a3: 20, joint_a4: 35, joint_a5: -40, joint_a6: 60}
steps:
  - ptp: {joint_a1: 14, joint_a2: -15, joint_a5: -20}
    label: nudge
)";

TEST(PipelineDeterminism, BuildAndCheckSameBytesWithOneAndTwoThreads) {
  const fs::path dir = scratchDir();
  std::ofstream(dir / "cell.yaml") << smallDemoCellYaml();
  std::ofstream(dir / "short.yaml") << kShortProgram;
  ASSERT_EQ(runTwin("-q synth " + (dir / "cell.yaml").string() + " --out " + (dir / "synth").string(), dir / "synth.log"), 0)
      << readFileBytes(dir / "synth.log");
  for (int threads : {1, 2}) {
    const std::string t = std::to_string(threads);
    // Same folder name under different parents: files that name their own folder compare equal.
    const fs::path twin = dir / ("t" + t) / "twin";
    ASSERT_EQ(runTwin("-q --threads " + t + " build " + (dir / "synth/cell.yaml").string() + " --out " + twin.string(),
                      dir / ("build" + t + ".log")),
              0)
        << readFileBytes(dir / ("build" + t + ".log"));
    // check exits 0 with or without events (no --fail-on-interference). The report names the
    // twin folder as given: relative, from inside tN, so that both runs give it the same name.
    ASSERT_EQ(runTwin("-q --threads " + t + " check twin --program ../short.yaml --out check",
                      dir / ("check" + t + ".log"), dir / ("t" + t)),
              0)
        << readFileBytes(dir / ("check" + t + ".log"));
  }
  expectSameTrees(dir / "t1/twin", dir / "t2/twin",
                  {"fit.json", "candidates.ply", "segmentation.ply", "segments.json", "twin.json", "robot_twin.urdf",
                   "environment.ply", "scene.glb"});
  expectSameTrees(dir / "t1/check", dir / "t2/check", {"report.json", "clearance.csv", "report.html"});
}

}  // namespace
}  // namespace twin::test
