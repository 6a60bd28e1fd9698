#include "reconstruction/harness_clamps.h"

#include <algorithm>
#include <cctype>

namespace twin {

bool isClampLinkName(const std::string& link_name) {
  static constexpr char kPrefix[] = "clamp";
  if (link_name.size() < sizeof(kPrefix) - 1) return false;
  for (std::size_t i = 0; i + 1 < sizeof(kPrefix); ++i) {
    if (std::tolower(static_cast<unsigned char>(link_name[i])) != kPrefix[i]) return false;
  }
  return true;
}

std::vector<HarnessClamp> clampsFromRobot(const RobotModel& robot, int robot_index) {
  std::vector<HarnessClamp> out;
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    const Link& link = robot.links[l];
    if (!isClampLinkName(link.name)) continue;
    const Mesh& mesh = link.visual.mesh.empty() ? link.collision.mesh : link.visual.mesh;
    if (mesh.empty()) continue;
    // The link it is mounted on: up the tree past clamp links (a clamp on a clamp's bracket).
    int mounted = int(l);
    Eigen::Isometry3d T_mount_clamp = Eigen::Isometry3d::Identity();
    while (mounted >= 0 && isClampLinkName(robot.links[std::size_t(mounted)].name)) {
      const int pj = robot.links[std::size_t(mounted)].parent_joint;
      if (pj < 0) {
        mounted = -1;
        break;
      }
      const Joint& j = robot.joints[std::size_t(pj)];
      // Only a fixed joint keeps the clamp still on its link; a clamp that moves is a link.
      if (j.moves()) break;
      T_mount_clamp = j.T_parent_joint * T_mount_clamp;
      mounted = j.parent_link;
    }
    HarnessClamp c;
    c.name = link.name;
    c.robot = robot_index;
    c.clamp_link = int(l);
    c.source = HarnessClamp::Source::kUrdf;
    c.body = mesh.bounds();
    c.bore_radius_m = 0.25 * std::min(c.body.sizes().y(), c.body.sizes().z());
    if (mounted >= 0 && !isClampLinkName(robot.links[std::size_t(mounted)].name)) {
      c.link = mounted;
      c.T_link_clamp = T_mount_clamp;
    } else {
      // A root clamp or one on a moving joint: it is its own link.
      c.link = int(l);
      c.T_link_clamp = Eigen::Isometry3d::Identity();
    }
    out.push_back(std::move(c));
  }
  return out;
}

HarnessClamp clampFromModel(const std::string& name, int robot_index, int link,
                            const Eigen::Isometry3d& T_link_clamp, const Mesh& mesh, double bore_radius_m) {
  HarnessClamp c;
  c.name = name;
  c.robot = robot_index;
  c.link = link;
  c.T_link_clamp = T_link_clamp;
  c.body = mesh.bounds();
  c.bore_radius_m = bore_radius_m;
  c.mesh = mesh;
  c.source = HarnessClamp::Source::kCell;
  return c;
}

}  // namespace twin
