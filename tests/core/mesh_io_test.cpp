// Mesh import/export: round trips through our writers and assimp, a hand-written COLLADA file with
// a unit and node matrices against hand-computed bounds, the shared robots' visual meshes against
// their collision meshes, and bad files that must fail with an InputError naming them.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "test_paths.h"
#include "twin/core/error.h"
#include "twin/core/mesh_io.h"
#include "twin/core/mesh_primitives.h"
#include "twin/core/mesh_topology.h"

namespace twin {
namespace {
namespace fs = std::filesystem;

void writeBytes(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

// Triangles as position triples, rotated to start at the smallest position (orientation kept)
// and sorted: equal for two meshes with the same surface whatever the vertex order.
using Tri = std::array<std::array<double, 3>, 3>;
std::vector<Tri> canonical(const Mesh& m, bool to_float) {
  std::vector<Tri> out;
  for (const Eigen::Vector3i& t : m.triangles) {
    Tri tri;
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) {
        const double v = m.vertices[t[c]][k];
        tri[c][k] = to_float ? double(float(v)) : v;
      }
    }
    const int first = int(std::min_element(tri.begin(), tri.end()) - tri.begin());
    std::rotate(tri.begin(), tri.begin() + first, tri.end());
    out.push_back(tri);
  }
  std::sort(out.begin(), out.end());
  return out;
}

Mesh testSolid() {
  // Not symmetric, off the origin, with curved and flat parts.
  Mesh m = makeCapsule(0.05, 0.2, 20, 5);
  Mesh b = makeBox({0.1, 0.04, 0.03});
  b.transform(Eigen::Isometry3d(Eigen::Translation3d(0.3, -0.1, 0.02)));
  m.append(b);
  return m;
}

TEST(MeshExport, RoundTripsThroughEveryFormat) {
  const fs::path dir = test::scratchDir();
  const Mesh m = testSolid();
  for (const char* ext : {".stl", ".obj", ".ply", ".glb"}) {
    SCOPED_TRACE(ext);
    const fs::path file = dir / (std::string("solid") + ext);
    exportMesh(m, file);
    const std::string bytes = test::readFileBytes(file);
    exportMesh(m, dir / (std::string("again") + ext));
    EXPECT_TRUE(bytes == test::readFileBytes(dir / (std::string("again") + ext))) << "not deterministic";
    const MeshImportResult r = importMesh(file);
    EXPECT_EQ(r.degenerate_dropped, 0u);
    ASSERT_EQ(r.mesh.triangles.size(), m.triangles.size());
    EXPECT_EQ(r.mesh.vertices.size(), m.vertices.size()) << "vertices not welded back";
    EXPECT_TRUE(analyzeTopology(r.mesh).watertight());
    EXPECT_NEAR(r.mesh.signedVolume(), m.signedVolume(), 1e-6 * m.signedVolume());
    EXPECT_NEAR(r.mesh.area(), m.area(), 1e-6 * m.area());
    if (std::string(ext) != ".glb") {
      // assimp holds float32 positions. STL and PLY are read bit-exactly; assimp's OBJ number
      // parser (fast_atof) may miss the nearest float by an ulp (our OBJ text itself is exact,
      // see ObjAndPlyHoldExactDoubles).
      const auto got = canonical(r.mesh, false), want = canonical(m, true);
      double worst = 0.0;
      for (std::size_t i = 0; i < got.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
          for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(got[i][c][k] - want[i][c][k]));
        }
      }
      EXPECT_LE(worst, std::string(ext) == ".obj" ? 1e-8 : 0.0);
    } else {
      // GLB's Z-up -> Y-up node and its inverse on import are float rotations: round-off only.
      EXPECT_NEAR((r.mesh.bounds().min() - m.bounds().min()).norm(), 0.0, 1e-6);
      EXPECT_NEAR((r.mesh.bounds().max() - m.bounds().max()).norm(), 0.0, 1e-6);
    }
  }
  EXPECT_EQ(test::readFileBytes(dir / "solid.stl").size(), 84 + 50 * m.triangles.size());
  EXPECT_NE(test::readFileBytes(dir / "solid.stl").rfind("solid", 0), 0u) << "binary STL must not start with solid";
}

