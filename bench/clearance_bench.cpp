// Environment clearance of a robot link through our distance field (collision/, exact candidates
// near the margin) against FCL's octree distance (fcl::OcTree over an octomap of the same points)
// on the same link poses, side by side in one run: time per query, the speed ratio (goal >= 10x)
// and the largest difference of the answers where both are exact (ours asked for exact distances
// below 0.3 m; FCL measures to the occupied voxel boxes, so within a voxel diagonal), and whether
// the lower bounds the check settles for above margin + band stay below the exact clearance. Then the whole check: ht_r6 running scenarios/demo's weld_fixture with two ropes (nodes
// carried along link_3 and link_5) against the environment, in program seconds per wall second
// (goal >= 20x real time).
//
//   clearance_bench [points (default 5000000)] [queries (default 300)]
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>
#include <octomap/octomap.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "collision/clearance_sampling.h"
#include "collision/collision_scene.h"
#include "collision/environment_distance_field.h"
#include "collision/interference_events.h"
#include "collision/joint_speed_spans.h"
#include "twin/core/kinematics.h"
#include "twin/core/program.h"
#include "twin/core/robot_loader.h"
#include "twin/core/time_parameterization.h"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A cell-sized environment: floor, fence walls, a table with a part, a pillar; jittered points.
std::vector<Eigen::Vector3f> makeEnvironment(std::size_t count) {
  struct Face { Eigen::Vector3d o, a, b; };
  const std::vector<Face> faces = {
      {{-2.0, -2.3, 0.0}, {5.8, 0, 0}, {0, 5.1, 0}},     // floor
      {{-2.0, -2.3, 0.0}, {5.8, 0, 0}, {0, 0, 2.0}},     // fence south
      {{3.8, -2.3, 0.0}, {0, 5.1, 0}, {0, 0, 2.0}},      // fence east
      {{1.5, 0.2, 0.85}, {1.2, 0, 0}, {0, 0.8, 0}},      // table top
      {{1.8, 0.42, 0.85}, {0.6, 0, 0}, {0, 0, 0.25}},    // part front
      {{1.8, 0.42, 1.1}, {0.6, 0, 0}, {0, 0.35, 0}},     // part top
      {{-1.8, 2.0, 0.0}, {0.4, 0, 0}, {0, 0, 3.5}},      // pillar
  };
  double total = 0;
  for (const Face& f : faces) total += f.a.cross(f.b).norm();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0), n(-0.002, 0.002);
  std::vector<Eigen::Vector3f> pts;
  pts.reserve(count);
  for (const Face& f : faces) {
    const std::size_t k = std::size_t(double(count) * f.a.cross(f.b).norm() / total);
    for (std::size_t i = 0; i < k; ++i) {
      const Eigen::Vector3d p = f.o + u(rng) * f.a + u(rng) * f.b + Eigen::Vector3d(n(rng), n(rng), n(rng));
      pts.push_back(p.cast<float>());
    }
  }
  return pts;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t count = argc > 1 ? std::stoul(argv[1]) : 5'000'000;
  const int queries = argc > 2 ? std::stoi(argv[2]) : 300;
  const std::string src = TWIN_SOURCE_DIR;
  twin::RobotLoadOptions lo;
  lo.load_visual = false;
  const twin::RobotModel robot = twin::loadRobotModel(src + "/assets/robots/ht_r6/ht_r6.urdf", lo);
  const std::vector<Eigen::Vector3f> points = makeEnvironment(count);
  std::printf("environment: %zu points\n", points.size());

  // Ours.
  auto t = Clock::now();
  twin::DistanceFieldParams fp;
  fp.voxel_m = 0.015;
  fp.truncation_m = 0.3;
  fp.region = Eigen::AlignedBox3d(Eigen::Vector3d(-1.6, -1.9, -0.1), Eigen::Vector3d(3.0, 2.0, 2.6));
  const twin::EnvironmentDistanceField field(points, fp);
  const double build_ours = since(t);
  twin::SceneDescription desc;
  desc.robots.push_back({"r1", robot, Eigen::Isometry3d::Identity(), ""});
  twin::CollisionScene scene(desc, &field);
  t = Clock::now();
  scene.prepareEnvironmentQueries();  // the links' interior grids, once per cell like the field
  const double build_grids = since(t);
  // FCL octree at the same resolution.
  t = Clock::now();
  auto octo = std::make_shared<octomap::OcTree>(fp.voxel_m);
  for (const auto& p : points) octo->updateNode(octomap::point3d(p.x(), p.y(), p.z()), true, true);
  octo->updateInnerOccupancy();
  auto fcl_tree = std::make_shared<fcl::OcTreed>(std::shared_ptr<const octomap::OcTree>(octo));
  const double build_fcl = since(t);
  std::printf("build: distance field + k-d tree %.2f s (voxel %.4f m, grid %d x %d x %d) and the links' interior grids %.2f s, "
              "octomap + fcl::OcTree %.2f s\n",
              build_ours, field.voxel(), field.stats().dims.x(), field.stats().dims.y(), field.stats().dims.z(), build_grids, build_fcl);

  // Queries: every link with geometry at random joint states.
  const int link = robot.linkIndex("link_3");
  const twin::Mesh& mesh = robot.links[std::size_t(link)].collision.mesh;
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Triangle> tris;
  for (const auto& tr : mesh.triangles) tris.emplace_back(tr[0], tr[1], tr[2]);
  bvh->beginModel();
  bvh->addSubModel(mesh.vertices, tris);
  bvh->endModel();
  int pair = -1;
  for (std::size_t p = 0; p < scene.pairs().size(); ++p) {
    if (scene.pairs()[p].b == twin::kEnvironmentObject && scene.ref(scene.pairs()[p].a).name == "link_3") pair = int(p);
  }
  std::mt19937 rng(5);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < queries; ++i) {
    Eigen::VectorXd q(robot.dof());
    for (int j = 0; j < robot.dof(); ++j) {
      const auto& lim = robot.joints[std::size_t(robot.actuated_joints[std::size_t(j)])].limits;
      q[j] = std::uniform_real_distribution<double>(std::max(lim.lower, -2.0), std::min(lim.upper, 2.0))(rng);
    }
    qs.push_back(q);
  }
  // Ours twice: as the check asks (exact below margin + band, 0.1 m; above it a guaranteed lower
  // bound from the field, not a distance) and exact below 0.3 m, where the answers are compared.
  std::vector<double> ours(qs.size()), ours_check(qs.size()), theirs(qs.size());
  std::vector<bool> check_exact(qs.size());
  t = Clock::now();
  for (std::size_t i = 0; i < qs.size(); ++i) {
    scene.setState({{qs[i]}, {}});
    const twin::PairClearance c = scene.clearance(pair, twin::DistanceMethod::kFast, 0.1);
    ours_check[i] = c.exact ? c.clearance : c.lower_bound;
    check_exact[i] = c.exact;
  }
  const double time_check = since(t) / double(qs.size());
  t = Clock::now();
  for (std::size_t i = 0; i < qs.size(); ++i) {
    scene.setState({{qs[i]}, {}});
    ours[i] = scene.clearance(pair, twin::DistanceMethod::kFast, 0.3).clearance;
  }
  const double time_ours = since(t) / double(qs.size());
  t = Clock::now();
  for (std::size_t i = 0; i < qs.size(); ++i) {
    const auto T = twin::forwardKinematics(robot, Eigen::Isometry3d::Identity(), qs[i]);
    fcl::DistanceRequestd req;
    fcl::DistanceResultd res;
    fcl::distance(bvh.get(), T[std::size_t(link)], fcl_tree.get(), fcl::Transform3d::Identity(), req, res);
    theirs[i] = res.min_distance;
  }
  const double time_fcl = since(t) / double(qs.size());
  // FCL measures to the occupied voxels' boxes, which reach up to a voxel diagonal beyond the
  // points: the answers may differ by that much.
  const double diag = std::sqrt(3.0) * fp.voxel_m;
  double max_diff = 0, max_bound_excess = 0;
  int compared = 0, beyond_voxel = 0, bounds = 0;
  for (std::size_t i = 0; i < qs.size(); ++i) {
    const double a = std::max(0.0, ours[i]), b = std::max(0.0, theirs[i]);
    if (a < 0.3 && b < 0.3) {
      max_diff = std::max(max_diff, std::abs(a - b));
      beyond_voxel += std::abs(a - b) > diag;
      ++compared;
    }
    if (!check_exact[i]) {
      ++bounds;
      const double excess = ours_check[i] - std::max(0.0, ours[i] < 0.3 ? ours[i] : b);
      max_bound_excess = std::max(max_bound_excess, excess);
    }
  }
  std::printf("link_3 vs environment, %zu poses: ours exact below 0.3 m %.1f us/query, FCL octree %.1f us/query, "
              "ratio %.1fx (goal >= 10x)\n",
              qs.size(), time_ours * 1e6, time_fcl * 1e6, time_fcl / time_ours);
  std::printf("  as the check asks (exact below 0.1 m, a lower bound above): %.1f us/query, ratio %.1fx\n",
              time_check * 1e6, time_fcl / time_check);
  std::printf("  %d poses below 0.3 m: max |ours - FCL| %.4f m, %d beyond a voxel diagonal (%.4f m)\n", compared,
              max_diff, beyond_voxel, diag);
  std::printf("  %d lower bounds: at most %.4f m above the exact clearance (never above is right)\n", bounds,
              max_bound_excess);

  // The whole check with two ropes carried by link_3 and link_5.
  const twin::Program program = twin::loadProgram(src + "/scenarios/demo/programs/weld_fixture.yaml", robot);
  const twin::TimedProgram timed = twin::planProgram(program, robot);
  twin::SceneDescription full;
  full.robots.push_back({"r1", robot, Eigen::Isometry3d::Identity(), ""});
  // As twin check: the base stands on the floor by design (fixed to the world, not checked).
  full.environment_allowed.push_back(robot.links[std::size_t(robot.root_link)].name);
  const int rope_nodes = 40;
  const int carriers[2] = {robot.linkIndex("link_3"), robot.linkIndex("link_5")};
  for (int r = 0; r < 2; ++r) {
    twin::RopeSpec spec;
    spec.name = "rope_" + std::to_string(r);
    spec.radius_m.assign(rope_nodes, 0.02);
    spec.first_allowed = {robot.links[std::size_t(carriers[r])].name};
    spec.last_allowed = spec.first_allowed;
    spec.end_segments = 3;
    full.ropes.push_back(spec);
  }
  twin::CollisionScene check_scene(full, &field);
  auto state_at = [&](double time) {
    twin::SceneState s;
    s.q.push_back(timed.position(time));
    const auto T = twin::forwardKinematics(robot, Eigen::Isometry3d::Identity(), s.q[0]);
    for (int r = 0; r < 2; ++r) {
      std::vector<Eigen::Vector3d> nodes;
      for (int i = 0; i < rope_nodes; ++i) {
        const double u = double(i) / (rope_nodes - 1);
        nodes.push_back(T[std::size_t(carriers[r])] * Eigen::Vector3d(-0.1 + 0.5 * u, 0.2 + 0.05 * std::sin(M_PI * u), 0.1));
      }
      s.rope_nodes.push_back(nodes);
    }
    return s;
  };
  // Speed bounds per span of the program (collision/joint_speed_spans.h); rope nodes move with
  // their carrier links: their largest speed on a 1 ms sweep of each span, with 20 % slack.
  twin::SceneMotion motion;
  Eigen::VectorXd vmax = Eigen::VectorXd::Zero(robot.dof());
  for (const auto& s : timed.steps) {
    if (s.profile.cruise_end_s > 0) vmax = vmax.cwiseMax(s.profile.delta.cwiseAbs() / s.profile.cruise_end_s);
  }
  motion.joint_speed_max.push_back(vmax);
  auto ropeSpeed = [&](double a, double b) {
    double v = 0;
    twin::SceneState prev = state_at(a);
    const int steps = std::max(1, int(std::ceil((b - a) / 0.001)));
    for (int k = 1; k <= steps; ++k) {
      const double time = a + (b - a) * k / steps;
      const twin::SceneState s = state_at(time);
      for (int r = 0; r < 2; ++r) {
        for (int i = 0; i < rope_nodes; ++i) v = std::max(v, (s.rope_nodes[r][i] - prev.rope_nodes[r][i]).norm() * steps / (b - a));
      }
      prev = s;
    }
    return 1.2 * v;
  };
  motion.rope_node_speed_max = ropeSpeed(0.0, timed.duration());
  for (const twin::JointSpeedSpan& js : twin::programJointSpeedSpans(timed)) {
    const double v = ropeSpeed(js.t0_s, js.t1_s);
    motion.spans.push_back({js.t0_s, js.t1_s, {js.speed}, {v, v}, {js.velocity}});
  }
  t = Clock::now();
  check_scene.prepareEnvironmentQueries();  // as twin check does, before the sampling
  const double grids_wall = since(t);
  twin::ClearanceSamplingParams sp;
  t = Clock::now();
  const twin::ClearanceTimeline timeline = twin::sampleClearance(check_scene, state_at, 0, timed.duration(), motion, sp);
  const double sampling_wall = since(t);
  twin::InterferenceParams ip;
  const auto events = twin::findInterferenceEvents(timeline, check_scene, [&](int p, double time) {
    check_scene.setState(state_at(time));
    return check_scene.clearance(p, twin::DistanceMethod::kFast, ip.safety_margin_m + sp.exact_band_m);  // as twin check asks
  }, ip);
  const double wall = since(t);
  std::printf("whole check: %.2f s program, %zu adaptive samples (finest step %.2f ms, tolerance %.1f mm), %zu pairs, "
              "%zu measurements, %zu events: %.2f s wall (sampling %.2f s of which distance queries %.2f s and posing %.2f s; events %.2f s) = %.1fx real time "
              "(goal >= 20x); before it, once per cell like the field, the links' interior grids %.2f s\n",
              timed.duration(), timeline.times_s.size(), timeline.step_s * 1e3, sp.tolerance_m * 1e3, check_scene.pairs().size(),
              timeline.measurements, events.size(), wall, sampling_wall, timeline.measure_seconds, timeline.state_seconds, wall - sampling_wall,
              timed.duration() / wall, grids_wall);
  return 0;
}
