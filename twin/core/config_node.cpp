#include <algorithm>
#include "twin/core/config_node.h"

#include <cmath>

#include "twin/core/internal/text_input.h"
#include "twin/core/internal/yaml_util.h"

namespace twin {
namespace {

std::string childPath(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string joinKeys(const std::vector<std::string_view>& keys) {
  std::string s;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (i) s += ", ";
    s += std::string(keys[i]);
  }
  return s;
}

void checkKeys(const ConfigNode& node, const std::vector<std::string_view>& known) {
  node.requireMap();
  for (const auto& [key, value] : node.entries) {
    bool ok = false;
    for (auto k : known) ok = ok || k == key;
    if (!ok) {
      throw InputError(node.file, lineRef(value.key_line ? value.key_line : value.line),
                       childPath(node.path, key), "one of the keys " + joinKeys(known),
                       "the unknown key " + internal::quoteForMessage(key));
    }
  }
}

}  // namespace

std::string ConfigNode::where() const { return lineRef(line); }

InputError ConfigNode::error(const std::string& expected, const std::string& found) const {
  return InputError(file, where(), path.empty() ? "document" : path, expected, found);
}

std::string ConfigNode::describe() const {
  switch (kind) {
    case Kind::kNull:
      return "nothing";
    case Kind::kScalar:
      return (quoted ? "the string " : "") + internal::quoteForMessage(text);
    case Kind::kSequence:
      return "a list of " + std::to_string(items.size()) + " item" + (items.size() == 1 ? "" : "s");
    case Kind::kMap:
      return "a map";
  }
  return "?";
}

void ConfigNode::requireMap() const {
  if (!isMap()) throw error("a map of key: value", describe());
}

void ConfigNode::requireSequence(bool allow_null) const {
  if (isSequence() || (allow_null && isNull())) return;
  throw error("a list", describe());
}

const ConfigNode* ConfigNode::find(std::string_view key) const {
  requireMap();
  for (const auto& [k, v] : entries) {
    if (k == key) return &v;
  }
  return nullptr;
}

const ConfigNode& ConfigNode::at(std::string_view key) const {
  const ConfigNode* n = find(key);
  if (!n) {
    throw InputError(file, lineRef(key_line ? key_line : line), childPath(path, key),
                     "the required key " + internal::quoteForMessage(key), "it is missing");
  }
  return *n;
}

void ConfigNode::checkKnownKeys(std::initializer_list<std::string_view> known) const {
  checkKeys(*this, std::vector<std::string_view>(known));
}

void ConfigNode::checkKnownKeys(const std::vector<std::string>& known) const {
  checkKeys(*this, std::vector<std::string_view>(known.begin(), known.end()));
}

std::string ConfigNode::asString() const {
  if (!isScalar() || text.empty()) throw error("a text value", describe());
  return text;
}

double ConfigNode::asDouble() const {
  if (isScalar() && !quoted) {
    if (auto v = internal::parseFiniteDouble(text)) return *v;
  }
  throw error("a finite number (decimal point '.')", describe());
}

std::int64_t ConfigNode::asInt() const {
  if (isScalar() && !quoted) {
    if (auto v = internal::parseInt64(text)) return *v;
  }
  throw error("an integer", describe());
}

std::uint64_t ConfigNode::asUint() const {
  if (isScalar() && !quoted) {
    if (auto v = internal::parseUint64(text)) return *v;
  }
  throw error("a non-negative integer", describe());
}

bool ConfigNode::asBool() const {
  if (isScalar() && !quoted) {
    if (text == "true" || text == "True" || text == "TRUE") return true;
    if (text == "false" || text == "False" || text == "FALSE") return false;
  }
  throw error("true or false", describe());
}

std::vector<double> ConfigNode::asDoubles(std::size_t expected_size) const {
  const std::string want = expected_size ? "a list of " + std::to_string(expected_size) + " numbers"
                                         : std::string("a list of numbers");
  if (!isSequence() || (expected_size && items.size() != expected_size)) {
    throw error(want, describe());
  }
  std::vector<double> out;
  out.reserve(items.size());
  for (const auto& item : items) out.push_back(item.asDouble());
  return out;
}

Eigen::Vector3d ConfigNode::asVector3() const {
  auto v = asDoubles(3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

double ConfigNode::getDouble(std::string_view key, double fallback) const {
  const ConfigNode* n = find(key);
  return (n && !n->isNull()) ? n->asDouble() : fallback;
}

std::int64_t ConfigNode::getInt(std::string_view key, std::int64_t fallback) const {
  const ConfigNode* n = find(key);
  return (n && !n->isNull()) ? n->asInt() : fallback;
}

bool ConfigNode::getBool(std::string_view key, bool fallback) const {
  const ConfigNode* n = find(key);
  return (n && !n->isNull()) ? n->asBool() : fallback;
}

std::string ConfigNode::getString(std::string_view key, const std::string& fallback) const {
  const ConfigNode* n = find(key);
  return (n && !n->isNull()) ? n->asString() : fallback;
}

Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& R) {
  // R = Rz(y) Ry(p) Rx(r). Yaw and pitch come from the first column (cos p cos y, cos p sin y,
  // -sin p); roll is then read from what is left, Rx = (Rz Ry)^T R, which stays exact near the
  // gimbal lock (pitch +-90 deg), where yaw is arbitrary and roll takes up the rest.
  const double c = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), c);
  const double yaw = c > 1e-12 ? std::atan2(R(1, 0), R(0, 0)) : 0.0;
  const Eigen::Matrix3d Rx = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY())).toRotationMatrix().transpose() * R;
  return {std::atan2(Rx(2, 1), Rx(1, 1)), pitch, yaw};
}

Eigen::Isometry3d poseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy_rad.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = xyz;
  return T;
}

Eigen::Isometry3d readPose(const ConfigNode& node) {
  if (node.isNull()) return Eigen::Isometry3d::Identity();
  node.checkKnownKeys({"xyz", "rpy_deg"});
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();
  if (const ConfigNode* n = node.find("xyz")) xyz = n->asVector3();
  if (const ConfigNode* n = node.find("rpy_deg")) rpy_deg = n->asVector3();
  return poseFromXyzRpy(xyz, rpy_deg * (M_PI / 180.0));
}

ConfigNode parseYamlText(const std::string& text, const std::string& name_for_errors) {
  return internal::parseYamlToConfigNode(text, name_for_errors);
}

ConfigNode loadYamlFile(const std::filesystem::path& file) {
  return parseYamlText(internal::readTextFile(file), file.string());
}

}  // namespace twin
