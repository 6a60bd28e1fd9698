// `twin synth CELL --out DIR [--seed N]`: scans a virtual cell with the virtual laser scanner and
// writes the scans, the ground truth and a cell for `twin build` (docs/files.md).
#include <chrono>
#include <cstdio>
#include <memory>

#include "sim/cell_scene.h"
#include "sim/synth_config.h"
#include "sim/virtual_scanner.h"
#include "twin/app/internal/command.h"
#include "twin/app/internal/synth_board.h"
#include "twin/app/internal/synth_truth.h"
#include "twin/app/output_folder.h"
#include "twin/app/progress.h"
#include "twin/core/atomic_file.h"
#include "twin/core/cell_config.h"
#include "twin/core/clamp_model.h"
#include "twin/core/error.h"
#include "twin/core/point_io.h"
#include "twin/core/robot_loader.h"

namespace twin::app {
namespace {

struct SynthOptions {
  std::string cell;
  std::string out;
  std::int64_t seed = -1;
  std::vector<std::string> package_path;
};

// A station whose rays mostly strike the inside of a mesh stands inside an object.
constexpr double kMaxBackFaceFraction = 0.2;

int runSynth(const SynthOptions& o, const GlobalOptions& global) {
  const auto t0 = std::chrono::steady_clock::now();
  const CellConfig cell = loadCellConfig(o.cell);
  const std::string file = cell.file.string();
  RobotLoadOptions load;
  for (const auto& p : o.package_path) load.search_roots.emplace_back(p);
  std::vector<RobotModel> robots;
  for (const RobotConfig& r : cell.robots) {
    try {
      robots.push_back(loadRobotModel(r.urdf, load));
    } catch (const InputError& e) {
      throw InputError(file, lineRef(r.urdf_line), "robots." + r.name + ".urdf", "a loadable URDF", e.what());
    }
  }
  validateCellAgainstRobots(cell, robots);
  std::vector<ClampModel> clamp_models;
  std::vector<std::filesystem::path> clamp_roots = {cell.folder};
  for (const auto& r : defaultClampRoots()) clamp_roots.push_back(r);
  for (const ClampConfig& c : cell.clamps) {
    try {
      clamp_models.push_back(loadClampModel(c.model_file.empty() ? c.model : c.model_file.string(), clamp_roots));
    } catch (const InputError& e) {
      throw InputError(file, lineRef(c.model_line), "clamps." + c.name + ".model", "a clamp model", e.what());
    }
  }
  const sim::SynthConfig synth = sim::readSynthConfig(cell);
  const std::uint64_t seed = o.seed >= 0 ? std::uint64_t(o.seed) : cell.seed;

  const sim::CellScene scene = sim::buildCellScene(cell, synth, robots, clamp_models, seed);
  if (synth.camera) {  // a before/after cell: a stereo camera over an assembly board
    OutputFolder folder(o.out);
    const BoardSynthSummary s = synthBoard(cell, robots, synth, scene, seed, folder.staging(), global.quiet);
    folder.commit();
    if (!global.quiet) {
      std::printf("twin synth: %s -> %s: %zu cameras before and after, %lld + %lld points, %zu cables, seed %llu\n",
                  o.cell.c_str(), folder.target().string().c_str(), s.stations, static_cast<long long>(s.before_points),
                  static_cast<long long>(s.after_points), s.cables, static_cast<unsigned long long>(seed));
    }
    return 0;
  }
  if (!synth.cables.empty()) {
    throw InputError(file, lineRef(synth.cables.front().line), "harnesses.kind",
                     "static or dynamic (cables need scanner: {kind: stereo_depth})", "cable");
  }
  const sim::VirtualScanner scanner(scene.surfaces);
  std::vector<PointCloud> clouds;
  std::int64_t points = 0;
  for (std::size_t i = 0; i < synth.stations.size(); ++i) {
    const sim::StationSpec& st = synth.stations[i];
    sim::VirtualScanParams params;
    params.noise = synth.noise;
    params.seed = seed;
    params.station_index = std::int32_t(i);
    sim::VirtualScanResult res = scanner.scan(st.station, params);
    if (res.hits > 0 && double(res.back_face_hits) > kMaxBackFaceFraction * double(res.hits)) {
      throw InputError(file, lineRef(st.line), "scanner_stations." + st.station.name + ".pose",
                       "a scanner standing outside every object",
                       std::to_string(res.back_face_hits) + " of " + std::to_string(res.hits) +
                           " returns come from inside a mesh");
    }
    if (res.hits == 0) {
      throw InputError(file, lineRef(st.line), "scanner_stations." + st.station.name, "a station that sees the cell",
                       "no return at all");
    }
    points += res.hits;
    if (!global.quiet) {
      std::fprintf(stderr, "twin synth: station %s: %d x %d rays, %lld points, %.2f s\n", st.station.name.c_str(),
                   st.station.rows(), st.station.cols(), static_cast<long long>(res.hits), res.seconds);
    }
    clouds.push_back(std::move(res.cloud));
  }

  OutputFolder folder(o.out);
  const std::filesystem::path dir = folder.staging();
  std::filesystem::create_directories(dir / "scans");
  std::filesystem::create_directories(dir / "truth");
  std::vector<std::string> scan_files;
  PointCloud labels;
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    const std::string name = "scans/" + synth.stations[i].station.name + ".ptx";
    writePointCloud(dir / name, clouds[i]);
    scan_files.push_back(name);
    labels.append(clouds[i]);
  }
  // The truth keeps positions, grid index, label and instance; colours and intensity are in the scans.
  labels.colors.clear();
  labels.intensity.clear();
  writePointCloud(dir / "truth" / "labels.ply", labels);
  writeFileAtomically(dir / "truth" / "state.json", truthStateJson(cell, robots, scene, seed));
  writeFileAtomically(dir / "truth" / "harness.json", truthHarnessJson(scene, dir));
  writeFileAtomically(dir / "cell.yaml", synthCellYaml(cell, scan_files, folder.target()));
  folder.commit();
  if (!global.quiet) {
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("twin synth: %s -> %s: %zu stations, %lld points, %zu harnesses, seed %llu, %.1f s\n", o.cell.c_str(),
                folder.target().string().c_str(), clouds.size(), static_cast<long long>(points), scene.harnesses.size(),
                static_cast<unsigned long long>(seed), secs);
  }
  return 0;
}

}  // namespace

CommandSpec synthCommand() {
  return {"synth", "Scan a virtual cell: write PTX scans, ground truth and a cell for twin build",
          [](CLI::App& sub, const GlobalOptions& global) -> CommandRunner {
            auto o = std::make_shared<SynthOptions>();
            sub.add_option("cell", o->cell, "Cell YAML with environment, harnesses and scanner stations")->required();
            sub.add_option("--out", o->out, "Output folder (replaced when complete)")->required();
            sub.add_option("--seed", o->seed, "Noise seed (default: the cell's seed)")->check(CLI::NonNegativeNumber);
            sub.add_option("--package-path", o->package_path, "Roots for package:// mesh paths");
            return [o, &global] { return runSynth(*o, global); };
          }};
}

}  // namespace twin::app
