// make_demo_assets [assets_folder]: writes the project's own demo assets (default: the source
// tree's assets/): the ht_r6 robot (URDF, visual and collision STL per link) and the clamp models
// (STL + YAML). The outputs are committed so that the demo runs without building this tool; run it
// again after changing the shapes. Deterministic: the same build writes the same bytes.
#include <cstdio>
#include <exception>
#include <filesystem>

#include "demo_assets/clamps.h"
#include "demo_assets/ht_r6.h"
#include "twin/core/atomic_file.h"
#include "twin/core/error.h"
#include "twin/core/mesh_io.h"
#include "twin/core/mesh_topology.h"

namespace fs = std::filesystem;
using namespace twin;  // a program, not a header

namespace {

void checkClosed(const Mesh& m, const std::string& what) {
  const MeshTopology t = analyzeTopology(m);
  if (!t.watertight() || !(m.signedVolume() > 0.0)) {
    throw InternalError(what + ": not a closed outward mesh (boundary " +
                        std::to_string(t.boundary_edges) + ", misoriented " +
                        std::to_string(t.misoriented_edges) + ")");
  }
}

void writeMesh(const Mesh& m, const fs::path& file) {
  checkClosed(m, file.string());
  exportMesh(m, file);
  // What users get is the STL read back (float32, vertices welded by position): parts that
  // touch at a shared vertex would weld into a non-manifold mesh. Check the file, not the mesh.
  checkClosed(importMesh(file).mesh, file.string() + " (read back)");
  const std::string name = (file.parent_path().filename() / file.filename()).string();
  std::printf("  %-32s %6zu triangles %8ju bytes\n", name.c_str(),
              m.triangles.size(), std::uintmax_t(fs::file_size(file)));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const fs::path assets = argc > 1 ? fs::path(argv[1]) : fs::path(TWIN_SOURCE_DIR) / "assets";
    const fs::path robot_dir = assets / "robots" / "ht_r6";
    const fs::path clamp_dir = assets / "clamps";
    for (const fs::path& p : {robot_dir / "meshes" / "visual", robot_dir / "meshes" / "collision", clamp_dir}) {
      fs::create_directories(p);
    }
    const demo::DemoRobot robot = demo::buildHtR6();
    std::printf("%s -> %s\n", robot.name.c_str(), robot_dir.string().c_str());
    for (const demo::DemoLink& l : robot.links) {
      if (l.visual.empty()) continue;
      writeMesh(l.visual, robot_dir / "meshes" / "visual" / (l.name + ".stl"));
      writeMesh(l.collision, robot_dir / "meshes" / "collision" / (l.name + ".stl"));
    }
    writeFileAtomically(robot_dir / (robot.name + ".urdf"), demo::urdfText(robot));
    for (const char* frame : {"tool0", "tool"}) {
      const Eigen::Isometry3d T = demo::toolAtZero(robot, frame);
      std::printf("  %s at zero joints: xyz %.4f %.4f %.4f\n", frame, T.translation().x(),
                  T.translation().y(), T.translation().z());
    }
    std::printf("clamps -> %s\n", clamp_dir.string().c_str());
    for (const demo::ClampModel& c :
         {demo::ringClamp50(demo::visualDetail()), demo::saddleClamp32(demo::visualDetail())}) {
      writeMesh(c.mesh, clamp_dir / (c.name + ".stl"));
      writeFileAtomically(clamp_dir / (c.name + ".yaml"), demo::clampYaml(c));
    }
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "make_demo_assets: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_demo_assets: internal error: %s\n", e.what());
    return 3;
  }
}
