#include "twin/app/internal/yaml_emit.h"

#include "twin/app/internal/json_geometry.h"

#include <cmath>

#include "twin/core/internal/text_input.h"

namespace twin::app {

std::string yamlNumber(double v) {
  if (std::abs(v) < 1e-12) return "0";
  // 12 significant digits: far below any physical precision here, and a pose read as 90 deg and
  // written back stays 90 instead of 89.99999999999999.
  return internal::formatDouble(roundSignificant(v, 12));
}

std::string yamlScalar(const std::string& text) {
  bool plain = !text.empty();
  for (char c : text) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '/';
    plain = plain && ok;
  }
  if (plain) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string yamlPose(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d rpy = rpyFromRotation(T.linear()) * 180.0 / M_PI;
  const Eigen::Vector3d t = T.translation();
  return "{xyz: [" + yamlNumber(t.x()) + ", " + yamlNumber(t.y()) + ", " + yamlNumber(t.z()) + "], rpy_deg: [" +
         yamlNumber(rpy[0]) + ", " + yamlNumber(rpy[1]) + ", " + yamlNumber(rpy[2]) + "]}";
}

std::string yamlNode(const ConfigNode& node, int indent) {
  const std::string pad(std::size_t(indent), ' ');
  switch (node.kind) {
    case ConfigNode::Kind::kNull:
      return "";
    case ConfigNode::Kind::kScalar:
      return node.quoted ? "\"" + node.text + "\"" : node.text;
    case ConfigNode::Kind::kSequence: {
      bool scalars = true;
      for (const auto& i : node.items) scalars = scalars && i.isScalar();
      if (scalars) {
        std::string out = "[";
        for (std::size_t i = 0; i < node.items.size(); ++i) out += (i ? ", " : "") + yamlNode(node.items[i], 0);
        return out + "]";
      }
      std::string out;
      for (const auto& i : node.items) {
        std::string item = yamlNode(i, indent + 2);
        if (i.isMap() && !item.empty()) {
          // "\n<pad+2>key: ..." -> "\n<pad>- key: ..."
          item.replace(0, std::size_t(indent) + 3, "\n" + pad + "- ");
          out += item;
        } else {
          out += "\n" + pad + "- " + item;
        }
      }
      return out;
    }
    case ConfigNode::Kind::kMap: {
      std::string out;
      for (const auto& [key, value] : node.entries) {
        out += "\n" + pad + yamlScalar(key) + ":";
        const std::string v = yamlNode(value, indent + 2);
        out += (value.isMap() || (value.isSequence() && !v.empty() && v[0] == '\n')) ? v : " " + v;
      }
      return out;
    }
  }
  return "";
}

}  // namespace twin::app
