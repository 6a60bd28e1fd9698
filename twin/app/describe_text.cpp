// A YAML-like rendering of the info documents: nested objects indent, arrays of numbers stay on
// one line, arrays of objects become "- " items.
#include <sstream>

#include "twin/app/internal/describe.h"

namespace twin::app {
namespace {

bool isScalarArray(const nlohmann::ordered_json& j) {
  if (!j.is_array()) return false;
  for (const auto& e : j) {
    if (e.is_structured()) return false;
  }
  return true;
}

std::string scalar(const nlohmann::ordered_json& j) {
  if (j.is_string()) return j.get<std::string>();
  return j.dump();
}

void render(const nlohmann::ordered_json& j, int indent, std::ostringstream& out) {
  const std::string pad(std::size_t(indent), ' ');
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const auto& v = it.value();
      if (v.is_object() && !v.empty()) {
        out << pad << it.key() << ":\n";
        render(v, indent + 2, out);
      } else if (v.is_array() && !isScalarArray(v)) {
        out << pad << it.key() << ":\n";
        render(v, indent + 2, out);
      } else if (isScalarArray(v)) {
        out << pad << it.key() << ": [";
        for (std::size_t i = 0; i < v.size(); ++i) out << (i ? ", " : "") << scalar(v[i]);
        out << "]\n";
      } else {
        out << pad << it.key() << ": " << (v.is_object() ? "{}" : scalar(v)) << "\n";
      }
    }
  } else if (j.is_array()) {
    for (const auto& e : j) {
      if (e.is_object()) {
        std::ostringstream item;
        render(e, indent + 2, item);
        std::string s = item.str();
        // "- " replaces the first item line's indentation.
        if (s.size() >= std::size_t(indent) + 2) s.replace(std::size_t(indent), 2, "- ");
        out << s;
      } else {
        out << pad << "- " << scalar(e) << "\n";
      }
    }
  } else {
    out << pad << scalar(j) << "\n";
  }
}

}  // namespace

std::string renderText(const nlohmann::ordered_json& doc) {
  std::ostringstream out;
  render(doc, 0, out);
  return out.str();
}

}  // namespace twin::app
