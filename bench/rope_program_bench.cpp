// Rope simulation speed along a program (issue 8's goal: >= 20x real time): two ropes of 100
// nodes on the six-axis demo robot (assets/robots/ht_r6), every joint moving sinusoidally for
// 10 s, reported at 50 Hz. Prints simulated seconds per wall second of the program part (the
// settles before it are printed separately). Not a test: no assertions. The first variant is the
// product's settings (ProgramRopesParams defaults); the others trade accuracy for speed.
//
//   rope_program_bench [variant]   (0-based; default: all)
#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "sim/catenary.h"
#include "sim/program_ropes.h"
#include "sim/robot_colliders.h"
#include "twin/core/kinematics.h"
#include "twin/core/robot_loader.h"

using namespace twin;

namespace {

// A clamp 6 cm beside a link's bounding box (+y side), pointing down in the world at q.
sim::ClampAttachment clampBeside(const RobotModel& robot, const sim::RobotColliders& col, const std::string& link,
                                 const std::vector<Eigen::Isometry3d>& T, const std::string& name) {
  const int i = robot.linkIndex(link);
  const Eigen::AlignedBox3d& b = col.links()[i].bounds;
  Eigen::Vector3d p = b.center();
  p.y() = b.max().y() + 0.06;
  Eigen::Isometry3d T_world_clamp = Eigen::Isometry3d::Identity();
  T_world_clamp.translation() = T[i] * p;
  T_world_clamp.linear() = Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();  // x -> -z
  return {name, i, T[i].inverse() * T_world_clamp};
}

// FNV-1a over the reported node coordinates' bytes: two runs that should agree bit for bit print
// the same hash.
std::uint64_t stateHash(const sim::RopeTrack& t) {
  std::uint64_t hash = 1469598103934665603ull;
  for (const std::vector<Eigen::Vector3d>& frame : t.positions) {
    for (const Eigen::Vector3d& x : frame) {
      const auto* bytes = reinterpret_cast<const unsigned char*>(x.data());
      for (std::size_t b = 0; b < sizeof(double) * 3; ++b) hash = (hash ^ bytes[b]) * 1099511628211ull;
    }
  }
  return hash;
}

}  // namespace

