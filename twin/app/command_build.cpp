// `twin build CELL --out DIR`: the whole pipeline of harness-reconstruction-from-tls on one cell:
// the articulated fit (Sec. 3), harness segmentation (Sec. 4), the reconstruction of every harness
// segment (Sec. 5) and the export of the twin (docs/files.md): DIR/fit.json, candidates.ply,
// segmentation.ply, segments.json, twin.json, robot_twin.urdf (robot_twin_<robot>.urdf with several
// robots) with meshes/, harness/harness_<id>.stl/.obj/_link.stl, environment.ply and scene.glb.
// DIR is built beside its target and replaced as a whole when complete, so bad input (exit 2)
// leaves it as it was. A harness segment that cannot be reconstructed is in twin.json with
// reconstructed false and the reason; the rest of the twin is still written. Exit 1 when some robot
// did not converge (fit.json and twin.json say which), 0 otherwise.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "twin/app/internal/cell_inputs.h"
#include "twin/app/internal/command.h"
#include "twin/app/internal/fit_stage.h"
#include "twin/app/internal/harness_stage.h"
#include "twin/app/internal/segmentation_stage.h"
#include "twin/app/internal/twin_export.h"
#include "twin/app/internal/rope_calibration_stage.h"
#include "twin/app/internal/twin_json.h"
#include "twin/app/output_folder.h"
#include "twin/core/atomic_file.h"
#include "twin/core/error.h"
#include "twin/core/kinematics.h"
#include "twin/core/point_io.h"

namespace twin::app {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct BuildOptions {
  std::string cell;
  std::string out;
  std::vector<std::string> package_path;
};

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// One line per stage on stderr (stdout keeps the summary), unless --quiet.
class StageLog {
 public:
  explicit StageLog(bool quiet) : quiet_(quiet) {}
  void start(int index, const char* name) {
    t0_ = Clock::now();
    if (!quiet_) std::fprintf(stderr, "twin build: [%d/5] %s ...\n", index, name);
  }
  double done(const std::string& what) {
    const double s = since(t0_);
    if (!quiet_) std::fprintf(stderr, "twin build:       %s (%.2f s)\n", what.c_str(), s);
    return s;
  }

