#include "sim/program_ropes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include "sim/internal/number_text.h"
#include "sim/internal/rope_scene.h"
#include "sim/rope_measures.h"
#include "twin/core/error.h"
#include "twin/core/kinematics.h"
#include "twin/core/parallel_each.h"

namespace twin::sim {
namespace {

using internal::numberText;
using Vec3 = Eigen::Vector3d;

InputError badParam(const std::string& field, const std::string& expected, const std::string& found) {
  return InputError("", "program rope parameters", field, expected, found);
}

void validate(const ProgramRopesParams& p, const RobotModel& robot, const Trajectory& trajectory,
              const Eigen::VectorXd& q_scan) {
  if (p.report_times_s.empty() && !(p.report_rate_hz > 0.0 && std::isfinite(p.report_rate_hz) && p.report_rate_hz <= 10000.0)) {
    throw badParam("report_rate_hz", "0 < rate <= 10000 Hz", numberText(p.report_rate_hz));
  }
  for (std::size_t i = 0; i < p.report_times_s.size(); ++i) {
    const double t = p.report_times_s[i];
    if (!std::isfinite(t) || t < 0.0) throw badParam("report_times_s[" + std::to_string(i) + "]", "a finite time >= 0 s", numberText(t));
  }
  if (!(p.max_time_step_s > 0.0 && p.max_time_step_s <= 0.02)) throw badParam("max_time_step_s", "0 < step <= 0.02 s", numberText(p.max_time_step_s));
  if (!(p.min_time_step_s > 0.0 && p.min_time_step_s <= p.max_time_step_s)) throw badParam("min_time_step_s", "0 < step <= max_time_step_s", numberText(p.min_time_step_s));
  if (!(p.motion_per_step_over_radius > 0.0 && p.motion_per_step_over_radius <= 2.0)) throw badParam("motion_per_step_over_radius", "0 < value <= 2", numberText(p.motion_per_step_over_radius));
  if (!(p.segment_over_radius > 0.0 && p.segment_over_radius < 2.0)) throw badParam("segment_over_radius", "0 < value < 2 (thin links would pass between nodes)", numberText(p.segment_over_radius));
  if (!(p.max_segment_length_m > 0.0)) throw badParam("max_segment_length_m", "a length > 0 m", numberText(p.max_segment_length_m));
  if (!(p.contact_tolerance_m >= 0.0)) throw badParam("contact_tolerance_m", "a distance >= 0 m", numberText(p.contact_tolerance_m));
  if (!(p.bend_radius_limit_m >= 0.0) || !(p.bend_radius_limit_diameters > 0.0)) {
    throw badParam("bend_radius_limit_m / bend_radius_limit_diameters", ">= 0 m / > 0", numberText(p.bend_radius_limit_m));
  }
  if (!(p.explode_link_strain > 0.0) || !(p.explode_speed_m_per_s > 0.0)) throw badParam("explode_link_strain / explode_speed_m_per_s", "values > 0", "a value <= 0");
  if (!(p.transition_s > 0.0 && std::isfinite(p.transition_s))) throw badParam("transition_s", "a finite time > 0 s", numberText(p.transition_s));
  if (trajectory.empty()) throw InputError("", "trajectory", "samples", "at least one", "none");
  if (trajectory.joint_names != robot.jointNames()) {
    throw InputError("", "trajectory", "joint_names", "the robot's actuated joints in q order", std::to_string(trajectory.joint_names.size()) + " names that differ");
  }
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    if (trajectory.positions[k].size() != robot.dof() || !trajectory.positions[k].allFinite()) {
      throw InputError("", "trajectory, sample " + std::to_string(k), "positions", std::to_string(robot.dof()) + " finite values", "a bad vector");
    }
  }
  if (q_scan.size() != 0 && (q_scan.size() != robot.dof() || !q_scan.allFinite())) {
    throw InputError("", "scan pose", "q_scan", std::to_string(robot.dof()) + " finite values", std::to_string(q_scan.size()) + " values");
  }
}

double smoothstep(double f) {
  f = std::clamp(f, 0.0, 1.0);
  return f * f * (3.0 - 2.0 * f);
}

// The ropes' state after each step, for the explosion check.
struct Watch {
  std::vector<std::vector<Vec3>> previous;
};

void checkRopes(const internal::RopeScene& scene, const std::vector<RopeSpec>& specs, const ProgramRopesParams& p,
                double h, long step, double time, const std::string& phase, Watch& watch) {
  for (std::size_t r = 0; r < scene.ropes.size(); ++r) {
    const std::vector<Vec3> x = scene.world.ropeNodes(scene.ropes[r]);
    const double rest = scene.world.ropeRestLinkLength(scene.ropes[r]);
    std::string found;
    for (std::size_t i = 0; i < x.size() && found.empty(); ++i) {
      if (!x[i].allFinite()) found = "node " + std::to_string(i) + " not finite";
      else if (i + 1 < x.size() && x[i + 1].allFinite() && (x[i + 1] - x[i]).norm() > (1.0 + p.explode_link_strain) * rest) {
        found = "link " + std::to_string(i) + " stretched " + numberText(100.0 * ((x[i + 1] - x[i]).norm() / rest - 1.0)) + " %";
      } else if (!watch.previous[r].empty() && (x[i] - watch.previous[r][i]).norm() > p.explode_speed_m_per_s * h) {
        found = "node " + std::to_string(i) + " moving at " + numberText((x[i] - watch.previous[r][i]).norm() / h) + " m/s";
      }
    }
    if (!found.empty()) {
      throw InputError(specs[r].source,
                       internal::ropeLabel(specs[r]) + ", " + phase + " step " + std::to_string(step) + " (t = " + numberText(time) + " s)",
                       "rope state",
                       "finite nodes, links within " + numberText(100.0 * p.explode_link_strain) + " % of rest length, speeds below " +
                           numberText(p.explode_speed_m_per_s) + " m/s (the rope exploded: smaller max_time_step_s or more iterations)",
                       found);
    }
    watch.previous[r] = x;
  }
}

std::vector<double> reportTimes(const ProgramRopesParams& p, double duration, double* rate) {
  std::vector<double> t;
  if (!p.report_times_s.empty()) {
    t = p.report_times_s;
    std::sort(t.begin(), t.end());
    t.erase(std::unique(t.begin(), t.end()), t.end());  // strictly increasing (ropes.json readers)
    *rate = 0.0;
    return t;
  }
  *rate = p.report_rate_hz;
  const double dt = 1.0 / p.report_rate_hz;
  for (long k = 0;; ++k) {
    const double tk = k * dt;
    if (tk > duration + 1e-9 * dt) break;
    t.push_back(std::min(tk, duration));
  }
  if (t.back() < duration - 1e-9 * dt) t.push_back(duration);
  return t;
}

// The step rule of program_ropes.h applied per report interval and locally: only the links that
// come near a rope during the interval count. The interval is cut into n equal steps; the poses at
// the step ends come from forward kinematics, and the largest displacement of a corner of a link's
// piece bounds (which bounds every point of the pieces: a rigid motion's displacement is convex in
// the point, and the world moves a link linearly/by slerp between step ends) between consecutive
// step ends must stay within motion_per_step_over_radius x r. A link counts when its corners'
// box over the interval overlaps the box of the ropes' nodes at the interval start grown by the
// largest radius, 5 cm and twice the ropes' largest node motion over the previous interval (a
// rope follows its links; it does not outrun them). n grows until the bound holds; after four
// tries the global step (fastest point of the whole robot over the whole program) is used.
struct LocalStepRule {
  const RobotModel& robot;
  const RobotColliders& colliders;
  const Eigen::Isometry3d& T_world_base;
  const Trajectory& trajectory;
  double t0;
  const ProgramRopesParams& p;
  double r_min;
  double r_max;  // the thickest rope's radius
  double global_h;
  std::vector<std::vector<Vec3>> previous_nodes;
  double node_motion = 0.0;  // largest node displacement over the previous interval

