// libFuzzer target for parseRobotModel (URDF text). The resolver gives a 10 cm box for any mesh
// filename, except empty names and names containing "missing", for which it throws InputError like
// a real resolver meeting an absent file.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_support.h"
#include "twin/core/error.h"
#include "twin/core/mesh_primitives.h"
#include "twin/core/robot_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const twin::MeshResolver resolver = [](const std::string& filename) -> twin::Mesh {
    if (filename.empty() || filename.find("missing") != std::string::npos) {
      throw twin::InputError(filename, "file", "mesh", "an existing mesh file", "no such file");
    }
    return twin::makeBox(Eigen::Vector3d(0.1, 0.1, 0.1));
  };
  try {
    (void)twin::parseRobotModel(twin::fuzz::asString(data, size), "fuzz.urdf", resolver);
  } catch (const twin::InputError&) {
  }
  return 0;
}
