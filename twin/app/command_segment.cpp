// `twin segment CELL --out DIR`: harness segmentation (harness-reconstruction-from-tls, Sec. 4) of
// the cell's scans at the robot states of DIR/fit.json (the articulated fit runs first when DIR has
// none, and writes fit.json and candidates.ply there too; exit 1 if it did not converge): DIR/segmentation.ply (every scan point with
// scan, row, col, label, instance; the grids in the header) and DIR/segments.json (per segment: id,
// kind, parent robot and link of a static one, the clamps and their links of a dynamic one, point
// count, unknown_ends). The folder is replaced as a whole when both files are complete: the rest of
// what DIR holds (fit.json, scans, truth) is carried over by hard links (copies where the file
// system has none), so an error leaves DIR as it was.
#include <chrono>
#include <cstdio>
#include <memory>
#include <set>

#include "twin/app/internal/cell_inputs.h"
#include "twin/app/internal/command.h"
#include "twin/app/internal/fit_stage.h"
#include "twin/app/internal/segmentation_stage.h"
#include "twin/app/output_folder.h"
#include "twin/core/atomic_file.h"
#include "twin/core/error.h"
#include "twin/core/point_io.h"

namespace twin::app {
namespace {
namespace fs = std::filesystem;

struct SegmentOptions {
  std::string cell;
  std::string out;
  std::vector<std::string> package_path;
};

constexpr const char* kSegmentationFile = "segmentation.ply";
constexpr const char* kSegmentsFile = "segments.json";

// Everything in `from` except the files this command writes, into `to`.
void carryOver(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (!fs::is_directory(from, ec)) return;
  for (const fs::directory_entry& e : fs::directory_iterator(from)) {
    const std::string name = e.path().filename().string();
    if (name == kSegmentationFile || name == kSegmentsFile) continue;
    const fs::path dst = to / name;
    fs::copy(e.path(), dst, fs::copy_options::recursive | fs::copy_options::create_hard_links, ec);
    if (ec) {
      ec.clear();
      fs::remove_all(dst, ec);
      fs::copy(e.path(), dst, fs::copy_options::recursive | fs::copy_options::copy_symlinks, ec);
    }
    if (ec) throw InputError(e.path().string(), "", "output folder", "a file that can be carried over", ec.message());
  }
}

int runSegment(const SegmentOptions& o, const GlobalOptions& global) {
  const auto t0 = std::chrono::steady_clock::now();
  const CellConfig cell = loadCellConfig(o.cell);
  const fs::path out(o.out);
  const fs::path existing_fit = out / "fit.json";
  const bool run_fit = !fs::is_regular_file(existing_fit);
  const SegmentationParams params = readSegmentationParams(cell);
  const FitStageParams fit_params = readFitStageParams(cell);
  const std::vector<RobotModel> robots = loadCellRobots(cell, o.package_path);
  const std::vector<HarnessClamp> clamps = cellClamps(cell, robots);
  std::vector<fs::path> inputs = {cell.file};
  if (!run_fit) inputs.push_back(existing_fit);
  for (const ScanInput& s : cell.scans) inputs.push_back(s.file);
  for (const char* f : {kSegmentationFile, kSegmentsFile}) checkOutputIsNotInput(out / f, inputs);
  // An existing fit.json is checked before the scans are read, so that a bad one fails at once.
  std::vector<PosedRobot> posed;
  if (!run_fit) posed = posedRobotsFromFit(existing_fit, cell, robots);
  const PointCloud scan = loadCellScans(cell, global.quiet);
  OutputFolder folder(out);
  carryOver(folder.target(), folder.staging());
  // Without fit.json the articulated fit runs first and its files join the run folder.
  bool fit_converged = true;
  if (run_fit) {
    const FitStageResult fit = runFitStage(cell, robots, scan, fit_params, global.quiet);
    fit_converged = fit.allConverged();
    writePointCloud(folder.staging() / "candidates.ply",
                    harnessCandidates(scan, robots, fit, fit_params.link_distance_m, nullptr));
    writeFileAtomically(folder.staging() / "fit.json", fitJson(cell, robots, fit));
  }
  if (run_fit) posed = posedRobotsFromFit(folder.staging() / "fit.json", cell, robots);
  const SegmentationResult result = segmentHarnesses(scan, posed, clamps, params);
  const SegmentationDiagnostics& d = result.diagnostics;
  if (!global.quiet) {
    std::fprintf(stderr,
                 "twin segment: %zu points, %zu candidates, %zu components; nearest link %.2f s, link points %.2f s, "
                 "clamps %.2f s, components %.2f s, classes %.2f s, environment noise %.2f s\n",
                 d.points, d.candidate_points, d.components, d.nearest_link_s, d.link_points_s, d.clamp_points_s,
                 d.components_s, d.classification_s, d.environment_noise_s);
  }

  writePointCloud(folder.staging() / kSegmentationFile, segmentationCloud(scan, result));
  writeFileAtomically(folder.staging() / kSegmentsFile, segmentsJson(cell, robots, clamps, result));
  folder.commit();

  if (!global.quiet) {
    std::size_t fixed = 0, hanging = 0, unknown = 0;
    for (const HarnessSegment& s : result.segments) {
      (s.kind == HarnessSegment::Kind::kStatic ? fixed : hanging) += 1;
      unknown += s.unknown_ends ? 1 : 0;
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("twin segment: %s -> %s: %zu static and %zu dynamic segments (%zu with unknown ends), %.1f s\n",
                o.cell.c_str(), folder.target().string().c_str(), fixed, hanging, unknown, secs);
  }
  return fit_converged ? 0 : 1;
}

}  // namespace

CommandSpec segmentCommand() {
  return {"segment", "Segment the scans into static and dynamic harnesses (runs the fit when DIR has no fit.json)",
          [](CLI::App& sub, const GlobalOptions& global) -> CommandRunner {
            auto o = std::make_shared<SegmentOptions>();
            sub.add_option("cell", o->cell, "Cell YAML (scans, robots, clamps, stages: segmentation:)")->required();
            sub.add_option("--out", o->out, "Run folder with fit.json; gets segmentation.ply and segments.json")
                ->required();
            sub.add_option("--package-path", o->package_path, "Roots for package:// mesh paths");
            return [o, &global] { return runSegment(*o, global); };
          }};
}

}  // namespace twin::app
