#include "twin/core/internal/stl_ascii_check.h"

#include <cctype>
#include <string_view>
#include <vector>

#include "twin/core/error.h"
#include "twin/core/internal/text_input.h"

namespace twin::internal {
void checkAsciiStl(const std::filesystem::path& file, const std::string& data) {
  const std::string name = file.string();
  long line = 0;
  long facet_line = 0;  // line of the open facet, 0 outside one
  int vertices = 0;     // of the open facet
  long facets = 0;
  auto fail = [&](long at, const std::string& field, const std::string& expected, const std::string& found) {
    throw InputError(name, lineRef(at), field, expected, found);
  };
  // Numbers of "facet normal" and "vertex": three finite decimals.
  auto three = [&](const std::vector<std::string_view>& f, std::size_t from, const std::string& field) {
    if (f.size() != from + 3) fail(line, field, "3 numbers", std::to_string(f.size() - from));
    for (std::size_t k = from; k < from + 3; ++k) {
      if (!parseFiniteDouble(f[k])) fail(line, field, "a finite number", quoteForMessage(f[k]));
    }
  };
  std::size_t pos = 0;
  while (pos < data.size()) {
    std::size_t end = data.find_first_of("\r\n", pos);
    if (end == std::string::npos) end = data.size();
    const std::vector<std::string_view> f = whitespaceFields(std::string_view(data).substr(pos, end - pos));
    ++line;
    pos = end + (data.compare(end, 2, "\r\n") == 0 ? 2 : 1);
    if (f.empty()) continue;
    if (f[0] == "facet") {
      if (facet_line) fail(line, "facet", "endfacet of the facet at " + lineRef(facet_line) + " first", "another facet");
      if (f.size() < 2 || f[1] != "normal") fail(line, "facet", "facet normal nx ny nz", "no normal");
      three(f, 2, "facet normal");
      facet_line = line;
      vertices = 0;
    } else if (f[0] == "vertex") {
      if (!facet_line) fail(line, "vertex", "vertices inside a facet", "a vertex outside any facet");
      if (++vertices > 3) fail(line, "vertex", "3 vertices per facet (from " + lineRef(facet_line) + ")", "a fourth");
      three(f, 1, "vertex");
    } else if (f[0] == "endfacet") {
      if (!facet_line) fail(line, "endfacet", "a facet to end", "no open facet");
      if (vertices != 3) {
        fail(line, "facet", "3 vertices in the facet from " + lineRef(facet_line), std::to_string(vertices));
      }
      facet_line = 0;
      ++facets;
    }
  }
  if (facet_line) {
    fail(line, "facet", "endfacet for the facet from " + lineRef(facet_line), "the end of the file (truncated?)");
  }
  if (facets == 0) {
    throw InputError(name, "byte " + std::to_string(data.size()) + " (end of file)", "triangles",
                     "at least one facet", "none");
  }
}

}  // namespace twin::internal
