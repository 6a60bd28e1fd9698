#include "twin/app/internal/rope_calibration_stage.h"

#include <chrono>

#include "sim/environment_boxes.h"
#include "sim/harness_geometry.h"
#include "sim/program_ropes.h"
#include "sim/robot_colliders.h"
#include "twin/app/internal/rope_inputs.h"
#include "twin/app/internal/twin_json.h"
#include "twin/core/atomic_file.h"
#include "twin/core/parallel_each.h"

namespace twin::app {
namespace {

constexpr double kObstaclePiece_m = 0.03;  // capsule length of another harness as an obstacle

// The other dynamic harnesses as scanned, fixed: a dress pack is laid over or under the others
// and rests on them or is held down by them, and the scan shows where they were. Which was laid
// first is unknown, so each is an obstacle to every other. Static harnesses are links of the
// twin's URDF, colliders already.
std::vector<Mesh> otherHarnesses(const TwinDescription& twin, std::size_t harness) {
  std::vector<Mesh> out;
  for (std::size_t h = 0; h < twin.harnesses.size(); ++h) {
    const TwinHarness& other = twin.harnesses[h];
    if (h == harness || other.kind != "dynamic") continue;
    for (const TwinBranch& b : other.branches) {
      if (b.radius.size() != b.centerline.size() || b.centerline.size() < 2) continue;
      Mesh tube = sim::tubeObstacle(b.centerline, b.radius, kObstaclePiece_m);
      if (!tube.empty()) out.push_back(std::move(tube));
    }
  }
  return out;
}

}  // namespace

RopeCalibrationStageResult calibrateTwinRopes(const std::filesystem::path& twin_dir,
                                              const sim::RopeCalibrationParams& params, double environment_voxel_m) {
  const auto t0 = std::chrono::steady_clock::now();
  TwinDescription twin = readTwin(twin_dir);
  RopeCalibrationStageResult out;
  std::vector<Eigen::Vector3f> environment;
  bool environment_read = false;
  for (const TwinRobot& robot : twin.robots) {
    const RopeRobotInputs in = loadRopeRobot(twin, robot.name, false);
    for (const std::string& s : in.skipped) out.skipped.push_back(s);
    if (in.specs.empty()) continue;
    if (!environment_read) {
      environment = readEnvironmentPoints(twin);
      environment_read = true;
    }
    const Eigen::Isometry3d T_world_root = Eigen::Isometry3d::Identity();  // twin URDF root `world`
    sim::EnvironmentBoxesParams bp;
    bp.voxel_m = environment_voxel_m;
    const std::vector<sim::EnvironmentBox> boxes =
        sim::environmentBoxes(environment, sim::ropeReachRegions(in.model, T_world_root, in.q_scan, Trajectory{}, in.specs), bp)
            .boxes;
    const sim::RobotColliders colliders(in.model);
    // Each harness alone (the others fixed as scanned), so they calibrate in parallel; the first
    // harness's error in the twin's order is the one reported.
    std::vector<RopeCalibrationStageEntry> entries(in.specs.size());
    parallelEach(in.specs.size(), [&](std::size_t k) {
      entries[k].harness_id = in.specs[k].harness_id;
      const std::vector<Mesh> resting_on = otherHarnesses(twin, in.harness_index[k]);
      entries[k].result = sim::calibrateRope(in.model, colliders, T_world_root, in.q_scan, in.specs[k], boxes, params, resting_on);
    });
    for (std::size_t k = 0; k < in.specs.size(); ++k) {
      RopeCalibrationStageEntry& e = entries[k];
      TwinSimToScan s;
      s.mean_over_radius = e.result.calibrated.mean_over_radius;
      s.max_over_radius = e.result.calibrated.max_over_radius;
      s.compared_fraction = e.result.calibrated.settled.empty()
                                ? 1.0
                                : double(e.result.calibrated.compared_nodes) / double(e.result.calibrated.settled.size());
      s.bending_stiffness_Nm2 = e.result.bending_stiffness_Nm2;
      s.rest_length_m = e.result.rest_length_m;
      twin.harnesses[in.harness_index[k]].sim_to_scan = s;
      out.harnesses.push_back(std::move(e));
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bool replaced = false;
  for (auto& [stage, seconds] : twin.timing_s) {
    if (stage == "rope_calibration") {
      seconds = out.seconds;
      replaced = true;
    }
  }
  if (!replaced) twin.timing_s.emplace_back("rope_calibration", out.seconds);
  const std::filesystem::path file =
      std::filesystem::is_directory(twin_dir) ? twin_dir / "twin.json" : std::filesystem::path(twin_dir);
  writeFileAtomically(file, twinJson(twin));
  return out;
}

}  // namespace twin::app
