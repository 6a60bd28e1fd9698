// Our own small mesh writers: exact, deterministic bytes (no timestamps, shortest round-trip
// numbers, explicit little-endian), no assimp in the write path. Every write is atomic.
//   STL: 80-byte header, uint32 count, 50-byte facets (float32 normal + 3 vertices, uint16 0).
//   OBJ: "v x y z" with shortest round-trip doubles, "f a b c" 1-based.
//   PLY: binary_little_endian 1.0, double x y z, list uchar int vertex_indices (Turk 1994 format).
//   GLB: glTF 2.0 binary container (Khronos glTF 2.0 spec, section 4.4 "GLB File Format").
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <string>

#include "twin/core/atomic_file.h"
#include "twin/core/error.h"
#include "twin/core/mesh_io.h"

namespace twin {
namespace fs = std::filesystem;
namespace {

void putU16(std::string& b, std::uint16_t v) {
  b.push_back(char(v & 0xff));
  b.push_back(char(v >> 8));
}
void putU32(std::string& b, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b.push_back(char((v >> (8 * k)) & 0xff));
}
void putF32(std::string& b, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  putU32(b, u);
}
void putF64(std::string& b, double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, 8);
  for (int k = 0; k < 8; ++k) b.push_back(char((u >> (8 * k)) & 0xff));
}
template <class T>
void putNumber(std::string& s, T v) {
  char buf[40];
  auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest exact round trip, no locale
  s.append(buf, r.ptr);
}

Eigen::Vector3d faceNormal(const Mesh& m, const Eigen::Vector3i& t) {
  const Eigen::Vector3d n =
      (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
  const double len = n.norm();
  return len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
}

std::string stlBytes(const Mesh& m) {
  std::string b;
  b.reserve(84 + 50 * m.triangles.size());
  // Must not start with "solid": readers would take it for ASCII STL.
  std::string header = "binary STL, metres, written by HarnessTwin";
  header.resize(80, ' ');
  b += header;
  putU32(b, std::uint32_t(m.triangles.size()));
  for (const Eigen::Vector3i& t : m.triangles) {
    const Eigen::Vector3d n = faceNormal(m, t);
    for (int k = 0; k < 3; ++k) putF32(b, float(n[k]));
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) putF32(b, float(m.vertices[t[c]][k]));
    }
    putU16(b, 0);
  }
  return b;
}

std::string objText(const Mesh& m) {
  std::string s = "# HarnessTwin mesh, metres\n";
  s.reserve(m.vertices.size() * 60 + m.triangles.size() * 24);
  for (const Eigen::Vector3d& v : m.vertices) {
    s += "v ";
    putNumber(s, v.x());
    s += ' ';
    putNumber(s, v.y());
    s += ' ';
    putNumber(s, v.z());
    s += '\n';
  }
  for (const Eigen::Vector3i& t : m.triangles) {
    s += "f ";
    putNumber(s, t[0] + 1);
    s += ' ';
    putNumber(s, t[1] + 1);
    s += ' ';
    putNumber(s, t[2] + 1);
    s += '\n';
  }
  return s;
}

std::string plyBytes(const Mesh& m) {
  std::string b = "ply\nformat binary_little_endian 1.0\ncomment HarnessTwin mesh, metres\n";
  b += "element vertex " + std::to_string(m.vertices.size()) + "\n";
  b += "property double x\nproperty double y\nproperty double z\n";
  b += "element face " + std::to_string(m.triangles.size()) + "\n";
  b += "property list uchar int vertex_indices\nend_header\n";
  for (const Eigen::Vector3d& v : m.vertices) {
    for (int k = 0; k < 3; ++k) putF64(b, v[k]);
  }
  for (const Eigen::Vector3i& t : m.triangles) {
    b.push_back(char(3));
    for (int k = 0; k < 3; ++k) putU32(b, std::uint32_t(t[k]));
  }
  return b;
}

