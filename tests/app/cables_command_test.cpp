// `twin synth` of the assembly boards (scenarios/board/*.yaml) and `twin cables` on their before and
// after scans, end to end: the acceptance figures against the truth (recomputed here by
// brute force from the files), `twin eval`'s cables section agreeing with them, same bytes with any
// thread count, and bad input refused with one line naming the file and the place and no output.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_paths.h"
#include "twin/core/point_io.h"

namespace twin::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct CommandRun {
  int status;
  std::string out, err;
};

CommandRun runTwin(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = twinBinary().string() + " " + args + " > " + out.string() + " 2> " + err.string();
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, readFileBytes(out), readFileBytes(err)};
}

const char* kCables = "--cable blue=35,70,200 --cable green=40,160,70";

double segmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-30), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

std::vector<Eigen::Vector3d> points(const json& a) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : a) out.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  return out;
}

Eigen::Isometry3d pose16(const json& m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = m[std::size_t(4 * r + c)].get<double>();
  }
  return T;
}

// Scans a board scene, describes its cables and checks the acceptance figures against the
// truth, recomputed here by brute force from the files, and twin eval's cables section.
void checkBoardScene(const std::string& scene, const std::string& cables, std::size_t count) {
  const fs::path dir = scratchDir();
  const CommandRun synth = runTwin("synth " + (sourceDir() / "scenarios/board" / scene).string() + " --out " + (dir / "scan").string(), dir);
  ASSERT_EQ(synth.status, 0) << synth.err;
  const CommandRun run = runTwin("cables --before " + (dir / "scan/before.ply").string() + " --after " +
                                     (dir / "scan/after.ply").string() + " " + cables + " --out " + (dir / "cables").string(),
                                 dir);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("B-spline"), std::string::npos);  // the Table-1-like table
  const json truth = json::parse(readFileBytes(dir / "scan/truth/cables.json"));
  const json found = json::parse(readFileBytes(dir / "cables/cables.json"));
  ASSERT_EQ(truth["cables"].size(), count);
  ASSERT_EQ(found["cables"].size(), count);
  int crossings = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const json& t = truth["cables"][k];
    const json& c = found["cables"][k];
    crossings += t["crossings_over"].get<int>();
    ASSERT_EQ(c["name"], t["name"]);
    ASSERT_TRUE(c.contains("curves")) << c.dump();
    const std::vector<Eigen::Vector3d> axis = points(t["centerline"]);
    double truth_length = 0.0;
    for (std::size_t i = 1; i < axis.size(); ++i) truth_length += (axis[i] - axis[i - 1]).norm();
    EXPECT_NEAR(truth_length, t["length_m"].get<double>(), 1e-9);
    ASSERT_EQ(c["curves"].size(), 2u);
    for (const json& curve : c["curves"]) {
      const std::string what = c["name"].get<std::string>() + " " + curve["method"].get<std::string>();
      EXPECT_TRUE(fs::is_regular_file(dir / "cables" / curve["polyline"].get<std::string>())) << what;
      const std::vector<Eigen::Vector3d> s = points(curve["samples"]);
      double length = 0.0, sum = 0.0;
      for (std::size_t i = 1; i < s.size(); ++i) length += (s[i] - s[i - 1]).norm();
      for (const Eigen::Vector3d& p : s) {
        double d = 1e9;
        for (std::size_t i = 1; i < axis.size(); ++i) d = std::min(d, segmentDistance(p, axis[i - 1], axis[i]));
        sum += d;
      }
      const double mean_mm = sum / double(s.size()) * 1e3;
      // The acceptance figures: Chamfer <= 0.8 mm, length within 1 %, 0.5 mm mean from the centreline.
      EXPECT_LE(curve["chamfer_mm"].get<double>(), 0.8) << what;
      EXPECT_NEAR(curve["length_mm"].get<double>(), length * 1e3, 1e-6 * length * 1e3) << what;
      EXPECT_LT(std::abs(length / truth_length - 1.0), 0.01) << what << ": " << length * 1e3 << " mm";
      EXPECT_LE(mean_mm, 0.5) << what;
      // The surface points lie a radius off the axis: uncorrected, the paper's Chamfer sees it.
      EXPECT_GT(curve["chamfer_uncorrected_mm"].get<double>(), 0.5 * std::pow(t["radius_m"].get<double>() * 1e3, 2)) << what;
    }
  }
  EXPECT_GE(crossings, 1);  // one cable hides another somewhere
  // Colored ICP found the camera path's change.
  const Eigen::Isometry3d E = pose16(truth["T_before_after"]).inverse() * pose16(found["registration"]["T_before_after"]);
  EXPECT_LT(E.translation().norm(), 0.0005);
  EXPECT_LT(Eigen::AngleAxisd(E.linear()).angle(), 0.2 * M_PI / 180.0);
  EXPECT_EQ(found["registration"]["method"], "colored_icp");

  // twin eval: a cables[] entry per cable and method with the same figures.
  const CommandRun ev = runTwin("eval " + (dir / "cables").string() + " --truth " + (dir / "scan/truth").string(), dir);
  ASSERT_EQ(ev.status, 0) << ev.err;
  const json report = json::parse(ev.out);
  ASSERT_EQ(report["cables"].size(), 2 * count);
  for (const json& e : report["cables"]) {
    EXPECT_LE(e["truth_distance_mm"]["mean"].get<double>(), 0.5);
    EXPECT_LT(std::abs(e["length_error_rel"].get<double>()), 0.01);
    EXPECT_NEAR(e["length_error_rel"].get<double>(), e["length_mm"].get<double>() / e["length_truth_mm"].get<double>() - 1.0,
                1e-8);
  }
  EXPECT_TRUE(report["cables_not_found"].empty());
  EXPECT_LT(report["cable_registration"]["translation_error_mm"].get<double>(), 0.5);

  // cables.ply: the classified points, instance = cable index, in the before frame.
  const PointCloud classified = readPointCloud(dir / "cables/cables.ply");
  ASSERT_TRUE(classified.hasInstances());
  std::vector<std::size_t> per(count, 0);
  for (std::int32_t i : classified.instance) per[std::size_t(i)]++;
  for (std::size_t k = 0; k < count; ++k) EXPECT_EQ(per[k], found["cables"][k]["points"].get<std::size_t>());
}

