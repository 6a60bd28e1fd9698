// A twin folder for `twin check` tests, written by the test: ht_r6 (robot_twin.urdf with root
// `world`, meshes copied), the demo cell's fixture table and part as environment points, and the
// scenario program weld_fixture (its forearm comes within the margin of the part).
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "test_paths.h"
#include "twin/app/internal/twin_json.h"
#include "twin/core/point_io.h"

namespace twin::test {

inline void addTurnedBox(std::vector<Eigen::Vector3f>& out, const Eigen::Vector3d& centre, const Eigen::Vector3d& size,
                  double yaw_deg, double spacing) {
  const Eigen::Isometry3d T = Eigen::Translation3d(centre) * Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ());
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    const int na = int(std::ceil(size[a] / spacing)), nb = int(std::ceil(size[b] / spacing));
    for (double side : {-0.5, 0.5}) {
      for (int i = 0; i <= na; ++i) {
        for (int j = 0; j <= nb; ++j) {
          Eigen::Vector3d p;
          p[axis] = side * size[axis];
          p[a] = (double(i) / na - 0.5) * size[a];
          p[b] = (double(j) / nb - 0.5) * size[b];
          out.push_back((T * p).cast<float>());
        }
      }
    }
  }
}

// The twin folder (see the file comment). Returns its path.
inline std::filesystem::path writeCheckTwin(const std::filesystem::path& dir) {
  const std::filesystem::path robot_dir = sourceDir() / "assets/robots/ht_r6";
  std::filesystem::create_directories(dir / "meshes");
  std::filesystem::copy(robot_dir / "meshes", dir / "meshes/r1", std::filesystem::copy_options::recursive);
  std::string urdf = twin::test::readFileBytes(robot_dir / "ht_r6.urdf");
  urdf = std::regex_replace(urdf, std::regex("filename=\"meshes/"), "filename=\"meshes/r1/");
  const std::size_t open = urdf.find('>', urdf.find("<robot"));
  urdf.insert(open + 1, "\n  <link name=\"world\"/>\n  <joint name=\"world_to_base_link\" type=\"fixed\"><parent link=\"world\"/>"
                        "<child link=\"base_link\"/></joint>\n");
  std::ofstream(dir / "robot_twin.urdf") << urdf;
  PointCloud env;
  addTurnedBox(env.positions, {2.1, 0.6, 0.835}, {1.2, 0.8, 0.03}, 15.0, 0.01);
  addTurnedBox(env.positions, {2.1, 0.6, 0.975}, {0.6, 0.35, 0.25}, 15.0, 0.008);
  writePointCloud(dir / "environment.ply", env);
  app::TwinDescription t;
  t.cell = "demo";
  t.cell_file = sourceDir() / "scenarios/demo/cell.yaml";
  t.seed = 42;
  t.safety_margin_m = 0.05;
  app::TwinRobot r;
  r.name = "r1";
  r.source_urdf = robot_dir / "ht_r6.urdf";
  r.urdf = "robot_twin.urdf";
  const double deg[] = {20, -25, 20, 35, -40, 60};
  for (int i = 0; i < 6; ++i) r.joints.push_back({"joint_a" + std::to_string(i + 1), deg[i] * M_PI / 180.0, true});
  t.robots.push_back(r);
  // Clamps of the ropes that tests read from a ropes.json (their links are allowed to the rope).
  t.clamps.push_back({"c1", "r1", "link_2", "ring_clamp_50", Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()});
  t.clamps.push_back({"c2", "r1", "link_3", "ring_clamp_50", Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()});
  t.environment.points = "environment.ply";
  t.environment.count = env.positions.size();
  t.programs.push_back({"weld_fixture", "r1", sourceDir() / "scenarios/demo/programs/weld_fixture.yaml"});
  std::ofstream(dir / "twin.json") << app::twinJson(t);
  return dir;
}

}  // namespace twin::test
