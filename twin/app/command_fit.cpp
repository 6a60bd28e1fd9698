// `twin fit CELL --out DIR`: the articulated fit of every robot of the cell (harness-reconstruction-
// from-tls, Sec. 3) and link-point removal: DIR/fit.json and DIR/candidates.ply (docs/files.md).
// Exit 0 when every robot converged, 1 when the fit ran but some robot did not converge (fit.json
// says which and why), 2 for bad input.
#include <cstdio>
#include <memory>

#include "twin/app/internal/cell_inputs.h"
#include "twin/app/internal/command.h"
#include "twin/app/internal/fit_stage.h"
#include "twin/core/atomic_file.h"
#include "twin/core/cell_config.h"
#include "twin/core/point_io.h"

namespace twin::app {
namespace {

struct FitOptions {
  std::string cell;
  std::string out;
  std::vector<std::string> package_path;
};

int runFit(const FitOptions& o, const GlobalOptions& global) {
  const CellConfig cell = loadCellConfig(o.cell);
  const FitStageParams params = readFitStageParams(cell);
  const std::vector<RobotModel> robots = loadCellRobots(cell, o.package_path);
  const std::filesystem::path out(o.out);
  std::vector<std::filesystem::path> outputs = {out / "fit.json", out / "candidates.ply"};
  std::vector<std::filesystem::path> inputs = {cell.file};
  for (const ScanInput& s : cell.scans) inputs.push_back(s.file);
  for (const auto& f : outputs) checkOutputIsNotInput(f, inputs);
  const PointCloud scan = loadCellScans(cell, global.quiet);
  const FitStageResult result = runFitStage(cell, robots, scan, params, global.quiet);
  std::size_t link_points = 0;
  const PointCloud candidates = harnessCandidates(scan, robots, result, params.link_distance_m, &link_points);
  std::filesystem::create_directories(out);
  writePointCloud(out / "candidates.ply", candidates);
  writeFileAtomically(out / "fit.json", fitJson(cell, robots, result));
  if (!global.quiet)
    std::printf("twin fit: %s -> %s: %zu robots, %zu link points removed, %zu harness candidates\n", o.cell.c_str(),
                out.string().c_str(), robots.size(), link_points, candidates.size());
  return result.allConverged() ? 0 : 1;
}

}  // namespace

CommandSpec fitCommand() {
  return {"fit", "Fit every robot of a cell to its scans (base pose, joint angles); remove the link points",
          [](CLI::App& sub, const GlobalOptions& global) -> CommandRunner {
            auto o = std::make_shared<FitOptions>();
            sub.add_option("cell", o->cell, "Cell YAML (scans, robots with rough base poses)")->required();
            sub.add_option("--out", o->out, "Output folder (fit.json, candidates.ply)")->required();
            sub.add_option("--package-path", o->package_path, "Roots for package:// mesh paths");
            return [o, &global] { return runFit(*o, global); };
          }};
}

}  // namespace twin::app
