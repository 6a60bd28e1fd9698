// libFuzzer target for importMesh (through assimp) and validateMesh. The first byte picks the
// format, the rest is the file: even -> .stl (ASCII or binary), odd -> .obj. Every imported mesh
// must pass validateMesh (importMesh promises finite vertices and indices in range).
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "twin/core/error.h"
#include "twin/core/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const char* extension = (data[0] & 1) ? ".obj" : ".stl";
  const twin::fuzz::TempInputFile file(data + 1, size - 1, extension);
  twin::MeshImportResult result;
  try {
    result = twin::importMesh(file.path());
  } catch (const twin::InputError&) {
    return 0;
  }
  // Not inside the try: an imported mesh that validateMesh refuses is a finding.
  (void)twin::validateMesh(result.mesh, file.path().string());
  return 0;
}
