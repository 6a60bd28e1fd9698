// A parsed YAML document as plain data (no yaml-cpp in headers): maps keep their keys in file order,
// every node knows its file, its line and its path ("robots[1].base.xyz"), and every typed read
// throws an InputError naming that line. Duplicate keys are refused when the tree is built
// (yaml-cpp accepts them silently), so a map never holds a key twice.
//
// The cell config keeps the sections that later stages (the virtual scanner) read as ConfigNodes,
// so those stages parse them with the same errors without seeing yaml-cpp.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "twin/core/error.h"

namespace twin {

class ConfigNode {
 public:
  enum class Kind { kNull, kScalar, kSequence, kMap };

  // Declared here and defaulted after the class: ConfigNode holds vectors of itself, which
  // libstdc++ 12 under clang's C++20 only accepts once the type is complete.
  ConfigNode();
  ~ConfigNode();
  ConfigNode(const ConfigNode&);
  ConfigNode(ConfigNode&&) noexcept;
  ConfigNode& operator=(const ConfigNode&);
  ConfigNode& operator=(ConfigNode&&) noexcept;

  Kind kind = Kind::kNull;
  std::string file;  // for messages
  std::string path;  // "robots[1].base.xyz"; empty for the document root
  long line = 0;     // 1-based line of the value (of its key when the value is empty)
  long key_line = 0; // 1-based line of the key in the parent map; 0 for sequence items / root
  std::string text;  // scalars only
  bool quoted = false;  // scalar written in quotes: a string, never a number or a bool
  std::vector<ConfigNode> items;                              // sequences
  std::vector<std::pair<std::string, ConfigNode>> entries;    // maps, in file order

  bool isNull() const { return kind == Kind::kNull; }
  bool isScalar() const { return kind == Kind::kScalar; }
  bool isSequence() const { return kind == Kind::kSequence; }
  bool isMap() const { return kind == Kind::kMap; }

  // "line N" of this node.
  std::string where() const;
  // An InputError at this node: field = path, with the expectation and what was found.
  InputError error(const std::string& expected, const std::string& found) const;
  // What this node is, for messages: "the number 3", "a list of 2 items", "a map", "nothing".
  std::string describe() const;

  // Map access. find() returns nullptr when the key is absent (or this is not a map); at() throws
  // "missing required key". Both throw if this node is not a map.
  const ConfigNode* find(std::string_view key) const;
  const ConfigNode& at(std::string_view key) const;
  bool has(std::string_view key) const { return find(key) != nullptr; }
  // Throws naming the line of the first key not in `known` (a typo must not be silently ignored).
  void checkKnownKeys(std::initializer_list<std::string_view> known) const;
  void checkKnownKeys(const std::vector<std::string>& known) const;
  // Throws unless this node is a map / a sequence (null counts as an empty one when allowed).
  void requireMap() const;
  void requireSequence(bool allow_null = false) const;

  // Typed scalar reads; each throws InputError at this node on the wrong type.
  std::string asString() const;  // any non-empty scalar (numbers too: "name: 7" is the name "7")
  double asDouble() const;       // finite
  std::int64_t asInt() const;
  std::uint64_t asUint() const;
  bool asBool() const;           // true/false (also True/TRUE/False/FALSE)
  std::vector<double> asDoubles(std::size_t expected_size = 0) const;  // 0: any size
  Eigen::Vector3d asVector3() const;

  // Reads with a default when the key is absent or its value is empty ("key:").
  double getDouble(std::string_view key, double fallback) const;
  std::int64_t getInt(std::string_view key, std::int64_t fallback) const;
  bool getBool(std::string_view key, bool fallback) const;
  std::string getString(std::string_view key, const std::string& fallback) const;
};

inline ConfigNode::ConfigNode() = default;
inline ConfigNode::~ConfigNode() = default;
inline ConfigNode::ConfigNode(const ConfigNode&) = default;
inline ConfigNode::ConfigNode(ConfigNode&&) noexcept = default;
inline ConfigNode& ConfigNode::operator=(const ConfigNode&) = default;
inline ConfigNode& ConfigNode::operator=(ConfigNode&&) noexcept = default;

// The configured pose {xyz: [x, y, z] (m), rpy_deg: [roll, pitch, yaw] (deg)} (both optional, zero
// by default; no other keys). rpy is URDF's fixed-axis convention: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d readPose(const ConfigNode& node);
Eigen::Isometry3d poseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy_rad);
// The inverse: (roll, pitch, yaw) in radians with pitch in [-pi/2, pi/2], so that
// poseFromXyzRpy(t, rpyFromRotation(R)) gives R back (at pitch +-90 deg roll absorbs yaw's part).
Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& R);

// Parses YAML text into a ConfigNode tree. Throws InputError with the line on syntax errors,
// duplicate keys, non-scalar keys, several documents, and tags other than the plain ones.
ConfigNode parseYamlText(const std::string& text, const std::string& name_for_errors);
ConfigNode loadYamlFile(const std::filesystem::path& file);

}  // namespace twin
