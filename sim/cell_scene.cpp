#include "sim/cell_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/catenary.h"
#include "sim/harness_geometry.h"
#include "sim/rope_simulation.h"
#include "twin/core/closest_point.h"
#include "twin/core/counter_rng.h"
#include "twin/core/error.h"
#include "twin/core/kinematics.h"

namespace twin::sim {
namespace {

constexpr double kSampleSpacing = 0.01;  // m between centerline samples of the truth
constexpr double kObstaclePiece = 0.03;  // m: capsule length of a harness as an obstacle to later ropes
// A settled rope longer than its rest length by more than this is pulled taut around the links:
// the harness is too short for its routing.
constexpr double kMaxStretch = 0.02;

SettleParams synthSettle() {
  SettleParams p;
  p.max_time_s = 40.0;  // simulated; slack branches sliding along a link take a while
  return p;
}

void checkStretch(const DrapeResult& d, const std::string& cell_file, long line, const std::string& field) {
  if (d.settle.max_stretch > kMaxStretch) {
    throw InputError(cell_file, lineRef(line), field,
                     "a length that reaches around the links between its clamps without pulling taut",
                     "the rope stretched by " + std::to_string(100 * d.settle.max_stretch) + " %");
  }
}

const ClampTruth* findClamp(const std::vector<ClampTruth>& clamps, const std::string& name) {
  for (const auto& c : clamps) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

std::uint64_t harnessSeed(std::uint64_t seed, int id) { return splitmix64(seed ^ (0x4A5E55ull + std::uint64_t(id))); }

// Lowest point of everything in the cell that a harness could rest on (the floor top).
double floorHeight(const std::vector<ScanSurface>& surfaces) {
  double z = std::numeric_limits<double>::infinity();
  for (const auto& s : surfaces) {
    if (s.label != PointLabel::kEnvironment || s.mesh.empty()) continue;
    z = std::min(z, s.mesh.bounds().max().z());
  }
  return z;
}

// How deep the rope's nodes (with its radius) reach into the colliders: the closest point's face
// normal tells inside from outside on closed meshes.
double penetration(const std::vector<Eigen::Vector3d>& nodes, double radius, const std::vector<Collider>& colliders) {
  double total = 0;
  for (const Collider& c : colliders) {
    const Eigen::AlignedBox3d box = c.mesh.bounds();
    const Eigen::Isometry3d T_body_world = c.T_world_body.inverse();
    for (std::size_t i = 1; i + 1 < nodes.size(); ++i) {
      const Eigen::Vector3d p = T_body_world * nodes[i];
      if (box.exteriorDistance(p) > radius) continue;
      const MeshClosestPoint q = closestPointOnMesh(p, c.mesh);
      const double signed_distance = (p - q.point).dot(q.normal) >= 0 ? q.distance : -q.distance;
      if (signed_distance < radius) total += radius - signed_distance;
    }
  }
  return total;
}

// Bullet's rope must start outside the colliders (a node inside a link is pushed out to either
// side and the rope wraps around it). The catenary hangs down through the arm it should drape
// over, so the rope starts as a catenary of its length bulging up, sideways or down - whichever
// reaches least into the colliders, up first - and then falls into place.
std::vector<Eigen::Vector3d> collisionFreeStart(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double length,
                                                double radius, const std::vector<Collider>& colliders,
                                                const std::string& source) {
  const Eigen::Vector3d chord = b - a;
  Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(chord);
  if (side.norm() < 1e-9) side = Eigen::Vector3d::UnitX();
  side.normalize();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const std::vector<Eigen::Vector3d> bulges = {up, (up + side).normalized(), (up - side).normalized(), side, -side,
                                               (-up + side).normalized(), (-up - side).normalized(), -up};
  const int segments = std::max(16, int(std::ceil(length / 0.02)));
  std::vector<Eigen::Vector3d> best;
  double best_depth = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& bulge : bulges) {
    // A catenary under "gravity" -bulge sags towards +bulge.
    std::vector<Eigen::Vector3d> nodes = Catenary::between(a, b, length, -bulge, source).sample(segments);
    const double depth = penetration(nodes, radius, colliders);
    if (depth < best_depth - 1e-9) {
      best_depth = depth;
      best = std::move(nodes);
    }
    if (best_depth == 0) break;
  }
  return best;
}

// A static harness: trunk and branches laid on its link, in the link frame, then posed.
HarnessTruth buildStatic(const HarnessSpec& spec, int id, const RobotModel& robot, const RobotTruth& pose,
                         double irregularity, std::uint64_t seed, const std::string& cell_file) {
  const int link = robot.linkIndex(spec.link);
  if (link < 0) {
    throw InputError(cell_file, lineRef(spec.line), "harnesses." + spec.name + ".link", "a link of " + robot.name, spec.link);
  }
  const Mesh& surface = robot.links[std::size_t(link)].visual.mesh.empty() ? robot.links[std::size_t(link)].collision.mesh
                                                                           : robot.links[std::size_t(link)].visual.mesh;
  const Eigen::Isometry3d& T = pose.T_world_links[std::size_t(link)];
  HarnessTruth h;
  h.id = id;
  h.name = spec.name;
  h.kind = spec.kind;
  h.branched = spec.branched();
  h.robot = spec.robot;
  h.parent_links = {spec.link};

  // Tree polylines in the link frame; branch k starts at the nearest sample of the tree so far.
  std::vector<std::vector<Eigen::Vector3d>> paths;
  std::vector<double> radii;
  struct Attach { std::size_t path; std::size_t sample; };
  std::vector<Attach> attachments;
  for (std::size_t r = 0; r < spec.routes.size(); ++r) {
    const HarnessRoute& route = spec.routes[r];
    std::vector<Eigen::Vector3d> path = smoothRoute(route.waypoints, kSampleSpacing);
    if (spec.snap_to_surface && !surface.empty()) path = layOnSurface(path, route.radius_m, surface);
    if (r > 0) {
      double best = std::numeric_limits<double>::infinity();
      Attach at{0, 0};
      for (std::size_t p = 0; p < paths.size(); ++p) {
        for (std::size_t s = 0; s < paths[p].size(); ++s) {
          const double d = (paths[p][s] - path.front()).norm();
          if (d < best) {
            best = d;
            at = {p, s};
          }
        }
      }
      // The branch leaves the tree's centerline at the junction.
      path.insert(path.begin(), paths[at.path][at.sample]);
      attachments.push_back(at);
    }
    paths.push_back(std::move(path));
    radii.push_back(route.radius_m);
  }

  // Split every path at the junctions on it, so that branches are the edges of the tree.
  std::vector<std::vector<std::size_t>> cuts(paths.size());
  for (const Attach& a : attachments) cuts[a.path].push_back(a.sample);
  Mesh mesh;
  for (std::size_t p = 0; p < paths.size(); ++p) {
    std::vector<std::size_t> c = cuts[p];
    c.push_back(0);
    c.push_back(paths[p].size() - 1);
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    for (std::size_t k = 0; k + 1 < c.size(); ++k) {
      HarnessBranchTruth b;
      for (std::size_t s = c[k]; s <= c[k + 1]; ++s) b.centerline.push_back(T * paths[p][s]);
      b.radius.assign(b.centerline.size(), radii[p]);
      if (b.centerline.size() >= 2) {
        h.length_m += polylineLength(b.centerline);
        h.branches.push_back(std::move(b));
      }
    }
    const std::vector<double> r(paths[p].size(), radii[p]);
    mesh.append(irregularTube(paths[p], r, irregularity, harnessSeed(seed, id) + p));
  }
  h.mesh = mesh.transformed(T);
  // Ends: the trunk's two ends and every branch's far end; junctions: where branches leave.
  h.ends.push_back(T * paths[0].front());
  h.ends.push_back(T * paths[0].back());
  for (std::size_t p = 1; p < paths.size(); ++p) h.ends.push_back(T * paths[p].back());
  for (const Attach& a : attachments) h.junctions.push_back(T * paths[a.path][a.sample]);
  return h;
}

HarnessTruth buildDynamic(const HarnessSpec& spec, int id, const std::vector<ClampTruth>& clamps,
                          const std::vector<Collider>& colliders, double floor_z, double irregularity,
                          std::uint64_t seed, const std::string& cell_file) {
  const ClampTruth* a = findClamp(clamps, spec.from_clamp);
  const ClampTruth* b = findClamp(clamps, spec.to_clamp);
  const Eigen::Vector3d pa = a->T_world_clamp.translation(), pb = b->T_world_clamp.translation();
  const double dist = (pb - pa).norm();
  const std::string field = "harnesses." + spec.name + ".length_m";
  if (spec.length_m <= dist * 1.001) {
    throw InputError(cell_file, lineRef(spec.line), field,
                     "a length longer than the distance between its clamps (" + std::to_string(dist) + " m)",
                     std::to_string(spec.length_m) + " m");
  }
  // A harness so long that its free catenary reaches the floor is not a dress pack but a cable on
  // the floor: the rope model (no self contact) cannot represent it.
  const Catenary free = Catenary::between(pa, pb, spec.length_m, Eigen::Vector3d(0, 0, -9.81), cell_file);
  if (std::isfinite(floor_z) && free.lowestPoint().z() - spec.radius_m < floor_z) {
    throw InputError(cell_file, lineRef(spec.line), field,
                     "a length whose slack hangs above the floor (at most about " +
                         std::to_string(dist + 2 * std::max(0.0, std::min(pa.z(), pb.z()) - floor_z)) + " m)",
                     std::to_string(spec.length_m) + " m");
  }
  // Tangents leave each clamp along its x axis, pointing into the rope (towards the other clamp).
  auto tangent = [](const ClampTruth& c, const Eigen::Vector3d& towards) {
    Eigen::Vector3d x = c.T_world_clamp.linear().col(0);
    if (x.dot(towards - c.T_world_clamp.translation()) < 0) x = -x;
    return x;
  };
  RopeParams rope;
  rope.length_m = spec.length_m;
  rope.radius_m = spec.radius_m;
  rope.name = spec.name;
  rope.source = cell_file;
  rope.contact_free_end_m = 0.06;  // the clamp holds the rope close to its link
  const RopeEnd ea{pa, tangent(*a, pb), -1}, eb{pb, tangent(*b, pa), -1};
  const DrapeResult drape = drapeRope(rope, ea, eb, colliders, {}, synthSettle(),
                                      collisionFreeStart(pa, pb, spec.length_m, spec.radius_m, colliders, cell_file));
  checkStretch(drape, cell_file, spec.line, field);
  const std::vector<Eigen::Vector3d> trunk = resampleByLength(drape.centerline, kSampleSpacing);

  HarnessTruth h;
  h.id = id;
  h.name = spec.name;
  h.kind = spec.kind;
  h.branched = spec.branched();
  h.robot = spec.robot;
  h.parent_links = {a->link, b->link};
  h.clamps = {a->name, b->name};
  h.settled = drape.settle.converged;
  h.settle_time_s = drape.settle.time_s;
  h.stretch = drape.settle.max_stretch;
  h.max_node_speed_m_per_s = drape.settle.max_node_speed_m_per_s;
  h.ends = {trunk.front(), trunk.back()};
  Mesh mesh = irregularTube(trunk, std::vector<double>(trunk.size(), spec.radius_m), irregularity, harnessSeed(seed, id));

  // Branches hang from a trunk sample (a hinge: the junction holds the point, not the direction)
  // to their own clamp; the trunk is cut there so that truth branches are the tree's edges.
  const double trunk_len = polylineLength(trunk);
  std::vector<std::size_t> cuts = {0, trunk.size() - 1};
  for (std::size_t k = 0; k < spec.dynamic_branches.size(); ++k) {
    const DynamicBranch& br = spec.dynamic_branches[k];
    const ClampTruth* c = findClamp(clamps, br.to_clamp);
    double s = 0;
    std::size_t at = 0;
    for (std::size_t i = 1; i < trunk.size() && s < br.at_fraction * trunk_len; ++i) {
      s += (trunk[i] - trunk[i - 1]).norm();
      at = i;
    }
    const Eigen::Vector3d pj = trunk[at], pc = c->T_world_clamp.translation();
    if (br.length_m <= (pc - pj).norm() * 1.001) {
      throw InputError(cell_file, lineRef(br.line), "harnesses." + spec.name + ".branches.length_m",
                       "a length longer than the distance from the junction to its clamp (" +
                           std::to_string((pc - pj).norm()) + " m)",
                       std::to_string(br.length_m) + " m");
    }
    RopeParams bp = rope;
    bp.length_m = br.length_m;
    bp.radius_m = br.radius_m;
    bp.name = spec.name + "/branch " + std::to_string(k);
    bp.contact_free_end_m = 0.06;
    const DrapeResult bd = drapeRope(bp, RopeEnd{pj, Eigen::Vector3d::Zero(), -1}, RopeEnd{pc, tangent(*c, pj), -1},
                                     colliders, {}, synthSettle(), collisionFreeStart(pj, pc, br.length_m, br.radius_m, colliders, cell_file));
    checkStretch(bd, cell_file, br.line, "harnesses." + spec.name + ".branches.length_m");
    HarnessBranchTruth branch;
    branch.centerline = resampleByLength(bd.centerline, kSampleSpacing);
    branch.centerline.front() = pj;
    branch.radius.assign(branch.centerline.size(), br.radius_m);
    mesh.append(irregularTube(branch.centerline, branch.radius, irregularity, harnessSeed(seed, id) + 1 + k));
    h.length_m += polylineLength(branch.centerline);
    h.ends.push_back(branch.centerline.back());
    h.junctions.push_back(pj);
    h.clamps.push_back(c->name);
    h.parent_links.push_back(c->link);
    h.settled = h.settled && bd.settle.converged;
    h.stretch = std::max(h.stretch, bd.settle.max_stretch);
    h.max_node_speed_m_per_s = std::max(h.max_node_speed_m_per_s, bd.settle.max_node_speed_m_per_s);
    h.branches.push_back(std::move(branch));
    cuts.push_back(at);
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    HarnessBranchTruth piece;
    piece.centerline.assign(trunk.begin() + long(cuts[k]), trunk.begin() + long(cuts[k + 1]) + 1);
    piece.radius.assign(piece.centerline.size(), spec.radius_m);
    h.length_m += polylineLength(piece.centerline);
    h.branches.insert(h.branches.begin() + long(k), std::move(piece));
  }
  h.mesh = std::move(mesh);
  return h;
}

// What a dynamic harness drapes over: the links and the environment, the clamps that do not hold it
// and the harnesses laid before it (a dress pack goes in one harness after another). Without the
// last two a rope settles through a neighbouring clamp or inside another harness, and the scan of
// the cell shows tubes no real dress pack could form.
std::vector<Collider> ropeObstacles(const std::vector<Collider>& colliders, const HarnessSpec& spec,
                                    const CellScene& scene) {
  std::vector<Collider> out = colliders;
  std::vector<std::string> own = {spec.from_clamp, spec.to_clamp};
  for (const DynamicBranch& b : spec.dynamic_branches) own.push_back(b.to_clamp);
  for (const ClampTruth& c : scene.clamps) {
    if (std::find(own.begin(), own.end(), c.name) == own.end() && !c.mesh.empty()) {
      out.push_back({c.mesh, Eigen::Isometry3d::Identity(), false, "clamp " + c.name});
    }
  }
  for (const HarnessTruth& h : scene.harnesses) {
    Mesh tube;
    for (const HarnessBranchTruth& b : h.branches) tube.append(tubeObstacle(b.centerline, b.radius, kObstaclePiece));
    if (!tube.empty()) out.push_back({std::move(tube), Eigen::Isometry3d::Identity(), false, "harness " + h.name});
  }
  return out;
}

}  // namespace

CellScene buildCellScene(const CellConfig& cell, const SynthConfig& synth, const std::vector<RobotModel>& robots,
                         const std::vector<ClampModel>& clamp_models, std::uint64_t seed) {
  const std::string file = cell.file.string();
  CellScene scene;
  std::vector<Collider> colliders;
  for (std::size_t r = 0; r < cell.robots.size(); ++r) {
    const RobotModel& model = robots[r];
    const TruthRobotState& truth = synth.truth[r];
    RobotTruth rt;
    rt.name = cell.robots[r].name;
    rt.T_world_base = truth.T_world_base;
    rt.q = applyJointValues(neutralJointVector(model),
                            resolveJointValues(truth.joints_deg, model, file, "truth." + rt.name + ".joints_deg"));
    rt.T_world_links = forwardKinematics(model, rt.T_world_base, rt.q);
    for (std::size_t l = 0; l < model.links.size(); ++l) {
      const Link& link = model.links[l];
      // Only what a link looks like is scanned: collision-only links (the Panda's *_sc capsules)
      // are not there to be seen.
      if (link.visual.mesh.empty()) continue;
      ScanSurface s;
      s.mesh = link.visual.mesh.transformed(rt.T_world_links[l]);
      s.label = PointLabel::kLink;
      s.instance = std::int32_t(r) * kLinkInstanceStride + std::int32_t(l);
      s.material = {{235, 120, 20}, 0.55};  // robot orange
      scene.surfaces.push_back(std::move(s));
      const Mesh& c = link.collision.mesh.empty() ? link.visual.mesh : link.collision.mesh;
      colliders.push_back({c, rt.T_world_links[l], false, model.name + "/" + link.name});
    }
    scene.robots.push_back(std::move(rt));
  }
  for (std::size_t i = 0; i < synth.environment.size(); ++i) {
    const EnvironmentObject& o = synth.environment[i];
    scene.surfaces.push_back({o.mesh, PointLabel::kEnvironment, std::int32_t(i), o.material});
    colliders.push_back({o.mesh, Eigen::Isometry3d::Identity(), false, o.name});
  }
  for (std::size_t i = 0; i < cell.clamps.size(); ++i) {
    const ClampConfig& c = cell.clamps[i];
    const int r = cell.robotIndex(c.robot);
    const int link = robots[std::size_t(r)].linkIndex(c.link);
    ClampTruth ct;
    ct.name = c.name;
    ct.robot = c.robot;
    ct.link = c.link;
    ct.T_world_clamp = scene.robots[std::size_t(r)].T_world_links[std::size_t(link)] * c.pose;
    ct.mesh = clamp_models[i].mesh.transformed(ct.T_world_clamp);
    scene.surfaces.push_back({ct.mesh, PointLabel::kClamp, std::int32_t(i), {{60, 60, 65}, 0.35}});
    scene.clamps.push_back(std::move(ct));
  }
  const double floor_z = floorHeight(scene.surfaces);
  for (std::size_t i = 0; i < synth.harnesses.size(); ++i) {
    const HarnessSpec& spec = synth.harnesses[i];
    HarnessTruth h;
    if (spec.kind == HarnessSpec::Kind::kStatic) {
      const int r = cell.robotIndex(spec.robot);
      h = buildStatic(spec, int(i), robots[std::size_t(r)], scene.robots[std::size_t(r)], synth.surface_irregularity_m, seed, file);
    } else {
      h = buildDynamic(spec, int(i), scene.clamps, ropeObstacles(colliders, spec, scene), floor_z,
                       synth.surface_irregularity_m, seed, file);
    }
    const PointLabel label = spec.kind == HarnessSpec::Kind::kStatic ? PointLabel::kStaticHarness : PointLabel::kDynamicHarness;
    scene.surfaces.push_back({h.mesh, label, std::int32_t(i), spec.material});
    scene.harnesses.push_back(std::move(h));
  }
  return scene;
}

}  // namespace twin::sim
