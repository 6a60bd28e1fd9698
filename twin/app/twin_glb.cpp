// scene.glb writer (internal/twin_glb.h). The JSON chunk is built with nlohmann (ordered keys, so
// the bytes are deterministic), the BIN chunk by hand: little-endian float32 positions, uint32
// indices, uint8 RGBA colours, every buffer view 4-byte aligned (spec 3.6.2.4: accessor offsets
// must be multiples of the component size; vertex attributes 4-byte aligned).
#include "twin/app/internal/twin_glb.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

#include "twin/core/error.h"

namespace twin::app {
namespace {
using Json = nlohmann::ordered_json;

constexpr int kFloat = 5126, kUnsignedInt = 5125, kUnsignedByte = 5121;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kModePoints = 0, kModeTriangles = 4;

void putU32(std::string& s, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) s.push_back(char((v >> (8 * k)) & 0xFFu));
}
void putF32(std::string& s, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  putU32(s, u);
}
void pad4(std::string& s, char fill) {
  while (s.size() % 4 != 0) s.push_back(fill);
}

class GlbBuilder {
 public:
  // A buffer view over what the caller appended to bin() since `begin`.
  int view(std::size_t begin, int target) {
    pad4(bin_, '\0');
    Json v = {{"buffer", 0}, {"byteOffset", begin}, {"byteLength", bin_.size() - begin}, {"target", target}};
    views_.push_back(v);
    return int(views_.size() - 1);
  }
  int accessor(int view, int component, std::size_t count, const char* type, bool normalized = false,
               const float* lo = nullptr, const float* hi = nullptr) {
    Json a = {{"bufferView", view}, {"componentType", component}};
    if (normalized) a["normalized"] = true;
    a["count"] = count;
    a["type"] = type;
    if (lo && hi) {
      a["min"] = Json::array({lo[0], lo[1], lo[2]});
      a["max"] = Json::array({hi[0], hi[1], hi[2]});
    }
    accessors_.push_back(a);
    return int(accessors_.size() - 1);
  }
  int positions(const std::vector<Eigen::Vector3f>& p) {
    float lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::numeric_limits<float>::infinity();
      hi[k] = -std::numeric_limits<float>::infinity();
    }
    const std::size_t begin = bin_.size();
    for (const Eigen::Vector3f& v : p) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], v[k]);
        hi[k] = std::max(hi[k], v[k]);
        putF32(bin_, v[k]);
      }
    }
    return accessor(view(begin, kArrayBuffer), kFloat, p.size(), "VEC3", false, lo, hi);
  }
  void addNode(const std::string& name, Json primitive, const Eigen::Vector4d& rgba) {
    Json material = {{"name", name},
                     {"pbrMetallicRoughness",
                      {{"baseColorFactor", Json::array({std::clamp(rgba[0], 0.0, 1.0), std::clamp(rgba[1], 0.0, 1.0),
                                                        std::clamp(rgba[2], 0.0, 1.0), std::clamp(rgba[3], 0.0, 1.0)})},
                       {"metallicFactor", 0.1},
                       {"roughnessFactor", 0.7}}}};
    if (rgba[3] < 1.0) material["alphaMode"] = "BLEND";
    materials_.push_back(material);
    primitive["material"] = materials_.size() - 1;
    meshes_.push_back(Json{{"name", name}, {"primitives", Json::array({primitive})}});
    nodes_.push_back(Json{{"name", name}, {"mesh", meshes_.size() - 1}});
  }
  std::string& bin() { return bin_; }

  std::string finish() const {
    Json doc;
    doc["asset"] = {{"version", "2.0"}, {"generator", "HarnessTwin twin build"}};
    doc["scene"] = 0;
    doc["scenes"] = Json::array({Json{{"nodes", Json::array({0})}}});
    Json root = {{"name", "z_up_to_y_up"}, {"rotation", Json::array({-std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5)})}};
    Json children = Json::array();
    for (std::size_t i = 0; i < nodes_.size(); ++i) children.push_back(i + 1);
    if (!nodes_.empty()) root["children"] = children;
    Json nodes = Json::array({root});
    for (const Json& n : nodes_) nodes.push_back(n);
    doc["nodes"] = nodes;
    if (!meshes_.empty()) {
      doc["meshes"] = meshes_;
      doc["materials"] = materials_;
      doc["buffers"] = Json::array({Json{{"byteLength", bin_.size()}}});
      doc["bufferViews"] = views_;
      doc["accessors"] = accessors_;
    }
    std::string json = doc.dump();
    pad4(json, ' ');  // spec 4.4.3.1: the JSON chunk is padded with spaces
    std::string bin = bin_;
    pad4(bin, '\0');
    const std::uint64_t total = 12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size());
    if (total > std::numeric_limits<std::uint32_t>::max()) throw InternalError("scene.glb: beyond 4 GiB");
    std::string out;
    out.reserve(std::size_t(total));
    putU32(out, 0x46546C67u);  // "glTF"
    putU32(out, 2);
    putU32(out, std::uint32_t(total));
    putU32(out, std::uint32_t(json.size()));
    putU32(out, 0x4E4F534Au);  // "JSON"
    out += json;
    if (!bin.empty()) {
      putU32(out, std::uint32_t(bin.size()));
      putU32(out, 0x004E4942u);  // "BIN\0"
      out += bin;
    }
    return out;
  }

 private:
  std::string bin_;
  Json views_ = Json::array(), accessors_ = Json::array(), meshes_ = Json::array(), materials_ = Json::array();
  std::vector<Json> nodes_;
};

}  // namespace

std::string sceneGlb(const std::vector<SceneMeshPart>& meshes, const std::vector<ScenePointPart>& points) {
  GlbBuilder b;
  for (const SceneMeshPart& part : meshes) {
    if (part.mesh.triangles.empty()) continue;
    std::vector<Eigen::Vector3f> v;
    v.reserve(part.mesh.vertices.size());
    for (const Eigen::Vector3d& p : part.mesh.vertices) v.push_back(p.cast<float>());
    const int pos = b.positions(v);
    const std::size_t begin = b.bin().size();
    for (const Eigen::Vector3i& t : part.mesh.triangles) {
      for (int c = 0; c < 3; ++c) {
        if (t[c] < 0 || std::size_t(t[c]) >= v.size()) throw InternalError("scene.glb: index out of range in " + part.name);
        putU32(b.bin(), std::uint32_t(t[c]));
      }
    }
    const int idx =
        b.accessor(b.view(begin, kElementArrayBuffer), kUnsignedInt, part.mesh.triangles.size() * 3, "SCALAR");
    b.addNode(part.name, Json{{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"mode", kModeTriangles}}, part.rgba);
  }
  for (const ScenePointPart& part : points) {
    if (part.positions.empty()) continue;
    if (part.colors.size() != part.positions.size()) throw InternalError("scene.glb: colours do not match points");
    const int pos = b.positions(part.positions);
    const std::size_t begin = b.bin().size();
    for (const auto& c : part.colors) {
      for (int k = 0; k < 3; ++k) b.bin().push_back(char(c[std::size_t(k)]));
      b.bin().push_back(char(0xFF));
    }
    const int col = b.accessor(b.view(begin, kArrayBuffer), kUnsignedByte, part.colors.size(), "VEC4", true);
    b.addNode(part.name, Json{{"attributes", {{"POSITION", pos}, {"COLOR_0", col}}}, {"mode", kModePoints}},
              Eigen::Vector4d(1.0, 1.0, 1.0, 1.0));
  }
  return b.finish();
}

}  // namespace twin::app
