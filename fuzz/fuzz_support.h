// Helpers shared by the fuzz targets (fuzz/<reader>_fuzz.cpp): a temp file for the readers that
// only open paths, and a small hand-built 6-joint robot for the program and trajectory readers.
// Each target catches twin::InputError only: any other exception, crash or hang is a finding.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "twin/core/robot_model.h"

namespace twin::fuzz {

// The fuzz input as a file with the given extension (".ply", ".stl", ...). One name per process, so
// parallel replays (ctest -j) and libFuzzer workers do not share a file. Removed by the destructor.
class TempInputFile {
 public:
  TempInputFile(const std::uint8_t* data, std::size_t size, const std::string& extension)
      : path_(std::filesystem::temp_directory_path() /
              ("twin_fuzz_" + std::to_string(::getpid()) + extension)) {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  ~TempInputFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  TempInputFile(const TempInputFile&) = delete;
  TempInputFile& operator=(const TempInputFile&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string asString(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// A KUKA-like arm built by hand (no URDF parser in the loop, so program/trajectory findings are
// theirs): base_link -> joint_a1..joint_a5 (revolute) -> joint_a6 (continuous) -> tool (fixed).
// Joint names match the corpus files in fuzz/corpus/program and fuzz/corpus/trajectory_csv.
inline RobotModel fuzzRobot() {
  RobotModel r;
  r.name = "fuzz_robot";
  r.source_file = "fuzz_robot.urdf";
  const char* link_names[] = {"base_link", "link_1", "link_2", "link_3",
                              "link_4",    "link_5", "link_6", "tool0"};
  for (const char* n : link_names) {
    Link l;
    l.name = n;
    r.links.push_back(l);
  }
  r.root_link = 0;
  const double deg = M_PI / 180.0;
  struct Spec {
    const char* name;
    JointType type;
    double lo_deg, hi_deg, vel_deg;
  };
  const Spec specs[] = {
      {"joint_a1", JointType::kRevolute, -170, 170, 156},
      {"joint_a2", JointType::kRevolute, -185, 35, 156},
      {"joint_a3", JointType::kRevolute, -120, 158, 156},
      {"joint_a4", JointType::kRevolute, -350, 350, 330},
      {"joint_a5", JointType::kRevolute, -130, 130, 330},
      {"joint_a6", JointType::kContinuous, -INFINITY, INFINITY, 615},
      {"tool0_joint", JointType::kFixed, 0, 0, 0},
  };
  int parent = 0;
  for (const Spec& s : specs) {
    Joint j;
    j.name = s.name;
    j.type = s.type;
    j.parent_link = parent;
    j.child_link = parent + 1;
    j.axis = (parent % 2 == 0) ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
    j.T_parent_joint.translation() = Eigen::Vector3d(0.0, 0.0, 0.2);
    j.limits.lower = s.lo_deg * deg;
    j.limits.upper = s.hi_deg * deg;
    j.limits.velocity = s.vel_deg * deg;
    j.limits.effort = 100.0;
    j.limits.acceleration = 2.0 * j.limits.velocity;
    r.joints.push_back(j);
    const int index = int(r.joints.size()) - 1;
    r.links[std::size_t(parent + 1)].parent_joint = index;
    r.links[std::size_t(parent)].child_joints.push_back(index);
    if (j.moves()) {
      r.joints[std::size_t(index)].q_index = int(r.actuated_joints.size());
      r.actuated_joints.push_back(index);
    }
    ++parent;
  }
  return r;
}

}  // namespace twin::fuzz
