// Mesh files in and out. Import goes through assimp (behind mesh_io.cpp) for STL, COLLADA, OBJ
// (and PLY, GLB, so that our exports read back), with the scene's node transforms and COLLADA
// <unit meter> applied so that vertices come out in metres in the file's root frame
// (LIBRARY_NOTES: the KR 210 L150 visuals are inches with node matrices). COLLADA <up_axis> is
// ignored: URDF origins already compensate for it.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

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
  // Other files the mesh named (an OBJ's mtllib, a texture, a glTF buffer uri), none of them
  // read: geometry never needs them, and a mesh from elsewhere must not make us open
  // `mtllib ../../../etc/passwd`. In the order assimp asked for them.
  std::vector<std::string> references_not_read;
};

// Format by extension: .stl (ASCII or binary), .dae, .obj, .ply, .glb (glTF 2). Vertices at the same
// position are welded exactly (join_identical_vertices), points and lines are ignored. GLB is
// turned from glTF's Y-up into our Z-up ((x, y, z) -> (x, -z, y)), the inverse of exportMesh.
// Throws InputError naming the file on a missing/unreadable file, an unknown format, a mesh with no
// triangles, NaN/Inf vertices or out-of-range face indices, or a binary STL whose size is not 84+50n.
// OBJ is checked line by line first: a face index 0 or beyond the vertices names its line.
// Only `file` itself is read; files it references are listed in references_not_read.
MeshImportResult importMesh(const std::filesystem::path& file, const MeshImportOptions& options = {});

enum class MeshFileFormat { kStlBinary, kObj, kPlyBinary, kGlb };
// Format from the extension (.stl, .obj, .ply, .glb); throws InputError for anything else.
MeshFileFormat meshFormatFromExtension(const std::filesystem::path& file);

// Atomic write (temporary + rename). Throws InputError on failure or an invalid mesh. Our own
// writers, deterministic bytes: binary STL (float32), OBJ (shortest round-trip decimals), binary PLY
// (float64, exact), GLB (float32 positions + flat normals, one node turning Z-up into glTF's Y-up).
void exportMesh(const Mesh& mesh, const std::filesystem::path& file);
void exportMesh(const Mesh& mesh, const std::filesystem::path& file, MeshFileFormat format);

// One named, coloured part of a glTF scene (e.g. scene.glb); the mesh is in the scene frame.
struct GlbPart {
  std::string name;
  Mesh mesh;
  Eigen::Vector4d rgba{0.7, 0.7, 0.72, 1.0};  // base colour, linear, alpha < 1 blends
};
// Several parts in one GLB (one node, mesh and material each). Atomic; throws InputError.
void exportGlbScene(const std::vector<GlbPart>& parts, const std::filesystem::path& file);

// Checks a mesh before it goes to FCL, Bullet or Embree: finite vertices, indices in range, at least
// one triangle. `source` names the mesh in the error. Zero-area triangles are reported, not fatal:
// returns their count.
std::size_t validateMesh(const Mesh& mesh, const std::string& source);

}  // namespace twin