TEST(MeshExport, ObjAndPlyHoldExactDoubles) {
  const fs::path dir = test::scratchDir();
  Mesh m = makeBox({1.0, 1.0, 1.0});
  m.vertices[0] = Eigen::Vector3d(-0.1 - 1e-13, 1.0 / 3.0, -std::sqrt(2.0));
  exportMesh(m, dir / "x.obj");
  std::istringstream obj(test::readFileBytes(dir / "x.obj"));
  obj.imbue(std::locale::classic());
  std::string line;
  std::getline(obj, line);  // comment
  std::string tag;
  double x, y, z;
  for (const Eigen::Vector3d& v : m.vertices) {
    obj >> tag >> x >> y >> z;
    EXPECT_EQ(tag, "v");
    EXPECT_EQ(Eigen::Vector3d(x, y, z), v);
  }
  exportMesh(m, dir / "x.ply");
  const std::string ply = test::readFileBytes(dir / "x.ply");
  const std::size_t body = ply.find("end_header\n") + 11;
  ASSERT_EQ(ply.size(), body + 8 * 24 + 12 * 13);
  double v[3];
  std::memcpy(v, ply.data() + body, 24);
  EXPECT_EQ(Eigen::Vector3d(v[0], v[1], v[2]), m.vertices[0]);
}

TEST(MeshExport, GlbIsValidGltf2) {
  const fs::path dir = test::scratchDir();
  const Mesh m = makeBox({0.2, 0.4, 0.6});
  exportGlbScene({{"box", m, {1, 0, 0, 1}}, {"ball", makeSphere(0.1, 8, 4), {0, 1, 0, 0.5}}},
                 dir / "scene.glb");
  const std::string b = test::readFileBytes(dir / "scene.glb");
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, b.data() + at, 4);
    return v;
  };
  ASSERT_GE(b.size(), 28u);
  EXPECT_EQ(u32(0), 0x46546C67u);
  EXPECT_EQ(u32(4), 2u);
  EXPECT_EQ(u32(8), b.size());
  const std::uint32_t json_len = u32(12);
  EXPECT_EQ(u32(16), 0x4E4F534Au);
  EXPECT_EQ(json_len % 4, 0u);
  const auto j = nlohmann::json::parse(b.substr(20, json_len));
  EXPECT_EQ(j["asset"]["version"], "2.0");
  EXPECT_EQ(j["meshes"].size(), 2u);
  const std::uint32_t bin_len = u32(20 + json_len);
  EXPECT_EQ(u32(24 + json_len), 0x004E4942u);
  EXPECT_EQ(j["buffers"][0]["byteLength"].get<std::uint32_t>(), bin_len);
  const auto& pos = j["accessors"][0];
  EXPECT_EQ(pos["count"].get<int>(), 36);
  EXPECT_FLOAT_EQ(pos["min"][2].get<float>(), -0.3f);
  EXPECT_FLOAT_EQ(pos["max"][1].get<float>(), 0.2f);
  for (const auto& view : j["bufferViews"]) {
    EXPECT_LE(view["byteOffset"].get<std::size_t>() + view["byteLength"].get<std::size_t>(), bin_len);
  }
  // Read back through assimp's glTF2 importer: both parts, world coordinates restored.
  const Mesh back = importMesh(dir / "scene.glb").mesh;
  EXPECT_EQ(back.triangles.size(), 12u + makeSphere(0.1, 8, 4).triangles.size());
  EXPECT_NEAR(back.bounds().max().z(), 0.3, 1e-6);
  EXPECT_NEAR(back.bounds().min().y(), -0.2, 1e-6);
}

// A COLLADA file in inches: an outer node with a -90 deg X rotation matrix and translation, an
// inner node with <translate>, a box x 0..10, y 0..20, z 0..30 (file units). Expected bounds:
// inner -> x 5..15; outer (x, y, z) -> (x + 100, z, -y) -> x 105..115, y 0..30, z -20..0; times
// 0.0254 m. With assimp's Z_UP -> Y_UP conversion the result would be rotated again.
std::string colladaBox(const std::string& extra_node = "") {
  const int v[8][3] = {{0, 0, 0}, {10, 0, 0}, {0, 20, 0}, {10, 20, 0},
                       {0, 0, 30}, {10, 0, 30}, {0, 20, 30}, {10, 20, 30}};
  std::string pos;
  for (const auto& p : v) pos += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + " ";
  const Mesh box = makeBox({1, 1, 1});  // same vertex numbering (bit 0 = x, 1 = y, 2 = z)
  std::string idx;
  for (const Eigen::Vector3i& t : box.triangles) idx += std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + " ";
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="inch" meter="0.0254"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="g" name="g"><mesh>
    <source id="p"><float_array id="pa" count="24">)" + pos + R"(</float_array>
      <technique_common><accessor source="#pa" count="8" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="12"><input semantic="VERTEX" source="#v" offset="0"/><p>)" + idx + R"(</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s">
    <node id="outer"><matrix>1 0 0 100  0 0 1 0  0 -1 0 0  0 0 0 1</matrix>
      <node id="inner"><translate>5 0 0</translate><instance_geometry url="#g"/></node>
    </node>)" + extra_node + R"(
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
}

