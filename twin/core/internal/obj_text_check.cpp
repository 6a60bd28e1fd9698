// The OBJ text checks of importMesh (obj_text_check.h).
#include "twin/core/internal/obj_text_check.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <string_view>
#include <vector>

#include "twin/core/error.h"
#include "twin/core/internal/text_input.h"

namespace twin::internal {
namespace fs = std::filesystem;
namespace {

// One OBJ reference "v", "v/vt", "v//vn" or "v/vt/vn" (Wavefront OBJ spec, "Referencing groups of
// vertices"): positive indices count from 1, negative ones back from the latest element.
void checkObjIndex(const fs::path& file, long line, std::string_view token, int slot,
                   std::string_view text, long defined_so_far, long total) {
  static const char* kind[3] = {"vertex index", "texture index", "normal index"};
  long value = 0;
  auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size()) {
    throw InputError(file.string(), lineRef(line), kind[slot], "an integer index",
                     "'" + std::string(token) + "'");
  }
  const bool ok = value > 0 ? value <= total : (value < 0 && -value <= defined_so_far);
  if (!ok) {
    throw InputError(file.string(), lineRef(line), kind[slot],
                     value == 0 ? "an index from 1 (OBJ indices are 1-based)"
                                : "1.." + std::to_string(total) + " or -1..-" +
                                      std::to_string(defined_so_far),
                     "'" + std::string(token) + "'");
  }
}

}  // namespace

void checkObj(const fs::path& file, const std::string& data) {
  // Split into logical lines (a trailing backslash continues a line); remember first line numbers.
  struct Line {
    long number;
    std::string text;
  };
  std::vector<Line> lines;
  {
    long number = 0;
    std::size_t pos = data.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;  // a UTF-8 BOM is no content
    bool continued = false;
    while (pos < data.size()) {
      // \n, \r\n and \r-only line ends (assimp splits lines at either): with \n only, a file
      // with \r endings would be one line whose faces escaped these checks.
      std::size_t end = data.find_first_of("\r\n", pos);
      if (end == std::string::npos) end = data.size();
      std::string text = data.substr(pos, end - pos);
      ++number;
      // OBJ is text. assimp 5.2.5's OBJ parser writes through a wild pointer on some lines with
      // NUL bytes after a material library it could not read (found by fuzz/mesh_fuzz.cpp; the
      // corpus keeps the input), and no OBJ writer puts one there: refused, also in comments.
      const std::size_t nul = text.find('\0');
      if (nul != std::string::npos) {
        throw InputError(file.string(), lineRef(number) + ", byte " + std::to_string(pos + nul), "OBJ text",
                         "text without NUL bytes", "a NUL byte");
      }
      pos = end + (data.compare(end, 2, "\r\n") == 0 ? 2 : 1);
      const std::size_t hash = text.find('#');
      if (hash != std::string::npos) text.resize(hash);
      const bool cont = !text.empty() && text.back() == '\\';
      if (cont) text.back() = ' ';
      if (continued) {
        lines.back().text += text;
      } else {
        lines.push_back({number, std::move(text)});
      }
      continued = cont;
    }
  }
  long total[3] = {0, 0, 0};
  for (const Line& l : lines) {
    const auto t = whitespaceFields(l.text);
    if (t.empty()) continue;
    if (t[0] == "v") ++total[0];
    if (t[0] == "vt") ++total[1];
    if (t[0] == "vn") ++total[2];
  }
  long seen[3] = {0, 0, 0};
  for (const Line& l : lines) {
    const auto t = whitespaceFields(l.text);
    if (t.empty()) continue;
    if (t[0] == "v") {
      ++seen[0];
      if (t.size() < 4) {
        throw InputError(file.string(), lineRef(l.number), "vertex", "3 coordinates",
                         std::to_string(t.size() - 1));
      }
      for (int k = 1; k <= 3; ++k) {
        double v = 0.0;
        auto r = std::from_chars(t[k].data(), t[k].data() + t[k].size(), v);
        if (r.ec != std::errc() || r.ptr != t[k].data() + t[k].size() || !std::isfinite(v)) {
          throw InputError(file.string(), lineRef(l.number), "vertex coordinate",
                           "a finite number", "'" + std::string(t[k]) + "'");
        }
      }
    } else if (t[0] == "vt") {
      ++seen[1];
    } else if (t[0] == "vn") {
      ++seen[2];
    } else if (t[0] == "f" || t[0] == "l" || t[0] == "p") {
      const std::size_t need = t[0] == "f" ? 3 : t[0] == "l" ? 2 : 1;
      if (t.size() - 1 < need) {
        throw InputError(file.string(), lineRef(l.number), "'" + std::string(t[0]) + "' element",
                         "at least " + std::to_string(need) + " vertices",
                         std::to_string(t.size() - 1));
      }
      for (std::size_t k = 1; k < t.size(); ++k) {
        std::string_view ref(t[k]);
        for (int slot = 0; slot < 3 && !ref.empty(); ++slot) {
          const std::size_t slash = ref.find('/');
          const std::string_view part = ref.substr(0, slash);
          if (slot == 0 || !part.empty()) {
            checkObjIndex(file, l.number, t[k], slot, part, seen[slot], total[slot]);
          }
          if (slash == std::string_view::npos) break;
          ref.remove_prefix(slash + 1);
        }
      }
    }
  }
}


std::string withoutMaterialLibraries(const std::string& text, std::vector<std::string>& listed) {
  std::string out = text;
  bool continuing = false;  // the previous physical line was an mtllib statement ending in '\'
  std::size_t pos = 0;
  while (pos < out.size()) {
    std::size_t end = out.find_first_of("\r\n", pos);
    if (end == std::string::npos) end = out.size();
    std::size_t first = pos;
    while (first < end && (out[first] == ' ' || out[first] == '\t')) ++first;
    const bool statement = end - first >= 6 && out.compare(first, 6, "mtllib") == 0 &&
                           (end - first == 6 || std::isspace(static_cast<unsigned char>(out[first + 6])));
    if (statement || continuing) {
      std::size_t stop = out.find('#', first);
      if (stop == std::string::npos || stop > end) stop = end;
      const bool continues = stop > first && out[stop - 1] == '\\';
      const std::size_t names_end = continues ? stop - 1 : stop;
      std::size_t i = statement ? first + 6 : first;
      while (i < names_end) {
        while (i < names_end && std::isspace(static_cast<unsigned char>(out[i]))) ++i;
        std::size_t j = i;
        while (j < names_end && !std::isspace(static_cast<unsigned char>(out[j]))) ++j;
        if (j > i && std::find(listed.begin(), listed.end(), out.substr(i, j - i)) == listed.end()) {
          listed.push_back(out.substr(i, j - i));
        }
        i = j;
      }
      if (first < end) out[first] = '#';
      continuing = continues;
    }
    pos = end + (out.compare(end, 2, "\r\n") == 0 ? 2 : 1);
  }
  return out;
}

}  // namespace twin::internal