  long steps(double tau, double target, const std::vector<std::vector<Vec3>>& nodes,
             std::vector<std::vector<Eigen::Isometry3d>>& T_sub) {
    Eigen::AlignedBox3d rope_box;
    for (std::size_t r = 0; r < nodes.size(); ++r) {
      for (std::size_t i = 0; i < nodes[r].size(); ++i) {
        rope_box.extend(nodes[r][i]);
        if (r < previous_nodes.size() && i < previous_nodes[r].size())
          node_motion = std::max(node_motion, (nodes[r][i] - previous_nodes[r][i]).norm());
      }
    }
    const double grow = r_max + 0.05 + 2.0 * node_motion;
    rope_box = Eigen::AlignedBox3d(rope_box.min() - Vec3::Constant(grow), rope_box.max() + Vec3::Constant(grow));
    previous_nodes = nodes;
    node_motion = 0.0;
    const double span = target - tau;
    const double limit = p.motion_per_step_over_radius * r_min;
    const long n_max = static_cast<long>(std::ceil(span / p.min_time_step_s - 1e-9));
    long n = std::max(1L, static_cast<long>(std::ceil(span / p.max_time_step_s - 1e-9)));
    for (int attempt = 0; attempt < 5; ++attempt) {
      if (attempt == 4) n = std::max(n, static_cast<long>(std::ceil(span / global_h - 1e-9)));
      n = std::min(n, n_max);
      T_sub.assign(static_cast<std::size_t>(n + 1), {});
      for (long s = 0; s <= n; ++s) {
        const double ts = s == n ? target : tau + span * s / n;
        T_sub[static_cast<std::size_t>(s)] = forwardKinematics(robot, T_world_base, trajectory.sample(t0 + ts));
      }
      if (attempt == 4 || n == n_max) break;
      double d = 0.0;
      const std::vector<LinkPieces>& links = colliders.links();
      for (std::size_t i = 0; i < links.size(); ++i) {
        if (!links[i].has_geometry) continue;
        Eigen::AlignedBox3d swept;
        double di = 0.0;
        Vec3 before[8];
        for (long s = 0; s <= n; ++s) {
          for (int c = 0; c < 8; ++c) {
            const Vec3 x = T_sub[static_cast<std::size_t>(s)][i] * links[i].bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
            swept.extend(x);
            if (s > 0) di = std::max(di, (x - before[c]).norm());
            before[c] = x;
          }
        }
        if (swept.intersects(rope_box)) d = std::max(d, di);
      }
      if (d <= limit) break;
      n = static_cast<long>(std::ceil(n * d / limit * 1.05));
    }
    return n;
  }
};

}  // namespace

