// Mesh files in and out. Import goes through assimp (behind mesh_io.cpp) for STL, COLLADA and OBJ,
// with the scene's node transforms and COLLADA <unit meter> applied so that vertices come out in
// metres in the file's root frame (LIBRARY_NOTES: the KR 210 L150 visuals are inches with node
// matrices). COLLADA <up_axis> is ignored: URDF origins already compensate for it.
#pragma once

#include <filesystem>
#include <string>

#include "twin/core/mesh.h"

namespace twin {

struct MeshImportOptions {
  bool apply_collada_unit = true;   // multiply by <unit meter=...>
  bool join_identical_vertices = true;
  bool drop_degenerate_triangles = true;  // zero-area triangles are removed (and counted)
};

struct MeshImportResult {
  Mesh mesh;
  double unit_scale = 1.0;         // metres per file unit that was applied
  std::size_t degenerate_dropped = 0;
};

// Throws InputError naming the file on a missing/unreadable file, an unknown format, a mesh with no
// triangles, NaN/Inf vertices or out-of-range face indices, or a binary STL whose size is not 84+50n.
MeshImportResult importMesh(const std::filesystem::path& file, const MeshImportOptions& options = {});

enum class MeshFileFormat { kStlBinary, kObj, kPlyBinary, kGlb };
// Format from the extension (.stl, .obj, .ply, .glb); throws InputError for anything else.
MeshFileFormat meshFormatFromExtension(const std::filesystem::path& file);

// Atomic write (temporary + rename). Throws InputError on failure.
void exportMesh(const Mesh& mesh, const std::filesystem::path& file);
void exportMesh(const Mesh& mesh, const std::filesystem::path& file, MeshFileFormat format);

// Checks a mesh before it goes to FCL, Bullet or Embree: finite vertices, indices in range, at least
// one triangle. `source` names the mesh in the error. Zero-area triangles are reported, not fatal:
// returns their count.
std::size_t validateMesh(const Mesh& mesh, const std::string& source);

}  // namespace twin
