#include "twin/app/internal/synth_board.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "sim/board_cables.h"
#include "sim/depth_camera.h"
#include "twin/app/internal/json_geometry.h"
#include "twin/app/internal/synth_truth.h"
#include "twin/core/atomic_file.h"
#include "twin/core/error.h"
#include "twin/core/point_io.h"

namespace twin::app {
namespace {

using json = nlohmann::ordered_json;

// The camera pose of a station: aimed at its look_at when it has one (a camera tilts, a laser
// scanner stands levelled), else the station pose as written (x forward).
Eigen::Isometry3d cameraPose(const sim::StationSpec& st) {
  if (st.look_at) return sim::cameraLookingAt(st.station.T_world_scanner.translation(), *st.look_at);
  return st.station.T_world_scanner;
}

// The scans are what a camera delivers: positions, colours and the image grid; the truth labels
// stay behind.
void dropTruth(PointCloud& cloud) {
  cloud.label.clear();
  cloud.instance.clear();
}

std::string truthCablesJson(const CellConfig& cell, const sim::SynthConfig& synth,
                            const std::vector<sim::BoardCable>& cables, std::uint64_t seed) {
  json cs = json::array();
  for (const sim::BoardCable& c : cables) {
    json line = json::array();
    for (const Eigen::Vector3d& p : c.centerline) line.push_back(vec3Json(p));
    cs.push_back({{"name", c.name},
                  {"color", {c.color[0], c.color[1], c.color[2]}},
                  {"radius_m", c.radius_m},
                  {"length_m", c.length_m},
                  {"crossings_over", c.crossings_over},
                  {"centerline", line}});
  }
  json doc;
  doc["cell"] = cell.name;
  doc["seed"] = seed;
  // after.ply holds pose_change^-1 * world: this maps it back onto before.ply.
  doc["T_before_after"] = matrixJson(synth.camera->pose_change);
  doc["pose_change"] = poseJson(synth.camera->pose_change);
  doc["cables"] = cs;
  return doc.dump(1) + "\n";
}

}  // namespace

BoardSynthSummary synthBoard(const CellConfig& cell, const std::vector<RobotModel>& robots,
                             const sim::SynthConfig& synth, const sim::CellScene& scene, std::uint64_t seed,
                             const std::filesystem::path& dir, bool quiet) {
  const std::string file = cell.file.string();
  if (synth.cables.empty()) {
    throw InputError(file, lineRef(synth.camera->line), "harnesses", "at least one harness of kind cable for a stereo_depth cell", "none");
  }
  std::vector<sim::BoardCable> cables;
  try {
    cables = sim::layBoardCables(synth.cables);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, lineRef(synth.cables.front().line), "harnesses", "cables that can be laid", e.what());
  }
  std::vector<sim::ScanSurface> after_surfaces = scene.surfaces;
  for (sim::ScanSurface& s : sim::boardCableSurfaces(cables, synth.cables)) after_surfaces.push_back(std::move(s));
  const sim::StereoDepthCamera before_camera(scene.surfaces, synth.camera->model);
  const sim::StereoDepthCamera after_camera(after_surfaces, synth.camera->model);
  const Eigen::Isometry3d& change = synth.camera->pose_change;

  PointCloud before, after;
  for (std::size_t i = 0; i < synth.stations.size(); ++i) {
    const sim::StationSpec& st = synth.stations[i];
    const Eigen::Isometry3d T = cameraPose(st);
    sim::DepthImageParams params;
    params.seed = seed;
    params.station_index = std::int32_t(i);
    params.stream = 0;
    sim::DepthImageResult b = before_camera.capture(T, params);
    params.stream = 1;
    sim::DepthImageResult a = after_camera.capture(change * T, params, change.inverse());
    if (b.valid == 0 || a.valid == 0) {
      throw InputError(file, lineRef(st.line), "scanner_stations." + st.station.name,
                       "a camera that sees the board within its depth range", "no valid pixel");
    }
    if (!quiet) {
      std::fprintf(stderr, "twin synth: camera %s: %d x %d pixels, %lld before, %lld after, %.2f s\n",
                   st.station.name.c_str(), synth.camera->model.width, synth.camera->model.height,
                   static_cast<long long>(b.valid), static_cast<long long>(a.valid), b.seconds + a.seconds);
    }
    dropTruth(b.cloud);
    dropTruth(a.cloud);
    before.append(b.cloud);
    after.append(a.cloud);
  }
  writePointCloud(dir / "before.ply", before);
  writePointCloud(dir / "after.ply", after);
  std::filesystem::create_directories(dir / "truth");
  writeFileAtomically(dir / "truth" / "cables.json", truthCablesJson(cell, synth, cables, seed));
  writeFileAtomically(dir / "truth" / "state.json", truthStateJson(cell, robots, scene, seed));
  BoardSynthSummary summary;
  summary.before_points = std::int64_t(before.size());
  summary.after_points = std::int64_t(after.size());
  summary.stations = synth.stations.size();
  summary.cables = cables.size();
  return summary;
}

}  // namespace twin::app
