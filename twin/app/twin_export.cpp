#include "twin/app/internal/twin_export.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "twin/app/internal/harness_stage.h"
#include "twin/app/internal/twin_glb.h"
#include "twin/app/internal/twin_urdf.h"
#include "twin/core/atomic_file.h"
#include "twin/core/error.h"
#include "twin/core/kinematics.h"
#include "twin/core/mesh_io.h"
#include "twin/core/point_io.h"

namespace twin::app {
namespace {
namespace fs = std::filesystem;

std::string linkName(const std::vector<RobotModel>& robots, int robot, int link) {
  return robots[std::size_t(robot)].links[std::size_t(link)].name;
}

// The link most of the segment's points are nearest to (a dynamic harness without clamps has no
// other link to be expressed in); {-1, -1} when none is near.
std::pair<int, int> majorityLink(const SegmentationResult& seg, const std::vector<std::size_t>& points) {
  std::map<std::int32_t, std::size_t> votes;
  for (std::size_t i : points) {
    if (i < seg.nearest_link.size() && seg.nearest_link[i] >= 0) ++votes[seg.nearest_link[i]];
  }
  std::int32_t best = -1;
  std::size_t most = 0;
  for (const auto& [code, n] : votes) {
    if (n > most) best = code, most = n;
  }
  if (best < 0) return {-1, -1};
  return {best / kSegmentationLinkStride, best % kSegmentationLinkStride};
}

TwinBranch branchOf(const HarnessBranch& b, const Eigen::Isometry3d& T_link_world) {
  TwinBranch t;
  t.centerline = b.centerline;
  t.radius = b.radius_m;
  t.interpolated = b.interpolated;
  t.arc_length_m = b.arc_length_m;
  for (const Eigen::Vector3d& p : b.control_points) t.control_points_link.push_back(T_link_world * p);
  t.knots = b.knots;
  return t;
}

// Arc-length spans of interpolated radius (from the last fitted sample before a run of guesses to
// the first one after it), branches concatenated; and per branch the share of fitted samples.
void spansAndConfidence(TwinHarness& h) {
  double offset = 0.0;
  for (const TwinBranch& b : h.branches) {
    const std::size_t n = b.centerline.size();
    std::size_t fitted = 0;
    for (std::size_t i = 0; i < n;) {
      const bool guess = i < b.interpolated.size() && b.interpolated[i];
      if (!guess) {
        ++fitted;
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < n && j < b.interpolated.size() && b.interpolated[j]) ++j;
      const double s0 = b.arc_length_m[i > 0 ? i - 1 : 0];
      const double s1 = b.arc_length_m[j < n ? j : n - 1];
      h.interpolated_spans_m.push_back({offset + s0, offset + s1});
      i = j;
    }
    h.confidence.push_back(n ? double(fitted) / double(n) : 0.0);
    if (!b.arc_length_m.empty()) offset += b.arc_length_m.back();
  }
}

Rgb8 labelColor(std::int32_t label) {
  switch (PointLabel(label)) {
    case PointLabel::kEnvironment: return {150, 150, 150};
    case PointLabel::kLink: return {70, 110, 200};
    case PointLabel::kStaticHarness: return {240, 150, 30};
    case PointLabel::kDynamicHarness: return {220, 40, 40};
    case PointLabel::kClamp: return {40, 180, 60};
    case PointLabel::kNoise: return {60, 60, 60};
    default: return {200, 200, 200};
  }
}

}  // namespace

std::string twinUrdfName(const std::string& name, std::size_t robot_count) {
  return robot_count == 1 ? std::string("robot_twin.urdf") : "robot_twin_" + name + ".urdf";
}

TwinExportResult exportTwin(const TwinExportInputs& in, const fs::path& dir) {
  const CellConfig& cell = *in.cell;
  const std::vector<RobotModel>& robots = *in.robots;
  const std::vector<HarnessClamp>& clamps = *in.clamps;
  const SegmentationResult& seg = *in.segmentation;
  const FitStageResult& fit = *in.fit;
  TwinExportResult out;
  TwinDescription& t = out.twin;
  t.cell = cell.name;
  t.cell_file = fs::absolute(cell.file);
  t.seed = cell.seed;
  t.safety_margin_m = cell.safety_margin_m;

  // Robots at their fitted state.
  std::vector<std::vector<Eigen::Isometry3d>> T_world_links;
  for (std::size_t r = 0; r < robots.size(); ++r) {
    const ArticulatedFitResult& f = fit.robots[r];
    const RobotModel& m = robots[r];
    T_world_links.push_back(forwardKinematics(m, f.T_world_base, f.q));
    TwinRobot tr;
    tr.name = cell.robots[r].name;
    tr.source_urdf = fs::absolute(m.source_file);
    tr.urdf = twinUrdfName(tr.name, robots.size());
    tr.T_world_base = f.T_world_base;
    const std::vector<std::string> names = m.jointNames();
    for (int k = 0; k < m.dof(); ++k) {
      const bool prismatic = m.joints[std::size_t(m.actuated_joints[std::size_t(k)])].type == JointType::kPrismatic;
      tr.joints.push_back({names[std::size_t(k)], f.q[k], !prismatic});
    }
    for (int k : f.unobservable_joints) tr.unobservable_joints.push_back(names[std::size_t(k)]);
    tr.converged = f.converged();
    t.robots.push_back(tr);
  }

  // Clamps.
  const std::vector<Eigen::Isometry3d> T_world_clamps = clampPoses(clamps, T_world_links);
  for (std::size_t k = 0; k < clamps.size(); ++k) {
    const HarnessClamp& c = clamps[k];
    TwinClamp tc;
    tc.name = c.name;
    tc.robot = cell.robots[std::size_t(c.robot)].name;
    tc.link = linkName(robots, c.robot, c.link);
    tc.model = c.source == HarnessClamp::Source::kUrdf ? "urdf:" + linkName(robots, c.robot, c.clamp_link) : "";
    for (const ClampConfig& cc : cell.clamps) {
      if (cc.name == c.name) tc.model = cc.model;
    }
    tc.T_link_clamp = c.T_link_clamp;
    tc.T_world_clamp = T_world_clamps[k];
    t.clamps.push_back(tc);
  }

  // Harnesses and their meshes.
  const std::vector<std::vector<std::size_t>> points = segmentPoints(seg);
  std::vector<std::vector<TwinUrdfPiece>> pieces(robots.size());
  std::vector<SceneMeshPart> scene;
  bool harness_dir = false;
  for (std::size_t k = 0; k < seg.segments.size(); ++k) {
    const HarnessSegment& s = seg.segments[k];
    const HarnessReconstruction& r = (*in.harnesses)[k];
    TwinHarness h;
    h.id = s.id;
    h.kind = toString(s.kind);
    h.branched = r.branched;
    h.reconstructed = r.reconstructed;
    h.failure = r.failure;
    if (!h.reconstructed && h.failure.empty()) h.failure = "not reconstructed";
    h.points = points[k].size();
    h.material = in.material;
    std::pair<int, int> frame{s.robot, s.link};
    if (s.kind == HarnessSegment::Kind::kDynamic) {
      std::set<std::pair<int, int>> seen;
      for (int c : s.inferred_clamps) h.inferred_clamps.push_back(clamps[std::size_t(c)].name);
      for (int c : s.clamps) {
        const HarnessClamp& hc = clamps[std::size_t(c)];
        h.clamps.push_back(hc.name);
        if (seen.insert({hc.robot, hc.link}).second) h.parent_links.push_back(linkName(robots, hc.robot, hc.link));
      }
      frame = s.clamps.empty() ? majorityLink(seg, points[k])
                               : std::pair<int, int>{clamps[std::size_t(s.clamps[0])].robot, clamps[std::size_t(s.clamps[0])].link};
      if (s.clamps.empty() && frame.first >= 0) h.parent_links.push_back(linkName(robots, frame.first, frame.second));
    } else {
      h.parent_links.push_back(linkName(robots, s.robot, s.link));
    }
    if (frame.first < 0) frame = {0, robots[0].root_link};  // nothing near: the first robot's base
    h.robot = cell.robots[std::size_t(frame.first)].name;
    h.frame.robot = h.robot;
    h.frame.link = linkName(robots, frame.first, frame.second);
    h.frame.T_world_link = T_world_links[std::size_t(frame.first)][std::size_t(frame.second)];
    if (r.reconstructed) {
      const Eigen::Isometry3d T_link_world = h.frame.T_world_link.inverse();
      for (const HarnessBranch& b : r.branches) h.branches.push_back(branchOf(b, T_link_world));
      h.length_m = r.length_m;
      h.ends = r.ends;
      h.junctions = r.junctions;
      spansAndConfidence(h);
      if (!r.mesh.empty()) {
        if (!harness_dir) fs::create_directories(dir / "harness");
        harness_dir = true;
        const std::string stem = "harness/harness_" + std::to_string(s.id);
        h.mesh = stem + ".stl";
        h.mesh_obj = stem + ".obj";
        h.mesh_link = stem + "_link.stl";
        exportMesh(r.mesh, dir / h.mesh);
        exportMesh(r.mesh, dir / h.mesh_obj);
        exportMesh(r.mesh.transformed(T_link_world), dir / h.mesh_link);
        out.files.insert(out.files.end(), {h.mesh, h.mesh_obj, h.mesh_link});
        if (s.kind == HarnessSegment::Kind::kStatic) {
          pieces[std::size_t(frame.first)].push_back({"harness_" + std::to_string(s.id), h.frame.link, h.mesh_link});
        }
        const Eigen::Vector4d rgba = s.kind == HarnessSegment::Kind::kStatic ? Eigen::Vector4d(0.94, 0.59, 0.12, 1.0)
                                                                              : Eigen::Vector4d(0.86, 0.16, 0.16, 1.0);
        scene.push_back({"harness_" + std::to_string(s.id), r.mesh, rgba});
      }
    }
    t.harnesses.push_back(std::move(h));
  }

  // The twin URDFs.
  for (std::size_t r = 0; r < robots.size(); ++r) {
    TwinUrdfRequest req;
    req.model = &robots[r];
    req.robot = cell.robots[r].name;
    req.T_world_base = fit.robots[r].T_world_base;
    req.q = fit.robots[r].q;
    req.unobservable_joints = t.robots[r].unobservable_joints;
    req.pieces = pieces[r];
    req.search_roots = in.search_roots;
    const TwinUrdf urdf = twinUrdf(req);
    writeTwinUrdf(urdf, dir, t.robots[r].urdf);
    for (const auto& m : urdf.meshes) out.files.push_back(m.second);
    out.files.push_back(t.robots[r].urdf);
  }

  // environment.ply: the points segmentation called environment, positions only.
  const PointCloud& scan = *in.scan;
  PointCloud env;
  for (std::size_t i = 0; i < seg.label.size(); ++i) {
    if (seg.label[i] == std::int32_t(PointLabel::kEnvironment)) env.positions.push_back(scan.positions[i]);
  }
  writePointCloud(dir / t.environment.points, env);
  t.environment.count = env.size();
  out.files.push_back(t.environment.points);

  // scene.glb: links at the fitted pose, clamp bodies, harnesses, a decimated labelled cloud.
  std::vector<SceneMeshPart> parts;
  for (std::size_t r = 0; r < robots.size(); ++r) {
    for (std::size_t l = 0; l < robots[r].links.size(); ++l) {
      const Link& link = robots[r].links[l];
      const Mesh& m = link.visual.mesh.empty() ? link.collision.mesh : link.visual.mesh;
      if (m.empty()) continue;
      parts.push_back({cell.robots[r].name + "/" + link.name, m.transformed(T_world_links[r][l]), {0.62, 0.64, 0.68, 1.0}});
    }
  }
  for (std::size_t k = 0; k < clamps.size(); ++k) {
    if (!clamps[k].mesh.empty()) parts.push_back({"clamp/" + clamps[k].name, clamps[k].mesh.transformed(T_world_clamps[k]), {0.2, 0.7, 0.25, 1.0}});
  }
  for (SceneMeshPart& p : scene) parts.push_back(std::move(p));
  ScenePointPart cloud;
  cloud.name = "scan";
  const std::size_t step = std::max<std::size_t>(1, (scan.size() + in.scene_points - 1) / std::max<std::size_t>(1, in.scene_points));
  for (std::size_t i = 0; i < scan.size(); i += step) {
    cloud.positions.push_back(scan.positions[i]);
    cloud.colors.push_back(labelColor(i < seg.label.size() ? seg.label[i] : -1));
  }
  writeFileAtomically(dir / "scene.glb", sceneGlb(parts, {cloud}));
  out.files.push_back("scene.glb");
  return out;
}

}  // namespace twin::app
