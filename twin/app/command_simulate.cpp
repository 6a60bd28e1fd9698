// `twin simulate TWIN_DIR --program NAME|FILE --out DIR [--rate HZ]`: the dynamic harnesses of a
// twin as Bullet ropes along a program (sim/program_ropes.h), written to DIR/ropes.json for the
// interference checker and viewers. Calibrated material (sim_to_scan in twin.json) is used when
// the rope calibration has run.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "sim/environment_boxes.h"
#include "sim/program_ropes.h"
#include "twin/app/internal/command.h"
#include "twin/app/internal/rope_inputs.h"
#include "twin/app/internal/ropes_json.h"
#include "twin/app/internal/twin_json.h"
#include "twin/core/atomic_file.h"
#include "twin/core/error.h"

namespace twin::app {
namespace {
namespace fs = std::filesystem;

struct SimulateOptions {
  std::string twin_dir, program, out;
  double rate_hz = 50.0;
  double bend_radius_limit_mm = 0.0;  // 0: 10 x diameter
  double voxel_mm = 40.0;
  double max_step_ms = 2.0;
  int iterations = 40;
};

int runSimulate(const SimulateOptions& o, const GlobalOptions& global) {
  const fs::path dir(o.twin_dir);
  std::error_code ec;
  if (!fs::is_regular_file(dir / "twin.json", ec)) {
    throw InputError((dir / "twin.json").string(), "", "twin.json", "a twin folder written by twin build", "no twin.json");
  }
  const TwinDescription twin = readTwin(dir);
  const RopeProgram program = resolveRopeProgram(twin, o.program);
  const RopeRobotInputs robot = loadRopeRobot(twin, program.robot, true);
  const Trajectory trajectory = loadRopeTrajectory(program, robot.model, robot.q_scan);
  const Eigen::Isometry3d T_world_root = Eigen::Isometry3d::Identity();  // the twin URDF's root is `world`

  sim::EnvironmentBoxesParams bp;
  bp.voxel_m = o.voxel_mm * 1e-3;
  const std::vector<Eigen::AlignedBox3d> regions =
      sim::ropeReachRegions(robot.model, T_world_root, robot.q_scan, trajectory, robot.specs);
  std::vector<sim::EnvironmentBox> boxes;
  if (!robot.specs.empty()) boxes = sim::environmentBoxes(readEnvironmentPoints(twin), regions, bp).boxes;

  sim::ProgramRopesParams p;
  p.report_rate_hz = o.rate_hz;
  p.bend_radius_limit_m = o.bend_radius_limit_mm * 1e-3;
  p.max_time_step_s = o.max_step_ms * 1e-3;
  p.solver_iterations = o.iterations;
  const sim::ProgramRopesResult result =
      sim::simulateProgramRopes(robot.model, T_world_root, robot.q_scan, trajectory, robot.specs, boxes, p);

  RopesJsonHeader header;
  header.program = program.name;
  header.robot = twin.robots[robot.robot].name;
  header.program_file = fs::absolute(program.file).lexically_normal().string();
  fs::create_directories(o.out, ec);
  if (ec || !fs::is_directory(o.out)) throw InputError(o.out, "", "--out", "a folder that can be created", ec ? ec.message() : "not a folder");
  writeFileAtomically(fs::path(o.out) / "ropes.json", ropesJson(header, result));
  if (!global.quiet) {
    for (const std::string& s : robot.skipped) std::fprintf(stderr, "twin simulate: skipped %s\n", s.c_str());
    for (const sim::RopeTrack& t : result.ropes) {
      std::fprintf(stderr, "twin simulate: %s: %d nodes, max strain %.3f %%, min bend radius %.3f m (limit %.3f m) %s, %zu contact records\n",
                   t.name.c_str(), t.nodes, 100.0 * t.max_strain, t.min_bend_radius_m, t.bend_radius_limit_m,
                   t.bend_radius_ok ? "ok" : "TOO TIGHT", t.contacts.size());
    }
    std::fprintf(stderr, "twin simulate: %.2f s of program in %zu reports, step %.2g s, %ld steps, %zu environment boxes, %.2f s wall (%.1fx real time)\n",
                 result.duration_s, result.times_s.size(), result.time_step_s, result.steps, boxes.size(), result.seconds,
                 result.program_seconds > 0 ? result.duration_s / result.program_seconds : 0.0);
    std::printf("twin simulate: -> %s\n", (fs::path(o.out) / "ropes.json").string().c_str());
  }
  return 0;
}

}  // namespace

CommandSpec simulateCommand() {
  return {"simulate", "Simulate the twin's dynamic harnesses as ropes along a program (writes ropes.json)",
          [](CLI::App& sub, const GlobalOptions& global) -> CommandRunner {
            auto o = std::make_shared<SimulateOptions>();
            sub.add_option("twin_dir", o->twin_dir, "Twin folder (twin build --out)")->required();
            sub.add_option("--program", o->program, "A program named in twin.json, or a program file (YAML or CSV)")
                ->required();
            sub.add_option("--out", o->out, "Output folder (ropes.json is written into it)")->required();
            sub.add_option("--rate", o->rate_hz, "Report rate (Hz, default 50)")->check(CLI::Range(0.1, 10000.0));
            sub.add_option("--bend-radius-limit-mm", o->bend_radius_limit_mm,
                           "Minimum bend radius (mm; default 10 x the harness diameter)")
                ->check(CLI::Range(0.0, 100000.0));
            sub.add_option("--voxel-mm", o->voxel_mm, "Environment box resolution (mm, default 40)")
                ->check(CLI::Range(5.0, 1000.0));
            sub.add_option("--max-step-ms", o->max_step_ms, "Largest internal step (ms, default 2)")
                ->check(CLI::Range(0.01, 20.0));
            sub.add_option("--iterations", o->iterations, "Position solver iterations per step (default 40)")
                ->check(CLI::Range(1, 10000));
            return [o, &global] { return runSimulate(*o, global); };
          }};
}

}  // namespace twin::app
