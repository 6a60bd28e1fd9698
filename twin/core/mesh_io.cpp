// Mesh import through assimp 5.2.5, with the checks assimp does not make (LIBRARY_NOTES):
// binary STL size 84 + 50 n, OBJ face indices 0 or out of range (assimp accepts some silently),
// non-finite coordinates. Node transforms are walked here (not PreTransformVertices) so that the
// COLLADA unit can be applied or left out on request and mirrored nodes keep outward triangles.
#include "twin/core/mesh_io.h"

#include <assimp/BaseImporter.h>
#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>
#include <assimp/importerdesc.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "twin/core/error.h"
#include "twin/core/internal/obj_text_check.h"
#include "twin/core/internal/stl_ascii_check.h"

namespace twin {
namespace fs = std::filesystem;
namespace {

// assimp's file system while it parses the mesh that we read into memory: every other file it asks
// for (materials, textures, external buffers) is refused and written down. assimp's default would
// open any path the file names, relative to the working folder.
class NoOtherFiles final : public Assimp::IOSystem {
 public:
  explicit NoOtherFiles(std::vector<std::string>* asked) : asked_(asked) {}
  bool Exists(const char* file) const override {
    note(file);
    return false;
  }
  char getOsSeparator() const override { return '/'; }
  Assimp::IOStream* Open(const char* file, const char* /*mode*/) override {
    note(file);
    return nullptr;
  }
  void Close(Assimp::IOStream* stream) override { delete stream; }

