#include "twin/core/internal/ply_vertex_layout.h"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <optional>

#include "twin/core/error.h"
#include "twin/core/internal/point_text_fields.h"

namespace twin::pointio {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return out;
}

std::optional<PointField> fieldOfName(const std::string& name) {
  if (name == "x") return PointField::kX;
  if (name == "y") return PointField::kY;
  if (name == "z") return PointField::kZ;
  if (name == "red" || name == "diffuse_red" || name == "r") return PointField::kRed;
  if (name == "green" || name == "diffuse_green" || name == "g") return PointField::kGreen;
  if (name == "blue" || name == "diffuse_blue" || name == "b") return PointField::kBlue;
  const std::string l = lower(name);
  if (l == "intensity" || l == "scalar_intensity") return PointField::kIntensity;
  if (name == "scan") return PointField::kScan;
  if (name == "row") return PointField::kRow;
  if (name == "col") return PointField::kCol;
  if (name == "label") return PointField::kLabel;
  if (name == "instance") return PointField::kInstance;
  return std::nullopt;
}

}  // namespace

PlyVertexLayout plyVertexLayout(const PlyElement& vertex, const std::string& file) {
  PlyVertexLayout layout;
  const PlyProperty* by_field[13] = {};
  std::size_t offset = 0;
  for (const PlyProperty& p : vertex.properties) {
    if (p.is_list) layout.fixed = false;
  }
  for (const PlyProperty& p : vertex.properties) {
    const std::optional<PointField> field = fieldOfName(p.name);
    int slot = -1;
    if (field) {
      const auto fi = std::size_t(*field);
      auto fail = [&](const std::string& expected, const std::string& found) {
        throw InputError(file, lineRef(long(p.line)), "property " + p.name, expected, found);
      };
      if (by_field[fi]) {
        fail("one property for " + std::string(pointFieldName(*field)),
             "also '" + by_field[fi]->name + "' (" + lineRef(long(by_field[fi]->line)) + ")");
      }
      if (p.is_list) fail("a scalar property", "a list");
      if (isGridOrIdField(*field) && !isIntegerType(p.type)) {
        fail("an integer type", scalarTypeName(p.type));
      }
      by_field[fi] = &p;
      slot = int(layout.slots.size());
      layout.slots.push_back(FieldSlot{*field, p.type, offset, 0});
      if (*field <= PointField::kZ && p.type == ScalarType::kFloat64) layout.double_coordinates = true;
    }
    layout.slot_of_property.push_back(slot);
    if (!p.is_list) offset += scalarSize(p.type);
  }
  layout.stride = offset;
  for (FieldSlot& s : layout.slots) s.stride = layout.stride;

  auto where = lineRef(long(vertex.line));
  for (PointField f : {PointField::kX, PointField::kY, PointField::kZ}) {
    if (!by_field[std::size_t(f)]) {
      throw InputError(file, where, "element vertex", "properties x, y and z",
                       std::string("no ") + pointFieldName(f));
    }
  }
  const bool r = by_field[std::size_t(PointField::kRed)], g = by_field[std::size_t(PointField::kGreen)],
             b = by_field[std::size_t(PointField::kBlue)];
  if ((r || g || b) && !(r && g && b)) {
    throw InputError(file, where, "element vertex", "red, green and blue together",
                     "only some of them");
  }
  const bool s = by_field[std::size_t(PointField::kScan)], ro = by_field[std::size_t(PointField::kRow)],
             c = by_field[std::size_t(PointField::kCol)];
  if ((s || ro || c) && !(s && ro && c)) {
    throw InputError(file, where, "element vertex", "scan, row and col together",
                     "only some of them");
  }
  layout.attributes = attributesOf(layout.slots);
  return layout;
}

bool storeTextValue(PointField field, ScalarType type, std::string_view text, PointCloud& c,
                  std::size_t k, std::string& why) {
  switch (field) {
    case PointField::kX:
    case PointField::kY:
    case PointField::kZ: {
      float v;
      const ParseStatus st = parseNumber(text, v);
      if (st != ParseStatus::kOk) {
        why = st == ParseStatus::kOutOfRange ? "a coordinate within float range" : "a number";
        return false;
      }
      c.positions[k][int(field)] = v;
      return true;
    }
    case PointField::kRed:
    case PointField::kGreen:
    case PointField::kBlue: {
      const int ch = int(field) - int(PointField::kRed);
      if (isIntegerType(type)) {
        std::int64_t v;
        if (parseNumber(text, v) != ParseStatus::kOk) {
          why = "an integer colour";
          return false;
        }
        if (type == ScalarType::kUint16) {
          if (v < 0 || v > 65535) {
            why = "a colour in 0..65535";
            return false;
          }
          v >>= 8;
        } else if (v < 0 || v > 255) {
          why = "a colour in 0..255";
          return false;
        }
        c.colors[k][ch] = std::uint8_t(v);
      } else {
        double v;
        if (parseNumber(text, v) != ParseStatus::kOk || !(v >= 0.0 && v <= 1.0)) {
          why = "a colour in 0..1";
          return false;
        }
        c.colors[k][ch] = std::uint8_t(std::lround(v * 255.0));
      }
      return true;
    }
    case PointField::kIntensity: {
      float v;
      if (parseNumber(text, v) != ParseStatus::kOk) {
        why = "a number within float range";
        return false;
      }
      c.intensity[k] = v;
      return true;
    }
    case PointField::kRgbPacked: why = "no packed colour in PLY"; return false;
    case PointField::kScan:
    case PointField::kRow:
    case PointField::kCol:
    case PointField::kLabel:
    case PointField::kInstance: {
      std::int64_t v;
      if (parseNumber(text, v) != ParseStatus::kOk || v > INT32_MAX || v < INT32_MIN) {
        why = "a 32-bit integer";
        return false;
      }
      std::vector<std::int32_t>* out = nullptr;
      switch (field) {
        case PointField::kScan: out = &c.scan_index; break;
        case PointField::kRow: out = &c.row; break;
        case PointField::kCol: out = &c.col; break;
        case PointField::kLabel: out = &c.label; break;
        default: out = &c.instance; break;
      }
      if (v < 0 && out != &c.label && out != &c.instance) {
        why = "a non-negative index";
        return false;
      }
      (*out)[k] = std::int32_t(v);
      return true;
    }
  }
  return false;
}

}  // namespace twin::pointio