TEST(MeshImport, ColladaAppliesNodeMatricesAndUnitButNotUpAxis) {
  const fs::path dir = test::scratchDir();
  writeBytes(dir / "box.dae", colladaBox());
  const MeshImportResult r = importMesh(dir / "box.dae");
  EXPECT_DOUBLE_EQ(r.unit_scale, 0.0254);
  const Eigen::AlignedBox3d b = r.mesh.bounds();
  const double u = 0.0254;
  // assimp keeps float32 positions and matrices: agreement to float round-off.
  EXPECT_NEAR((b.min() - Eigen::Vector3d(105 * u, 0, -20 * u)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((b.max() - Eigen::Vector3d(115 * u, 30 * u, 0)).norm(), 0.0, 1e-6);
  EXPECT_NEAR(r.mesh.signedVolume(), 6000 * u * u * u, 1e-6 * 6000 * u * u * u);
  EXPECT_TRUE(analyzeTopology(r.mesh).watertight());

  MeshImportOptions raw;
  raw.apply_collada_unit = false;
  const MeshImportResult inches = importMesh(dir / "box.dae", raw);
  EXPECT_DOUBLE_EQ(inches.unit_scale, 1.0);
  EXPECT_NEAR((inches.mesh.bounds().max() - Eigen::Vector3d(115, 30, 0)).norm(), 0.0, 1e-5);

  // A mirrored instance (scale -1 in x) far away: still outward, so the volumes add up.
  writeBytes(dir / "two.dae", colladaBox(R"(<node id="m"><translate>-500 0 0</translate>
      <scale>-1 1 1</scale><instance_geometry url="#g"/></node>)"));
  const Mesh two = importMesh(dir / "two.dae").mesh;
  EXPECT_NEAR(two.signedVolume(), 2 * 6000 * u * u * u, 1e-6 * 6000 * u * u * u);
  EXPECT_NEAR(two.bounds().min().x(), -510 * u, 1e-6);
  EXPECT_TRUE(analyzeTopology(two).watertight());
}

TEST(MeshImport, AsciiStlAndDegenerateTriangles) {
  const fs::path dir = test::scratchDir();
  writeBytes(dir / "tet.stl", R"(solid tet
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 1
 endloop
endfacet
facet normal 1 1 1
 outer loop
  vertex 1 0 0
  vertex 0 1 0
  vertex 0 0 1
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 1
  vertex 0 1 0
 endloop
endfacet
facet normal 0 0 0
 outer loop
  vertex 0 0 0
  vertex 0.5 0 0.5
  vertex 1 0 1
 endloop
endfacet
endsolid tet
)");
  const MeshImportResult r = importMesh(dir / "tet.stl");
  EXPECT_EQ(r.degenerate_dropped, 1u);
  EXPECT_EQ(r.mesh.triangles.size(), 4u);
  EXPECT_EQ(r.mesh.vertices.size(), 4u);  // the sliver's own vertices are gone too
  EXPECT_NEAR(r.mesh.signedVolume(), 1.0 / 6.0, 1e-12);
  MeshImportOptions keep;
  keep.drop_degenerate_triangles = false;
  const MeshImportResult k = importMesh(dir / "tet.stl", keep);
  EXPECT_EQ(k.mesh.triangles.size(), 5u);
  EXPECT_EQ(validateMesh(k.mesh, "tet"), 1u);
}

// Link name -> (URDF origin * file) for the <visual> or <collision> mesh of each link.
struct UrdfMeshRef {
  fs::path file;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
};
std::map<std::string, UrdfMeshRef> urdfMeshes(const fs::path& urdf, const std::string& kind) {
  // A plain scan is enough for these expanded URDFs (the URDF loader is tested elsewhere).
  const std::string text = test::readFileBytes(urdf);
  std::map<std::string, UrdfMeshRef> out;
  const std::regex link_re(R"re(<link\s+name="([^"]+)"\s*>([\s\S]*?)</link>)re");
  const std::regex block_re("<" + kind + R"((?:\s[^>]*)?>([\s\S]*?)</)" + kind + ">");
  const std::regex origin_re(R"(<origin([^>]*)/>)");
  const std::regex mesh_re(R"re(<mesh\s+filename="([^"]+)")re");
  auto vec = [](const std::string& attrs, const std::string& name) {
    std::smatch m;
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    if (std::regex_search(attrs, m, std::regex(name + R"re(\s*=\s*"([^"]*)")re"))) {
      std::istringstream in(m[1].str());
      in.imbue(std::locale::classic());
      in >> v.x() >> v.y() >> v.z();
    }
    return v;
  };
  for (auto it = std::sregex_iterator(text.begin(), text.end(), link_re); it != std::sregex_iterator(); ++it) {
    const std::string body = (*it)[2].str();
    std::smatch block, mesh, origin;
    if (!std::regex_search(body, block, block_re)) continue;
    const std::string b = block[1].str();
    if (!std::regex_search(b, mesh, mesh_re)) continue;
    UrdfMeshRef ref;
    ref.file = urdf.parent_path() / mesh[1].str();
    if (std::regex_search(b, origin, origin_re)) {
      const Eigen::Vector3d xyz = vec(origin[1].str(), "xyz"), rpy = vec(origin[1].str(), "rpy");
      ref.origin.translation() = xyz;
      ref.origin.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX())).toRotationMatrix();
    }
    out[(*it)[1].str()] = ref;
  }
  return out;
}

TEST(MeshImport, SharedRobotVisualsMatchTheirCollisionMeshes) {
  const fs::path robots = test::sharedAssets() / "robots";
  ASSERT_TRUE(fs::is_directory(robots)) << robots << " missing: ../shared is required";
  std::vector<fs::path> folders;
  for (const auto& e : fs::directory_iterator(robots)) {
    if (e.is_directory()) folders.push_back(e.path());
  }
  std::sort(folders.begin(), folders.end());
  ASSERT_GE(folders.size(), 5u);
  std::size_t compared_dae = 0;
  for (const fs::path& folder : folders) {
    const fs::path urdf = folder / (folder.filename().string() + ".urdf");
    ASSERT_TRUE(fs::exists(urdf)) << urdf;
    const auto visual = urdfMeshes(urdf, "visual"), collision = urdfMeshes(urdf, "collision");
    std::size_t pairs = 0;
    for (const auto& [link, v] : visual) {
      const auto c = collision.find(link);
      if (c == collision.end()) continue;
      SCOPED_TRACE(folder.filename().string() + " " + link + ": " + v.file.filename().string());
      const MeshImportResult vr = importMesh(v.file), cr = importMesh(c->second.file);
      const Eigen::AlignedBox3d vb = vr.mesh.transformed(v.origin).bounds();
      const Eigen::AlignedBox3d cb = cr.mesh.transformed(c->second.origin).bounds();
      const double diff = std::max((vb.min() - cb.min()).cwiseAbs().maxCoeff(),
                                   (vb.max() - cb.max()).cwiseAbs().maxCoeff());
      EXPECT_LT(diff, 0.03) << "visual " << vb.min().transpose() << " / " << vb.max().transpose()
                            << " vs collision " << cb.min().transpose() << " / " << cb.max().transpose();
      if (v.file.extension() == ".dae") ++compared_dae;
      if (folder.filename() == "kuka_kr210l150" && v.file.extension() == ".dae") {
        EXPECT_DOUBLE_EQ(vr.unit_scale, 0.0254);  // inches
        EXPECT_GT(vb.sizes().maxCoeff(), 0.19);   // metres: inches would be 39 times larger
      }
      ++pairs;
    }
    EXPECT_GE(pairs, 6u) << folder;
  }
  EXPECT_GE(compared_dae, 6u + 7u + 7u + 8u);  // KR 210 (link_2 has no DAE), KR 16, UR10, Panda
}

// ---- bad input -------------------------------------------------------------------------------

template <class F>
InputError expectInputError(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", "", "", "", "");
}

std::string binaryStl(std::uint32_t claimed, std::size_t records, float nan_at = 0.0f) {
  std::string b(80, ' ');
  for (int k = 0; k < 4; ++k) b.push_back(char((claimed >> (8 * k)) & 0xff));
  for (std::size_t r = 0; r < records; ++r) {
    float f[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
    f[3] = float(r);
    if (r == 1) f[7] = nan_at;
    b.append(reinterpret_cast<const char*>(f), 48);
    b.append(2, '\0');
  }
  return b;
}

TEST(MeshImport, BadFilesNameTheFileAndThePlace) {
  const fs::path dir = test::scratchDir();
  writeBytes(dir / "short.stl", binaryStl(3, 2));
  InputError e = expectInputError([&] { importMesh(dir / "short.stl"); });
  EXPECT_EQ(e.file(), (dir / "short.stl").string());
  EXPECT_NE(std::string(e.what()).find("234"), std::string::npos) << e.what();  // 84 + 150
  EXPECT_NE(std::string(e.what()).find("184"), std::string::npos) << e.what();  // actual size

  writeBytes(dir / "nan.stl", binaryStl(2, 2, std::numeric_limits<float>::quiet_NaN()));
  e = expectInputError([&] { importMesh(dir / "nan.stl"); });
  EXPECT_EQ(e.file(), (dir / "nan.stl").string());
  EXPECT_NE(e.where().find("facet 1"), std::string::npos) << e.what();

  writeBytes(dir / "empty.stl", binaryStl(0, 0));
  e = expectInputError([&] { importMesh(dir / "empty.stl"); });
  EXPECT_EQ(e.file(), (dir / "empty.stl").string());

  const std::string verts = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  writeBytes(dir / "zero.obj", "# test\n" + verts + "f 1 2 3\nf 0 1 2\n");
  e = expectInputError([&] { importMesh(dir / "zero.obj"); });
  EXPECT_EQ(e.file(), (dir / "zero.obj").string());
  EXPECT_EQ(e.where(), "line 6");

  writeBytes(dir / "range.obj", verts + "f 1 2 4\n");
  e = expectInputError([&] { importMesh(dir / "range.obj"); });
  EXPECT_EQ(e.where(), "line 4");
  EXPECT_NE(e.found().find("4"), std::string::npos);

  writeBytes(dir / "neg.obj", verts + "f -1 -2 -4\n");
  EXPECT_EQ(expectInputError([&] { importMesh(dir / "neg.obj"); }).where(), "line 4");
  writeBytes(dir / "normals.obj", verts + "vn 0 0 1\nf 1//1 2//1 3//2\n");
  EXPECT_EQ(expectInputError([&] { importMesh(dir / "normals.obj"); }).where(), "line 5");

  writeBytes(dir / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  e = expectInputError([&] { importMesh(dir / "nan.obj"); });
  EXPECT_EQ(e.where(), "line 2");

  writeBytes(dir / "points.obj", verts);
  e = expectInputError([&] { importMesh(dir / "points.obj"); });
  EXPECT_EQ(e.file(), (dir / "points.obj").string());

  writeBytes(dir / "flat.obj", verts + "v 2 0 0\nf 1 2 4\n");  // collinear only
  e = expectInputError([&] { importMesh(dir / "flat.obj"); });
  EXPECT_EQ(e.file(), (dir / "flat.obj").string());

  writeBytes(dir / "mesh.xyz", verts);
  EXPECT_EQ(expectInputError([&] { importMesh(dir / "mesh.xyz"); }).file(), (dir / "mesh.xyz").string());
  EXPECT_EQ(expectInputError([&] { importMesh(dir / "missing.stl"); }).file(), (dir / "missing.stl").string());
  writeBytes(dir / "broken.dae", "<COLLADA><library_geometries>");
  EXPECT_EQ(expectInputError([&] { importMesh(dir / "broken.dae"); }).file(), (dir / "broken.dae").string());

  // A valid ASCII STL that is not one, and an OBJ that is fine, for contrast.
  writeBytes(dir / "ok.obj", verts + "f 1 2 3\nf -3 -1 -2\n");
  EXPECT_EQ(importMesh(dir / "ok.obj").mesh.triangles.size(), 2u);
}

TEST(MeshIo, ValidateAndExportRefuseBrokenMeshes) {
  const fs::path dir = test::scratchDir();
  Mesh m = makeBox({1, 1, 1});
  m.triangles[3][1] = 8;
  InputError e = expectInputError([&] { validateMesh(m, "box"); });
  EXPECT_EQ(e.where(), "triangle 3");
  EXPECT_EQ(e.file(), "box");
  expectInputError([&] { exportMesh(m, dir / "bad.stl"); });
  EXPECT_FALSE(fs::exists(dir / "bad.stl"));
  Mesh nan = makeBox({1, 1, 1});
  nan.vertices[5].y() = std::nan("");
  EXPECT_EQ(expectInputError([&] { validateMesh(nan, "n"); }).where(), "vertex 5");
  expectInputError([&] { validateMesh(Mesh{}, "empty"); });
  expectInputError([&] { exportMesh(makeBox({1, 1, 1}), dir / "no_such_folder" / "a.stl"); });
  expectInputError([&] { exportMesh(makeBox({1, 1, 1}), dir / "a.dae"); });
  EXPECT_EQ(meshFormatFromExtension("A.GLB"), MeshFileFormat::kGlb);
}

}  // namespace
}  // namespace twin