int main(int argc, char** argv) {
  const int only = argc > 1 ? std::atoi(argv[1]) : -1;
  const RobotModel robot = loadRobotModel(std::string(TWIN_SOURCE_DIR) + "/assets/robots/ht_r6/ht_r6.urdf");
  const auto c0 = std::chrono::steady_clock::now();
  const sim::RobotColliders colliders(robot);
  const double pieces_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(robot.dof());
  if (robot.dof() >= 3) {
    q0[1] = 0.3;
    q0[2] = -0.4;
  }
  const Eigen::Isometry3d T_base = Eigen::Isometry3d::Identity();
  const std::vector<Eigen::Isometry3d> T = forwardKinematics(robot, T_base, q0);
  const char* pairs[2][2] = {{"link_1", "link_3"}, {"link_3", "link_5"}};
  std::vector<sim::RopeSpec> specs;
  for (int r = 0; r < 2; ++r) {
    sim::RopeSpec s;
    s.harness_id = r;
    s.name = "bench_" + std::to_string(r);
    s.clamp_a = clampBeside(robot, colliders, pairs[r][0], T, "a" + std::to_string(r));
    s.clamp_b = clampBeside(robot, colliders, pairs[r][1], T, "b" + std::to_string(r));
    const Eigen::Vector3d a = (T[s.clamp_a.link] * s.clamp_a.T_link_clamp).translation();
    const Eigen::Vector3d b = (T[s.clamp_b.link] * s.clamp_b.T_link_clamp).translation();
    s.length_m = std::max(1.98, 1.3 * (b - a).norm());
    s.radius = {0.015};
    s.centerline = sim::Catenary::between(a, b, s.length_m).sample(80);
    specs.push_back(s);
  }
  Trajectory traj;
  traj.joint_names = robot.jointNames();
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.01 * k;
    Eigen::VectorXd q = q0;
    for (int j = 0; j < robot.dof(); ++j) q[j] += 0.5 * std::sin(2.0 * M_PI * t / (4.0 + j));
    traj.times.push_back(t);
    traj.positions.push_back(q);
  }
  std::size_t n_pieces = 0, n_vertices = 0, most = 0;
  for (const sim::LinkPieces& lp : colliders.links()) {
    for (const Mesh& h : lp.hulls) {
      ++n_pieces;
      n_vertices += h.vertices.size();
      most = std::max(most, h.vertices.size());
    }
  }
  std::printf("rope_program_bench: robot %s (%d joints), convex pieces %.2f s: %zu pieces, %zu hull vertices (at most %zu)\n",
              robot.name.c_str(), robot.dof(), pieces_s, n_pieces, n_vertices, most);
  sim::RobotCollidersParams few;
  few.pieces.max_pieces = 6;
  const sim::RobotColliders coarse(robot, few);
  struct Variant { int iterations; double voxel_m; double max_step_s; const sim::RobotColliders* col; const char* pieces; };
  for (const Variant& v : {Variant{40, 0.004, 0.002, &colliders, "24"}, Variant{20, 0.008, 0.002, &colliders, "24"},
                           Variant{20, 0.008, 0.002, &coarse, "6"}, Variant{40, 0.004, 0.005, &colliders, "24"},
                           Variant{20, 0.008, 0.005, &colliders, "24"}}) {
  static int index = -1;
  if (++index != only && only >= 0) continue;
  sim::ProgramRopesParams p;
  p.report_rate_hz = 50;
  p.max_segment_length_m = 0.02;
  p.solver_iterations = v.iterations;
  p.sdf_voxel_m = v.voxel_m;
  p.max_time_step_s = v.max_step_s;
  const sim::ProgramRopesResult res = sim::simulateProgramRopes(robot, T_base, q0, traj, specs, {}, p, v.col);
  std::printf(" variant: %d iterations, SDF voxel %.0f mm, max step %.1f ms, at most %s convex pieces per link part\n",
              v.iterations, v.voxel_m * 1e3, v.max_step_s * 1e3, v.pieces);
  for (const sim::RopeTrack& t : res.ropes) {
    std::printf("  %s: %d nodes, max strain %.3f %%, min bend radius %.3f m, %zu contact records, states %016llx\n",
                t.name.c_str(), t.nodes, 100 * t.max_strain, t.min_bend_radius_m, t.contacts.size(),
                static_cast<unsigned long long>(stateHash(t)));
  }
  std::printf("  step %.3g s (max link speed %.2f m/s; steps used %.3g..%.3g s near the ropes), %ld steps, %d iterations\n",
              res.time_step_s, res.max_link_speed_m_per_s, res.min_step_used_s, res.max_step_used_s, res.steps,
              p.solver_iterations);
  std::printf("  settle at scan: %.2f s simulated (converged %d)\n", res.scan_settle.time_s, res.scan_settle.converged);
  std::printf("  program: %.1f s simulated in %.2f s wall = %.1fx real time (goal >= 20x); whole run %.2f s wall\n",
              res.duration_s, res.program_seconds, res.duration_s / res.program_seconds, res.seconds);
  if (index == 0) {
    // The peer: Bullet's own soft contact handler for every node (no plane-bound filter).
    sim::ProgramRopesParams peer = p;
    peer.contact_filter = false;
    const sim::ProgramRopesResult bullet = sim::simulateProgramRopes(robot, T_base, q0, traj, specs, {}, peer, v.col);
    bool same = bullet.ropes.size() == res.ropes.size();
    for (std::size_t r = 0; same && r < res.ropes.size(); ++r) same = stateHash(bullet.ropes[r]) == stateHash(res.ropes[r]);
    std::printf("  peer, Bullet's contact handler alone: program %.2f s wall = %.1fx real time; filter %.2fx faster, rope states %s\n",
                bullet.program_seconds, bullet.duration_s / bullet.program_seconds, bullet.program_seconds / res.program_seconds,
                same ? "identical" : "DIFFERENT");
  }
  }
  return 0;
}
