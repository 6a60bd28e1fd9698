#include "reconstruction/harness_segmentation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include "reconstruction/internal/segmentation_classes.h"
#include "reconstruction/internal/segmentation_steps.h"
#include "twin/core/error.h"
#include "twin/core/kinematics.h"

namespace twin {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The surface a scanner sees of each link: the visual mesh; a robot without any visual is seen
// as its collision meshes (collision-only helper links such as the Panda's *_sc capsules are not
// there to be seen when visuals exist).
std::vector<const Mesh*> seenSurfaces(const RobotModel& robot) {
  bool any_visual = false;
  for (const Link& l : robot.links) any_visual = any_visual || !l.visual.mesh.empty();
  std::vector<const Mesh*> out;
  for (const Link& l : robot.links) {
    const Mesh* m = any_visual ? &l.visual.mesh : &l.collision.mesh;
    out.push_back(m->empty() ? nullptr : m);
  }
  return out;
}

void appendSurfaces(segmentation::LinkSoup& soup, const std::vector<const Mesh*>& surfaces,
                    const std::vector<Eigen::Isometry3d>& T_world_links, int robot) {
  for (std::size_t l = 0; l < surfaces.size(); ++l) {
    if (!surfaces[l]) continue;
    const Mesh& mesh = *surfaces[l];
    const auto offset = int(soup.vertices.size());
    for (const Eigen::Vector3d& v : mesh.vertices) soup.vertices.push_back(T_world_links[l] * v);
    for (const Eigen::Vector3i& t : mesh.triangles) {
      const Eigen::Vector3i g = t + Eigen::Vector3i::Constant(offset);
      soup.triangles.push_back(g);
      soup.tags.push_back(robot * kSegmentationLinkStride + std::int32_t(l));
      const Eigen::Vector3d n = (soup.vertices[std::size_t(g[1])] - soup.vertices[std::size_t(g[0])])
                                    .cross(soup.vertices[std::size_t(g[2])] - soup.vertices[std::size_t(g[0])]);
      const double len = n.norm();
      soup.normals.push_back(len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero());
    }
  }
}

}  // namespace

const char* toString(HarnessSegment::Kind kind) { return kind == HarnessSegment::Kind::kStatic ? "static" : "dynamic"; }