 private:
  void note(const char* file) const {
    const std::string name = file ? file : "";
    if (std::find(asked_->begin(), asked_->end(), name) == asked_->end()) asked_->push_back(name);
  }
  std::vector<std::string>* asked_;
};

enum class ImportFormat { kStl, kCollada, kObj, kPly, kGlb };

std::string lowerExtension(const fs::path& file) {
  std::string ext = file.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

ImportFormat importFormat(const fs::path& file) {
  const std::string ext = lowerExtension(file);
  if (ext == ".stl") return ImportFormat::kStl;
  if (ext == ".dae") return ImportFormat::kCollada;
  if (ext == ".obj") return ImportFormat::kObj;
  if (ext == ".ply") return ImportFormat::kPly;
  if (ext == ".glb") return ImportFormat::kGlb;
  throw InputError(file.string(), "", "file extension", ".stl, .dae, .obj, .ply or .glb",
                   ext.empty() ? "none" : "'" + ext + "'");
}

// The one assimp importer that may read the format (by its description name in 5.2.5).
const char* importerName(ImportFormat f) {
  switch (f) {
    case ImportFormat::kStl: return "Stereolithography (STL) Importer";
    case ImportFormat::kCollada: return "Collada Importer";
    case ImportFormat::kObj: return "Wavefront Object Importer";
    case ImportFormat::kPly: return "Stanford Polygon Library (PLY) Importer";
    case ImportFormat::kGlb: return "glTF2 Importer";
  }
  return "";
}

const char* extensionHint(ImportFormat f) {
  switch (f) {
    case ImportFormat::kStl: return "stl";
    case ImportFormat::kCollada: return "dae";
    case ImportFormat::kObj: return "obj";
    case ImportFormat::kPly: return "ply";
    case ImportFormat::kGlb: return "glb";
  }
  return "";
}

std::string readWholeFile(const fs::path& file) {
  std::error_code ec;
  const auto status = fs::status(file, ec);
  if (ec || !fs::exists(status)) {
    throw InputError(file.string(), "", "mesh file", "an existing file", "no such file");
  }
  if (!fs::is_regular_file(status)) {
    throw InputError(file.string(), "", "mesh file", "a regular file", "a folder or special file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "mesh file", "a readable file", "cannot open it");
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(file.string(), "", "mesh file", "a readable file", "a read error");
  return data;
}

std::string formatVector(double x, double y, double z) {
  std::string s;
  for (double v : {x, y, z}) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    if (!s.empty()) s += ' ';
    s.append(buf, r.ptr);
  }
  return s;
}

float readFloatLE(const unsigned char* p) {
  std::uint32_t u = std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
                    std::uint32_t(p[3]) << 24;
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

// ASCII STL starts with "solid" and is text; a binary file may start with "solid" too, so the size
// rule decides first (the STL format has no other marker).
bool looksLikeAsciiStl(const std::string& data) {
  std::size_t i = 0;
  while (i < data.size() && std::isspace(static_cast<unsigned char>(data[i]))) ++i;
  if (data.compare(i, 5, "solid") != 0) return false;
  const std::size_t n = std::min<std::size_t>(data.size(), 512);
  for (std::size_t k = 0; k < n; ++k) {
    const auto c = static_cast<unsigned char>(data[k]);
    if (c < 9 || (c > 13 && c < 32) || c == 127) return false;
  }
  return true;
}

// Binary STL: 80-byte header, uint32 count n, n records of 50 bytes (normal, 3 vertices, 2 bytes).
void checkStl(const fs::path& file, const std::string& data) {
  if (data.size() >= 84) {
    const auto* p = reinterpret_cast<const unsigned char*>(data.data());
    const std::uint64_t n = std::uint64_t(p[80]) | std::uint64_t(p[81]) << 8 |
                            std::uint64_t(p[82]) << 16 | std::uint64_t(p[83]) << 24;
    if (84 + 50 * n == data.size()) {
      if (n == 0) {
        throw InputError(file.string(), "byte 80", "triangle count", "at least 1 triangle", "0");
      }
      for (std::uint64_t f = 0; f < n; ++f) {
        const unsigned char* rec = p + 84 + 50 * f;
        for (int v = 0; v < 3; ++v) {
          const unsigned char* q = rec + 12 + 12 * v;
          const double x = readFloatLE(q), y = readFloatLE(q + 4), z = readFloatLE(q + 8);
          if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
            throw InputError(file.string(),
                             "facet " + std::to_string(f) + " (byte " +
                                 std::to_string(84 + 50 * f + 12 + 12 * v) + ")",
                             "vertex " + std::to_string(v), "finite coordinates",
                             formatVector(x, y, z));
          }
        }
      }
      return;
    }
    if (looksLikeAsciiStl(data)) return internal::checkAsciiStl(file, data);
    throw InputError(file.string(), "byte 80", "binary STL size",
                     "84 + 50 * " + std::to_string(n) + " = " + std::to_string(84 + 50 * n) +
                         " bytes for the " + std::to_string(n) + " triangles in the header",
                     std::to_string(data.size()) + " bytes");
  }
  if (looksLikeAsciiStl(data)) return internal::checkAsciiStl(file, data);
  throw InputError(file.string(), "byte 0", "STL", "an ASCII 'solid' or a binary STL of >= 84 bytes",
                   std::to_string(data.size()) + " bytes of binary data");
}

// COLLADA 1.4 <asset><unit meter="..."/>: the first <asset> is the document's (spec 5.1). Scanned
// here because assimp folds it into the root node transform and does not report it.
double colladaUnit(const fs::path& file, const std::string& data) {
  const std::size_t asset = data.find("<asset");
  if (asset == std::string::npos) return 1.0;
  const std::size_t asset_end = data.find("</asset>", asset);
  const std::size_t unit = data.find("<unit", asset);
  if (unit == std::string::npos || (asset_end != std::string::npos && unit > asset_end)) return 1.0;
  const std::size_t tag_end = data.find('>', unit);
  const std::string tag = data.substr(unit, tag_end == std::string::npos ? 200 : tag_end - unit);
  // The attribute named meter (not a value such as name="meter"): whitespace, meter, '=', quote.
  std::size_t q = std::string::npos;
  for (std::size_t at = tag.find("meter"); at != std::string::npos; at = tag.find("meter", at + 1)) {
    if (at == 0 || !std::isspace(static_cast<unsigned char>(tag[at - 1]))) continue;
    std::size_t k = at + 5;
    while (k < tag.size() && std::isspace(static_cast<unsigned char>(tag[k]))) ++k;
    if (k >= tag.size() || tag[k] != '=') continue;
    ++k;
    while (k < tag.size() && std::isspace(static_cast<unsigned char>(tag[k]))) ++k;
    if (k < tag.size() && (tag[k] == '"' || tag[k] == '\'')) {
      q = k;
      break;
    }
  }
  if (q == std::string::npos) return 1.0;  // COLLADA default: 1 unit = 1 metre
  const std::size_t q2 = tag.find(tag[q], q + 1);
  double meter = 0.0;
  if (q2 != std::string::npos) {
    const char* first = tag.data() + q + 1;
    while (first < tag.data() + q2 && std::isspace(static_cast<unsigned char>(*first))) ++first;
    std::from_chars(first, tag.data() + q2, meter);
  }
  if (!(meter > 0.0) || !std::isfinite(meter)) {
    throw InputError(file.string(), "<unit>", "meter", "a positive number", "'" + tag + "'");
  }
  return meter;
}

Eigen::Matrix4d toEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return e;
}

// Exact-position vertex welding (STL stores three vertices per facet). -0.0 is folded into +0.0.
struct PositionKey {
  std::uint64_t x, y, z;
  bool operator==(const PositionKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PositionHash {
  std::size_t operator()(const PositionKey& k) const {
    std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
    h ^= k.y + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= k.z + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    return std::size_t(h);
  }
};
PositionKey keyOf(const Eigen::Vector3d& v) {
  PositionKey k;
  const double x = v.x() + 0.0, y = v.y() + 0.0, z = v.z() + 0.0;
  std::memcpy(&k.x, &x, 8);
  std::memcpy(&k.y, &y, 8);
  std::memcpy(&k.z, &z, 8);
  return k;
}

// Collects the triangles of every mesh instance down the node tree, each in the root frame.
// `before` and `after` wrap the root transform: world = after * root * before * (children...).
Mesh collectScene(const fs::path& file, const aiScene& scene, const Eigen::Matrix4d& after,
                  const Eigen::Matrix4d& before, bool join) {
  Mesh out;
  std::unordered_map<PositionKey, int, PositionHash> index_of;
  std::vector<std::pair<const aiNode*, Eigen::Matrix4d>> stack;
  stack.emplace_back(scene.mRootNode, after * toEigen(scene.mRootNode->mTransformation) * before);
  while (!stack.empty()) {
    // Plain variables, not a structured binding: clang before 16 cannot capture those in lambdas.
    const aiNode* node = stack.back().first;
    const Eigen::Matrix4d T = stack.back().second;
    stack.pop_back();
    const bool mirrored = T.topLeftCorner<3, 3>().determinant() < 0.0;
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      const unsigned mesh_index = node->mMeshes[i];
      if (mesh_index >= scene.mNumMeshes) continue;
      const aiMesh& m = *scene.mMeshes[mesh_index];
      std::vector<int> map(m.mNumVertices, -1);
      auto vertexIndex = [&](unsigned v) {
        if (map[v] >= 0) return map[v];
        const aiVector3D& p = m.mVertices[v];
        const Eigen::Vector4d h = T * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
        const Eigen::Vector3d q = h.head<3>();
        if (!q.allFinite()) {
          throw InputError(file.string(),
                           "mesh " + std::to_string(mesh_index) + " vertex " + std::to_string(v),
                           "vertex", "finite coordinates", formatVector(p.x, p.y, p.z));
        }
        int id;
        if (join) {
          auto [it, inserted] = index_of.try_emplace(keyOf(q), int(out.vertices.size()));
          if (inserted) out.vertices.push_back(q);
          id = it->second;
        } else {
          id = int(out.vertices.size());
          out.vertices.push_back(q);
        }
        return map[v] = id;
      };
      for (unsigned f = 0; f < m.mNumFaces; ++f) {
        const aiFace& face = m.mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines carry no surface
        Eigen::Vector3i t;
        for (int k = 0; k < 3; ++k) {
          const unsigned v = face.mIndices[k];
          if (v >= m.mNumVertices) {
            throw InputError(file.string(),
                             "mesh " + std::to_string(mesh_index) + " face " + std::to_string(f),
                             "vertex index", "< " + std::to_string(m.mNumVertices),
                             std::to_string(v));
          }
          t[k] = vertexIndex(v);
        }
        if (mirrored) std::swap(t[1], t[2]);
        out.triangles.push_back(t);
      }
    }
    // Children in reverse so they pop in file order: the output order is the scene order.
    for (unsigned c = node->mNumChildren; c-- > 0;) {
      const aiNode* child = node->mChildren[c];
      stack.emplace_back(child, T * toEigen(child->mTransformation));
    }
  }
  return out;
}

bool isZeroArea(const Mesh& mesh, const Eigen::Vector3i& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Eigen::Vector3d& a = mesh.vertices[t[0]];
  const Eigen::Vector3d e1 = mesh.vertices[t[1]] - a, e2 = mesh.vertices[t[2]] - a;
  const double longest =
      std::max({e1.squaredNorm(), e2.squaredNorm(), (e2 - e1).squaredNorm()});
  // Collinear to round-off: |e1 x e2| = |e1||e2| sin(angle); a sine below 1e-12 is no area.
  return e1.cross(e2).norm() <= 1e-12 * longest;
}

// Drops the given triangles and the vertices no triangle uses any more (order kept).
void dropTriangles(Mesh& mesh, const std::vector<char>& drop) {
  std::vector<Eigen::Vector3i> kept;
  kept.reserve(mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (!drop[i]) kept.push_back(mesh.triangles[i]);
  }
  std::vector<int> remap(mesh.vertices.size(), -1);
  for (const Eigen::Vector3i& t : kept) {
    for (int k = 0; k < 3; ++k) remap[t[k]] = 0;
  }
  std::vector<Eigen::Vector3d> vertices;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (remap[v] == 0) {
      remap[v] = int(vertices.size());
      vertices.push_back(mesh.vertices[v]);
    }
  }
  for (Eigen::Vector3i& t : kept) {
    for (int k = 0; k < 3; ++k) t[k] = remap[t[k]];
  }
  mesh.vertices = std::move(vertices);
  mesh.triangles = std::move(kept);
}

}  // namespace

std::size_t validateMesh(const Mesh& mesh, const std::string& source) {
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3d& p = mesh.vertices[v];
    if (!p.allFinite()) {
      throw InputError(source, "vertex " + std::to_string(v), "vertex", "finite coordinates",
                       formatVector(p.x(), p.y(), p.z()));
    }
  }
  if (mesh.triangles.empty()) {
    throw InputError(source, "", "triangles", "at least one triangle", "none");
  }
  const long n = long(mesh.vertices.size());
  std::size_t zero_area = 0;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3i& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= n) {
        throw InputError(source, "triangle " + std::to_string(i), "vertex index",
                         "0.." + std::to_string(n - 1), std::to_string(t[k]));
      }
    }
    if (isZeroArea(mesh, t)) ++zero_area;
  }
  return zero_area;
}

