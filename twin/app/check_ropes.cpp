// The rope states `twin check` measures: from a ropes.json (`twin simulate`, or --ropes FILE), or
// from the rope simulation (sim/program_ropes.h) run here at the report rate.
#include <algorithm>
#include <chrono>

#include "sim/environment_boxes.h"
#include "sim/program_ropes.h"
#include "twin/app/internal/check_inputs.h"
#include "twin/app/internal/rope_inputs.h"
#include "twin/core/error.h"

namespace twin::app {
namespace fs = std::filesystem;
namespace {

const TwinClamp* findClamp(const TwinDescription& twin, const std::string& name) {
  for (const TwinClamp& c : twin.clamps) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

CheckRopes simulate(const CheckInputs& in) {
  const CheckRobot& robot = in.robots[std::size_t(in.motion.robot)];
  // The same inputs and environment boxes as `twin simulate` (rope_inputs.h, command_simulate.cpp).
  const RopeRobotInputs rope_robot = loadRopeRobot(in.twin, robot.name, true);
  const std::vector<sim::RopeSpec>& specs = rope_robot.specs;
  const Trajectory trajectory = in.motion.sampled(0.004);
  CheckRopes out;
  out.source = "simulated";
  if (specs.empty()) return out;
  sim::EnvironmentBoxesParams bp;
  bp.voxel_m = 0.04;
  const std::vector<Eigen::AlignedBox3d> regions =
      sim::ropeReachRegions(rope_robot.model, robot.T_world_base, rope_robot.q_scan, trajectory, specs);
  const sim::EnvironmentBoxesResult boxes = sim::environmentBoxes(in.environment, regions, bp);
  sim::ProgramRopesParams params;
  params.report_rate_hz = 50.0;
  const sim::ProgramRopesResult r = sim::simulateProgramRopes(rope_robot.model, robot.T_world_base, rope_robot.q_scan, trajectory,
                                                              specs, boxes.boxes, params);
  out.times_s = r.times_s;
  out.bend_radius_limit_m = r.bend_radius_limit_m;
  for (const sim::RopeTrack& t : r.ropes) {
    CheckRope rope;
    rope.harness_id = t.harness_id;
    rope.name = t.name;
    rope.clamps = t.clamps;
    rope.radius_m = t.node_radius_m.empty() ? std::vector<double>(std::size_t(t.nodes), t.radius_m) : t.node_radius_m;
    rope.positions = t.positions;
    rope.max_strain = t.max_strain;
    rope.min_bend_radius_m = t.min_bend_radius_m;
    rope.bend_radius_limit_m = t.bend_radius_limit_m;
    out.ropes.push_back(std::move(rope));
  }
  out.node_speed_max = fastestNodeSpeed(out);
  return out;
}

}  // namespace

CheckInputs loadCheckInputs(const fs::path& twin_dir, const std::string& program, const fs::path& ropes_file,
                            bool simulate_ropes) {
  CheckInputs in = loadCheckInputsBase(twin_dir, program);
  if (!ropes_file.empty()) {
    in.ropes = readRopesJson(ropes_file);
  } else if (simulate_ropes) {
    const auto start = std::chrono::steady_clock::now();
    in.ropes = simulate(in);
    in.ropes.simulate_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  if (in.ropes.ropes.empty()) {
    bool dynamic = false;
    for (const TwinHarness& h : in.twin.harnesses) dynamic = dynamic || h.kind == "dynamic";
    if (dynamic) in.notes.push_back("dynamic harnesses present but no rope states: ropes not checked");
  }
  // Clamp links of each rope (for the allowed end segments).
  for (CheckRope& rope : in.ropes.ropes) {
    rope.clamp_links.clear();
    for (const std::string& c : rope.clamps) {
      const TwinClamp* clamp = findClamp(in.twin, c);
      rope.clamp_links.push_back(clamp ? clamp->link : "");
    }
    if (rope.bend_radius_limit_m == 0.0) rope.bend_radius_limit_m = in.ropes.bend_radius_limit_m;
  }
  return in;
}

}  // namespace twin::app
