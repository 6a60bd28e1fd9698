// A mesh is read alone: files it names (an OBJ's mtllib) are listed, never opened. assimp's
// default file system would open them relative to the working folder, so a URDF from elsewhere
// could make us read any file its meshes name.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "test_paths.h"
#include "twin/core/mesh_io.h"

namespace twin {
namespace {
namespace fs = std::filesystem;

void writeText(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

bool listed(const MeshImportResult& r, const std::string& name) {
  return std::find(r.references_not_read.begin(), r.references_not_read.end(), name) !=
         r.references_not_read.end();
}

TEST(MeshReferences, ObjMaterialLibrariesAreListedNotRead) {
  const fs::path dir = test::scratchDir();
  fs::create_directories(dir / "meshes");
  // Both exist and parse: only the refusal keeps assimp from reading them.
  writeText(dir / "outside.mtl", "newmtl red\nKd 1 0 0\n");
  writeText(dir / "meshes" / "beside.mtl", "newmtl blue\nKd 0 0 1\n");
  const std::string absolute = fs::absolute(dir / "outside.mtl").string();
  writeText(dir / "meshes" / "part.obj", "mtllib ../outside.mtl\nmtllib beside.mtl\nmtllib " + absolute +
                                             "\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
  const MeshImportResult r = importMesh(dir / "meshes" / "part.obj");
  ASSERT_EQ(r.mesh.triangles.size(), 1u);
  EXPECT_NEAR(r.mesh.vertices[1].x(), 1.0, 0.0);
  EXPECT_TRUE(listed(r, "../outside.mtl"));
  EXPECT_TRUE(listed(r, "beside.mtl"));
  EXPECT_TRUE(listed(r, absolute));
}

// assimp 5.2.5 read an OBJ whose library it could not open as its own material library, and a
// texture statement before any newmtl crashed it (fuzz/corpus/mesh/obj-texture-before-newmtl-*).
TEST(MeshReferences, TextureStatementsOfAnObjAreNotReadAsItsMaterialLibrary) {
  const fs::path dir = test::scratchDir();
  writeText(dir / "part.obj", "  mtllib a.mtl b.mtl \\\n   c.mtl # d.mtl\nnorm x.png\nmap_Kd y.png\nbump z.png\n"
                               "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const MeshImportResult r = importMesh(dir / "part.obj");
  ASSERT_EQ(r.mesh.triangles.size(), 1u);
  EXPECT_TRUE(listed(r, "a.mtl"));
  EXPECT_TRUE(listed(r, "b.mtl"));
  EXPECT_TRUE(listed(r, "c.mtl"));  // on the continuation line
  EXPECT_FALSE(listed(r, "d.mtl"));  // a comment
}

TEST(MeshReferences, AMeshWithoutReferencesListsNone) {
  const fs::path dir = test::scratchDir();
  writeText(dir / "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const MeshImportResult r = importMesh(dir / "tri.obj");
  ASSERT_EQ(r.mesh.triangles.size(), 1u);
  EXPECT_TRUE(r.references_not_read.empty()) << r.references_not_read.front();
}

}  // namespace
}  // namespace twin