void pad4(std::string& s, char fill) {
  while (s.size() % 4 != 0) s.push_back(fill);
}

// glTF 2 binary. Each part becomes one node + mesh + material. Vertices are split per triangle
// corner with the face normal (flat shading: machine parts and harness sweeps have hard edges).
// The root node turns our Z-up frame into glTF's Y-up (spec 3.4: "+Y is up"), so viewers show
// the scene upright and importers that apply node transforms recover our coordinates.
std::string glbBytes(const std::vector<GlbPart>& parts) {
  std::string bin;
  std::string json = R"({"asset":{"version":"2.0","generator":"HarnessTwin"},"scene":0,)";
  json += R"("scenes":[{"nodes":[0]}],"nodes":[{"name":"z_up_to_y_up",)";
  json += R"("rotation":[-0.70710678118654752,0,0,0.70710678118654752],"children":[)";
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i) json += ',';
    putNumber(json, i + 1);
  }
  json += "]}";
  std::string meshes, materials, views, accessors;
  auto jsonString = [](const std::string& s) {
    std::string q = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') {
        q += '\\';
        q += c;
      } else if (static_cast<unsigned char>(c) < 0x20) {
        q += ' ';
      } else {
        q += c;
      }
    }
    return q + "\"";
  };
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const Mesh& m = parts[i].mesh;
    const std::size_t corners = m.triangles.size() * 3;
    const std::size_t pos_offset = bin.size();
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (const Eigen::Vector3i& t : m.triangles) {
      for (int c = 0; c < 3; ++c) {
        for (int k = 0; k < 3; ++k) {
          const float f = float(m.vertices[t[c]][k]);
          lo[k] = std::min(lo[k], f);
          hi[k] = std::max(hi[k], f);
          putF32(bin, f);
        }
      }
    }
    const std::size_t nrm_offset = bin.size();
    for (const Eigen::Vector3i& t : m.triangles) {
      const Eigen::Vector3d n = faceNormal(m, t);
      for (int c = 0; c < 3; ++c) {
        for (int k = 0; k < 3; ++k) putF32(bin, float(n[k]));
      }
    }
    const std::size_t idx_offset = bin.size();
    for (std::size_t c = 0; c < corners; ++c) putU32(bin, std::uint32_t(c));
    const std::size_t end = bin.size();

    json += ",{\"name\":" + jsonString(parts[i].name) + ",\"mesh\":";
    putNumber(json, i);
    json += '}';
    const std::size_t v0 = 3 * i, a0 = 3 * i;
    auto view = [&](std::size_t offset, std::size_t length, int target) {
      if (!views.empty()) views += ',';
      views += "{\"buffer\":0,\"byteOffset\":";
      putNumber(views, offset);
      views += ",\"byteLength\":";
      putNumber(views, length);
      views += ",\"target\":";
      putNumber(views, target);
      views += '}';
    };
    view(pos_offset, nrm_offset - pos_offset, 34962);  // ARRAY_BUFFER
    view(nrm_offset, idx_offset - nrm_offset, 34962);
    view(idx_offset, end - idx_offset, 34963);  // ELEMENT_ARRAY_BUFFER
    auto accessor = [&](std::size_t view_index, int component, const char* type, bool bounds) {
      if (!accessors.empty()) accessors += ',';
      accessors += "{\"bufferView\":";
      putNumber(accessors, view_index);
      accessors += ",\"componentType\":";
      putNumber(accessors, component);
      accessors += ",\"count\":";
      putNumber(accessors, corners);
      accessors += ",\"type\":\"";
      accessors += type;
      accessors += '"';
      if (bounds) {  // POSITION must carry min and max (spec 3.7.2.1)
        for (const auto& [key, arr] : {std::pair{",\"min\":[", lo}, std::pair{",\"max\":[", hi}}) {
          accessors += key;
          for (int k = 0; k < 3; ++k) {
            if (k) accessors += ',';
            putNumber(accessors, arr[k]);
          }
          accessors += ']';
        }
      }
      accessors += '}';
    };
    accessor(v0, 5126, "VEC3", true);  // FLOAT
    accessor(v0 + 1, 5126, "VEC3", false);
    accessor(v0 + 2, 5125, "SCALAR", false);  // UNSIGNED_INT
    if (!meshes.empty()) meshes += ',';
    meshes += "{\"name\":" + jsonString(parts[i].name) + ",\"primitives\":[{\"attributes\":{";
    meshes += "\"POSITION\":";
    putNumber(meshes, a0);
    meshes += ",\"NORMAL\":";
    putNumber(meshes, a0 + 1);
    meshes += "},\"indices\":";
    putNumber(meshes, a0 + 2);
    meshes += ",\"material\":";
    putNumber(meshes, i);
    meshes += ",\"mode\":4}]}";
    if (!materials.empty()) materials += ',';
    materials += "{\"name\":" + jsonString(parts[i].name) + ",\"pbrMetallicRoughness\":{";
    materials += "\"baseColorFactor\":[";
    for (int k = 0; k < 4; ++k) {
      if (k) materials += ',';
      putNumber(materials, std::clamp(parts[i].rgba[k], 0.0, 1.0));
    }
    materials += "],\"metallicFactor\":0.1,\"roughnessFactor\":0.7}";
    if (parts[i].rgba[3] < 1.0) materials += ",\"alphaMode\":\"BLEND\"";
    materials += '}';
  }
  json += "],\"meshes\":[" + meshes + "],\"materials\":[" + materials + "],";
  json += "\"buffers\":[{\"byteLength\":";
  putNumber(json, bin.size());
  json += "}],\"bufferViews\":[" + views + "],\"accessors\":[" + accessors + "]}";
  pad4(json, ' ');  // chunks are 4-byte aligned; JSON pads with spaces, BIN with zeros
  pad4(bin, '\0');

  std::string out;
  out.reserve(12 + 8 + json.size() + 8 + bin.size());
  putU32(out, 0x46546C67u);  // "glTF"
  putU32(out, 2);
  putU32(out, std::uint32_t(12 + 8 + json.size() + 8 + bin.size()));
  putU32(out, std::uint32_t(json.size()));
  putU32(out, 0x4E4F534Au);  // "JSON"
  out += json;
  putU32(out, std::uint32_t(bin.size()));
  putU32(out, 0x004E4942u);  // "BIN\0"
  out += bin;
  return out;
}

}  // namespace

