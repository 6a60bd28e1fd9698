// The structure of an ASCII STL, checked before assimp reads it. assimp 5.2.5 throws on a truncated
// facet, a facet of more or fewer than 3 vertices or a file without facets, and leaks its mesh and
// node when it does (LeakSanitizer in the sanitizer job; assimp issue #5946); its messages name no
// line either. This check refuses those files first, naming the line, so assimp only sees ASCII STL
// it reads completely.
#pragma once

#include <filesystem>
#include <string>

namespace twin::internal {

// Grammar (the STL format as 3D Systems defines it, the blanks and line ends free):
//   solid [name]
//     facet normal nx ny nz / outer loop / vertex x y z (3 times) / endloop / endfacet   (1 or more)
//   endsolid [name]
// Keywords other than facet, vertex and endfacet are not checked (assimp skips them too). Throws
// InputError naming `file` and the line.
void checkAsciiStl(const std::filesystem::path& file, const std::string& data);

}  // namespace twin::internal
