// scene.glb: parsed back by hand against the GLB layout of the glTF 2.0 spec (header, chunk types
// and lengths, 4-byte padding), every buffer view inside the buffer, every accessor inside its
// view with POSITION min/max equal to the data's bounds, triangle indices in range, the points as
// mode 0 with COLOR_0; and the triangles read back by assimp (importMesh) as the same geometry.
#include "twin/app/internal/twin_glb.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_paths.h"
#include "twin/core/mesh_io.h"
#include "twin/core/mesh_primitives.h"

namespace twin::app {
namespace {
namespace fs = std::filesystem;

std::uint32_t u32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | std::uint8_t(s[at + std::size_t(k)]);
  return v;
}

float f32(const std::string& s, std::size_t at) {
  const std::uint32_t u = u32(s, at);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

struct Parsed {
  nlohmann::json json;
  std::string bin;
};

Parsed parseGlb(const std::string& g) {
  Parsed p;
  EXPECT_GE(g.size(), 20u);
  EXPECT_EQ(u32(g, 0), 0x46546C67u);  // magic "glTF"
  EXPECT_EQ(u32(g, 4), 2u);
  EXPECT_EQ(u32(g, 8), g.size());
  const std::uint32_t json_len = u32(g, 12);
  EXPECT_EQ(u32(g, 16), 0x4E4F534Au);
  EXPECT_EQ(json_len % 4, 0u);
  EXPECT_LE(20 + json_len, g.size());
  p.json = nlohmann::json::parse(g.substr(20, json_len));
  const std::size_t bin_at = 20 + json_len;
  if (bin_at < g.size()) {
    const std::uint32_t bin_len = u32(g, bin_at);
    EXPECT_EQ(u32(g, bin_at + 4), 0x004E4942u);
    EXPECT_EQ(bin_len % 4, 0u);
    EXPECT_EQ(bin_at + 8 + bin_len, g.size());
    p.bin = g.substr(bin_at + 8, bin_len);
  }
  return p;
}

std::size_t componentSize(int type) { return type == 5126 || type == 5125 ? 4 : type == 5121 ? 1 : 0; }
std::size_t componentCount(const std::string& t) { return t == "SCALAR" ? 1 : t == "VEC3" ? 3 : t == "VEC4" ? 4 : 0; }

TEST(TwinGlb, LayoutBoundsAndViewsAreValid) {
  Mesh box = makeBox({0.4, 0.2, 0.1});
  box.transform(Eigen::Isometry3d(Eigen::Translation3d(1.0, -2.0, 0.5)));
  const Mesh cyl = makeCylinder(0.02, 0.5, 12);
  ScenePointPart pts;
  pts.name = "scan";
  for (int i = 0; i < 7; ++i) {
    pts.positions.push_back(Eigen::Vector3f(0.1f * float(i), -0.3f, 2.0f + 0.01f * float(i)));
    pts.colors.push_back({std::uint8_t(10 * i), 20, 30});
  }
  const std::string g = sceneGlb({{"r1/base_link", box, {0.5, 0.5, 0.5, 1}}, {"harness_0", cyl, {1, 0, 0, 1}}, {"empty", Mesh{}, {1, 1, 1, 1}}},
                                 {pts});
  const Parsed p = parseGlb(g);
  const auto& j = p.json;
  EXPECT_EQ(j["asset"]["version"], "2.0");
  ASSERT_EQ(j["buffers"].size(), 1u);
  EXPECT_EQ(j["buffers"][0]["byteLength"].get<std::size_t>(), p.bin.size());
  for (const auto& v : j["bufferViews"]) {
    const std::size_t off = v["byteOffset"], len = v["byteLength"];
    EXPECT_EQ(off % 4, 0u);
    EXPECT_LE(off + len, p.bin.size());
  }
  for (const auto& a : j["accessors"]) {
    const auto& v = j["bufferViews"][a["bufferView"].get<std::size_t>()];
    const std::size_t bytes = a["count"].get<std::size_t>() * componentCount(a["type"]) * componentSize(a["componentType"]);
    EXPECT_GT(bytes, 0u);
    EXPECT_LE(bytes, v["byteLength"].get<std::size_t>());
  }
  // Root node turns Z-up into Y-up and holds one node per non-empty part (3: box, cylinder, points).
  ASSERT_EQ(j["nodes"].size(), 4u);
  EXPECT_EQ(j["nodes"][0]["children"].size(), 3u);
  ASSERT_EQ(j["meshes"].size(), 3u);
  // Each mesh's POSITION bounds equal the data's bounds; indices stay in range.
  const std::vector<const Mesh*> meshes = {&box, &cyl};
  for (std::size_t m = 0; m < 3; ++m) {
    const auto& prim = j["meshes"][m]["primitives"][0];
    const auto& pa = j["accessors"][prim["attributes"]["POSITION"].get<std::size_t>()];
    const auto& pv = j["bufferViews"][pa["bufferView"].get<std::size_t>()];
    const std::size_t n = pa["count"], off = pv["byteOffset"];
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        const float f = f32(p.bin, off + 12 * i + 4 * std::size_t(k));
        lo[k] = std::min(lo[k], f);
        hi[k] = std::max(hi[k], f);
      }
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(pa["min"][k].get<float>(), lo[k]);
      EXPECT_EQ(pa["max"][k].get<float>(), hi[k]);
    }
    if (m < 2) {
      EXPECT_EQ(prim["mode"], 4);
      EXPECT_EQ(n, meshes[m]->vertices.size());
      EXPECT_NEAR(lo.cast<double>().x(), meshes[m]->bounds().min().x(), 1e-6);
      const auto& ia = j["accessors"][prim["indices"].get<std::size_t>()];
      EXPECT_EQ(ia["count"].get<std::size_t>(), 3 * meshes[m]->triangles.size());
      const std::size_t ioff = j["bufferViews"][ia["bufferView"].get<std::size_t>()]["byteOffset"];
      for (std::size_t i = 0; i < ia["count"].get<std::size_t>(); ++i) EXPECT_LT(u32(p.bin, ioff + 4 * i), n);
    } else {
      EXPECT_EQ(prim["mode"], 0);
      EXPECT_EQ(n, 7u);
      const auto& ca = j["accessors"][prim["attributes"]["COLOR_0"].get<std::size_t>()];
      EXPECT_EQ(ca["type"], "VEC4");
      EXPECT_TRUE(ca["normalized"].get<bool>());
      const std::size_t coff = j["bufferViews"][ca["bufferView"].get<std::size_t>()]["byteOffset"];
      EXPECT_EQ(std::uint8_t(p.bin[coff + 4 * 6]), 60);
    }
  }
  // Deterministic bytes.
  EXPECT_EQ(g, sceneGlb({{"r1/base_link", box, {0.5, 0.5, 0.5, 1}}, {"harness_0", cyl, {1, 0, 0, 1}}, {"empty", Mesh{}, {1, 1, 1, 1}}}, {pts}));
}

TEST(TwinGlb, AssimpReadsTheTrianglesBackInOurFrame) {
  const fs::path dir = test::scratchDir();
  Mesh box = makeBox({0.4, 0.2, 0.1});
  box.transform(Eigen::Isometry3d(Eigen::Translation3d(1.0, -2.0, 0.5)));
  std::ofstream(dir / "scene.glb", std::ios::binary) << sceneGlb({{"box", box, {0.5, 0.5, 0.5, 1}}}, {});
  const Mesh back = importMesh(dir / "scene.glb").mesh;
  ASSERT_EQ(back.triangles.size(), box.triangles.size());
  EXPECT_LT((back.bounds().min() - box.bounds().min()).norm(), 1e-6);
  EXPECT_LT((back.bounds().max() - box.bounds().max()).norm(), 1e-6);
  EXPECT_NEAR(back.signedVolume(), box.signedVolume(), 1e-6);
}

}  // namespace
}  // namespace twin::app