void exportMesh(const Mesh& mesh, const fs::path& file) {
  exportMesh(mesh, file, meshFormatFromExtension(file));
}

void exportMesh(const Mesh& mesh, const fs::path& file, MeshFileFormat format) {
  validateMesh(mesh, file.string());
  switch (format) {
    case MeshFileFormat::kStlBinary:
      writeFileAtomically(file, stlBytes(mesh));
      return;
    case MeshFileFormat::kObj:
      writeFileAtomically(file, objText(mesh));
      return;
    case MeshFileFormat::kPlyBinary:
      writeFileAtomically(file, plyBytes(mesh));
      return;
    case MeshFileFormat::kGlb:
      // A fixed part name: the bytes do not depend on the file name.
      writeFileAtomically(file, glbBytes({GlbPart{"mesh", mesh, {0.7, 0.7, 0.72, 1.0}}}));
      return;
  }
  throw InternalError("exportMesh: unknown format");
}

void exportGlbScene(const std::vector<GlbPart>& parts, const fs::path& file) {
  if (parts.empty()) {
    throw InputError(file.string(), "", "scene", "at least one part", "none");
  }
  for (const GlbPart& p : parts) validateMesh(p.mesh, file.string() + " part '" + p.name + "'");
  writeFileAtomically(file, glbBytes(parts));
}

}  // namespace twin