 private:
  bool quiet_;
  Clock::time_point t0_;
};

// DIR is replaced as a whole: it must not hold an input.
void checkOutputHoldsNoInput(const fs::path& out, const std::vector<fs::path>& inputs) {
  const fs::path dir = fs::weakly_canonical(fs::absolute(out));
  for (const fs::path& in : inputs) {
    const fs::path p = fs::weakly_canonical(fs::absolute(in));
    auto d = dir.begin();
    auto q = p.begin();
    for (; d != dir.end() && q != p.end() && *d == *q; ++d, ++q) {
    }
    if (d == dir.end()) {
      throw InputError(out.string(), "", "--out", "a folder that holds none of the inputs (it is replaced as a whole)",
                       "it holds " + in.string());
    }
  }
}

int runBuild(const BuildOptions& o, const GlobalOptions& global) {
  const auto t_all = Clock::now();
  const CellConfig cell = loadCellConfig(o.cell);
  // Every parameter is read before anything runs, so that a bad one fails at once.
  const FitStageParams fit_params = readFitStageParams(cell);
  const SegmentationParams seg_params = readSegmentationParams(cell);
  const HarnessReconstructionParams rec_params = readReconstructionParams(cell);
  const TwinMaterial material = readHarnessMaterial(cell);
  const std::vector<RobotModel> robots = loadCellRobots(cell, o.package_path);
  const std::vector<HarnessClamp> clamps = cellClamps(cell, robots);
  const fs::path out(o.out);
  std::vector<fs::path> inputs = {cell.file};
  for (const ScanInput& s : cell.scans) inputs.push_back(s.file);
  for (const RobotConfig& r : cell.robots) inputs.push_back(r.urdf);
  checkOutputHoldsNoInput(out, inputs);
  const PointCloud scan = loadCellScans(cell, global.quiet);
  OutputFolder folder(out);
  const fs::path dir = folder.staging();
  StageLog log(global.quiet);
  TwinExportInputs ex;

  log.start(1, "fit");
  const FitStageResult fit = runFitStage(cell, robots, scan, fit_params, true);
  std::size_t link_points = 0;
  writePointCloud(dir / "candidates.ply", harnessCandidates(scan, robots, fit, fit_params.link_distance_m, &link_points));
  writeFileAtomically(dir / "fit.json", fitJson(cell, robots, fit));
  std::size_t converged = 0;
  for (const ArticulatedFitResult& r : fit.robots) converged += r.converged() ? 1 : 0;
  const double fit_s = log.done(std::to_string(robots.size()) + " robots, " + std::to_string(converged) + " converged");

  log.start(2, "segmentation");
  const std::vector<PosedRobot> posed = posedRobotsFromFit(dir / "fit.json", cell, robots);
  const SegmentationResult seg = segmentHarnesses(scan, posed, clamps, seg_params);
  writePointCloud(dir / "segmentation.ply", segmentationCloud(scan, seg));
  writeFileAtomically(dir / "segments.json", segmentsJson(cell, robots, clamps, seg));
  std::size_t n_static = 0, n_dynamic = 0;
  for (const HarnessSegment& s : seg.segments) (s.kind == HarnessSegment::Kind::kStatic ? n_static : n_dynamic) += 1;
  const double seg_s = log.done(std::to_string(n_static) + " static and " + std::to_string(n_dynamic) + " dynamic segments");

  log.start(3, "reconstruction");
  std::vector<std::vector<Eigen::Isometry3d>> T_world_links;
  for (const PosedRobot& p : posed) T_world_links.push_back(forwardKinematics(*p.model, p.T_world_base, p.q));
  const std::vector<HarnessReconstruction> harnesses =
      reconstructSegments(scan, seg, clamps, clampPoses(clamps, T_world_links), rec_params);
  std::size_t reconstructed = 0;
  for (const HarnessReconstruction& h : harnesses) reconstructed += h.reconstructed ? 1 : 0;
  const double rec_s = log.done(std::to_string(reconstructed) + " of " + std::to_string(harnesses.size()) + " harnesses reconstructed");

  log.start(4, "export");
  ex.cell = &cell;
  ex.robots = &robots;
  for (const std::string& p : o.package_path) ex.search_roots.emplace_back(p);
  ex.fit = &fit;
  ex.clamps = &clamps;
  ex.segmentation = &seg;
  ex.scan = &scan;
  ex.harnesses = &harnesses;
  ex.material = material;
  TwinExportResult exported = exportTwin(ex, dir);
  TwinDescription& twin = exported.twin;
  for (const ProgramConfig& p : cell.programs) twin.programs.push_back({p.name, p.robot, fs::absolute(p.file)});
  const double export_s = log.done(std::to_string(exported.files.size() + 1) + " files");
  twin.timing_s = {{"fit", fit_s}, {"segmentation", seg_s}, {"reconstruction", rec_s}, {"export", export_s}};
  writeFileAtomically(dir / "twin.json", twinJson(twin));

  // Issue 8, the last step of building the twin: every dynamic harness settled as a rope at the scan
  // pose, compared with its scanned centerline and calibrated (bending stiffness, rest length);
  // twin.json gets `sim_to_scan` per harness.
  log.start(5, "rope calibration");
  const RopeCalibrationStageResult ropes = calibrateTwinRopes(dir);
  double worst_mean = 0.0;
  for (const RopeCalibrationStageEntry& e : ropes.harnesses) worst_mean = std::max(worst_mean, e.result.calibrated.mean_over_radius);
  char rope_line[160];
  std::snprintf(rope_line, sizeof rope_line, "%zu ropes calibrated (worst mean %.2f radii from the scan), %zu skipped",
                ropes.harnesses.size(), worst_mean, ropes.skipped.size());
  log.done(rope_line);
  folder.commit();

  if (!global.quiet) {
    std::size_t joints = 0;
    for (const RobotModel& m : robots) joints += std::size_t(m.dof());
    std::printf("twin build: %s -> %s: %zu robots (%zu joints), %zu link points removed; %zu harness segments "
                "(%zu static, %zu dynamic), %zu reconstructed; %zu files; %.1f s\n",
                o.cell.c_str(), folder.target().string().c_str(), robots.size(), joints, link_points,
                harnesses.size(), n_static, n_dynamic, reconstructed, exported.files.size() + 5, since(t_all));
    for (const TwinHarness& h : twin.harnesses) {
      if (!h.reconstructed) {
        std::printf("twin build:   harness %lld (%s) not reconstructed: %s\n", static_cast<long long>(h.id),
                    h.kind.c_str(), h.failure.c_str());
      }
    }
  }
  return fit.allConverged() ? 0 : 1;
}

}  // namespace

CommandSpec buildCommand() {
  return {"build", "Build the twin of a cell: fit, segmentation, harness reconstruction, export (URDF, meshes, twin.json)",
          [](CLI::App& sub, const GlobalOptions& global) -> CommandRunner {
            auto o = std::make_shared<BuildOptions>();
            sub.add_option("cell", o->cell, "Cell YAML (scans, robots, clamps, stages, programs)")->required();
            sub.add_option("--out", o->out, "Twin folder to write (replaced as a whole when complete)")->required();
            sub.add_option("--package-path", o->package_path, "Roots for package:// mesh paths");
            return [o, &global] { return runBuild(*o, global); };
          }};
}

}  // namespace twin::app