MeshImportResult importMesh(const fs::path& file, const MeshImportOptions& options) {
  const ImportFormat format = importFormat(file);
  const std::string data = readWholeFile(file);
  MeshImportResult result;
  if (format == ImportFormat::kStl) checkStl(file, data);
  if (format == ImportFormat::kObj) internal::checkObj(file, data);
  if (format == ImportFormat::kCollada) {
    const double unit = colladaUnit(file, data);
    result.unit_scale = options.apply_collada_unit ? unit : 1.0;
  }
  if (data.empty()) throw InputError(file.string(), "byte 0", "mesh file", "mesh data", "an empty file");

  Assimp::Importer importer;
  // Only the importer of this format stays registered: assimp would otherwise fall back to other
  // importers by content. UnregisterLoader does not delete, so we do.
  std::vector<Assimp::BaseImporter*> others;
  for (std::size_t i = 0; i < importer.GetImporterCount(); ++i) {
    const aiImporterDesc* desc = importer.GetImporterInfo(i);
    if (!desc || std::strcmp(desc->mName, importerName(format)) != 0) {
      others.push_back(importer.GetImporter(i));
    }
  }
  for (Assimp::BaseImporter* imp : others) {
    importer.UnregisterLoader(imp);
    delete imp;
  }
  // Owned by the importer; ReadFileFromMemory puts its in-memory file in front of it.
  importer.SetIOHandler(new NoOtherFiles(&result.references_not_read));
  // Keep <up_axis> out (URDF origins already compensate); the unit stays in the root transform.
  importer.SetPropertyInteger(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, 1);
  // assimp 5.2.5's OBJ parser takes a UTF-8 BOM for part of the first keyword (and so loses the
  // first vertex): it gets the text after it, as checkObj reads it.
  const std::size_t skip = format == ImportFormat::kObj && data.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  const std::string text =
      format == ImportFormat::kObj ? internal::withoutMaterialLibraries(data.substr(skip), result.references_not_read) : std::string();
  const aiScene* scene = format == ImportFormat::kObj
                             ? importer.ReadFileFromMemory(text.data(), text.size(), aiProcess_Triangulate, extensionHint(format))
                             : importer.ReadFileFromMemory(data.data(), data.size(), aiProcess_Triangulate, extensionHint(format));
  if (!scene || !scene->mRootNode) {
    throw InputError(file.string(), "", "mesh file", "a readable mesh",
                     std::string("assimp: ") + importer.GetErrorString());
  }
  Eigen::Matrix4d after = Eigen::Matrix4d::Identity(), before = Eigen::Matrix4d::Identity();
  if (format == ImportFormat::kCollada && !options.apply_collada_unit) {
    // assimp multiplied the root by diag(unit): undo it on the right, where it was applied.
    before.topLeftCorner<3, 3>() /= colladaUnit(file, data);
  }
  if (format == ImportFormat::kGlb) {
    // glTF is Y-up (spec 3.4); our frames are Z-up: (x, y, z)_gltf -> (x, -z, y). Inverse of the
    // root node our GLB writer adds, so exports read back in their own coordinates.
    after.topLeftCorner<3, 3>() << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  }
  Mesh mesh = collectScene(file, *scene, after, before, options.join_identical_vertices);
  if (mesh.triangles.empty()) {
    // The place is the whole file: its end was reached without a triangle.
    throw InputError(file.string(), "byte " + std::to_string(data.size()) + " (end of file)", "triangles",
                     "at least one triangle", "none (only points, lines or nothing)");
  }
  validateMesh(mesh, file.string());
  if (options.drop_degenerate_triangles) {
    std::vector<char> drop(mesh.triangles.size(), 0);
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      if (isZeroArea(mesh, mesh.triangles[i])) {
        drop[i] = 1;
        ++result.degenerate_dropped;
      }
    }
    if (result.degenerate_dropped > 0) dropTriangles(mesh, drop);
    if (mesh.triangles.empty()) {
      const std::size_t n = result.degenerate_dropped;
      throw InputError(file.string(), n == 1 ? "triangle 0" : "triangles 0-" + std::to_string(n - 1),
                       "triangles", "at least one triangle of non-zero area",
                       std::to_string(n) + " zero-area triangles only (collinear or repeated vertices)");
    }
  }
  result.mesh = std::move(mesh);
  return result;
}

MeshFileFormat meshFormatFromExtension(const fs::path& file) {
  const std::string ext = lowerExtension(file);
  if (ext == ".stl") return MeshFileFormat::kStlBinary;
  if (ext == ".obj") return MeshFileFormat::kObj;
  if (ext == ".ply") return MeshFileFormat::kPlyBinary;
  if (ext == ".glb") return MeshFileFormat::kGlb;
  throw InputError(file.string(), "", "file extension", ".stl, .obj, .ply or .glb",
                   ext.empty() ? "none" : "'" + ext + "'");
}

}  // namespace twin