TEST(CablesCommand, TwoCablesCrossingMeetTheAcceptanceFigures) {
  checkBoardScene("cell.yaml", kCables, 2);
}

TEST(CablesCommand, FourCablesCrossingTwelveTimesMeetTheAcceptanceFigures) {
  checkBoardScene("four_cables.yaml", std::string(kCables) + " --cable red=200,35,35 --cable yellow=220,200,40", 4);
}

TEST(CablesCommand, SameInputSameBytesWithAnyThreadCount) {
  const fs::path dir = scratchDir();
  const std::string cell = (sourceDir() / "scenarios/board/cell.yaml").string();
  const CommandRun a = runTwin("synth " + cell + " --out " + (dir / "scan").string(), dir);
  const CommandRun b = runTwin("--threads 1 synth " + cell + " --out " + (dir / "scan2").string(), dir);
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  for (const char* f : {"before.ply", "after.ply", "truth/cables.json", "truth/state.json"}) {
    EXPECT_EQ(readFileBytes(dir / "scan" / f), readFileBytes(dir / "scan2" / f)) << f;
  }
  // One thread against all of them, on the left third of the board (a third of the time).
  for (const char* f : {"before", "after"}) {
    const CommandRun c = runTwin(std::string("-q convert ") + (dir / "scan" / (std::string(f) + ".ply")).string() + " " +
                                     (dir / (std::string(f) + "_left.ply")).string() + " --crop-box -0.3,-0.2,-0.1,-0.08,0.2,0.1",
                                 dir);
    ASSERT_EQ(c.status, 0) << c.err;
  }
  const std::string args = "cables --before " + (dir / "before_left.ply").string() + " --after " +
                           (dir / "after_left.ply").string() + " " + kCables + " --out ";
  const CommandRun one = runTwin("--threads 1 " + args + (dir / "one").string(), dir);
  const CommandRun all = runTwin(args + (dir / "all").string(), dir);
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(all.status, 0) << all.err;
  for (const char* f : {"cables.json", "cables.ply", "curves/blue_bspline.obj", "curves/green_bezier.obj"}) {
    EXPECT_FALSE(readFileBytes(dir / "one" / f).empty()) << f;
    EXPECT_EQ(readFileBytes(dir / "one" / f), readFileBytes(dir / "all" / f)) << f;
  }
}

