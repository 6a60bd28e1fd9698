#include "twin/app/internal/json_input.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "twin/core/error.h"

namespace twin::app {
namespace {

using Json = nlohmann::ordered_json;

std::string shortText(const std::string& s) {
  return s.size() > 40 ? "\"" + s.substr(0, 40) + "...\"" : "\"" + s + "\"";
}

std::string numberText(double v) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out.precision(17);
  out << v;
  return out.str();
}

}  // namespace

Json readJsonFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "file", "a readable JSON file", "cannot open it");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    // e.byte is 1-based and points just past the offending character.
    const std::size_t byte = e.byte == 0 ? 0 : std::min<std::size_t>(e.byte - 1, text.size());
    long line = 1;
    for (std::size_t i = 0; i < byte && i < text.size(); ++i) line += text[i] == '\n';
    std::string message = e.what();
    const std::size_t colon = message.find(": ");
    if (message.rfind("[json.exception", 0) == 0 && colon != std::string::npos) message = message.substr(colon + 2);
    throw InputError(file.string(), lineRef(line) + ", byte " + std::to_string(byte), "JSON",
                     "a complete, valid JSON document", message);
  }
}

std::string describeJsonValue(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return value.get<bool>() ? "true" : "false";
    case Json::value_t::string: return "the string " + shortText(value.get<std::string>());
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return "the number " + numberText(value.get<double>());
    case Json::value_t::array: return "an array of " + std::to_string(value.size()) + " values";
    case Json::value_t::object: {
      std::string keys;
      for (auto it = value.begin(); it != value.end() && keys.size() < 60; ++it) {
        keys += (keys.empty() ? "" : ", ") + it.key();
      }
      return value.empty() ? "an empty object" : "an object with keys " + keys;
    }
    default: return "a binary value";
  }
}

JsonAt::JsonAt(const Json& value, std::string file, std::string path)
    : value_(&value), file_(std::move(file)), path_(std::move(path)) {}

void JsonAt::fail(const std::string& expected, const std::string& found) const {
  throw InputError(file_, path_.empty() ? "top level" : path_, "", expected, found);
}

void JsonAt::fail(const std::string& expected) const { fail(expected, describeJsonValue(*value_)); }

std::string JsonAt::child(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void JsonAt::requireObject() const {
  if (!value_->is_object()) fail("an object");
}

void JsonAt::requireArray() const {
  if (!value_->is_array()) fail("an array");
}

bool JsonAt::has(const std::string& key) const {
  requireObject();
  return value_->contains(key);
}

JsonAt JsonAt::operator[](const std::string& key) const {
  requireObject();
  const auto it = value_->find(key);
  if (it == value_->end()) {
    throw InputError(file_, path_.empty() ? "top level" : path_, key, "the key \"" + key + "\"",
                     "none (" + describeJsonValue(*value_) + ")");
  }
  return JsonAt(*it, file_, child(key));
}

std::optional<JsonAt> JsonAt::find(const std::string& key) const {
  requireObject();
  const auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return JsonAt(*it, file_, child(key));
}

std::vector<std::pair<std::string, JsonAt>> JsonAt::items() const {
  requireObject();
  std::vector<std::pair<std::string, JsonAt>> out;
  for (auto it = value_->begin(); it != value_->end(); ++it) {
    out.emplace_back(it.key(), JsonAt(it.value(), file_, child(it.key())));
  }
  return out;
}

std::size_t JsonAt::size() const {
  requireArray();
  return value_->size();
}

JsonAt JsonAt::operator[](std::size_t index) const {
  requireArray();
  if (index >= value_->size()) fail("at least " + std::to_string(index + 1) + " values");
  return JsonAt((*value_)[index], file_, path_ + "[" + std::to_string(index) + "]");
}

double JsonAt::number() const {
  if (!value_->is_number()) fail("a number");
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail("a finite number");
  return v;
}

double JsonAt::nonNegativeNumber() const {
  const double v = number();
  if (v < 0.0) fail("a number >= 0");
  return v;
}

double JsonAt::positiveNumber() const {
  const double v = number();
  if (!(v > 0.0)) fail("a number > 0");
  return v;
}

std::int64_t JsonAt::integer() const {
  if (value_->is_number_integer()) return value_->get<std::int64_t>();
  if (value_->is_number_unsigned() && value_->get<std::uint64_t>() <= std::uint64_t(INT64_MAX)) {
    return std::int64_t(value_->get<std::uint64_t>());
  }
  fail("an integer");
}

bool JsonAt::boolean() const {
  if (!value_->is_boolean()) fail("true or false");
  return value_->get<bool>();
}

std::string JsonAt::string() const {
  if (!value_->is_string()) fail("a string");
  return value_->get<std::string>();
}

std::vector<std::string> JsonAt::stringArray() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < size(); ++i) out.push_back((*this)[i].string());
  return out;
}

Eigen::Vector3d JsonAt::vector3() const {
  if (!value_->is_array() || value_->size() != 3) fail("an array of 3 numbers [x, y, z]");
  return {(*this)[0].number(), (*this)[1].number(), (*this)[2].number()};
}

Eigen::Isometry3d JsonAt::rigidPose() const {
  if (!value_->is_array() || value_->size() != 16) fail("an array of 16 numbers (4x4 row-major)");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = (*this)[std::size_t(4 * r + c)].number();
  }
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double orthonormality = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthonormality > 1e-5 || R.determinant() < 0.0) {
    fail("a rigid transform (orthonormal rotation, determinant +1)",
         "a rotation block off by " + numberText(orthonormality));
  }
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    fail("last row 0 0 0 1", "last row " + numberText(m(3, 0)) + " " + numberText(m(3, 1)) + " " +
                                 numberText(m(3, 2)) + " " + numberText(m(3, 3)));
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = m.topRightCorner<3, 1>();
  return T;
}

}  // namespace twin::app
