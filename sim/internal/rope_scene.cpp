#include "sim/internal/rope_scene.h"

#include <algorithm>
#include <cmath>

#include "sim/internal/number_text.h"
#include "twin/core/error.h"
#include "twin/core/kinematics.h"

namespace twin::sim::internal {
namespace {

using Vec3 = Eigen::Vector3d;

double polylineLength(const std::vector<Vec3>& p) {
  double len = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) len += (p[i] - p[i - 1]).norm();
  return len;
}

}  // namespace

std::string ropeLabel(const RopeSpec& spec) {
  return "rope '" + spec.name + "' (harness " + std::to_string(spec.harness_id) + ")";
}

PreparedRope prepareRope(const RopeSpec& spec, const std::vector<Eigen::Isometry3d>& T_world_links,
                         const std::vector<int>& link_colliders, const RopeSceneSettings& settings) {
  const std::string where = ropeLabel(spec);
  auto bad = [&](const std::string& field, const std::string& expected, const std::string& found) {
    return InputError(spec.source, where, field, expected, found);
  };
  if (spec.centerline.size() < 2) throw bad("centerline", "at least 2 points", std::to_string(spec.centerline.size()));
  for (std::size_t i = 0; i < spec.centerline.size(); ++i)
    if (!spec.centerline[i].allFinite()) throw bad("centerline[" + std::to_string(i) + "]", "finite coordinates", pointText(spec.centerline[i]));
  if (spec.radius.empty()) throw bad("radius", "a radius per centerline point (or one)", "none");
  if (spec.radius.size() != 1 && spec.radius.size() != spec.centerline.size()) {
    throw bad("radius", std::to_string(spec.centerline.size()) + " values (one per centerline point)",
              std::to_string(spec.radius.size()));
  }
  for (double r : spec.radius)
    if (!(r > 0.0) || !std::isfinite(r)) throw bad("radius", "finite radii > 0 m", numberText(r));
  const ClampAttachment* clamps[2] = {&spec.clamp_a, &spec.clamp_b};
  Vec3 point[2], axis[2];
  for (int e = 0; e < 2; ++e) {
    const ClampAttachment& c = *clamps[e];
    if (c.link < 0 || c.link >= static_cast<int>(T_world_links.size())) {
      throw bad(std::string("clamp ") + (e == 0 ? "a" : "b") + " '" + c.name + "' link", "a link of the robot",
                std::to_string(c.link));
    }
    if (!c.T_link_clamp.matrix().allFinite()) throw bad("clamp '" + c.name + "' T_link_clamp", "a finite pose", "non-finite");
    const Eigen::Isometry3d T = T_world_links[c.link] * c.T_link_clamp;
    point[e] = T.translation();
    axis[e] = T.linear().col(0).normalized();
  }
  PreparedRope out;
  std::vector<Vec3> line = spec.centerline;
  std::vector<double> radius = spec.radius.size() == 1 ? std::vector<double>(line.size(), spec.radius[0]) : spec.radius;
  // Orient: clamp a nearer the first point than the last.
  if ((point[0] - line.front()).norm() + (point[1] - line.back()).norm() >
      (point[0] - line.back()).norm() + (point[1] - line.front()).norm()) {
    std::reverse(line.begin(), line.end());
    std::reverse(radius.begin(), radius.end());
  }
  out.max_radius_m = *std::max_element(radius.begin(), radius.end());
  const double seg = std::min(settings.max_segment_length_m, settings.segment_over_radius * out.max_radius_m);
  // The polyline clamp a -> centerline -> clamp b, without centerline points within one segment
  // of a clamp (they would make a zig-zag at the clamp).
  out.initial.push_back(point[0]);
  std::vector<double> keep_r{radius.front()};
  for (std::size_t i = 0; i < line.size(); ++i) {
    if ((line[i] - point[0]).norm() < seg || (line[i] - point[1]).norm() < seg) continue;
    out.initial.push_back(line[i]);
    keep_r.push_back(radius[i]);
  }
  out.initial.push_back(point[1]);
  keep_r.push_back(radius.back());
  const double total = polylineLength(out.initial);
  double s = 0.0;
  for (std::size_t i = 0; i < out.initial.size(); ++i) {
    if (i > 0) s += (out.initial[i] - out.initial[i - 1]).norm();
    out.profile_s.push_back(total > 0.0 ? s / total : 0.0);
    out.profile_r.push_back(keep_r[i]);
  }
  // Tangents: the clamp's x axis, signed to point into the rope (towards the polyline a few
  // segments on).
  for (int e = 0; e < 2; ++e) {
    const Vec3 far = e == 0 ? out.initial[std::min<std::size_t>(3, out.initial.size() - 1)]
                            : out.initial[out.initial.size() - 1 - std::min<std::size_t>(3, out.initial.size() - 1)];
    Vec3 t = axis[e];
    if (t.dot(far - point[e]) < 0.0) t = -t;
    RopeEnd& end = e == 0 ? out.a : out.b;
    end.point = point[e];
    end.tangent = t;
    end.collider = link_colliders.at(clamps[e]->link);
  }
  RopeParams& p = out.params;
  p.name = spec.name.empty() ? "harness " + std::to_string(spec.harness_id) : spec.name;
  p.source = spec.source;
  p.length_m = spec.length_m > 0.0 ? spec.length_m : total;
  p.radius_m = out.max_radius_m;  // conservative for contact: the thickest section everywhere
  p.segment_length_m = seg;
  p.mass_per_m = spec.material.mass_per_m;
  p.bending_stiffness_Nm2 = spec.material.bending_stiffness_Nm2;
  p.friction = spec.material.friction;
  p.damping_per_s = spec.material.damping_per_s;
  p.contact_free_end_m = settings.contact_free_end_m;
  return out;
}

