// Reading JSON files we did not write ourselves (fit.json, twin.json, the truth's state.json and
// harness.json) with errors that name the place: a syntax error by line and byte, a missing or
// mistyped value by its JSON path (robots[0].joints.joint_a3). Internal to twin/app (nlohmann).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace twin::app {

// The whole file parsed. Throws InputError(file, "line L, byte B", ...) on a syntax error (a
// truncated file: "unexpected end of input"), and naming the file when it cannot be read.
nlohmann::ordered_json readJsonFile(const std::filesystem::path& file);

// "a string \"abc\"", "an array of 3 values", "null", ... for messages.
std::string describeJsonValue(const nlohmann::ordered_json& value);

// A value inside a document together with its file and path, so that every check can name both.
// Holds a reference: the document must outlive it.
class JsonAt {
 public:
  JsonAt(const nlohmann::ordered_json& value, std::string file, std::string path = {});

  const nlohmann::ordered_json& json() const { return *value_; }
  const std::string& file() const { return file_; }
  // "robots[0].joints.joint_a3"; "" for the document itself.
  const std::string& path() const { return path_; }

  // Objects. operator[] requires the key; find() returns nullopt when it is absent.
  bool has(const std::string& key) const;
  JsonAt operator[](const std::string& key) const;
  std::optional<JsonAt> find(const std::string& key) const;
  std::vector<std::pair<std::string, JsonAt>> items() const;  // in file order

  // Arrays.
  std::size_t size() const;  // requires an array
  JsonAt operator[](std::size_t index) const;

  // Scalars; numbers must be finite.
  double number() const;
  double nonNegativeNumber() const;
  double positiveNumber() const;
  std::int64_t integer() const;
  bool boolean() const;
  std::string string() const;
  std::vector<std::string> stringArray() const;
  Eigen::Vector3d vector3() const;
  // 16 numbers, row-major, a rigid transform (orthonormal rotation within 1e-5, last row 0 0 0 1).
  Eigen::Isometry3d rigidPose() const;

  void requireObject() const;
  void requireArray() const;
  // Throws InputError(file, path, "", expected, found).
  [[noreturn]] void fail(const std::string& expected, const std::string& found) const;
  [[noreturn]] void fail(const std::string& expected) const;  // found: the value itself

 private:
  std::string child(const std::string& key) const;
  const nlohmann::ordered_json* value_;
  std::string file_;
  std::string path_;
};

}  // namespace twin::app