std::vector<Eigen::AlignedBox3d> ropeReachRegions(const RobotModel& robot, const Eigen::Isometry3d& T_world_base,
                                                  const Eigen::VectorXd& q_scan, const Trajectory& trajectory,
                                                  const std::vector<RopeSpec>& ropes, double sample_dt_s,
                                                  double margin_m) {
  std::vector<Eigen::AlignedBox3d> out(ropes.size());
  std::vector<Eigen::VectorXd> poses;
  if (q_scan.size() == robot.dof()) poses.push_back(q_scan);
  if (!trajectory.empty()) {
    const Trajectory fine = trajectory.size() > 1 ? trajectory.resample(sample_dt_s) : trajectory;
    for (const Eigen::VectorXd& q : fine.positions) poses.push_back(q);
  }
  for (const Eigen::VectorXd& q : poses) {
    if (q.size() != robot.dof()) continue;
    const std::vector<Eigen::Isometry3d> T = forwardKinematics(robot, T_world_base, q);
    for (std::size_t r = 0; r < ropes.size(); ++r) {
      for (const ClampAttachment* c : {&ropes[r].clamp_a, &ropes[r].clamp_b}) {
        if (c->link >= 0 && c->link < static_cast<int>(T.size())) out[r].extend((T[c->link] * c->T_link_clamp).translation());
      }
    }
  }
  for (std::size_t r = 0; r < ropes.size(); ++r) {
    double len = 0.0;
    for (std::size_t i = 1; i < ropes[r].centerline.size(); ++i) len += (ropes[r].centerline[i] - ropes[r].centerline[i - 1]).norm();
    len = std::max(len, ropes[r].length_m);
    double rmax = 0.0;
    for (double x : ropes[r].radius) rmax = std::max(rmax, x);
    for (const Vec3& p : ropes[r].centerline) out[r].extend(p);
    if (out[r].isEmpty()) continue;
    const Vec3 grow = Vec3::Constant(0.5 * len + rmax + margin_m);
    out[r] = Eigen::AlignedBox3d(out[r].min() - grow, out[r].max() + grow);
  }
  return out;
}