// Bad input: exit 2, one line on stderr naming the file (or the option) and the place, no output.
void expectRefused(const std::string& args, const std::vector<std::string>& mentions, const fs::path& dir,
                   const fs::path& out) {
  const CommandRun r = runTwin(args, dir);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const std::string& m : mentions) EXPECT_NE(r.err.find(m), std::string::npos) << m << " in: " << r.err;
  EXPECT_FALSE(fs::exists(out)) << args;
}

TEST(CablesCommand, RefusesBadInputWithOneLineAndNoOutput) {
  const fs::path dir = scratchDir();
  const fs::path out = dir / "out";
  // A coloured scan to pair with the broken ones, and a scan without colours.
  const fs::path good = dir / "good.ply";
  {
    PointCloud c;
    PointAttributes a;
    a.colors = true;
    c.resize(100, a);
    for (std::size_t i = 0; i < 100; ++i) {
      c.positions[i] = Eigen::Vector3f(0.001f * float(i), 0.0f, 0.0f);
      c.colors[i] = {200, 200, 200};
    }
    writePointCloud(good, c);
    c.colors.clear();
    writePointCloud(dir / "grey.ply", c);
  }
  std::ofstream(dir / "truncated.ply") << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                          "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                                          "end_header\n0 0 0 1 2 3\n0.1 0 0 1 2 3\n";
  const std::string after = " --after " + good.string() + " --out " + out.string();
  expectRefused("cables --before " + (dir / "missing.ply").string() + after + " --cable blue=35,70,200",
                {"missing.ply"}, dir, out);
  expectRefused("cables --before " + (dir / "grey.ply").string() + after + " --cable blue=35,70,200",
                {"grey.ply", "colour"}, dir, out);
  expectRefused("cables --before " + (dir / "truncated.ply").string() + after + " --cable blue=35,70,200",
                {"truncated.ply"}, dir, out);
  expectRefused("cables --before " + good.string() + after + " --cable blue=35,70", {"--cable blue=35,70", "2 colour"},
                dir, out);
  expectRefused("cables --before " + good.string() + after + " --cable blue=35,70,300", {"--cable blue=35,70,300", "300"},
                dir, out);
  expectRefused("cables --before " + good.string() + after + " --cable blue=35,70,200:0", {"tolerance"}, dir, out);
  expectRefused("cables --before " + good.string() + after + " --cable b=1,2,3 --cable b=4,5,6", {"a second cable"}, dir,
                out);
  expectRefused("cables --before " + good.string() + " --after " + good.string() + " --out " + dir.string() +
                    " --cable blue=35,70,200",
                {"--out", "good.ply"}, dir, dir / "never");

  // The board cell broken: the YAML line of what is wrong, nothing written.
  const std::string board = readFileBytes(sourceDir() / "scenarios/board/cell.yaml");
  ASSERT_FALSE(board.empty());
  auto broken = [&](const std::string& from, const std::string& to) {
    std::string y = board;
    const auto at = y.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) y.replace(at, from.size(), to);
    // The robot's URDF is relative to the scenario folder: point it there.
    const auto urdf = y.find("../../assets");
    if (urdf != std::string::npos) y.replace(urdf, 12, (sourceDir() / "assets").string());
    const fs::path p = dir / "board.yaml";
    std::ofstream(p) << y;
    return p.string();
  };
  expectRefused("synth " + broken("kind: stereo_depth", "kind: lidar") + " --out " + out.string(),
                {"board.yaml", "line", "stereo_depth"}, dir, out);
  expectRefused("synth " + broken("    radius_m: 0.0013\n", "    radius_m: 0.3\n") + " --out " + out.string(),
                {"board.yaml", "line", "radius"}, dir, out);
  expectRefused("synth " + broken("image: [424, 240]", "image: [424.5, 240]") + " --out " + out.string(),
                {"board.yaml", "line"}, dir, out);
}

}  // namespace
}  // namespace twin::test
