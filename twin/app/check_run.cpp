#include "twin/app/internal/check_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "twin/app/internal/check_motion_spans.h"
#include "twin/core/error.h"
#include "twin/core/kinematics.h"

namespace twin::app {
namespace {

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Where the robots and ropes go during the program (link mesh boxes at a fine sweep), padded: the
// distance field only needs to be exact there.
Eigen::AlignedBox3d workspace(const CheckRun& run) {
  Eigen::AlignedBox3d box;
  const CheckInputs& in = run.inputs;
  const double duration = in.motion.duration_s;
  const int steps = std::max(1, int(std::ceil(duration / 0.02)));
  for (std::size_t r = 0; r < in.robots.size(); ++r) {
    const CheckRobot& robot = in.robots[r];
    const bool moving = int(r) == in.motion.robot;
    for (int k = 0; k <= (moving ? steps : 0); ++k) {
      const double t = duration * double(k) / double(steps);
      const auto T = forwardKinematics(robot.model, robot.T_world_base, moving ? in.motion.position(t) : robot.q_scan);
      for (std::size_t l = 0; l < robot.model.links.size(); ++l) {
        const Mesh& mesh = robot.model.links[l].collision.mesh;
        if (mesh.empty()) continue;
        const Eigen::AlignedBox3d b = mesh.bounds();
        for (int c = 0; c < 8; ++c) box.extend(T[l] * b.corner(Eigen::AlignedBox3d::CornerType(c)));
      }
    }
  }
  for (const CheckRope& rope : in.ropes.ropes) {
    for (const auto& state : rope.positions) {
      for (const auto& p : state) box.extend(p);
    }
  }
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(0.1);
  return Eigen::AlignedBox3d(box.min() - pad, box.max() + pad);
}

}  // namespace

SceneState CheckRun::stateAt(double t) const {
  SceneState s;
  for (std::size_t r = 0; r < inputs.robots.size(); ++r) {
    s.q.push_back(int(r) == inputs.motion.robot ? inputs.motion.position(t) : inputs.robots[r].q_scan);
  }
  for (std::size_t i = 0; i < inputs.ropes.ropes.size(); ++i) s.rope_nodes.push_back(inputs.ropes.at(i, t));
  return s;
}

CheckRun runCheck(const CheckOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (!(options.tolerance_m > 0.0 && options.tolerance_m < 1.0)) {
    throw InputError("command line", "--tolerance", "tolerance", "a sampling tolerance in (0, 1) m",
                     std::to_string(options.tolerance_m));
  }
  if (!(options.self_margin_m >= 0.0 && options.self_margin_m < 1.0)) {
    throw InputError("command line", "--self-margin", "self margin", "a margin in [0, 1) m",
                     std::to_string(options.self_margin_m));
  }
  if (!(options.voxel_m > 0.0 && options.voxel_m < 1.0)) {
    throw InputError("command line", "--voxel", "voxel", "a voxel size in (0, 1) m", std::to_string(options.voxel_m));
  }
  CheckRun run;
  run.options = options;
  run.inputs = loadCheckInputs(options.twin_dir, options.program, options.ropes_file,
                               options.simulate_ropes);
  run.inputs_seconds = seconds(start);
  CheckInputs& in = run.inputs;
  run.safety_margin_m = in.twin.safety_margin_m;
  run.self_margin_m = std::min(options.self_margin_m, run.safety_margin_m);

  // The scene: the program's robot by its own link names, the others prefixed.
  SceneDescription desc;
  for (std::size_t r = 0; r < in.robots.size(); ++r) {
    SceneRobot robot;
    robot.name = in.robots[r].name;
    robot.model = in.robots[r].model;
    robot.T_world_base = in.robots[r].T_world_base;
    robot.name_prefix = int(r) == in.motion.robot ? "" : robot.name + "/";
    desc.robots.push_back(std::move(robot));
  }
  auto prefixOf = [&](const std::string& robot) {
    for (std::size_t r = 0; r < in.robots.size(); ++r) {
      if (in.robots[r].name == robot) return desc.robots[r].name_prefix;
    }
    return std::string();
  };
  for (const TwinHarness& h : in.twin.harnesses) {
    if (h.kind != "static") continue;
    const std::string name = prefixOf(h.robot) + "harness_" + std::to_string(h.id);
    for (const std::string& l : h.parent_links) desc.allowed.emplace_back(name, prefixOf(h.robot) + l);
    if (!h.frame.link.empty()) desc.allowed.emplace_back(name, prefixOf(h.robot) + h.frame.link);
  }
  // Fixed to the world where they were scanned: the program's robot's links with no moving joint
  // between them and the world (its base on the plinth and the floor), and the other robots, which
  // stand still. Their contact with the environment is how the cell stands, not what the program does.
  auto fixedToWorld = [](const RobotModel& model, const Link& link) {
    for (int j = link.parent_joint; j >= 0; j = model.links[std::size_t(model.joints[std::size_t(j)].parent_link)].parent_joint) {
      if (model.joints[std::size_t(j)].moves()) return false;
    }
    return true;
  };
  for (std::size_t r = 0; r < desc.robots.size(); ++r) {
    for (const Link& link : desc.robots[r].model.links) {
      if (int(r) != in.motion.robot || fixedToWorld(desc.robots[r].model, link)) {
        desc.environment_allowed.push_back(desc.robots[r].name_prefix + link.name);
      }
    }
  }
  const std::string motion_prefix = desc.robots[std::size_t(in.motion.robot)].name_prefix;
  for (const CheckRope& rope : in.ropes.ropes) {
    RopeSpec spec;
    spec.name = rope.name;
    spec.radius_m = rope.radius_m;
    // A harness lies on the links it is clamped to by design (the table of allowed pairs); against
    // any other link it is checked.
    for (const std::string& link : rope.clamp_links) {
      if (!link.empty()) desc.allowed.emplace_back(rope.name, motion_prefix + link);
    }
    desc.ropes.push_back(std::move(spec));
  }

  auto t_field = std::chrono::steady_clock::now();
  DistanceFieldParams fp;
  fp.voxel_m = options.voxel_m;
  fp.truncation_m = 0.3;
  fp.region = workspace(run);
  run.field = std::make_unique<EnvironmentDistanceField>(in.environment, fp);
  run.field_seconds = seconds(t_field);
  run.scene = std::make_unique<CollisionScene>(std::move(desc), run.field.get());
  // Per cell, like the field: the links' interior grids (which scan points are inside a link).
  const auto t_grids = std::chrono::steady_clock::now();
  run.scene->prepareEnvironmentQueries();
  run.field_seconds += seconds(t_grids);

  SceneMotion motion;
  for (std::size_t r = 0; r < in.robots.size(); ++r) {
    motion.joint_speed_max.push_back(int(r) == in.motion.robot ? in.motion.joint_speed_max
                                                               : Eigen::VectorXd::Zero(in.robots[r].model.dof()));
  }
  motion.rope_node_speed_max = in.ropes.node_speed_max;
  motion.spans = checkMotionSpans(in);
  // A robot's own links are held to the self margin, everything else to the safety margin.
  std::vector<double> pair_margin;
  for (const ObjectPair& p : run.scene->pairs()) {
    const bool self = p.b != kEnvironmentObject && run.scene->objects()[std::size_t(p.a)].kind == ObjectKind::kLink &&
                      run.scene->objects()[std::size_t(p.b)].kind == ObjectKind::kLink &&
                      run.scene->objects()[std::size_t(p.a)].robot == run.scene->objects()[std::size_t(p.b)].robot;
    pair_margin.push_back(self ? run.self_margin_m : run.safety_margin_m);
  }
  ClearanceSamplingParams sp;
  sp.tolerance_m = options.tolerance_m;
  sp.safety_margin_m = run.safety_margin_m;
  sp.pair_margin_m = pair_margin;
  sp.exact_band_m = options.exact_band_m;
  sp.exhaustive = options.exhaustive;
  const auto t_sampling = std::chrono::steady_clock::now();
  const SceneStateAt state_at = [&run](double t) { return run.stateAt(t); };
  try {
    run.timeline = sampleClearance(*run.scene, state_at, 0.0, in.motion.duration_s, motion, sp);
  } catch (const std::invalid_argument& e) {
    throw InputError(in.motion.source, "program", "duration", "a program the check can sample", e.what());
  }
  const DistanceMethod method = options.exhaustive ? DistanceMethod::kExact : DistanceMethod::kFast;
  // The refinement looks for a minimum below the pair's margin: above margin + band a bound will do.
  const ExactClearanceAt exact_at = [&](int pair, double t) {
    run.scene->setState(run.stateAt(t));
    return run.scene->clearance(pair, method, pair_margin[std::size_t(pair)] + options.exact_band_m);
  };
  InterferenceParams ip;
  ip.safety_margin_m = run.safety_margin_m;
  ip.pair_margin_m = pair_margin;
  run.events = findInterferenceEvents(run.timeline, *run.scene, exact_at, ip);
  run.sampling_seconds = seconds(t_sampling);

  // The worst moment: the lowest event minimum, else the lowest sampled clearance.
  run.min_clearance_m = std::numeric_limits<double>::infinity();
  for (const InterferenceEvent& e : run.events) {
    if (e.min_clearance_m < run.min_clearance_m) {
      run.min_clearance_m = e.min_clearance_m;
      run.time_of_min_s = e.time_of_min_s;
      run.pair_of_min = e.pair;
      run.at_min = {e.min_clearance_m, e.witness_a, e.witness_b, true, e.min_clearance_m};
    }
  }
  if (run.events.empty()) {
    for (std::size_t p = 0; p < run.timeline.at_min.size(); ++p) {
      if (run.timeline.at_min[p].clearance < run.min_clearance_m) {
        run.min_clearance_m = run.timeline.at_min[p].clearance;
        run.time_of_min_s = run.timeline.time_of_min_s[p];
        run.pair_of_min = int(p);
        run.at_min = run.timeline.at_min[p];
      }
    }
  }
  run.pass = run.events.empty();
  run.scene->setState(run.stateAt(run.time_of_min_s));
  run.total_seconds = seconds(start);
  return run;
}

}  // namespace twin::app