double ropeTimeStep(double v, double r, double max_step, double fraction) {
  if (!(v > 0.0)) return max_step;
  return std::min(max_step, fraction * r / v);
}

namespace {

SettleResult mergeSettles(const std::vector<const SettleResult*>& parts) {
  SettleResult m;
  m.converged = true;
  for (const SettleResult* s : parts) {
    m.converged = m.converged && s->converged;
    m.time_s = std::max(m.time_s, s->time_s);
    m.steps = std::max(m.steps, s->steps);
    m.max_node_speed_m_per_s = std::max(m.max_node_speed_m_per_s, s->max_node_speed_m_per_s);
    m.max_stretch = std::max(m.max_stretch, s->max_stretch);
    m.min_clearance_m = std::min(m.min_clearance_m, s->min_clearance_m);
    m.seconds = std::max(m.seconds, s->seconds);
    m.ropes.insert(m.ropes.end(), s->ropes.begin(), s->ropes.end());
  }
  return m;
}

// Ropes do not collide with each other (no clusters, LIBRARY_NOTES), so each runs in a world of
// its own, in parallel, with the step rule applied to the links near it alone; the first rope's
// error in spec order is the one reported.
ProgramRopesResult simulateEachAlone(const RobotModel& robot, const Eigen::Isometry3d& T_world_base,
                                     const Eigen::VectorXd& q_scan, const Trajectory& trajectory,
                                     const std::vector<RopeSpec>& specs, const std::vector<EnvironmentBox>& environment,
                                     const ProgramRopesParams& p, const RobotColliders& colliders) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::vector<ProgramRopesResult> parts(specs.size());
  parallelEach(specs.size(), [&](std::size_t r) {
    parts[r] = simulateProgramRopes(robot, T_world_base, q_scan, trajectory, {specs[r]}, environment, p, &colliders);
  });
  ProgramRopesResult out = parts[0];
  out.ropes.clear();
  std::vector<const SettleResult*> scan, start;
  for (ProgramRopesResult& part : parts) {
    out.time_step_s = std::min(out.time_step_s, part.time_step_s);
    out.max_link_speed_m_per_s = std::max(out.max_link_speed_m_per_s, part.max_link_speed_m_per_s);
    out.steps = std::max(out.steps, part.steps);
    out.min_step_used_s = std::min(out.min_step_used_s, part.min_step_used_s);
    out.max_step_used_s = std::max(out.max_step_used_s, part.max_step_used_s);
    out.bend_radius_limit_m = std::max(out.bend_radius_limit_m, part.bend_radius_limit_m);
    out.program_seconds = std::max(out.program_seconds, part.program_seconds);
    scan.push_back(&part.scan_settle);
    start.push_back(&part.start_settle);
    for (RopeTrack& t : part.ropes) out.ropes.push_back(std::move(t));
  }
  out.scan_settle = mergeSettles(scan);
  out.start_settle = mergeSettles(start);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace

ProgramRopesResult simulateProgramRopes(const RobotModel& robot, const Eigen::Isometry3d& T_world_base,
                                        const Eigen::VectorXd& q_scan_in, const Trajectory& trajectory,
                                        const std::vector<RopeSpec>& specs,
                                        const std::vector<EnvironmentBox>& environment,
                                        const ProgramRopesParams& p, const RobotColliders* colliders_in) {
  const auto wall0 = std::chrono::steady_clock::now();
  validate(p, robot, trajectory, q_scan_in);
  RobotColliders own;
  if (!colliders_in) own = RobotColliders(robot, p.colliders);
  const RobotColliders& colliders = colliders_in ? *colliders_in : own;
  if (specs.size() > 1) return simulateEachAlone(robot, T_world_base, q_scan_in, trajectory, specs, environment, p, colliders);
  const double t0 = trajectory.startTime();
  const Eigen::VectorXd q_start = trajectory.sample(t0);
  const Eigen::VectorXd q_scan = q_scan_in.size() == 0 ? q_start : q_scan_in;

  ProgramRopesResult out;
  out.duration_s = trajectory.duration();
  // The transition as a trajectory, so that its speed counts in the step rule too.
  Trajectory transition;
  transition.joint_names = trajectory.joint_names;
  for (int k = 0; k <= 100; ++k) {
    transition.times.push_back(p.transition_s * k / 100.0);
    transition.positions.push_back(q_scan + smoothstep(k / 100.0) * (q_start - q_scan));
  }
  out.max_link_speed_m_per_s = std::max(colliders.maxSurfaceSpeed(robot, T_world_base, trajectory),
                                        colliders.maxSurfaceSpeed(robot, T_world_base, transition));
  double r_min = std::numeric_limits<double>::infinity();
  for (const RopeSpec& s : specs)
    for (double r : s.radius) r_min = std::min(r_min, r > 0.0 ? r : r_min);
  if (!std::isfinite(r_min)) r_min = 0.01;
  out.time_step_s = ropeTimeStep(out.max_link_speed_m_per_s, r_min, p.max_time_step_s, p.motion_per_step_over_radius);
  if (out.time_step_s < p.min_time_step_s) {
    throw InputError("", "trajectory", "link speed",
                     "at most " + numberText(p.motion_per_step_over_radius * r_min / p.min_time_step_s) +
                         " m/s at a link surface (min_time_step_s)",
                     numberText(out.max_link_speed_m_per_s) + " m/s");
  }
  internal::RopeSceneSettings settings;
  // The world's own step bound is the fixed maximum: the transition and the program pick their
  // step lengths themselves (each call of step() is one internal step), the settles run at it.
  settings.world.time_step_s = p.max_time_step_s;
  settings.world.solver_iterations = p.solver_iterations;
  settings.world.sdf_voxel_m = p.sdf_voxel_m;
  settings.world.contact_filter = p.contact_filter;
  settings.max_segment_length_m = p.max_segment_length_m;
  settings.segment_over_radius = p.segment_over_radius;
  settings.contact_free_end_m = p.contact_free_end_m;
  internal::RopeScene scene = internal::buildRopeScene(robot, colliders, T_world_base, q_scan, specs, environment, settings);
  RopeWorld& world = scene.world;
  const double h = out.time_step_s;
  Watch watch;
  watch.previous.resize(specs.size());
  auto moveTo = [&](const Eigen::VectorXd& q) {
    RobotColliders::setPoses(world, scene.link_colliders, forwardKinematics(robot, T_world_base, q));
  };
  if (p.settle_at_scan) out.scan_settle = world.settle(p.settle);
  checkRopes(scene, specs, p, h, 0, world.time(), "scan settle", watch);
  if ((q_scan - q_start).cwiseAbs().maxCoeff() > 0.0) {
    const long n = static_cast<long>(std::ceil(p.transition_s / h - 1e-9));
    for (long s = 1; s <= n; ++s) {
      moveTo(q_scan + smoothstep(static_cast<double>(s) / n) * (q_start - q_scan));
      world.step(p.transition_s / n);
      checkRopes(scene, specs, p, p.transition_s / n, s, p.transition_s * s / n, "transition", watch);
    }
    out.start_settle = world.settle(p.settle);
    watch.previous.assign(specs.size(), {});
    checkRopes(scene, specs, p, h, 0, 0.0, "start settle", watch);
  }
  const auto wall1 = std::chrono::steady_clock::now();

  out.times_s = reportTimes(p, out.duration_s, &out.report_rate_hz);
  for (std::size_t r = 0; r < specs.size(); ++r) {
    RopeTrack tr;
    tr.harness_id = specs[r].harness_id;
    tr.name = specs[r].name;
    tr.clamps = {specs[r].clamp_a.name, specs[r].clamp_b.name};
    tr.nodes = static_cast<int>(world.ropeNodes(scene.ropes[r]).size());
    tr.rest_link_length_m = world.ropeRestLinkLength(scene.ropes[r]);
    tr.radius_m = scene.prepared[r].max_radius_m;
    tr.node_radius_m = scene.node_radius[r];
    tr.bend_radius_limit_m = bendRadiusLimit(tr.radius_m, p.bend_radius_limit_m, p.bend_radius_limit_diameters);
    tr.min_bend_radius_m = std::numeric_limits<double>::infinity();
    out.bend_radius_limit_m = std::max(out.bend_radius_limit_m, tr.bend_radius_limit_m);
    out.ropes.push_back(std::move(tr));
  }
  auto record = [&](double tau, const std::vector<Eigen::Isometry3d>& T_links) {
    for (std::size_t r = 0; r < specs.size(); ++r) {
      RopeTrack& tr = out.ropes[r];
      const std::vector<Vec3> x = world.ropeNodes(scene.ropes[r]);
      std::vector<double> strain = linkStrains(x, tr.rest_link_length_m);
      for (std::size_t i = 0; i < strain.size(); ++i) {
        if (std::abs(strain[i]) > std::abs(tr.max_strain) || tr.max_strain_link < 0) {
          tr.max_strain = strain[i];
          tr.max_strain_time_s = tau;
          tr.max_strain_link = static_cast<int>(i);
        }
      }
      const std::vector<double> bend = bendRadii(x);
      double bmin = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < bend.size(); ++i) {
        bmin = std::min(bmin, bend[i]);
        if (bend[i] < tr.min_bend_radius_m) {
          tr.min_bend_radius_m = bend[i];
          tr.min_bend_radius_time_s = tau;
          tr.min_bend_radius_node = static_cast<int>(i);
        }
      }
      tr.min_bend_radius_at.push_back(bmin);
      tr.bend_radius_ok = tr.min_bend_radius_m >= tr.bend_radius_limit_m;
      const Vec3 ca = (T_links[specs[r].clamp_a.link] * specs[r].clamp_a.T_link_clamp).translation();
      const Vec3 cb = (T_links[specs[r].clamp_b.link] * specs[r].clamp_b.T_link_clamp).translation();
      tr.max_end_error_m = std::max({tr.max_end_error_m, (x.front() - ca).norm(), (x.back() - cb).norm()});
      std::map<int, RopeContactRecord> by_collider;
      for (const NodeContact& c : world.ropeContacts(scene.ropes[r], p.contact_tolerance_m)) {
        RopeContactRecord& rec = by_collider[c.collider];
        if (rec.nodes == 0 || c.clearance_m < rec.clearance_m) {
          rec.node = c.node;
          rec.clearance_m = c.clearance_m;
        }
        ++rec.nodes;
        rec.time_s = tau;
        rec.with = world.colliderName(c.collider);
      }
      for (auto& [c, rec] : by_collider) tr.contacts.push_back(rec);
      tr.positions.push_back(x);
      tr.strain.push_back(std::move(strain));
    }
  };
  double tau = 0.0;
  watch.previous.assign(specs.size(), {});
  double r_max = r_min;
  for (const internal::PreparedRope& pr : scene.prepared) r_max = std::max(r_max, pr.max_radius_m);
  LocalStepRule rule{robot, colliders, T_world_base, trajectory, t0, p, r_min, r_max, h, {}, 0.0};
  std::vector<std::vector<Eigen::Isometry3d>> T_sub;
  out.min_step_used_s = std::numeric_limits<double>::infinity();
  for (double target : out.times_s) {
    if (target > tau) {
      std::vector<std::vector<Vec3>> nodes;
      for (std::size_t r = 0; r < specs.size(); ++r) nodes.push_back(world.ropeNodes(scene.ropes[r]));
      const long n = rule.steps(tau, target, nodes, T_sub);
      const double hh = (target - tau) / n;
      out.min_step_used_s = std::min(out.min_step_used_s, hh);
      out.max_step_used_s = std::max(out.max_step_used_s, hh);
      for (long s = 1; s <= n; ++s) {
        const double ts = s == n ? target : tau + (target - tau) * s / n;
        RobotColliders::setPoses(world, scene.link_colliders, T_sub[static_cast<std::size_t>(s)]);
        world.step(hh);
        ++out.steps;
        checkRopes(scene, specs, p, hh, out.steps, ts, "program", watch);
      }
      tau = target;
    }
    record(target, forwardKinematics(robot, T_world_base, trajectory.sample(t0 + target)));
  }
  if (!std::isfinite(out.min_step_used_s)) out.min_step_used_s = 0.0;
  const auto wall2 = std::chrono::steady_clock::now();
  out.program_seconds = std::chrono::duration<double>(wall2 - wall1).count();
  out.seconds = std::chrono::duration<double>(wall2 - wall0).count();
  return out;
}

}  // namespace twin::sim