RopeScene buildRopeScene(const RobotModel& robot, const RobotColliders& colliders,
                         const Eigen::Isometry3d& T_world_base, const Eigen::VectorXd& q,
                         const std::vector<RopeSpec>& specs, const std::vector<EnvironmentBox>& environment,
                         const RopeSceneSettings& settings, const std::vector<Mesh>& obstacles) {
  RopeScene scene{RopeWorld(settings.world), {}, -1, {}, {}, {}};
  const std::vector<Eigen::Isometry3d> T = forwardKinematics(robot, T_world_base, q);
  scene.link_colliders = colliders.addTo(scene.world, T);
  if (!environment.empty()) {
    std::vector<Mesh> boxes;
    for (const EnvironmentBox& b : environment) boxes.push_back(environmentBoxMesh(b));
    Collider env;
    env.name = "environment";
    scene.environment_collider = scene.world.addCollider(env, boxes);
  }
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    Collider c;
    c.mesh = obstacles[k];
    c.name = "obstacle " + std::to_string(k);
    scene.world.addCollider(c);
  }
  for (const RopeSpec& spec : specs) {
    PreparedRope pr = prepareRope(spec, T, scene.link_colliders, settings);
    const int index = scene.world.addRope(pr.params, pr.a, pr.b, pr.initial);
    scene.ropes.push_back(index);
    const int n = static_cast<int>(scene.world.ropeNodes(index).size());
    std::vector<double> nr(n);
    std::size_t k = 0;
    for (int i = 0; i < n; ++i) {
      const double f = static_cast<double>(i) / (n - 1);
      while (k + 2 < pr.profile_s.size() && pr.profile_s[k + 1] < f) ++k;
      const double span = pr.profile_s[k + 1] - pr.profile_s[k];
      const double w = span > 0.0 ? std::clamp((f - pr.profile_s[k]) / span, 0.0, 1.0) : 0.0;
      nr[i] = (1.0 - w) * pr.profile_r[k] + w * pr.profile_r[k + 1];
    }
    scene.node_radius.push_back(std::move(nr));
    scene.prepared.push_back(std::move(pr));
  }
  return scene;
}

}  // namespace twin::sim::internal