SegmentationResult segmentHarnesses(const PointCloud& cloud, const std::vector<PosedRobot>& robots,
                                    const std::vector<HarnessClamp>& clamps, const SegmentationParams& params) {
  const auto t_start = Clock::now();
  SegmentationResult result;
  SegmentationDiagnostics& diag = result.diagnostics;
  diag.points = cloud.size();

  // Robots at their states: link poses, seen surfaces, joint planes.
  std::vector<std::vector<Eigen::Isometry3d>> T_links;
  std::vector<std::vector<const Mesh*>> surfaces;
  segmentation::LinkSoup soup;
  for (std::size_t r = 0; r < robots.size(); ++r) {
    const PosedRobot& pr = robots[r];
    if (!pr.model) throw InternalError("segmentHarnesses: robot " + pr.name + " has no model");
    if (pr.q.size() != pr.model->dof()) throw InternalError("segmentHarnesses: q of robot " + pr.name + " has the wrong size");
    T_links.push_back(forwardKinematics(*pr.model, pr.T_world_base, pr.q));
    surfaces.push_back(seenSurfaces(*pr.model));
    appendSurfaces(soup, surfaces.back(), T_links.back(), int(r));
    const std::vector<JointCuttingPlane> planes = jointCuttingPlanes(*pr.model, T_links.back(), surfaces.back(), int(r));
    result.joint_planes.insert(result.joint_planes.end(), planes.begin(), planes.end());
  }
  for (std::size_t k = 0; k < clamps.size(); ++k) {
    const HarnessClamp& c = clamps[k];
    if (c.robot < 0 || std::size_t(c.robot) >= robots.size() || c.link < 0 ||
        std::size_t(c.link) >= robots[std::size_t(c.robot)].model->links.size()) {
      throw InternalError("segmentHarnesses: clamp " + c.name + " on an unknown robot or link");
    }
    result.clamp_planes.push_back(clampCuttingPlanes(c, T_links[std::size_t(c.robot)][std::size_t(c.link)], int(k)));
  }

  // Step 1 (Sec. 4.1): nearest link, scan geometry, link points.
  auto t = Clock::now();
  const TriangleDistanceTree tree(soup.vertices, soup.triangles, soup.tags);
  // Exact distances where link points, heights and touching are decided.
  const double exact_range =
      std::max(params.link_distance_max_m + params.harness_diameter_min_m / 2, params.touch_distance_m);
  segmentation::NearestLinks nearest =
      segmentation::nearestLinks(cloud, soup, tree, exact_range, params.max_link_distance_m);
  diag.nearest_link_s = since(t);
  t = Clock::now();
  const segmentation::ScanGeometry geometry = segmentation::scanGeometry(cloud, nearest, params.noise_sigma_m);
  diag.noise_sigma_m = geometry.sigma;
  diag.point_spacing_rad = geometry.angular_step;
  diag.point_spacing_m = geometry.spacing_m;
  const double d_min = params.harness_diameter_min_m, d_max = params.harness_diameter_max_m;
  double sigma_max = 0.0;
  for (double s : geometry.sigma) sigma_max = std::max(sigma_max, s);
  const double height_radius = params.height_radius_m > 0 ? params.height_radius_m : d_min / 2;
  const std::vector<std::uint8_t> link =
      segmentation::linkPoints(cloud, nearest, geometry, params, height_radius, &diag.link_distance_m);
  diag.link_points_s = since(t);

  segmentation::DerivedThresholds th;
  th.bridge_radius = params.bridge_radius_m > 0 ? params.bridge_radius_m : d_min;
  th.static_gap_max = params.static_gap_max_m > 0 ? params.static_gap_max_m : 3.0 * d_max;
  const double per_piece = (d_min / geometry.spacing_m) * (d_min / geometry.spacing_m) / 4.0;
  th.noise_min_points = params.noise_min_points > 0 ? params.noise_min_points
                                                    : std::max<std::int64_t>(10, std::int64_t(std::llround(per_piece)));
  th.touch_distance = params.touch_distance_m > 0 ? params.touch_distance_m : diag.link_distance_m + d_min / 3;
  th.deflection_threshold = params.deflection_threshold_m > 0 ? params.deflection_threshold_m : 1.5 * d_max;
  th.clamp_tolerance = params.clamp_tolerance_m > 0 ? params.clamp_tolerance_m : 3 * sigma_max + 0.001;
  th.clamp_reach = params.clamp_reach_m > 0 ? params.clamp_reach_m : d_max / 2;
  segmentation::ComponentGraphParams graph;
  graph.edge_spacing_factor = params.edge_spacing_factor;
  graph.max_edge_m = std::max(th.bridge_radius, 0.1);
  graph.radius_m = th.bridge_radius;
  // A chain of neighbours from near the robot to beyond max_link_distance steps into this band.
  th.far_distance = params.max_link_distance_m - graph.max_edge_m;
  th.sigma = sigma_max;
  th.spacing = geometry.spacing_m;
  diag.bridge_radius_m = th.bridge_radius;
  diag.static_gap_max_m = th.static_gap_max;
  diag.noise_min_points = th.noise_min_points;
  diag.touch_distance_m = th.touch_distance;
  diag.deflection_threshold_m = th.deflection_threshold;
  diag.clamp_tolerance_m = th.clamp_tolerance;
  diag.clamp_reach_m = th.clamp_reach;

  // Labels so far: link points, clamp points, environment for the rest.
  const std::size_t n = cloud.size();
  result.label.assign(n, std::int32_t(PointLabel::kEnvironment));
  result.instance.assign(n, -1);
  std::map<std::int32_t, int> urdf_clamp_of_tag;
  for (std::size_t k = 0; k < clamps.size(); ++k) {
    if (clamps[k].clamp_link >= 0) urdf_clamp_of_tag[clamps[k].robot * kSegmentationLinkStride + clamps[k].clamp_link] = int(k);
  }
  t = Clock::now();
  std::vector<Eigen::AlignedBox3d> clamp_boxes;
  for (const auto& c : result.clamp_planes) clamp_boxes.push_back(c.worldBounds(th.clamp_tolerance));
  // Clamp points lie on the clamp body's surface (a harness seen beyond the ring but inside the
  // body's box is harness); a clamp without a mesh is its box.
  segmentation::LinkSoup clamp_soup;
  for (std::size_t k = 0; k < clamps.size(); ++k) {
    const Mesh& m = clamps[k].mesh;
    const auto offset = int(clamp_soup.vertices.size());
    for (const Eigen::Vector3d& v : m.vertices) clamp_soup.vertices.push_back(result.clamp_planes[k].T_world_clamp * v);
    for (const Eigen::Vector3i& tri : m.triangles) {
      clamp_soup.triangles.push_back(tri + Eigen::Vector3i::Constant(offset));
      clamp_soup.tags.push_back(std::int32_t(k));
    }
  }
  const TriangleDistanceTree clamp_tree(clamp_soup.vertices, clamp_soup.triangles, clamp_soup.tags);
  std::vector<std::uint8_t> node(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t tag = nearest.tag[i];
    if (link[i]) {
      const auto it = urdf_clamp_of_tag.find(tag);
      if (it != urdf_clamp_of_tag.end()) {
        result.label[i] = std::int32_t(PointLabel::kClamp);
        result.instance[i] = it->second;
      } else {
        result.label[i] = std::int32_t(PointLabel::kLink);
        result.instance[i] = tag;
      }
      continue;
    }
    ++diag.candidate_points;
    if (!std::isfinite(nearest.distance[i])) continue;
    ++diag.near_points;
    const int c = segmentation::clampHolding(result.clamp_planes, clamp_boxes, cloud.positions[i].cast<double>(),
                                             th.clamp_tolerance, 2.0 * sigma_max);
    if (c >= 0) {
      const SurfaceNearest on = clamp_tree.nearest(cloud.positions[i].cast<double>(), th.clamp_tolerance);
      if (clamps[std::size_t(c)].mesh.empty() || on.triangle >= 0) {
        result.label[i] = std::int32_t(PointLabel::kClamp);
        result.instance[i] = on.triangle >= 0 ? on.tag : c;
        continue;
      }
    }
    node[i] = 1;
  }
  diag.clamp_points_s = since(t);

  // Step 2: components, bridged.
  t = Clock::now();
  std::size_t count = 0;
  std::vector<std::int32_t> component =
      segmentation::connectedComponents(cloud, node, geometry, result.clamp_planes, graph, &count);
  {
    const std::vector<segmentation::ComponentFacts> facts =
        segmentation::componentFacts(cloud, component, count, nearest, result.clamp_planes, th);
    std::vector<std::uint8_t> join(count, 0);
    bool any = false;
    for (std::size_t c = 0; c < count; ++c) {
      join[c] = facts[c].floating() ? 1 : 0;
      any = any || join[c];
    }
    if (any) {
      std::vector<std::uint32_t> candidates;
      for (std::size_t i = 0; i < n; ++i) {
        if (node[i]) candidates.push_back(std::uint32_t(i));
      }
      component = segmentation::bridgeComponents(cloud, component, count, join, candidates, th.bridge_radius,
                                                 result.clamp_planes, &count, &diag.bridged_components);
    }
  }
  {
    // A run still floating that lies along the links (its deflection quantile within the
    // threshold) and continues a component that touches a link across an occlusion gap is part
    // of that harness.
    const std::vector<segmentation::ComponentFacts> facts =
        segmentation::componentFacts(cloud, component, count, nearest, result.clamp_planes, th);
    std::vector<std::vector<double>> distances(count);
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t c = component[i];
      if (c >= 0 && facts[std::size_t(c)].floating()) distances[std::size_t(c)].push_back(double(nearest.distance[i]));
    }
    std::vector<std::uint8_t> join(count, 0), target(count, 0);
    bool any = false;
    for (std::size_t c = 0; c < count; ++c) {
      target[c] = facts[c].touches_link && !facts[c].far ? 1 : 0;
      if (!facts[c].floating() || distances[c].size() < 3) continue;
      std::vector<double>& d = distances[c];
      const std::size_t k = std::min(d.size() - 1, std::size_t(params.deflection_quantile * double(d.size())));
      std::nth_element(d.begin(), d.begin() + std::ptrdiff_t(k), d.end());
      join[c] = d[k] <= th.deflection_threshold ? 1 : 0;
      any = any || join[c];
    }
    if (any) {
      std::size_t joined = 0;
      component = segmentation::joinAcrossGaps(cloud, component, count, join, target, th.bridge_radius,
                                               th.static_gap_max, &count, &joined);
      diag.bridged_components += joined;
    }
  }
  diag.components = count;
  diag.components_s = since(t);

  // Steps 3-5: classes, static and dynamic segments, joint planes.
  t = Clock::now();
  segmentation::classifySegments(cloud, component, count, nearest, geometry, tree, clamps, result, th, params);
  if (params.infer_hidden_ends) segmentation::inferHiddenEnds(cloud, result);
  diag.classification_s = since(t);

  // Mixed pixels beyond the harnesses: a return from between two surfaces at a depth edge lies on
  // no surface with its grid neighbours. Left in the environment they would be obstacles floating
  // in the air, in the robot's path (the interference check reads the environment from here).
  t = Clock::now();
  if (geometry.grid) {
    std::vector<std::size_t> environment;
    for (std::size_t i = 0; i < n; ++i) {
      if (result.label[i] == std::int32_t(PointLabel::kEnvironment)) environment.push_back(i);
    }
    const std::vector<std::uint8_t> outlier =
        segmentation::surfaceOutliers(cloud, environment, geometry, params.harness_diameter_min_m / 4.0, true);
    for (std::size_t k = 0; k < environment.size(); ++k) {
      if (outlier[k]) result.label[environment[k]] = std::int32_t(PointLabel::kNoise);
    }
  }
  diag.environment_noise_s = since(t);

  result.link_distance_m = std::move(nearest.distance);
  result.nearest_link = std::move(nearest.tag);
  for (std::int32_t l : result.label) {
    if (l >= 0 && l < 6) ++diag.label_counts[l];
  }
  diag.total_s = since(t_start);
  return result;
}

PointCloud labelledCloud(const PointCloud& cloud, const SegmentationResult& result) {
  if (result.label.size() != cloud.size() || result.instance.size() != cloud.size()) {
    throw InternalError("labelledCloud: the result does not belong to this cloud");
  }
  PointCloud out = cloud;
  out.label = result.label;
  out.instance = result.instance;
  return out;
}

}  // namespace twin
