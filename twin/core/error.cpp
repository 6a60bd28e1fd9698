#include "twin/core/error.h"

namespace twin {
namespace {

// Keeps the message on one line whatever the input contained.
std::string oneLine(std::string s, std::size_t max_len = 160) {
  for (char& c : s) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  if (s.size() > max_len) s = s.substr(0, max_len) + "...";
  return s;
}

std::string compose(const std::string& file, const std::string& where, const std::string& field,
                    const std::string& expected, const std::string& found) {
  std::string msg = oneLine(file.empty() ? std::string("<input>") : file, 400);
  if (!where.empty()) msg += ":" + oneLine(where);
  msg += ":";
  if (!field.empty()) msg += " " + oneLine(field) + ":";
  if (!expected.empty()) msg += " expected " + oneLine(expected);
  if (!found.empty()) msg += (expected.empty() ? " " : ", found ") + oneLine(found);
  return msg;
}

}  // namespace

InputError::InputError(std::string file, std::string where, std::string field,
                       std::string expected, std::string found)
    : std::runtime_error(compose(file, where, field, expected, found)),
      file_(std::move(file)),
      where_(std::move(where)),
      field_(std::move(field)),
      expected_(std::move(expected)),
      found_(std::move(found)) {}

std::string lineRef(long line) { return "line " + std::to_string(line); }

}  // namespace twin
